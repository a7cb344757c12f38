//! A robot from URDF: its kinematic tree, joint limits and collision shapes, and forward
//! kinematics. Meshes are read through the [`World`] and replaced by their convex hulls;
//! `package://` URIs are resolved here (never by urdf-rs, which needs ROS).

pub mod validate;

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use nalgebra::{Isometry3, Point3, Translation3, Unit, UnitQuaternion, Vector3};
use parry3d_f64::shape::SharedShape;

use crate::diag::{Code, Diagnostic};
use crate::pose::{MAX_LENGTH, Pose};
use crate::source::{Span, World};

#[derive(Copy, Clone, Debug, PartialEq)]
pub enum JointKind {
    Fixed,
    Revolute,
    /// Unbounded, whatever limits the file gives.
    Continuous,
    Prismatic,
}

/// How a joint's value is found from the configuration.
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum Drive {
    None,
    /// The configuration's variable with this index.
    Variable(usize),
    /// `multiplier · q[variable] + offset`.
    Mimic {
        variable: usize,
        multiplier: f64,
        offset: f64,
    },
}

#[derive(Clone, Debug)]
pub struct Joint {
    pub name: String,
    pub kind: JointKind,
    pub parent: usize,
    pub child: usize,
    /// `parent_T_joint` at zero.
    pub origin: Pose,
    pub axis: Unit<Vector3<f64>>,
    pub drive: Drive,
}

/// One configuration variable (a movable joint that is not a mimic).
#[derive(Clone, Debug)]
pub struct Variable {
    pub name: String,
    pub lower: f64,
    pub upper: f64,
    /// rad/s or m/s.
    pub velocity: f64,
    pub continuous: bool,
}

/// URDF gives no acceleration limits: each joint's is this multiple of its velocity
/// limit, per second.
pub const ACCELERATION_PER_VELOCITY: f64 = 2.0;

impl Variable {
    /// rad/s² or m/s²; the planner and the verifier both take it from here.
    pub fn acceleration(&self) -> f64 {
        ACCELERATION_PER_VELOCITY * self.velocity
    }
}

pub struct Link {
    pub name: String,
    /// `link_T_shape`, convex.
    pub shapes: Vec<(Pose, SharedShape)>,
}

pub struct Robot {
    pub name: String,
    pub links: Vec<Link>,
    /// Parents before children.
    pub joints: Vec<Joint>,
    pub variables: Vec<Variable>,
    /// Link index of the flange.
    pub flange: usize,
}

/// Whether a joint moves: revolute, continuous or prismatic.
pub fn moves(joint: &urdf_rs::Joint) -> bool {
    matches!(
        joint.joint_type,
        urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous | urdf_rs::JointType::Prismatic
    )
}

/// Whether a joint is a configuration variable: it moves and does not mimic another. The
/// one rule for which joints a `home` lists, `check` and the robot loader alike.
pub fn is_variable(joint: &urdf_rs::Joint) -> bool {
    moves(joint) && joint.mimic.is_none()
}

/// `urdf` cut at the link `at`: the rest (with the joint that holds `at`), and the links
/// from `at` down with the joints among them. A robot whose URDF includes its gripper
/// is the first; the gripper, as a tool, the second.
pub fn split_at(urdf: &urdf_rs::Robot, at: &str) -> (urdf_rs::Robot, urdf_rs::Robot) {
    let mut below: Vec<&str> = vec![at];
    let mut k = 0;
    while k < below.len() {
        let parent = below[k];
        for j in urdf.joints.iter().filter(|j| j.parent.link == parent) {
            if !below.contains(&j.child.link.as_str()) {
                below.push(j.child.link.as_str());
            }
        }
        k += 1;
    }
    let inside = |link: &str| below.contains(&link);
    let part = |keep_inside: bool| urdf_rs::Robot {
        name: urdf.name.clone(),
        links: urdf.links.iter().filter(|l| inside(&l.name) == keep_inside).cloned().collect(),
        joints: urdf
            .joints
            .iter()
            .filter(|j| if keep_inside { inside(&j.parent.link) } else { !inside(&j.child.link) })
            .cloned()
            .collect(),
        materials: urdf.materials.clone(),
        version: urdf.version.clone(),
    };
    (part(false), part(true))
}

