// std::grasps: the three grasps of the reference design. The pinches are preferred; the
// top press is the most expensive and a fallback, used only where no pinch is free.

use std::tools::{pg70, press}

// Two fingers on the part's -x and +x faces, halfway up.
grasp pinch_x: pinch(x) {
    tool pg70
    contact 50 %
    approach -z
    distance 20 mm
    clearance 1 mm
    cost 1
}

// Two fingers on the part's -y and +y faces, halfway up.
grasp pinch_y: pinch(y) {
    tool pg70
    contact 50 %
    approach -z
    distance 20 mm
    clearance 1 mm
    cost 1
}

// One contact on the top face, pressing the part down into place.
grasp top: top {
    tool press
    contact 100 %
    approach -z
    distance 20 mm
    cost 10
    fallback
}
