// Importing one item from a file, `use "file.asm"::item`, as `use std::robots::kr5_sixx`
// imports one item of a standard module; here the item is misspelt.
use "aux/cell.asm"::bnech
use std::lego::brick_2x4

assembly single in bnech at (420 mm, 0, 0) {
    step {
        a: brick_2x4 at (0, 0, 0)
    }
}
