// Shared by the UI tests: a two-joint arm (aux/arm.urdf) and cells that use it, so
// the tests do not depend on the standard library's robot.

use std::grasps::{pinch_x, pinch_y, top}

robot arm {
    urdf "arm.urdf"
    flange "flange"
    home [0 deg, 45 deg]
}

// All three standard grasps.
cell bench {
    robot arm at (0, 0, 0)
    grasps pinch_x, pinch_y, top
    feeder at (250 mm, -300 mm, 0)
}

// Only the two pinches of the PG70-like gripper, which opens 58.2 mm.
cell pinch_only {
    robot arm at (0, 0, 0)
    grasps pinch_x, pinch_y
    feeder at (250 mm, -300 mm, 0)
}
