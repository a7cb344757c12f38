// Overrides of the allowed-collision matrix name links of the robot's URDF.
robot arm {
    urdf "aux/arm.urdf"
    flange "flange"
    home [0 deg, 0 deg]
    allow_collision "base", "uper"
    check_collision "base"
}
