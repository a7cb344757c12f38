//! What the arm must not hit during one action: the cell's table and fixtures and the
//! parts placed before it, all in the cell frame; plus the arm itself (outside the
//! allowed-collision matrix), the tool and, while carried, the part.

use std::cell::{Cell, RefCell};
use std::collections::HashSet;

use nalgebra::{Matrix3, Vector3};
use parry3d_f64::bounding_volume::{Aabb, BoundingVolume};
use parry3d_f64::query::{ClosestPoints, closest_points, intersection_test};
use parry3d_f64::shape::SharedShape;
use parry3d_f64::shape::SupportMap;

use super::rng::Rng;
use super::robot::Robot;
use crate::model::Pose;

/// A convex shape placed in the cell, with its bounds.
#[derive(Clone)]
pub struct Body {
    pub pose: Pose,
    pub shape: SharedShape,
    pub aabb: Aabb,
    /// The shape's bounds in its own frame, turned with `pose`: a box around it for the
    /// separating-axis test before the exact one.
    obb: Obb,
    /// The part instance it belongs to, if any.
    pub instance: Option<usize>,
    /// The cell obstacle it belongs to (`table`, a fixture's name), if any.
    pub obstacle: Option<std::sync::Arc<str>>,
}

impl Body {
    pub fn new(pose: Pose, shape: SharedShape) -> Body {
        let aabb = shape.compute_aabb(&pose);
        let obb = Obb::new(&pose, &shape.compute_local_aabb());
        Body { pose, shape, aabb, obb, instance: None, obstacle: None }
    }

    pub fn of_obstacle(mut self, name: std::sync::Arc<str>) -> Body {
        self.obstacle = Some(name);
        self
    }

    pub fn of_instance(mut self, instance: usize) -> Body {
        self.instance = Some(instance);
        self
    }
}

/// Shapes carried at the flange (the tool, and the part it holds): `flange_T_shape`.
pub type Attached = Vec<(Pose, SharedShape)>;

/// [`allowed_collisions`], kept in the world's cache under a hash of everything it
/// depends on (the robot's joints, limits and shapes, the tool's shapes, the samples and
/// the seed): computing it is most of the time it takes to load a robot.
pub fn cached_allowed_collisions(
    world: &dyn crate::source::World,
    robot: &Robot,
    tool: &Attached,
    samples: usize,
    seed: u64,
) -> HashSet<(usize, usize)> {
    let key = acm_key(robot, tool, samples, seed);
    if let Some(pairs) = world.cache_get(&key).and_then(|bytes| parse_acm(&bytes, &key, robot.links.len())) {
        return pairs;
    }
    let allowed = allowed_collisions(robot, tool, samples, seed);
    let mut sorted: Vec<&(usize, usize)> = allowed.iter().collect();
    sorted.sort();
    let mut body = String::new();
    for (a, b) in &sorted {
        body.push_str(&format!("{a} {b}\n"));
    }
    let text = format!("{ACM_HEADER}\n{key}\n{body}end {} {:016x}\n", sorted.len(), fnv1a(body.as_bytes()));
    world.cache_put(&key, text.as_bytes());
    allowed
}

/// Version 2 ends with `end COUNT CHECKSUM`, so that a file cut anywhere (even at a line
/// boundary) or changed is not trusted.
const ACM_HEADER: &str = "asmc allowed-collision matrix 3";

fn fnv1a(bytes: &[u8]) -> u64 {
    fnv1a_extend(FNV_OFFSET, bytes)
}

const FNV_OFFSET: u64 = 0xcbf2_9ce4_8422_2325;

/// FNV-1a over `bytes`, continuing from `hash`.
fn fnv1a_extend(hash: u64, bytes: &[u8]) -> u64 {
    bytes.iter().fold(hash, |hash, &b| (hash ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3))
}

/// The cache key of a robot's allowed-collision matrix: FNV-1a over the bits of every
/// number it depends on (a hash that is the same on every machine and Rust version).
fn acm_key(robot: &Robot, tool: &Attached, samples: usize, seed: u64) -> String {
    let mut hash = FNV_OFFSET;
    let mut eat = |word: u64| hash = fnv1a_extend(hash, &word.to_le_bytes());
    let eat_pose = |eat: &mut dyn FnMut(u64), pose: &Pose| {
        for v in pose.translation.vector.iter().chain(pose.rotation.coords.iter()) {
            eat(v.to_bits());
        }
    };
    eat(samples as u64);
    eat(seed);
    eat(robot.flange as u64);
    for v in &robot.variables {
        eat(v.lower.to_bits());
        eat(v.upper.to_bits());
    }
    for j in &robot.joints {
        eat(j.parent as u64);
        eat(j.child as u64);
        eat(j.kind as u64);
        eat_pose(&mut eat, &j.origin);
        for v in j.axis.iter() {
            eat(v.to_bits());
        }
        match j.drive {
            super::robot::Drive::None => eat(0),
            super::robot::Drive::Variable(v) => eat(1 + v as u64),
            super::robot::Drive::Mimic { variable, multiplier, offset } => {
                eat(1_000_000 + variable as u64);
                eat(multiplier.to_bits());
                eat(offset.to_bits());
            }
        }
    }
    let shapes = robot.links.iter().enumerate().flat_map(|(l, link)| link.shapes.iter().map(move |s| (l, s)));
    for (owner, (pose, shape)) in shapes.chain(tool.iter().map(|s| (usize::MAX, s))) {
        eat(owner as u64);
        eat_pose(&mut eat, pose);
        for p in super::robot::shape_points(shape) {
            for v in p.iter() {
                eat(v.to_bits());
            }
        }
    }
    format!("acm-{hash:016x}")
}

