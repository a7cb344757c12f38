// Two instances with the same name in one assembly (a line was duplicated and only the
// position was changed).
use std::lego::brick_1x2

assembly row {
    step {
        a: brick_1x2 at (0, 0, 0)
        a: brick_1x2 at (16 mm, 0, 0)
    }
}