/// `from_T_to` for two links of `urdf` that are one rigid body: each hangs by fixed joints
/// only from the links they both hang from (a hand bolted below a flange, or beside it on
/// the wrist). Otherwise why not.
pub fn fixed_chain(urdf: &urdf_rs::Robot, from: &str, to: &str) -> Result<Pose, String> {
    // Each link's ancestors, nearest first, with `link_T_ancestor`-wards poses and
    // whether every joint on the way is fixed. The bound keeps a malformed tree total.
    let up = |start: &str| {
        let mut chain = vec![(start.to_string(), Pose::identity(), None::<String>)];
        let mut link = start.to_string();
        for _ in 0..urdf.joints.len() {
            let Some(joint) = urdf.joints.iter().find(|j| j.child.link == link) else { break };
            let (_, ancestor_t_start, moving) = chain.last().cloned().expect("starts with one");
            let moving = moving.or_else(|| (joint.joint_type != urdf_rs::JointType::Fixed).then(|| joint.name.clone()));
            link = joint.parent.link.clone();
            chain.push((link.clone(), pose_of(&joint.origin) * ancestor_t_start, moving));
        }
        chain
    };
    let (from_up, to_up) = (up(from), up(to));
    let common = to_up.iter().find_map(|(link, ancestor_t_to, moving)| {
        from_up
            .iter()
            .find(|(l, ..)| l == link)
            .map(|(_, ancestor_t_from, m)| (ancestor_t_from, ancestor_t_to, m, moving))
    });
    match common {
        None => Err(format!("\"{to}\" and the flange \"{from}\" are not in one tree")),
        Some((_, _, Some(joint), _) | (_, _, None, Some(joint))) => {
            Err(format!("joint \"{joint}\" between the flange \"{from}\" and \"{to}\" moves"))
        }
        Some((ancestor_t_from, ancestor_t_to, None, None)) => Ok(ancestor_t_from.inverse() * ancestor_t_to),
    }
}

/// The range a continuous joint is sampled in.
const CONTINUOUS_RANGE: f64 = std::f64::consts::PI;

impl Robot {
    /// Loads `urdf`. Diagnostics name the file, the link and point at `span` (the `.asm`
    /// line that declared the robot).
    pub fn load(world: &dyn World, urdf: &Path, flange: &str, span: Span) -> Result<Robot, Vec<Diagnostic>> {
        let fail = |message: String, help: &str| {
            vec![Diagnostic::new(Code::BadUrdf, span, message).label("declared here").help(help.to_string())]
        };
        let text = world
            .read(urdf)
            .map_err(|e| fail(format!("cannot read `{}`: {e}", urdf.display()), "check the `urdf` path"))?;
        if let Some(problem) = validate::validate(&text).into_iter().next() {
            let at = problem.line.map_or(String::new(), |l| format!(", line {l}"));
            return Err(fail(format!("`{}`{at}: {}", urdf.display(), problem.message), &problem.help));
        }
        let parsed = urdf_rs::read_from_string(&text).map_err(|e| {
            fail(format!("`{}` is not valid URDF: {e}", urdf.display()), "check the file with `check_urdf`")
        })?;
        Robot::from_urdf(world, urdf, &parsed, flange, span)
    }

