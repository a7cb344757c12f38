// A pinch grasp whose tool is the press tool: a pinch closes two fingers, so it needs
// a `parallel_gripper`. The tool name and the tool's declaration are labelled.
use std::tools::press

grasp squeeze: pinch(x) {
    tool press
    contact 50 %
}
