// `before` constraints that form a cycle (a before b, b before c, c before a): no order
// satisfies them. Every constraint on the cycle is labelled.
use std::lego::brick_1x2

assembly row {
    step {
        a: brick_1x2 at (0, 0, 0)
        b: brick_1x2 at (16 mm, 0, 0)
        c: brick_1x2 at (32 mm, 0, 0)
    }
    a before b
    b before c
    c before a
}