    /// [`Robot::load`] on a URDF already parsed (by `check`, which reads each file once):
    /// `urdf` is its path, for meshes and messages.
    pub fn from_urdf(
        world: &dyn World,
        urdf: &Path,
        parsed: &urdf_rs::Robot,
        flange: &str,
        span: Span,
    ) -> Result<Robot, Vec<Diagnostic>> {
        let package_paths = world.package_paths();
        // parry asserts that sizes are positive, `f64::clamp` that limits are ordered:
        // bad numbers are reported before anything is built from them.
        let bad: Vec<Diagnostic> = value_problems(parsed)
            .into_iter()
            .map(|(item, problem)| {
                Diagnostic::new(Code::BadUrdf, span, format!("{item} of `{}`: {problem}", urdf.display()))
                    .label("declared here")
                    .help(VALUES_HELP)
            })
            .collect();
        if !bad.is_empty() {
            return Err(bad);
        }
        let index: HashMap<&str, usize> = parsed.links.iter().enumerate().map(|(i, l)| (l.name.as_str(), i)).collect();
        let mut diagnostics = Vec::new();
        // Keyed by file and scale: each file is read once per scale it is used at.
        let mut meshes: HashMap<(PathBuf, [u64; 3]), Result<Vec<SharedShape>, MeshProblem>> = HashMap::new();
        let mut links = Vec::with_capacity(parsed.links.len());
        for link in &parsed.links {
            let mut shapes = Vec::new();
            for collision in &link.collision {
                let origin = pose_of(&collision.origin);
                let shape = match &collision.geometry {
                    urdf_rs::Geometry::Box { size } => {
                        Some(SharedShape::cuboid(size[0] / 2.0, size[1] / 2.0, size[2] / 2.0))
                    }
                    urdf_rs::Geometry::Cylinder { radius, length } | urdf_rs::Geometry::Capsule { radius, length } => {
                        // URDF cylinders run along z, parry's along y.
                        let turn = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2);
                        shapes.push((
                            origin * Isometry3::from_parts(Translation3::identity(), turn),
                            SharedShape::cylinder(length / 2.0, *radius),
                        ));
                        None
                    }
                    urdf_rs::Geometry::Sphere { radius } => Some(SharedShape::ball(*radius)),
                    urdf_rs::Geometry::Mesh { filename, scale } => {
                        let scale = scale.as_ref().map_or([1.0; 3], |s| [s[0], s[1], s[2]]);
                        match resolve_uri(filename, urdf, package_paths) {
                            None => {
                                diagnostics.push(
                                    Diagnostic::new(Code::BadUrdf, span, format!("link `{}` of `{}`: cannot find mesh `{filename}`", link.name, urdf.display()))
                                        .label("declared here")
                                        .help("`package://NAME/...` is looked up in --package-path, ROS_PACKAGE_PATH, then a folder NAME above the URDF"),
                                );
                                None
                            }
                            Some(path) => {
                                let key = (path.clone(), scale.map(f64::to_bits));
                                let pieces = meshes.entry(key).or_insert_with(|| mesh_pieces(world, &path, scale));
                                let (message, help) = match pieces {
                                    Ok(pieces) => {
                                        shapes.extend(pieces.iter().map(|piece| (origin, piece.clone())));
                                        continue;
                                    }
                                    Err(MeshProblem::Missing(why)) => (
                                        format!(
                                            "link `{}` of `{}`: the mesh `{filename}` is not there (`{}`: {why})",
                                            link.name,
                                            urdf.display(),
                                            path.display()
                                        ),
                                        "a relative mesh path is taken from the URDF's folder; `package://NAME/...` is looked up in --package-path, ROS_PACKAGE_PATH, then a folder NAME above the URDF",
                                    ),
                                    Err(MeshProblem::Unreadable(why)) => (
                                        format!(
                                            "link `{}` of `{}`: the mesh `{}` cannot be read: {why}",
                                            link.name,
                                            urdf.display(),
                                            path.display()
                                        ),
                                        "collision meshes are STL (binary or ASCII) or Wavefront OBJ files",
                                    ),
                                };
                                diagnostics.push(
                                    Diagnostic::new(Code::BadUrdf, span, message).label("declared here").help(help),
                                );
                                None
                            }
                        }
                    }
                };
                if let Some(shape) = shape {
                    shapes.push((origin, shape));
                }
            }
            links.push(Link { name: link.name.clone(), shapes });
        }
        // Variables in URDF order, as the `.asm` file's joint lists are.
        let mut variables = Vec::new();
        let mut variable_of: HashMap<&str, usize> = HashMap::new();
        for j in parsed.joints.iter().filter(|j| is_variable(j)) {
            let continuous = j.joint_type == urdf_rs::JointType::Continuous;
            let (lower, upper) =
                if continuous { (-CONTINUOUS_RANGE, CONTINUOUS_RANGE) } else { (j.limit.lower, j.limit.upper) };
            // Zero or infinite: not given (URDF 1.2 reads an omitted limit as infinite).
            let velocity = if j.limit.velocity > 0.0 && j.limit.velocity.is_finite() { j.limit.velocity } else { 1.0 };
            variable_of.insert(j.name.as_str(), variables.len());
            variables.push(Variable { name: j.name.clone(), lower, upper, velocity, continuous });
        }
        let mut joints = Vec::new();
        for j in &parsed.joints {
            let (Some(&parent), Some(&child)) = (index.get(j.parent.link.as_str()), index.get(j.child.link.as_str()))
            else {
                diagnostics.push(
                    Diagnostic::new(
                        Code::BadUrdf,
                        span,
                        format!("joint `{}` of `{}` joins a link that does not exist", j.name, urdf.display()),
                    )
                    .label("declared here")
                    .help("every joint's parent and child must be links of the file"),
                );
                continue;
            };
            let kind = match j.joint_type {
                urdf_rs::JointType::Revolute => JointKind::Revolute,
                urdf_rs::JointType::Continuous => JointKind::Continuous,
                urdf_rs::JointType::Prismatic => JointKind::Prismatic,
                _ => JointKind::Fixed,
            };
            let drive = match (&j.mimic, kind) {
                (_, JointKind::Fixed) => Drive::None,
                (Some(m), _) => match variable_of.get(m.joint.as_str()) {
                    Some(&variable) => Drive::Mimic {
                        variable,
                        multiplier: m.multiplier.unwrap_or(1.0),
                        offset: m.offset.unwrap_or(0.0),
                    },
                    None => {
                        diagnostics.push(
                            Diagnostic::new(Code::BadUrdf, span, format!("joint `{}` of `{}` mimics `{}`, which is not a movable joint", j.name, urdf.display(), m.joint))
                                .label("declared here")
                                .help("a mimic joint follows a revolute, continuous or prismatic joint that is not itself a mimic"),
                        );
                        Drive::None
                    }
                },
                (None, _) => Drive::Variable(variable_of[j.name.as_str()]),
            };
            // Scaled to its largest component first: `1e300 1e300 0` is a direction too,
            // and its norm would overflow.
            let axis = Vector3::new(j.axis.xyz[0], j.axis.xyz[1], j.axis.xyz[2]);
            let largest = axis.amax();
            let axis = if largest > 0.0 { axis / largest } else { axis };
            let axis = Unit::try_new(axis, 1e-12).unwrap_or(Vector3::x_axis());
            joints.push(Joint { name: j.name.clone(), kind, parent, child, origin: pose_of(&j.origin), axis, drive });
        }
        // Parents before children: a breadth-first walk from the root.
        let children: Vec<usize> = joints.iter().map(|j| j.child).collect();
        let root = (0..links.len()).find(|l| !children.contains(l));
        let mut ordered = Vec::with_capacity(joints.len());
        let mut frontier: Vec<usize> = root.into_iter().collect();
        while let Some(link) = frontier.pop() {
            for j in joints.iter().filter(|j| j.parent == link) {
                frontier.push(j.child);
                ordered.push(j.clone());
            }
            if ordered.len() > joints.len() {
                break;
            }
        }
        if root.is_none() || ordered.len() != joints.len() {
            diagnostics.push(
                Diagnostic::new(Code::BadUrdf, span, format!("the links of `{}` do not form one tree", urdf.display()))
                    .label("declared here")
                    .help("a URDF has one root link, and every other link is the child of exactly one joint"),
            );
        }
        let Some(&flange) = index.get(flange) else {
            diagnostics.push(
                Diagnostic::new(Code::BadUrdf, span, format!("`{}` has no link `{flange}`", urdf.display()))
                    .label("declared here")
                    .help("name the link the tool is mounted on"),
            );
            return Err(diagnostics);
        };
        if !diagnostics.is_empty() {
            return Err(diagnostics);
        }
        Ok(Robot { name: parsed.name.clone(), links, joints: ordered, variables, flange })
    }

    /// `base_T_link` of every link at configuration `q`.
    pub fn link_poses(&self, q: &[f64]) -> Vec<Pose> {
        let mut poses = Vec::new();
        self.link_poses_into(q, &mut poses);
        poses
    }

    /// [`Robot::link_poses`] into a buffer, for the collision checker's hot path.
    pub fn link_poses_into(&self, q: &[f64], poses: &mut Vec<Pose>) {
        poses.clear();
        poses.resize(self.links.len(), Pose::identity());
        for j in &self.joints {
            let value = match j.drive {
                Drive::None => 0.0,
                Drive::Variable(v) => q[v],
                Drive::Mimic { variable, multiplier, offset } => multiplier * q[variable] + offset,
            };
            // A fixed joint moves nothing and a revolute one only turns: no product with an
            // identity rotation or a zero translation.
            let at_origin = poses[j.parent] * j.origin;
            poses[j.child] = match j.kind {
                JointKind::Fixed => at_origin,
                JointKind::Revolute | JointKind::Continuous => {
                    at_origin * UnitQuaternion::from_axis_angle(&j.axis, value)
                }
                JointKind::Prismatic => {
                    at_origin * Isometry3::translation(j.axis.x * value, j.axis.y * value, j.axis.z * value)
                }
            };
        }
    }

    /// `base_T_flange` at `q`.
    pub fn flange_pose(&self, q: &[f64]) -> Pose {
        self.link_poses(q)[self.flange]
    }

    /// Pairs of links joined by a joint: their shapes meet at the joint by design.
    pub fn adjacent_links(&self) -> Vec<(usize, usize)> {
        self.joints.iter().map(|j| (j.parent.min(j.child), j.parent.max(j.child))).collect()
    }
}

