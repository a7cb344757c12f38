// A robot whose `flange` names a link the URDF does not have: `tool0` is a common ROS
// name, but this URDF calls its last link `flange`.
robot small_arm {
    urdf "aux/arm.urdf"
    flange "tool0"
    home [0 deg, 45 deg]
}
