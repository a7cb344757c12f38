// mode: compile
// A 1x1 brick goes in after the four 1x2 bricks around it: each pinch would close on a
// neighbour of an earlier step on either side. The diagnostic names all four, each with
// its own label saying which grasp it blocks, and since the walls' step is more steps back
// than a relaxed build merges, the help moves it to that step rather than suggest
// `relax_steps`.
use "aux/cell.asm"::arm
use std::grasps::{pinch_x, pinch_y}
use std::tools::press
use std::lego::{brick_1x1, brick_1x2, plate_6x6}

// The walls are pressed on from above; the core has only the two pinches.
grasp press_walls: top {
    tool press
    parts brick_1x2
}

cell walls_pressed {
    robot arm at (0, 0, 0)
    grasps pinch_x, pinch_y, press_walls
    feeder at (250 mm, -300 mm, 0)
}

assembly walled in walls_pressed at (450 mm, 0, 0) {
    grid (1 stud, 1 stud, 1 plate)
    step "plate" {
        plate: plate_6x6 at (0, 0) level 0
    }
    step "walls" {
        west: brick_1x2 at (-1.5, 0) level 1
        east: brick_1x2 at (1.5, 0) level 1
        north: brick_1x2 at (0, 1) level 1
        south: brick_1x2 at (0, -1) level 1
    }
    step "corner 1" {
        ne: brick_1x1 at (2.5, 2.5) level 1
    }
    step "corner 2" {
        nw: brick_1x1 at (-2.5, 2.5) level 1
    }
    step "corner 3" {
        se: brick_1x1 at (2.5, -2.5) level 1
    }
    step "core" {
        core: brick_1x1 at (0, 0) level 1
    }
}
