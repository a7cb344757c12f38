//! Reading triangle meshes (STL, binary or ASCII, and Wavefront OBJ) into vertex lists.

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

/// The triangles of a mesh file, three points each: Wavefront OBJ when `path` ends in
/// `.obj`, else STL. COLLADA (`.dae`) is named as unsupported.
pub fn mesh_points(path: &std::path::Path, bytes: &[u8]) -> Result<Vec<Point3<f64>>, String> {
    let extension = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    match extension.as_deref() {
        Some("obj") => obj_points(bytes),
        Some("dae") => Err("it is a COLLADA (.dae) file: asmc reads STL and OBJ meshes".to_string()),
        _ => stl_points(bytes),
    }
}

/// The triangles of a Wavefront OBJ file: each face (`f`) fanned into triangles from its
/// first vertex. Vertex references may be negative (counted from the last vertex) and
/// carry texture and normal indices (`f 1/2/3 ...`), which are ignored.
pub fn obj_points(bytes: &[u8]) -> Result<Vec<Point3<f64>>, String> {
    let text = std::str::from_utf8(bytes).map_err(|_| "not an OBJ file (not text)".to_string())?;
    let mut vertices: Vec<Point3<f64>> = Vec::new();
    let mut points = Vec::new();
    for (number, line) in text.lines().enumerate() {
        let mut words = line.split_whitespace();
        match words.next() {
            Some("v") => {
                let coords: Vec<f64> = words.take(3).filter_map(|w| w.parse().ok()).collect();
                let [x, y, z] = coords.as_slice() else {
                    return Err(format!("line {}: malformed vertex `{}`", number + 1, line.trim()));
                };
                vertices.push(Point3::new(*x, *y, *z));
            }
            Some("f") => {
                let mut corners = Vec::new();
                for word in words {
                    let index: i64 = word
                        .split('/')
                        .next()
                        .and_then(|i| i.parse().ok())
                        .ok_or_else(|| format!("line {}: malformed face `{}`", number + 1, line.trim()))?;
                    let at = if index < 0 { vertices.len() as i64 + index } else { index - 1 };
                    let vertex = usize::try_from(at).ok().and_then(|a| vertices.get(a)).ok_or_else(|| {
                        format!("line {}: face `{}` names a vertex not yet given", number + 1, line.trim())
                    })?;
                    corners.push(*vertex);
                }
                for k in 1..corners.len().saturating_sub(1) {
                    points.extend([corners[0], corners[k], corners[k + 1]]);
                }
            }
            _ => {}
        }
    }
    check(points)
}

/// A convex piece's volume may exceed the solid's by this factor before the mesh is cut.
const CONCAVE_RATIO: f64 = 1.5;
/// At most this many slabs per mesh.
const MAX_SLABS: usize = 16;

/// Point sets whose convex hulls together cover the closed triangle mesh `triangles`
/// (three points per triangle). Its convex hull, unless that is more than
/// `CONCAVE_RATIO` times the solid's volume (a finger with its mounting block, say):
/// then the mesh is cut into equal slabs across its longest axis, each covered by its own
/// hull, with the fewest slabs (2, 4, 8 or 16) that bring the hulls within the ratio.
/// A mesh that is not closed (no sensible volume) keeps its one hull.
pub fn convex_pieces(triangles: &[Point3<f64>]) -> Vec<Vec<Point3<f64>>> {
    let whole = vec![triangles.to_vec()];
    let solid = closed_volume(triangles);
    let hull_volume = |points: &[Point3<f64>]| -> f64 {
        parry3d_f64::shape::SharedShape::convex_hull(points).map_or(0.0, |h| h.mass_properties(1.0).mass())
    };
    let hull = hull_volume(triangles);
    if solid <= 0.0 || solid > hull * (1.0 + 1e-6) || hull <= CONCAVE_RATIO * solid {
        return whole;
    }
    let (mut lo, mut hi) = (triangles[0].coords, triangles[0].coords);
    for p in triangles {
        lo = lo.inf(&p.coords);
        hi = hi.sup(&p.coords);
    }
    let axis = (hi - lo).imax();
    let mut best = whole;
    for slabs in [2usize, 4, 8, MAX_SLABS] {
        let width = (hi[axis] - lo[axis]) / slabs as f64;
        let pieces: Vec<Vec<Point3<f64>>> = (0..slabs)
            .map(|k| {
                let (a, b) = (lo[axis] + width * k as f64, lo[axis] + width * (k + 1) as f64);
                triangles.chunks_exact(3).flat_map(|t| clip_to_slab(t, axis, a, b)).collect::<Vec<_>>()
            })
            .filter(|piece| piece.len() >= 4)
            .collect();
        let total: f64 = pieces.iter().map(|p| hull_volume(p)).sum();
        best = pieces;
        if total <= CONCAVE_RATIO * solid {
            break;
        }
    }
    best
}

