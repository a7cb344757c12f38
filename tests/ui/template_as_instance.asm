// An instance of the part template `brick` instead of a part type: a template has
// parameters and must be given them in a `part` declaration first.
use std::lego::brick

assembly row {
    step {
        a: brick at (0, 0, 0)
    }
}
