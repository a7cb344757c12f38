// A pose with two `rot` clauses: the second was meant to replace the first.
use std::lego::brick_2x4

assembly single {
    step {
        a: brick_2x4 at (0, 0, 0) rot 90 deg rot 180 deg
    }
}
