// mode: motion
// The assembly sits on the far end of a long table, beyond the arm's reach; one warning
// per grasp says how far the farthest of its parts is.
use std::lego::{plate_8x8, brick_2x2}
use std::robots::kr5_sixx
use std::grasps::{pinch_x, pinch_y, top}

cell long_bench {
    robot kr5_sixx at (0, 0, 0)
    grasps pinch_x, pinch_y, top
    table box(3 m, 1 m, 20 mm) at (1 m, 0, -10 mm)
    feeder at (250 mm, -350 mm, 0)
}

assembly far in long_bench at (1.2 m, 0, 0) {
    grid (1 stud, 1 stud, 1 plate)
    step {
        base: plate_8x8 at (0, 0) level 0
    }
    step {
        top_brick: brick_2x2 at (3, 0) level 1
    }
}
