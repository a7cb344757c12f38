// A step whose `}` is missing: one error, at the brace that is never closed, and not one
// per statement after it; the next item is read again.
use std::lego::brick_2x4

assembly tower {
    a: brick_2x4 at (0, 0, 0)
    step "base" {
        a
}

assembly other {
    b: brik_2x4 at (0, 0, 0)
}
