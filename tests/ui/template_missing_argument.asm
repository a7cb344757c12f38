// A part made from the `brick` template with only one of its two required
// arguments (`nx` and `ny`; `height` has a default).
use std::lego::brick

part brick_1x6_long: brick(6) {
    ldraw "3009"
}
