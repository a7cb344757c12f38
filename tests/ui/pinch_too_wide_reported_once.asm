// mode: compile
// expect: plan
// Two 8x8 plates are too wide for both pinches of the workbench's PG70-like gripper:
// one warning (W0509) names the cause once, with both plates, and geometry's per-grasp
// W0703 does not say it again for each pinch. The top grasp places them.
use std::cells::workbench
use std::lego::{plate_8x8, brick_2x4}

assembly deck in workbench at (450 mm, 0, 0) {
    grid (1 stud, 1 stud, 1 plate)
    step "base" {
        base: plate_8x8 at (0, 0) level 0
    }
    step "deck" {
        deck: plate_8x8 at (0, 0) level 1
    }
    step "brick" {
        a: brick_2x4 at (0, 0) level 2
    }
}
