// A cell whose `grasps` is written `grasp`: one error, with a suggestion, and no
// second error saying that `grasps` is missing.
use "aux/cell.asm"::{arm}
use std::grasps::{pinch_x, top}

cell shop {
    robot arm at (0, 0, 0)
    grasp pinch_x, top
    feeder at (250 mm, -300 mm, 0)
}
