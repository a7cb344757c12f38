// Two modules imported with `*` both define `brick_2x4`: which one the assembly means
// is not for asmc to guess. `slab_2x6` comes from one module only and is fine.
use std::lego::*
use "aux/wide_bricks.asm"::*

assembly wall {
    step {
        a: brick_2x4 at (0, 0, 0)
        b: slab_2x6 at (0, 40 mm, 0)
    }
}
