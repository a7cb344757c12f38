// mode: compile
// A brick one plate above the base plate, and a plate on its studs: the plate rests on the
// brick, the brick on nothing. Together they would fall: one diagnostic names both.
use std::cells::workbench
use std::lego::{plate_6x6, brick_2x4, plate_2x4}

assembly hover in workbench at (450 mm, 0, 0) {
    grid (1 stud, 1 stud, 1 plate)
    step {
        base: plate_6x6 at (0, 0) level 0
    }
    step {
        a: brick_2x4 at (0, 0) level 2
        lid: plate_2x4 at (0, 0) level 5
    }
}
