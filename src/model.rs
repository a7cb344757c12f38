//! The checked, resolved model: what `check` produces and every later stage reads.
//!
//! Everything here is SI (metres, radians, seconds). Poses are `nalgebra::Isometry3`,
//! named `parent_T_child`: `world_T_part` maps part coordinates to world coordinates.
//! Items keep the span of their declaration so later stages can point at it.

#![deny(missing_docs)]

use nalgebra::Vector3;
use std::path::PathBuf;

use crate::source::Span;

pub use crate::pose::{MAX_LENGTH, Pose, spans_volume};

/// The name `allow_collision` and `check_collision` give the tool (with the part it
/// holds), where the robot's URDF has no link of that name.
pub const TOOL_PSEUDO_LINK: &str = "tool";

/// Index of a part type in [`Model::part_types`].
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct PartTypeId(pub u32);
/// Index of a tool in [`Model::tools`].
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ToolId(pub u32);
/// Index of a grasp in [`Model::grasps`].
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct GraspId(pub u32);
/// Index of a robot in [`Model::robots`].
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct RobotId(pub u32);
/// Index of a cell in [`Model::cells`].
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct CellId(pub u32);
/// Index of an assembly in [`Model::assemblies`].
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct AssemblyId(pub u32);

/// Every item the program declares that checked cleanly, in SI units, in tables indexed
/// by the id types.
#[derive(Clone, Debug, Default)]
pub struct Model {
    /// Every part type (templates are not types), indexed by [`PartTypeId`].
    pub part_types: Vec<PartType>,
    /// Every tool, indexed by [`ToolId`].
    pub tools: Vec<Tool>,
    /// Every grasp, indexed by [`GraspId`].
    pub grasps: Vec<Grasp>,
    /// Every robot, indexed by [`RobotId`].
    pub robots: Vec<Robot>,
    /// Every cell, indexed by [`CellId`].
    pub cells: Vec<Cell>,
    /// Every assembly and subassembly, indexed by [`AssemblyId`].
    pub assemblies: Vec<Assembly>,
    /// The assembly `compile` builds: the one placed `in` a cell.
    pub root: Option<AssemblyId>,
    /// The `plan` block's settings, or the defaults.
    pub plan: PlanSettings,
    /// The subassemblies asmc formed of parts that hang in a step no order builds
    /// (`hanging group`), in the order they were formed: [`Model::form_subassembly`].
    pub formed: Vec<Formed>,
}

/// A subassembly asmc formed of some instances of one step of `parent`, which it replaces
/// there: the parts are joined in the hand (on the fixture) first, then placed as one unit.
#[derive(Clone, Debug, PartialEq)]
pub struct Formed {
    /// The assembly the instances were taken from.
    pub parent: AssemblyId,
    /// The new assembly, whose instances they are now.
    pub subassembly: AssemblyId,
    /// `parent_T_subassembly`: where the new assembly's frame lies in the parent's.
    pub pose: Pose,
}

