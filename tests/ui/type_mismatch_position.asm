// A frame placed with a bare height instead of a position tuple: `at` takes
// `(x, y)` or `(x, y, z)`.
part brick_1x1_copy {
    shape box(7.8 mm, 7.8 mm, 9.6 mm) at (0, 0, 4.8 mm)
    frame top at 9.6 mm
}
