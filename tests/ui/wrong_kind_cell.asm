// An assembly placed "in" a part instead of a cell: `in` names the robot cell that
// builds the assembly.
use std::lego::{plate_6x6, brick_2x2}

assembly stack in plate_6x6 at (400 mm, 0, 0) {
    step {
        b: brick_2x2 at (0, 0, 0)
    }
}