/// The corners of a convex shape (a cylinder or ball as a fine polyhedron), in its frame.
pub fn shape_points(shape: &SharedShape) -> Vec<Point3<f64>> {
    if let Some(c) = shape.as_cuboid() {
        let h = c.half_extents;
        return (0..8)
            .map(|i| {
                let sign = |bit: usize| if i & bit == 0 { -1.0 } else { 1.0 };
                Point3::new(sign(1) * h.x, sign(2) * h.y, sign(4) * h.z)
            })
            .collect();
    }
    if let Some(hull) = shape.as_convex_polyhedron() {
        return hull.points().to_vec();
    }
    if let Some(c) = shape.as_cylinder() {
        return c.to_trimesh(24).0;
    }
    if let Some(b) = shape.as_ball() {
        return b.to_trimesh(12, 6).0;
    }
    let aabb = shape.compute_local_aabb();
    let (lo, hi) = (aabb.mins, aabb.maxs);
    (0..8)
        .map(|i| {
            let pick = |bit: usize, a: f64, b: f64| if i & bit == 0 { a } else { b };
            Point3::new(pick(1, lo.x, hi.x), pick(2, lo.y, hi.y), pick(4, lo.z, hi.z))
        })
        .collect()
}

/// The numbers of a URDF that cannot be used, each with what holds it (``link `arm` ``,
/// ``joint `elbow` ``), in file order: links, then joints.
pub fn value_problems(urdf: &urdf_rs::Robot) -> Vec<(String, String)> {
    let links = urdf.links.iter().flat_map(|link| {
        link.collision.iter().filter_map(|c| {
            let problem = origin_problem(&c.origin).or_else(|| geometry_problem(&c.geometry))?;
            Some((format!("link `{}`", link.name), problem))
        })
    });
    let joints = urdf.joints.iter().filter_map(|j| Some((format!("joint `{}`", j.name), joint_problem(j)?)));
    links.chain(joints).collect()
}

