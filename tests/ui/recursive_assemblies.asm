// Two top-level assemblies that place each other: `left` contains `right`, which
// contains `left`. One error, at the placement that closes the loop.
use std::lego::brick_2x4

assembly left {
    step {
        a: brick_2x4 at (0, 0, 0)
        r: right at (32 mm, 0, 0)
    }
}

assembly right {
    step {
        b: brick_2x4 at (0, 0, 0)
        l: left at (32 mm, 0, 0)
    }
}
