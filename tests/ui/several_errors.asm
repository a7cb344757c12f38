// One file with many different mistakes, in separate items. The front end reports all
// of them, not just the first: a unit mismatch, a missing property, a duplicate
// property, an unknown name, an unknown property, a bad argument and a misplaced
// statement.
use std::lego::brick_2x4
use std::tools::press

part thin {
    shape box(15.8 mm, 15.8 mm, 2 s) at (0, 0, 1 mm)
}

grasp loose: pinch(x) {
    contact 50 %
}

grasp twice: top {
    tool press
    cost 2
    cost 3
}

tool soft: press {
    body cylinder(diameter: 40 mm, height: 100 mm)
    tip cylinder(diameter: 6 mm, hieght: 60 mm)
    length 186 mm
}

cell shop {
    robot kr6
    grasps twice
    feeder at (250 mm, -300 mm, 0)
    tabel box(1 m, 1 m, 20 mm) at (300 mm, 0, -10 mm)
}

part flat {
    shape box(15.8 mm, 15.8 mm, 3.2 mm) at (0, 0, 1.6 mm)
    flat before thin
}

assembly pair {
    step {
        a: brick_2x4 at (0, 0, 0)
        b: brick_2x5 at (0, 0, 9.6 mm)
    }
}
