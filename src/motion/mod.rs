//! Stage 8: motion. For every action of the sequence, a joint-space trajectory of the
//! cell's robot: from where the last action ended to above the part at the feeder (or
//! the subassembly on its build fixture), down, close, up, across to above the target,
//! a straight descent along the approach, open, and back up. Free-space moves are
//! planned with RRT-Connect, shortcut, smoothed and timed; straight moves follow the tool
//! in Cartesian steps through IK. Key configurations are chained action by action; the
//! free-space queries, each in the world of its own action, are then planned in parallel.

pub mod bench;
mod fixtures;
pub mod ik;
pub mod rng;
pub use crate::robot;
pub mod rrt;
pub mod scene;
pub mod spheres;
pub mod trajectory;

pub use fixtures::Fixtures;

use std::collections::HashSet;
use std::time::{Duration, Instant};

use nalgebra::{Isometry3, Vector3};
use parry3d_f64::shape::SharedShape;
use rayon::prelude::*;

use crate::cancel::Cancel;
use crate::diag::{Code, Diagnostic};
use crate::geometry::{Geometry, GraspOption, Orientation, Reach};
use crate::model::{AssemblyId, Cell, InstanceKind, MAX_RESOLUTION, MAX_TIMEOUT, Model, Pose};
use crate::sequence::Sequence;
use crate::source::World;
use rng::Rng;
use robot::Robot;
use scene::{Attached, Body, Scene};
use trajectory::Point;

/// Edges are checked every 0.25 % of the joint space's extent by default: OMPL's 1 % lets
/// a 6-axis arm's links move several centimetres between checks.
const RESOLUTION: f64 = 0.0025;
/// Straight moves are solved every 5 mm of tool travel.
const CARTESIAN_STEP: f64 = 0.005;
/// Smoothing passes over each free-space path; each doubles its waypoints before the
/// nearly straight ones are dropped again.
const SMOOTHING_PASSES: usize = 4;
/// How far, as a share of the resolution, smoothing's straightened edges may cut across
/// the smoothed curve, and the timing's corners may take the arm off the path: an eighth,
/// well within the step the verifier checks at.
const DEVIATION: f64 = 0.125;
/// Random configurations sampled for the allowed-collision matrix.
pub(crate) const ACM_SAMPLES: usize = 400;

/// What the arm carries, and what stands in the cell, from a point of a trajectory on.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Phase {
    /// To the part, with nothing held, the part not yet placed.
    Empty,
    /// Carrying the part to its place.
    Holding,
    /// Back up from the placed part.
    Released,
}

/// One action's motion, in the order of the plan's actions.
#[derive(Clone, Debug, Default)]
pub struct ActionMotion {
    pub points: Vec<Point>,
    /// From which point on each phase holds, in order.
    pub phases: Vec<(usize, Phase)>,
    /// The point where the part is in its place.
    pub place_index: usize,
    pub iterations: u64,
    pub collision_checks: u64,
}

pub struct Motions {
    pub joint_names: Vec<String>,
    pub actions: Vec<ActionMotion>,
}

/// Everything an action's motion needs, found in build order.
pub struct Task {
    /// `cell_T_tcp` above the pick, at the pick, above the target, at the target.
    pub pick_above: Pose,
    pub pick: Pose,
    pub place_above: Pose,
    pub place: Pose,
    /// The carried body in the flange frame, once held.
    pub held: Attached,
    pub tool: Attached,
    /// `flange_T_tcp` of the tool.
    pub flange_t_tcp: Pose,
    /// What is in the cell before the action, and after it (the part placed).
    pub before: Vec<Body>,
    pub after: Vec<Body>,
    /// Placed parts the carried part is joined to (see [`Scene::joined`]).
    pub joined: Vec<usize>,
    /// Instance span, for diagnostics.
    pub span: crate::source::Span,
    pub name: String,
    /// The names of the instances of the part's assembly, for diagnostics.
    pub part_names: std::sync::Arc<[String]>,
    /// A subassembly that goes in another way up than its build left it on its fixture:
    /// (how it sits, how it goes in). The arm cannot turn it over in its grip.
    pub goes_in_turned: Option<(Orientation, Orientation)>,
    /// A subassembly, picked up from its build fixture rather than the feeder.
    pub from_fixture: bool,
    /// Where the part's assembly is a subassembly: its name, and where its build fixture
    /// stands (x and y in the cell, metres).
    pub built_on_fixture: Option<(String, [f64; 2])>,
    /// The station turns an assembly over right before this action (this one's, or the
    /// subassembly it places): what was built lies another way now, perhaps where the arm
    /// last was, so the action before ends back at the arm's home.
    pub turned_first: bool,
}

impl Task {
    /// The name of instance `i` of the part's assembly (for diagnostics).
    pub fn part_name(&self, i: usize) -> String {
        self.part_names.get(i).cloned().unwrap_or_default()
    }

    /// The world before the action (`after`: with the part placed).
    pub fn scene<'a>(&self, arm: &'a Arm, after: bool) -> Scene<'a> {
        let mut scene = Scene::new(
            &arm.robot,
            arm.base,
            if after { self.after.clone() } else { self.before.clone() },
            &arm.allowed,
        );
        scene.joined = self.joined.clone();
        scene
    }
}

/// The robot of the root's cell, loaded and with its allowed-collision matrix.
pub struct Arm {
    pub robot: Robot,
    pub allowed: HashSet<(usize, usize)>,
    pub base: Pose,
    pub home: Vec<f64>,
    /// How far the flange gets from the shoulder, for what E0803 and the reach stage say.
    pub reach: ArmReach,
}

impl Arm {
    pub fn load(world: &dyn World, model: &Model) -> Result<Arm, Vec<Diagnostic>> {
        let root = model.root.expect("a root");
        let (cell_id, _) = model.assembly(root).placement.expect("the root is in a cell");
        let cell = model.cell(cell_id);
        let declared = model.robot(cell.robot);
        let robot = Robot::from_urdf(world, &declared.urdf, &declared.description, &declared.flange, declared.span)?;
        let tool = cell
            .grasps
            .first()
            .map(|g| model.tool(model.grasp(*g).tool))
            .map(|t| attached_tool(t, t.kind.opening_max()))
            .unwrap_or_default();
        let mut allowed = scene::cached_allowed_collisions(world, &robot, &tool, ACM_SAMPLES, model.plan.motion.seed);
        let link = |name: &str| {
            let tool = (name == crate::model::TOOL_PSEUDO_LINK).then_some(robot.links.len());
            robot.links.iter().position(|l| l.name == name).or(tool)
        };
        for (a, b, allow) in &declared.collisions {
            if let (Some(a), Some(b)) = (link(a), link(b)) {
                let pair = (a.min(b), a.max(b));
                if *allow {
                    allowed.insert(pair);
                } else {
                    allowed.remove(&pair);
                }
            }
        }
        let backwards = tools_into_arm(&robot, model, cell, declared.span);
        if !backwards.is_empty() {
            return Err(backwards);
        }
        let reach = ArmReach::of(&robot);
        Ok(Arm { robot, allowed, base: cell.robot_base, home: cell.home.clone(), reach })
    }
}

