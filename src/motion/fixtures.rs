//! Where subassemblies are built: one fixture per level of nesting, each placed on the
//! table where it keeps the most room from everything else the arm works at (the
//! assembly, the feeder, the turnover station, the robot's base and the other fixtures),
//! measured with their sizes and the tool's.
//!
//! A fixture near the feeder puts the part picked there beside a subassembly half built,
//! and the tool into it; the first layout (halfway between the feeder and the assembly,
//! each level 0.1 m nearer the feeder) put a third level on the feeder itself.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector2};

use crate::geometry::Geometry;
use crate::model::{AssemblyId, InstanceKind, Model};
use crate::pose::Pose;
use crate::robot::Robot;

/// The robot's base and the first links turning over it.
const BASE_RADIUS: f64 = 0.15;
/// How near the robot's base a fixture may go: nearer, the arm folds onto itself to hold
/// the tool straight down there.
const NEAREST: f64 = 0.35;
/// How much farther out than the assembly, the feeder and the station (which the user
/// placed within reach) a fixture may go.
const FARTHER: f64 = 0.1;
/// The room a part on the feeder takes.
const FEEDER_RADIUS: f64 = 0.03;
/// How far inside the table's edge a fixture's centre stays.
const TABLE_MARGIN: f64 = 0.05;
/// Candidates: every this many radians about the base, and metres out from it.
const ANGLE_STEP: f64 = std::f64::consts::PI / 90.0;
const RADIUS_STEP: f64 = 0.01;
/// Random restarts of inverse kinematics per pose a candidate is checked at.
const IK_TRIES: usize = 8;
/// At most this many candidates, best first, are checked for reach.
const MAX_TRIED: usize = 200;
/// Nesting levels beyond this share the last level's fixture (subassembly depth is
/// bounded at 128 anyway, and no cell has room for more).
const MAX_LEVELS: usize = 8;

/// The fixture of each level of subassemblies, in the cell frame.
#[derive(Clone, Debug)]
pub struct Fixtures {
    cell_t_root: Pose,
    /// Level 1 first.
    levels: Vec<Pose>,
}

impl Fixtures {
    /// The layout for the root of `model` in its cell (the identity where it has none).
    /// With the cell's `robot`, a fixture goes only where the arm holds each tool of the
    /// cell straight down over it, both ways round, at its surface and above what is
    /// built there (collisions aside).
    pub fn new(model: &Model, geometry: &Geometry, robot: Option<&Robot>) -> Fixtures {
        let Some(root) = model.root else { return Fixtures { cell_t_root: Pose::identity(), levels: Vec::new() } };
        let Some((cell_id, cell_t_root)) = model.assembly(root).placement else {
            return Fixtures { cell_t_root: Pose::identity(), levels: Vec::new() };
        };
        let cell = model.cell(cell_id);
        let extent = |id: AssemblyId| {
            geometry.get(id).filter(|g| !g.parts.is_empty()).map(|g| {
                let b = g.bounds();
                let centre = cell_t_root * nalgebra::Point3::from((b.min + b.max) / 2.0);
                (Vector2::new(centre.x, centre.y), radius_of(g))
            })
        };
        let (root_centre, root_radius) = extent(root).unwrap_or((cell_t_root.translation.vector.xy(), 0.0));
        let radii = level_radii(model, geometry, root);
        let mut tools: Vec<crate::model::ToolId> = cell.grasps.iter().map(|&g| model.grasp(g).tool).collect();
        tools.sort_unstable_by_key(|t| t.0);
        tools.dedup();
        let tool = tools.iter().map(|&t| tool_radius(model.tool(t))).fold(0.0, f64::max);
        let base = cell.robot_base.translation.vector.xy();
        let feeder = cell.feeder.translation.vector.xy();
        // (centre, radius) of what a fixture keeps away from.
        let mut keep_out: Vec<(Vector2<f64>, f64)> =
            vec![(root_centre, root_radius), (feeder, FEEDER_RADIUS), (base, BASE_RADIUS)];
        if let Some(station) = &cell.turnover {
            keep_out.push((station.pose.translation.vector.xy(), root_radius));
        }
        // As far out as the user put the things the arm reaches.
        let reach = [root_centre, feeder]
            .into_iter()
            .chain(cell.turnover.iter().map(|s| s.pose.translation.vector.xy()))
            .map(|p| (p - base).norm())
            .fold(0.0, f64::max);
        let table =
            geometry.get(root).and_then(|g| g.obstacles.iter().find(|(name, _)| name == "table")).map(|(_, volume)| {
                let corners = [volume.aabb.min, volume.aabb.max].map(|c| cell_t_root * nalgebra::Point3::from(c));
                (
                    Vector2::new(corners[0].x.min(corners[1].x), corners[0].y.min(corners[1].y)),
                    Vector2::new(corners[0].x.max(corners[1].x), corners[0].y.max(corners[1].y)),
                )
            });
        let on_table = |p: &Vector2<f64>| {
            table.is_none_or(|(lo, hi)| {
                (lo.x + TABLE_MARGIN..=hi.x - TABLE_MARGIN).contains(&p.x)
                    && (lo.y + TABLE_MARGIN..=hi.y - TABLE_MARGIN).contains(&p.y)
            })
        };
        let z = cell.feeder.translation.vector.z;
        let approach = cell.grasps.iter().map(|&g| model.grasp(g).distance).fold(0.0, f64::max);
        let mut rng = super::rng::Rng::new(model.plan.motion.seed);
        let mut reachable = |p: &Vector2<f64>, radius: f64| {
            let Some(robot) = robot else { return true };
            let heights = [0.0, 2.0 * radius + approach];
            let yaws = [0.0, std::f64::consts::FRAC_PI_2];
            tools.iter().all(|&t| {
                let flange_t_tcp = model.tool(t).flange_t_tcp;
                heights.iter().all(|&h| {
                    yaws.iter().all(|&yaw| {
                        let down = UnitQuaternion::from_euler_angles(0.0, 0.0, yaw)
                            * UnitQuaternion::from_euler_angles(std::f64::consts::PI, 0.0, 0.0);
                        let tcp = Isometry3::from_parts(Translation3::new(p.x, p.y, z + h), down);
                        let target = cell.robot_base.inverse() * tcp * flange_t_tcp.inverse();
                        super::ik::solve_near(robot, &target, &cell.home, &[], IK_TRIES, &mut rng, &mut |_| true)
                            .is_some()
                    })
                })
            })
        };
        // The biggest subassemblies choose first.
        let mut by_size: Vec<(usize, f64)> = radii.into_iter().enumerate().collect();
        by_size.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
        let mut levels = vec![Pose::identity(); by_size.len()];
        for (level, radius) in by_size {
            let room = |p: &Vector2<f64>| {
                keep_out.iter().map(|(c, r)| (p - c).norm() - r - radius - tool).fold(f64::INFINITY, f64::min)
            };
            let mut candidates: Vec<(Vector2<f64>, f64)> = Vec::new();
            let mut out = NEAREST;
            while out <= reach + FARTHER + 1e-9 {
                let mut angle = -std::f64::consts::PI;
                while angle < std::f64::consts::PI {
                    let p = base + Vector2::new(angle.cos(), angle.sin()) * out;
                    if on_table(&p) {
                        candidates.push((p, room(&p)));
                    }
                    angle += ANGLE_STEP;
                }
                out += RADIUS_STEP;
            }
            // Most room first; of equal room, the first listed.
            candidates.sort_by(|a, b| b.1.total_cmp(&a.1));
            let best = candidates.iter().take(MAX_TRIED).find(|(p, _)| reachable(p, radius)).or(candidates.first());
            let at = best.map(|(p, _)| *p);
            // No candidate on the table: halfway between the feeder and the assembly.
            let at = at.unwrap_or((feeder + root_centre) / 2.0);
            keep_out.push((at, radius));
            levels[level] = Isometry3::translation(at.x, at.y, z);
        }
        Fixtures { cell_t_root, levels }
    }

