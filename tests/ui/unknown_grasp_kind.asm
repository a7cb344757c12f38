// A grasp kind that does not exist (`suction`): grasps are `pinch(x)`, `pinch(y)` and
// `top`.
use std::tools::press

grasp vacuum: suction {
    tool press
}