/// E0516 for each tool of `cell` that points into the arm: its approach axis is more
/// than 45 degrees from the way out of the flange (from the nearest joint behind it to
/// the flange), and mounted so it lies inside a link (by over 1 mm: a tool that only
/// touches the flange face is mounted right, and one mounted at an angle on a bracket
/// that clears the arm is left alone).
fn tools_into_arm(robot: &Robot, model: &Model, cell: &Cell, robot_span: crate::source::Span) -> Vec<Diagnostic> {
    let poses = robot.link_poses(&vec![0.0; robot.variables.len()]);
    let flange = poses[robot.flange];
    let mut link = robot.flange;
    let mut out_world = None;
    while let Some(j) = robot.joints.iter().find(|j| j.child == link) {
        let behind = (poses[j.parent] * j.origin).translation.vector;
        let way = flange.translation.vector - behind;
        if way.norm() > 1e-3 {
            out_world = Some(way.normalize());
            break;
        }
        link = j.parent;
    }
    let Some(out_world) = out_world else { return Vec::new() };
    let out = flange.rotation.inverse() * out_world;
    let flange_name = &robot.links[robot.flange].name;
    let mut seen = Vec::new();
    let mut found = Vec::new();
    for &g in &cell.grasps {
        let tool_id = model.grasp(g).tool;
        if seen.contains(&tool_id) {
            continue;
        }
        seen.push(tool_id);
        let tool = model.tool(tool_id);
        let approach = tool.flange_t_tcp.rotation * Vector3::z();
        if approach.dot(&out) >= std::f64::consts::FRAC_PI_4.cos() {
            continue;
        }
        let solids = attached_tool(tool, tool.kind.opening_max());
        let inside = robot.links.iter().enumerate().find(|(l, link)| {
            link.shapes.iter().any(|(link_t_shape, shape)| {
                solids.iter().any(|(flange_t_solid, solid)| {
                    let contact = parry3d_f64::query::contact(
                        &(poses[*l] * link_t_shape),
                        shape.as_ref(),
                        &(flange * flange_t_solid),
                        solid.as_ref(),
                        0.0,
                    );
                    matches!(contact, Ok(Some(c)) if c.dist < -1e-3)
                })
            })
        });
        let Some((_, inside)) = inside else { continue };
        // The mount that points the tool out: the same place, turned by the rotation that
        // takes its approach onto the way out.
        let mount = tool.flange_t_tcp * Pose::translation(0.0, 0.0, -tool.kind.length());
        let turn = nalgebra::UnitQuaternion::rotation_between(&approach, &out).unwrap_or_else(|| {
            let across = if approach.y.abs() < 0.9 { Vector3::y() } else { Vector3::x() };
            let axis = nalgebra::Unit::new_normalize(approach.cross(&across));
            nalgebra::UnitQuaternion::from_axis_angle(&axis, std::f64::consts::PI)
        });
        let (roll, pitch, yaw) = (turn * mount.rotation).euler_angles();
        let t = mount.translation.vector;
        let length = |v: f64| if v.abs() < 5e-5 { "0".to_string() } else { format!("{:.1} mm", v * 1e3) };
        let angle = |v: f64| if v.abs() < 1e-6 { "0".to_string() } else { format!("{:.0} deg", v.to_degrees()) };
        found.push(
            Diagnostic::new(
                Code::ToolIntoArm,
                robot_span,
                format!(
                    "the tool `{}` points into the arm: its approach axis is the flange link `{flange_name}`'s {}, and the way out of the flange is its {} ({:.0} deg apart), so mounted there the tool lies inside `{}`",
                    tool.name,
                    axis_words(&approach),
                    axis_words(&out),
                    approach.angle(&out).to_degrees(),
                    inside.name
                ),
            )
            .label(format!("the flange link `{flange_name}`, whose {} points back into the arm", axis_words(&approach)))
            .with_secondary(tool.span, "mounted along the flange's +z unless its `mount` turns it")
            .help(format!(
                "the robot's `flange` should name a link whose +z points out of the flange face (as ROS-Industrial's `tool0` does): fix that link's joint `rpy` in the URDF, or turn the tool in its `mount`: `mount at ({}, {}, {}) rot ({}, {}, {})` points it out",
                length(t.x),
                length(t.y),
                length(t.z),
                angle(roll),
                angle(pitch),
                angle(yaw)
            )),
        );
    }
    found
}

/// A direction in a frame, as the axis it lies along ("+z", "-x") or its components.
fn axis_words(v: &Vector3<f64>) -> String {
    for (i, name) in ["x", "y", "z"].iter().enumerate() {
        if v[i].abs() > 10f64.to_radians().cos() {
            return format!("{}{name}", if v[i] > 0.0 { "+" } else { "-" });
        }
    }
    format!("({:.2}, {:.2}, {:.2})", v.x, v.y, v.z)
}

/// The diagonal of the joint space.
fn extent(robot: &Robot) -> f64 {
    robot.variables.iter().map(|v| (v.upper - v.lower).powi(2)).sum::<f64>().sqrt()
}

/// The joint-space step edges are checked at: the plan's, or `RESOLUTION` of the
/// space's extent, but never coarser than [`MAX_RESOLUTION`].
pub fn resolution(robot: &Robot, settings: &crate::model::MotionSettings) -> f64 {
    settings.resolution.unwrap_or_else(|| default_resolution(robot))
}

/// How much finer than planning (at the default resolution or finer) trajectories are
/// verified.
pub const FINER: f64 = 4.0;

fn default_resolution(robot: &Robot) -> f64 {
    (RESOLUTION * extent(robot)).min(MAX_RESOLUTION)
}

/// The joint-space step the verifier checks trajectories at, between their points: a
/// quarter ([`FINER`]) of the finer of the plan's resolution and
/// the default one. A coarse `resolution` in the plan makes planning faster, never
/// verification weaker.
pub fn verification_step(robot: &Robot, settings: &crate::model::MotionSettings) -> f64 {
    resolution(robot, settings).min(default_resolution(robot)) / FINER
}

/// The tool's solids in the flange frame with the fingers `opening` apart.
fn attached_tool(tool: &crate::model::Tool, opening: f64) -> Attached {
    crate::geometry::tool_solids(tool, opening)
        .into_iter()
        .map(|(pose, shape)| (tool.flange_t_tcp * pose, as_sequenced(shape)))
        .collect()
}

/// A box of the tool as the sequencer's grasp volumes have it, `TOLERANCE` in from each
/// face (meshes are kept as they are there too): a finger flush against the next part,
/// which the sequencer allows, is not a collision here either.
fn as_sequenced(shape: SharedShape) -> SharedShape {
    match shape.as_cuboid() {
        Some(c) => {
            let half = crate::geometry::inset(c.half_extents);
            SharedShape::cuboid(half.x, half.y, half.z)
        }
        None => shape,
    }
}

/// The cell's table and fixtures in the cell frame, from the shapes geometry already
/// built for the root (boxes, cylinders, meshes and hulls alike).
fn cell_obstacles(geometry: &Geometry, root: AssemblyId, cell_t_root: &Pose) -> Vec<Body> {
    geometry
        .get(root)
        .map(|g| g.obstacles.iter())
        .into_iter()
        .flatten()
        .flat_map(|(name, volume)| {
            let name: std::sync::Arc<str> = name.as_str().into();
            volume
                .primitives
                .iter()
                .map(move |p| Body::new(cell_t_root * p.pose, p.shape.clone()).of_obstacle(name.clone()))
        })
        .collect()
}

/// The tasks of every action, in the plan's order (a subassembly's actions before its
/// placement), each in the frame where its assembly is built.
pub fn tasks(model: &Model, geometry: &Geometry, sequence: &Sequence, arm: &Arm) -> Vec<Task> {
    let root = model.root.expect("a root");
    let (cell_id, cell_t_root) = model.assembly(root).placement.expect("the root is in a cell");
    let cell = model.cell(cell_id);
    let mut out = Vec::new();
    let fixtures = Fixtures::new(model, geometry, Some(&arm.robot));
    let fixture = |depth: usize| fixtures.at(depth);
    let cell_bodies = cell_obstacles(geometry, root, &cell_t_root);
    let context = Context { model, geometry, sequence, cell, cell_bodies: &cell_bodies, fixtures: &fixture };
    collect(&context, 0, root, cell_t_root, &mut out);
    out
}

