// mode: motion
// A lamp hangs low over the feeder: the arm can reach the parts there only through it.
use std::lego::{plate_4x4, brick_2x2}
use std::robots::kr5_sixx
use std::grasps::{pinch_x, pinch_y, top}

cell lit_bench {
    robot kr5_sixx at (0, 0, 0)
    grasps pinch_x, pinch_y, top
    table box(1 m, 1 m, 20 mm) at (300 mm, 0, -10 mm)
    fixture "lamp", box(300 mm, 300 mm, 20 mm) at (250 mm, -350 mm, 60 mm)
    feeder at (250 mm, -350 mm, 0)
}

assembly lit in lit_bench at (450 mm, 0, 0) {
    grid (1 stud, 1 stud, 1 plate)
    step {
        base: plate_4x4 at (0, 0) level 0
    }
    step {
        top_brick: brick_2x2 at (0, 0) level 1
    }
}
