// mode: compile
// verify: aux/stack_wrong_order.plan.json
// A hand-edited plan that places the top brick before the one it rests on, and never
// places the plate: the verifier reports each broken rule at the part's line.
use std::cells::workbench
use std::lego::{brick_2x4, plate_2x4}

assembly stack in workbench at (450 mm, 0, 0) {
    grid (1 stud, 1 stud, 1 plate)
    step {
        bottom: brick_2x4 at (0, 0) level 0
        top: brick_2x4 at (0, 0) level 3
        cap: plate_2x4 at (0, 0) level 6
    }
}
