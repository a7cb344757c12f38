// mode: compile
// `asmc compile` of a file whose assembly is not placed in a cell (`in cell at ...`
// is missing), so there is nothing to compile.
use std::lego::{plate_2x4, brick_2x4}

assembly pair {
    step {
        base: plate_2x4 at (0, 0, 0)
    }
    step {
        top: brick_2x4 at (0, 0, 3.2 mm)
    }
}
