// mode: motion
// The KR5 of the standard library with its `flange` frame turned the wrong way
// (aux/kr5_flange_backwards.urdf: rpy "0 -90 deg 0" where the right one has +90 deg), so
// its +z points back into the wrist, and the gripper mounted on it along +z lies inside
// the arm. One error says so at the robot, not a collision per part or a timeout.
use std::lego::{plate_4x4, brick_2x2}
use std::grasps::{pinch_x, pinch_y, top}

robot backwards_kr5 {
    urdf "aux/kr5_flange_backwards.urdf"
    flange "flange"
    home [0 deg, 0 deg, 0 deg, 0 deg, 90 deg, 0 deg]
}

cell bench {
    robot backwards_kr5 at (0, 0, 0)
    grasps pinch_x, pinch_y, top
    table box(1 m, 1 m, 20 mm) at (300 mm, 0, -10 mm)
    feeder at (250 mm, -350 mm, 0)
}

assembly small in bench at (450 mm, 0, 0) {
    grid (1 stud, 1 stud, 1 plate)
    step {
        base: plate_4x4 at (0, 0) level 0
    }
    step {
        top_brick: brick_2x2 at (0, 0) level 1
    }
}
