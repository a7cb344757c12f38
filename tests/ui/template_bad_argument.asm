// A part made from the std::lego `brick` template with zero studs along x. The
// argument `0` in this file is the mistake; the user cannot change std::lego.
use std::lego::brick

part sliver: brick(0, 2)
