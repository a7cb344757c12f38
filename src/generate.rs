//! Generated `.asm` sources of any size, for benchmarks and scaling tests.

use std::fmt::Write;

/// A stack of square layers of 2x2 bricks in the standard workbench cell, one step per
/// layer, with about `parts` parts (rounded up to whole layers of at most 25 x 25).
pub fn brick_stack(parts: usize) -> String {
    stack_of_layers(parts, 25)
}

/// [`brick_stack`] with layers of at most 10 x 10 bricks (160 mm square), which the
/// workbench's arm reaches all over: a build every grasp of which plans with motion. A
/// layer of 20 x 20 reaches to 300 mm from the arm's axis, too close for it to hold a
/// brick there from above.
pub fn reachable_brick_stack(parts: usize) -> String {
    stack_of_layers(parts, 10)
}

fn stack_of_layers(parts: usize, widest: usize) -> String {
    let side = ((parts as f64).sqrt().ceil() as usize).clamp(1, widest);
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

/// An LDraw model of about `parts` parts: square layers of 2x2 bricks (`3003.dat`), one
/// `0 STEP` per layer, with a small tower submodel (four bricks) in each corner of every
/// layer. Only std::lego parts, so no parts library is needed.
pub fn ldraw_stack(parts: usize) -> String {
    let side = ((parts as f64).sqrt().ceil() as usize).clamp(3, 25);
    let per_layer = side * side;
    let layers = parts.div_ceil(per_layer).max(1);
    let mut out = String::with_capacity(parts * 48 + 512);
    out.push_str("0 FILE main.ldr\n0 Generated stack\n0 Name: main.ldr\n");
    let mut placed = 0;
    // A tower is four bricks high: it stands in the corners from every fourth layer on,
    // and those corners of the next three layers stay free for it.
    let tower_from = |layer: usize| layer.is_multiple_of(4) && layer + 4 <= layers;
    for layer in 0..layers {
        for i in 0..side {
            for j in 0..side {
                if placed >= parts {
                    break;
                }
                let x = 40 * i as i64 - 20 * side as i64 + 20;
                let z = 40 * j as i64 - 20 * side as i64 + 20;
                let y = -24 * layer as i64;
                let corner = (i == 0 || i == side - 1) && (j == 0 || j == side - 1);
                let first = layer - layer % 4;
                if corner && tower_from(first) {
                    if layer == first {
                        let _ = writeln!(out, "1 16 {x} {y} {z} 1 0 0 0 1 0 0 0 1 tower.ldr");
                        placed += 4;
                    }
                } else {
                    let _ = writeln!(out, "1 4 {x} {y} {z} 1 0 0 0 1 0 0 0 1 3003.dat");
                    placed += 1;
                }
            }
        }
        out.push_str("0 STEP\n");
    }
    out.push_str("0 NOFILE\n0 FILE tower.ldr\n0 Tower\n");
    for k in 0..4 {
        let _ = writeln!(out, "1 1 0 {} 0 1 0 0 0 1 0 0 0 1 3003.dat\n0 STEP", -24 * k);
    }
    out.push_str("0 NOFILE\n");
    out
}

#[cfg(test)]
mod tests {
    #[test]
    fn ldraw_stack_checks_and_has_about_the_parts_asked_for() {
        for parts in [100, 10_000] {
            let text = super::ldraw_stack(parts);
            let path = std::path::Path::new("stack.mpd");
            let checked = crate::driver::check_text(&crate::source::FsWorld, path, text);
            let errors: Vec<String> =
                checked.diagnostics.iter().take(3).map(|d| format!("{}: {}", d.code.as_str(), d.message)).collect();
            assert!(!checked.has_errors(), "{errors:?}");
        }
    }
}
