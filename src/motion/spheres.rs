//! The fast collision check for an arm made of spheres (a spherized URDF, as motion
//! benchmarks use) among spheres, boxes and cylinders: forward kinematics specialised at
//! load (fixed joints folded into the spheres' offsets, rotation matrices, no allocation),
//! sphere centres kept as structure-of-arrays, and exact analytic tests with no dispatch:
//! sphere–sphere, sphere–box (the box's closest point), sphere–cylinder (axial and radial
//! gaps). Each link's bounding sphere is tested before its spheres. Any other obstacle
//! shape goes through parry, so the answer is always the exact one for the shapes given.

use nalgebra::{Matrix3, Point3, Vector3};
use parry3d_f64::query::intersection_test;
use parry3d_f64::shape::{Ball, SharedShape};

use super::robot::{Drive, JointKind, Robot};
use super::scene::{Body, Contact, Owner};
use crate::pose::Pose;

mod lanes;
pub use lanes::LANES;

/// A rigid transform as a rotation matrix and a translation: composing two costs 36
/// multiplications, half a quaternion product's work once points are moved by it.
#[derive(Copy, Clone, Debug)]
struct Frame {
    rotation: Matrix3<f64>,
    translation: Vector3<f64>,
}

impl Frame {
    fn of(pose: &Pose) -> Frame {
        Frame { rotation: *pose.rotation.to_rotation_matrix().matrix(), translation: pose.translation.vector }
    }

    fn then(&self, other: &Frame) -> Frame {
        Frame {
            rotation: self.rotation * other.rotation,
            translation: self.rotation * other.translation + self.translation,
        }
    }

    fn apply(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.rotation * p + self.translation
    }
}

/// A joint that moves, with the fixed joints between it and its moving parent folded in.
#[derive(Clone, Debug)]
struct MovingJoint {
    /// The frame it hangs from (0 is the base).
    parent: usize,
    /// `parent_frame_T_joint` at zero.
    origin: Frame,
    axis: Vector3<f64>,
    prismatic: bool,
    drive: Drive,
    /// For a revolute joint, the origin's rotation times the axis's cross-product matrix
    /// K and times K²: by Rodrigues, `origin · R(θ) = O + sin θ · OK + (1 − cos θ) · OK²`,
    /// 18 multiplications where a product of rotations takes 27.
    ok: Matrix3<f64>,
    ok2: Matrix3<f64>,
}

impl MovingJoint {
    /// `parent_frame_T_child_frame` at the joint's value.
    #[inline]
    fn at(&self, value: f64) -> Frame {
        if self.prismatic {
            Frame {
                rotation: self.origin.rotation,
                translation: self.origin.translation + self.origin.rotation * (self.axis * value),
            }
        } else {
            let (s, c) = value.sin_cos();
            Frame {
                rotation: self.origin.rotation + self.ok * s + self.ok2 * (1.0 - c),
                translation: self.origin.translation,
            }
        }
    }
}

/// An obstacle, in the form its test needs.
#[derive(Clone, Debug)]
enum Solid {
    Sphere {
        centre: Vector3<f64>,
        radius: f64,
    },
    /// `to_local` maps world points into the box's frame.
    Box {
        centre: Vector3<f64>,
        to_local: Matrix3<f64>,
        half: Vector3<f64>,
    },
    Cylinder {
        centre: Vector3<f64>,
        axis: Vector3<f64>,
        half_height: f64,
        radius: f64,
    },
    /// Any other shape: parry decides.
    Other(usize),
}

impl Solid {
    /// Whether a ball at `c` of radius `r` meets the solid (touching counts).
    #[inline(always)]
    fn meets(&self, c: &Vector3<f64>, r: f64, bodies: &[Body]) -> bool {
        match self {
            Solid::Sphere { centre, radius } => (c - centre).norm_squared() <= (r + radius) * (r + radius),
            Solid::Box { centre, to_local, half } => {
                let local = to_local * (c - centre);
                let outside = Vector3::new(
                    (local.x.abs() - half.x).max(0.0),
                    (local.y.abs() - half.y).max(0.0),
                    (local.z.abs() - half.z).max(0.0),
                );
                outside.norm_squared() <= r * r
            }
            Solid::Cylinder { centre, axis, half_height, radius } => {
                let d = c - centre;
                let along = d.dot(axis);
                let radial = (d - axis * along).norm();
                let gap_axial = (along.abs() - half_height).max(0.0);
                let gap_radial = (radial - radius).max(0.0);
                gap_axial * gap_axial + gap_radial * gap_radial <= r * r
            }
            Solid::Other(k) => ball_meets_body(c, r, &bodies[*k]),
        }
    }
}

