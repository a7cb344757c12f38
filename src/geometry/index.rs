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

pub struct GridIndex {
    cell: f64,
    /// Each ordinary box sits in the one cell holding its min corner.
    cells: CellMap,
    /// The largest extent of an ordinary box, per axis: how far back a query must look.
    reach: nalgebra::Vector3<f64>,
    /// Boxes much larger than a cell (a base plate), checked one by one.
    large: Vec<u32>,
    boxes: Vec<Aabb>,
}

impl GridIndex {
    /// Indexes `boxes`; the cell size follows the median box.
    pub fn new(boxes: Vec<Aabb>) -> GridIndex {
        let mut sizes: Vec<f64> =
            boxes.iter().map(|b| b.extent().max()).filter(|s| s.is_finite() && *s > 0.0).collect();
        sizes.sort_by(f64::total_cmp);
        let cell = sizes.get(sizes.len() / 2).copied().unwrap_or(0.01).max(1e-3);
        let mut cells = CellMap::default();
        let mut large = Vec::new();
        let mut reach = nalgebra::Vector3::zeros();
        for (i, b) in boxes.iter().enumerate() {
            let extent = b.extent();
            if !extent.iter().all(|e| e.is_finite()) || extent.max() > 4.0 * cell {
                large.push(i as u32);
                continue;
            }
            reach = reach.sup(&extent);
            cells.entry(key(cell, &b.min)).or_default().push(i as u32);
        }
        GridIndex { cell, cells, reach, large, boxes }
    }

    /// Indices of the boxes that overlap `query` (touching counts), each once, in a
    /// deterministic order.
    pub fn query(&self, query: &Aabb) -> Vec<usize> {
        let mut found: Vec<usize> = Vec::new();
        let lo = key(self.cell, &(query.min - self.reach));
        let hi = key(self.cell, &query.max);
        // A query far larger than the model is clamped: the cells beyond hold nothing.
        let cap = |l: i64, h: i64| l..=h.min(l + 4096);
        for x in cap(lo.0, hi.0) {
            for y in cap(lo.1, hi.1) {
                for z in cap(lo.2, hi.2) {
                    if let Some(ids) = self.cells.get(&(x, y, z)) {
                        found.extend(ids.iter().map(|&id| id as usize).filter(|&id| overlaps(&self.boxes[id], query)));
                    }
                }
            }
        }
        found.extend(self.large.iter().map(|&id| id as usize).filter(|&id| overlaps(&self.boxes[id], query)));
        found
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
}