impl Model {
    /// The part type `id` names.
    pub fn part_type(&self, id: PartTypeId) -> &PartType {
        &self.part_types[id.0 as usize]
    }
    /// The tool `id` names.
    pub fn tool(&self, id: ToolId) -> &Tool {
        &self.tools[id.0 as usize]
    }
    /// The grasp `id` names.
    pub fn grasp(&self, id: GraspId) -> &Grasp {
        &self.grasps[id.0 as usize]
    }
    /// The robot `id` names.
    pub fn robot(&self, id: RobotId) -> &Robot {
        &self.robots[id.0 as usize]
    }
    /// The cell `id` names.
    pub fn cell(&self, id: CellId) -> &Cell {
        &self.cells[id.0 as usize]
    }
    /// The assembly `id` names.
    pub fn assembly(&self, id: AssemblyId) -> &Assembly {
        &self.assemblies[id.0 as usize]
    }
    /// Moves the instances `members` of `parent` (all of one step; sorted, no repeats) into
    /// a new assembly `name` of one step, placed in their step as one instance of that name
    /// where the first of them was, at `parent_t_group`: each part keeps its place. The
    /// new instance's span is the parent's, as no line of the file places it.
    /// `before` constraints among them move with them; one between a member and another
    /// instance binds the new instance instead. Recorded in [`Model::formed`].
    pub fn form_subassembly(
        &mut self,
        parent: AssemblyId,
        members: &[usize],
        name: String,
        parent_t_group: Pose,
    ) -> AssemblyId {
        let id = AssemblyId(self.assemblies.len() as u32);
        let old = &self.assemblies[parent.0 as usize];
        let step = old.instances[members[0]].step;
        let grouped = |i: usize| members.binary_search(&i).is_ok();
        // Where each old instance goes: `Ok` in the parent, `Err` in the new assembly.
        let mut kept = Vec::new();
        let mut moved = Vec::new();
        let mut place = Vec::with_capacity(old.instances.len());
        // The members are sorted: none lies before the first.
        let group_at = members[0];
        for (i, instance) in old.instances.iter().enumerate() {
            if i == members[0] {
                // No line of the file places it: it points at the assembly it was formed in.
                kept.push(Instance {
                    name: name.clone(),
                    kind: InstanceKind::Subassembly(id),
                    pose: parent_t_group,
                    step,
                    span: old.span,
                });
            }
            if grouped(i) {
                place.push(Err(moved.len()));
                moved.push(Instance { step: 0, pose: parent_t_group.inverse() * instance.pose, ..instance.clone() });
            } else {
                place.push(Ok(kept.len()));
                kept.push(instance.clone());
            }
        }
        let in_parent = |i: usize| match place[i] {
            Ok(k) => k,
            Err(_) => group_at,
        };
        let steps = old
            .steps
            .iter()
            .enumerate()
            .map(|(k, s)| {
                let mut members: Vec<usize> =
                    s.members.iter().filter(|&&i| !grouped(i)).map(|&i| in_parent(i)).collect();
                if k == step {
                    members.push(group_at);
                    members.sort_unstable();
                }
                Step { members, ..s.clone() }
            })
            .collect();
        let mut before = Vec::new();
        let mut inner = Vec::new();
        for b in &old.before {
            match (place[b.first], place[b.then]) {
                (Err(first), Err(then)) => inner.push(Before { first, then, span: b.span }),
                _ if in_parent(b.first) == in_parent(b.then) => {}
                _ => before.push(Before { first: in_parent(b.first), then: in_parent(b.then), span: b.span }),
            }
        }
        let new = Assembly {
            name,
            placement: None,
            steps: vec![Step { name: None, members: (0..moved.len()).collect(), span: old.steps[step].span }],
            instances: moved,
            before: inner,
            interlocking: old.interlocking,
            settle_floating: false,
            group_hanging: old.group_hanging,
            span: old.span,
        };
        let parent_assembly = &mut self.assemblies[parent.0 as usize];
        parent_assembly.instances = kept;
        parent_assembly.steps = steps;
        parent_assembly.before = before;
        self.assemblies.push(new);
        self.formed.push(Formed { parent, subassembly: id, pose: parent_t_group });
        id
    }

    /// The cell the root assembly is built in, if it names one.
    pub fn root_cell(&self) -> Option<&Cell> {
        let (cell, _) = self.root.and_then(|r| self.assembly(r).placement)?;
        Some(self.cell(cell))
    }
}

/// A primitive solid in some local frame.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// A box centred on its frame's origin.
    Cuboid {
        /// Half its size along x, y and z, metres.
        half_extents: Vector3<f64>,
    },
    /// A ball centred on its frame's origin (a MoveIt scene's sphere).
    Sphere {
        /// Metres.
        radius: f64,
    },
    /// A cylinder along its frame's z axis, centred on the origin.
    Cylinder {
        /// Metres.
        radius: f64,
        /// Half its length along z, metres.
        half_height: f64,
    },
    /// A triangle mesh file, in metres.
    Mesh {
        /// The STL file, resolved against the file that names it.
        path: PathBuf,
        /// Factor on the file's coordinates (`scale:`, 1 by default).
        scale: f64,
    },
    /// The convex hull of points (at least four, not all in one plane).
    Hull {
        /// The points in the shape's frame, metres.
        points: Vec<nalgebra::Point3<f64>>,
    },
}

/// A shape placed in the frame of what it belongs to (a part, a tool, a cell).
#[derive(Clone, Debug, PartialEq)]
pub struct Solid {
    /// The shape, in the solid's own frame.
    pub shape: Shape,
    /// `part_T_solid` (or `tool_T_solid`, `cell_T_solid`, by owner).
    pub pose: Pose,
}