/// One link's spheres: a range of the sphere arrays.
#[derive(Clone, Debug)]
struct LinkSpheres {
    link: usize,
    start: usize,
    end: usize,
    /// Its pose does not depend on the configuration: not checked against the cell.
    fixed: bool,
}

impl LinkSpheres {
    /// Its spheres' indices into the sphere arrays.
    fn spheres(&self) -> std::ops::Range<usize> {
        self.start..self.end
    }
}

/// Two rigid bodies of the arm to test against each other (see `SphereArm::body_pairs`).
type BodyPair = (usize, usize, Vec<SphereToBody>);

/// A sphere of one body, the reach squared from it to the other body's bounding sphere,
/// and the other's spheres it may not touch, each with the pair's reach squared.
type SphereToBody = (usize, f64, Vec<(usize, f64)>);

/// The spheres of one frame: a rigid body of the arm.
#[derive(Clone, Debug)]
struct RigidBody {
    frame: usize,
    /// Its spheres: one run of the sphere arrays.
    run: std::ops::Range<usize>,
    centre: Vector3<f64>,
    radius: f64,
    fixed: bool,
}

/// An arm of spheres in a cell of solids, ready to check configurations.
pub struct SphereArm {
    /// `cell_T_base`.
    base: Frame,
    joints: Vec<MovingJoint>,
    /// Variables' limits, for the limit check.
    limits: Vec<(f64, f64, bool)>,
    /// Per sphere: its frame and centre in that frame (structure of arrays), and radius.
    frame_of: Vec<usize>,
    local: [Vec<f64>; 3],
    radius: Vec<f64>,
    links: Vec<LinkSpheres>,
    /// Pairs of `links` indices to test against each other (for the peer's export).
    pairs: Vec<(usize, usize)>,
    /// Per sphere: its link.
    link_of: Vec<usize>,
    /// The rigid bodies: the spheres of each frame, with their bounding sphere. A check
    /// tests bodies, not links: a gripper of ten links bolted together is one body.
    bodies_of_arm: Vec<RigidBody>,
    /// Pairs of `bodies_of_arm` indices, each with what to test when their bounding
    /// spheres meet: per sphere of the first, the reach squared from it to the second's
    /// bounding sphere, and the spheres of the second it may not touch, each with the
    /// pair's reach squared.
    body_pairs: Vec<BodyPair>,
    /// Spheres of one body that always meet and may not: every configuration collides.
    always: Option<Contact>,
    solids: Vec<Solid>,
    /// Each solid's bounding sphere (centre x, y, z and radius), flat: the first test
    /// of a link against the cell.
    solid_bounds: [Vec<f64>; 4],
    bodies: Vec<Body>,
    /// The same arm and cell in f32, for checking [`LANES`] states at once; `None` where
    /// f32 would not do (see [`lanes::LaneArm::new`]).
    lanes: Option<lanes::LaneArm>,
}

/// Buffers a check writes into: one per thread.
#[derive(Default, Clone)]
pub struct Workspace {
    frames: Vec<Frame>,
    world: [Vec<f64>; 3],
    body_centres: Vec<Vector3<f64>>,
    /// Per body, whether its spheres are in `world` for this check.
    placed: Vec<bool>,
    /// Per solid, whether a body's bounding sphere meets the solid's.
    near: Vec<bool>,
    lanes: lanes::LaneWork,
}

