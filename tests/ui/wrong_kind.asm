// A grasp whose `tool` names a part: the user meant the gripper, but typed the name
// of the brick it should pick up.
use std::lego::brick_2x4

grasp hold: pinch(y) {
    tool brick_2x4
}