/// A cached matrix, if it is one for `key` over `links` links (and the tool).
fn parse_acm(bytes: &[u8], key: &str, links: usize) -> Option<HashSet<(usize, usize)>> {
    let text = std::str::from_utf8(bytes).ok()?;
    let rest = text.strip_prefix(ACM_HEADER)?.strip_prefix('\n')?.strip_prefix(key)?.strip_prefix('\n')?;
    let end = rest.rfind("end ")?;
    let (body, trailer) = rest.split_at(end);
    if !(body.is_empty() || body.ends_with('\n')) {
        return None;
    }
    let mut fields = trailer.strip_suffix('\n')?.strip_prefix("end ")?.split(' ');
    let count: usize = fields.next()?.parse().ok()?;
    let checksum = u64::from_str_radix(fields.next()?, 16).ok()?;
    if fields.next().is_some() || checksum != fnv1a(body.as_bytes()) {
        return None;
    }
    let pairs: HashSet<(usize, usize)> = body
        .lines()
        .map(|line| {
            let (a, b) = line.split_once(' ')?;
            let (a, b): (usize, usize) = (a.parse().ok()?, b.parse().ok()?);
            (a < b && b <= links).then_some((a, b))
        })
        .collect::<Option<_>>()?;
    (pairs.len() == count && body.lines().count() == count).then_some(pairs)
}

/// Of the sampled configurations, the share in which a link pair collides at or above
/// which it is taken to collide always, as MoveIt's setup assistant does (its default).
pub const ALWAYS_SHARE: f64 = 0.95;

/// Link pairs never checked against each other, as MoveIt's setup assistant finds them.
/// Links bolted together by fixed joints are one rigid body: any two of them, and any
/// two of two such bodies a moving joint joins, are adjacent. Other pairs are allowed
/// when they collide in at least [`ALWAYS_SHARE`] of `samples` random configurations, or
/// in none; each configuration counts once for a pair, however many of their shapes
/// touch. The pseudo-link `links.len()` is the tool, rigid with the flange.
pub fn allowed_collisions(robot: &Robot, tool: &Attached, samples: usize, seed: u64) -> HashSet<(usize, usize)> {
    let n = robot.links.len();
    let body = rigid_bodies(robot);
    let mut allowed: HashSet<(usize, usize)> = HashSet::new();
    let adjacent_bodies: HashSet<(usize, usize)> =
        robot.joints.iter().map(|j| (body[j.parent].min(body[j.child]), body[j.parent].max(body[j.child]))).collect();
    for a in 0..=n {
        for b in a + 1..=n {
            let (x, y) = (body[a].min(body[b]), body[a].max(body[b]));
            if x == y || adjacent_bodies.contains(&(x, y)) {
                allowed.insert((a, b));
            }
        }
    }
    let mut counts = vec![vec![0usize; n + 1]; n + 1];
    let mut hit = vec![vec![false; n + 1]; n + 1];
    let mut rng = Rng::new(seed);
    for _ in 0..samples {
        let q: Vec<f64> = robot.variables.iter().map(|v| rng.range(v.lower, v.upper)).collect();
        let bodies = arm_bodies(robot, &Pose::identity(), &q, tool);
        hit.iter_mut().for_each(|row| row.fill(false));
        for a in 0..bodies.len() {
            for b in a + 1..bodies.len() {
                let (x, y) = (bodies[a].0.min(bodies[b].0), bodies[a].0.max(bodies[b].0));
                if x != y && !hit[x][y] && !allowed.contains(&(x, y)) && collide(&bodies[a].1, &bodies[b].1) {
                    hit[x][y] = true;
                    counts[x][y] += 1;
                }
            }
        }
    }
    let always = (ALWAYS_SHARE * samples as f64).ceil() as usize;
    for (a, row) in counts.iter().enumerate() {
        for (b, &count) in row.iter().enumerate().skip(a + 1) {
            if samples > 0 && (count >= always || count == 0) {
                allowed.insert((a, b));
            }
        }
    }
    allowed
}

