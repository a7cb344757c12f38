// mode: compile
// expect: plan
// A brick in the air against the side of a tower, and a plate on its studs: nothing holds
// the two but each other, and the brick touches the tower. Held by contact, as a lone part
// is: the tower first, then the brick, then the plate.
use std::cells::workbench
use std::lego::{plate_6x6, brick_2x2, brick_1x2, plate_1x2}

assembly ledge in workbench at (450 mm, 0, 0) {
    grid (1 stud, 1 stud, 1 plate)
    step {
        base: plate_6x6 at (0, 0) level 0
        tower: brick_2x2 at (0, 0) level 1
        top: brick_2x2 at (0, 0) level 4
    }
    step {
        lid: plate_1x2 at (2, 0) level 6
        ledge: brick_1x2 at (2, 0) level 3
    }
}
