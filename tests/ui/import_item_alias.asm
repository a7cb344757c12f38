// One item imported from a file under another name: `bench` is `b` here, so the
// old name is unknown.
use "aux/cell.asm"::bench as b
use std::lego::brick_2x4 as brick

assembly single in bench at (420 mm, 0, 0) {
    step {
        a: brick at (0, 0, 0)
    }
}
