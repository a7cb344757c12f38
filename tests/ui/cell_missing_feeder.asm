// A cell without a `feeder`: the planner needs to know where parts are picked up.
use "aux/cell.asm"::{arm}
use std::grasps::{pinch_x, pinch_y, top}

cell shop {
    robot arm at (0, 0, 0)
    grasps pinch_x, pinch_y, top
}