impl SphereArm {
    /// The fast check for `robot` at `base` among `obstacles`, with `allowed` link pairs
    /// (a dense `(links + 1)²` table, as [`super::scene::Scene`] keeps it) never tested;
    /// `None` unless every collision shape of the robot is a sphere.
    pub fn new(
        robot: &Robot,
        base: Pose,
        obstacles: &[Body],
        allowed: &dyn Fn(usize, usize) -> bool,
    ) -> Option<SphereArm> {
        if robot.links.iter().flat_map(|l| &l.shapes).any(|(_, s)| s.as_ball().is_none()) {
            return None;
        }
        // Each link's frame and its fixed offset from it.
        let identity = Frame::of(&Pose::identity());
        let mut link_frame: Vec<(usize, Frame)> = vec![(0, identity); robot.links.len()];
        let mut moved = vec![false; robot.links.len()];
        let mut joints = Vec::new();
        for j in &robot.joints {
            let (parent_frame, parent_offset) = link_frame[j.parent];
            let origin = parent_offset.then(&Frame::of(&j.origin));
            if j.kind == JointKind::Fixed || matches!(j.drive, Drive::None) {
                link_frame[j.child] = (parent_frame, origin);
                moved[j.child] = moved[j.parent];
            } else {
                let axis = j.axis.into_inner();
                let k = axis.cross_matrix();
                joints.push(MovingJoint {
                    parent: parent_frame,
                    origin,
                    axis,
                    prismatic: j.kind == JointKind::Prismatic,
                    drive: j.drive,
                    ok: origin.rotation * k,
                    ok2: origin.rotation * k * k,
                });
                link_frame[j.child] = (joints.len(), identity);
                moved[j.child] = true;
            }
        }
        let mut arm = SphereArm {
            base: Frame::of(&base),
            joints,
            limits: robot.variables.iter().map(|v| (v.lower, v.upper, v.continuous)).collect(),
            frame_of: Vec::new(),
            local: Default::default(),
            radius: Vec::new(),
            links: Vec::new(),
            pairs: Vec::new(),
            link_of: Vec::new(),
            bodies_of_arm: Vec::new(),
            body_pairs: Vec::new(),
            always: None,
            solids: Vec::new(),
            solid_bounds: Default::default(),
            bodies: obstacles.to_vec(),
            lanes: None,
        };
        // Links in the order of their frames, so that each frame's spheres are one run
        // of the arrays: a body is placed by one loop with one transform.
        let mut by_frame: Vec<usize> = (0..robot.links.len()).collect();
        by_frame.sort_by_key(|&l| link_frame[l].0);
        for l in by_frame {
            let link = &robot.links[l];
            if link.shapes.is_empty() {
                continue;
            }
            let (frame, offset) = link_frame[l];
            let start = arm.radius.len();
            for (pose, shape) in &link.shapes {
                let ball = shape.as_ball().expect("checked above");
                let c = offset.apply(&pose.translation.vector);
                arm.frame_of.push(frame);
                for k in 0..3 {
                    arm.local[k].push(c[k]);
                }
                arm.radius.push(ball.radius);
            }
            arm.links.push(LinkSpheres { link: l, start, end: arm.radius.len(), fixed: !moved[l] });
        }
        for a in 0..arm.links.len() {
            for b in a + 1..arm.links.len() {
                if !allowed(arm.links[a].link, arm.links[b].link) {
                    arm.pairs.push((a, b));
                }
            }
        }
        arm.group_bodies(allowed, &moved);
        arm.solids = obstacles.iter().enumerate().map(|(k, b)| solid(k, b)).collect();
        for (solid, body) in arm.solids.iter().zip(obstacles) {
            let (centre, radius) = match solid {
                Solid::Sphere { centre, radius } => (*centre, *radius),
                Solid::Box { centre, half, .. } => (*centre, half.norm()),
                Solid::Cylinder { centre, half_height, radius, .. } => (*centre, half_height.hypot(*radius)),
                Solid::Other(_) => {
                    let (min, max) = (body.aabb.mins.coords, body.aabb.maxs.coords);
                    ((min + max) / 2.0, (max - min).norm() / 2.0)
                }
            };
            for k in 0..3 {
                arm.solid_bounds[k].push(centre[k]);
            }
            arm.solid_bounds[3].push(radius);
        }
        arm.lanes = lanes::LaneArm::new(&arm);
        Some(arm)
    }

