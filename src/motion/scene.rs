//! What the arm must not hit during one action: the cell's table and fixtures and the
//! parts placed before it, all in the cell frame; plus the arm itself (outside the
//! allowed-collision matrix), the tool and, while carried, the part.

use std::cell::Cell;
use std::collections::HashSet;

use nalgebra::Isometry3;
use parry3d_f64::bounding_volume::{Aabb, BoundingVolume};
use parry3d_f64::query::intersection_test;
use parry3d_f64::shape::SharedShape;

use super::rng::Rng;
use super::robot::Robot;
use crate::model::Pose;

/// A convex shape placed in the cell, with its bounds.
#[derive(Clone)]
pub struct Body {
    pub pose: Pose,
    pub shape: SharedShape,
    pub aabb: Aabb,
    /// The part instance it belongs to, if any.
    pub instance: Option<usize>,
}

impl Body {
    pub fn new(pose: Pose, shape: SharedShape) -> Body {
        let aabb = shape.compute_aabb(&pose);
        Body { pose, shape, aabb, instance: None }
    }

    pub fn of_instance(mut self, instance: usize) -> Body {
        self.instance = Some(instance);
        self
    }
}

/// Shapes carried at the flange (the tool, and the part it holds): `flange_T_shape`.
pub type Attached = Vec<(Pose, SharedShape)>;

/// Link pairs never checked against each other: joined by a joint, or found always (or
/// never) in collision over random configurations, as MoveIt's setup assistant does. The
/// pseudo-link `links.len()` is the tool.
pub fn allowed_collisions(robot: &Robot, tool: &Attached, samples: usize, seed: u64) -> HashSet<(usize, usize)> {
    let n = robot.links.len();
    let mut allowed: HashSet<(usize, usize)> = robot.adjacent_links().into_iter().collect();
    // The tool is mounted on the flange and touches it, and the links the flange is on.
    allowed.insert((robot.flange.min(n), robot.flange.max(n)));
    if let Some(j) = robot.joints.iter().find(|j| j.child == robot.flange) {
        allowed.insert((j.parent.min(n), j.parent.max(n)));
    }
    let mut counts = vec![vec![0usize; n + 1]; n + 1];
    let mut rng = Rng::new(seed);
    for _ in 0..samples {
        let q: Vec<f64> = robot.variables.iter().map(|v| rng.range(v.lower, v.upper)).collect();
        let bodies = arm_bodies(robot, &Pose::identity(), &q, tool);
        for a in 0..bodies.len() {
            for b in a + 1..bodies.len() {
                if bodies[a].0 != bodies[b].0 && collide(&bodies[a].1, &bodies[b].1) {
                    let (x, y) = (bodies[a].0.min(bodies[b].0), bodies[a].0.max(bodies[b].0));
                    counts[x][y] += 1;
                }
            }
        }
    }
    for (a, row) in counts.iter().enumerate() {
        for (b, &count) in row.iter().enumerate().skip(a + 1) {
            if samples > 0 && (count == samples || count == 0) {
                allowed.insert((a, b));
            }
        }
    }
    allowed
}

/// Every shape of the arm and of what it carries at `q`, with its link (the tool and the
/// held part count as the pseudo-link `links.len()`).
fn arm_bodies(robot: &Robot, base: &Pose, q: &[f64], attached: &Attached) -> Vec<(usize, Body)> {
    let poses = robot.link_poses(q);
    let mut out = Vec::new();
    for (l, link) in robot.links.iter().enumerate() {
        for (pose, shape) in &link.shapes {
            out.push((l, Body::new(base * poses[l] * pose, shape.clone())));
        }
    }
    let flange = base * poses[robot.flange];
    for (pose, shape) in attached {
        out.push((robot.links.len(), Body::new(flange * pose, shape.clone())));
    }
    out
}

fn collide(a: &Body, b: &Body) -> bool {
    a.aabb.intersects(&b.aabb) && intersection_test(&a.pose, &*a.shape, &b.pose, &*b.shape).unwrap_or(true)
}

pub struct Scene<'a> {
    pub robot: &'a Robot,
    /// `cell_T_base`.
    pub base: Pose,
    pub obstacles: Vec<Body>,
    pub allowed: &'a HashSet<(usize, usize)>,
    /// Links whose pose does not depend on the configuration (the base, bolted to the
    /// cell): they stand on the table by design and are not checked against the cell.
    pub fixed_links: Vec<bool>,
    /// Placed parts the held part is joined to (an interlocking model): it ends inside
    /// them by design, so it is not checked against them.
    pub joined: Vec<usize>,
    pub checks: Cell<u64>,
}

impl<'a> Scene<'a> {
    pub fn new(robot: &'a Robot, base: Pose, obstacles: Vec<Body>, allowed: &'a HashSet<(usize, usize)>) -> Scene<'a> {
        let mut fixed_links = vec![false; robot.links.len()];
        let mut moving = vec![false; robot.links.len()];
        for j in &robot.joints {
            let moves = moving[j.parent] || !matches!(j.drive, super::robot::Drive::None);
            moving[j.child] = moves;
        }
        for (l, fixed) in fixed_links.iter_mut().enumerate() {
            *fixed = !moving[l];
        }
        Scene { robot, base, obstacles, allowed, fixed_links, joined: Vec::new(), checks: Cell::new(0) }
    }

    /// Whether the arm at `q`, carrying `tool` and `held` at the flange, is free of the
    /// cell, the placed parts and itself.
    pub fn valid(&self, q: &[f64], tool: &Attached, held: &Attached) -> bool {
        self.checks.set(self.checks.get() + 1);
        let n = self.robot.links.len();
        if q.iter()
            .zip(&self.robot.variables)
            .any(|(v, var)| !var.continuous && (*v < var.lower - 1e-9 || *v > var.upper + 1e-9))
        {
            return false;
        }
        let mut bodies = arm_bodies(self.robot, &self.base, q, tool);
        let held_from = bodies.len();
        if !held.is_empty() {
            let flange = self.base * self.robot.link_poses(q)[self.robot.flange];
            bodies.extend(held.iter().map(|(pose, shape)| (n + 1, Body::new(flange * pose, shape.clone()))));
        }
        // The cell and the placed parts: broad phase on bounds first.
        for (link, body) in &bodies {
            if *link < n && self.fixed_links[*link] {
                continue;
            }
            let held = *link == n + 1;
            let exempt = |o: &Body| held && o.instance.is_some_and(|i| self.joined.contains(&i));
            if self.obstacles.iter().any(|o| !exempt(o) && collide(body, o)) {
                return false;
            }
        }
        // The arm against itself, the tool and the held part against the arm.
        for a in 0..bodies.len() {
            for b in a + 1..bodies.len() {
                let (la, lb) = (bodies[a].0, bodies[b].0);
                if la == lb || (a >= held_from && b >= held_from) {
                    continue;
                }
                // The held part is in the tool's fingers, and counts as the tool otherwise.
                let key = (la.min(n).min(lb.min(n)), la.min(n).max(lb.min(n)));
                if la.min(n) == lb.min(n) || self.allowed.contains(&key) {
                    continue;
                }
                if collide(&bodies[a].1, &bodies[b].1) {
                    return false;
                }
            }
        }
        true
    }
}

/// A pose from parts.
pub fn pose(translation: nalgebra::Vector3<f64>) -> Pose {
    Isometry3::translation(translation.x, translation.y, translation.z)
}
