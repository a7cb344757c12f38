//! A uniform grid over axis-aligned boxes: neighbour queries in time proportional to
//! the neighbours, not to the number of parts.

use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

use crate::model::Aabb;

/// Cell keys are small integers: a multiply-and-rotate hash is enough and much cheaper
/// than the default SipHash on this hot path.
#[derive(Default)]
struct CellHasher(u64);

impl Hasher for CellHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.write_u64(b as u64);
        }
    }
    fn write_i64(&mut self, v: i64) {
        self.write_u64(v as u64);
    }
    fn write_u64(&mut self, v: u64) {
        self.0 = (self.0.rotate_left(5) ^ v).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }
}

type CellMap = HashMap<(i64, i64, i64), Vec<u32>, BuildHasherDefault<CellHasher>>;

/// Where the boxes of each cell are kept.
enum Cells {
    /// The cells of the model's bounding region, each a range of `items` (the usual
    /// case: a compact model).
    Dense { origin: (i64, i64, i64), dims: (i64, i64, i64), starts: Vec<u32>, items: Vec<u32> },
    /// For boxes spread so far apart that a dense grid would be mostly empty.
    Sparse(CellMap),
}

pub struct GridIndex {
    cell: f64,
    /// Each ordinary box sits in the one cell holding its min corner.
    cells: Cells,
    /// The largest extent of an ordinary box, per axis: how far back a query must look.
    reach: nalgebra::Vector3<f64>,
    /// Boxes much larger than a cell (a base plate), checked one by one.
    large: Vec<u32>,
    boxes: Vec<Aabb>,
    /// The bounds of all ordinary boxes: a query outside them walks no cells (an arm's
    /// links high above a build are most queries of the motion planner).
    ordinary_bounds: Option<Aabb>,
}

impl GridIndex {
    /// Indexes `boxes`; the cell size follows the median box.
    pub fn new(boxes: Vec<Aabb>) -> GridIndex {
        let mut sizes: Vec<f64> =
            boxes.iter().map(|b| b.extent().max()).filter(|s| s.is_finite() && *s > 0.0).collect();
        sizes.sort_by(f64::total_cmp);
        let cell = sizes.get(sizes.len() / 2).copied().unwrap_or(0.01).max(1e-3);
        let mut large = Vec::new();
        let mut reach = nalgebra::Vector3::zeros();
        let mut ordinary: Vec<((i64, i64, i64), u32)> = Vec::with_capacity(boxes.len());
        let mut ordinary_bounds: Option<Aabb> = None;
        for (i, b) in boxes.iter().enumerate() {
            let extent = b.extent();
            if !extent.iter().all(|e| e.is_finite()) || extent.max() > 4.0 * cell {
                large.push(i as u32);
                continue;
            }
            reach = reach.sup(&extent);
            ordinary.push((key(cell, &b.min), i as u32));
            ordinary_bounds = Some(match ordinary_bounds {
                None => *b,
                Some(all) => Aabb { min: all.min.inf(&b.min), max: all.max.sup(&b.max) },
            });
        }
        let cells = Self::cells(ordinary);
        GridIndex { cell, cells, reach, large, boxes, ordinary_bounds }
    }

    fn cells(ordinary: Vec<((i64, i64, i64), u32)>) -> Cells {
        if ordinary.is_empty() {
            return Cells::Sparse(CellMap::default());
        }
        let (mut lo, mut hi) = ((i64::MAX, i64::MAX, i64::MAX), (i64::MIN, i64::MIN, i64::MIN));
        for ((x, y, z), _) in &ordinary {
            lo = (lo.0.min(*x), lo.1.min(*y), lo.2.min(*z));
            hi = (hi.0.max(*x), hi.1.max(*y), hi.2.max(*z));
        }
        let dims = (hi.0 - lo.0 + 1, hi.1 - lo.1 + 1, hi.2 - lo.2 + 1);
        let volume = (dims.0 as f64) * (dims.1 as f64) * (dims.2 as f64);
        if volume > (8 * ordinary.len() + 4096) as f64 {
            let mut map = CellMap::default();
            for (k, i) in ordinary {
                map.entry(k).or_default().push(i);
            }
            return Cells::Sparse(map);
        }
        let slot = |k: (i64, i64, i64)| (((k.0 - lo.0) * dims.1 + (k.1 - lo.1)) * dims.2 + (k.2 - lo.2)) as usize;
        let mut starts = vec![0u32; volume as usize + 1];
        for (k, _) in &ordinary {
            starts[slot(*k) + 1] += 1;
        }
        for c in 1..starts.len() {
            starts[c] += starts[c - 1];
        }
        let mut fill = starts.clone();
        let mut items = vec![0u32; ordinary.len()];
        // In index order within each cell, so queries stay deterministic.
        for (k, i) in ordinary {
            let at = &mut fill[slot(k)];
            items[*at as usize] = i;
            *at += 1;
        }
        Cells::Dense { origin: lo, dims, starts, items }
    }

