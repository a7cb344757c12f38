// A box with two sizes: `box` takes x, y and z.
part tile {
    shape box(15.8 mm, 15.8 mm) at (0, 0, 1.6 mm)
}
