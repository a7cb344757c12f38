//! RRT-Connect (Kuffner & LaValle, 2000) in joint space: two trees, one from each end,
//! each step extends one tree towards a random sample and then greedily connects the
//! other to it. Edges are checked at a fixed joint-space resolution; nearest neighbours
//! come from a k-d tree.

use std::time::Instant;

use crate::cancel::Cancel;

use super::ik::distance;
use super::rng::Rng;

/// Nodes of one tree: configurations and parents, with a k-d tree over them.
struct Tree {
    nodes: Vec<Vec<f64>>,
    parents: Vec<usize>,
    kd: KdTree,
}

impl Tree {
    fn new(root: Vec<f64>) -> Tree {
        let mut kd = KdTree::default();
        kd.insert(&root, 0, &[]);
        Tree { nodes: vec![root], parents: vec![0], kd }
    }

    fn add(&mut self, q: Vec<f64>, parent: usize) -> usize {
        let id = self.nodes.len();
        self.kd.insert(&q, id, &self.nodes);
        self.nodes.push(q);
        self.parents.push(parent);
        id
    }

    fn nearest(&self, q: &[f64]) -> usize {
        self.kd.nearest(q, &self.nodes)
    }

    fn path_to_root(&self, mut id: usize) -> Vec<Vec<f64>> {
        let mut out = vec![self.nodes[id].clone()];
        while id != 0 {
            id = self.parents[id];
            out.push(self.nodes[id].clone());
        }
        out
    }
}

/// An incremental k-d tree: each node splits on the axis of its depth. Random samples
/// keep it balanced enough; queries prune by the splitting planes.
#[derive(Default)]
struct KdTree {
    /// Per node: the configuration's id, the left and right children.
    nodes: Vec<(usize, Option<usize>, Option<usize>)>,
}

impl KdTree {
    fn insert(&mut self, q: &[f64], id: usize, points: &[Vec<f64>]) {
        let index = self.nodes.len();
        self.nodes.push((id, None, None));
        if index == 0 {
            return;
        }
        let dims = q.len();
        let mut at = 0;
        let mut depth = 0;
        loop {
            let (pid, left, right) = self.nodes[at];
            let axis = depth % dims;
            let go_left = q[axis] < points[pid][axis];
            let next = if go_left { left } else { right };
            match next {
                Some(n) => {
                    at = n;
                    depth += 1;
                }
                None => {
                    if go_left {
                        self.nodes[at].1 = Some(index);
                    } else {
                        self.nodes[at].2 = Some(index);
                    }
                    return;
                }
            }
        }
    }

    fn nearest(&self, q: &[f64], points: &[Vec<f64>]) -> usize {
        let mut best = (f64::INFINITY, 0usize);
        let mut stack = vec![(0usize, 0usize)];
        while let Some((at, depth)) = stack.pop() {
            let (id, left, right) = self.nodes[at];
            let p = &points[id];
            let d = distance(p, q);
            if d < best.0 || (d == best.0 && id < best.1) {
                best = (d, id);
            }
            let axis = depth % q.len();
            let diff = q[axis] - p[axis];
            let (near, far) = if diff < 0.0 { (left, right) } else { (right, left) };
            // The far side only if the splitting plane is closer than the best so far.
            if let Some(f) = far
                && diff.abs() <= best.0
            {
                stack.push((f, depth + 1));
            }
            if let Some(n) = near {
                stack.push((n, depth + 1));
            }
        }
        best.1
    }
}

pub struct Settings {
    /// Longest extension, joint-space distance.
    pub range: f64,
    /// Edges are checked every `resolution` of joint-space distance.
    pub resolution: f64,
    pub deadline: Instant,
    pub max_iterations: u64,
    /// Looked at with the clock; a cancelled query finds nothing.
    pub cancel: Cancel,
}

#[derive(Default, Clone, Copy, Debug, PartialEq, Eq)]
pub struct Counts {
    pub iterations: u64,
}