/// The volume a closed, consistently wound triangle mesh encloses (0 when it is not
/// closed enough to tell).
fn closed_volume(triangles: &[Point3<f64>]) -> f64 {
    let signed: f64 = triangles.chunks_exact(3).map(|t| t[0].coords.dot(&t[1].coords.cross(&t[2].coords)) / 6.0).sum();
    signed.abs()
}

/// The corners of triangle `t` clipped to `a <= p[axis] <= b`.
fn clip_to_slab(t: &[Point3<f64>], axis: usize, a: f64, b: f64) -> Vec<Point3<f64>> {
    let mut polygon: Vec<Point3<f64>> = t.to_vec();
    for (limit, keep_below) in [(a, false), (b, true)] {
        let inside = |p: &Point3<f64>| if keep_below { p[axis] <= limit } else { p[axis] >= limit };
        let mut out = Vec::with_capacity(polygon.len() + 2);
        for i in 0..polygon.len() {
            let (p, q) = (polygon[i], polygon[(i + 1) % polygon.len()]);
            if inside(&p) {
                out.push(p);
            }
            if inside(&p) != inside(&q) {
                let f = (limit - p[axis]) / (q[axis] - p[axis]);
                out.push(p + (q - p) * f);
            }
        }
        polygon = out;
        if polygon.is_empty() {
            break;
        }
    }
    polygon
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
    fn an_obj_file_is_read_as_triangles() {
        let cube_face =
            b"# a square\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1 4//1\nf -4 -3 -2\n";
        let points = obj_points(cube_face).expect("reads");
        assert_eq!(points.len(), 9, "a quad is two triangles, plus one more");
        assert_eq!(points[5], Point3::new(0.0, 1.0, 0.0));
        assert_eq!(points[8], Point3::new(1.0, 1.0, 0.0));
        assert!(obj_points(b"v 0 0 0\nf 1 2 3\n").expect_err("bad index").contains("not yet given"));
        assert!(mesh_points(std::path::Path::new("x.dae"), b"").expect_err("dae").contains("COLLADA"));
    }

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

    /// The triangles of the box `lo`..`hi`, wound outwards.
    fn box_triangles(lo: [f64; 3], hi: [f64; 3]) -> Vec<Point3<f64>> {
        let c =
            |i: usize| Point3::new([lo[0], hi[0]][i & 1], [lo[1], hi[1]][(i >> 1) & 1], [lo[2], hi[2]][(i >> 2) & 1]);
        let quads = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]];
        quads.iter().flat_map(|q| [c(q[0]), c(q[1]), c(q[2]), c(q[0]), c(q[2]), c(q[3])]).collect()
    }

    fn hull_volume(points: &[Point3<f64>]) -> f64 {
        parry3d_f64::shape::SharedShape::convex_hull(points).expect("hull").mass_properties(1.0).mass()
    }

    #[test]
    fn a_convex_mesh_stays_one_hull() {
        let pieces = convex_pieces(&box_triangles([0.0; 3], [1.0, 2.0, 3.0]));
        assert_eq!(pieces.len(), 1);
        assert!((closed_volume(&box_triangles([0.0; 3], [1.0, 2.0, 3.0])) - 6.0).abs() < 1e-9);
    }

    /// A finger: a thin blade hanging from a block that reaches in past it. One hull
    /// would fill the wedge between the block and the blade's tip.
    #[test]
    fn a_concave_mesh_is_cut_into_slabs_that_still_cover_it() {
        let mut finger = box_triangles([0.0, 0.0, 0.0], [0.04, 0.02, 0.01]);
        finger.extend(box_triangles([0.0, 0.0, 0.01], [0.003, 0.02, 0.1]));
        let pieces = convex_pieces(&finger);
        assert!(pieces.len() > 1, "cut into {} pieces", pieces.len());
        let total: f64 = pieces.iter().map(|p| hull_volume(p)).sum();
        let solid = 0.04 * 0.02 * 0.01 + 0.003 * 0.02 * 0.09;
        assert!(total <= CONCAVE_RATIO * solid, "{total} vs {solid}");
        // Every corner of the mesh lies in some piece's hull.
        let hulls: Vec<_> =
            pieces.iter().map(|p| parry3d_f64::shape::SharedShape::convex_hull(p).expect("hull")).collect();
        for p in &finger {
            let inside = hulls.iter().any(|h| h.distance_to_local_point(p, true) < 1e-9);
            assert!(inside, "{p:?} is not covered");
        }
        // Near the blade's tip the pieces are no wider than the blade.
        let near_tip: Vec<&Vec<Point3<f64>>> = pieces.iter().filter(|p| p.iter().all(|q| q.z > 0.05)).collect();
        assert!(!near_tip.is_empty());
        assert!(near_tip.iter().all(|p| p.iter().all(|q| q.x <= 0.003 + 1e-12)));
    }
}
