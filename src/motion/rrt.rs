//! RRT-Connect (Kuffner & LaValle, 2000) in joint space: two trees, one from each end,
//! each step extends one tree towards a random sample and then greedily connects the
//! other to it. Edges are checked at a fixed joint-space resolution; nearest neighbours
//! come from a k-d tree.

use std::time::Instant;

use crate::cancel::Cancel;

use super::ik::distance;
use super::rng::Rng;

/// Nodes of one tree: configurations (flat, one after another: a nearest-neighbour query
/// reads them in order, not through a pointer each) and parents, with a k-d tree over them.
struct Tree {
    coords: Vec<f64>,
    dims: usize,
    parents: Vec<usize>,
    kd: KdTree,
}

impl Tree {
    fn new(root: Vec<f64>) -> Tree {
        let mut tree = Tree { coords: Vec::new(), dims: root.len(), parents: Vec::new(), kd: KdTree::default() };
        tree.add(root, 0);
        tree
    }

    fn len(&self) -> usize {
        self.parents.len()
    }

    fn node(&self, id: usize) -> &[f64] {
        &self.coords[id * self.dims..(id + 1) * self.dims]
    }

    fn add(&mut self, q: Vec<f64>, parent: usize) -> usize {
        let id = self.len();
        self.kd.insert(&q, &self.coords, self.dims);
        self.coords.extend_from_slice(&q);
        self.parents.push(parent);
        id
    }

    fn nearest(&self, q: &[f64]) -> usize {
        self.kd.nearest(q, &self.coords)
    }

    fn path_to_root(&self, mut id: usize) -> Vec<Vec<f64>> {
        let mut out = vec![self.node(id).to_vec()];
        while id != 0 {
            id = self.parents[id];
            out.push(self.node(id).to_vec());
        }
        out
    }
}

/// An incremental k-d tree over a tree's nodes (node `k` of the k-d tree is the tree's
/// node `k`): each node splits on the axis of its depth. Random samples keep it balanced
/// enough; queries prune by the splitting planes.
#[derive(Default)]
struct KdTree {
    /// Per node: the left and right children.
    children: Vec<(Option<usize>, Option<usize>)>,
    /// The search stack, kept between queries so that a query allocates nothing.
    stack: std::cell::Cell<Vec<(usize, usize, f64)>>,
}

impl KdTree {
    /// Inserts `q`, the node after those in `coords`.
    fn insert(&mut self, q: &[f64], coords: &[f64], dims: usize) {
        let index = self.children.len();
        self.children.push((None, None));
        if index == 0 {
            return;
        }
        let mut at = 0;
        let mut depth = 0;
        loop {
            let (left, right) = self.children[at];
            let axis = depth % dims;
            let go_left = q[axis] < coords[at * dims + axis];
            let next = if go_left { left } else { right };
            match next {
                Some(n) => {
                    at = n;
                    depth += 1;
                }
                None => {
                    if go_left {
                        self.children[at].0 = Some(index);
                    } else {
                        self.children[at].1 = Some(index);
                    }
                    return;
                }
            }
        }
    }

