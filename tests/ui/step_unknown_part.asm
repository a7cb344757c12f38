// A step names a part the assembly does not declare (a typo for `top`).
use std::lego::{plate_2x4, brick_2x4}

assembly pair {
    base: plate_2x4 at (0, 0, 0)
    top: brick_2x4 at (0, 0, 3.2 mm)
    step {
        base
    }
    step {
        tpo
    }
}
