// mode: compile
// expect: plan
// One step, as LDraw models often have: a block on a plate, with a wheel on a pin at each
// side, the wheels reaching lower than the plate. No one orientation builds it (upright
// and upside down the wheels go in sideways; on a side, the plate does), and upright the
// fixture cannot hold the plate at the wheels' undersides. So the plate goes on the
// fixture first, the block down onto it, and the assembly is turned onto each side for
// the wheel there.
use std::lego::plate_2x2
use std::cells::workbench

part block {
    shape box(16 mm, 16 mm, 9.6 mm) at (0, 0, 4.8 mm)
    connector array(socket, 2, 2, pitch: 8 mm) rot (180 deg, 0, 0)
    connector pin_hole at (8 mm, 0, 4.8 mm) rot (0, 90 deg, 0)
    connector pin_hole at (-8 mm, 0, 4.8 mm) rot (0, -90 deg, 0)
}

part wheel {
    shape box(8 mm, 20 mm, 20 mm) at (0, 0, 10 mm)
    connector pin at (-4 mm, 0, 10 mm) rot (0, -90 deg, 0)
}

assembly cart in workbench at (450 mm, 0, 0) {
    contact interlocking
    step "all" {
        base: plate_2x2 at (0, 0, 2 mm)
        body: block at (0, 0, 5.2 mm)
        east: wheel at (12 mm, 0, 0)
        west: wheel at (-12 mm, 0, 0) rot 180 deg
    }
}
