// A position with a z component and a `level`: both set the height, so one of them
// would be silently ignored.
use std::lego::{plate_2x4, brick_2x4}

assembly pair {
    grid (1 stud, 1 stud, 1 plate)
    step {
        base: plate_2x4 at (0, 0) level 0
        top: brick_2x4 at (0, 0, 1) level 1
    }
}