    /// Whether `test` holds for some box that overlaps `query`; no allocation, and it
    /// stops at the first.
    pub fn any(&self, query: &Aabb, test: &mut dyn FnMut(usize) -> bool) -> bool {
        if self.large.iter().any(|&id| overlaps(&self.boxes[id as usize], query) && test(id as usize)) {
            return true;
        }
        self.cell_slices(query, &mut |ids| {
            ids.iter().any(|&id| overlaps(&self.boxes[id as usize], query) && test(id as usize))
        })
    }

    /// Indices of the boxes that overlap `query` (touching counts), each once, in a
    /// deterministic order.
    pub fn query(&self, query: &Aabb) -> Vec<usize> {
        let mut found: Vec<usize> = Vec::new();
        self.cell_slices(query, &mut |ids| {
            found.extend(ids.iter().map(|&id| id as usize).filter(|&id| overlaps(&self.boxes[id], query)));
            false
        });
        found.extend(self.large.iter().map(|&id| id as usize).filter(|&id| overlaps(&self.boxes[id], query)));
        found
    }

    /// Visits the boxes of every cell a query may find something in, a slice at a time,
    /// in a deterministic order, until `visit` returns true (the result).
    fn cell_slices(&self, query: &Aabb, visit: &mut dyn FnMut(&[u32]) -> bool) -> bool {
        if !self.ordinary_bounds.is_some_and(|all| overlaps(&all, query)) {
            return false;
        }
        let lo = key(self.cell, &(query.min - self.reach));
        let hi = key(self.cell, &query.max);
        match &self.cells {
            Cells::Dense { origin, dims, starts, items } => {
                let clamp = |l: i64, h: i64, o: i64, d: i64| (l.max(o) - o)..=((h.min(o + d - 1)) - o);
                for x in clamp(lo.0, hi.0, origin.0, dims.0) {
                    for y in clamp(lo.1, hi.1, origin.1, dims.1) {
                        let row = ((x * dims.1 + y) * dims.2) as usize;
                        let zs = clamp(lo.2, hi.2, origin.2, dims.2);
                        if zs.is_empty() {
                            continue;
                        }
                        let (z0, z1) = (*zs.start() as usize, *zs.end() as usize);
                        // The cells of one column are contiguous: one slice for all of them.
                        if visit(&items[starts[row + z0] as usize..starts[row + z1 + 1] as usize]) {
                            return true;
                        }
                    }
                }
                false
            }
            Cells::Sparse(map) => {
                let span = |l: i64, h: i64| (h - l + 1).max(0) as f64;
                let cells = span(lo.0, hi.0) * span(lo.1, hi.1) * span(lo.2, hi.2);
                if cells > map.len() as f64 {
                    // A query wider than the occupied cells: visit those instead, in key
                    // order so the result stays deterministic.
                    let mut keys: Vec<&(i64, i64, i64)> = map
                        .keys()
                        .filter(|k| {
                            (lo.0..=hi.0).contains(&k.0) && (lo.1..=hi.1).contains(&k.1) && (lo.2..=hi.2).contains(&k.2)
                        })
                        .collect();
                    keys.sort_unstable();
                    keys.into_iter().any(|k| visit(&map[k]))
                } else {
                    for x in lo.0..=hi.0 {
                        for y in lo.1..=hi.1 {
                            for z in lo.2..=hi.2 {
                                if let Some(ids) = map.get(&(x, y, z))
                                    && visit(ids)
                                {
                                    return true;
                                }
                            }
                        }
                    }
                    false
                }
            }
        }
    }
}

