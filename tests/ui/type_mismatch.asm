// An LDraw part number written without quotes. Part numbers are strings ("3070b" is
// one), so a plain number is the wrong type of value.
part brick_2x4_copy {
    shape box(31.8 mm, 15.8 mm, 9.6 mm) at (0, 0, 4.8 mm)
    ldraw 3001
}
