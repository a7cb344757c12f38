// A cylinder given both a radius and a diameter: exactly one of them is needed.
part peg {
    shape cylinder(radius: 2.4 mm, diameter: 4.8 mm, height: 20 mm) at (0, 0, 10 mm)
}
