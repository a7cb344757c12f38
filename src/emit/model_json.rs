//! `asmc compile --emit model`: the checked, resolved model of the root assembly as JSON,
//! in SI units (metres, radians, seconds).

use nalgebra::{Isometry3, Vector3};
use serde::Serialize;

use crate::model::{self as m, Model};
use crate::source::SourceMap;

#[derive(Serialize)]
pub struct ModelDoc {
    pub format: &'static str,
    pub version: u32,
    pub source: String,
    pub assembly: String,
    pub cell: CellDoc,
    pub part_types: Vec<PartTypeDoc>,
    pub tools: Vec<ToolDoc>,
    pub grasps: Vec<GraspDoc>,
    pub assemblies: Vec<AssemblyDoc>,
    pub plan: PlanDoc,
}

#[derive(Clone, Serialize, serde::Deserialize)]
pub struct PoseDoc {
    pub position: [f64; 3],
    /// `[x, y, z, w]`, as ROS writes quaternions.
    pub quaternion: [f64; 4],
}

impl PoseDoc {
    pub fn new(pose: &Isometry3<f64>) -> PoseDoc {
        let t = pose.translation.vector;
        let q = pose.rotation.coords;
        PoseDoc { position: round3(&t), quaternion: [round(q.x), round(q.y), round(q.z), round(q.w)] }
    }

    /// The pose it writes down (the quaternion normalised), if its numbers are finite
    /// and the quaternion is not zero.
    pub fn pose(&self) -> Option<Isometry3<f64>> {
        let [x, y, z] = self.position;
        let [qx, qy, qz, qw] = self.quaternion;
        let q = nalgebra::Quaternion::new(qw, qx, qy, qz);
        if !(self.position.iter().chain(&self.quaternion).all(|v| v.is_finite()) && q.norm() > 1e-6) {
            return None;
        }
        Some(Isometry3::from_parts(nalgebra::Translation3::new(x, y, z), nalgebra::UnitQuaternion::from_quaternion(q)))
    }
}

/// Rounds away the last bits of float noise so output is stable and readable.
fn round(v: f64) -> f64 {
    let r = (v * 1e9).round() / 1e9;
    if r == 0.0 { 0.0 } else { r }
}

fn round3(v: &Vector3<f64>) -> [f64; 3] {
    [round(v.x), round(v.y), round(v.z)]
}

#[derive(Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum ShapeDoc {
    Box { size: [f64; 3] },
    Cylinder { radius: f64, height: f64 },
    Sphere { radius: f64 },
    Mesh { file: String, scale: f64 },
    Hull { points: Vec<[f64; 3]> },
}

#[derive(Serialize)]
pub struct SolidDoc {
    pub shape: ShapeDoc,
    pub pose: PoseDoc,
}

impl SolidDoc {
    fn new(solid: &m::Solid) -> SolidDoc {
        let shape = match &solid.shape {
            m::Shape::Cuboid { half_extents } => ShapeDoc::Box { size: round3(&(half_extents * 2.0)) },
            m::Shape::Cylinder { radius, half_height } => {
                ShapeDoc::Cylinder { radius: round(*radius), height: round(half_height * 2.0) }
            }
            m::Shape::Sphere { radius } => ShapeDoc::Sphere { radius: round(*radius) },
            m::Shape::Mesh { path, scale } => ShapeDoc::Mesh { file: path.display().to_string(), scale: *scale },
            m::Shape::Hull { points } => ShapeDoc::Hull { points: points.iter().map(|p| round3(&p.coords)).collect() },
        };
        SolidDoc { shape, pose: PoseDoc::new(&solid.pose) }
    }
}

#[derive(Serialize)]
pub struct PartTypeDoc {
    pub name: String,
    pub ldraw: Option<String>,
    pub body: Vec<SolidDoc>,
    pub studs: usize,
    /// Extent of the body's bounding box.
    pub size: [f64; 3],
    /// The body's bounding box in the part frame.
    pub bounds: BoundsDoc,
    pub frames: Vec<FrameDoc>,
}

#[derive(Serialize)]
pub struct BoundsDoc {
    pub min: [f64; 3],
    pub max: [f64; 3],
}

#[derive(Serialize)]
pub struct FrameDoc {
    pub name: String,
    pub pose: PoseDoc,
}

#[derive(Serialize)]
pub struct ToolDoc {
    pub name: String,
    pub kind: &'static str,
    pub opening: Option<[f64; 2]>,
    pub length: f64,
    pub flange_t_tcp: PoseDoc,
    pub solids: Vec<SolidDoc>,
}

#[derive(Serialize)]
pub struct GraspDoc {
    pub name: String,
    pub kind: &'static str,
    pub tool: String,
    pub contact: ContactDoc,
    pub approach: [f64; 3],
    pub distance: f64,
    pub clearance: f64,
    pub cost: f64,
    pub fallback: bool,
    /// The part types it applies to; `null`: all.
    pub parts: Option<Vec<String>>,
}