/// For each link, and for the tool (`links.len()`, on the flange), the rigid body it
/// belongs to: the lowest link it is bolted to through fixed joints.
fn rigid_bodies(robot: &Robot) -> Vec<usize> {
    let n = robot.links.len();
    let mut body: Vec<usize> = (0..=n).collect();
    fn find(body: &mut [usize], mut x: usize) -> usize {
        while body[x] != x {
            body[x] = body[body[x]];
            x = body[x];
        }
        x
    }
    let join = |body: &mut Vec<usize>, a: usize, b: usize| {
        let (ra, rb) = (find(body, a), find(body, b));
        let (low, high) = (ra.min(rb), ra.max(rb));
        body[high] = low;
    };
    for j in robot.joints.iter().filter(|j| matches!(j.kind, crate::robot::JointKind::Fixed)) {
        join(&mut body, j.parent, j.child);
    }
    join(&mut body, robot.flange, n);
    (0..=n).map(|x| find(&mut body, x)).collect()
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
    /// The obstacles' bounds, for the broad phase.
    index: crate::geometry::GridIndex,
    /// Links whose pose does not depend on the configuration (the base, bolted to the
    /// cell): they stand on the table by design and are not checked against the cell.
    pub fixed_links: Vec<bool>,
    /// Placed parts the held part is joined to (an interlocking model): it ends inside
    /// them by design, so it is not checked against them.
    pub joined: Vec<usize>,
    pub checks: Cell<u64>,
    /// Buffers reused by every check, so that a check allocates nothing.
    work: RefCell<Work>,
    /// Each link shape's own bounds turned with its pose in the link's frame, and whether it
    /// is a ball (found once, not by a downcast per check).
    shape_frames: Vec<Vec<(Obb, bool)>>,
    /// Per link shape, in the order they are placed: the later link shapes it is tested
    /// against (another link, not allowed to touch it) as runs of one link each, and
    /// whether it is tested against the carried shapes (its link may not touch the tool).
    pairs: Vec<(Vec<PartnerRun>, bool)>,
    /// Per link, a sphere in its frame around all its shapes (centre, radius; radius
    /// zero for a link without shapes): two links whose spheres are apart have no shape
    /// pair to test.
    link_spheres: Vec<(Vector3<f64>, f64)>,
    /// For an arm of spheres: the fast check, used while it carries nothing.
    spheres: Option<(super::spheres::SphereArm, RefCell<super::spheres::Workspace>)>,
}

/// Later link shapes of one link that a shape is tested against: the link and the range
/// of their indices among the placed shapes.
type PartnerRun = (usize, std::ops::Range<usize>);

#[derive(Default)]
struct Work {
    poses: Vec<Pose>,
    /// Each link's pose in the cell at the configuration.
    links_at: Vec<Pose>,
    /// Each link's bounding sphere's centre in the cell at the configuration.
    link_centres: Vec<Vector3<f64>>,
    /// Each shape placed at the configuration: owner (a link, `links.len()` for the tool,
    /// `links.len() + 1` for the held part), which shape, its bounds, and its own bounds
    /// turned with it. Its pose, which only parry's exact test needs, is made then.
    placed: Vec<(usize, usize, Aabb, Obb)>,
    /// The carried shapes' spheres, around their bounds.
    carried_spheres: Vec<(Vector3<f64>, f64)>,
    /// Per pair of link shapes (`a * shapes + b`), the direction that last separated them
    /// (zero for none yet): arms move a little between checks, so it mostly still does,
    /// and two support points prove it where GJK would run.
    separating: Vec<Vector3<f64>>,
    /// Local bounds of the carried hulls seen lately, and whether each is a ball. Each
    /// entry holds its shape, so the shape cannot be freed and another take its place while
    /// the entry lives.
    carried_bounds: Vec<(SharedShape, Aabb, bool)>,
}

/// Carried hulls whose bounds are remembered, at most (a scene sees a few tools and parts).
const CARRIED_BOUNDS: usize = 64;

/// `shape`'s local bounds, remembered in `seen` (cleared when it grows past
/// [`CARRIED_BOUNDS`]).
fn carried_local_bounds(seen: &mut Vec<(SharedShape, Aabb, bool)>, shape: &SharedShape) -> (Aabb, bool) {
    if let Some((_, local, ball)) = seen.iter().find(|(s, _, _)| std::sync::Arc::ptr_eq(&s.0, &shape.0)) {
        return (*local, *ball);
    }
    if seen.len() >= CARRIED_BOUNDS {
        seen.clear();
    }
    let (local, ball) = (shape.compute_local_aabb(), shape.as_ball().is_some());
    seen.push((shape.clone(), local, ball));
    (local, ball)
}

/// The bounds of a shape whose own bounds turned with it are `obb`: those turned bounds'
/// bounds, looser, never smaller (and exact for a box); a ball's are exact. Exact bounds
/// cost a pass over a hull's vertices, and six support points of a cylinder (most of a
/// check's time on the stdlib arm).
fn placed_bounds(obb: &Obb, ball: bool) -> Aabb {
    let reach = if ball { obb.half } else { obb.axes.abs() * obb.half };
    Aabb::new((obb.centre - reach).into(), (obb.centre + reach).into())
}

