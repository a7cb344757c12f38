// An 8x8 plate is 63.8 mm square, wider than the 58.2 mm opening of the PG70-like
// gripper of std::cells::workbench along both axes: neither pinch can hold it, so every
// such plate costs the fallback top grasp. A warning, not an error, since `top` fits.
// (A 6x10 plate, too long for `pinch_x` but fine for `pinch_y`, is not reported.)
use std::cells::workbench
use std::lego::{plate_8x8, plate_6x10, brick_2x4}

assembly deck in workbench at (450 mm, 0, 0) {
    grid (1 stud, 1 stud, 1 plate)
    step "base" {
        base: plate_8x8 at (0, 0) level 0
    }
    step "deck" {
        deck: plate_6x10 at (0, 0) level 1
    }
    step "brick" {
        a: brick_2x4 at (0, 0) level 2
    }
}
