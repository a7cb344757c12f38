// mode: compile
// With pinches only (no top grasp), `mid` is boxed in: constraints put a neighbour on
// each pinch axis before it, so both pinches would hit a placed brick. (The bricks are
// pressed onto a plate of an earlier step: turned over or on its side, the tool cannot
// make those joints.)
use "aux/cell.asm"::pinch_only
use std::lego::{brick_2x2, brick_1x2, plate_6x6}

assembly boxed in pinch_only at (450 mm, 0, 0) {
    grid (1 stud, 1 stud, 1 plate)
    step "plate" {
        plate: plate_6x6 at (0, 0) level 0
    }
    step "ring" {
        mid: brick_1x2 at (0, 0) level 1
        west: brick_2x2 at (-2, 0) level 1
        east: brick_2x2 at (2, 0) level 1
        north: brick_2x2 at (0, 1.5) level 1
        south: brick_2x2 at (0, -1.5) level 1
    }

    west before mid
    north before mid
}