/// A shape's bounds in its own frame, turned with it: centre, axes (the pose's rotation
/// as a matrix, computed once per placement) and half extents.
#[derive(Copy, Clone, Debug)]
struct Obb {
    centre: Vector3<f64>,
    axes: Matrix3<f64>,
    half: Vector3<f64>,
}

impl Obb {
    fn new(pose: &Pose, local: &Aabb) -> Obb {
        Obb {
            centre: (pose * local.center()).coords,
            axes: *pose.rotation.to_rotation_matrix().matrix(),
            half: local.half_extents(),
        }
    }

    /// The box moved by the rigid motion `rotation`, `translation`.
    fn turned(&self, rotation: &Matrix3<f64>, translation: &Vector3<f64>) -> Obb {
        Obb { centre: rotation * self.centre + translation, axes: rotation * self.axes, half: self.half }
    }
}

/// Whether two oriented boxes are apart: the separating-axis test (Gottschalk et al.,
/// 1996), 15 axes. The shapes lie inside their boxes, so boxes apart means shapes apart;
/// boxes within `SLACK` of touching are left to the exact test, as are nearly parallel
/// edges (their cross product is padded), so rounding never decides.
fn boxes_apart(a: &Obb, b: &Obb) -> bool {
    const SLACK: f64 = 1e-9;
    let (ha, hb) = (&a.half, &b.half);
    // B's axes in A's frame, and the centres' offset in A's frame.
    let r = a.axes.transpose() * b.axes;
    let t = a.axes.transpose() * (b.centre - a.centre);
    let abs = r.map(|x| x.abs() + 1e-12);
    for i in 0..3 {
        let reach = ha[i] + hb[0] * abs[(i, 0)] + hb[1] * abs[(i, 1)] + hb[2] * abs[(i, 2)];
        if t[i].abs() > reach + SLACK {
            return true;
        }
    }
    for j in 0..3 {
        let reach = ha[0] * abs[(0, j)] + ha[1] * abs[(1, j)] + ha[2] * abs[(2, j)] + hb[j];
        let along = t[0] * r[(0, j)] + t[1] * r[(1, j)] + t[2] * r[(2, j)];
        if along.abs() > reach + SLACK {
            return true;
        }
    }
    for i in 0..3 {
        let (i1, i2) = ((i + 1) % 3, (i + 2) % 3);
        for j in 0..3 {
            let (j1, j2) = ((j + 1) % 3, (j + 2) % 3);
            let reach = ha[i1] * abs[(i2, j)] + ha[i2] * abs[(i1, j)] + hb[j1] * abs[(i, j2)] + hb[j2] * abs[(i, j1)];
            let along = t[i2] * r[(i1, j)] - t[i1] * r[(i2, j)];
            if along.abs() > reach + SLACK {
                return true;
            }
        }
    }
    false
}

/// How far apart two link shapes may be for their separating direction to be kept.
const SEPARATION_LOOKUP: f64 = 10.0;

/// Whether the plane normal to `d` separates the shapes: the farthest point of `a` along
/// `d` falls short of the nearest point of `b`, by more than rounding.
fn planes_apart(pose_a: &Pose, a: &dyn SupportMap, pose_b: &Pose, b: &dyn SupportMap, d: &Vector3<f64>) -> bool {
    let reach_a = a.support_point(pose_a, d).coords.dot(d);
    let start_b = b.support_point(pose_b, &-d).coords.dot(d);
    reach_a + 1e-9 * d.norm() < start_b
}

/// A sphere around `shapes` (each at its pose in one frame): centred on their bounds'
/// centre, through the farthest corner of any shape's own bounds. A shape lies inside
/// its bounds, and the bounds' corners inside the sphere. Zero radius for no shapes.
fn bounding_sphere(shapes: &[(Pose, SharedShape)]) -> (Vector3<f64>, f64) {
    let corners: Vec<Vector3<f64>> = shapes
        .iter()
        .flat_map(|(pose, shape)| {
            let local = shape.compute_local_aabb();
            local.vertices().into_iter().map(move |v| (pose * v).coords)
        })
        .collect();
    let Some(first) = corners.first() else { return (Vector3::zeros(), 0.0) };
    let (mut min, mut max) = (*first, *first);
    for c in &corners {
        min = min.inf(c);
        max = max.sup(c);
    }
    let centre = (min + max) / 2.0;
    let radius = corners.iter().map(|c| (c - centre).norm()).fold(0.0, f64::max);
    (centre, radius * (1.0 + 1e-12) + 1e-12)
}

/// A parry bounding box as the model's, for the grid index.
fn model_aabb(b: &Aabb) -> crate::model::Aabb {
    crate::model::Aabb { min: b.mins.coords, max: b.maxs.coords }
}