/// The help line of a diagnostic about [`value_problems`].
pub const VALUES_HELP: &str = "give finite numbers: collision sizes above zero, lengths at most 1000 m, \
     `lower` ≤ `upper` limits on revolute and prismatic joints, velocity and effort limits of zero or more";

/// What makes a collision geometry unusable, if anything: every size must be positive
/// and at most [`MAX_LENGTH`] (parry asserts the first), a mesh's scale finite and not 0.
pub fn geometry_problem(geometry: &urdf_rs::Geometry) -> Option<String> {
    let size = |shape: &str, what: &str, value: f64| {
        let how = if value.is_nan() {
            "NaN".to_string()
        } else if value <= 0.0 {
            format!("{} ({value} m)", if value == 0.0 { "zero" } else { "negative" })
        } else if value > MAX_LENGTH {
            format!("longer than 1000 m ({value:e} m)")
        } else {
            return None;
        };
        Some(format!("the {shape}'s {what} is {how}"))
    };
    match geometry {
        urdf_rs::Geometry::Box { size: s } => {
            ["x", "y", "z"].iter().zip(s.iter()).find_map(|(axis, v)| size("box", &format!("{axis} size"), *v))
        }
        urdf_rs::Geometry::Cylinder { radius, length } => {
            size("cylinder", "radius", *radius).or_else(|| size("cylinder", "length", *length))
        }
        urdf_rs::Geometry::Capsule { radius, length } => {
            size("capsule", "radius", *radius).or_else(|| size("capsule", "length", *length))
        }
        urdf_rs::Geometry::Sphere { radius } => size("sphere", "radius", *radius),
        urdf_rs::Geometry::Mesh { filename, scale } => scale
            .as_ref()
            .filter(|s| s.iter().any(|v| !v.is_finite() || *v == 0.0 || v.abs() > MAX_LENGTH))
            .map(|s| format!("the scale {} {} {} of mesh `{filename}` is not usable", s[0], s[1], s[2])),
    }
}

/// What makes an `<origin>` unusable: a number that is not finite, or a position more
/// than [`MAX_LENGTH`] away.
fn origin_problem(origin: &urdf_rs::Pose) -> Option<String> {
    if origin.xyz.iter().chain(origin.rpy.iter()).any(|v| !v.is_finite()) {
        return Some(format!("its origin (xyz {:?}, rpy {:?}) is not finite", origin.xyz.0, origin.rpy.0));
    }
    origin
        .xyz
        .iter()
        .any(|v| v.abs() > MAX_LENGTH)
        .then(|| format!("its origin {:?} is more than 1000 m away", origin.xyz.0))
}

/// What makes a joint unusable, if anything: its origin, its axis, the position limits
/// of a revolute or prismatic joint that is not a mimic (finite, `lower` ≤ `upper`; the
/// limits of mimics and continuous joints are not used), its velocity and effort limits
/// (NaN or negative; a velocity of zero or infinity, which URDF 1.2 reads for an omitted
/// one, means none was given), a mimic's factors.
pub fn joint_problem(joint: &urdf_rs::Joint) -> Option<String> {
    if let Some(problem) = origin_problem(&joint.origin) {
        return Some(problem);
    }
    if joint.axis.xyz.iter().any(|v| !v.is_finite()) {
        return Some(format!("its axis {:?} is not finite", joint.axis.xyz.0));
    }
    if !moves(joint) {
        return None;
    }
    let limit = &joint.limit;
    let bounded = joint.joint_type != urdf_rs::JointType::Continuous && joint.mimic.is_none();
    if bounded {
        for (which, value) in [("lower", limit.lower), ("upper", limit.upper)] {
            if !value.is_finite() {
                return Some(format!("its {which} limit is {value}"));
            }
        }
        if limit.lower > limit.upper {
            return Some(format!("its lower limit {} is above its upper limit {}", limit.lower, limit.upper));
        }
    }
    for (which, value) in [("velocity", limit.velocity), ("effort", limit.effort)] {
        if value.is_nan() || value < 0.0 {
            return Some(format!("its {which} limit is {value}"));
        }
    }
    if let Some(m) = &joint.mimic
        && [m.multiplier, m.offset].iter().flatten().any(|v| !v.is_finite())
    {
        return Some(format!("its mimic of `{}` has a factor or offset that is not finite", m.joint));
    }
    None
}

fn pose_of(p: &urdf_rs::Pose) -> Pose {
    Isometry3::from_parts(
        Translation3::new(p.xyz[0], p.xyz[1], p.xyz[2]),
        UnitQuaternion::from_euler_angles(p.rpy[0], p.rpy[1], p.rpy[2]),
    )
}

