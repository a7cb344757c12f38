// A part declaration without a name: every item but `plan` needs one so that others
// can refer to it.
part {
    shape box(15.8 mm, 15.8 mm, 9.6 mm) at (0, 0, 4.8 mm)
}
