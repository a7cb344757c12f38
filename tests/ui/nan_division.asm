// `0 mm / 0` is not a number (NaN): a constant that divides by a count which happens
// to be zero. The constant is reported, and nothing that uses it is reported again.
const gap = 0 mm / 0

part shim {
    shape box(15.8 mm, 15.8 mm, gap) at (0, 0, 1.6 mm)
}