    /// Groups the spheres by frame into rigid bodies, and lists the sphere pairs to test
    /// between bodies and within each (links not allowed to touch).
    fn group_bodies(&mut self, allowed: &dyn Fn(usize, usize) -> bool, moved: &[bool]) {
        self.link_of = vec![0; self.radius.len()];
        for link in &self.links {
            for s in link.spheres() {
                self.link_of[s] = link.link;
            }
        }
        let mut frames: Vec<usize> = self.frame_of.clone();
        frames.sort_unstable();
        frames.dedup();
        for frame in frames {
            let start = self.frame_of.iter().position(|&f| f == frame).expect("a sphere of the frame");
            let end = start + self.frame_of[start..].iter().take_while(|&&f| f == frame).count();
            debug_assert!(self.frame_of[end..].iter().all(|&f| f != frame), "a frame's spheres are one run");
            let centre_of = |s: usize| Vector3::new(self.local[0][s], self.local[1][s], self.local[2][s]);
            let run = start..end;
            let centre = run.clone().map(centre_of).sum::<Vector3<f64>>() / run.len() as f64;
            let radius = run.clone().map(|s| (centre_of(s) - centre).norm() + self.radius[s]).fold(0.0, f64::max);
            let fixed = run.clone().all(|s| !moved[self.link_of[s]]);
            self.bodies_of_arm.push(RigidBody { frame, run, centre, radius, fixed });
        }
        let tested =
            |i: usize, j: usize| self.link_of[i] != self.link_of[j] && !allowed(self.link_of[i], self.link_of[j]);
        for a in 0..self.bodies_of_arm.len() {
            // Within one body nothing moves: a pair that meets meets everywhere.
            let ma = self.bodies_of_arm[a].run.clone();
            for i in ma.clone() {
                for j in i + 1..ma.end {
                    let reach = self.radius[i] + self.radius[j];
                    let local = |s: usize| Vector3::new(self.local[0][s], self.local[1][s], self.local[2][s]);
                    if tested(i, j) && (local(i) - local(j)).norm_squared() <= reach * reach && self.always.is_none() {
                        self.always = Some(Contact::Itself(Owner::Link(self.link_of[i]), Owner::Link(self.link_of[j])));
                    }
                }
            }
            for b in a + 1..self.bodies_of_arm.len() {
                let (mb, radius_b) = (self.bodies_of_arm[b].run.clone(), self.bodies_of_arm[b].radius);
                let spheres: Vec<SphereToBody> = ma
                    .clone()
                    .map(|i| {
                        let partners: Vec<(usize, f64)> = mb
                            .clone()
                            .filter(|&j| tested(i, j))
                            .map(|j| (j, (self.radius[i] + self.radius[j]).powi(2)))
                            .collect();
                        (i, (self.radius[i] + radius_b).powi(2), partners)
                    })
                    .filter(|(_, _, partners)| !partners.is_empty())
                    .collect();
                if !spheres.is_empty() {
                    self.body_pairs.push((a, b, spheres));
                }
            }
        }
    }

    /// What the arm at `q` hits first, if anything: a joint beyond its limits, an
    /// obstacle (by index), or itself.
    pub fn collision(&self, q: &[f64], work: &mut Workspace) -> Option<Contact> {
        if let Some(k) = self.beyond_limits(q) {
            return Some(Contact::Limit(k));
        }
        if let Some(contact) = self.always {
            return Some(contact);
        }
        self.place(q, work);
        let Workspace { frames, world, body_centres, placed, near, .. } = work;
        let [bx, by, bz, br] = &self.solid_bounds;
        for (bi, body) in self.bodies_of_arm.iter().enumerate() {
            if body.fixed {
                continue;
            }
            let centre = body_centres[bi];
            // The solids whose bounding spheres the body's meets: one pass over the flat
            // bounds, with no branch the compiler cannot turn into a mask.
            near.clear();
            near.extend((0..br.len()).map(|k| {
                let (dx, dy, dz) = (bx[k] - centre.x, by[k] - centre.y, bz[k] - centre.z);
                let reach = br[k] + body.radius;
                dx * dx + dy * dy + dz * dz <= reach * reach
            }));
            for (k, solid) in self.solids.iter().enumerate() {
                if !near[k] || !solid.meets(&centre, body.radius, &self.bodies) {
                    continue;
                }
                self.place_body(bi, frames, world, placed);
                let [wx, wy, wz] = &*world;
                for s in body.run.clone() {
                    let c = Vector3::new(wx[s], wy[s], wz[s]);
                    if solid.meets(&c, self.radius[s], &self.bodies) {
                        return Some(Contact::Obstacle { owner: Owner::Link(self.link_of[s]), obstacle: k });
                    }
                }
            }
        }
        for (a, b, spheres) in &self.body_pairs {
            let (ba, bb) = (&self.bodies_of_arm[*a], &self.bodies_of_arm[*b]);
            let reach = ba.radius + bb.radius;
            if (body_centres[*a] - body_centres[*b]).norm_squared() > reach * reach {
                continue;
            }
            self.place_body(*a, frames, world, placed);
            self.place_body(*b, frames, world, placed);
            let [wx, wy, wz] = &*world;
            let far = body_centres[*b];
            for (i, to_body, partners) in spheres {
                let (x, y, z) = (wx[*i], wy[*i], wz[*i]);
                let (dx, dy, dz) = (far.x - x, far.y - y, far.z - z);
                if dx * dx + dy * dy + dz * dz > *to_body {
                    continue;
                }
                let hit = partners.iter().find(|&&(j, reach2)| {
                    let (dx, dy, dz) = (wx[j] - x, wy[j] - y, wz[j] - z);
                    dx * dx + dy * dy + dz * dz <= reach2
                });
                if let Some(&(j, _)) = hit {
                    return Some(Contact::Itself(Owner::Link(self.link_of[*i]), Owner::Link(self.link_of[j])));
                }
            }
        }
        None
    }

