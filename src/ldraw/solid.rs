//! A library part's body as a union of a few boxes, for the many parts that neither their
//! bounding box nor their convex hull fits: a wheel holder, whose wheels turn beside its
//! arms under the plate's edge; a bracket; a mudguard over its wheel. The part's faces are
//! marked in a voxel grid, the outside is flood-filled from every side but the bottom, and
//! what is left is merged into boxes, clipped to the part's exact extent.
//!
//! The bottom is left out of the flood on purpose: a brick's hollow underside, open only
//! downwards, then counts as body. Only studs go in there, and they are connection
//! features, not body; a hollow open to a side (a technic hole, the room beside a wheel
//! holder's arm) stays outside.
//!
//! Frame and units are the LDraw part's: LDU, −y up.

use nalgebra::Vector3;

use super::library::Extent;

pub type Triangle = [Vector3<f64>; 3];

/// The finest voxel, LDU: a quarter of a plate's height. Faces on even LDU fall on voxel
/// centres (the grid is offset by half a voxel), so a body is at most 1 LDU (0.4 mm) too
/// big inside its exact extent.
const FINEST: f64 = 2.0;
/// The most voxels a grid may have: a large baseplate is voxelised coarser.
const MAX_CELLS: f64 = 2.0e6;
/// The most boxes a body may have: a body that needs more at one voxel size is tried
/// again at a coarser one.
pub const MAX_BOXES: usize = 48;
/// How many times a body is coarsened before it falls back to its bounding box.
const COARSENINGS: usize = 5;
/// The smallest room that counts, LDU: a cube a finger's blade (3.2 mm) or a stud fits
/// in. A body whose extent has no room this big is its extent (a round plate, a wheel):
/// boxes are for the notches, arms and slopes that leave room for other parts.
const ROOM: f64 = 8.0;

/// The body of a part with faces `faces` and exact extent `extent` as at most
/// [`MAX_BOXES`] boxes, or the extent alone when that many cannot describe it, when they
/// leave no room (`ROOM`) in it, or when it has no faces.
pub fn boxes(faces: &[Triangle], extent: &Extent) -> Vec<Extent> {
    if extent.is_empty() || faces.is_empty() {
        return vec![*extent];
    }
    let size = extent.max - extent.min;
    let volume = (size.x + 2.0 * FINEST) * (size.y + 2.0 * FINEST) * (size.z + 2.0 * FINEST);
    let mut step = FINEST.max((volume / MAX_CELLS).cbrt());
    for _ in 0..COARSENINGS {
        let mut grid = Grid::new(extent, step);
        for face in faces {
            grid.mark(face);
        }
        grid.flood_outside();
        if !grid.has_room((ROOM / step).ceil() as usize) {
            return vec![*extent];
        }
        let best = PERMUTATIONS.iter().map(|order| grid.merge(order, extent)).min_by_key(|b| b.len());
        if let Some(found) = best.filter(|b| b.len() <= MAX_BOXES && !b.is_empty()) {
            return found;
        }
        step *= 1.6;
    }
    vec![*extent]
}

const PERMUTATIONS: [[usize; 3]; 6] = [[0, 1, 2], [0, 2, 1], [1, 0, 2], [1, 2, 0], [2, 0, 1], [2, 1, 0]];

const EMPTY: u8 = 0;
const SURFACE: u8 = 1;
const OUTSIDE: u8 = 2;

/// A voxel grid over an extent, with one voxel of margin on every side.
struct Grid {
    origin: Vector3<f64>,
    step: f64,
    dims: [usize; 3],
    cells: Vec<u8>,
}

impl Grid {
    fn new(extent: &Extent, step: f64) -> Grid {
        // Voxel i's centre is at min + (i − 1)·step: voxel 0 is margin, and a face at the
        // extent's edge is in the middle of voxel 1.
        let origin = extent.min.add_scalar(-1.5 * step);
        let size = extent.max - extent.min;
        let dims = [0, 1, 2].map(|a| (size[a] / step).ceil() as usize + 3);
        Grid { origin, step, dims, cells: vec![EMPTY; dims[0] * dims[1] * dims[2]] }
    }

