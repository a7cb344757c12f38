// An ordering constraint inside a part: `before` relates instances of an assembly and
// means nothing in a part.
part peg {
    shape cylinder(diameter: 4.8 mm, height: 20 mm) at (0, 0, 10 mm)
    peg before cap
}
