// A part declared in the assembly that no step places (it was forgotten when the steps
// were written), so the plan would never build it.
use std::lego::{plate_2x4, brick_2x4}

assembly pair {
    base: plate_2x4 at (0, 0, 0)
    top: brick_2x4 at (0, 0, 3.2 mm)
    step {
        base
    }
}