/// An axis-aligned box in some frame.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Aabb {
    /// The corner with the smallest coordinates, metres.
    pub min: Vector3<f64>,
    /// The corner with the largest coordinates, metres.
    pub max: Vector3<f64>,
}

impl Aabb {
    /// The size along each axis, metres.
    pub fn extent(&self) -> Vector3<f64> {
        self.max - self.min
    }
}

/// A kind of part an assembly can place (`part`): its collision body, studs and named
/// frames, all in the part frame.
#[derive(Clone, Debug)]
pub struct PartType {
    /// Qualified name, e.g. `std::lego::brick_2x4`.
    pub name: String,
    /// The LDraw part number it stands for (`ldraw "3001"`), if it declares one.
    pub ldraw: Option<String>,
    /// The collision body: the union of these solids. The part frame has its origin at
    /// the centre of the part's base, +z up.
    pub body: Vec<Solid>,
    /// Connection features on top (LEGO studs) that sit inside the part above; they are
    /// not collision geometry between stacked parts.
    pub studs: Vec<Solid>,
    /// Where the part joins others (`connector`): what holds it once placed, and along
    /// which axis it goes in.
    pub connectors: Vec<Connector>,
    /// Named frames (`frame name at ...`), each with its `part_T_frame`.
    pub frames: Vec<(String, Pose)>,
    /// Bounds of `body` in the part frame.
    pub bounds: Aabb,
    /// The part's name in its declaration.
    pub span: Span,
}

/// A place where a part joins another: a stud into a socket, a pin or an axle into a hole.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Connector {
    /// What it is, and so what it fits.
    pub kind: ConnectorKind,
    /// `part_T_connector`: the origin on the mating plane (a stud's base, a hole's
    /// opening), +z the way the part moves to join: towards a male's tip, out of a female's
    /// opening. Two connectors mate where their origins meet and their +z are opposite.
    pub pose: Pose,
    /// Where the connector came from.
    pub source: ConnectorSource,
}

/// Where a part's connector came from: written in the part (`connector stud`), read from
/// LDCad's Shadow Library (`connector stud, shadow`), or inferred from the LDraw
/// primitives the part uses (`connector stud, inferred`).
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum ConnectorSource {
    /// Written in the part.
    #[default]
    Declared,
    /// An `!LDCAD SNAP_*` line of the Shadow Library.
    Shadow,
    /// Guessed from the LDraw primitives the part uses.
    Inferred,
}

impl ConnectorSource {
    /// Its name in the language and in the plan's stats.
    pub fn name(self) -> &'static str {
        match self {
            ConnectorSource::Declared => "declared",
            ConnectorSource::Shadow => "shadow",
            ConnectorSource::Inferred => "inferred",
        }
    }
}

/// The kinds of connector (`connector stud`, ...), each male or female.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum ConnectorKind {
    /// A LEGO stud (male).
    Stud,
    /// The underside of a brick, plate or tile that takes a stud (female).
    Socket,
    /// One end of a technic pin (male).
    Pin,
    /// A technic pin hole (female); a stud or an axle fits it too.
    PinHole,
    /// One end of a technic axle (male).
    Axle,
    /// A cross-shaped axle hole (female).
    AxleHole,
}

impl ConnectorKind {
    /// Every kind, with its name in the language.
    pub const ALL: [(ConnectorKind, &'static str); 6] = [
        (ConnectorKind::Stud, "stud"),
        (ConnectorKind::Socket, "socket"),
        (ConnectorKind::Pin, "pin"),
        (ConnectorKind::PinHole, "pin_hole"),
        (ConnectorKind::Axle, "axle"),
        (ConnectorKind::AxleHole, "axle_hole"),
    ];

    /// Its name in the language.
    pub fn name(self) -> &'static str {
        ConnectorKind::ALL.iter().find(|(k, _)| *k == self).map_or("connector", |(_, n)| n)
    }

    /// Whether it is the male side of a joint.
    pub fn is_male(self) -> bool {
        matches!(self, ConnectorKind::Stud | ConnectorKind::Pin | ConnectorKind::Axle)
    }

    /// Whether a male connector of this kind goes into a female one of `female`.
    pub fn fits(self, female: ConnectorKind) -> bool {
        matches!(
            (self, female),
            (ConnectorKind::Stud, ConnectorKind::Socket | ConnectorKind::PinHole)
                | (ConnectorKind::Pin, ConnectorKind::PinHole)
                | (ConnectorKind::Axle, ConnectorKind::AxleHole | ConnectorKind::PinHole)
        )
    }
}

