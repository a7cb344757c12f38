//! Lowered LDraw as `.asm` text: what `asmc import` writes, and what `compile` reads
//! when given an LDraw file. Each instance line and assembly header remembers the LDraw
//! line it came from, so that diagnostics and plans point at the LDraw file.

use std::fmt::Write;
use std::ops::Range;

use nalgebra::Vector3;

use super::lower::{Lowered, PartDef, Target};
use crate::pose::{length_text as mm, pose_text as pose};
use crate::source::Span;

/// Where the text goes: a module others import, or a file compiled on its own.
pub enum Mode<'a> {
    /// `use ldraw "..."`: no cell, no root.
    Module,
    /// Standalone: the main model placed in `cell` at `x` metres from the robot.
    Standalone { cell: &'a str, cell_module: &'a str, x: f64 },
}

/// How the text begins: a file that begins so was made from an LDraw model, and its
/// `ldraw_NUMBER` parts are in the LDraw parts' own frames (turned +z up).
pub const IMPORTED: &str = "// Imported from the LDraw file `";

pub struct Written {
    pub text: String,
    /// Byte ranges of the text and the LDraw lines they stand for.
    pub origins: Vec<(Range<usize>, Span)>,
}

/// Lengths in millimetres with at most 6 decimals, trailing zeros dropped.
/// `at (x, y, z) rot (0, pitch, yaw)`: a frame at `origin` whose +z is `axis` (unit).
/// A connector is round about its axis, so no roll is needed.
fn connector_pose(origin: &Vector3<f64>, axis: &Vector3<f64>) -> String {
    let pitch = axis.z.clamp(-1.0, 1.0).acos().to_degrees();
    let yaw = if axis.x.abs() < 1e-9 && axis.y.abs() < 1e-9 { 0.0 } else { axis.y.atan2(axis.x).to_degrees() };
    let at = format!("at ({}, {}, {})", mm(origin.x), mm(origin.y), mm(origin.z));
    if pitch.abs() < 1e-6 { at } else { format!("{at} rot (0 deg, {} deg, {} deg)", round6(pitch), round6(yaw)) }
}

fn round6(v: f64) -> f64 {
    let r = (v * 1e6).round() / 1e6;
    if r == 0.0 { 0.0 } else { r }
}

/// `box(SIZE) at (CENTRE)` for the box from `min` to `max` (metres).
fn box_at(min: &Vector3<f64>, max: &Vector3<f64>) -> String {
    let size: Vector3<f64> = max - min;
    let centre: Vector3<f64> = (min + max) / 2.0;
    format!(
        "box({}, {}, {}) at ({}, {}, {})",
        mm(size.x.max(1e-6)),
        mm(size.y.max(1e-6)),
        mm(size.z.max(1e-6)),
        mm(centre.x),
        mm(centre.y),
        mm(centre.z)
    )
}

pub fn write(lowered: &Lowered, source_name: &str, mode: &Mode) -> Written {
    let mut text = String::new();
    let mut origins = Vec::new();
    let _ = writeln!(text, "{IMPORTED}{source_name}` by `asmc import`.");
    let _ = writeln!(text, "// Each LDraw file is an assembly with its own steps; a submodel is placed as one unit.");
    let _ = writeln!(text, "// Positions are in the assembly's frame: +z up, the lowest part on z = 0.");
    text.push('\n');
    let mut std_names: Vec<&str> = lowered
        .parts
        .iter()
        .filter_map(|p| if let PartDef::Std { name } = p { Some(name.as_str()) } else { None })
        .collect();
    std_names.sort_unstable();
    match std_names.as_slice() {
        [] => {}
        [one] => {
            let _ = writeln!(text, "use std::lego::{one}");
        }
        many => {
            let _ = writeln!(text, "use std::lego::{{{}}}", many.join(", "));
        }
    }
    if let Mode::Standalone { cell, cell_module, .. } = mode {
        let _ = writeln!(text, "use {cell_module}::{cell}");
    }
    for part in &lowered.parts {
        let PartDef::Box { name, number, min, max, hull, boxes, connectors, title, span } = part else { continue };
        text.push('\n');
        if let Some(title) = title {
            let _ = writeln!(text, "// {}", title.replace(['\r', '\n'], " "));
        }
        let header = text.len();
        let _ = write!(text, "part {name}");
        origins.push((header..text.len(), *span));
        text.push_str(" {\n");
        if let Some(boxes) = boxes {
            for b in boxes {
                let _ = writeln!(text, "    shape {}", box_at(&b.min, &b.max));
            }
        } else if let Some(points) = hull {
            let points: Vec<String> =
                points.iter().map(|p| format!("({}, {}, {})", mm(p.x), mm(p.y), mm(p.z))).collect();
            let _ = writeln!(text, "    shape hull({})", points.join(", "));
        } else {
            let _ = writeln!(text, "    shape {}", box_at(min, max));
        }
        for c in connectors {
            let _ = writeln!(text, "    connector {}, {} {}", c.kind, c.source, connector_pose(&c.origin, &c.axis));
        }
        let _ = writeln!(text, "    ldraw \"{number}\"");
        text.push_str("}\n");
    }
    let last = lowered.assemblies.len().saturating_sub(1);
    for (k, assembly) in lowered.assemblies.iter().enumerate() {
        text.push('\n');
        let mirrored = if assembly.mirrored { ", mirrored (x → −x)" } else { "" };
        let _ = writeln!(text, "// LDraw file `{}`{mirrored}", assembly.file);
        let header_start = text.len();
        let _ = write!(text, "assembly {}", assembly.name);
        if k == last
            && let Mode::Standalone { cell, x, .. } = mode
        {
            let _ = write!(text, " in {cell} at ({}, 0, 0)", mm(*x));
        }
        origins.push((header_start..text.len(), assembly.span));
        text.push_str(" {\n    contact interlocking\n    hanging group\n");
        // The main model is a scene on the table: an object that stands apart, or a figure
        // drawn in mid-air, is built where it would stand.
        if k == last {
            text.push_str("    floating settle\n");
        }
        for step in &assembly.steps {
            text.push_str("    step {\n");
            for instance in step {
                let type_name = match instance.target {
                    Target::Part(p) => lowered.parts[p].name(),
                    Target::Assembly(a) => lowered.assemblies[a].name.as_str(),
                };
                let start = text.len() + 8;
                let _ = write!(text, "        {}: {type_name} {}", instance.name, pose(&instance.pose));
                origins.push((start..text.len(), instance.span));
                text.push('\n');
            }
            text.push_str("    }\n");
        }
        text.push_str("}\n");
    }
    Written { text, origins }
}
