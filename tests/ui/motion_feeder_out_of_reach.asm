// mode: motion
// The assembly is within reach, but the feeder the parts come from is not.
use std::lego::{plate_4x4, brick_2x2}
use std::robots::kr5_sixx
use std::grasps::{pinch_x, pinch_y, top}

cell long_bench {
    robot kr5_sixx at (0, 0, 0)
    grasps pinch_x, pinch_y, top
    table box(3 m, 1 m, 20 mm) at (1 m, 0, -10 mm)
    feeder at (2 m, 0, 0)
}

assembly near in long_bench at (450 mm, 0, 0) {
    grid (1 stud, 1 stud, 1 plate)
    step {
        base: plate_4x4 at (0, 0) level 0
    }
    step {
        top_brick: brick_2x2 at (0, 0) level 1
    }
}
