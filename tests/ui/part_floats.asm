// mode: compile
// A brick one plate above the base plate, with nothing under it, would fall.
use std::cells::workbench
use std::lego::{plate_6x6, brick_2x4}

assembly hover in workbench at (450 mm, 0, 0) {
    grid (1 stud, 1 stud, 1 plate)
    step {
        base: plate_6x6 at (0, 0) level 0
    }
    step {
        a: brick_2x4 at (0, 0) level 2
    }
}
