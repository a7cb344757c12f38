// A two-component position with a unit mistake, followed by `level`. Only the unit is
// wrong: the position has no z, so `level` does not give the height twice.
use std::lego::brick_2x4

assembly single {
    step {
        a: brick_2x4 at (16 mm, 90 deg) level 9.6 mm
    }
}
