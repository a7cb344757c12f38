// A misspelt named argument (`hieght`): the help suggests `height`.
part peg {
    shape cylinder(diameter: 4.8 mm, hieght: 20 mm) at (0, 0, 10 mm)
}
