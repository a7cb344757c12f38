// Overrides of the allowed-collision matrix name links of the robot's URDF, or `tool`
// (the tool and the part it holds): that one is accepted.
robot arm {
    urdf "aux/arm.urdf"
    flange "flange"
    home [0 deg, 0 deg]
    allow_collision "base", "uper"
    check_collision "base"
    allow_collision "tool", "upper"
}
