// A peg board, with no LEGO in it: the language is not tied to bricks and studs. Six
// pegs stand in two rows on a fixture plate, and a bridge bar rests on each outer pair.
//
// It shows part types written in millimetres, constants, a part template with a
// parameter (`peg`) and two part types made from it, a part whose body is a union of
// two shapes (`bridge`), a gripper tool and grasps of our own (one limited to some part
// types), and a cell of our own with a fixture obstacle. The assembly has no grid, so
// positions are lengths.

use std::tools::press
use std::robots::kr5_sixx

const plate_thickness = 10 mm
const peg_diameter = 8 mm
const tall = 30 mm
// Distance between the peg columns (along x) and the rows (along y).
const column = 40 mm
const row = 40 mm

// Parts

// A steel plate that the pegs stand on. The real plate has holes the pegs are pressed
// into; bodies may not overlap, so here the plate is solid and the pegs stand on its
// top face, at z = plate_thickness.
part fixture_plate {
    shape box(120 mm, 80 mm, plate_thickness) at (0, 0, plate_thickness / 2)
    frame top at (0, 0, plate_thickness)
}

// A cylindrical peg `length` long, its origin at the centre of its bottom face.
part peg(length: length) {
    shape cylinder(diameter: peg_diameter, height: length) at (0, 0, length / 2)
    frame top at (0, 0, length)
}

part peg_30: peg(tall)
part peg_20: peg(20 mm)

// A bar that spans two pegs of a column, with a knob on top to pick it up by: its body
// is the union of the two shapes.
part bridge {
    shape box(12 mm, row + 16 mm, 5 mm) at (0, 0, 2.5 mm)
    shape cylinder(diameter: 10 mm, height: 10 mm) at (0, 0, 10 mm)
}

// Tools and grasps

// A small parallel gripper with narrow jaws, for parts up to 30 mm across. The palm
// sits right on the mount face (length = depth + palm height), and the gripper is
// turned a quarter turn on the flange, so its jaws close along the flange's y axis.
tool small_jaw: parallel_gripper {
    palm box(60 mm, 40 mm, 30 mm)
    finger box(4 mm, 10 mm, 40 mm)
    depth 30 mm
    opening 0 mm .. 30 mm
    length 60 mm
    mount at (0, 0, 0) rot 90 deg
}

// Fingers on the -x and +x sides, high up (80 % of the part's height), so they stay
// clear of the plate. Only for the pegs and the bridge: the plate is far wider than the
// jaws open.
grasp side_pinch: pinch(x) {
    tool small_jaw
    contact 80 %
    approach -z
    distance 15 mm
    clearance 2 mm
    cost 1
    parts peg_30, peg_20, bridge
}

// Pressing down on the top face: the only grasp for the plate, and a fallback for the
// others.
grasp press_down: top {
    tool press
    contact 100 %
    approach -z
    distance 15 mm
    cost 10
    fallback
}

// The cell

cell peg_station {
    robot kr5_sixx at (0, 0, 0)
    grasps side_pinch, press_down
    table box(900 mm, 900 mm, 25 mm) at (300 mm, 0, -12.5 mm)
    // The stop the plate is pushed against: 1 mm from its -x edge (at x = 370 mm).
    fixture "stop", box(10 mm, 80 mm, 20 mm) at (364 mm, 0, 10 mm)
    feeder at (300 mm, -300 mm, 0)
}

// The assembly

assembly peg_board in peg_station at (430 mm, 0, 0) {
    step "plate" {
        plate: fixture_plate at (0, 0, 0)
    }
    // Tall pegs in the outer columns, short ones in the middle.
    step "pegs" {
        p1: peg_30 at (-column, -row / 2, plate_thickness)
        p2: peg_30 at (-column, row / 2, plate_thickness)
        p3: peg_20 at (0, -row / 2, plate_thickness)
        p4: peg_20 at (0, row / 2, plate_thickness)
        p5: peg_30 at (column, -row / 2, plate_thickness)
        p6: peg_30 at (column, row / 2, plate_thickness)
    }
    // Each on the tops of a pair of tall pegs.
    step "bridges" {
        b1: bridge at (-column, 0, plate_thickness + tall)
        b2: bridge at (column, 0, plate_thickness + tall)
    }
}

plan {
    sequencer exact(budget: 2 s)
    objective fallbacks, cost, travel
    motion rrt_connect(range: 0.3 rad, resolution: 0.01 rad, timeout: 2 s, seed: 1)
}
