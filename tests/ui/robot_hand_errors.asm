// `hand` names the link a robot's own gripper starts at: a link of its URDF, below the
// flange, and not the root.
robot misspelled_hand {
    urdf "aux/arm.urdf"
    flange "flange"
    hand "flang"
    home [0 deg, 0 deg]
}
robot whole_robot_as_hand {
    urdf "aux/arm.urdf"
    flange "flange"
    hand "base"
    home [0 deg, 0 deg]
}
robot flange_in_hand {
    urdf "aux/arm.urdf"
    flange "flange"
    hand "upper"
    home [0 deg]
}
