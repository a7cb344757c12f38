// mode: compile
// The instructions put the upper block in a step before the block it rests on: without
// `relax_steps` that step cannot be built, and the help says how to relax it. (The
// blocks have no studs, and the slab under them is wider: nothing holds the upper block
// first in any orientation, turned over or on its side.)
use std::cells::workbench

part block {
    shape box(31.8 mm, 15.8 mm, 9.6 mm) at (0, 0, 4.8 mm)
}

part slab {
    shape box(47.8 mm, 47.8 mm, 3.2 mm) at (0, 0, 1.6 mm)
}

assembly upside in workbench at (450 mm, 0, 0) {
    grid (1 stud, 1 stud, 1 plate)
    step "slab" {
        under: slab at (0, 0) level 0
    }
    step "roof" {
        upper: block at (0, 0) level 4
    }
    step "wall" {
        lower: block at (0, 0) level 1
    }
}
