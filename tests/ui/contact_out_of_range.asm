// A pinch whose contact height is 150 % of the part: the fingers would close above
// it. Fractions lie between 0 % and 100 %.
use std::tools::pg70

grasp high_pinch: pinch(x) {
    tool pg70
    contact 150 %
}