/// Whether the straight joint-space segment from `a` to `b` is valid, checked every
/// `resolution` (the start, a node already known valid, excluded). The end goes first, then the midpoints of ever
/// shorter halves, as OMPL's motion validator does: an edge that collides is usually found
/// out in a few checks, and the points checked, so the answer, are the same in any order.
pub fn edge_valid(a: &[f64], b: &[f64], resolution: f64, valid: &mut dyn FnMut(&[f64]) -> bool) -> bool {
    let steps = (distance(a, b) / resolution).ceil().max(1.0) as usize;
    let mut q = vec![0.0; a.len()];
    let at = |s: usize, q: &mut Vec<f64>| {
        let t = s as f64 / steps as f64;
        for k in 0..a.len() {
            q[k] = a[k] + (b[k] - a[k]) * t;
        }
    };
    at(steps, &mut q);
    if !valid(&q) {
        return false;
    }
    let mut halves = std::collections::VecDeque::from([(0, steps)]);
    while let Some((lo, hi)) = halves.pop_front() {
        if hi - lo < 2 {
            continue;
        }
        let middle = (lo + hi) / 2;
        at(middle, &mut q);
        if !valid(&q) {
            return false;
        }
        halves.push_back((lo, middle));
        halves.push_back((middle, hi));
    }
    true
}

enum Extend {
    Reached(usize),
    Advanced(usize),
    Trapped,
}

fn extend(tree: &mut Tree, target: &[f64], settings: &Settings, valid: &mut dyn FnMut(&[f64]) -> bool) -> Extend {
    let near = tree.nearest(target);
    let from = tree.nodes[near].clone();
    let d = distance(&from, target);
    let (to, reached) = if d <= settings.range {
        (target.to_vec(), true)
    } else {
        let t = settings.range / d;
        (from.iter().zip(target).map(|(a, b)| a + (b - a) * t).collect(), false)
    };
    if !edge_valid(&from, &to, settings.resolution, valid) {
        return Extend::Trapped;
    }
    let id = tree.add(to, near);
    if reached { Extend::Reached(id) } else { Extend::Advanced(id) }
}

