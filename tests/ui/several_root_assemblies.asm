// mode: compile
// `asmc compile` of a file that places two assemblies in cells: without `--assembly`
// the compiler cannot tell which one to build. Both are labelled.
use "aux/cell.asm"::{bench}
use std::lego::{plate_2x4, brick_2x4}

assembly first in bench at (420 mm, 0, 0) {
    step {
        base: plate_2x4 at (0, 0, 0)
    }
}

assembly second in bench at (420 mm, 100 mm, 0) {
    step {
        top: brick_2x4 at (0, 0, 0)
    }
}
