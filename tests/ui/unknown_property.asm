part peg {
    shpe cylinder(radius: 4 mm, height: 20 mm)
}
