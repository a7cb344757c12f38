// Imported by import_cycle.asm, and imports it back.

use "../import_cycle.asm"

part peg_b {
    shape cylinder(diameter: 4.8 mm, height: 10 mm) at (0, 0, 5 mm)
}