impl<'a> Scene<'a> {
    pub fn new(robot: &'a Robot, base: Pose, obstacles: Vec<Body>, allowed: &HashSet<(usize, usize)>) -> Scene<'a> {
        let mut fixed_links = vec![false; robot.links.len()];
        let mut moving = vec![false; robot.links.len()];
        for j in &robot.joints {
            let moves = moving[j.parent] || !matches!(j.drive, super::robot::Drive::None);
            moving[j.child] = moves;
        }
        for (l, fixed) in fixed_links.iter_mut().enumerate() {
            *fixed = !moving[l];
        }
        let index = crate::geometry::GridIndex::new(obstacles.iter().map(|o| model_aabb(&o.aabb)).collect());
        let side = robot.links.len() + 1;
        let mut table = vec![false; side * side];
        for &(a, b) in allowed {
            if a < side && b < side {
                table[a * side + b] = true;
                table[b * side + a] = true;
            }
        }
        let owners: Vec<usize> =
            robot.links.iter().enumerate().flat_map(|(l, link)| std::iter::repeat_n(l, link.shapes.len())).collect();
        let n = robot.links.len();
        let pairs = (0..owners.len())
            .map(|a| {
                let mut runs: Vec<PartnerRun> = Vec::new();
                for b in
                    (a + 1..owners.len()).filter(|&b| owners[a] != owners[b] && !table[owners[a] * side + owners[b]])
                {
                    match runs.last_mut() {
                        Some((link, range)) if *link == owners[b] && range.end == b => range.end = b + 1,
                        _ => runs.push((owners[b], b..b + 1)),
                    }
                }
                (runs, !table[owners[a] * side + n])
            })
            .collect();
        let link_spheres = robot.links.iter().map(|link| bounding_sphere(&link.shapes)).collect();
        let spheres = super::spheres::SphereArm::new(robot, base, &obstacles, &|a, b| table[a * side + b])
            .map(|arm| (arm, RefCell::new(super::spheres::Workspace::default())));
        Scene {
            robot,
            base,
            obstacles,
            index,

            pairs,
            link_spheres,
            fixed_links,
            joined: Vec::new(),
            checks: Cell::new(0),
            work: RefCell::new(Work::default()),
            shape_frames: robot
                .links
                .iter()
                .map(|l| {
                    let frame = |(pose, shape): &(Pose, SharedShape)| {
                        (Obb::new(pose, &shape.compute_local_aabb()), shape.as_ball().is_some())
                    };
                    l.shapes.iter().map(frame).collect()
                })
                .collect(),
            spheres,
        }
    }

    /// Whether the arm at `q`, carrying `tool` and `held` at the flange, is free of the
    /// cell, the placed parts and itself.
    pub fn valid(&self, q: &[f64], tool: &Attached, held: &Attached) -> bool {
        self.collision(q, tool, held).is_none()
    }

    /// What the arm at `q` hits first, if anything (see [`Scene::valid`]). An arm of
    /// spheres that carries nothing is checked by the fast analytic path
    /// ([`super::spheres`]); the answer is the same.
    pub fn collision(&self, q: &[f64], tool: &Attached, held: &Attached) -> Option<Contact> {
        if let Some((arm, work)) = &self.spheres
            && tool.is_empty()
            && held.is_empty()
        {
            self.checks.set(self.checks.get() + 1);
            return arm.collision(q, &mut work.borrow_mut());
        }
        self.collision_exact(q, tool, held)
    }

    /// Which of `states` collide, bit `l` for `states[l]`: [`Scene::collision`] for each,
    /// [`super::spheres::LANES`] at a time where the arm is of spheres and carries nothing.
    pub fn collisions(&self, states: &[&[f64]], tool: &Attached, held: &Attached) -> u32 {
        match &self.spheres {
            Some((arm, work)) if tool.is_empty() && held.is_empty() => {
                self.checks.set(self.checks.get() + states.len() as u64);
                let mut work = work.borrow_mut();
                let mut hits = 0;
                for (k, chunk) in states.chunks(super::spheres::LANES).enumerate() {
                    hits |= arm.collisions(chunk, &mut work) << (k * super::spheres::LANES);
                }
                hits
            }
            _ => states
                .iter()
                .enumerate()
                .filter(|(_, q)| self.collision(q, tool, held).is_some())
                .fold(0, |hits, (l, _)| hits | 1 << l),
        }
    }

    /// Whether every one of `states` is valid ([`Scene::valid`]), stopping at the first
    /// that is not; [`super::spheres::LANES`] at a time where [`Scene::collisions`] is.
    pub fn all_valid(&self, states: &[&[f64]], tool: &Attached, held: &Attached) -> bool {
        match &self.spheres {
            Some((arm, work)) if tool.is_empty() && held.is_empty() => {
                let mut work = work.borrow_mut();
                states.chunks(super::spheres::LANES).all(|chunk| {
                    self.checks.set(self.checks.get() + chunk.len() as u64);
                    !arm.any_collision(chunk, &mut work)
                })
            }
            _ => states.iter().all(|q| self.valid(q, tool, held)),
        }
    }

    /// [`Scene::collision`] through parry, shape by shape, for any arm: the reference the
    /// fast path is tested against.
    pub fn collision_exact(&self, q: &[f64], tool: &Attached, held: &Attached) -> Option<Contact> {
        self.checks.set(self.checks.get() + 1);
        let n = self.robot.links.len();
        if let Some(k) = q
            .iter()
            .zip(&self.robot.variables)
            .position(|(v, var)| !var.continuous && (*v < var.lower - 1e-9 || *v > var.upper + 1e-9))
        {
            return Some(Contact::Limit(k));
        }
        let mut work = self.work.borrow_mut();
        let Work { poses, links_at, link_centres, placed, carried_spheres, separating, carried_bounds } = &mut *work;
        self.robot.link_poses_into(q, poses);
        placed.clear();
        links_at.clear();
        link_centres.clear();
        // One rotation matrix per link; its shapes' boxes are turned with it.
        for (l, frames) in self.shape_frames.iter().enumerate() {
            let at = self.base * poses[l];
            let rotation = *at.rotation.to_rotation_matrix().matrix();
            let t = at.translation.vector;
            links_at.push(at);
            link_centres.push(rotation * self.link_spheres[l].0 + t);
            for (k, (in_link, ball)) in frames.iter().enumerate() {
                let obb = in_link.turned(&rotation, &t);
                placed.push((l, k, placed_bounds(&obb, *ball), obb));
            }
        }
        let flange = self.base * poses[self.robot.flange];
        for (owner, carried) in [(n, tool), (n + 1, held)] {
            for (k, (pose, shape)) in carried.iter().enumerate() {
                let (local, ball) = carried_local_bounds(carried_bounds, shape);
                let obb = Obb::new(&(flange * pose), &local);
                placed.push((owner, k, placed_bounds(&obb, ball), obb));
            }
        }
        let links_at = &*links_at;
        let shape_at = |owner: usize, k: usize| -> (Pose, &SharedShape) {
            let (pose, shape) = if owner < n {
                let (pose, shape) = &self.robot.links[owner].shapes[k];
                return (links_at[owner] * pose, shape);
            } else if owner == n {
                &tool[k]
            } else {
                &held[k]
            };
            (flange * pose, shape)
        };
        // The cell and the placed parts: broad phase through the grid, then the shapes.
        // A link whose bounding sphere's box meets no obstacle's bounds has no shape that
        // does (its shapes' bounds lie in that box): one query for all of them.
        let mut link_clear: Option<(usize, bool)> = None;
        for &(owner, k, aabb, obb) in placed.iter() {
            if owner < n && self.fixed_links[owner] {
                continue;
            }
            if owner < n {
                if link_clear.is_none_or(|(link, _)| link != owner) {
                    let (centre, radius) = (link_centres[owner], self.link_spheres[owner].1);
                    let around = Aabb::from_half_extents(centre.into(), Vector3::repeat(radius));
                    let mut near = |i: usize| self.obstacles[i].aabb.intersects(&around);
                    link_clear = Some((owner, !self.index.any(&model_aabb(&around), &mut near)));
                }
                if link_clear.is_some_and(|(_, clear)| clear) {
                    continue;
                }
            }
            let carried = owner == n + 1;
            let mut obstacle = 0;
            let hit = self.index.any(&model_aabb(&aabb), &mut |i| {
                let o = &self.obstacles[i];
                let exempt = carried && o.instance.is_some_and(|p| self.joined.contains(&p));
                obstacle = i;
                !exempt && o.aabb.intersects(&aabb) && !boxes_apart(&obb, &o.obb) && {
                    let (pose, shape) = shape_at(owner, k);
                    intersection_test(&pose, &**shape, &o.pose, &*o.shape).unwrap_or(true)
                }
            });
            if hit {
                return Some(Contact::Obstacle { owner: self.owner(owner), obstacle });
            }
        }
        // The arm against itself, and the tool and the held part against the arm; the held
        // part is in the tool's fingers and otherwise counts as the tool.
        // The pairs come from `pairs`, fixed for the arm's own shapes; the carried shapes
        // (placed after them) meet every link shape not allowed to touch the tool. The
        // order is that of all pairs `a < b`, so the first contact found is the same.
        let links_end = self.pairs.len();
        separating.resize(links_end * links_end, Vector3::zeros());
        let mut test = |a: usize, b: usize| {
            let (pa, pb) = (&placed[a], &placed[b]);
            if !pa.2.intersects(&pb.2) || boxes_apart(&pa.3, &pb.3) {
                return false;
            }
            let ((pose_a, sa), (pose_b, sb)) = (shape_at(pa.0, pa.1), shape_at(pb.0, pb.1));
            if b >= links_end {
                return intersection_test(&pose_a, &**sa, &pose_b, &**sb).unwrap_or(true);
            }
            let slot = &mut separating[a * links_end + b];
            let maps = sa.as_support_map().zip(sb.as_support_map());
            if let Some((ma, mb)) = maps
                && *slot != Vector3::zeros()
                && planes_apart(&pose_a, ma, &pose_b, mb, slot)
            {
                return false;
            }
            let hit = intersection_test(&pose_a, &**sa, &pose_b, &**sb).unwrap_or(true);
            if !hit
                && maps.is_some()
                && let Ok(ClosestPoints::WithinMargin(on_a, on_b)) =
                    closest_points(&pose_a, &**sa, &pose_b, &**sb, SEPARATION_LOOKUP)
            {
                *slot = on_b - on_a;
            }
            hit
        };
        // Spheres apart by more than rounding: nothing inside them meets.
        let apart = |(ca, ra): (Vector3<f64>, f64), (cb, rb): (Vector3<f64>, f64)| {
            let reach = ra + rb + 1e-9;
            (ca - cb).norm_squared() > reach * reach
        };
        let sphere_of_link = |l: usize| (link_centres[l], self.link_spheres[l].1);
        // The carried shapes' spheres: around their bounds in the cell.
        carried_spheres.clear();
        carried_spheres.extend(placed[links_end..].iter().map(|p| (p.2.center().coords, p.2.half_extents().norm())));
        for a in 0..links_end {
            let (runs, meets_tool) = &self.pairs[a];
            let own = sphere_of_link(placed[a].0);
            let linked =
                runs.iter().filter(|(link, _)| !apart(own, sphere_of_link(*link))).flat_map(|(_, r)| r.clone());
            let carried = if *meets_tool { links_end..placed.len() } else { 0..0 };
            let carried = carried.filter(|&b| !apart(own, carried_spheres[b - links_end]));
            if let Some(b) = linked.chain(carried).find(|&b| test(a, b)) {
                return Some(Contact::Itself(self.owner(placed[a].0), self.owner(placed[b].0)));
            }
        }
        None
    }

    fn owner(&self, index: usize) -> Owner {
        let n = self.robot.links.len();
        if index < n {
            Owner::Link(index)
        } else if index == n {
            Owner::Tool
        } else {
            Owner::Held
        }
    }

    /// What the arm at `q` hits, in words (see [`Scene::describe`]), if anything.
    pub fn explain(
        &self,
        q: &[f64],
        tool: &Attached,
        held: &Attached,
        names: &dyn Fn(usize) -> String,
    ) -> Option<String> {
        self.collision(q, tool, held).map(|contact| self.describe(&contact, names))
    }

    /// `contact` in words, naming links and obstacles (`names`: a placed part's name by
    /// instance).
    pub fn describe(&self, contact: &Contact, names: &dyn Fn(usize) -> String) -> String {
        let owner = |o: &Owner| match o {
            Owner::Link(l) => format!("link `{}`", self.robot.links[*l].name),
            Owner::Tool => "the tool".to_string(),
            Owner::Held => "the part it holds".to_string(),
        };
        match contact {
            Contact::Limit(k) => format!("joint `{}` is beyond its limits", self.robot.variables[*k].name),
            Contact::Obstacle { owner: o, obstacle } => {
                let body = &self.obstacles[*obstacle];
                let what = match (body.instance, &body.obstacle) {
                    (Some(instance), _) => format!("part `{}`", names(instance)),
                    (None, Some(name)) => format!("`{name}` of the cell"),
                    (None, None) => "the cell".to_string(),
                };
                format!("{} hits {what}", owner(o))
            }
            Contact::Itself(a, b) => format!("{} hits {}", owner(a), owner(b)),
        }
    }
}

/// Who touches what when a configuration is not valid.
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum Contact {
    /// The variable is outside its limits.
    Limit(usize),
    /// `obstacle` indexes [`Scene::obstacles`].
    Obstacle {
        owner: Owner,
        obstacle: usize,
    },
    Itself(Owner, Owner),
}

#[derive(Copy, Clone, Debug, PartialEq)]
pub enum Owner {
    Link(usize),
    Tool,
    Held,
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Translation3, UnitQuaternion};
    use parry3d_f64::shape::Cuboid;