/// A tool on the robot's flange (`tool`): a parallel gripper or a press.
#[derive(Clone, Debug)]
pub struct Tool {
    /// Qualified name, e.g. `std::tools::pg70`.
    pub name: String,
    /// What kind of tool it is, with the sizes grasps are checked against.
    pub kind: ToolKind,
    /// What the tool is made of: declared boxes and cylinders, or a URDF's links.
    pub body: ToolBody,
    /// The tool's volume in the TCP frame (+z is the approach direction, out of the tool),
    /// fully open.
    pub solids: Vec<Solid>,
    /// `flange_T_tcp`.
    pub flange_t_tcp: Pose,
    /// The tool's name in its declaration.
    pub span: Span,
}

/// What a tool does, with the sizes that decide which parts it can hold.
#[derive(Clone, Debug, PartialEq)]
pub enum ToolKind {
    /// Two fingers that close on the part between them; holds `pinch` and `top` grasps.
    ParallelGripper {
        /// The narrowest the fingers stand apart, metres; a `top` grasp holds them so.
        opening_min: f64,
        /// The widest the fingers open, metres.
        opening_max: f64,
        /// From the mount face to the finger tips.
        length: f64,
    },
    /// A tip that pushes on the part's top; holds `top` grasps only.
    Press {
        /// From the mount face to the end of the tip.
        length: f64,
    },
}

impl ToolKind {
    /// From the mount face to the TCP (the finger tips or the end of the tip), metres.
    pub fn length(&self) -> f64 {
        match self {
            ToolKind::ParallelGripper { length, .. } | ToolKind::Press { length } => *length,
        }
    }

    /// How far the fingers open (0 for a press).
    pub fn opening_max(&self) -> f64 {
        match self {
            ToolKind::ParallelGripper { opening_max, .. } => *opening_max,
            ToolKind::Press { .. } => 0.0,
        }
    }
}

/// The tool's shape as declared, from which its collision volume at each opening is made.
#[derive(Clone, Debug)]
pub enum ToolBody {
    /// A palm box and two finger blades, all boxes; the fingers move with the opening.
    Gripper {
        /// Palm box size (x along the closing axis, y across it, z along the approach).
        palm: Vector3<f64>,
        /// One finger blade: thickness (x), width (y), length (z).
        finger: Vector3<f64>,
        /// How far the finger tips reach below the palm.
        depth: f64,
    },
    /// A body cylinder behind a tip cylinder, both along the approach; the tip ends at
    /// the TCP.
    Press {
        /// Metres.
        body_radius: f64,
        /// Length of the body along z, metres.
        body_height: f64,
        /// Metres.
        tip_radius: f64,
        /// Length of the tip along z, from the TCP back, metres.
        tip_height: f64,
    },
    /// The links of the tool's URDF, posed at each opening.
    Urdf(std::sync::Arc<ToolUrdf>),
}

/// A tool described by a URDF file (`urdf "..."` in the tool): its links' collision
/// shapes, posed by forward kinematics at each opening.
pub struct ToolUrdf {
    /// The URDF file, resolved against the file that names it.
    pub path: PathBuf,
    /// The URDF's links, with their collision shapes (meshes loaded), and joints.
    pub robot: crate::robot::Robot,
    /// `tcp_T_root`: where the URDF's root link lies in the TCP frame.
    pub tcp_t_root: Pose,
    /// The joint that moves the fingers; `None` for a press.
    pub jaw: Option<Jaw>,
    /// `root "LINK"`: the link of the URDF the tool starts at, where it is not the root.
    pub root: Option<String>,
}

impl std::fmt::Debug for ToolUrdf {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ToolUrdf").field("path", &self.path).field("jaw", &self.jaw).finish_non_exhaustive()
    }
}

/// A gripper's jaw joint and how its value maps to the opening.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Jaw {
    /// The configuration variable of the tool's URDF.
    pub variable: usize,
    /// `closes`: the value is how far each finger has moved in from fully open
    /// (opening = max − 2q); otherwise how far each finger is from the centre (opening = 2q).
    pub closes: bool,
}

