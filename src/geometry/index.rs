//! A uniform grid over axis-aligned boxes: neighbour queries in time proportional to
//! the neighbours, not to the number of parts.

use std::collections::HashMap;

use crate::model::Aabb;

pub struct GridIndex {
    cell: f64,
    cells: HashMap<(i64, i64, i64), Vec<u32>>,
    boxes: Vec<Aabb>,
}

impl GridIndex {
    /// Indexes `boxes`; the cell size follows the median box so most boxes span few cells.
    pub fn new(boxes: Vec<Aabb>) -> GridIndex {
        let mut sizes: Vec<f64> =
            boxes.iter().map(|b| b.extent().max()).filter(|s| s.is_finite() && *s > 0.0).collect();
        sizes.sort_by(f64::total_cmp);
        let cell = sizes.get(sizes.len() / 2).copied().unwrap_or(0.01).max(1e-3);
        let mut index = GridIndex { cell, cells: HashMap::new(), boxes: Vec::new() };
        for (i, b) in boxes.iter().enumerate() {
            for key in index.keys(b) {
                index.cells.entry(key).or_default().push(i as u32);
            }
        }
        index.boxes = boxes;
        index
    }

    fn keys(&self, b: &Aabb) -> impl Iterator<Item = (i64, i64, i64)> + use<> {
        let lo = (b.min / self.cell).map(|v| v.floor() as i64);
        let hi = (b.max / self.cell).map(|v| v.floor() as i64);
        // A huge box (a base plate under thousands of parts) is clamped to a sane span.
        let span = |l: i64, h: i64| l..=h.min(l + 4096);
        span(lo.x, hi.x).flat_map(move |x| span(lo.y, hi.y).flat_map(move |y| span(lo.z, hi.z).map(move |z| (x, y, z))))
    }

    /// Indices of the boxes that overlap `query` (touching counts), in ascending order.
    pub fn query(&self, query: &Aabb) -> Vec<usize> {
        let mut found: Vec<usize> = Vec::new();
        for key in self.keys(query) {
            if let Some(ids) = self.cells.get(&key) {
                for &id in ids {
                    let b = &self.boxes[id as usize];
                    if overlaps(b, query) {
                        found.push(id as usize);
                    }
                }
            }
        }
        found.sort_unstable();
        found.dedup();
        found
    }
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
        assert_eq!(index.query(&q), brute);
        assert_eq!(brute, vec![9, 10, 11]);
    }
}