    /// The first variable of `q` beyond its limits.
    fn beyond_limits(&self, q: &[f64]) -> Option<usize> {
        q.iter()
            .zip(&self.limits)
            .position(|(v, &(lo, hi, continuous))| !continuous && (*v < lo - 1e-9 || *v > hi + 1e-9))
    }

    /// Which of `states` (at most [`LANES`]) collide: bit `l` for `states[l]`, each the
    /// answer of [`SphereArm::collision`]. The f32 lanes decide every state further than
    /// their margin from contact, all at once; f64 decides the rest one by one.
    pub fn collisions(&self, states: &[&[f64]], work: &mut Workspace) -> u32 {
        self.lane_verdict(states, false, work)
    }

    /// Whether any of `states` (at most [`LANES`]) collides, as [`SphereArm::collisions`]
    /// would say, stopping at the first one found.
    pub fn any_collision(&self, states: &[&[f64]], work: &mut Workspace) -> bool {
        self.lane_verdict(states, true, work) != 0
    }

    fn lane_verdict(&self, states: &[&[f64]], any: bool, work: &mut Workspace) -> u32 {
        assert!(states.len() <= LANES, "at most {LANES} states at once");
        let Some(lanes) = self.lanes.as_ref().filter(|_| !states.is_empty() && self.always.is_none()) else {
            let mut hits = 0;
            for (l, q) in states.iter().enumerate() {
                if self.collision(q, work).is_some() {
                    hits |= 1 << l;
                    if any {
                        break;
                    }
                }
            }
            return hits;
        };
        let mut limited = 0u32;
        for (l, q) in states.iter().enumerate() {
            if self.beyond_limits(q).is_some() {
                limited |= 1 << l;
            }
        }
        if any && limited != 0 {
            return limited;
        }
        let (maybe, sure) = lanes.check(self, states, any, &mut work.lanes);
        let mut hits = sure | limited;
        if any && hits != 0 {
            return hits;
        }
        let mut undecided = maybe & !hits;
        while undecided != 0 {
            let l = undecided.trailing_zeros() as usize;
            undecided &= undecided - 1;
            if self.collision(states[l], work).is_some() {
                hits |= 1 << l;
                if any {
                    break;
                }
            }
        }
        hits
    }

    /// Forward kinematics into `work`: each frame and each body's bounding centre in the
    /// cell; a body's spheres are placed when a test first needs them
    /// ([`SphereArm::place_body`]).
    fn place(&self, q: &[f64], work: &mut Workspace) {
        let frames = &mut work.frames;
        frames.clear();
        frames.push(self.base);
        for j in &self.joints {
            let value = match j.drive {
                Drive::None => 0.0,
                Drive::Variable(v) => q[v],
                Drive::Mimic { variable, multiplier, offset } => multiplier * q[variable] + offset,
            };
            let frame = frames[j.parent].then(&j.at(value));
            frames.push(frame);
        }
        let n = self.radius.len();
        for k in 0..3 {
            work.world[k].resize(n, 0.0);
        }
        work.placed.clear();
        work.placed.resize(self.bodies_of_arm.len(), false);
        work.body_centres.clear();
        work.body_centres.extend(self.bodies_of_arm.iter().map(|b| frames[b.frame].apply(&b.centre)));
    }

