// A grasp whose approach direction is the zero vector, which has no direction.
use std::tools::pg70

grasp side: pinch(x) {
    tool pg70
    approach (0, 0, 0)
}
