// A misspelt part type in an instance. The help suggests the imported name it is
// closest to.
use std::lego::{plate_6x6, brick_2x4}

assembly tower {
    step {
        base: plate_6x6 at (0, 0, 0)
    }
    step {
        a: brik_2x4 at (0, 0, 3.2 mm)
    }
}