fn bodies_of(geometry: &crate::geometry::AssemblyGeometry, instance: usize, frame: &Pose) -> Vec<Body> {
    geometry.parts[instance]
        .body
        .primitives
        .iter()
        .map(|p| Body::new(frame * p.pose, p.shape.clone()).of_instance(instance))
        .collect()
}

/// What every level of [`collect`] shares.
struct Context<'a> {
    model: &'a Model,
    geometry: &'a Geometry,
    sequence: &'a Sequence,
    cell: &'a Cell,
    /// The table and fixtures, in the cell frame.
    cell_bodies: &'a [Body],
    fixtures: &'a dyn Fn(usize) -> Pose,
}

fn collect(context: &Context, depth: usize, id: AssemblyId, cell_t_assembly: Pose, out: &mut Vec<Task>) {
    let Context { model, geometry, sequence, cell, .. } = *context;
    let Some(plan) = sequence.get(id) else { return };
    let assembly = model.assembly(id);
    // Subassemblies of this assembly are built one level deeper.
    let fixture = (context.fixtures)(depth + 1);
    let mut placed: Vec<Body> = context.cell_bodies.to_vec();
    let mut placed_instances: Vec<usize> = Vec::new();
    let mut sitting = plan.actions.first().map(|a| a.orientation);
    let part_names: std::sync::Arc<[String]> = assembly.instances.iter().map(|i| i.name.clone()).collect();
    for action in &plan.actions {
        let instance = &assembly.instances[action.instance];
        let Some(geo) = geometry.view(id, action.orientation) else { continue };
        // Turned over: what is built so far now lies the new way.
        let turned_first = sitting != Some(action.orientation);
        if turned_first {
            sitting = Some(action.orientation);
            placed = context.cell_bodies.to_vec();
            for &done in &placed_instances {
                placed.extend(bodies_of(geo, done, &cell_t_assembly));
            }
        }
        placed_instances.push(action.instance);
        if let InstanceKind::Subassembly(sub) = instance.kind {
            collect(context, depth + 1, sub, fixture, out);
        }
        let option: &GraspOption = &geo.parts[action.instance].grasps[action.option];
        let tool = model.tool(model.grasp(action.grasp).tool);
        let place = cell_t_assembly * option.tcp;
        // How a subassembly sits on its fixture when it is picked up.
        let sub_sits = match instance.kind {
            InstanceKind::Subassembly(sub) => {
                Some(action.picked.unwrap_or_else(|| sequence.get(sub).map_or(Orientation::ZUp, |p| p.sits())))
            }
            InstanceKind::Part(_) => None,
        };
        // Where it is picked up: a part from the feeder, upright as it will be placed; a
        // subassembly from the fixture it was built on.
        let pick = match instance.kind {
            InstanceKind::Part(_) => {
                let b = geo.parts[action.instance].bounds;
                let bottom_centre = cell_t_assembly
                    * nalgebra::Point3::new((b.min.x + b.max.x) / 2.0, (b.min.y + b.max.y) / 2.0, b.min.z);
                let feeder = cell.feeder.translation.vector;
                Isometry3::translation(
                    feeder.x - bottom_centre.x,
                    feeder.y - bottom_centre.y,
                    feeder.z - bottom_centre.z,
                ) * place
            }
            // As its build left it there (turned the way of its last action), or as the
            // station turned it for placing.
            InstanceKind::Subassembly(sub) => {
                let sub_turn = sub_sits.and_then(|sits| geometry.view(sub, sits)).map_or(Pose::identity(), |g| g.turn);
                fixture * sub_turn * (geo.turn * instance.pose).inverse() * option.tcp
            }
        };
        let goes_in_turned = sub_sits.and_then(|sits| {
            Orientation::of_placement(&(geo.turn * instance.pose))
                .filter(|&goes_in| goes_in != sits)
                .map(|goes_in| (sits, goes_in))
        });
        let up = |p: &Pose, d: f64| Isometry3::translation(0.0, 0.0, d) * p;
        let back = |p: &Pose, d: f64| {
            let dir = cell_t_assembly.rotation * option.approach;
            Isometry3::translation(-dir.x * d, -dir.y * d, -dir.z * d) * p
        };
        let distance = model.grasp(action.grasp).distance.max(0.01);
        let flange_at_place = place * tool.flange_t_tcp.inverse();
        let here = bodies_of(geo, action.instance, &cell_t_assembly);
        let held: Attached = here.iter().map(|b| (flange_at_place.inverse() * b.pose, b.shape.clone())).collect();
        let before = placed.clone();
        placed.extend(here);
        out.push(Task {
            pick_above: up(&pick, distance),
            pick,
            place_above: back(&place, distance),
            place,
            held,
            tool: attached_tool(tool, option.opening),
            flange_t_tcp: tool.flange_t_tcp,
            before,
            after: placed.clone(),
            joined: geo.parts[action.instance].connected.clone(),
            span: instance.span,
            name: instance.name.clone(),
            part_names: part_names.clone(),
            goes_in_turned,
            from_fixture: matches!(instance.kind, InstanceKind::Subassembly(_)),
            built_on_fixture: (depth > 0).then(|| {
                let at = cell_t_assembly.translation.vector;
                (assembly.name.clone(), [at.x, at.y])
            }),
            turned_first: turned_first || action.picked.is_some(),
        });
    }
}

/// Key configurations of one action, chained from the previous action's end.
struct Keys {
    start: Vec<f64>,
    pick_above: Vec<f64>,
    /// Down to the pick and back up (holding on the way up), then down to the place and
    /// back up (empty): dense Cartesian paths.
    descend_pick: Vec<Vec<f64>>,
    descend_place: Vec<Vec<f64>>,
    /// Above the place, where the action ends unless it goes on back `home`.
    place_above: Vec<f64>,
    /// The arm's home, when the next action cannot start where this one ends: it follows
    /// a turnover ([`Task::turned_first`]), or its tool, opened for its own part, would hit
    /// what is placed there. The arm goes back home, empty, first.
    home: Option<Vec<f64>>,
}

/// Plans every action's motion. `progress` is called after each action is planned.
/// E0806 at the part the motion stage stopped before.
fn out_of_time_diagnostic(total: f64, next: &Task, how_far: &str) -> Diagnostic {
    Diagnostic::new(
        Code::MotionTimeLimit,
        next.span,
        format!("motion planning stopped at its time limit of {total} s: {how_far}"),
    )
    .label("the motion stage stopped before this part")
    .help(
        "raise `total` in `motion rrt_connect(...)` of the `plan` block (default 600 s), or build fewer parts at once",
    )
}

