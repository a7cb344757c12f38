// A box with a fourth size: `box` takes at most three arguments.
part cube {
    shape box(15.8 mm, 15.8 mm, 9.6 mm, 1 mm) at (0, 0, 4.8 mm)
}
