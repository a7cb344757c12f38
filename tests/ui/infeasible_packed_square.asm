// mode: compile
// Four bricks packed in a square, pinches only: the last one placed has a neighbour on
// both pinch axes, so no order exists, and the exact search proves it (E0801, minimal).
// Nothing short of search shows it: no part must come before another. (The bricks are
// pressed onto a plate of an earlier step, which the tool does only from above.)
use "aux/cell.asm"::pinch_only
use std::lego::{brick_2x2, plate_4x4}

assembly square in pinch_only at (450 mm, 0, 0) {
    grid (1 stud, 1 stud, 1 plate)
    step "plate" {
        plate: plate_4x4 at (0, 0) level 0
    }
    step "square" {
        sw: brick_2x2 at (-1, -1) level 1
        se: brick_2x2 at (1, -1) level 1
        nw: brick_2x2 at (-1, 1) level 1
        ne: brick_2x2 at (1, 1) level 1
    }
}

plan {
    sequencer exact
}