/// `screen` is the verifier's collision check of one action's trajectory, in words: an
/// edge checked at the planner's resolution can graze what the verifier's finer step
/// sees, and then that action is planned again, finer, rather than the compile failing.
pub fn plan(
    model: &Model,
    geometry: &Geometry,
    sequence: &Sequence,
    arm: &Arm,
    cancel: &Cancel,
    progress: &(dyn Fn() + Sync),
    screen: &(dyn Fn(&Task, &ActionMotion) -> Option<String> + Sync),
) -> Result<Motions, Vec<Diagnostic>> {
    let settings = &model.plan.motion;
    let started = std::time::Instant::now();
    // The whole stage's time limit, read off the clock: only a plan that fails it would
    // differ between runs, and such a run writes no plan.
    let total = Duration::try_from_secs_f64(settings.total.clamp(0.0, crate::model::MAX_TOTAL))
        .unwrap_or(Duration::from_secs(600));
    let out_of_time = || started.elapsed() > total;
    let tasks = tasks(model, geometry, sequence, arm);
    let robot = &arm.robot;
    let range = settings.range.unwrap_or(0.2 * extent(robot));
    let resolution = resolution(robot, settings);
    let step = verification_step(robot, settings);
    let to_base = arm.base.inverse();
    let no_held: Attached = Vec::new();
    let mut rng = Rng::new(settings.seed);
    let mut keys: Vec<Keys> = Vec::with_capacity(tasks.len());
    let mut errors = Vec::new();
    let mut previous = arm.home.clone();
    let mut checks = vec![0u64; tasks.len()];
    for (k, task) in tasks.iter().enumerate() {
        if cancel.is_cancelled() {
            return Err(Vec::new());
        }
        let scene_before = task.scene(arm, false);
        let scene_after = task.scene(arm, true);
        // What was built is turned over before this action, or this action's tool, opened
        // for its part, would hit what is placed where the last one ended: the one before
        // goes home first.
        if (task.turned_first || !scene_before.valid(&previous, &task.tool, &no_held))
            && let Some(last) = keys.last_mut()
        {
            last.home = Some(arm.home.clone());
            previous = arm.home.clone();
        }
        let target = |tcp: &Pose| to_base * tcp * task.flange_t_tcp.inverse();
        let solve = |tcp: &Pose, seed: &[f64], scene: &Scene, held: &Attached, rng: &mut Rng| {
            ik::solve_near(robot, &target(tcp), seed, &[&arm.home], 24, rng, &mut |q| scene.valid(q, &task.tool, held))
        };
        let names = |i: usize| task.part_name(i);
        // What the arm hits at `q` in `scene`, in words (for the diagnostic).
        let hit = |q: &[f64], scene: &Scene, held: &Attached| scene.explain(q, &task.tool, held, &names);
        // Why no collision-free pose puts the tool at `tcp`: what a pose that ignores
        // collisions hits.
        let blocked = |tcp: &Pose, seed: &[f64], scene: &Scene, held: &Attached, rng: &mut Rng| {
            ik::solve_near(robot, &target(tcp), seed, &[&arm.home], 24, rng, &mut |_| true)
                .and_then(|q| hit(&q, scene, held))
        };
        if let Some((sits, goes_in)) = task.goes_in_turned {
            errors.push(turned_subassembly(task, sits, goes_in));
            break;
        }
        let result = (|| -> Result<Keys, (KeyPose, Option<String>)> {
            let pick_above =
                solve(&task.pick_above, &previous, &scene_before, &no_held, &mut rng).ok_or_else(|| {
                    (KeyPose::AboveFeeder, blocked(&task.pick_above, &previous, &scene_before, &no_held, &mut rng))
                })?;
            let descend_pick = cartesian(robot, &task.pick_above, &task.pick, &pick_above, &target, &mut |q| {
                scene_before.valid(q, &task.tool, &no_held)
            })
            .map_err(|q| (KeyPose::DownToFeeder, q.and_then(|q| hit(&q, &scene_before, &no_held))))?;
            let from = descend_pick.first().unwrap_or(&pick_above).clone();
            let place_above =
                solve(&task.place_above, &from, &scene_before, &task.held, &mut rng).ok_or_else(|| {
                    (KeyPose::AbovePlace, blocked(&task.place_above, &from, &scene_before, &task.held, &mut rng))
                })?;
            let descend_place = cartesian(robot, &task.place_above, &task.place, &place_above, &target, &mut |q| {
                scene_before.valid(q, &task.tool, &task.held)
            })
            .map_err(|q| (KeyPose::DownIntoPlace, q.and_then(|q| hit(&q, &scene_before, &task.held))))?;
            // Back up along the approach with the fingers open: the part is now placed.
            if let Some(q) = descend_place.iter().rev().skip(1).find(|q| !scene_after.valid(q, &task.tool, &no_held)) {
                return Err((KeyPose::BackUp, hit(q, &scene_after, &no_held)));
            }
            Ok(Keys { start: previous.clone(), pick_above, descend_pick, descend_place, place_above, home: None })
        })();
        checks[k] = scene_before.checks.get() + scene_after.checks.get();
        match result {
            Ok(found) => {
                previous = found.place_above.clone();
                keys.push(found);
            }
            Err((what, contact)) => {
                errors.push(unreachable(arm, task, what, contact));
                break;
            }
        }
        if out_of_time()
            && let Some(next) = tasks.get(k + 1)
        {
            let how_far =
                format!("the arm's poses for {} of {} were found", k + 1, crate::diag::count(tasks.len(), "action"));
            errors.push(out_of_time_diagnostic(settings.total, next, &how_far));
            break;
        }
    }
    if !errors.is_empty() {
        return Err(errors);
    }
    let bounds: Vec<(f64, f64)> = robot.variables.iter().map(|v| (v.lower, v.upper)).collect();
    let velocity: Vec<f64> = robot.variables.iter().map(|v| v.velocity).collect();
    let acceleration: Vec<f64> = robot.variables.iter().map(|v| v.acceleration()).collect();
    // `check` keeps the timeout within 0 .. MAX_TIMEOUT; a model made otherwise gets a
    // second rather than a panic.
    let timeout =
        Duration::try_from_secs_f64(settings.timeout.clamp(1e-3, MAX_TIMEOUT)).unwrap_or(Duration::from_secs(1));
    let planner = ActionPlanner {
        arm,
        bounds: &bounds,
        velocity: &velocity,
        acceleration: &acceleration,
        range,
        verification_step: step,
        iterations: settings.iterations.max(1),
        timeout,
        seed: settings.seed,
        cancel,
    };
    // Free-space queries in parallel: each action has its own world and its own seed.
    let planned: Vec<Result<ActionMotion, Option<Diagnostic>>> = tasks
        .par_iter()
        .zip(keys.par_iter())
        .enumerate()
        .map(|(k, (task, key))| {
            if out_of_time() || cancel.is_cancelled() {
                return Err(None);
            }
            // An edge checked at the planner's resolution can graze what the verifier's
            // finer check sees: then plan that action again at a finer resolution.
            let mut result: Result<ActionMotion, Result<Diagnostic, String>> = Err(Err(String::new()));
            for attempt in 0..4 {
                let fine = resolution / f64::from(1u32 << (2 * attempt));
                match planner.plan(k, task, key, fine, checks[k]) {
                    Ok(motion) => match screen(task, &motion) {
                        None => {
                            result = Ok(motion);
                            break;
                        }
                        Some(contact) => result = Err(Err(contact)),
                    },
                    Err(d) => {
                        result = Err(Ok(d));
                        break;
                    }
                }
            }
            progress();
            result.map_err(|d| {
                Some(d.unwrap_or_else(|contact| {
                    Diagnostic::new(
                        Code::NoMotion,
                        task.span,
                        format!("no motion for `{}` stays clear at the verifier's resolution: {contact}", task.name),
                    )
                    .label("while planning this part's action")
                    .help(
                        "give the arm more room around this part, or a finer `resolution` in `motion rrt_connect(...)`",
                    )
                }))
            })
        })
        .collect();
    if cancel.is_cancelled() {
        return Err(Vec::new());
    }
    // Actions skipped for time: one diagnostic, at the first of them.
    if let Some(first) = planned.iter().position(|p| matches!(p, Err(None))) {
        let done = planned.iter().filter(|p| p.is_ok()).count();
        let how_far = format!("trajectories for {done} of {} were planned", crate::diag::count(tasks.len(), "action"));
        return Err(vec![out_of_time_diagnostic(settings.total, &tasks[first], &how_far)]);
    }
    let planned: Vec<Result<ActionMotion, Diagnostic>> =
        planned.into_iter().map(|p| p.map_err(|d| d.expect("only skipped actions have no diagnostic"))).collect();
    let mut actions = Vec::with_capacity(planned.len());
    for p in planned {
        match p {
            Ok(a) => actions.push(a),
            Err(d) => errors.push(d),
        }
    }
    if !errors.is_empty() {
        return Err(errors);
    }
    Ok(Motions { joint_names: robot.variables.iter().map(|v| v.name.clone()).collect(), actions })
}

