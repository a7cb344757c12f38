// mode: compile
// A fence 2 mm behind a row of bricks leaves no room for the fingers of `pinch_y`: the
// grasp is reported once, with the parts it can never hold, and the sequencer uses the
// others.
use std::robots::kr5_sixx
use std::grasps::{pinch_x, pinch_y, top}
use std::lego::brick_2x4

cell fenced {
    robot kr5_sixx at (0, 0, 0)
    grasps pinch_x, pinch_y, top
    fixture "fence", box(100 mm, 10 mm, 60 mm) at (450 mm, 15 mm, 30 mm)
    feeder at (250 mm, -300 mm, 0)
}

assembly row in fenced at (450 mm, 0, 0) {
    grid (1 stud, 1 stud, 1 plate)
    step {
        left: brick_2x4 at (-2, 0) level 0
        right: brick_2x4 at (2, 0) level 0
    }
}
