// std::tools: end effectors.
//
// A tool's frame (its TCP) has its origin at the tips of the fingers (or the press tip),
// +z pointing out of the tool along the approach; a gripper's fingers close along x.
// `length` runs from the mount face to the tips, and `mount` places the mount face on
// the robot's flange (default: on it, unrotated).

// A parallel gripper modelled on the SCHUNK PG70 with 3.2 mm finger blades: about
// 58 mm between the blades fully open, 186 mm from the flange to the finger tips.
tool pg70: parallel_gripper {
    palm box(157 mm, 83 mm, 93 mm)
    finger box(3.2 mm, 16 mm, 75 mm)
    depth 65 mm
    opening 0 mm .. 58.2 mm
    length 186 mm
    mount at (0, 0, 0)
}

// A slim press tool for the top grasp: pushes a part down into place from above, for
// parts that neither pinch can reach.
tool press: press {
    body cylinder(diameter: 40 mm, height: 100 mm)
    tip cylinder(diameter: 6 mm, height: 60 mm)
    length 186 mm
}
