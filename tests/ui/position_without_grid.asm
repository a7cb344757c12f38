// Bare numbers in a position count grid cells, but this assembly has no `grid`: the
// user copied the instances from an assembly that had one.
use std::lego::{plate_2x4, brick_2x4}

assembly pair {
    step {
        base: plate_2x4 at (0, 0, 0)
        top: brick_2x4 at (0, 1, 3)
    }
}
