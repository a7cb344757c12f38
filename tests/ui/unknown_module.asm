// A misspelt standard-library module. The help suggests `std::lego`; nothing else in
// the file is reported, although `brick_2x4` cannot be found.
use std::legoo::brick_2x4

part red_brick: brick_2x4 {
    ldraw "3001"
}
