//! Reading triangle meshes (STL, binary or ASCII) into vertex lists.

use nalgebra::Point3;

/// The vertices of an STL file. Binary and ASCII files are told apart by their size, as
/// some binary files also start with `solid`.
pub fn stl_points(bytes: &[u8]) -> Result<Vec<Point3<f64>>, String> {
    if bytes.len() >= 84 {
        let count = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as usize;
        if count.checked_mul(50).and_then(|n| n.checked_add(84)) == Some(bytes.len()) {
            let mut points = Vec::with_capacity(count * 3);
            for t in 0..count {
                let base = 84 + t * 50 + 12;
                for v in 0..3 {
                    let at = base + v * 12;
                    let f = |k: usize| {
                        let o = at + k * 4;
                        f32::from_le_bytes([bytes[o], bytes[o + 1], bytes[o + 2], bytes[o + 3]]) as f64
                    };
                    points.push(Point3::new(f(0), f(1), f(2)));
                }
            }
            return check(points);
        }
    }
    let text = std::str::from_utf8(bytes).map_err(|_| "not an STL file (neither binary nor ASCII)".to_string())?;
    if !text.trim_start().starts_with("solid") {
        return Err("not an STL file (neither binary nor ASCII)".to_string());
    }
    let mut points = Vec::new();
    for line in text.lines() {
        let mut words = line.split_whitespace();
        if words.next() != Some("vertex") {
            continue;
        }
        let coords: Vec<f64> = words.filter_map(|w| w.parse().ok()).collect();
        match coords.as_slice() {
            [x, y, z] => points.push(Point3::new(*x, *y, *z)),
            _ => return Err(format!("malformed vertex line `{}`", line.trim())),
        }
    }
    check(points)
}

fn check(points: Vec<Point3<f64>>) -> Result<Vec<Point3<f64>>, String> {
    if points.is_empty() {
        return Err("it has no triangles".to_string());
    }
    if points.iter().any(|p| !p.coords.iter().all(|c| c.is_finite())) {
        return Err("it has a vertex that is not a finite number".to_string());
    }
    Ok(points)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_ascii_and_binary() {
        let ascii = "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n";
        assert_eq!(stl_points(ascii.as_bytes()).expect("ascii").len(), 3);
        let mut binary = vec![0u8; 80];
        binary.extend(1u32.to_le_bytes());
        binary.extend([0u8; 12]);
        for v in [[0.0f32, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 2.0, 0.0]] {
            for c in v {
                binary.extend(c.to_le_bytes());
            }
        }
        binary.extend([0u8; 2]);
        let points = stl_points(&binary).expect("binary");
        assert_eq!(points[2], Point3::new(0.0, 2.0, 0.0));
        assert!(stl_points(b"garbage").is_err());
    }
}
