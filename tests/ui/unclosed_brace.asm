// A part whose `{` is never closed: one error, and the part after it is still read.
part peg {
    shape box(15.8 mm, 15.8 mm, 9.6 mm) at (0, 0, 4.8 mm)

part cap {
    shape box(15.8 mm, 15.8 mm, 3.2 mm) at (0, 0, 1.6 mm)
}
