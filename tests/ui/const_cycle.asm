// Two constants defined in terms of each other (a rename that went half-way). The
// cycle is reported once, on the first constant, with the other one labelled.
const wall = inner + 1.6 mm
const inner = wall - 1.6 mm

part box_part {
    shape box(wall, wall, 9.6 mm) at (0, 0, 4.8 mm)
}
