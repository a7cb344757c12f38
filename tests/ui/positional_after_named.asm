// Positional arguments come first: `cylinder(height: 20 mm, 4 mm)` leaves it unclear
// which parameter the 4 mm is meant for.
part peg {
    shape cylinder(height: 20 mm, 4 mm)
}