/// A mesh file as convex shapes covering it (see [`crate::mesh::convex_pieces`]).
/// Why a mesh file gives no shapes.
#[derive(Clone, Debug)]
enum MeshProblem {
    /// The file is not there (or cannot be opened): the reason.
    Missing(String),
    /// It is there, and not a mesh asmc reads: why.
    Unreadable(String),
}

fn mesh_pieces(world: &dyn World, path: &Path, scale: [f64; 3]) -> Result<Vec<SharedShape>, MeshProblem> {
    let bytes = world.read_bytes(path).map_err(|e| MeshProblem::Missing(e.to_string()))?;
    let points = crate::mesh::mesh_points(path, &bytes).map_err(MeshProblem::Unreadable)?;
    let points: Vec<Point3<f64>> =
        points.iter().map(|p| Point3::new(p.x * scale[0], p.y * scale[1], p.z * scale[2])).collect();
    let pieces: Vec<SharedShape> =
        crate::mesh::convex_pieces(&points).iter().filter_map(|piece| SharedShape::convex_hull(piece)).collect();
    if pieces.is_empty() {
        return Err(MeshProblem::Unreadable("its triangles enclose no volume".to_string()));
    }
    Ok(pieces)
}

/// The link pairs of an SRDF's `<disable_collisions>` elements, each with its line.
pub fn srdf_disabled_pairs(text: &str) -> Result<Vec<(String, String, u32)>, String> {
    let document = roxmltree::Document::parse(text).map_err(|e| e.to_string())?;
    let root = document.root_element();
    if !root.has_tag_name("robot") {
        return Err(format!("its root element is `<{}>`", root.tag_name().name()));
    }
    let mut out = Vec::new();
    for node in root.children().filter(|n| n.has_tag_name("disable_collisions")) {
        let line = document.text_pos_at(node.range().start).row;
        match (node.attribute("link1"), node.attribute("link2")) {
            (Some(a), Some(b)) => out.push((a.to_string(), b.to_string(), line)),
            _ => return Err(format!("the `disable_collisions` at line {line} does not name `link1` and `link2`")),
        }
    }
    Ok(out)
}