    /// Every shape pair the check may test, tested with parry and nothing else: the
    /// reference the check's filters (grid, bounds, boxes, link spheres, kept separating
    /// directions) must agree with.
    fn collides_naively(scene: &Scene, q: &[f64], tool: &Attached, allowed: &HashSet<(usize, usize)>) -> bool {
        let robot = scene.robot;
        let poses = robot.link_poses(q);
        let n = robot.links.len();
        let mut shapes: Vec<(usize, Pose, &SharedShape)> = Vec::new();
        for (l, link) in robot.links.iter().enumerate() {
            for (pose, shape) in &link.shapes {
                shapes.push((l, scene.base * poses[l] * pose, shape));
            }
        }
        let flange = scene.base * poses[robot.flange];
        shapes.extend(tool.iter().map(|(pose, shape)| (n, flange * pose, shape)));
        let meets = |pa: &Pose, a: &SharedShape, pb: &Pose, b: &SharedShape| {
            intersection_test(pa, &**a, pb, &**b).unwrap_or(true)
        };
        let allowed = |a: usize, b: usize| allowed.contains(&(a.min(b), a.max(b)));
        let against_cell = shapes
            .iter()
            .filter(|(l, _, _)| *l == n || !scene.fixed_links[*l])
            .any(|(_, p, s)| scene.obstacles.iter().any(|o| meets(p, s, &o.pose, &o.shape)));
        let itself = shapes.iter().enumerate().any(|(i, (la, pa, sa))| {
            shapes[i + 1..].iter().any(|(lb, pb, sb)| la != lb && !allowed(*la, *lb) && meets(pa, sa, pb, sb))
        });
        against_cell || itself
    }

