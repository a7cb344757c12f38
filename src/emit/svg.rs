//! `asmc render`: the build as SVG, top-down like the reference design's figure. One
//! panel per action: the parts placed so far outlined, the current part highlighted, the
//! grasp's contact line drawn, fallback grasps marked in red.

use std::fmt::Write;

use nalgebra::Point3;

use crate::geometry::Geometry;
use crate::model::{AssemblyId, Model};
use crate::sequence::Sequence;

const PANEL: f64 = 220.0;
const MARGIN: f64 = 14.0;
const TITLE: f64 = 18.0;
const COLUMNS: usize = 4;

/// A footprint polygon (x, y) in metres, in the frame of its assembly.
fn footprint(geometry: &Geometry, assembly: AssemblyId, instance: usize, model: &Model) -> Vec<(f64, f64)> {
    let Some(geo) = geometry.get(assembly) else { return Vec::new() };
    let b = geo.parts[instance].local_bounds;
    let pose = model.assembly(assembly).instances[instance].pose;
    [(b.min.x, b.min.y), (b.max.x, b.min.y), (b.max.x, b.max.y), (b.min.x, b.max.y)]
        .iter()
        .map(|&(x, y)| {
            let p = pose * Point3::new(x, y, b.min.z);
            (p.x, p.y)
        })
        .collect()
}

pub fn render(model: &Model, geometry: &Geometry, sequence: &Sequence) -> String {
    // Panels in build order: each subassembly's actions before the action placing it.
    let mut panels: Vec<(AssemblyId, usize)> = Vec::new();
    if let Some(root) = model.root {
        collect(model, sequence, root, &mut panels);
    }
    let rows = panels.len().div_ceil(COLUMNS).max(1);
    let width = COLUMNS as f64 * PANEL;
    let height = rows as f64 * (PANEL + TITLE);
    let mut out = String::new();
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" viewBox="0 0 {width} {height}" font-family="Helvetica, Arial, sans-serif" font-size="11">"#
    );
    let _ = writeln!(out, r##"<rect width="100%" height="100%" fill="#ffffff"/>"##);
    for (k, &(assembly, step_index)) in panels.iter().enumerate() {
        let Some(plan) = sequence.get(assembly) else { continue };
        let action = &plan.actions[step_index];
        let asm = model.assembly(assembly);
        let ox = (k % COLUMNS) as f64 * PANEL;
        let oy = (k / COLUMNS) as f64 * (PANEL + TITLE);
        // The panel's scale fits the whole (sub)assembly, so panels of one assembly align.
        let all: Vec<(f64, f64)> =
            (0..asm.instances.len()).flat_map(|i| footprint(geometry, assembly, i, model)).collect();
        let (min_x, max_x) =
            all.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| (lo.min(p.0), hi.max(p.0)));
        let (min_y, max_y) =
            all.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| (lo.min(p.1), hi.max(p.1)));
        let span = (max_x - min_x).max(max_y - min_y).max(1e-3);
        let scale = (PANEL - 2.0 * MARGIN) / span;
        let map = |x: f64, y: f64| (ox + MARGIN + (x - min_x) * scale, oy + TITLE + MARGIN + (max_y - y) * scale);
        let polygon = |points: &[(f64, f64)]| {
            points.iter().map(|&(x, y)| map(x, y)).map(|(x, y)| format!("{x:.1},{y:.1}")).collect::<Vec<_>>().join(" ")
        };
        let grasp = model.grasp(action.grasp);
        let instance = &asm.instances[action.instance];
        let title = format!("{}. {} ({})", k + 1, instance.name, grasp.name.rsplit("::").next().unwrap_or(&grasp.name));
        let _ = writeln!(
            out,
            r##"<g><rect x="{:.1}" y="{:.1}" width="{:.1}" height="{:.1}" fill="none" stroke="#dddddd"/>"##,
            ox + 2.0,
            oy + 2.0,
            PANEL - 4.0,
            PANEL + TITLE - 4.0
        );
        let colour = if action.fallback { "#c0392b" } else { "#222222" };
        let _ = writeln!(
            out,
            r#"<text x="{:.1}" y="{:.1}" fill="{colour}">{}</text>"#,
            ox + 8.0,
            oy + 15.0,
            escape(&title)
        );
        for earlier in &plan.actions[..step_index] {
            let points = footprint(geometry, assembly, earlier.instance, model);
            let _ = writeln!(
                out,
                r##"<polygon points="{}" fill="#f2f2f2" stroke="#555555" stroke-width="1"/>"##,
                polygon(&points)
            );
        }
        let current = footprint(geometry, assembly, action.instance, model);
        let fill = if action.fallback { "#f5b7b1" } else { "#aed6f1" };
        let _ = writeln!(
            out,
            r##"<polygon points="{}" fill="{fill}" stroke="#1b4f72" stroke-width="2"/>"##,
            polygon(&current)
        );
        let option = geometry
            .get(assembly)
            .and_then(|g| g.parts[action.instance].grasps.iter().find(|o| o.grasp == action.grasp));
        if let Some(option) = option {
            match option.contacts.as_slice() {
                [a, b] => {
                    let (x1, y1) = map(a.x, a.y);
                    let (x2, y2) = map(b.x, b.y);
                    let _ = writeln!(
                        out,
                        r##"<line x1="{x1:.1}" y1="{y1:.1}" x2="{x2:.1}" y2="{y2:.1}" stroke="#ffffff" stroke-width="3"/>"##
                    );
                    let _ = writeln!(
                        out,
                        r##"<line x1="{x1:.1}" y1="{y1:.1}" x2="{x2:.1}" y2="{y2:.1}" stroke="#000000" stroke-width="1"/>"##
                    );
                }
                [a] => {
                    let (x, y) = map(a.x, a.y);
                    let _ =
                        writeln!(out, r##"<circle cx="{x:.1}" cy="{y:.1}" r="4" fill="#ffffff" stroke="#000000"/>"##);
                }
                _ => {}
            }
        }
        if action.fallback {
            let _ = writeln!(
                out,
                r##"<text x="{:.1}" y="{:.1}" fill="#c0392b" font-weight="bold">fallback</text>"##,
                ox + 8.0,
                oy + PANEL + TITLE - 10.0
            );
        }
        let _ = writeln!(out, "</g>");
    }
    let _ = writeln!(out, "</svg>");
    out
}

fn collect(model: &Model, sequence: &Sequence, assembly: AssemblyId, panels: &mut Vec<(AssemblyId, usize)>) {
    let Some(plan) = sequence.get(assembly) else { return };
    for (k, action) in plan.actions.iter().enumerate() {
        if let crate::model::InstanceKind::Subassembly(s) = model.assembly(assembly).instances[action.instance].kind {
            collect(model, sequence, s, panels);
        }
        panels.push((assembly, k));
    }
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}