impl ToolUrdf {
    /// The links' collision shapes with the fingers `opening` apart: `tcp_T_shape` each.
    pub fn posed_shapes(&self, opening: f64, opening_max: f64) -> Vec<(Pose, parry3d_f64::shape::SharedShape)> {
        let poses = self.robot.link_poses(&self.configuration(opening, opening_max));
        self.robot
            .links
            .iter()
            .zip(&poses)
            .flat_map(|(link, at)| {
                link.shapes.iter().map(move |(pose, shape)| (self.tcp_t_root * at * pose, shape.clone()))
            })
            .collect()
    }

    /// The URDF's configuration that opens the fingers `opening` apart.
    pub fn configuration(&self, opening: f64, opening_max: f64) -> Vec<f64> {
        let mut q = vec![0.0; self.robot.variables.len()];
        if let Some(jaw) = self.jaw {
            let v = &self.robot.variables[jaw.variable];
            let value = if jaw.closes { (opening_max - opening) / 2.0 } else { opening / 2.0 };
            q[jaw.variable] = value.clamp(v.lower, v.upper);
        }
        q
    }
}

/// The part-frame axis a pinch closes along (`pinch(x)`, `pinch(y)`).
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Axis {
    /// The part's x axis.
    X,
    /// The part's y axis.
    Y,
}

/// How a grasp holds a part.
#[derive(Clone, Debug, PartialEq)]
pub enum GraspKind {
    /// Two fingers close on the part's faces normal to `axis`.
    Pinch {
        /// The axis the fingers close along.
        axis: Axis,
    },
    /// One contact on the part's top face, pressing down.
    Top,
}

/// How high on the part a grasp holds it (`contact`; half its height by default).
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum ContactHeight {
    /// Fraction of the part's height above its base.
    Fraction(f64),
    /// Metres above the part's base.
    Absolute(f64),
}

/// A way to hold parts with a tool (`grasp`), and how it moves them into place.
#[derive(Clone, Debug)]
pub struct Grasp {
    /// Qualified name, e.g. `std::grasps::pinch_x`.
    pub name: String,
    /// Pinch or top.
    pub kind: GraspKind,
    /// The tool that holds the part.
    pub tool: ToolId,
    /// How high on the part the tool holds it.
    pub contact: ContactHeight,
    /// Unit vector, in the part frame, of the direction the part moves while placed.
    pub approach: Vector3<f64>,
    /// Length of the approach sweep.
    pub distance: f64,
    /// Extra opening beyond the part's width, on each side.
    pub clearance: f64,
    /// What using the grasp costs, for the `cost` objective: a non-negative number, 1 by
    /// default.
    pub cost: f64,
    /// A fallback grasp is used only when no other works; the sequencer minimises them.
    pub fallback: bool,
    /// Part types the grasp applies to; `None` means all.
    pub parts: Option<Vec<PartTypeId>>,
    /// The grasp's name in its declaration.
    pub span: Span,
}

/// A robot arm (`robot`): its URDF and what the declaration says about it. Its collision
/// shapes are loaded only for motion planning.
#[derive(Clone, Debug)]
pub struct Robot {
    /// Qualified name, e.g. `std::robots::kr5_sixx`.
    pub name: String,
    /// The URDF file, resolved against the file that names it.
    pub urdf: PathBuf,
    /// Its contents, parsed once by `check` and used again to load the robot for motion.
    pub description: std::sync::Arc<urdf_rs::Robot>,
    /// The link the tool is mounted on.
    pub flange: String,
    /// Names of the movable joints, in URDF order.
    pub joints: Vec<String>,
    /// The home configuration, one value per entry of `joints`: radians, or metres for a
    /// prismatic joint; within the joint limits.
    pub home: Vec<f64>,
    /// Link pairs the file says never to check (`true`: `allow_collision`) or always to
    /// check (`false`: `check_collision`), overriding the computed matrix.
    pub collisions: Vec<(String, String, bool)>,
    /// `hand "LINK"`: the URDF's own gripper, left out of the arm, and where it sits.
    pub hand: Option<Hand>,
    /// The robot's name in its declaration.
    pub span: Span,
}

/// A robot's own gripper: the link it starts at, fixed below the flange.
#[derive(Clone, Debug)]
pub struct Hand {
    /// The link the gripper starts at.
    pub link: String,
    /// Where the URDF puts it on the flange, through fixed joints.
    pub flange_t_hand: Pose,
}

/// A fixed body of a cell that neither the arm nor the parts may hit: the table or a
/// fixture.
#[derive(Clone, Debug)]
pub struct Obstacle {
    /// `table`, the fixture's name, or `fixture1`, `fixture2`, … when it has none.
    pub name: String,
    /// Its shape, posed `cell_T_solid`.
    pub solid: Solid,
    /// The `table` or `fixture` statement.
    pub span: Span,
}