/// A path from `start` to `goal` (both included), or `None` when the time or iteration
/// budget runs out first.
pub fn plan(
    start: &[f64],
    goal: &[f64],
    bounds: &[(f64, f64)],
    settings: &Settings,
    rng: &mut Rng,
    valid: &mut dyn FnMut(&[f64]) -> bool,
    counts: &mut Counts,
) -> Option<Vec<Vec<f64>>> {
    if edge_valid(start, goal, settings.resolution, valid) {
        return Some(vec![start.to_vec(), goal.to_vec()]);
    }
    let mut a = Tree::new(start.to_vec());
    let mut b = Tree::new(goal.to_vec());
    let mut a_is_start = true;
    while counts.iterations < settings.max_iterations {
        counts.iterations += 1;
        // The clock is read every 64 iterations: cheap, and a plan found before the
        // deadline does not depend on timing.
        if counts.iterations.is_multiple_of(64)
            && (Instant::now() > settings.deadline || settings.cancel.is_cancelled())
        {
            return None;
        }
        let sample: Vec<f64> = bounds.iter().map(|&(lo, hi)| rng.range(lo, hi)).collect();
        if let Extend::Advanced(new) | Extend::Reached(new) = extend(&mut a, &sample, settings, valid) {
            let target = a.nodes[new].clone();
            // Connect: extend the other tree towards the new node until it gets there or stops.
            loop {
                match extend(&mut b, &target, settings, valid) {
                    Extend::Advanced(_) => continue,
                    Extend::Reached(met) => {
                        let mut from_a = a.path_to_root(new);
                        from_a.reverse();
                        let from_b = b.path_to_root(met);
                        from_a.extend(from_b.into_iter().skip(1));
                        if !a_is_start {
                            from_a.reverse();
                        }
                        return Some(from_a);
                    }
                    Extend::Trapped => break,
                }
            }
        }
        std::mem::swap(&mut a, &mut b);
        a_is_start = !a_is_start;
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    fn settings(budget: std::time::Duration) -> Settings {
        Settings {
            range: 0.3,
            resolution: 0.01,
            deadline: Instant::now() + budget,
            max_iterations: 1_000_000,
            cancel: Cancel::new(),
        }
    }

    #[test]
    fn an_edge_is_checked_at_every_step_once_the_end_first() {
        let a = [0.0, 0.0];
        let b = [1.0, 0.0];
        let mut seen = Vec::new();
        assert!(edge_valid(&a, &b, 0.1, &mut |q| {
            seen.push((q[0] * 10.0).round() as i64);
            true
        }));
        assert_eq!(seen[0], 10, "the end first");
        assert_eq!(seen[1], 5, "then the middle");
        let mut sorted = seen.clone();
        sorted.sort();
        assert_eq!(sorted, (1..=10).collect::<Vec<_>>(), "every step once, the start excluded");
        // One bad point anywhere makes the edge invalid.
        for bad in 1..=10 {
            assert!(!edge_valid(&a, &b, 0.1, &mut |q| (q[0] * 10.0).round() as i64 != bad));
        }
    }

    #[test]
    fn kd_tree_finds_the_nearest_point() {
        let mut rng = Rng::new(3);
        let mut tree = Tree::new(vec![0.0, 0.0, 0.0]);
        for _ in 0..500 {
            let q = vec![rng.range(-1.0, 1.0), rng.range(-1.0, 1.0), rng.range(-1.0, 1.0)];
            tree.add(q, 0);
        }
        for _ in 0..100 {
            let q = vec![rng.range(-1.0, 1.0), rng.range(-1.0, 1.0), rng.range(-1.0, 1.0)];
            let brute = (0..tree.nodes.len())
                .min_by(|&x, &y| distance(&tree.nodes[x], &q).total_cmp(&distance(&tree.nodes[y], &q)))
                .expect("nodes");
            assert_eq!(distance(&tree.nodes[tree.nearest(&q)], &q), distance(&tree.nodes[brute], &q));
        }
    }

    #[test]
    fn finds_a_way_around_a_wall_in_the_plane() {
        // A wall at x = 0 for |y| < 0.8: from (-1, 0) to (1, 0) the path must go round it.
        let mut valid = |q: &[f64]| !(q[0].abs() < 0.05 && q[1].abs() < 0.8);
        let settings = settings(std::time::Duration::from_secs(10));
        let mut counts = Counts::default();
        let path = plan(
            &[-1.0, 0.0],
            &[1.0, 0.0],
            &[(-1.5, 1.5), (-1.5, 1.5)],
            &settings,
            &mut Rng::new(1),
            &mut valid,
            &mut counts,
        )
        .expect("a path");
        assert_eq!(path.first().map(Vec::as_slice), Some(&[-1.0, 0.0][..]));
        assert_eq!(path.last().map(Vec::as_slice), Some(&[1.0, 0.0][..]));
        for pair in path.windows(2) {
            assert!(edge_valid(&pair[0], &pair[1], 0.005, &mut valid));
        }
        let again = plan(
            &[-1.0, 0.0],
            &[1.0, 0.0],
            &[(-1.5, 1.5), (-1.5, 1.5)],
            &settings,
            &mut Rng::new(1),
            &mut valid,
            &mut Counts::default(),
        );
        assert_eq!(Some(path), again, "same seed, same path");
    }

    #[test]
    fn an_enclosed_goal_fails_within_the_budget() {
        let mut valid =
            |q: &[f64]| (q[0] * q[0] + q[1] * q[1]).sqrt() < 0.5 || (q[0] * q[0] + q[1] * q[1]).sqrt() > 0.7;
        let settings = settings(std::time::Duration::from_millis(300));
        let started = Instant::now();
        let path = plan(
            &[0.0, 0.0],
            &[1.0, 0.0],
            &[(-1.5, 1.5), (-1.5, 1.5)],
            &settings,
            &mut Rng::new(1),
            &mut valid,
            &mut Counts::default(),
        );
        assert!(path.is_none());
        assert!(started.elapsed().as_secs_f64() < 1.0);
    }
}
