// mode: motion
// A brick 785.5 mm out from the KR5, pressed on from above: the press's flange would be
// 694 mm from the arm's shoulder (`shoulder_pitch`, axis 2, 333 mm up and 105 mm off the
// A1 axis towards the brick), 1.05 times the 661 mm the flange gets from it. Both
// distances are said. (Measured from the A1 axis with the tool's length added as if the
// tool pointed outwards, it used to look within reach: "inverse kinematics finds no arm
// pose", no distance.) motion_assembly_out_of_reach.asm is far beyond.
use std::lego::brick_2x2
use std::robots::kr5_sixx
use std::grasps::top

cell long_bench {
    robot kr5_sixx at (0, 0, 0)
    grasps top
    table box(2 m, 1 m, 20 mm) at (500 mm, 0, -10 mm)
    feeder at (250 mm, -350 mm, 0)
}

assembly reach in long_bench at (785.5 mm, 0, 0) {
    grid (1 stud, 1 stud, 1 plate)
    step {
        brick: brick_2x2 at (0, 0) level 0
    }
}
