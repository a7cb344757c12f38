// `top before base`, but `base` is in an earlier step than `top`: steps are built in
// order, so the constraint cannot hold.
use std::lego::{plate_2x4, brick_2x4}

assembly pair {
    step "base" {
        base: plate_2x4 at (0, 0, 0)
    }
    step "top" {
        top: brick_2x4 at (0, 0, 3.2 mm)
    }
    top before base
}
