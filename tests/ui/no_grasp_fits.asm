// An 8x8 plate (63.8 mm square) in a cell whose only grasps are the two pinches of a
// gripper that opens 58.2 mm: no grasp can hold it. The cell has no top grasp to fall
// back on.
use "aux/cell.asm"::{pinch_only}
use std::lego::{plate_8x8, brick_2x4}

assembly deck in pinch_only at (420 mm, 0, 0) {
    grid (1 stud, 1 stud, 1 plate)
    step "base" {
        base: plate_8x8 at (0, 0) level 0
    }
    step "brick" {
        a: brick_2x4 at (0, 0) level 1
    }
}