#[derive(Serialize)]
#[serde(tag = "kind", content = "value", rename_all = "snake_case")]
pub enum ContactDoc {
    Fraction(f64),
    Height(f64),
}

#[derive(Serialize)]
pub struct CellDoc {
    pub name: String,
    pub robot: RobotDoc,
    pub robot_base: PoseDoc,
    pub home: Vec<f64>,
    pub grasps: Vec<String>,
    pub obstacles: Vec<ObstacleDoc>,
    pub feeder: PoseDoc,
    pub assembly_pose: PoseDoc,
}

#[derive(Serialize)]
pub struct RobotDoc {
    pub name: String,
    pub urdf: String,
    pub flange: String,
    pub joints: Vec<String>,
}

#[derive(Serialize)]
pub struct ObstacleDoc {
    pub name: String,
    pub solid: SolidDoc,
}

#[derive(Serialize)]
pub struct AssemblyDoc {
    pub name: String,
    pub instances: Vec<InstanceDoc>,
    pub steps: Vec<StepDoc>,
    pub before: Vec<[String; 2]>,
}

#[derive(Serialize)]
pub struct InstanceDoc {
    pub name: String,
    pub kind: &'static str,
    #[serde(rename = "type")]
    pub type_name: String,
    pub pose: PoseDoc,
    pub step: usize,
    /// The file and 1-based line that declare the instance.
    pub file: String,
    pub line: usize,
}

#[derive(Serialize)]
pub struct StepDoc {
    pub name: Option<String>,
    pub parts: Vec<String>,
}

#[derive(Serialize)]
pub struct PlanDoc {
    pub sequencer: String,
    /// The exact sequencer's budget: seconds and search nodes (`null` for greedy).
    pub budget: Option<BudgetDoc>,
    pub objective: Vec<&'static str>,
    pub relax_steps: bool,
    pub motion: MotionDoc,
}

#[derive(Serialize)]
pub struct BudgetDoc {
    pub time: f64,
    pub nodes: u64,
}

#[derive(Serialize)]
pub struct MotionDoc {
    pub planner: &'static str,
    /// `null`: chosen from the robot's joint ranges.
    pub range: Option<f64>,
    /// `null`: chosen from the robot's joint ranges.
    pub resolution: Option<f64>,
    /// RRT-Connect iterations per free-space move.
    pub iterations: u64,
    pub timeout: f64,
    pub seed: u64,
    /// Seconds the whole motion stage may take.
    pub total: f64,
}

