// A robot whose URDF file does not exist (the path is relative to this file, and the
// file was never added). The path in quotes is labelled with the I/O error.
robot kr5 {
    urdf "aux/kr5.urdf"
    flange "flange"
    home [0 deg, 0 deg, 0 deg, 0 deg, 90 deg, 0 deg]
}
