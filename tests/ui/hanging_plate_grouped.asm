// mode: compile
// expect: plan
// The plate under the middle of the deck hangs, as in `hanging_plate_same_step`, but the
// assembly says `hanging group`: asmc joins it to the deck first (the plate on the fixture,
// the deck on it) and sets the two on the pillars as one unit, with no turnover (W0806).
use std::lego::{plate_1x4, plate_1x2, brick_1x1}
use std::robots::kr5_sixx
use std::grasps::{pinch_x, pinch_y, top}
cell bench {
    robot kr5_sixx at (0, 0, 0)
    grasps pinch_x, pinch_y, top
    table box(1 m, 1 m, 20 mm) at (300 mm, 0, -10 mm)
    feeder at (250 mm, -350 mm, 0)
}
assembly bridge in bench at (450 mm, 0, 0) {
    grid (1 stud, 1 stud, 1 plate)
    hanging group
    step "pillars" {
        west: brick_1x1 at (-1.5, 0) level 0
        east: brick_1x1 at (1.5, 0) level 0
    }
    step "deck" {
        deck: plate_1x4 at (0, 0) level 3
        under: plate_1x2 at (0, 0) level 2
    }
}
