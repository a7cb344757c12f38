// A `use` of a file that does not exist; file paths are relative to the importing
// file, so this looks for tests/ui/parts/pegs.asm.
use "parts/pegs.asm"

part peg {
    shape cylinder(diameter: 4.8 mm, height: 20 mm) at (0, 0, 10 mm)
}
