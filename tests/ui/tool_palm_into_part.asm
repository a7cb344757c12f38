// mode: compile
// expect: error
// A gripper from a URDF whose housing reaches 2 mm short of its finger tips: held
// halfway up, a brick would have the housing inside it. The grasp is dropped before any
// motion is planned, naming why, instead of failing in the motion planner.
use std::lego::brick_2x4
use std::robots::kr5_sixx
tool deep: parallel_gripper {
    urdf "aux/deep_palm_gripper.urdf"
    jaw "finger_left", closes
    opening 0 .. 50 mm
    length 110 mm
}
grasp pinch: pinch(x) {
    tool deep
    contact 50 %
    approach -z
    distance 20 mm
    clearance 1 mm
}
cell bench {
    robot kr5_sixx at (0, 0, 0)
    grasps pinch
    table box(1 m, 1 m, 20 mm) at (300 mm, 0, -10 mm)
    feeder at (250 mm, -350 mm, 0)
}
assembly tower in bench at (450 mm, 0, 0) {
    step {
        a: brick_2x4 at (0, 0, 0) rot 90 deg
    }
}
