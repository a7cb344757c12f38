// A tool that is the robot's own hand must be mounted where the robot's URDF puts the
// hand (here 10 mm out, turned 90 deg): the arm is planned with the tool's mount. The
// help gives the mount that matches. A hand must hang from the flange by fixed joints.
robot arm {
    urdf "aux/arm_with_hand.urdf"
    flange "flange"
    hand "hand"
    home [0 deg, 0 deg]
}
tool own_hand: parallel_gripper {
    urdf "aux/arm_with_hand.urdf"
    root "hand"
    jaw "finger", opens
    opening 0 .. 50 mm
    length 100 mm
}
grasp pinch: pinch(x) {
    tool own_hand
    contact 50 %
    approach -z
    distance 20 mm
    clearance 1 mm
}
cell bench {
    robot arm at (0, 0, 0)
    grasps pinch
    feeder at (300 mm, -300 mm, 0)
}
robot hand_past_a_joint {
    urdf "aux/arm_with_hand.urdf"
    flange "flange"
    hand "left"
    home [0 deg, 0 deg]
}
