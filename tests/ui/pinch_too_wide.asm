// A 6x10 plate is 79.8 mm long in x, wider than the 58.2 mm opening of the PG70-like
// gripper of std::cells::workbench: `pinch_x` cannot hold it, though `pinch_y`
// (47.8 mm) can. A warning, not an error, since another grasp of the cell fits.
use std::cells::workbench
use std::lego::{plate_6x10, brick_2x4}

assembly deck in workbench at (450 mm, 0, 0) {
    grid (1 stud, 1 stud, 1 plate)
    step "base" {
        base: plate_6x10 at (0, 0) level 0
    }
    step "brick" {
        a: brick_2x4 at (0, 0) level 1
    }
}
