//! Generated `.asm` sources of any size, for benchmarks and scaling tests.

use std::fmt::Write;

/// A stack of square layers of 2x2 bricks in the standard workbench cell, one step per
/// layer, with about `parts` parts (rounded up to whole layers of at most 25 x 25).
pub fn brick_stack(parts: usize) -> String {
    let side = ((parts as f64).sqrt().ceil() as usize).clamp(1, 25);
    let per_layer = side * side;
    let layers = parts.div_ceil(per_layer).max(1);
    let mut out = String::with_capacity(parts * 48 + 512);
    out.push_str("use std::lego::brick_2x2\nuse std::cells::workbench\n\n");
    out.push_str("assembly stack in workbench at (450 mm, 0, 0) {\n    grid (1 stud, 1 stud, 1 plate)\n");
    let mut placed = 0;
    for layer in 0..layers {
        let _ = writeln!(out, "    step \"layer {}\" {{", layer + 1);
        for i in 0..side {
            for j in 0..side {
                if placed == parts {
                    break;
                }
                let x = 2 * i as i64 - side as i64 + 1;
                let y = 2 * j as i64 - side as i64 + 1;
                let _ = writeln!(out, "        b{placed}: brick_2x2 at ({x}, {y}) level {}", 3 * layer);
                placed += 1;
            }
        }
        out.push_str("    }\n");
    }
    out.push_str("}\n");
    out
}
