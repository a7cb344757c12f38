//! The sphere check in f32, [`LANES`] states at once (SIMD across the states of an edge,
//! as VAMP does): forward kinematics, sphere placement and every test run on `f32x8`
//! lanes, one state per lane. On x86-64's baseline (SSE2) each lane vector is two
//! 4-wide registers; with AVX enabled at build time it is one.
//!
//! f32 places a sphere up to about 1e-6 m from where f64 does (arm within a few metres,
//! joints reduced to one turn; `lane_kinematics_agree_with_f64_within_the_bound` measures
//! it on random states and holds it to [`PLACEMENT_BOUND`]). So each test runs twice on
//! the same distance: with every radius grown by [`MARGIN`] (a lane that passes it is free
//! for certain) and shrunk by it (a lane that fails it collides for certain). Only a
//! state within [`MARGIN`] of contact is left undecided and goes to the f64 check: the
//! answers are the f64 check's answers.

use std::f64::consts::{PI, TAU};

use wide::{CmpLe, f32x8};

use super::{Drive, Solid, SphereArm};

/// States checked at once.
pub const LANES: usize = 8;

/// How far f32 may place a sphere from f64, metres, within [`MAX_COORDINATE`].
pub(super) const PLACEMENT_BOUND: f64 = 1e-5;

/// How much every radius is grown and shrunk in f32: ten times [`PLACEMENT_BOUND`].
pub(super) const MARGIN: f32 = (10.0 * PLACEMENT_BOUND) as f32;

/// Beyond this distance from the cell's origin (metres), of an obstacle, the base or a
/// sphere's offset, f32's rounding is no longer well below [`PLACEMENT_BOUND`]: the arm
/// is then checked in f64 alone.
const MAX_COORDINATE: f64 = 10.0;

type L = f32x8;

/// A rigid transform per lane: rotation (row-major) and translation.
#[derive(Clone, Copy)]
pub(super) struct LaneFrame {
    r: [L; 9],
    t: [L; 3],
}

impl LaneFrame {
    fn splat(r: &[f32; 9], t: &[f32; 3]) -> LaneFrame {
        LaneFrame { r: r.map(L::splat), t: t.map(L::splat) }
    }

    /// `self · other`.
    #[inline(always)]
    fn then(&self, o: &LaneFrame) -> LaneFrame {
        let a = &self.r;
        let mut r = [L::ZERO; 9];
        for i in 0..3 {
            for j in 0..3 {
                r[3 * i + j] = a[3 * i] * o.r[j] + a[3 * i + 1] * o.r[3 + j] + a[3 * i + 2] * o.r[6 + j];
            }
        }
        let t = self.apply(&o.t);
        LaneFrame { r, t }
    }

    #[inline(always)]
    fn apply(&self, p: &[L; 3]) -> [L; 3] {
        let a = &self.r;
        [
            a[0] * p[0] + a[1] * p[1] + a[2] * p[2] + self.t[0],
            a[3] * p[0] + a[4] * p[1] + a[5] * p[2] + self.t[1],
            a[6] * p[0] + a[7] * p[1] + a[8] * p[2] + self.t[2],
        ]
    }

    /// A point the same in every lane.
    #[inline(always)]
    fn apply_scalar(&self, p: &[f32; 3]) -> [L; 3] {
        self.apply(&p.map(L::splat))
    }
}

/// A moving joint's constants in f32 (see [`super::MovingJoint`]).
struct LaneJoint {
    parent: usize,
    rotation: [f32; 9],
    translation: [f32; 3],
    ok: [f32; 9],
    ok2: [f32; 9],
    /// A prismatic joint's axis in its parent's frame (the origin's rotation applied).
    slide: [f32; 3],
    prismatic: bool,
    drive: Drive,
}

/// An obstacle in f32; radii of spheres tested against it come grown or shrunk.
enum LaneSolid {
    Sphere { centre: [f32; 3], radius: f32 },
    Box { centre: [f32; 3], to_local: [f32; 9], half: [f32; 3] },
    Cylinder { centre: [f32; 3], axis: [f32; 3], half_height: f32, radius: f32 },
}

