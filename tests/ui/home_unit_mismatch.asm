// A home configuration given in millimetres for revolute joints, which take angles.
robot small_arm {
    urdf "aux/arm.urdf"
    flange "flange"
    home [0 deg, 45 mm]
}
