// mode: compile
// expect: plan
// A blade on a hub, its pin at 30 degrees from the side: no axis of the assembly makes
// that joint go straight down, so the blade goes in with the assembly tilted until it
// does, `(0.8660, 0.0000, 0.5000) up`.
use std::lego::plate_2x2
use std::cells::workbench

part hub {
    shape box(16 mm, 16 mm, 9.6 mm) at (0, 0, 4.8 mm)
    connector array(socket, 2, 2, pitch: 8 mm) rot (180 deg, 0, 0)
    connector pin_hole at (8 mm, 0, 4.8 mm) rot (0, 60 deg, 0)
}

part blade {
    shape box(4 mm, 4 mm, 4 mm) at (0, 0, 0)
    connector pin at (0, 0, 0) rot (0, -120 deg, 0)
}

assembly rotor in workbench at (450 mm, 0, 0) {
    contact interlocking
    step "all" {
        base: plate_2x2 at (0, 0, 2 mm)
        hub_1: hub at (0, 0, 5.2 mm)
        blade_1: blade at (8 mm, 0, 10 mm)
    }
}
