// std::robots: robot arms.

// A 6-axis arm modelled on the KUKA KR5 sixx R650 (650 mm reach), written from its
// published kinematic dimensions with primitive collision geometry. Its flange link has
// +z out of the flange face.
robot kr5_sixx {
    urdf "urdf/kr5_sixx.urdf"
    flange "flange"
    home [0 deg, 0 deg, 0 deg, 0 deg, 90 deg, 0 deg]
}
