// Two syntax errors in different items: a missing comma in `peg`'s box and an `=` in
// `cap`'s frame. Both are reported: the parser resumes at the next item.
part peg {
    shape box(4.8 mm 4.8 mm, 20 mm) at (0, 0, 10 mm)
}

part ok {
    shape box(15.8 mm, 15.8 mm, 9.6 mm) at (0, 0, 4.8 mm)
}

part cap {
    shape box(15.8 mm, 15.8 mm, 3.2 mm) at (0, 0, 1.6 mm)
    frame = top
}
