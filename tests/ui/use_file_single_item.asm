// Importing one item from a file as `use "file.asm"::item`, the way
// `use std::robots::kr5_sixx` imports one item of a standard module. A file import
// takes a list, `use "file.asm"::{item}`.
use "aux/cell.asm"::bench
use std::lego::brick_2x4

assembly single in bench at (420 mm, 0, 0) {
    step {
        a: brick_2x4 at (0, 0, 0)
    }
}