    fn index(&self, c: [usize; 3]) -> usize {
        (c[2] * self.dims[1] + c[1]) * self.dims[0] + c[0]
    }

    /// Marks every voxel the triangle touches (closed boxes, so no path of face-sharing
    /// voxels crosses a closed surface unmarked).
    fn mark(&mut self, face: &Triangle) {
        let low = face[0].inf(&face[1]).inf(&face[2]);
        let high = face[0].sup(&face[1]).sup(&face[2]);
        let cell =
            |v: f64, a: usize| (((v - self.origin[a]) / self.step).floor().max(0.0) as usize).min(self.dims[a] - 1);
        let from = [0, 1, 2].map(|a| cell(low[a], a));
        let to = [0, 1, 2].map(|a| cell(high[a], a));
        let half = self.step / 2.0 * (1.0 + 1e-9);
        for z in from[2]..=to[2] {
            for y in from[1]..=to[1] {
                for x in from[0]..=to[0] {
                    let centre = self.origin + Vector3::new(x as f64 + 0.5, y as f64 + 0.5, z as f64 + 0.5) * self.step;
                    if touches(face, &centre, half) {
                        let i = self.index([x, y, z]);
                        self.cells[i] = SURFACE;
                    }
                }
            }
        }
    }

    /// Marks as outside every empty voxel reached from the margin, except through the
    /// bottom margin (the layer of highest y), which is a wall.
    fn flood_outside(&mut self) {
        let [nx, ny, nz] = self.dims;
        let bottom = ny - 1;
        let mut stack = Vec::new();
        for z in 0..nz {
            for y in 0..bottom {
                for x in 0..nx {
                    let margin = x == 0 || x == nx - 1 || y == 0 || z == 0 || z == nz - 1;
                    let i = self.index([x, y, z]);
                    if margin && self.cells[i] == EMPTY {
                        self.cells[i] = OUTSIDE;
                        stack.push([x, y, z]);
                    }
                }
            }
        }
        while let Some(c) = stack.pop() {
            for (axis, delta) in [(0, -1), (0, 1), (1, -1), (1, 1), (2, -1), (2, 1)] {
                let Some(v) = c[axis].checked_add_signed(delta) else { continue };
                let limit = if axis == 1 { bottom } else { self.dims[axis] };
                if v >= limit {
                    continue;
                }
                let mut next = c;
                next[axis] = v;
                let i = self.index(next);
                if self.cells[i] == EMPTY {
                    self.cells[i] = OUTSIDE;
                    stack.push(next);
                }
            }
        }
    }

    /// Whether some cube of `side` voxels inside the extent (the margin left out) is all
    /// outside the body, by a summed-volume table.
    fn has_room(&self, side: usize) -> bool {
        let [nx, ny, nz] = self.dims;
        // The table has one more entry per axis: sums[x][y][z] counts the free voxels
        // below (x, y, z), margin voxels not free.
        let at = |x: usize, y: usize, z: usize| (z * (ny + 1) + y) * (nx + 1) + x;
        let mut sums = vec![0i64; (nx + 1) * (ny + 1) * (nz + 1)];
        for z in 0..nz {
            for y in 0..ny {
                for x in 0..nx {
                    let inner = x > 0 && y > 0 && z > 0 && x + 1 < nx && y + 1 < ny && z + 1 < nz;
                    let free = i64::from(inner && self.cells[self.index([x, y, z])] == OUTSIDE);
                    sums[at(x + 1, y + 1, z + 1)] =
                        free + sums[at(x, y + 1, z + 1)] + sums[at(x + 1, y, z + 1)] + sums[at(x + 1, y + 1, z)]
                            - sums[at(x, y, z + 1)]
                            - sums[at(x, y + 1, z)]
                            - sums[at(x + 1, y, z)]
                            + sums[at(x, y, z)];
                }
            }
        }
        let full = (side * side * side) as i64;
        let s = side;
        (s..=nz).any(|z| {
            (s..=ny).any(|y| {
                (s..=nx).any(|x| {
                    let count =
                        sums[at(x, y, z)] - sums[at(x - s, y, z)] - sums[at(x, y - s, z)] - sums[at(x, y, z - s)]
                            + sums[at(x - s, y - s, z)]
                            + sums[at(x - s, y, z - s)]
                            + sums[at(x, y - s, z - s)]
                            - sums[at(x - s, y - s, z - s)];
                    count == full
                })
            })
        })
    }

