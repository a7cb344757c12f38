// mode: compile
// expect: plan
// The instructions put `top` a step before the brick it rests on, and the bricks beside it
// come in that later step too. Relaxed, the two steps are built as one: `top` goes on
// `bottom` before `e2` and `w2` stand against its sides, where the pinch along x holds it.
// (The graph keeps what a part's grasp would hit among the parts of later steps.)
use std::cells::workbench
use std::lego::{plate_6x6, brick_2x2}

plan {
    relax_steps
}

assembly walled in workbench at (450 mm, 0, 0) {
    grid (1 stud, 1 stud, 1 plate)
    step {
        base: plate_6x6 at (0, 0) level 0
    }
    step "top first" {
        top: brick_2x2 at (0, 0) level 4
    }
    step "then the rest" {
        bottom: brick_2x2 at (0, 0) level 1
        e1: brick_2x2 at (2, 0) level 1
        e2: brick_2x2 at (2, 0) level 4
        w1: brick_2x2 at (-2, 0) level 1
        w2: brick_2x2 at (-2, 0) level 4
    }
}
