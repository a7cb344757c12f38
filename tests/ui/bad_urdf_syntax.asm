// A robot whose URDF file is not well-formed XML (it was cut off while copying).
robot broken_arm {
    urdf "aux/broken.urdf"
    flange "flange"
    home [0 deg]
}
