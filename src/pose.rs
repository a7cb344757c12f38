//! Poses, and geometric facts every stage shares: a leaf module, so that the robot
//! loader, the LDraw front end and the model can all use them without depending on one
//! another.

use std::fmt::Write;

use nalgebra::Isometry3;

/// A rigid transform, named `parent_T_child` where it is stored (see `model`).
pub type Pose = Isometry3<f64>;

/// The largest length, in metres, anywhere in a model: sizes, positions, distances. A
/// LEGO cell is a few metres across; beyond 1 km the value is surely a wrong unit, and
/// far enough out (1e300 mm) arithmetic on it overflows.
pub const MAX_LENGTH: f64 = 1000.0;

/// Whether points span a solid: not all on one plane (within a micrometre).
pub fn spans_volume(points: &[nalgebra::Point3<f64>]) -> bool {
    let Some(first) = points.first() else { return false };
    let far = |from: &dyn Fn(&nalgebra::Point3<f64>) -> f64| {
        points.iter().map(|p| (from(p), *p)).max_by(|a, b| a.0.total_cmp(&b.0))
    };
    let Some((d1, second)) = far(&|p| (p - first).norm()) else { return false };
    if d1 < 1e-6 {
        return false;
    }
    let axis = (second - first) / d1;
    let Some((d2, third)) = far(&|p| (p - first).cross(&axis).norm()) else { return false };
    if d2 < 1e-6 {
        return false;
    }
    let normal = (second - first).cross(&(third - first)).normalize();
    far(&|p| (p - first).dot(&normal).abs()).is_some_and(|(d3, _)| d3 >= 1e-6)
}

/// A length in metres as `.asm` millimetres, at most 6 decimals, trailing zeros dropped.
pub fn length_text(v: f64) -> String {
    let text = format!("{:.6}", v * 1000.0);
    let text = text.trim_end_matches('0').trim_end_matches('.');
    let text = if text == "-0" { "0" } else { text };
    format!("{text} mm")
}

fn degrees_text(v: f64) -> String {
    let text = format!("{:.9}", v.to_degrees());
    let text = text.trim_end_matches('0').trim_end_matches('.');
    let text = if text == "-0" { "0" } else { text };
    format!("{text} deg")
}

/// A pose as `.asm` text: `at (x, y, z)`, then `rot yaw` or `rot (roll, pitch, yaw)`.
pub fn pose_text(p: &Pose) -> String {
    let t = p.translation.vector;
    let mut out = format!("at ({}, {}, {})", length_text(t.x), length_text(t.y), length_text(t.z));
    let (roll, pitch, yaw) = p.rotation.euler_angles();
    let small = |a: f64| a.abs() < 1e-12;
    if !(small(roll) && small(pitch) && small(yaw)) {
        if small(roll) && small(pitch) {
            let _ = write!(out, " rot {}", degrees_text(yaw));
        } else {
            let _ = write!(out, " rot ({}, {}, {})", degrees_text(roll), degrees_text(pitch), degrees_text(yaw));
        }
    }
    out
}
