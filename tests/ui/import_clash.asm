// An imported name that clashes with a part of this file: `use ... as` or a rename is
// needed.
use std::lego::brick_2x4

part brick_2x4 {
    shape box(31.8 mm, 15.8 mm, 9.6 mm) at (0, 0, 4.8 mm)
}
