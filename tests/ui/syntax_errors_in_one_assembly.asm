// Two typos in one assembly, and one in a step: each is reported, at the statement it is
// in, and the assembly's other statements are still checked (the misspelt part type of
// `c`). Nothing that follows from a line that could not be read is reported: `a` and
// `top` are on such lines, so `a before b`, the step naming `a`, and the part with no
// `shape` say nothing more.
use std::lego::{brick_2x4, plate_6x6}

part top {
    shape box(15.8 mm 15.8 mm, 9.6 mm) at (0, 0, 4.8 mm)
}

assembly tower {
    base: plate_6x6 at (0, 0, 0)
    a: brick_2x4 at (0 0, 3.2 mm)
    b: brick_2x4 at (0, 0, 12.8 mm) rot = 90 deg
    c: brik_2x4 at (0, 0, 22.4 mm)
    d: top at (0, 0, 32 mm)
    a before b
    step "base" {
        base
        a
    }
    step "top" {
        b; c
        d before
    }
}