    #[test]
    fn the_check_agrees_with_testing_every_shape_pair() {
        let path = crate::stdlib::module_path("robots").expect("std::robots").with_file_name("urdf/kr5_sixx.urdf");
        let span = crate::source::Span::new(crate::source::FileId(0), 0, 0);
        let robot = Robot::load(&crate::source::FsWorld, &path, "flange", span).expect("the stdlib arm loads");
        let mut rng = Rng::new(11);
        // A tool of two fingers at the flange, and boxes and cylinders around the arm.
        let tool: Attached = vec![
            (Pose::translation(0.03, 0.0, 0.06), SharedShape::cuboid(0.01, 0.02, 0.05)),
            (Pose::translation(-0.03, 0.0, 0.06), SharedShape::cuboid(0.01, 0.02, 0.05)),
        ];
        let obstacles: Vec<Body> = (0..12)
            .map(|k| {
                let pose = Pose::from_parts(
                    Translation3::new(rng.range(-0.6, 0.6), rng.range(-0.6, 0.6), rng.range(0.0, 0.8)),
                    UnitQuaternion::from_euler_angles(rng.range(-3.0, 3.0), rng.range(-3.0, 3.0), rng.range(-3.0, 3.0)),
                );
                let shape = if k % 2 == 0 {
                    SharedShape::cuboid(rng.range(0.01, 0.1), rng.range(0.01, 0.1), rng.range(0.01, 0.1))
                } else {
                    SharedShape::cylinder(rng.range(0.01, 0.1), rng.range(0.01, 0.05))
                };
                Body::new(pose, shape)
            })
            .collect();
        // Adjacent links only: most other pairs stay in play.
        let allowed: HashSet<(usize, usize)> = robot.adjacent_links().into_iter().collect();
        let scene = Scene::new(&robot, Pose::identity(), obstacles, &allowed);
        // Random states, each followed by a few small steps: the check keeps what separated
        // two shapes from one state to the next, so it is tested where that still holds and
        // where it just stopped holding.
        let (mut hits, mut states) = (0, 0);
        for _ in 0..1000 {
            let mut q: Vec<f64> = robot.variables.iter().map(|v| rng.range(v.lower, v.upper)).collect();
            for _ in 0..4 {
                let said =
                    scene.collision_exact(&q, &tool, &Vec::new()).is_some_and(|c| !matches!(c, Contact::Limit(_)));
                assert_eq!(said, collides_naively(&scene, &q, &tool, &allowed), "at {q:?}");
                hits += said as usize;
                states += 1;
                for (x, v) in q.iter_mut().zip(&robot.variables) {
                    *x = (*x + rng.range(-0.02, 0.02)).clamp(v.lower, v.upper);
                }
            }
        }
        assert!(hits > states / 10 && hits < states * 9 / 10, "{hits} of {states} collide: the test needs both");
    }