/// A work cell (`cell`): a robot at a pose, the grasps it may use, the table, fixtures and
/// feeder, all in the cell frame.
#[derive(Clone, Debug)]
pub struct Cell {
    /// Qualified name.
    pub name: String,
    /// The robot arm that builds in the cell.
    pub robot: RobotId,
    /// `cell_T_base`.
    pub robot_base: Pose,
    /// The arm's home configuration, where its motion starts: the cell's `home`, else the
    /// robot's. Radians, or metres for a prismatic joint.
    pub home: Vec<f64>,
    /// The grasps the sequencer may use in this cell, in the order listed.
    pub grasps: Vec<GraspId>,
    /// Where the cell lists its grasps.
    pub grasps_span: Span,
    /// The table the build stands on (`table`), if declared.
    pub table: Option<Obstacle>,
    /// Other fixed bodies (`fixture`).
    pub fixtures: Vec<Obstacle>,
    /// `cell_T_feeder`: where parts are picked up.
    pub feeder: Pose,
    /// Where the arm sets an assembly down to have it turned over (`turnover`); without
    /// one, each assembly is built in one orientation.
    pub turnover: Option<Turnover>,
    /// The cell's name in its declaration.
    pub span: Span,
}

/// A station that turns an assembly over (`turnover at (x, y, z)`): the arm sets the
/// assembly on it and picks it up again in its new orientation.
#[derive(Clone, Debug)]
pub struct Turnover {
    /// `cell_T_station`: where the assembly's fixture sits on it.
    pub pose: Pose,
    /// The `turnover` statement.
    pub span: Span,
}

/// What an instance places.
#[derive(Clone, Debug, PartialEq)]
pub enum InstanceKind {
    /// One part of this type.
    Part(PartTypeId),
    /// A whole subassembly, placed as one rigid body.
    Subassembly(AssemblyId),
}

/// One placement in an assembly (`name: type at ...`): a part or a subassembly.
#[derive(Clone, Debug)]
pub struct Instance {
    /// Its name, unique within the assembly.
    pub name: String,
    /// A part or a subassembly.
    pub kind: InstanceKind,
    /// `assembly_T_instance`.
    pub pose: Pose,
    /// Index into the assembly's `steps`.
    pub step: usize,
    /// The instance's declaration (for an LDraw model, its line in the LDraw file).
    pub span: Span,
}

/// A group of placements (`step { ... }`) built after the steps before it.
#[derive(Clone, Debug)]
pub struct Step {
    /// The name in quotes after `step`, if given.
    pub name: Option<String>,
    /// Indices into the assembly's `instances`.
    pub members: Vec<usize>,
    /// The `step` statement and its block.
    pub span: Span,
}

/// An ordering constraint `a before b`: `first` is placed before `then`.
#[derive(Clone, Debug)]
pub struct Before {
    /// Index into the assembly's `instances` of the one placed first.
    pub first: usize,
    /// Index into the assembly's `instances` of the one placed after it.
    pub then: usize,
    /// The constraint's statement.
    pub span: Span,
}

/// What is built (`assembly`): placements in steps, in the assembly frame, whose z = 0 is
/// the build surface.
#[derive(Clone, Debug)]
pub struct Assembly {
    /// Qualified name.
    pub name: String,
    /// The cell and `cell_T_assembly`, for the assembly compiled as a whole.
    pub placement: Option<(CellId, Pose)>,
    /// Every part and subassembly it places.
    pub instances: Vec<Instance>,
    /// The steps, in build order.
    pub steps: Vec<Step>,
    /// The `before` constraints among its instances.
    pub before: Vec<Before>,
    /// `contact interlocking`: parts whose bodies overlap are joined by the model itself
    /// (clips, hinges, studs in tubes), as in real LEGO models read from LDraw.
    pub interlocking: bool,
    /// `floating settle`: a group of parts that touches nothing else and is held by
    /// nothing is set down on the build surface, straight below, where nothing is in the
    /// way (a display scene's separate objects, a figure in mid-air), with a warning;
    /// `floating error`, the default, makes it E0702.
    pub settle_floating: bool,
    /// `hanging group`: where no order builds a step, the parts of it that hang from
    /// others of the step (held only by parts above them or beside them) are joined to
    /// those first, as a subassembly placed as one unit, if that builds the step;
    /// `hanging error`, the default, reports the step.
    pub group_hanging: bool,
    /// The assembly's name in its declaration.
    pub span: Span,
}

