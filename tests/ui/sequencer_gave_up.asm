// mode: compile
// Four bricks packed in a square, pinches only: the last one placed has a neighbour on
// both pinch axes, so no order exists. With a budget of one search node the sequencer
// cannot prove that, and says only that it found no order (E0805), not that none exists.
// (The bricks are pressed onto a plate of an earlier step, which the tool does only from
// above.)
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
    sequencer exact(nodes: 1)
}
