// mode: motion
// The feeder and the assembly are both behind the arm, 150° to either side of +x. The
// short way between them, through 180°, is past the shoulder's ±170° limit, and the
// long way, through 0°, is walled off: every pose is reachable but no motion leads from
// the feeder to the assembly, so the planner gives up after its iterations.
use std::lego::{plate_4x4, brick_2x2}
use std::robots::kr5_sixx
use std::grasps::{pinch_x, pinch_y, top}

cell walled {
    robot kr5_sixx at (0, 0, 0)
    home [-150 deg, 0 deg, 0 deg, 0 deg, 90 deg, 0 deg]
    grasps pinch_x, pinch_y, top
    table box(1.2 m, 1.2 m, 20 mm) at (0, 0, -10 mm)
    fixture "wall", box(900 mm, 10 mm, 2 m) at (580 mm, 0, 1 m)
    feeder at (-364 mm, -210 mm, 0)
}

assembly across in walled at (-364 mm, 210 mm, 0) {
    grid (1 stud, 1 stud, 1 plate)
    step {
        base: plate_4x4 at (0, 0) level 0
    }
    step {
        top_brick: brick_2x2 at (0, 0) level 1
    }
}

plan {
    motion rrt_connect(iterations: 2000)
}
