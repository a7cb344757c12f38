// mode: compile
// `top` rests on `bottom`, but a constraint asks for `top` first: no order of the step
// satisfies both, and the two parts are named with what stands in each one's way.
use std::cells::workbench
use std::lego::brick_2x4

assembly stack in workbench at (450 mm, 0, 0) {
    grid (1 stud, 1 stud, 1 plate)
    step "both" {
        bottom: brick_2x4 at (0, 0) level 0
        top: brick_2x4 at (0, 0) level 3
    }

    top before bottom
}