/// The model document for the root assembly, or `None` if there is none. Only the part
/// types, tools and grasps the root reaches are included.
pub fn model_doc(model: &Model, sources: &SourceMap, source: &str) -> Option<ModelDoc> {
    let root = model.root?;
    let (cell_id, cell_t_assembly) = model.assembly(root).placement?;
    let cell = model.cell(cell_id);
    let robot = model.robot(cell.robot);

    let mut assemblies = vec![root];
    let mut i = 0;
    while i < assemblies.len() {
        for instance in &model.assembly(assemblies[i]).instances {
            if let m::InstanceKind::Subassembly(s) = instance.kind
                && !assemblies.contains(&s)
            {
                assemblies.push(s);
            }
        }
        i += 1;
    }
    let mut part_types: Vec<m::PartTypeId> = assemblies
        .iter()
        .flat_map(|a| model.assembly(*a).instances.iter())
        .filter_map(|inst| if let m::InstanceKind::Part(t) = inst.kind { Some(t) } else { None })
        .collect();
    part_types.sort();
    part_types.dedup();
    let mut tools: Vec<m::ToolId> = cell.grasps.iter().map(|g| model.grasp(*g).tool).collect();
    tools.sort();
    tools.dedup();

    let type_name = |kind: &m::InstanceKind| match kind {
        m::InstanceKind::Part(t) => model.part_type(*t).name.clone(),
        m::InstanceKind::Subassembly(a) => model.assembly(*a).name.clone(),
    };
    let mut obstacles: Vec<ObstacleDoc> = Vec::new();
    for o in cell.table.iter().chain(cell.fixtures.iter()) {
        obstacles.push(ObstacleDoc { name: o.name.clone(), solid: SolidDoc::new(&o.solid) });
    }
    Some(ModelDoc {
        format: "asmc-model",
        version: 1,
        source: source.to_string(),
        assembly: model.assembly(root).name.clone(),
        cell: CellDoc {
            name: cell.name.clone(),
            robot: RobotDoc {
                name: robot.name.clone(),
                urdf: robot.urdf.display().to_string(),
                flange: robot.flange.clone(),
                joints: robot.joints.clone(),
            },
            robot_base: PoseDoc::new(&cell.robot_base),
            home: cell.home.iter().map(|v| round(*v)).collect(),
            grasps: cell.grasps.iter().map(|g| model.grasp(*g).name.clone()).collect(),
            obstacles,
            feeder: PoseDoc::new(&cell.feeder),
            assembly_pose: PoseDoc::new(&cell_t_assembly),
        },
        part_types: part_types
            .iter()
            .map(|t| {
                let p = model.part_type(*t);
                PartTypeDoc {
                    name: p.name.clone(),
                    ldraw: p.ldraw.clone(),
                    body: p.body.iter().map(SolidDoc::new).collect(),
                    studs: p.studs.len(),
                    size: round3(&p.bounds.extent()),
                    bounds: BoundsDoc { min: round3(&p.bounds.min), max: round3(&p.bounds.max) },
                    frames: p
                        .frames
                        .iter()
                        .map(|(n, pose)| FrameDoc { name: n.clone(), pose: PoseDoc::new(pose) })
                        .collect(),
                }
            })
            .collect(),
        tools: tools
            .iter()
            .map(|t| {
                let tool = model.tool(*t);
                let (kind, opening, length) = match tool.kind {
                    m::ToolKind::ParallelGripper { opening_min, opening_max, length, .. } => {
                        ("parallel_gripper", Some([round(opening_min), round(opening_max)]), length)
                    }
                    m::ToolKind::Press { length, .. } => ("press", None, length),
                };
                ToolDoc {
                    name: tool.name.clone(),
                    kind,
                    opening,
                    length: round(length),
                    flange_t_tcp: PoseDoc::new(&tool.flange_t_tcp),
                    solids: tool.solids.iter().map(SolidDoc::new).collect(),
                }
            })
            .collect(),
        grasps: cell
            .grasps
            .iter()
            .map(|g| {
                let grasp = model.grasp(*g);
                GraspDoc {
                    name: grasp.name.clone(),
                    kind: match grasp.kind {
                        m::GraspKind::Pinch { axis: m::Axis::X } => "pinch_x",
                        m::GraspKind::Pinch { axis: m::Axis::Y } => "pinch_y",
                        m::GraspKind::Top => "top",
                    },
                    tool: model.tool(grasp.tool).name.clone(),
                    contact: match grasp.contact {
                        m::ContactHeight::Fraction(f) => ContactDoc::Fraction(round(f)),
                        m::ContactHeight::Absolute(h) => ContactDoc::Height(round(h)),
                    },
                    approach: round3(&grasp.approach),
                    distance: round(grasp.distance),
                    clearance: round(grasp.clearance),
                    cost: grasp.cost,
                    fallback: grasp.fallback,
                    parts: grasp
                        .parts
                        .as_ref()
                        .map(|ids| ids.iter().map(|id| model.part_type(*id).name.clone()).collect()),
                }
            })
            .collect(),
        assemblies: assemblies
            .iter()
            .map(|a| {
                let asm = model.assembly(*a);
                AssemblyDoc {
                    name: asm.name.clone(),
                    instances: asm
                        .instances
                        .iter()
                        .map(|inst| InstanceDoc {
                            name: inst.name.clone(),
                            kind: match inst.kind {
                                m::InstanceKind::Part(_) => "part",
                                m::InstanceKind::Subassembly(_) => "subassembly",
                            },
                            type_name: type_name(&inst.kind),
                            pose: PoseDoc::new(&inst.pose),
                            step: inst.step,
                            file: sources.get(inst.span.file).path.display().to_string(),
                            line: sources.line_number(inst.span),
                        })
                        .collect(),
                    steps: asm
                        .steps
                        .iter()
                        .map(|s| StepDoc {
                            name: s.name.clone(),
                            parts: s.members.iter().map(|&i| asm.instances[i].name.clone()).collect(),
                        })
                        .collect(),
                    before: asm
                        .before
                        .iter()
                        .map(|b| [asm.instances[b.first].name.clone(), asm.instances[b.then].name.clone()])
                        .collect(),
                }
            })
            .collect(),
        plan: PlanDoc {
            sequencer: match &model.plan.sequencer {
                m::Sequencer::Greedy => "greedy".to_string(),
                m::Sequencer::Exact { .. } => "exact".to_string(),
            },
            budget: match model.plan.sequencer {
                m::Sequencer::Greedy => None,
                m::Sequencer::Exact { time_budget, node_budget } => {
                    Some(BudgetDoc { time: time_budget, nodes: node_budget })
                }
            },
            objective: model
                .plan
                .objective
                .iter()
                .map(|o| match o {
                    m::Objective::Turnovers => "turnovers",
                    m::Objective::Fallbacks => "fallbacks",
                    m::Objective::Cost => "cost",
                    m::Objective::Travel => "travel",
                })
                .collect(),
            relax_steps: model.plan.relax_steps,
            motion: MotionDoc {
                planner: "rrt_connect",
                range: model.plan.motion.range,
                resolution: model.plan.motion.resolution,
                iterations: model.plan.motion.iterations,
                timeout: model.plan.motion.timeout,
                seed: model.plan.motion.seed,
                total: model.plan.motion.total,
            },
        },
    })
}