    /// Places body `bi`'s spheres into `world`, once per check (`placed`): one run of
    /// the arrays under one transform, a loop the compiler vectorises.
    fn place_body(&self, bi: usize, frames: &[Frame], world: &mut [Vec<f64>; 3], placed: &mut [bool]) {
        if placed[bi] {
            return;
        }
        placed[bi] = true;
        let body = &self.bodies_of_arm[bi];
        let f = &frames[body.frame];
        let (r, t) = (&f.rotation, &f.translation);
        let run = body.run.clone();
        let [lx, ly, lz] = &self.local;
        let (lx, ly, lz) = (&lx[run.clone()], &ly[run.clone()], &lz[run.clone()]);
        let [wx, wy, wz] = world;
        let (wx, wy, wz) = (&mut wx[run.clone()], &mut wy[run.clone()], &mut wz[run]);
        for s in 0..lx.len() {
            let (x, y, z) = (lx[s], ly[s], lz[s]);
            wx[s] = r[(0, 0)] * x + r[(0, 1)] * y + r[(0, 2)] * z + t.x;
            wy[s] = r[(1, 0)] * x + r[(1, 1)] * y + r[(1, 2)] * z + t.y;
            wz[s] = r[(2, 0)] * x + r[(2, 1)] * y + r[(2, 2)] * z + t.z;
        }
    }

    /// The arm as plain text for a peer planner to check the same spheres with its own
    /// kinematics: each moving joint (`joint PARENT_FRAME  x y z  qw qx qy qz  AXIS  KIND
    /// VARIABLE MULTIPLIER OFFSET`, frame 0 the base, kind 0 revolute and 1 prismatic,
    /// variable -1 for none), each sphere (`sphere FRAME x y z r LINK MOVES`), each pair of
    /// links to test against each other (`pair LINK LINK`).
    pub fn peer_text(&self) -> String {
        let mut out = format!("joints {}\n", self.joints.len());
        let quaternion = |r: &Matrix3<f64>| {
            let q = nalgebra::UnitQuaternion::from_matrix(r);
            format!("{} {} {} {}", q.w, q.i, q.j, q.k)
        };
        for j in &self.joints {
            let (variable, multiplier, offset) = match j.drive {
                Drive::None => (-1i64, 0.0, 0.0),
                Drive::Variable(v) => (v as i64, 1.0, 0.0),
                Drive::Mimic { variable, multiplier, offset } => (variable as i64, multiplier, offset),
            };
            let t = j.origin.translation;
            out.push_str(&format!(
                "joint {} {} {} {} {} {} {} {} {} {} {multiplier} {offset}\n",
                j.parent,
                t.x,
                t.y,
                t.z,
                quaternion(&j.origin.rotation),
                j.axis.x,
                j.axis.y,
                j.axis.z,
                j.prismatic as u8,
                variable
            ));
        }
        out.push_str(&format!("spheres {}\n", self.radius.len()));
        for link in &self.links {
            for s in link.start..link.end {
                out.push_str(&format!(
                    "sphere {} {} {} {} {} {} {}\n",
                    self.frame_of[s],
                    self.local[0][s],
                    self.local[1][s],
                    self.local[2][s],
                    self.radius[s],
                    link.link,
                    (!link.fixed) as u8
                ));
            }
        }
        out.push_str(&format!("pairs {}\n", self.pairs.len()));
        for &(a, b) in &self.pairs {
            out.push_str(&format!("pair {} {}\n", self.links[a].link, self.links[b].link));
        }
        let b = &self.base;
        out.push_str(&format!(
            "base {} {} {} {}\n",
            b.translation.x,
            b.translation.y,
            b.translation.z,
            quaternion(&b.rotation)
        ));
        out
    }

    /// The centres of the spheres at `q`, in the cell: for tests and for drawing.
    pub fn sphere_centres(&self, q: &[f64]) -> Vec<Point3<f64>> {
        let mut work = Workspace::default();
        self.place(q, &mut work);
        for bi in 0..self.bodies_of_arm.len() {
            self.place_body(bi, &work.frames, &mut work.world, &mut work.placed);
        }
        (0..self.radius.len()).map(|s| Point3::new(work.world[0][s], work.world[1][s], work.world[2][s])).collect()
    }
}

/// Whether a ball at `c` of radius `r` meets `body`, through parry: kept out of line, so
/// that the analytic tests inline where they are used.
#[inline(never)]
fn ball_meets_body(c: &Vector3<f64>, r: f64, body: &Body) -> bool {
    let at = Pose::translation(c.x, c.y, c.z);
    intersection_test(&at, &Ball::new(r), &body.pose, &*body.shape).unwrap_or(true)
}

