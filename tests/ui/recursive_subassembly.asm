// A nested subassembly that places itself: `wing` contains a `wing`. Reported once,
// at the placement inside it.
use std::lego::{plate_2x4, brick_2x4}

assembly plane {
    assembly wing {
        step {
            skin: plate_2x4 at (0, 0, 0)
            tip: wing at (32 mm, 0, 0)
        }
    }
    step {
        body: brick_2x4 at (0, 0, 0)
    }
    step {
        left: wing at (-32 mm, 0, 0)
    }
}
