// Two files that import each other: aux/cycle_b.asm imports this file back. The
// import that closes the cycle is labelled and the chain is listed.
use "aux/cycle_b.asm"

part peg_a {
    shape cylinder(diameter: 4.8 mm, height: 20 mm) at (0, 0, 10 mm)
}