/// Joint configurations every [`CARTESIAN_STEP`] along the straight line from `from` to
/// `to` (tool poses in the cell), each solved from the one before; `None` if a step has
/// no valid solution or the arm would jump.
fn cartesian(
    robot: &Robot,
    from: &Pose,
    to: &Pose,
    start: &[f64],
    target: &dyn Fn(&Pose) -> Pose,
    valid: &mut dyn FnMut(&[f64]) -> bool,
) -> Result<Vec<Vec<f64>>, Option<Vec<f64>>> {
    let length = (to.translation.vector - from.translation.vector).norm();
    let steps = (length / CARTESIAN_STEP).ceil().max(1.0) as usize;
    let mut path = vec![start.to_vec()];
    for s in 1..=steps {
        let pose = from.lerp_slerp(to, s as f64 / steps as f64);
        let last = path.last().expect("a start");
        let q = ik::solve_from(robot, &target(&pose), last).ok_or(None)?;
        // A step of a few millimetres moves no joint far; a big change is a flip.
        if ik::distance(&q, last) > 0.5 {
            return Err(None);
        }
        if !valid(&q) {
            return Err(Some(q));
        }
        path.push(q);
    }
    Ok(path)
}

/// The key pose of an action the arm failed to reach, in the order they are solved.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
enum KeyPose {
    AboveFeeder,
    DownToFeeder,
    AbovePlace,
    DownIntoPlace,
    BackUp,
}

impl KeyPose {
    /// After "the arm cannot reach `part` ".
    fn phrase(self) -> &'static str {
        match self {
            KeyPose::AboveFeeder => "above the feeder",
            KeyPose::DownToFeeder => "down to the part at the feeder",
            KeyPose::AbovePlace => "above its place",
            KeyPose::DownIntoPlace => "straight down into its place",
            KeyPose::BackUp => "back up from its place",
        }
    }

    fn at_feeder(self) -> bool {
        matches!(self, KeyPose::AboveFeeder | KeyPose::DownToFeeder)
    }
}

/// E0803: the arm cannot reach `at` of `task`, with what it hits in a pose that reaches
/// it (if one does). How far out of reach is measured from the arm's shoulder.
fn unreachable(arm: &Arm, task: &Task, at: KeyPose, contact: Option<String>) -> Diagnostic {
    let tcp = match at {
        KeyPose::AboveFeeder => task.pick_above,
        KeyPose::DownToFeeder => task.pick,
        KeyPose::AbovePlace => task.place_above,
        KeyPose::DownIntoPlace | KeyPose::BackUp => task.place,
    };
    let flange = arm.base.inverse() * tcp * task.flange_t_tcp.inverse();
    let stretch = arm.reach.stretch(&flange.translation.vector);
    // How far from straight down the tool holds a subassembly on its fixture: one that
    // goes into its parent at a slant sits upright there, so the grasp is tilted.
    let fixture = (task.from_fixture && at.at_feeder()).then(|| {
        let approach = tcp.rotation * Vector3::z();
        approach.dot(&-Vector3::z()).clamp(-1.0, 1.0).acos().to_degrees()
    });
    let on_fixture = task.built_on_fixture.as_ref().filter(|_| !at.at_feeder());
    unreachable_diagnostic(&task.name, task.span, at, stretch, contact, fixture, on_fixture)
}

/// Tilts of the tool on a fixture below this many degrees are not worth a word.
const SLANT_WORTH_SAYING: f64 = 5.0;

/// E0803 for a subassembly that its build leaves one way up on its fixture and that goes
/// in another: the arm, holding it from above, cannot turn it over.
fn turned_subassembly(task: &Task, sits: Orientation, goes_in: Orientation) -> Diagnostic {
    Diagnostic::new(
        Code::Unreachable,
        task.span,
        format!(
            "the arm cannot place `{}`: its build leaves it {} on its fixture, and it goes in {}",
            task.name,
            sits.words(),
            goes_in.words()
        ),
    )
    .label("this subassembly")
    .help(
        "asmc does not yet turn a finished subassembly over before placing it: build the submodel the way it goes in, or compile with `--no-motion`",
    )
}

/// [`unreachable`] once the flange's distance from the shoulder is known.
fn unreachable_diagnostic(
    part: &str,
    span: crate::source::Span,
    at: KeyPose,
    stretch: crate::geometry::Stretch,
    contact: Option<String>,
    fixture: Option<f64>,
    on_fixture: Option<&(String, [f64; 2])>,
) -> Diagnostic {
    let at_feeder = at.at_feeder();
    let mut where_ = match (fixture, at) {
        (Some(_), KeyPose::AboveFeeder) => "above its build fixture",
        (Some(_), KeyPose::DownToFeeder) => "down to it on its build fixture",
        _ => at.phrase(),
    }
    .to_string();
    if let Some((assembly, [x, y])) = on_fixture {
        let mm = |v: f64| format!("{:.0} mm", v * 1000.0);
        where_ =
            format!("{where_} in `{assembly}`, which is built on a fixture at ({}, {}) in the cell", mm(*x), mm(*y));
    }
    let tilt = fixture.filter(|t| *t >= SLANT_WORTH_SAYING);
    let reason = crate::geometry::Dropped::Unreachable { stretch, hit: contact };
    let how = if reason.beyond_reach() { format!("it {}", reason.describe()) } else { reason.describe() };
    let blocked =
        matches!(&reason, crate::geometry::Dropped::Unreachable { hit: Some(_), .. }) && !reason.beyond_reach();
    let help = match (blocked, at_feeder) {
        (true, true) => {
            "clear the space above the cell's `feeder` (or the subassemblies' build fixtures), or move the feeder"
        }
        (true, false) => {
            "clear the space above the part's place, or move the assembly (`assembly ... in CELL at (...)`)"
        }
        (false, true) => "move the cell's `feeder` (or the subassemblies' build fixtures) within the arm's reach",
        (false, false) => {
            "move the assembly closer to the robot, or the robot closer to it (`robot ... at (...)` in the cell)"
        }
    };
    let (how, help) = match tilt {
        Some(t) => (
            format!(
                "{how}; it goes into its parent turned from the way its build leaves it, so on its fixture the tool would hold it {t:.0}° from straight down"
            ),
            "build this submodel turned the way it goes into its parent, so that it is held straight from above, or compile with `--no-motion`",
        ),
        None => (how, help),
    };
    let help = match on_fixture {
        // The fixture is laid out for room, within reach of its centre: a subassembly too
        // big for the arm's reach around it has parts the arm cannot get to there.
        Some((assembly, _)) => format!(
            "the arm cannot get to this part of `{assembly}` on its build fixture: build the subassembly's parts in the \
             assembly that places it (in LDraw, the submodel's lines in the model that uses it), or use a cell whose arm \
             reaches farther"
        ),
        None => help.to_string(),
    };
    let label = if fixture.is_some() { "this subassembly" } else { "this part" };
    Diagnostic::new(Code::Unreachable, span, format!("the arm cannot reach `{part}` {where_}: {how}"))
        .label(label)
        .help(help)
}

/// The arm's reach: the flange cannot leave a ball about its shoulder, the origin of the
/// first joint on the way to the flange that is not a base yaw (the KR5's
/// `shoulder_pitch`, axis 2). The yaw, where there is one, turns the shoulder about its
/// axis, and a target is measured from the shoulder turned towards it.
#[derive(Clone, Debug)]
pub struct ArmReach {
    /// The shoulder joint, by name and index into the robot's joints (`None`: nothing moves).
    pub shoulder: String,
    joint: Option<usize>,
    /// The shoulder in the base frame with every joint at zero.
    at_zero: Vector3<f64>,
    /// The base yaw, where the first joint is one.
    yaw: Option<Yaw>,
    /// The farthest the flange's origin gets from the shoulder, metres: the best of
    /// `REACH_SAMPLES` random configurations, and each of the best few then climbed
    /// joint by joint to where no step of 0.1 mrad gets it farther: a pose the arm takes,
    /// so the true reach is at least this, and at most the links laid end to end (on the
    /// KR5, 661 mm against 702 mm: the links' offsets cannot all line up).
    pub radius: f64,
}