    #[test]
    fn boxes_apart_only_where_parry_finds_them_apart() {
        let mut rng = Rng::new(3);
        let mut apart = 0;
        for _ in 0..20_000 {
            let mut pose = || {
                Pose::from_parts(
                    Translation3::new(rng.range(-0.3, 0.3), rng.range(-0.3, 0.3), rng.range(-0.3, 0.3)),
                    UnitQuaternion::from_euler_angles(rng.range(-3.0, 3.0), rng.range(-3.0, 3.0), rng.range(-3.0, 3.0)),
                )
            };
            let (pa, pb) = (pose(), pose());
            let a = SharedShape::cuboid(rng.range(0.01, 0.2), rng.range(0.01, 0.2), rng.range(0.01, 0.2));
            let b = SharedShape::cylinder(rng.range(0.01, 0.2), rng.range(0.01, 0.2));
            let (la, lb) = (a.compute_local_aabb(), b.compute_local_aabb());
            let hit = intersection_test(&pa, &*a, &pb, &*b).expect("supported");
            let boxes_hit =
                intersection_test(&pa, &Cuboid::new(la.half_extents()), &pb, &Cuboid::new(lb.half_extents()))
                    .expect("supported");
            let said = boxes_apart(&Obb::new(&pa, &la), &Obb::new(&pb, &lb));
            assert!(!(said && hit), "apart, yet parry finds the shapes touching");
            assert_eq!(said, !boxes_hit, "the boxes' own test");
            apart += said as usize;
        }
        assert!(apart > 5_000 && apart < 19_000, "{apart}");
    }
}
