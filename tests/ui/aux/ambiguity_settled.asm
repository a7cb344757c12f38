// The name `tests/ui/ambiguous_glob.asm` leaves open, settled: a named import wins over `*`, so
// `brick_2x4` is the standard one and this file has no error.
use std::lego::*
use "wide_bricks.asm"::*
use std::lego::brick_2x4

assembly wall {
    step {
        a: brick_2x4 at (0, 0, 0)
        b: slab_2x6 at (0, 40 mm, 0)
    }
}
