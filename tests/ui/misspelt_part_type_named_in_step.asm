// An instance with a misspelt part type, declared in the assembly and then named in a
// step and in a `before`. Only the misspelling should be reported: `a` is declared,
// so "no part `a`" afterwards would be a follow-on error.
use std::lego::{brick_2x4, plate_2x4}

assembly pair {
    a: brik_2x4 at (0, 0, 9.6 mm)
    b: plate_2x4 at (0, 0, 0)
    step {
        b
    }
    step {
        a
    }
    b before a
}
