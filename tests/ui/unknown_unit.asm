// Units with typos: each is reported at the word, with the unit it most likely means (an
// editor offers it as a quick fix); a word close to no unit gets the list of units.
use std::lego::brick_2x4

part peg {
    shape box(5 mmm, 5 mm, 3 studd) at (0, 0, 1 plates)
}

assembly tower {
    a: brick_2x4 at (0, 0, 0) rot 90 dgr
    b: brick_2x4 at (0, 0, 9.6 mm) rot 90 degrees
    c: brick_2x4 at (0, 0, 19.2 xq)
}
