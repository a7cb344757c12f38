// Dividing by zero inside a shape gives infinity: the whole argument is labelled.
part slab {
    shape box(15.8 mm, 15.8 mm, 9.6 mm / 0) at (0, 0, 4.8 mm)
}
