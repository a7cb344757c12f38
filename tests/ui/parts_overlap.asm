// mode: compile
// Two bricks placed one stud apart overlap by a stud: both are labelled.
use std::cells::workbench
use std::lego::{plate_6x6, brick_2x4}

assembly clash in workbench at (450 mm, 0, 0) {
    grid (1 stud, 1 stud, 1 plate)
    step {
        base: plate_6x6 at (0, 0) level 0
    }
    step {
        a: brick_2x4 at (0, 0) level 1
        b: brick_2x4 at (1, 0) level 1
    }
}