fn key(cell: f64, p: &nalgebra::Vector3<f64>) -> (i64, i64, i64) {
    let k = |v: f64| (v / cell).floor().clamp(-1e12, 1e12) as i64;
    (k(p.x), k(p.y), k(p.z))
}

pub fn overlaps(a: &Aabb, b: &Aabb) -> bool {
    a.min.x <= b.max.x
        && b.min.x <= a.max.x
        && a.min.y <= b.max.y
        && b.min.y <= a.max.y
        && a.min.z <= b.max.z
        && b.min.z <= a.max.z
}

/// Disjoint sets of indices (union-find with path halving): parts joined by some relation,
/// directly or through others. Each set's representative is its smallest member.
pub struct UnionFind {
    parent: Vec<usize>,
}

impl UnionFind {
    /// `n` sets of one index each.
    pub fn new(n: usize) -> UnionFind {
        UnionFind { parent: (0..n).collect() }
    }

    /// The smallest member of `x`'s set.
    pub fn find(&mut self, mut x: usize) -> usize {
        while self.parent[x] != x {
            self.parent[x] = self.parent[self.parent[x]];
            x = self.parent[x];
        }
        x
    }

    /// Joins the sets of `a` and `b`.
    pub fn union(&mut self, a: usize, b: usize) {
        let (ra, rb) = (self.find(a), self.find(b));
        if ra != rb {
            self.parent[ra.max(rb)] = ra.min(rb);
        }
    }

    /// Every set, its members in order, the sets in the order of their smallest member.
    pub fn groups(mut self) -> Vec<Vec<usize>> {
        let mut by_root: std::collections::BTreeMap<usize, Vec<usize>> = Default::default();
        for i in 0..self.parent.len() {
            let root = self.find(i);
            by_root.entry(root).or_default().push(i);
        }
        by_root.into_values().collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    fn cube(x: f64, y: f64, z: f64, s: f64) -> Aabb {
        Aabb { min: Vector3::new(x, y, z), max: Vector3::new(x + s, y + s, z + s) }
    }

    #[test]
    fn finds_exactly_the_overlapping_boxes() {
        let boxes: Vec<Aabb> = (0..50).map(|i| cube(i as f64 * 0.01, 0.0, 0.0, 0.008)).collect();
        let index = GridIndex::new(boxes.clone());
        let q = cube(0.095, 0.0, 0.0, 0.02);
        let brute: Vec<usize> = (0..boxes.len()).filter(|&i| overlaps(&boxes[i], &q)).collect();
        let mut found = index.query(&q);
        found.sort_unstable();
        assert_eq!(found, brute);
        assert_eq!(brute, vec![9, 10, 11]);
    }

    #[test]
    fn only_large_boxes() {
        // A table and nothing else: every box is large, no cell holds anything.
        let index = GridIndex::new(vec![cube(-1.0, -1.0, -0.02, 2.0)]);
        assert_eq!(index.query(&cube(0.0, 0.0, 0.0, 0.01)), vec![0]);
        assert!(GridIndex::new(Vec::new()).query(&cube(0.0, 0.0, 0.0, 1.0)).is_empty());
    }

    #[test]
    fn sparse_and_dense_grids_agree() {
        // Two clusters a kilometre apart: the grid falls back to a hash map.
        let mut boxes: Vec<Aabb> =
            (0..30).map(|i| cube((i % 5) as f64 * 0.01, (i / 5) as f64 * 0.01, 0.0, 0.008)).collect();
        boxes.push(cube(1000.0, 0.0, 0.0, 0.008));
        let sparse = GridIndex::new(boxes.clone());
        assert!(matches!(sparse.cells, Cells::Sparse(_)));
        let dense = GridIndex::new(boxes[..30].to_vec());
        assert!(matches!(dense.cells, Cells::Dense { .. }));
        for q in [cube(0.015, 0.015, 0.0, 0.02), cube(-1.0, -1.0, -1.0, 0.5), cube(0.0, 0.0, 0.0, 10.0)] {
            let brute: Vec<usize> = (0..30).filter(|&i| overlaps(&boxes[i], &q)).collect();
            let mut a = sparse.query(&q);
            let mut b = dense.query(&q);
            a.sort_unstable();
            b.sort_unstable();
            assert_eq!(a, brute);
            assert_eq!(b, brute);
        }
    }
}
