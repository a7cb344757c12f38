// A home configuration whose elbow angle lies outside the joint's limits in the URDF
// (-120 deg .. 120 deg).
robot small_arm {
    urdf "aux/arm.urdf"
    flange "flange"
    home [0 deg, 150 deg]
}
