// Two parts with the same name in one file (one was pasted as a starting point for
// the other and not renamed). Both places are labelled.
part peg {
    shape cylinder(diameter: 4.8 mm, height: 20 mm) at (0, 0, 10 mm)
}

part peg {
    shape cylinder(diameter: 4.8 mm, height: 30 mm) at (0, 0, 15 mm)
}
