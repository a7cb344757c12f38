// mode: compile
// `top` rests on `bottom`, but a constraint asks for `top` first: no order of the step
// satisfies both, and the two parts are named with what stands in each one's way.
// (`bottom` is pressed onto a plate of an earlier step, so it cannot go in turned over
// either: the tool makes that joint only from above.)
use std::cells::workbench
use std::lego::{brick_2x4, plate_4x4}

assembly stack in workbench at (450 mm, 0, 0) {
    grid (1 stud, 1 stud, 1 plate)
    step "base" {
        base: plate_4x4 at (0, 0) level 0
    }
    step "both" {
        bottom: brick_2x4 at (0, 0) level 1
        top: brick_2x4 at (0, 0) level 4
    }

    top before bottom
}
