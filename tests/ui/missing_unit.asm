// A cylinder's height written as a bare number: lengths need a unit (only a plain `0`
// is accepted without one), since `20` could be millimetres, studs or plates.
part peg {
    shape cylinder(diameter: 4.8 mm, height: 20) at (0, 0, 10 mm)
}
