// A constant that adds a length to an angle: the two sides of `+` must be of the same
// kind. The constant is reported once, not again where the part uses it.
const height = 9.6 mm + 90 deg

part riser {
    shape box(15.8 mm, 15.8 mm, height) at (0, 0, 4.8 mm)
}