/// An obstacle as the solid its test needs (parry's cylinders run along their y axis).
fn solid(index: usize, body: &Body) -> Solid {
    let shape: &SharedShape = &body.shape;
    let centre = body.pose.translation.vector;
    let rotation = *body.pose.rotation.to_rotation_matrix().matrix();
    if let Some(ball) = shape.as_ball() {
        Solid::Sphere { centre, radius: ball.radius }
    } else if let Some(cuboid) = shape.as_cuboid() {
        Solid::Box { centre, to_local: rotation.transpose(), half: cuboid.half_extents }
    } else if let Some(cylinder) = shape.as_cylinder() {
        Solid::Cylinder {
            centre,
            axis: rotation.column(1).into_owned(),
            half_height: cylinder.half_height,
            radius: cylinder.radius,
        }
    } else {
        Solid::Other(index)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::UnitQuaternion;

    #[test]
    fn rodrigues_products_agree_with_nalgebra() {
        let axis = Vector3::new(0.3, -0.5, 0.8).normalize();
        let origin = Pose::from_parts(
            nalgebra::Translation3::new(0.1, 0.2, -0.3),
            UnitQuaternion::from_euler_angles(0.3, -0.2, 1.4),
        );
        let k = axis.cross_matrix();
        let o = Frame::of(&origin);
        let joint = MovingJoint {
            parent: 0,
            origin: o,
            axis,
            prismatic: false,
            drive: Drive::None,
            ok: o.rotation * k,
            ok2: o.rotation * k * k,
        };
        for angle in [-2.0, -0.3, 0.0, 0.7, 3.0] {
            let ours = joint.at(angle);
            let turn = UnitQuaternion::from_axis_angle(&nalgebra::Unit::new_normalize(axis), angle);
            let theirs = Frame::of(&(origin * turn));
            assert!((ours.rotation - theirs.rotation).norm() < 1e-12);
            assert!((ours.translation - theirs.translation).norm() < 1e-12);
        }
    }

    /// A robot with a tilted revolute axis, a fixed joint between moving ones and a
    /// prismatic joint, its last link two spheres.
    fn folded_robot() -> Robot {
        let urdf = r#"<robot name="r"><link name="base"/><link name="a"/><link name="b"/><link name="c"/>
            <link name="d"><collision><origin xyz="0.01 0.02 0.03"/><geometry><sphere radius="0.02"/></geometry></collision>
              <collision><origin xyz="0 0 0.1"/><geometry><sphere radius="0.03"/></geometry></collision></link>
            <joint name="j1" type="revolute"><parent link="base"/><child link="a"/><origin xyz="0 0 0.2" rpy="0.1 0 0.3"/>
              <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
            <joint name="j2" type="revolute"><parent link="a"/><child link="b"/><origin xyz="0.1 0 0.05" rpy="0 0.4 0"/>
              <axis xyz="0.6 0.8 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
            <joint name="bolt" type="fixed"><parent link="b"/><child link="c"/><origin xyz="0 0.3 0" rpy="0.2 0.1 -0.5"/></joint>
            <joint name="slide" type="prismatic"><parent link="c"/><child link="d"/><origin xyz="0 0 0.1" rpy="0 0 0.7"/>
              <axis xyz="0 1 0"/><limit lower="0" upper="0.2" effort="1" velocity="1"/></joint></robot>"#;
        let dir = std::env::temp_dir().join(format!("asmc-fk-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("a temporary folder");
        let path = dir.join("r.urdf");
        std::fs::write(&path, urdf).expect("written");
        let span = crate::source::Span::new(crate::source::FileId(0), 0, 0);
        let robot = Robot::load(&crate::source::FsWorld, &path, "d", span).expect("loads");
        let _ = std::fs::remove_dir_all(&dir);
        robot
    }

    /// The specialised kinematics (fixed joints folded, Rodrigues' products) places each
    /// sphere where the robot's own kinematics does, within 1e-12 m.
    #[test]
    fn specialised_kinematics_agrees_with_the_robots_own() {
        let robot = folded_robot();
        let base = Pose::from_parts(
            nalgebra::Translation3::new(0.3, -0.1, 0.02),
            UnitQuaternion::from_euler_angles(0.0, 0.0, 1.0),
        );
        let arm = SphereArm::new(&robot, base, &[], &|_, _| true).expect("an arm of spheres");
        let mut rng = super::super::rng::Rng::new(3);
        for _ in 0..1000 {
            let q: Vec<f64> = robot.variables.iter().map(|v| rng.range(v.lower, v.upper)).collect();
            let poses = robot.link_poses(&q);
            let d = robot.links.iter().position(|l| l.name == "d").expect("link d");
            let expected: Vec<Point3<f64>> =
                robot.links[d].shapes.iter().map(|(pose, _)| base * poses[d] * pose * Point3::origin()).collect();
            let found = arm.sphere_centres(&q);
            assert_eq!(found.len(), expected.len());
            for (a, b) in found.iter().zip(&expected) {
                assert!((a - b).norm() < 1e-12, "{a:?} vs {b:?} at {q:?}");
            }
        }
    }

    /// The f32 lanes place every sphere within [`lanes::PLACEMENT_BOUND`] of f64, on the
    /// folded robot and on MotionBenchMaker's spherized UR5 and Panda (where
    /// `../shared/data/mbm` is present), continuous joints included.
    #[test]
    fn lane_kinematics_agree_with_f64_within_the_bound() {
        let mut robots = vec![("folded".to_string(), folded_robot())];
        let mbm = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/data/mbm");
        if mbm.is_dir() {
            for (name, link) in [("ur5", "base_link"), ("panda", "panda_link0")] {
                let span = crate::source::Span::new(crate::source::FileId(0), 0, 0);
                let path = mbm.join(format!("{name}/{name}_spherized.urdf"));
                robots.push((name.into(), Robot::load(&crate::source::FsWorld, &path, link, span).expect("loads")));
            }
        } else {
            eprintln!("skipped the MotionBenchMaker robots: ../shared/data/mbm is absent");
        }
        let base = Pose::from_parts(
            nalgebra::Translation3::new(0.8, -0.6, 0.4),
            UnitQuaternion::from_euler_angles(0.1, -0.2, 2.0),
        );
        let mut rng = super::super::rng::Rng::new(4);
        for (name, robot) in &robots {
            let arm = SphereArm::new(robot, base, &[], &|_, _| true).expect("an arm of spheres");
            let lanes = arm.lanes.as_ref().expect("f32 lanes");
            let mut worst = 0.0f64;
            for _ in 0..2000 {
                let states: Vec<Vec<f64>> = (0..LANES)
                    .map(|_| {
                        robot
                            .variables
                            .iter()
                            .map(|v| if v.continuous { rng.range(-20.0, 20.0) } else { rng.range(v.lower, v.upper) })
                            .collect()
                    })
                    .collect();
                let refs: Vec<&[f64]> = states.iter().map(|q| q.as_slice()).collect();
                for (lane, q) in states.iter().enumerate() {
                    let exact = arm.sphere_centres(q);
                    for (ours, theirs) in lanes.sphere_centres(&arm, &refs, lane).iter().zip(&exact) {
                        worst = worst.max((Vector3::from(*ours) - theirs.coords).norm());
                    }
                }
            }
            eprintln!("{name}: f32 places spheres within {worst:.2e} m of f64");
            assert!(worst < lanes::PLACEMENT_BOUND, "{name}: {worst} m");
        }
    }

    #[test]
    fn analytic_tests_agree_with_parry_at_random_points() {
        let mut rng = super::super::rng::Rng::new(7);
        let turn = UnitQuaternion::from_euler_angles(0.4, -0.7, 1.1);
        let pose = Pose::from_parts(nalgebra::Translation3::new(0.1, -0.2, 0.3), turn);
        let bodies = [
            Body::new(pose, SharedShape::cuboid(0.2, 0.05, 0.1)),
            Body::new(pose, SharedShape::cylinder(0.15, 0.07)),
            Body::new(pose, SharedShape::ball(0.12)),
        ];
        let solids: Vec<Solid> = bodies.iter().enumerate().map(|(k, b)| solid(k, b)).collect();
        let mut hits = 0;
        for _ in 0..20_000 {
            let c = Vector3::new(rng.range(-0.4, 0.6), rng.range(-0.6, 0.4), rng.range(-0.2, 0.8));
            let r = rng.range(0.005, 0.08);
            for (solid, body) in solids.iter().zip(&bodies) {
                let ours = solid.meets(&c, r, &bodies);
                let at = Pose::translation(c.x, c.y, c.z);
                let exact = intersection_test(&at, &Ball::new(r), &body.pose, &*body.shape).expect("supported");
                // Off the boundary by more than rounding, the two agree.
                let grown = intersection_test(&at, &Ball::new(r * 1.001 + 1e-9), &body.pose, &*body.shape);
                let shrunk = intersection_test(&at, &Ball::new(r * 0.999), &body.pose, &*body.shape);
                let near = grown != shrunk;
                if !near {
                    assert_eq!(ours, exact, "{c:?} r {r} against {:?}", body.shape.shape_type());
                }
                hits += exact as usize;
            }
        }
        assert!(hits > 1000, "the points meet the solids often enough to test: {hits}");
    }
}
