// A pinch along z: grippers close horizontally, so the axis is `x` or `y`.
use std::tools::pg70

grasp pinch_z: pinch(z) {
    tool pg70
}
