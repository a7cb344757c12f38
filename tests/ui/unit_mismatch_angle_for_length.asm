// A box's height given in degrees where a length belongs: easy to do when a value is
// copied from a `rot` clause on the line below. The z size of the box is labelled.
part spacer {
    shape box(15.8 mm, 15.8 mm, 90 deg) at (0, 0, 4.8 mm)
    frame top at (0, 0, 9.6 mm) rot 90 deg
}
