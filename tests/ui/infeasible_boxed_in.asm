// mode: compile
// With pinches only (no top grasp), `mid` is boxed in: constraints put a neighbour on
// each pinch axis before it, so both pinches would hit a placed brick.
use "aux/cell.asm"::pinch_only
use std::lego::{brick_2x2, brick_1x2}

assembly boxed in pinch_only at (450 mm, 0, 0) {
    grid (1 stud, 1 stud, 1 plate)
    step "ring" {
        mid: brick_1x2 at (0, 0) level 0
        west: brick_2x2 at (-2, 0) level 0
        east: brick_2x2 at (2, 0) level 0
        north: brick_2x2 at (0, 1.5) level 0
        south: brick_2x2 at (0, -1.5) level 0
    }

    west before mid
    north before mid
}
