// A part based on `brick_2x4`, which is a finished part type, not a template: only
// a part with parameters can be the base of another part.
use std::lego::brick_2x4

part red_brick: brick_2x4 {
    ldraw "3001"
}
