// A space between a shape's name and its `(`: `box (…)` is not a call. The help says
// so.
part peg {
    shape box (15.8 mm, 15.8 mm, 9.6 mm) at (0, 0, 4.8 mm)
}