/// A base yaw: a point on its axis, the axis (base frame) and its range, radians.
#[derive(Clone, Debug)]
struct Yaw {
    point: Vector3<f64>,
    axis: nalgebra::Unit<Vector3<f64>>,
    lower: f64,
    upper: f64,
}

/// Random configurations sampled for [`ArmReach::radius`], and how many of the best are
/// climbed from.
const REACH_SAMPLES: usize = 2000;
const REACH_CLIMBS: usize = 8;

impl ArmReach {
    pub fn of(robot: &Robot) -> ArmReach {
        // The joints from the base to the flange, base first.
        let mut chain = Vec::new();
        let mut link = robot.flange;
        while let Some(j) = robot.joints.iter().position(|j| j.child == link) {
            chain.push(j);
            link = robot.joints[j].parent;
        }
        chain.reverse();
        let mut moving = chain.into_iter().filter(|&j| !matches!(robot.joints[j].drive, robot::Drive::None));
        let zero = vec![0.0; robot.variables.len()];
        let poses = robot.link_poses(&zero);
        let origin = |j: usize| poses[robot.joints[j].parent] * robot.joints[j].origin;
        let first = moving.next();
        let yaw = first.and_then(|j| {
            let joint = &robot.joints[j];
            let robot::Drive::Variable(v) = joint.drive else { return None };
            let axis = origin(j).rotation * joint.axis;
            let turns = matches!(joint.kind, robot::JointKind::Revolute | robot::JointKind::Continuous);
            let variable = &robot.variables[v];
            (turns && axis.z.abs() > 1.0 - 1e-9).then(|| {
                let range = if variable.continuous {
                    (-f64::INFINITY, f64::INFINITY)
                } else {
                    (variable.lower, variable.upper)
                };
                Yaw { point: origin(j).translation.vector, axis, lower: range.0, upper: range.1 }
            })
        });
        let joint = if yaw.is_some() { moving.next().or(first) } else { first };
        let yaw = yaw.filter(|_| joint != first);
        let at_zero = joint.map_or(Vector3::zeros(), |j| origin(j).translation.vector);
        let shoulder = joint.map_or(String::new(), |j| robot.joints[j].name.clone());
        let mut reach = ArmReach { shoulder, joint, at_zero, yaw, radius: 0.0 };
        reach.radius = reach.farthest(robot);
        reach
    }

    /// How far the flange is from the shoulder at `q`.
    fn spread(&self, robot: &Robot, q: &[f64]) -> f64 {
        let poses = robot.link_poses(q);
        let shoulder = match self.joint {
            Some(j) => (poses[robot.joints[j].parent] * robot.joints[j].origin).translation.vector,
            None => Vector3::zeros(),
        };
        (poses[robot.flange].translation.vector - shoulder).norm()
    }

    fn farthest(&self, robot: &Robot) -> f64 {
        let mut rng = Rng::new(7);
        let mut samples: Vec<(f64, Vec<f64>)> = (0..REACH_SAMPLES)
            .map(|_| {
                let q: Vec<f64> = robot.variables.iter().map(|v| rng.range(v.lower, v.upper)).collect();
                (self.spread(robot, &q), q)
            })
            .collect();
        samples.sort_by(|a, b| b.0.total_cmp(&a.0));
        let mut best = samples.first().map_or(0.0, |s| s.0);
        for (mut far, mut q) in samples.into_iter().take(REACH_CLIMBS) {
            for step in [0.2, 0.05, 0.01, 2e-3, 5e-4, 1e-4] {
                // Each round gets farther, within a bounded number of rounds.
                for _ in 0..400 {
                    let mut moved = false;
                    for (i, v) in robot.variables.iter().enumerate() {
                        for sign in [1.0, -1.0] {
                            let mut next = q.clone();
                            next[i] = (q[i] + sign * step).clamp(v.lower, v.upper);
                            let d = self.spread(robot, &next);
                            if d > far + 1e-12 {
                                (far, q, moved) = (d, next, true);
                            }
                        }
                    }
                    if !moved {
                        break;
                    }
                }
            }
            best = best.max(far);
        }
        best
    }

    /// The flange's target `flange` (base frame) against the reach: its distance from the
    /// shoulder, turned by the yaw (within its range) as near to it as it goes.
    pub fn stretch(&self, flange: &Vector3<f64>) -> crate::geometry::Stretch {
        let needed = match self.yaw {
            None => (flange - self.at_zero).norm(),
            Some(Yaw { point, axis, lower, upper }) => {
                let arm = self.at_zero - point;
                let to = flange - point;
                let radial = |v: Vector3<f64>| v - axis.into_inner() * axis.dot(&v);
                let (a, b) = (radial(arm), radial(to));
                // The yaw that turns the shoulder's radial offset onto the target's.
                let facing = axis.dot(&a.cross(&b)).atan2(a.dot(&b));
                let tau = std::f64::consts::TAU;
                let mut yaws: Vec<f64> =
                    (-3..=3).map(|k| facing + k as f64 * tau).filter(|y| (lower..=upper).contains(y)).collect();
                yaws.extend([lower, upper].into_iter().filter(|y| y.is_finite()));
                yaws.iter()
                    .map(|&y| {
                        let turned = nalgebra::UnitQuaternion::from_axis_angle(&axis, y) * arm;
                        (to - turned).norm()
                    })
                    .fold(f64::INFINITY, f64::min)
            }
        };
        crate::geometry::Stretch { shoulder: self.shoulder.clone(), needed, reach: self.radius }
    }
}

/// What every action's free-space planning shares.
struct ActionPlanner<'a> {
    arm: &'a Arm,
    /// Per variable: limits, velocity, acceleration.
    bounds: &'a [(f64, f64)],
    velocity: &'a [f64],
    acceleration: &'a [f64],
    /// RRT-Connect's longest extension.
    range: f64,
    /// The verifier checks every `verification_step` ([`verification_step`]).
    verification_step: f64,
    /// Per free-space move: the bound that decides what is found.
    iterations: u64,
    /// Per action, on the clock: only a guard.
    timeout: Duration,
    seed: u64,
    cancel: &'a Cancel,
}

