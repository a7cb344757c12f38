// A running-bond brick wall: four courses of 2x4 and 2x2 bricks, 8 studs long and 2
// studs thick, on a 2x8 plate, built one course per step. Each course is offset by half
// a 2x4 (2 studs) from the one below, so every brick spans a joint of the course under it.
//
// The wall is built against a fence along its back (+y) face, which leaves no room for
// the fingers of `pinch_y`: bricks are pinched along x, on their ends. Within a course
// the bricks touch end to end along x, so once one is placed the fingers no longer fit
// beside it, and a brick can be pinched only while neither of its neighbours in the
// course is there; otherwise it is pressed in from the top (the fallback). In courses 2
// and 4, placing the two 2x2s before the 2x4 between them costs one press, not two.

use std::lego::{plate_2x8, brick_2x4, brick_2x2}
use std::grasps::{pinch_y, top}
use std::tools::pg70
use std::robots::kr5_sixx

// The std pinch along x, for the bricks only: the 2x8 plate is 63.8 mm long, more than
// the PG70 opens (listing it would only earn a warning). The fence blocks `pinch_y` for
// the plate too, so the plate is pressed into place.
grasp brick_pinch_x: pinch(x) {
    tool pg70
    contact 50 %
    approach -z
    distance 20 mm
    clearance 1 mm
    cost 1
    parts brick_2x4, brick_2x2
}

cell fenced_bench {
    robot kr5_sixx at (0, 0, 0)
    grasps brick_pinch_x, pinch_y, top
    table box(800 mm, 800 mm, 20 mm) at (300 mm, 0, -10 mm)
    // Its front face is at y = 10 mm: 2.1 mm behind the wall, room for the 16 mm wide
    // fingers of a pinch along x (they reach y = 8 mm) but not for a finger of a pinch
    // along y (3.2 mm thick, 1 mm clear of the brick). It is taller than the wall.
    fixture "fence", box(120 mm, 10 mm, 50 mm) at (420 mm, 15 mm, 25 mm)
    feeder at (250 mm, -300 mm, 0)
}

assembly wall in fenced_bench at (420 mm, 0, 0) {
    // Positions count studs along x and y and plates upward; a brick is 3 plates high.
    grid (1 stud, 1 stud, 1 plate)

    step "base" {
        base: plate_2x8 at (0, 0) level 0
    }
    // Joint at x = 0.
    step "course 1" {
        a1: brick_2x4 at (-2, 0) level 1
        a2: brick_2x4 at (2, 0) level 1
    }
    // Joints at x = -2 and x = 2: the 2x4 in the middle bridges the joint below.
    step "course 2" {
        b1: brick_2x2 at (-3, 0) level 4
        b2: brick_2x4 at (0, 0) level 4
        b3: brick_2x2 at (3, 0) level 4
    }
    step "course 3" {
        c1: brick_2x4 at (-2, 0) level 7
        c2: brick_2x4 at (2, 0) level 7
    }
    step "course 4" {
        d1: brick_2x2 at (-3, 0) level 10
        d2: brick_2x4 at (0, 0) level 10
        d3: brick_2x2 at (3, 0) level 10
    }
}

plan {
    // Fewest presses first, then the cheapest grasps, then the shortest travel.
    sequencer exact(budget: 5 s)
    objective fallbacks, cost, travel
}