/// How the build order is searched for (`sequencer` in the plan).
#[derive(Clone, Debug, PartialEq)]
pub enum Sequencer {
    /// The parts in file order without search (`sequencer greedy`): the reference, which
    /// may get stuck where an order exists.
    Greedy,
    /// A search for the best order within a budget (`sequencer exact(budget: T,
    /// nodes: N)`, the default); where the budget runs out, the best order found is used.
    Exact {
        /// `budget`, seconds: counted as `sequence::NODES_PER_SECOND` search nodes per
        /// second, never read off a clock, so the plan does not depend on the machine.
        time_budget: f64,
        /// `nodes`: the most search nodes; the smaller of this and the time budget applies.
        node_budget: u64,
    },
}

/// One criterion of the plan's `objective`, which ranks them most important first.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Objective {
    /// Fewer turnovers of an assembly at the cell's station.
    Turnovers,
    /// Fewer parts placed with a fallback grasp.
    Fallbacks,
    /// A lower total grasp cost.
    Cost,
    /// A shorter tool path between parts; only among orders with equally good grasps, so
    /// it must come last.
    Travel,
}

/// Search nodes that stand for one second of a `budget: T` (about what one core of a
/// 2020s machine expands): a time budget is counted in nodes, never read off a clock, so
/// that the plan does not depend on the machine's speed or load.
pub const NODES_PER_SECOND: f64 = 1_000_000.0;

/// The longest `exact` time budget, 10⁶ s (about 11.6 days): it is counted in nodes
/// ([`NODES_PER_SECOND`] per second), and more than that is surely a typo.
pub const MAX_TIME_BUDGET: f64 = 1e6;
/// The longest `timeout` of a motion planner, per action: one hour. `Duration` cannot
/// hold every `f64`, and a longer wait for one action is surely a typo.
pub const MAX_TIMEOUT: f64 = 3600.0;
/// The default `iterations` of RRT-Connect per free-space move: five times what the
/// hardest move of the shared LDraw models needs (about 9,400, the Formula 1's).
pub const DEFAULT_ITERATIONS: u64 = 50_000;
/// The most `iterations` per move: beyond, a move would take hours.
pub const MAX_ITERATIONS: u64 = 100_000_000;
/// The default `timeout` per action: well past what the default `iterations` take, so that
/// the iterations decide (the lunar MPV's two moves that spend all of theirs took 15 s
/// together in a release build here).
pub const DEFAULT_TIMEOUT: f64 = 60.0;
/// The default and the longest `total` time of the motion stage: ten minutes, and a day.
pub const DEFAULT_TOTAL: f64 = 600.0;
/// The longest `total` time of the motion stage: a day, in seconds.
pub const MAX_TOTAL: f64 = 86_400.0;
/// The finest `resolution` of a motion planner, in joint space: 0.001 rad. The default
/// (0.25 % of the joint space's extent, 0.043 rad on the KR5) and the examples' 0.01 rad
/// are well above it; at 0.0001 rad the tower of `examples/tower.asm` takes 14 s.
pub const MIN_RESOLUTION: f64 = 1e-3;
/// The coarsest `resolution` of a motion planner: 0.1 rad, where a 6-axis arm's tool
/// moves several centimetres between checks. The default never exceeds it either.
pub const MAX_RESOLUTION: f64 = 0.1;

/// The motion planner's settings (`motion rrt_connect(...)` in the plan).
#[derive(Clone, Debug, PartialEq)]
pub struct MotionSettings {
    /// RRT-Connect's step in joint space; `None`: chosen from the robot's joint ranges,
    /// as OMPL does (a fifth of the space's extent).
    pub range: Option<f64>,
    /// Edge collision-check resolution in joint space; `None`: 0.25 % of the extent.
    pub resolution: Option<f64>,
    /// How many iterations RRT-Connect may take for each free-space move: the bound that
    /// decides, so that what is found does not depend on how fast the machine is.
    pub iterations: u64,
    /// How long RRT-Connect may search for each action's free-space moves, seconds: a
    /// guard against a machine far slower than expected, past which the action fails.
    pub timeout: f64,
    /// The seed of the planner's random numbers, so a plan is the same on every run and
    /// machine.
    pub seed: u64,
    /// The time the whole motion stage may take, seconds: past it, planning stops with a
    /// diagnostic that says how far it got.
    pub total: f64,
}