impl ActionPlanner<'_> {
    /// The timed trajectory of action `k` from its key configurations, planning edges
    /// checked every `resolution`; `key_checks` is what finding the keys cost, for the
    /// plan's figures.
    fn plan(
        &self,
        k: usize,
        task: &Task,
        key: &Keys,
        resolution: f64,
        key_checks: u64,
    ) -> Result<ActionMotion, Diagnostic> {
        let ActionPlanner {
            arm,
            bounds,
            velocity,
            acceleration,
            range,
            verification_step,
            iterations,
            timeout,
            seed,
            cancel,
        } = *self;
        // The timing's corners may leave the path by this much, which is also how far the
        // velocities may drift from one point to the next: the verifier allows one of its
        // steps, and the timing keeps within half of one even at a coarse planning resolution.
        let off_path = (resolution * DEVIATION).min(verification_step / 2.0);
        let mut rng = Rng::new(seed.wrapping_mul(0x100_0000_01b3).wrapping_add(k as u64));
        let scene = task.scene(arm, false);
        let scene_after = task.scene(arm, true);
        let deadline = Instant::now() + timeout;
        let mut counts = rrt::Counts::default();
        // Whether a move that found nothing ran out of its iterations (else of time).
        let out_of_iterations = std::cell::Cell::new(false);
        let free_in =
            |scene: &Scene, from: &[f64], to: &[f64], held: &Attached, rng: &mut Rng, counts: &mut rrt::Counts| {
                let mut valid = |q: &[f64]| scene.valid(q, &task.tool, held);
                let max_iterations = counts.iterations.saturating_add(iterations);
                let settings = rrt::Settings { range, resolution, deadline, max_iterations, cancel: cancel.clone() };
                let Some(mut path) = rrt::plan(from, to, bounds, &settings, rng, &mut valid, counts) else {
                    out_of_iterations.set(counts.iterations >= max_iterations);
                    return None;
                };
                trajectory::shortcut(&mut path, 60, resolution, rng, &mut valid);
                trajectory::smooth(&mut path, SMOOTHING_PASSES, resolution * DEVIATION, resolution, &mut valid);
                Some(path)
            };
        let free = |from: &[f64], to: &[f64], held: &Attached, rng: &mut Rng, counts: &mut rrt::Counts| {
            free_in(&scene, from, to, held, rng, counts)
        };
        // Each leg only once the one before was found: the action fails at the first that
        // is not.
        let to_pick = free(&key.start, &key.pick_above, &Vec::new(), &mut rng, &mut counts);
        let transfer = to_pick.as_ref().and_then(|_| {
            let from = key.descend_pick.first().unwrap_or(&key.pick_above);
            free(from, &key.place_above, &task.held, &mut rng, &mut counts)
        });
        // Home, empty, with the part in its place: the station turns what was built next.
        let retreat = transfer.as_ref().and_then(|_| match &key.home {
            Some(home) => free_in(&scene_after, &key.place_above, home, &Vec::new(), &mut rng, &mut counts),
            None => Some(Vec::new()),
        });
        let (Some(to_pick), Some(transfer), Some(retreat)) = (&to_pick, &transfer, &retreat) else {
            let leg = if to_pick.is_none() {
                "from where the arm was to above the part"
            } else if transfer.is_none() {
                "from where the part is picked up to above its place"
            } else {
                "back home from above its place, to make room for the next action"
            };
            let (within, raise) = if out_of_iterations.get() {
                (format!("{} iterations", crate::diag::thousands(iterations)), "iterations")
            } else {
                (format!("{:.1} s", timeout.as_secs_f64()), "timeout")
            };
            return Err(Diagnostic::new(
                Code::NoMotion,
                task.span,
                format!("no collision-free motion found for `{}` {leg} within {within}", task.name),
            )
            .label("while planning this part's action")
            .help(format!(
                "raise the `{raise}` of `motion rrt_connect(...)` in the plan, or give the arm more room around this \
                 part"
            )));
        };
        let (to_pick, transfer, retreat) = (to_pick.clone(), transfer.clone(), retreat.clone());
        let mut points = Vec::new();
        let mut phases = Vec::new();
        let mut t = 0.0;
        let push = |path: &[Vec<f64>],
                    phase: Phase,
                    points: &mut Vec<Point>,
                    phases: &mut Vec<(usize, Phase)>,
                    t: &mut f64| {
            let timed = trajectory::time_path(path, velocity, acceleration, off_path, *t);
            *t = timed.last().map_or(*t, |p| p.time);
            // Consecutive pieces share their end point.
            let skip = usize::from(!points.is_empty());
            phases.push((points.len().saturating_sub(1), phase));
            points.extend(timed.into_iter().skip(skip));
        };
        // The straight paths run downwards; the way back up is the same path reversed.
        let up = |path: &[Vec<f64>]| path.iter().rev().cloned().collect::<Vec<_>>();
        push(&to_pick, Phase::Empty, &mut points, &mut phases, &mut t);
        push(&key.descend_pick, Phase::Empty, &mut points, &mut phases, &mut t);
        push(&up(&key.descend_pick), Phase::Holding, &mut points, &mut phases, &mut t);
        push(&transfer, Phase::Holding, &mut points, &mut phases, &mut t);
        push(&key.descend_place, Phase::Holding, &mut points, &mut phases, &mut t);
        let place_index = points.len() - 1;
        push(&up(&key.descend_place), Phase::Released, &mut points, &mut phases, &mut t);
        if !retreat.is_empty() {
            push(&retreat, Phase::Released, &mut points, &mut phases, &mut t);
        }
        phases.dedup_by(|b, a| a.1 == b.1);
        Ok(ActionMotion {
            points,
            phases,
            place_index,
            iterations: counts.iterations,
            collision_checks: scene.checks.get() + key_checks,
        })
    }
}

