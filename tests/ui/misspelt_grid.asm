// An assembly whose `grid` is misspelt `grdi`. The misspelling is reported; without a
// grid, the bare numbers in the positions and levels are then reported too.
use std::lego::{brick_2x4, plate_2x4}

assembly pair {
    grdi (1 stud, 1 stud, 1 plate)
    step {
        b: plate_2x4 at (2, 0) level 0
    }
    step {
        a: brick_2x4 at (2, 0) level 1
    }
}