    fn solid(&self, c: [usize; 3]) -> bool {
        c[1] < self.dims[1] - 1 && self.cells[self.index(c)] != OUTSIDE
    }

    /// The solid voxels as boxes, each grown greedily along `order[0]`, then `order[1]`,
    /// then `order[2]`, clipped to `extent`.
    fn merge(&self, order: &[usize; 3], extent: &Extent) -> Vec<Extent> {
        let mut used = vec![false; self.cells.len()];
        let free = |c: [usize; 3], used: &[bool]| self.solid(c) && !used[self.index(c)];
        let mut out = Vec::new();
        let [a, b, c] = *order;
        let mut at = [0usize; 3];
        for k in 0..self.dims[c] {
            for j in 0..self.dims[b] {
                for i in 0..self.dims[a] {
                    at[a] = i;
                    at[b] = j;
                    at[c] = k;
                    if !free(at, &used) {
                        continue;
                    }
                    let mut end = at;
                    // Along the first axis, voxel by voxel; then whole rows; then slabs.
                    while end[a] + 1 < self.dims[a] && free(with(end, a, end[a] + 1), &used) {
                        end[a] += 1;
                    }
                    while end[b] + 1 < self.dims[b] && self.region_free(at, with(end, b, end[b] + 1), b, &used) {
                        end[b] += 1;
                    }
                    while end[c] + 1 < self.dims[c] && self.region_free(at, with(end, c, end[c] + 1), c, &used) {
                        end[c] += 1;
                    }
                    for z in at[2]..=end[2] {
                        for y in at[1]..=end[1] {
                            for x in at[0]..=end[0] {
                                let i = self.index([x, y, z]);
                                used[i] = true;
                            }
                        }
                    }
                    let low = self.origin + Vector3::new(at[0] as f64, at[1] as f64, at[2] as f64) * self.step;
                    let high = self.origin
                        + Vector3::new(end[0] as f64 + 1.0, end[1] as f64 + 1.0, end[2] as f64 + 1.0) * self.step;
                    let clipped = Extent { min: low.sup(&extent.min), max: high.inf(&extent.max) };
                    if (0..3).all(|d| clipped.min[d] < clipped.max[d]) {
                        out.push(clipped);
                    }
                }
            }
        }
        out
    }

    /// Whether the layer `end[axis]` of the box from `from` to `end` is all free.
    fn region_free(&self, from: [usize; 3], end: [usize; 3], axis: usize, used: &[bool]) -> bool {
        let mut low = from;
        low[axis] = end[axis];
        for z in low[2]..=end[2] {
            for y in low[1]..=end[1] {
                for x in low[0]..=end[0] {
                    if !self.solid([x, y, z]) || used[self.index([x, y, z])] {
                        return false;
                    }
                }
            }
        }
        true
    }
}

fn with(mut c: [usize; 3], axis: usize, value: usize) -> [usize; 3] {
    c[axis] = value;
    c
}

