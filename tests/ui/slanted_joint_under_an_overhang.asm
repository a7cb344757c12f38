// mode: compile
// expect: error
// A blade on a hub, its pin at 30 degrees from the side, under an overhang of the hub:
// tilted so that the pin goes straight down, the blade (a step after the hub) would come
// in through the overhang: no order of the steps as written exists, and the error names
// the hub in its way; the help says that the blade before the hub's step builds it.
use std::lego::plate_2x2
use std::cells::workbench

part hub {
    shape box(16 mm, 16 mm, 9.6 mm) at (0, 0, 4.8 mm)
    shape box(4 mm, 16 mm, 30 mm) at (26 mm, 0, 15 mm)
    shape box(30 mm, 16 mm, 4 mm) at (13 mm, 0, 32 mm)
    connector array(socket, 2, 2, pitch: 8 mm) rot (180 deg, 0, 0)
    connector pin_hole at (8 mm, 0, 4.8 mm) rot (0, 60 deg, 0)
}

part blade {
    shape box(4 mm, 4 mm, 4 mm) at (0, 0, 0)
    connector pin at (0, 0, 0) rot (0, -120 deg, 0)
}

assembly rotor in workbench at (450 mm, 0, 0) {
    contact interlocking
    step "hub" {
        base: plate_2x2 at (0, 0, 2 mm)
        hub_1: hub at (0, 0, 5.2 mm)
    }
    step "blade" {
        blade_1: blade at (8 mm, 0, 10 mm)
    }
}
