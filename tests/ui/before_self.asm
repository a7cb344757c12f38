// A part constrained to come before itself: the smallest `before` cycle.
use std::lego::brick_1x2

assembly row {
    step {
        a: brick_1x2 at (0, 0, 0)
        b: brick_1x2 at (16 mm, 0, 0)
    }
    a before a
}