    /// Where an assembly `depth` levels below the root is built (the root: where it is).
    pub fn at(&self, depth: usize) -> Pose {
        match depth {
            0 => self.cell_t_root,
            d => self.levels.get(d - 1).or(self.levels.last()).copied().unwrap_or(self.cell_t_root),
        }
    }
}

/// Per level of nesting below `root` (level 1 first), the largest radius of a
/// subassembly built there.
fn level_radii(model: &Model, geometry: &Geometry, root: AssemblyId) -> Vec<f64> {
    let mut radii = Vec::new();
    let mut level = vec![root];
    while !level.is_empty() && radii.len() < MAX_LEVELS {
        let next: Vec<AssemblyId> = level
            .iter()
            .flat_map(|&a| model.assembly(a).instances.iter())
            .filter_map(|i| match i.kind {
                InstanceKind::Subassembly(s) => Some(s),
                InstanceKind::Part(_) => None,
            })
            .collect();
        if next.is_empty() {
            break;
        }
        let radius = next.iter().filter_map(|&s| geometry.get(s)).map(radius_of).fold(0.0, f64::max);
        radii.push(radius);
        let mut unique = next;
        unique.sort_unstable_by_key(|a| a.0);
        unique.dedup();
        level = unique;
    }
    radii
}

/// How far an assembly reaches from its centre, whichever way up: half its box's diagonal.
fn radius_of(assembly: &crate::geometry::AssemblyGeometry) -> f64 {
    let b = assembly.bounds();
    (b.max - b.min).norm() / 2.0
}

/// How far the tool reaches out sideways from its TCP, at its widest opening.
fn tool_radius(tool: &crate::model::Tool) -> f64 {
    let widest = match tool.kind {
        crate::model::ToolKind::ParallelGripper { opening_max, .. } => opening_max,
        crate::model::ToolKind::Press { .. } => 0.0,
    };
    crate::geometry::tool_solids(tool, widest)
        .iter()
        .map(|(pose, shape)| {
            let b = shape.compute_aabb(pose);
            let corner = b.mins.coords.abs().sup(&b.maxs.coords.abs());
            corner.xy().norm()
        })
        .fold(0.0, f64::max)
}