/// The reach stage: the grasps of the root's parts that the arm cannot use at their place
/// (or above it, where the straight descent starts) without a collision with the cell.
/// The sequencer never chooses them. Subassemblies are built on their fixture, and their
/// actions are checked when their motion is planned.
pub fn reach(arm: &Arm, model: &Model, geometry: &Geometry) -> Reach {
    let mut out = Reach::default();
    let Some(root) = model.root else { return out };
    let Some((_, cell_t_root)) = model.assembly(root).placement else { return out };
    let obstacles = cell_obstacles(geometry, root, &cell_t_root);
    let to_base = arm.base.inverse();
    // Every grasp of every part in every orientation, checked in parallel: each with its
    // own seed (from its place in this list), each worker with its own scene.
    let mut items = Vec::new();
    for orientation in geometry.orientations(root) {
        let Some(geo) = geometry.view(root, orientation) else { continue };
        for (index, part) in geo.parts.iter().enumerate() {
            for (o, option) in part.grasps.iter().enumerate() {
                items.push((orientation, index, o, option));
            }
        }
    }
    let seed = model.plan.motion.seed;
    let dropped: Vec<_> = items
        .par_iter()
        .enumerate()
        .map_init(
            || Scene::new(&arm.robot, arm.base, obstacles.clone(), &arm.allowed),
            |scene, (k, &(orientation, index, o, option))| {
                let mut rng = Rng::new(seed ^ (k as u64).wrapping_mul(0x2545_f491_4f6c_dd1d));
                let grasp = model.grasp(option.grasp);
                let tool = model.tool(grasp.tool);
                let attached = attached_tool(tool, option.opening);
                let place = cell_t_root * option.tcp;
                let dir = cell_t_root.rotation * option.approach;
                let d = grasp.distance.max(0.01);
                let above = Isometry3::translation(-dir.x * d, -dir.y * d, -dir.z * d) * place;
                let solve = |tcp: &Pose, rng: &mut Rng, valid: &mut dyn FnMut(&[f64]) -> bool| {
                    let target = to_base * tcp * tool.flange_t_tcp.inverse();
                    ik::solve_near(&arm.robot, &target, &arm.home, &[], 12, rng, valid)
                };
                let mut valid = |q: &[f64]| scene.valid(q, &attached, &Vec::new());
                let missed = [place, above].into_iter().find(|tcp| solve(tcp, &mut rng, &mut valid).is_none())?;
                let flange = to_base * missed * tool.flange_t_tcp.inverse();
                let stretch = arm.reach.stretch(&flange.translation.vector);
                // What the arm hits where it would hold the tool ignoring collisions.
                let hit = solve(&missed, &mut rng, &mut |_| true)
                    .and_then(|q| scene.explain(&q, &attached, &Vec::new(), &|_| String::new()));
                Some((
                    (root, orientation, index),
                    (o, option.grasp, crate::geometry::Dropped::Unreachable { stretch, hit }),
                ))
            },
        )
        .collect();
    for (key, why) in dropped.into_iter().flatten() {
        out.unusable.entry(key).or_default().push(why);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reach_is_measured_from_the_shoulder_pitch_joint() {
        // The standard KR5: A1 (`shoulder_yaw`) turns about z, so the shoulder is A2
        // (`shoulder_pitch`), 0.203 + 0.13 m up and 105 mm off the A1 axis.
        let robot = stdlib_arm();
        let reach = ArmReach::of(&robot);
        assert_eq!(reach.shoulder, "shoulder_pitch");
        assert!((reach.at_zero - Vector3::new(0.075, 0.0735, 0.333)).norm() < 1e-9, "{:?}", reach.at_zero);
        // No pose gets the flange farther than the links laid end to end (each joint's
        // origin to the next one's is fixed in the link between them), and the climbed
        // maximum beats every random sample.
        let mut chain = Vec::new();
        let mut link = robot.flange;
        while let Some(j) = robot.joints.iter().find(|j| j.child == link) {
            chain.push(j);
            link = j.parent;
        }
        chain.reverse();
        let shoulder = chain.iter().position(|j| j.name == "shoulder_pitch").expect("on the chain");
        let links: f64 = chain[shoulder + 1..].iter().map(|j| j.origin.translation.vector.norm()).sum();
        let mut rng = Rng::new(99);
        let sampled = (0..5000)
            .map(|_| {
                let q: Vec<f64> = robot.variables.iter().map(|v| rng.range(v.lower, v.upper)).collect();
                reach.spread(&robot, &q)
            })
            .fold(0.0, f64::max);
        assert!(reach.radius >= sampled && reach.radius <= links + 1e-9, "{} {sampled} {links}", reach.radius);
        assert!((0.6..0.75).contains(&reach.radius), "{}", reach.radius);
        // Measured from the shoulder turned towards the target: along +y, 1 m out at its
        // height, it is 1 m less the shoulder's 105 mm offset from the A1 axis.
        let offset = 0.075f64.hypot(0.0735);
        let beside = reach.stretch(&Vector3::new(0.0, 1.0, 0.333));
        assert!((beside.needed - (1.0 - offset)).abs() < 1e-9, "{beside:?}");
        assert!((beside.beyond() - (1.0 - offset - reach.radius)).abs() < 1e-12);
        // Where facing it takes A1 to 180 deg, its +-170 deg leaves the shoulder 10 deg short.
        let angle = 0.0735f64.atan2(0.075) + std::f64::consts::PI;
        let behind = reach.stretch(&Vector3::new(angle.cos(), angle.sin(), 0.333));
        assert!(behind.needed > 1.0 - offset + 1e-4 && behind.needed < 1.0, "{behind:?}");
    }

    #[test]
    fn an_unreachable_key_pose_says_where_how_far_and_what_to_move() {
        let span = crate::source::Span { file: crate::source::FileId(0), start: 0, end: 2 };
        let stretch = |needed| crate::geometry::Stretch { shoulder: "shoulder_pitch".into(), needed, reach: 0.7 };
        let far = unreachable_diagnostic("b1", span, KeyPose::AbovePlace, stretch(0.8204), None, None, None);
        assert_eq!(far.code, Code::Unreachable);
        assert_eq!(
            far.message,
            "the arm cannot reach `b1` above its place: it is 120 mm beyond the arm's reach: the flange would be 820 mm from the arm's shoulder (joint `shoulder_pitch`), and it gets at most 700 mm from it"
        );
        assert!(far.help.as_deref().is_some_and(|h| h.starts_with("move the assembly closer")), "{:?}", far.help);
        let feeder = unreachable_diagnostic(
            "b1",
            span,
            KeyPose::DownToFeeder,
            stretch(0.5),
            Some("`link_4` hits `shelf`".into()),
            None,
            None,
        );
        assert_eq!(
            feeder.message,
            "the arm cannot reach `b1` down to the part at the feeder: no collision-free arm pose reaches it (`link_4` hits `shelf`)"
        );
        assert!(feeder.help.as_deref().is_some_and(|h| h.starts_with("clear the space above the cell's `feeder`")));
        let built = ("building".to_string(), [-0.145, -0.447]);
        let on_fixture = unreachable_diagnostic(
            "b1",
            span,
            KeyPose::AbovePlace,
            stretch(0.5),
            Some("link `link_1` hits link `link_3`".into()),
            None,
            Some(&built),
        );
        assert_eq!(
            on_fixture.message,
            "the arm cannot reach `b1` above its place in `building`, which is built on a fixture at (-145 mm, -447 mm) in the cell: no collision-free arm pose reaches it (link `link_1` hits link `link_3`)"
        );
        assert!(
            on_fixture.help.as_deref().is_some_and(|h| h.starts_with("the arm cannot get to this part of `building`")),
            "{:?}",
            on_fixture.help
        );
        let ik = unreachable_diagnostic("b1", span, KeyPose::BackUp, stretch(0.5), None, None, None);
        assert!(
            ik.message.contains("back up from its place: inverse kinematics finds no arm pose that reaches it, though it is within reach: the flange would be 500 mm from"),
            "{}",
            ik.message
        );
        assert!(ik.help.as_deref().is_some_and(|h| h.contains("closer to the robot")));
        let nan = unreachable_diagnostic("b1", span, KeyPose::AboveFeeder, stretch(f64::NAN), None, None, None);
        assert!(nan.message.contains("it is far beyond the arm's reach"), "{}", nan.message);
        assert!(nan.help.as_deref().is_some_and(|h| h.starts_with("move the cell's `feeder`")));
        // A subassembly is picked up from its fixture, not the feeder; one that goes in
        // turned (at a slant, say) would be held tilted there, and the help says how to
        // build it instead.
        let slanted = unreachable_diagnostic("dish", span, KeyPose::AboveFeeder, stretch(0.5), None, Some(44.0), None);
        assert!(
            slanted.message.starts_with("the arm cannot reach `dish` above its build fixture: "),
            "{}",
            slanted.message
        );
        assert!(slanted.message.ends_with("the tool would hold it 44° from straight down"), "{}", slanted.message);
        assert!(slanted.help.as_deref().is_some_and(|h| h.starts_with("build this submodel turned")));
        let straight = unreachable_diagnostic("dish", span, KeyPose::DownToFeeder, stretch(0.5), None, Some(0.0), None);
        assert!(straight.message.starts_with("the arm cannot reach `dish` down to it on its build fixture: "));
        assert!(!straight.message.contains("turned"), "{}", straight.message);
    }
    use crate::model::{MIN_RESOLUTION, MotionSettings, PlanSettings};
    use crate::source::{FileId, FsWorld, Span};

    fn stdlib_arm() -> Robot {
        let path = crate::stdlib::module_path("robots").expect("std::robots").with_file_name("urdf/kr5_sixx.urdf");
        Robot::load(&FsWorld, &path, "flange", Span::new(FileId(0), 0, 0)).map_err(|d| format!("{d:?}")).expect("loads")
    }

    fn with_resolution(resolution: Option<f64>) -> MotionSettings {
        MotionSettings { resolution, ..PlanSettings::default().motion }
    }

    #[test]
    fn a_coarse_resolution_does_not_coarsen_verification() {
        let robot = stdlib_arm();
        let default = verification_step(&robot, &with_resolution(None));
        assert!((default - RESOLUTION * extent(&robot) / 4.0).abs() < 1e-12, "{default}");
        assert_eq!(verification_step(&robot, &with_resolution(Some(MAX_RESOLUTION))), default);
        assert_eq!(resolution(&robot, &with_resolution(Some(MAX_RESOLUTION))), MAX_RESOLUTION);
        // A finer resolution makes verification finer too.
        assert_eq!(verification_step(&robot, &with_resolution(Some(MIN_RESOLUTION))), MIN_RESOLUTION / 4.0);
    }

    #[test]
    fn the_default_resolution_is_never_coarser_than_the_maximum() {
        let mut robot = stdlib_arm();
        for v in &mut robot.variables {
            v.lower = -1e300;
            v.upper = 1e300;
        }
        assert_eq!(resolution(&robot, &with_resolution(None)), MAX_RESOLUTION);
        assert_eq!(verification_step(&robot, &with_resolution(None)), MAX_RESOLUTION / 4.0);
    }
}