/// The `plan` block: how the build order and the motions are found.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanSettings {
    /// The sequencer, unless the caller chooses another (`--sequencer`).
    pub sequencer: Sequencer,
    /// What the sequencer minimises, most important first.
    pub objective: Vec<Objective>,
    /// `relax_steps`: a step that cannot be built alone may be built together with the
    /// next few, so parts cross its boundary.
    pub relax_steps: bool,
    /// The motion planner's settings.
    pub motion: MotionSettings,
}

impl Default for PlanSettings {
    fn default() -> PlanSettings {
        PlanSettings {
            sequencer: Sequencer::Exact { time_budget: 10.0, node_budget: 1_000_000 },
            objective: vec![Objective::Turnovers, Objective::Fallbacks, Objective::Cost, Objective::Travel],
            relax_steps: false,
            motion: MotionSettings {
                range: None,
                resolution: None,
                iterations: DEFAULT_ITERATIONS,
                timeout: DEFAULT_TIMEOUT,
                seed: 0,
                total: DEFAULT_TOTAL,
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::source::FileId;

    fn instance(name: &str, step: usize, z: f64) -> Instance {
        Instance {
            name: name.to_string(),
            kind: InstanceKind::Part(PartTypeId(0)),
            pose: Pose::translation(0.0, 0.0, z),
            step,
            span: Span::new(FileId(0), 0, 0),
        }
    }

    #[test]
    fn forming_a_subassembly_keeps_every_part_where_it_was_and_renumbers_the_rest() {
        let span = Span::new(FileId(0), 0, 0);
        let names = ["a", "b", "c", "d", "e"];
        let steps = [0, 1, 1, 1, 1];
        let mut model = Model::default();
        model.assemblies.push(Assembly {
            name: "top".to_string(),
            placement: None,
            instances: names.iter().zip(steps).enumerate().map(|(i, (n, s))| instance(n, s, i as f64)).collect(),
            steps: vec![
                Step { name: None, members: vec![0], span },
                Step { name: Some("second".to_string()), members: vec![1, 2, 3, 4], span },
            ],
            before: vec![
                Before { first: 1, then: 3, span }, // inside the group
                Before { first: 3, then: 4, span }, // from the group to another
                Before { first: 0, then: 2, span }, // unrelated
            ],
            interlocking: true,
            settle_floating: true,
            group_hanging: true,
            span,
        });
        let lift = Pose::translation(0.0, 0.0, 0.5);
        let new = model.form_subassembly(AssemblyId(0), &[1, 3], "top_group_1".to_string(), lift);
        assert_eq!(new, AssemblyId(1));
        let top = model.assembly(AssemblyId(0));
        let kept: Vec<&str> = top.instances.iter().map(|i| i.name.as_str()).collect();
        assert_eq!(kept, ["a", "top_group_1", "c", "e"]);
        assert_eq!(top.instances[1].kind, InstanceKind::Subassembly(new));
        assert_eq!(top.instances[1].step, 1);
        assert_eq!(top.steps[1].members, [1, 2, 3]);
        assert_eq!(top.steps[1].name.as_deref(), Some("second"));
        let before: Vec<(usize, usize)> = top.before.iter().map(|b| (b.first, b.then)).collect();
        assert_eq!(before, [(1, 3), (0, 2)]);
        let group = model.assembly(new);
        let moved: Vec<&str> = group.instances.iter().map(|i| i.name.as_str()).collect();
        assert_eq!(moved, ["b", "d"]);
        assert_eq!(group.steps.len(), 1);
        assert_eq!(group.steps[0].members, [0, 1]);
        assert_eq!(group.before.iter().map(|b| (b.first, b.then)).collect::<Vec<_>>(), [(0, 1)]);
        assert!(group.interlocking && group.group_hanging && !group.settle_floating && group.placement.is_none());
        // Each moved part lies where it was: the group's pose times its pose in the group.
        for (k, original_z) in [(0, 1.0), (1, 3.0)] {
            let world = top.instances[1].pose * group.instances[k].pose;
            assert!((world.translation.vector.z - original_z).abs() < 1e-12, "{k}: {world}");
        }
        assert_eq!(model.formed, [Formed { parent: AssemblyId(0), subassembly: new, pose: lift }]);
    }
}
