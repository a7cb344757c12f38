// MoveIt's SRDF gives the pairs never checked; one that names a link the URDF does not
// have is an error, with its line (an SRDF written for another robot).
robot arm_with_srdf {
    urdf "aux/arm.urdf"
    srdf "aux/arm.srdf"
    flange "flange"
    home [0 deg, 0 deg]
}
