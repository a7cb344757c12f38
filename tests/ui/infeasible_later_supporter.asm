// mode: compile
// The instructions put the upper brick in a step before the brick it rests on: without
// `relax_steps` the first step cannot be built, and the help says how to relax it.
use std::cells::workbench
use std::lego::brick_2x4

assembly upside in workbench at (450 mm, 0, 0) {
    grid (1 stud, 1 stud, 1 plate)
    step "roof" {
        upper: brick_2x4 at (0, 0) level 3
    }
    step "wall" {
        lower: brick_2x4 at (0, 0) level 0
    }
}
