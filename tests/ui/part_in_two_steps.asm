// A part declared in the assembly and then named in two steps: each part is placed
// exactly once. Both places are labelled.
use std::lego::{plate_2x4, brick_2x4}

assembly pair {
    base: plate_2x4 at (0, 0, 0)
    top: brick_2x4 at (0, 0, 3.2 mm)
    step {
        base
    }
    step {
        top
        base
    }
}
