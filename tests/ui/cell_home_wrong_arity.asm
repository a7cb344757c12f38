// A cell that overrides the KR5's home with five joint values; the arm has six.
use std::robots::kr5_sixx
use std::grasps::{pinch_x, pinch_y, top}

cell bench {
    robot kr5_sixx at (0, 0, 0)
    home [0 deg, -90 deg, 90 deg, 0 deg, 0 deg]
    grasps pinch_x, pinch_y, top
    feeder at (250 mm, -300 mm, 0)
}
