// A stepped pyramid on a 6x6 plate: tiers of 6x6, 4x4 and 2x2 studs, each 1 stud in
// from the one below, with two turrets on the corners of the bottom tier.
//
// It shows subassemblies. `apex` (the 2x2 tier and its smooth cap) and `turret` (two
// 1x1 bricks and a tile) are defined inside the pyramid, each with its own grid and
// steps in its own frame (origin at the centre of its underside). The parent's steps
// place them like parts: the turret twice, at opposite corners, each placement with its
// own name; the apex once, in the last step.

use std::lego::{plate_6x6, brick_2x4, brick_2x2, brick_1x1, tile_1x1, tile_2x2}
use std::cells::workbench

assembly pyramid in workbench at (450 mm, 0, 0) {
    // Positions count studs along x and y and plates upward; a brick is 3 plates high.
    // Parts an odd number of studs wide sit at half studs, to stand on the studs below.
    grid (1 stud, 1 stud, 1 plate)

    // Built on its own, then placed as one unit.
    assembly apex {
        grid (1 stud, 1 stud, 1 plate)
        step "block" {
            block: brick_2x2 at (0, 0) level 0
        }
        step "cap" {
            cap: tile_2x2 at (0, 0) level 3
        }
    }

    // A 1x1 column 7 plates high.
    assembly turret {
        grid (1 stud, 1 stud, 1 plate)
        step "lower" {
            lower: brick_1x1 at (0, 0) level 0
        }
        step "upper" {
            upper: brick_1x1 at (0, 0) level 3
        }
        step "top" {
            crown: tile_1x1 at (0, 0) level 6
        }
    }

    step "base" {
        base: plate_6x6 at (0, 0) level 0
    }
    // Three rows along x, each a 2x4 and a 2x2; the middle row is mirrored so the joints
    // do not line up.
    step "tier 1" {
        r1a: brick_2x4 at (-1, -2) level 1
        r1b: brick_2x2 at (2, -2) level 1
        r2a: brick_2x2 at (-2, 0) level 1
        r2b: brick_2x4 at (1, 0) level 1
        r3a: brick_2x4 at (-1, 2) level 1
        r3b: brick_2x2 at (2, 2) level 1
    }
    // Two 2x4s across the rows below, tying them together.
    step "tier 2" {
        t2a: brick_2x4 at (-1, 0) level 4 rot 90 deg
        t2b: brick_2x4 at (1, 0) level 4 rot 90 deg
    }
    // On the 1-stud ledge that tier 2 leaves around itself.
    step "turrets" {
        west: turret at (-2.5, -2.5) level 4
        east: turret at (2.5, 2.5) level 4
    }
    step "apex" {
        peak: apex at (0, 0) level 7
    }
}

plan {
    // The greedy sequencer is enough for a build this small.
    sequencer greedy
    objective fallbacks, travel
}
