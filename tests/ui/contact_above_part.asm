// A pinch that grips 12 mm above a part's base cannot hold a 3.2 mm plate: with only
// that pinch and the top fallback in the cell, every plate costs a fallback grasp.
use std::robots::kr5_sixx
use std::tools::pg70
use std::grasps::top
use std::lego::{plate_2x4, brick_2x4}

grasp high_pinch: pinch(x) {
    tool pg70
    contact 12 mm
}

cell tall_bench {
    robot kr5_sixx at (0, 0, 0)
    grasps high_pinch, top
    feeder at (250 mm, -300 mm, 0)
}

assembly deck in tall_bench at (450 mm, 0, 0) {
    grid (1 stud, 1 stud, 1 plate)
    step {
        base: plate_2x4 at (0, 0) level 0
    }
    step {
        a: brick_2x4 at (0, 0) level 1
    }
}
