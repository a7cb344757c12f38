// A part declared inside the first step and named again in the second: it is placed
// twice.
use std::lego::{plate_2x4, brick_2x4}

assembly pair {
    step {
        base: plate_2x4 at (0, 0, 0)
    }
    step {
        top: brick_2x4 at (0, 0, 3.2 mm)
        base
    }
}
