// A LEGO tower on a 6x6 plate, like the reference design's: the KR5 arm with the
// PG70-like gripper builds it from the instructions' steps.
//
// In step "second layer", `e` sits between `c` and `d` along x: once they are placed,
// the fingers of `pinch_x` would hit them, so `e` goes first or is pinched along y.

use std::lego::{plate_6x6, brick_2x2, brick_2x4, brick_1x2}
use std::grasps::{pinch_x, pinch_y, top}
use std::robots::kr5_sixx

cell bench {
    robot kr5_sixx at (0, 0, 0)
    grasps pinch_x, pinch_y, top
    table box(800 mm, 800 mm, 20 mm) at (300 mm, 0, -10 mm)
    feeder at (250 mm, -300 mm, 0)
}

assembly tower in bench at (420 mm, 0, 0) {
    // Positions count studs along x and y and plates upward.
    grid (1 stud, 1 stud, 1 plate)

    step "base" {
        base: plate_6x6 at (0, 0) level 0
    }
    step "first layer" {
        a: brick_2x4 at (-1, 0) level 1 rot 90 deg
        b: brick_2x4 at (1, 0) level 1 rot 90 deg
    }
    step "second layer" {
        c: brick_2x2 at (-2, 0) level 4
        d: brick_2x2 at (2, 0) level 4
        e: brick_1x2 at (0, 0) level 4
    }
    step "top" {
        f: brick_2x4 at (0, 0) level 7
    }

    e before d
}

plan {
    sequencer exact(budget: 2 s)
    objective fallbacks, cost, travel
    motion rrt_connect(range: 0.3 rad, resolution: 0.01 rad, timeout: 1 s, seed: 7)
}