impl LaneSolid {
    /// Per lane, the squared gap between the point `c` and the solid's surface (zero
    /// inside), and the radius the point's sphere is to be compared with is grown by
    /// the solid's own for a sphere: (gap², extra radius).
    #[inline(always)]
    fn gap2(&self, c: &[L; 3]) -> (L, f32) {
        match self {
            LaneSolid::Sphere { centre, radius } => {
                let d = sub(c, centre);
                (dot(&d, &d), *radius)
            }
            LaneSolid::Box { centre, to_local, half } => {
                let d = sub(c, centre);
                let mut sum = L::ZERO;
                for k in 0..3 {
                    let local = d[0] * to_local[3 * k] + d[1] * to_local[3 * k + 1] + d[2] * to_local[3 * k + 2];
                    let out = (local.abs() - half[k]).fast_max(L::ZERO);
                    sum += out * out;
                }
                (sum, 0.0)
            }
            LaneSolid::Cylinder { centre, axis, half_height, radius } => {
                let d = sub(c, centre);
                let along = d[0] * axis[0] + d[1] * axis[1] + d[2] * axis[2];
                let radial_vector = [d[0] - along * axis[0], d[1] - along * axis[1], d[2] - along * axis[2]];
                let radial = dot(&radial_vector, &radial_vector).sqrt();
                let axial_gap = (along.abs() - *half_height).fast_max(L::ZERO);
                let radial_gap = (radial - *radius).fast_max(L::ZERO);
                (axial_gap * axial_gap + radial_gap * radial_gap, 0.0)
            }
        }
    }
}

#[inline(always)]
fn sub(c: &[L; 3], p: &[f32; 3]) -> [L; 3] {
    [c[0] - p[0], c[1] - p[1], c[2] - p[2]]
}

