// A home configuration with six values for a robot whose URDF has two movable joints
// (a home copied from a six-axis arm). The list is labelled with the count expected.
robot small_arm {
    urdf "aux/arm.urdf"
    flange "flange"
    home [0 deg, 0 deg, 0 deg, 0 deg, 90 deg, 0 deg]
}
