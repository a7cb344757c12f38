// An instance that passes arguments to a template on the spot; a part type must be
// declared first, and the instance names it.
use std::lego::brick

assembly row {
    step {
        a: brick(4, 2) at (0, 0, 0)
    }
}