/// Where a URDF file reference points: `package://NAME/REST`, `file://PATH` or a path
/// relative to the URDF.
pub fn resolve_uri(uri: &str, urdf: &Path, package_paths: &[PathBuf]) -> Option<PathBuf> {
    let base = urdf.parent().unwrap_or(Path::new(""));
    if let Some(rest) = uri.strip_prefix("file://") {
        let path = PathBuf::from(rest);
        return Some(if path.is_absolute() { path } else { base.join(path) });
    }
    let Some(rest) = uri.strip_prefix("package://") else { return Some(base.join(uri)) };
    let (package, inside) = rest.split_once('/')?;
    let env: Vec<PathBuf> =
        std::env::var_os("ROS_PACKAGE_PATH").map(|v| std::env::split_paths(&v).collect()).unwrap_or_default();
    for root in package_paths.iter().chain(&env) {
        for candidate in [root.join(package).join(inside), root.join(inside)] {
            let named = candidate == root.join(inside) && root.file_name().is_some_and(|n| n == package);
            if (named || candidate.starts_with(root.join(package))) && candidate.exists() {
                return Some(candidate);
            }
        }
    }
    // The ancestor folder named after the package, or one that holds it.
    for ancestor in base.ancestors() {
        if ancestor.file_name().is_some_and(|n| n == package) {
            return Some(ancestor.join(inside));
        }
        let sibling = ancestor.join(package).join(inside);
        if sibling.exists() {
            return Some(sibling);
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::source::FsWorld;

    fn stdlib_arm() -> Robot {
        let path = crate::stdlib::module_path("robots").expect("std::robots").with_file_name("urdf/kr5_sixx.urdf");
        Robot::load(&FsWorld, &path, "flange", Span::new(crate::source::FileId(0), 0, 0))
            .map_err(|d| format!("{d:?}"))
            .expect("loads")
    }

    #[test]
    fn a_hand_is_found_below_or_beside_the_flange_on_one_rigid_body() {
        // wrist -(revolute)- ... the flange and the hand both bolted to the wrist, the
        // hand 10 mm out and turned a quarter; a finger on a prismatic joint below it.
        let text = r#"<robot name="r"><link name="base"/><link name="wrist"/><link name="flange"/>
            <link name="hand"/><link name="finger"/>
            <joint name="turn" type="revolute"><parent link="base"/><child link="wrist"/>
              <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
            <joint name="to_flange" type="fixed"><parent link="wrist"/><child link="flange"/>
              <origin xyz="0 0 0.1"/></joint>
            <joint name="to_hand" type="fixed"><parent link="wrist"/><child link="hand"/>
              <origin xyz="0 0 0.11" rpy="0 0 1.5707963267948966"/></joint>
            <joint name="slide" type="prismatic"><parent link="hand"/><child link="finger"/>
              <axis xyz="1 0 0"/><limit lower="0" upper="0.02" effort="1" velocity="1"/></joint>
            </robot>"#;
        let urdf = urdf_rs::read_from_string(text).expect("parses");
        let flange_t_hand = fixed_chain(&urdf, "flange", "hand").expect("one body");
        assert!((flange_t_hand.translation.vector - Vector3::new(0.0, 0.0, 0.01)).norm() < 1e-12);
        assert!((flange_t_hand.rotation.angle() - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        assert_eq!(fixed_chain(&urdf, "flange", "flange").map(|p| p.translation.vector.norm()), Ok(0.0));
        assert_eq!(
            fixed_chain(&urdf, "flange", "finger").unwrap_err(),
            "joint \"slide\" between the flange \"flange\" and \"finger\" moves"
        );
        assert!(fixed_chain(&urdf, "flange", "base").unwrap_err().contains("\"turn\""));
    }

    /// A URDF whose base has the collision `shape` and turns the flange through one
    /// revolute joint with `limit`.
    fn one_joint(limit: &str, shape: &str) -> String {
        format!(
            r#"<robot name="one"><link name="base"><collision><geometry>{shape}</geometry></collision></link>
            <link name="flange"/><joint name="turn" type="revolute"><parent link="base"/><child link="flange"/>
            <axis xyz="0 0 1"/>{limit}</joint></robot>"#
        )
    }

    struct OneFile(String);

    impl World for OneFile {
        fn read(&self, _: &Path) -> std::io::Result<String> {
            Ok(self.0.clone())
        }
    }

    fn load(text: String) -> Result<Robot, Vec<String>> {
        Robot::load(&OneFile(text), Path::new("one.urdf"), "flange", Span::new(crate::source::FileId(0), 0, 0))
            .map_err(|ds| ds.into_iter().inspect(|d| assert_eq!(d.code, Code::BadUrdf)).map(|d| d.message).collect())
    }

    /// The URDF at `one.urdf`, and mesh files by path; anything else is not there.
    struct Files(String, Vec<(&'static str, Vec<u8>)>);

    impl World for Files {
        fn read(&self, path: &Path) -> std::io::Result<String> {
            String::from_utf8(self.read_bytes(path)?).map_err(|e| std::io::Error::other(e.to_string()))
        }

        fn read_bytes(&self, path: &Path) -> std::io::Result<Vec<u8>> {
            if path == Path::new("one.urdf") {
                return Ok(self.0.clone().into_bytes());
            }
            let found = self.1.iter().find(|(p, _)| Path::new(p) == path);
            found.map(|(_, bytes)| bytes.clone()).ok_or_else(|| std::io::Error::from(std::io::ErrorKind::NotFound))
        }
    }

    #[test]
    fn a_missing_mesh_is_told_from_an_unreadable_one_and_obj_is_read() {
        let limit = r#"<limit lower="-1" upper="1" effort="10" velocity="2"/>"#;
        let text = one_joint(limit, r#"<mesh filename="meshes/base.obj"/>"#);
        let load = |files: Vec<(&'static str, Vec<u8>)>| {
            Robot::load(
                &Files(text.clone(), files),
                Path::new("one.urdf"),
                "flange",
                Span::new(crate::source::FileId(0), 0, 0),
            )
            .map_err(|ds| ds.into_iter().map(|d| (d.message, d.help.unwrap_or_default())).collect::<Vec<_>>())
        };
        let missing = load(Vec::new()).err().expect("no mesh");
        assert!(
            missing[0].0.starts_with("link `base` of `one.urdf`: the mesh `meshes/base.obj` is not there"),
            "{missing:?}"
        );
        assert!(missing[0].1.contains("taken from the URDF's folder"), "{missing:?}");
        let unreadable = load(vec![("meshes/base.obj", b"f 1 2 3\n".to_vec())]).err().expect("bad mesh");
        assert!(
            unreadable[0].0.contains("cannot be read: line 1: face `f 1 2 3` names a vertex not yet given"),
            "{unreadable:?}"
        );
        let tetrahedron = b"v 0 0 0\nv 0.1 0 0\nv 0 0.1 0\nv 0 0 0.1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n".to_vec();
        let robot = load(vec![("meshes/base.obj", tetrahedron)]).expect("an OBJ mesh is read");
        assert!(!robot.links[0].shapes.is_empty());
    }

    #[test]
    fn unusable_numbers_are_reported_before_anything_is_built() {
        let limit = r#"<limit lower="-1" upper="1" effort="10" velocity="2"/>"#;
        let ball = r#"<sphere radius="0.1"/>"#;
        assert!(load(one_joint(limit, ball)).is_ok());
        // Each of these made parry or `f64::clamp` panic.
        for (shape, message) in [
            (
                r#"<cylinder radius="0.1" length="-0.2"/>"#,
                "link `base` of `one.urdf`: the cylinder's length is negative (-0.2 m)",
            ),
            (
                r#"<cylinder radius="-0.1" length="0.2"/>"#,
                "link `base` of `one.urdf`: the cylinder's radius is negative (-0.1 m)",
            ),
            (
                r#"<capsule radius="0.1" length="-0.2"/>"#,
                "link `base` of `one.urdf`: the capsule's length is negative (-0.2 m)",
            ),
            (r#"<box size="0.1 -0.1 0.1"/>"#, "link `base` of `one.urdf`: the box's y size is negative (-0.1 m)"),
            (r#"<box size="0.1 0.1 0"/>"#, "link `base` of `one.urdf`: the box's z size is zero (0 m)"),
            (r#"<sphere radius="0"/>"#, "link `base` of `one.urdf`: the sphere's radius is zero (0 m)"),
            (r#"<sphere radius="nan"/>"#, "link `base` of `one.urdf`: the sphere's radius is NaN"),
            (
                r#"<sphere radius="2e300"/>"#,
                "link `base` of `one.urdf`: the sphere's radius is longer than 1000 m (2e300 m)",
            ),
        ] {
            assert_eq!(load(one_joint(limit, shape)).err(), Some(vec![message.to_string()]), "{shape}");
        }
        for (limit, message) in [
            (r#"<limit lower="nan" upper="1" effort="10" velocity="2"/>"#, "its lower limit is NaN"),
            (r#"<limit lower="-1" upper="inf" effort="10" velocity="2"/>"#, "its upper limit is inf"),
            (
                r#"<limit lower="1" upper="-1" effort="10" velocity="2"/>"#,
                "its lower limit 1 is above its upper limit -1",
            ),
            (r#"<limit lower="-1" upper="1" effort="10" velocity="nan"/>"#, "its velocity limit is NaN"),
            (r#"<limit lower="-1" upper="1" effort="-10" velocity="2"/>"#, "its effort limit is -10"),
        ] {
            let expected = format!("joint `turn` of `one.urdf`: {message}");
            assert_eq!(load(one_joint(limit, ball)).err(), Some(vec![expected]), "{limit}");
        }
    }

    #[test]
    fn an_omitted_or_infinite_velocity_limit_is_the_default() {
        for velocity in ["0", "inf"] {
            let limit = format!(r#"<limit lower="-1" upper="1" effort="10" velocity="{velocity}"/>"#);
            let robot = load(one_joint(&limit, r#"<sphere radius="0.1"/>"#)).expect("loads");
            assert_eq!(robot.variables[0].velocity, 1.0);
        }
    }

    #[test]
    fn the_shared_bad_urdfs_are_reported_by_load_too() {
        let span = Span::new(crate::source::FileId(0), 0, 0);
        for (file, count) in [("tests/ui/aux/bad_values_arm.urdf", 9), ("tests/ui/aux/bad_values_gripper.urdf", 3)] {
            let errors = Robot::load(&FsWorld, Path::new(file), "flange", span).err().expect("rejected");
            assert_eq!(errors.len(), count, "{errors:?}");
        }
    }

    #[test]
    fn flange_at_zero_matches_the_published_dimensions() {
        let arm = stdlib_arm();
        assert_eq!(arm.variables.len(), 6);
        let flange = arm.flange_pose(&[0.0; 6]);
        let t = flange.translation.vector;
        assert!((t - Vector3::new(0.448, 0.0, 0.693)).norm() < 1e-9, "{t:?}");
        // +z of the flange points along +x of the base.
        let z = flange.rotation * Vector3::z();
        assert!((z - Vector3::x()).norm() < 1e-9, "{z:?}");
    }

    #[test]
    fn flange_after_turning_the_first_joint() {
        let arm = stdlib_arm();
        let mut q = [0.0; 6];
        q[0] = std::f64::consts::FRAC_PI_2;
        // A quarter turn about the vertical axis swings the flange from +x to +y.
        let t = arm.flange_pose(&q).translation.vector;
        assert!((t - Vector3::new(0.0, 0.448, 0.693)).norm() < 1e-9, "{t:?}");
    }

    #[test]
    fn package_uris_resolve_through_the_ancestor_folder() {
        let urdf = Path::new("/data/urdf/my_robot/urdf/robot.urdf");
        assert_eq!(
            resolve_uri("package://my_robot/meshes/a.stl", urdf, &[]),
            Some(PathBuf::from("/data/urdf/my_robot/meshes/a.stl"))
        );
        assert_eq!(
            resolve_uri("meshes/b.stl", urdf, &[]),
            Some(PathBuf::from("/data/urdf/my_robot/urdf/meshes/b.stl"))
        );
        assert_eq!(resolve_uri("file:///abs/c.stl", urdf, &[]), Some(PathBuf::from("/abs/c.stl")));
        assert_eq!(resolve_uri("package://other-pkg/x.stl", urdf, &[]), None);
    }
}