/// Whether a triangle touches the closed cube of half-size `half` at `centre`, by the
/// separating axis test (the cube's axes, the triangle's normal, and the nine crosses of
/// their edges).
fn touches(face: &Triangle, centre: &Vector3<f64>, half: f64) -> bool {
    let v = face.map(|p| p - centre);
    let edges = [v[1] - v[0], v[2] - v[1], v[0] - v[2]];
    let separates = |axis: Vector3<f64>| {
        if axis.norm_squared() < 1e-18 {
            return false;
        }
        let p = v.map(|p| p.dot(&axis));
        let r = half * (axis.x.abs() + axis.y.abs() + axis.z.abs());
        p[0].min(p[1]).min(p[2]) > r || p[0].max(p[1]).max(p[2]) < -r
    };
    let units = [Vector3::x(), Vector3::y(), Vector3::z()];
    if units.iter().any(|u| separates(*u)) || separates(edges[0].cross(&edges[1])) {
        return false;
    }
    !units.iter().any(|u| edges.iter().any(|e| separates(u.cross(e))))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn quad(a: [f64; 3], b: [f64; 3], c: [f64; 3], d: [f64; 3]) -> [Triangle; 2] {
        let [a, b, c, d] = [a, b, c, d].map(Vector3::from);
        [[a, b, c], [a, c, d]]
    }

    /// The six faces of the box from `low` to `high`, or five without the bottom (+y).
    fn cuboid(low: [f64; 3], high: [f64; 3], bottom: bool) -> Vec<Triangle> {
        let [x0, y0, z0] = low;
        let [x1, y1, z1] = high;
        let mut faces = Vec::new();
        faces.extend(quad([x0, y0, z0], [x1, y0, z0], [x1, y0, z1], [x0, y0, z1]));
        if bottom {
            faces.extend(quad([x0, y1, z0], [x1, y1, z0], [x1, y1, z1], [x0, y1, z1]));
        }
        faces.extend(quad([x0, y0, z0], [x1, y0, z0], [x1, y1, z0], [x0, y1, z0]));
        faces.extend(quad([x0, y0, z1], [x1, y0, z1], [x1, y1, z1], [x0, y1, z1]));
        faces.extend(quad([x0, y0, z0], [x0, y1, z0], [x0, y1, z1], [x0, y0, z1]));
        faces.extend(quad([x1, y0, z0], [x1, y1, z0], [x1, y1, z1], [x1, y0, z1]));
        faces
    }

    fn extent_of(faces: &[Triangle]) -> Extent {
        let mut e = Extent::EMPTY;
        faces.iter().flatten().for_each(|p| e.add_point(p));
        e
    }

    fn volume(boxes: &[Extent]) -> f64 {
        boxes.iter().map(|b| (b.max - b.min).product()).sum()
    }

    #[test]
    fn a_closed_box_is_one_box() {
        let faces = cuboid([-20.0, 0.0, -10.0], [20.0, 24.0, 10.0], true);
        let found = boxes(&faces, &extent_of(&faces));
        assert_eq!(found, vec![extent_of(&faces)]);
    }

    #[test]
    fn a_hollow_open_only_below_is_body() {
        // A brick's shell: walls and top, open at the bottom.
        let faces = cuboid([-20.0, 0.0, -10.0], [20.0, 24.0, 10.0], false);
        let found = boxes(&faces, &extent_of(&faces));
        assert_eq!(found.len(), 1, "{found:?}");
    }

    #[test]
    fn an_l_shape_keeps_its_notch() {
        // A bracket: a plate with a wall going down at one end, as two closed boxes.
        let mut faces = cuboid([0.0, 0.0, 0.0], [40.0, 8.0, 20.0], true);
        faces.extend(cuboid([0.0, 8.0, 0.0], [8.0, 40.0, 20.0], true));
        let extent = extent_of(&faces);
        let found = boxes(&faces, &extent);
        let full = (extent.max - extent.min).product();
        let exact = 40.0 * 8.0 * 20.0 + 8.0 * 32.0 * 20.0;
        let v = volume(&found);
        assert!(v < 0.5 * full, "the notch is outside: {v} of {full}");
        assert!(v >= exact && v < exact * 1.3, "{v} against {exact}: {found:?}");
        // The room beside the wall, under the plate, is free.
        let probe = Vector3::new(30.0, 30.0, 10.0);
        assert!(!found.iter().any(|b| (0..3).all(|a| b.min[a] <= probe[a] && probe[a] <= b.max[a])));
    }

    #[test]
    fn a_hole_through_the_side_stays_open() {
        // Two walls joined by a top: an arch open at both sides (the technic hole of a
        // square section), which must stay outside.
        let mut faces = cuboid([0.0, 0.0, 0.0], [40.0, 8.0, 20.0], true);
        faces.extend(cuboid([0.0, 8.0, 0.0], [8.0, 30.0, 20.0], true));
        faces.extend(cuboid([32.0, 8.0, 0.0], [40.0, 30.0, 20.0], true));
        faces.extend(cuboid([0.0, 30.0, 0.0], [40.0, 38.0, 20.0], true));
        let found = boxes(&faces, &extent_of(&faces));
        let probe = Vector3::new(20.0, 19.0, 10.0);
        assert!(!found.iter().any(|b| (0..3).all(|a| b.min[a] <= probe[a] && probe[a] <= b.max[a])), "{found:?}");
    }

    #[test]
    fn a_round_body_is_a_few_boxes_within_its_extent() {
        // A cylinder of radius 20 along y, 16 faces around.
        let mut faces = Vec::new();
        let n = 16;
        for k in 0..n {
            let t0 = k as f64 / n as f64 * std::f64::consts::TAU;
            let t1 = (k + 1) as f64 / n as f64 * std::f64::consts::TAU;
            let p = |t: f64, y: f64| [20.0 * t.cos(), y, 20.0 * t.sin()];
            faces.extend(quad(p(t0, 0.0), p(t1, 0.0), p(t1, 16.0), p(t0, 16.0)));
            faces.push([Vector3::new(0.0, 0.0, 0.0), Vector3::from(p(t0, 0.0)), Vector3::from(p(t1, 0.0))]);
        }
        let extent = extent_of(&faces);
        // Round, it fills most of its extent: the extent it is.
        assert_eq!(boxes(&faces, &extent), vec![extent]);
        // A wedge (a slope's profile, a triangular prism) fills half: a staircase of
        // boxes within its extent, with the room above the slope free.
        let [a, b, c] = [[0.0, 24.0, 0.0], [40.0, 24.0, 0.0], [0.0, 0.0, 0.0]];
        let far = |p: [f64; 3]| [p[0], p[1], 20.0];
        let mut wedge = vec![[a, b, c].map(Vector3::from), [far(a), far(b), far(c)].map(Vector3::from)];
        for (p, q) in [(a, b), (b, c), (c, a)] {
            wedge.extend(quad(p, q, far(q), far(p)));
        }
        let extent = extent_of(&wedge);
        let found = boxes(&wedge, &extent);
        assert!(found.len() > 1 && found.len() <= MAX_BOXES, "{} boxes", found.len());
        assert!(found.iter().all(|b| (0..3).all(|a| b.min[a] >= extent.min[a] && b.max[a] <= extent.max[a])));
        let above = Vector3::new(30.0, 4.0, 10.0);
        assert!(!found.iter().any(|b| (0..3).all(|a| b.min[a] <= above[a] && above[a] <= b.max[a])));
        let v = volume(&found);
        assert!((0.5 * 40.0 * 24.0 * 20.0..0.6 * 40.0 * 24.0 * 20.0).contains(&v), "{v}");
    }

    #[test]
    fn the_separating_axis_test() {
        let face = [Vector3::new(0.0, 0.0, 0.0), Vector3::new(10.0, 0.0, 0.0), Vector3::new(0.0, 10.0, 0.0)];
        assert!(touches(&face, &Vector3::new(1.0, 1.0, 0.5), 1.0));
        assert!(touches(&face, &Vector3::new(1.0, 1.0, 1.0), 1.0), "closed: touching counts");
        assert!(!touches(&face, &Vector3::new(1.0, 1.0, 1.5), 1.0));
        // Beyond the hypotenuse, although inside the triangle's bounding box.
        assert!(!touches(&face, &Vector3::new(8.0, 8.0, 0.0), 1.0));
    }
}