#[inline(always)]
fn dot(a: &[L; 3], b: &[L; 3]) -> L {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// The lane bits of a comparison mask.
#[inline(always)]
fn bits(mask: L) -> u32 {
    mask.move_mask() as u32
}

/// A body pair's tests in f32 (see [`SphereArm::body_pairs`]): the bodies' reach², and
/// per sphere of the first its reach² to the second's bounding sphere and its partners
/// with (grown reach², shrunk reach², or −1 where shrinking leaves nothing).
struct LanePair {
    a: usize,
    b: usize,
    reach2: f32,
    spheres: Vec<LaneSphereToBody>,
}

/// A sphere, its reach² to the other body, and its partners: (sphere, grown reach²,
/// shrunk reach² or −1).
type LaneSphereToBody = (usize, f32, Vec<(usize, f32, f32)>);

/// The arm's data in f32, for [`SphereArm::collisions`].
pub(super) struct LaneArm {
    base: LaneFrame,
    joints: Vec<LaneJoint>,
    local: [Vec<f32>; 3],
    /// Per sphere: radius + MARGIN, and radius − MARGIN (negative where nothing is left).
    grown: Vec<f32>,
    shrunk: Vec<f32>,
    /// Per body: centre in its frame, radius grown by twice the margin (so that it
    /// covers the grown spheres whatever f32 rounds), frame.
    bodies: Vec<([f32; 3], f32, usize)>,
    solids: Vec<LaneSolid>,
    solid_bounds: Vec<([f32; 3], f32)>,
    pairs: Vec<LanePair>,
}

/// Buffers of one lane check.
#[derive(Default, Clone)]
pub(super) struct LaneWork {
    frames: Vec<LaneFrame>,
    world: [Vec<L>; 3],
    centres: Vec<[L; 3]>,
    placed: Vec<bool>,
    values: Vec<[f32; LANES]>,
}

fn f32s<const N: usize>(values: impl IntoIterator<Item = f64>) -> [f32; N] {
    let mut out = [0.0; N];
    for (o, v) in out.iter_mut().zip(values) {
        *o = v as f32;
    }
    out
}

fn matrix(m: &nalgebra::Matrix3<f64>) -> [f32; 9] {
    f32s((0..9).map(|k| m[(k / 3, k % 3)]))
}

fn vector(v: &nalgebra::Vector3<f64>) -> [f32; 3] {
    f32s(v.iter().copied())
}

impl LaneArm {
    /// The f32 form of `arm`; `None` where f32 cannot stay within [`PLACEMENT_BOUND`]
    /// (coordinates beyond [`MAX_COORDINATE`]) or an obstacle needs parry.
    pub(super) fn new(arm: &SphereArm) -> Option<LaneArm> {
        let far = |v: &nalgebra::Vector3<f64>| v.norm() > MAX_COORDINATE;
        let locals_far = (0..arm.radius.len()).any(|s| {
            (arm.local[0][s].powi(2) + arm.local[1][s].powi(2) + arm.local[2][s].powi(2)).sqrt() > MAX_COORDINATE
        });
        if far(&arm.base.translation) || locals_far || arm.joints.iter().any(|j| far(&j.origin.translation)) {
            return None;
        }
        let mut solids = Vec::with_capacity(arm.solids.len());
        for solid in &arm.solids {
            solids.push(match solid {
                Solid::Sphere { centre, radius } if !far(centre) => {
                    LaneSolid::Sphere { centre: vector(centre), radius: *radius as f32 }
                }
                Solid::Box { centre, to_local, half } if !far(centre) => {
                    LaneSolid::Box { centre: vector(centre), to_local: matrix(to_local), half: vector(half) }
                }
                Solid::Cylinder { centre, axis, half_height, radius } if !far(centre) => LaneSolid::Cylinder {
                    centre: vector(centre),
                    axis: vector(axis),
                    half_height: *half_height as f32,
                    radius: *radius as f32,
                },
                _ => return None,
            });
        }
        let n = arm.radius.len();
        let grown: Vec<f32> = arm.radius.iter().map(|&r| r as f32 + MARGIN).collect();
        let shrunk: Vec<f32> = arm.radius.iter().map(|&r| r as f32 - MARGIN).collect();
        let bodies =
            arm.bodies_of_arm.iter().map(|b| (vector(&b.centre), b.radius as f32 + 2.0 * MARGIN, b.frame)).collect();
        let body_radius = |b: usize| arm.bodies_of_arm[b].radius as f32 + 2.0 * MARGIN;
        let squared_or_none = |reach: f32| if reach > 0.0 { reach * reach } else { -1.0 };
        let pairs = arm
            .body_pairs
            .iter()
            .map(|(a, b, spheres)| LanePair {
                a: *a,
                b: *b,
                reach2: (body_radius(*a) + body_radius(*b)).powi(2),
                spheres: spheres
                    .iter()
                    .map(|(i, _, partners)| {
                        let partners = partners
                            .iter()
                            .map(|&(j, _)| ((grown[*i] + grown[j]).powi(2), squared_or_none(shrunk[*i] + shrunk[j]), j))
                            .map(|(maybe, sure, j)| (j, maybe, sure))
                            .collect();
                        (*i, (grown[*i] + body_radius(*b)).powi(2), partners)
                    })
                    .collect(),
            })
            .collect();
        let solid_bounds = (0..arm.solids.len())
            .map(|k| {
                let [x, y, z, r] = &arm.solid_bounds;
                ([x[k] as f32, y[k] as f32, z[k] as f32], r[k] as f32 + MARGIN)
            })
            .collect();
        Some(LaneArm {
            base: LaneFrame::splat(&matrix(&arm.base.rotation), &vector(&arm.base.translation)),
            joints: arm
                .joints
                .iter()
                .map(|j| LaneJoint {
                    parent: j.parent,
                    rotation: matrix(&j.origin.rotation),
                    translation: vector(&j.origin.translation),
                    ok: matrix(&j.ok),
                    ok2: matrix(&j.ok2),
                    slide: vector(&(j.origin.rotation * j.axis)),
                    prismatic: j.prismatic,
                    drive: j.drive,
                })
                .collect(),
            local: [0, 1, 2].map(|k| arm.local[k][..n].iter().map(|&v| v as f32).collect()),
            grown,
            shrunk,
            bodies,
            solids,
            solid_bounds,
            pairs,
        })
    }

    /// Forward kinematics of `states` (at most [`LANES`]; the last repeated into the lanes
    /// left over) into `work`: every frame, and every body's bounding centre.
    fn place(&self, states: &[&[f64]], work: &mut LaneWork) {
        let LaneWork { frames, values, centres, placed, world } = work;
        values.clear();
        for j in &self.joints {
            let mut lanes = [0.0f32; LANES];
            for (l, lane) in lanes.iter_mut().enumerate() {
                let q = states[l.min(states.len() - 1)];
                let value = match j.drive {
                    Drive::None => 0.0,
                    Drive::Variable(v) => q[v],
                    Drive::Mimic { variable, multiplier, offset } => multiplier * q[variable] + offset,
                };
                // One turn at most, so that f32 keeps the angle to 1e-6 rad.
                let value = if !j.prismatic && value.abs() > PI { value - TAU * (value / TAU).round() } else { value };
                *lane = value as f32;
            }
            values.push(lanes);
        }
        frames.clear();
        frames.push(self.base);
        for (j, value) in self.joints.iter().zip(values.iter()) {
            let value = L::new(*value);
            let local = if j.prismatic {
                let r = j.rotation.map(L::splat);
                let t = [0, 1, 2].map(|i| L::splat(j.translation[i]) + value * j.slide[i]);
                LaneFrame { r, t }
            } else {
                let (s, c) = value.sin_cos();
                let versine = L::ONE - c;
                let r = [0, 1, 2, 3, 4, 5, 6, 7, 8].map(|k| L::splat(j.rotation[k]) + j.ok[k] * s + j.ok2[k] * versine);
                LaneFrame { r, t: j.translation.map(L::splat) }
            };
            let frame = frames[j.parent].then(&local);
            frames.push(frame);
        }
        centres.clear();
        centres.extend(self.bodies.iter().map(|(c, _, frame)| frames[*frame].apply_scalar(c)));
        placed.clear();
        placed.resize(self.bodies.len(), false);
        for axis in world.iter_mut() {
            axis.resize(self.grown.len(), L::ZERO);
        }
    }

    /// Places body `b`'s spheres into `world` once per check.
    #[inline]
    fn place_body(&self, arm: &SphereArm, b: usize, work: &mut LaneWork) {
        if work.placed[b] {
            return;
        }
        work.placed[b] = true;
        let body = &arm.bodies_of_arm[b];
        let f = work.frames[body.frame];
        let [lx, ly, lz] = &self.local;
        let [wx, wy, wz] = &mut work.world;
        for s in body.run.clone() {
            let [x, y, z] = f.apply_scalar(&[lx[s], ly[s], lz[s]]);
            wx[s] = x;
            wy[s] = y;
            wz[s] = z;
        }
    }

    /// Per lane of `states` (bit `l` for `states[l]`): `(maybe, sure)`, where a lane not
    /// in `maybe` is free for certain and a lane in `sure` collides for certain. With
    /// `any`, it returns at the first lane known to collide.
    pub(super) fn check(&self, arm: &SphereArm, states: &[&[f64]], any: bool, work: &mut LaneWork) -> (u32, u32) {
        let used = (1u32 << states.len()) - 1;
        self.place(states, work);
        // Comparison masks, OR-ed lane by lane, read out as bits where the check may stop;
        // `pending`: the lanes not yet known to collide, the only ones a test is run for.
        let (mut maybe, mut sure) = (L::ZERO, L::ZERO);
        let mut pending = used;
        let verdict = |maybe: L, sure: L| (bits(maybe) & used, bits(sure) & used);
        for (bi, body) in arm.bodies_of_arm.iter().enumerate() {
            if body.fixed {
                continue;
            }
            let centre = work.centres[bi];
            let radius = self.bodies[bi].1;
            for (solid, (bound_centre, bound_radius)) in self.solids.iter().zip(&self.solid_bounds) {
                let d = sub(&centre, bound_centre);
                let reach = bound_radius + radius;
                if bits(dot(&d, &d).cmp_le(L::splat(reach * reach))) & pending == 0 {
                    continue;
                }
                let (gap2, extra) = solid.gap2(&centre);
                let reach = radius + extra;
                if bits(gap2.cmp_le(L::splat(reach * reach))) & pending == 0 {
                    continue;
                }
                self.place_body(arm, bi, work);
                let [wx, wy, wz] = &work.world;
                for s in body.run.clone() {
                    let (gap2, extra) = solid.gap2(&[wx[s], wy[s], wz[s]]);
                    let (grown, shrunk) = (self.grown[s] + extra, self.shrunk[s] + extra);
                    maybe |= gap2.cmp_le(L::splat(grown * grown));
                    if shrunk > 0.0 {
                        sure |= gap2.cmp_le(L::splat(shrunk * shrunk));
                    }
                }
                pending = used & !bits(sure);
                if pending == 0 || (any && pending != used) {
                    return verdict(maybe, sure);
                }
            }
        }
        for pair in &self.pairs {
            let (ca, cb) = (work.centres[pair.a], work.centres[pair.b]);
            let d = [ca[0] - cb[0], ca[1] - cb[1], ca[2] - cb[2]];
            if bits(dot(&d, &d).cmp_le(L::splat(pair.reach2))) & pending == 0 {
                continue;
            }
            self.place_body(arm, pair.a, work);
            self.place_body(arm, pair.b, work);
            let [wx, wy, wz] = &work.world;
            for (i, to_body, partners) in &pair.spheres {
                let (x, y, z) = (wx[*i], wy[*i], wz[*i]);
                let (dx, dy, dz) = (cb[0] - x, cb[1] - y, cb[2] - z);
                if bits((dx * dx + dy * dy + dz * dz).cmp_le(L::splat(*to_body))) & pending == 0 {
                    continue;
                }
                // The grown test first; the shrunk one only for a sphere something may touch.
                let mut touched = L::ZERO;
                for &(j, grown2, _) in partners {
                    let (dx, dy, dz) = (wx[j] - x, wy[j] - y, wz[j] - z);
                    touched |= (dx * dx + dy * dy + dz * dz).cmp_le(L::splat(grown2));
                }
                if bits(touched) & pending == 0 {
                    continue;
                }
                maybe |= touched;
                for &(j, _, shrunk2) in partners {
                    let (dx, dy, dz) = (wx[j] - x, wy[j] - y, wz[j] - z);
                    sure |= (dx * dx + dy * dy + dz * dz).cmp_le(L::splat(shrunk2));
                }
                pending = used & !bits(sure);
                if pending == 0 || (any && pending != used) {
                    return verdict(maybe, sure);
                }
            }
        }
        verdict(maybe, sure)
    }

    /// Every sphere's centre in lane `lane` after [`LaneArm::check`]'s placement of
    /// `states`: for the bound's test.
    #[cfg(test)]
    pub(super) fn sphere_centres(&self, arm: &SphereArm, states: &[&[f64]], lane: usize) -> Vec<[f64; 3]> {
        let mut work = LaneWork::default();
        self.place(states, &mut work);
        for b in 0..self.bodies.len() {
            self.place_body(arm, b, &mut work);
        }
        let [wx, wy, wz] = &work.world;
        (0..self.grown.len()).map(|s| [wx[s], wy[s], wz[s]].map(|v| v.as_array_ref()[lane] as f64)).collect()
    }
}
