// An LDraw model brought into a file of its own: its errors point at the LDraw lines,
// and a copied assembly takes no body.
use ldraw "aux/two_bricks.ldr" as bricks
use std::cells::workbench

assembly build: bricks in workbench at (400 mm, 0, 0) {
    step {}
}

assembly again: bricks(2) {}

assembly loop: loop {}