    fn nearest(&self, q: &[f64], coords: &[f64]) -> usize {
        let dims = q.len();
        // Squared distances: the order is the same, and no root is taken per node.
        let mut best = (f64::INFINITY, 0usize);
        let mut stack = self.stack.take();
        stack.clear();
        stack.push((0usize, 0usize, 0.0));
        // Each entry keeps how far its side's splitting plane is: the near side is searched
        // first, and by the time the far side comes off the stack the best may have come
        // closer than that plane.
        while let Some((at, depth, plane)) = stack.pop() {
            if plane > best.0 {
                continue;
            }
            let (left, right) = self.children[at];
            let p = &coords[at * dims..(at + 1) * dims];
            let d: f64 = p.iter().zip(q).map(|(x, y)| (x - y) * (x - y)).sum();
            if d < best.0 || (d == best.0 && at < best.1) {
                best = (d, at);
            }
            let axis = depth % dims;
            let diff = q[axis] - p[axis];
            let (near, far) = if diff < 0.0 { (left, right) } else { (right, left) };
            if let Some(f) = far
                && diff * diff <= best.0
            {
                stack.push((f, depth + 1, diff * diff));
            }
            if let Some(n) = near {
                stack.push((n, depth + 1, 0.0));
            }
        }
        self.stack.set(stack);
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

/// A test of configurations, one at a time or several at once: a checker that does
/// several together faster (SIMD across states, [`super::spheres`]) says so by
/// overriding [`Validity::all_valid`]. Any `FnMut(&[f64]) -> bool` is one.
pub trait Validity {
    fn valid(&mut self, q: &[f64]) -> bool;

    /// Whether every one of `states` is valid. The default tests them in order and stops
    /// at the first invalid one.
    fn all_valid(&mut self, states: &[&[f64]]) -> bool {
        states.iter().all(|q| self.valid(q))
    }
}

impl<F: FnMut(&[f64]) -> bool> Validity for F {
    fn valid(&mut self, q: &[f64]) -> bool {
        self(q)
    }
}

/// How many states of an edge go to [`Validity::all_valid`] at once: the SIMD checker's
/// lanes.
pub const BATCH: usize = super::spheres::LANES;

/// Whether the straight joint-space segment from `a` to `b` is valid, checked every
/// `resolution` (the start, a node already known valid, excluded). The end goes first,
/// then the points coarse to fine (every other point of the halved stride each round),
/// as OMPL's motion validator bisects: an edge that collides is usually found out in a
/// few checks, and the points checked, so the answer, are the same in any order. The
/// points go to the checker [`BATCH`] at a time in that order.
pub fn edge_valid(a: &[f64], b: &[f64], resolution: f64, valid: &mut dyn Validity) -> bool {
    let steps = (distance(a, b) / resolution).ceil().max(1.0) as usize;
    let mut order = Vec::with_capacity(steps);
    order.push(steps);
    // Each point 1..steps has one largest power of two dividing it: the round it is
    // checked in.
    let mut stride = steps.next_power_of_two() / 2;
    while stride >= 1 {
        order.extend((stride..steps).step_by(2 * stride));
        stride /= 2;
    }
    let dims = a.len();
    let mut batch = vec![0.0; BATCH * dims];
    order.chunks(BATCH).all(|chunk| {
        for (q, &s) in batch.chunks_exact_mut(dims).zip(chunk) {
            let t = s as f64 / steps as f64;
            for k in 0..dims {
                q[k] = a[k] + (b[k] - a[k]) * t;
            }
        }
        let mut states: [&[f64]; BATCH] = [&[]; BATCH];
        for (slot, q) in states.iter_mut().zip(batch.chunks_exact(dims)) {
            *slot = q;
        }
        valid.all_valid(&states[..chunk.len()])
    })
}

enum Extend {
    Reached(usize),
    Advanced(usize),
    Trapped,
}

fn extend(tree: &mut Tree, target: &[f64], settings: &Settings, valid: &mut dyn Validity) -> Extend {
    let near = tree.nearest(target);
    let from = tree.node(near).to_vec();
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
    valid: &mut dyn Validity,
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
            let target = a.node(new).to_vec();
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
        assert!(edge_valid(&a, &b, 0.1, &mut |q: &[f64]| {
            seen.push((q[0] * 10.0).round() as i64);
            true
        }));
        assert_eq!(seen[0], 10, "the end first");
        assert_eq!(&seen[1..3], &[8, 4], "then coarse to fine");
        let mut sorted = seen.clone();
        sorted.sort();
        assert_eq!(sorted, (1..=10).collect::<Vec<_>>(), "every step once, the start excluded");
        // One bad point anywhere makes the edge invalid.
        for bad in 1..=10 {
            assert!(!edge_valid(&a, &b, 0.1, &mut |q: &[f64]| (q[0] * 10.0).round() as i64 != bad));
        }
    }

    /// A checker that takes states in batches, as the SIMD one does.
    struct Batches {
        batches: Vec<Vec<i64>>,
        bad: i64,
    }

    impl Validity for Batches {
        fn valid(&mut self, _: &[f64]) -> bool {
            unreachable!("an edge goes in batches")
        }

        fn all_valid(&mut self, states: &[&[f64]]) -> bool {
            let steps: Vec<i64> = states.iter().map(|q| (q[0] * 100.0).round() as i64).collect();
            let valid = !steps.contains(&self.bad);
            self.batches.push(steps);
            valid
        }
    }

    #[test]
    fn a_batch_checker_gets_an_edge_in_full_batches_in_bisection_order() {
        let (a, b) = ([0.0, 0.0], [1.0, 0.0]);
        let mut checker = Batches { batches: Vec::new(), bad: -1 };
        assert!(edge_valid(&a, &b, 0.01, &mut checker));
        let sizes: Vec<usize> = checker.batches.iter().map(Vec::len).collect();
        assert!(sizes[..sizes.len() - 1].iter().all(|&n| n == BATCH), "{sizes:?}");
        assert_eq!(&checker.batches[0][..3], &[100, 64, 32], "the end first, then coarse to fine");
        let mut all: Vec<i64> = checker.batches.concat();
        all.sort();
        assert_eq!(all, (1..=100).collect::<Vec<_>>(), "every step once, the start excluded");
        // A bad point in the third batch: the edge is invalid and nothing after it is asked.
        let third = checker.batches[2][3];
        let mut checker = Batches { batches: Vec::new(), bad: third };
        assert!(!edge_valid(&a, &b, 0.01, &mut checker));
        assert_eq!(checker.batches.len(), 3);
    }

    #[test]
    fn kd_tree_finds_the_nearest_point() {
        let mut rng = Rng::new(3);
        for dims in [3, 6] {
            let random = |rng: &mut Rng| (0..dims).map(|_| rng.range(-1.0, 1.0)).collect::<Vec<f64>>();
            let mut tree = Tree::new(vec![0.0; dims]);
            for _ in 0..3000 {
                tree.add(random(&mut rng), 0);
            }
            for _ in 0..300 {
                let q = random(&mut rng);
                let brute = (0..tree.len())
                    .min_by(|&x, &y| distance(tree.node(x), &q).total_cmp(&distance(tree.node(y), &q)))
                    .expect("nodes");
                assert_eq!(tree.nearest(&q), brute, "{dims} dimensions");
            }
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
