//! `asmc view`: the build as one self-contained HTML page. The cell, the robot (its links'
//! collision shapes, posed along the plan's trajectories by forward kinematics in the
//! page), the tool opening and closing at the gripper events, and every part as its real
//! shape: LDraw library geometry in its LDraw colour where the part has an LDraw number
//! and a library is configured, its declared solids otherwise.
//!
//! The page is three parts: the data ([`ViewDoc`], JSON), three.js (vendored in
//! `vendor/three/`, embedded in the binary) and the viewer's own script and style
//! (`view/`). Meshes are stored once per shape, vertices quantised to 16 bits over their
//! bounds and base64-packed; a placed thing refers to its mesh by index.

use std::collections::HashMap;

use nalgebra::{Matrix3, Matrix4, Point3, Vector3};
use parry3d_f64::shape::SharedShape;
use serde::Serialize;

use super::plan_doc::PlanDoc;
use crate::diag::{Diagnostic, Severity};
use crate::geometry::{Geometry, Orientation};
use crate::ldraw::library::Library;
use crate::model::{AssemblyId, InstanceKind, Model, PartTypeId, Shape, Solid};
use crate::pose::Pose;
use crate::robot::{Drive, JointKind, Robot};
use crate::sequence::Sequence;
use crate::source::SourceMap;

const THREE: &str = include_str!("../../vendor/three/three.min.js");
const SCRIPT: &str = include_str!("view/viewer.js");
const STYLE: &str = include_str!("view/viewer.css");
const TEMPLATE: &str = include_str!("view/page.html");

/// Everything the page shows, as the page reads it.
#[derive(Serialize)]
pub struct ViewDoc {
    pub format: &'static str,
    pub version: u32,
    pub title: String,
    pub source: String,
    pub meshes: Vec<MeshDoc>,
    /// The table and fixtures.
    pub cell: Vec<SolidDoc>,
    /// `cell_T_feeder`.
    pub feeder: [f64; 16],
    /// `cell_T_station` of the turnover station, if the cell has one.
    pub turnover: Option<[f64; 16]>,
    pub robot: Option<RobotDoc>,
    pub tools: Vec<ToolDoc>,
    /// Each built (sub)assembly, the root first; a subassembly placed twice is built twice.
    pub assemblies: Vec<AssemblyDoc>,
    pub actions: Vec<ActionView>,
    /// The tool's solids at one opening, in the flange frame (`flange_T_solid`), one per
    /// solid of its tool: the actions point here.
    pub tool_states: Vec<Vec<[f64; 16]>>,
    pub counts: Counts,
    /// The compile's errors and warnings.
    pub diagnostics: Vec<DiagnosticView>,
    /// What is shown when no build order was found.
    pub failure: Option<FailureDoc>,
}

impl ViewDoc {
    /// A page with nothing in it yet.
    fn empty(title: String, source: String) -> ViewDoc {
        ViewDoc {
            format: "asmc-view",
            version: 1,
            title,
            source,
            meshes: Vec::new(),
            cell: Vec::new(),
            feeder: matrix(&Pose::identity().to_homogeneous()),
            turnover: None,
            robot: None,
            tools: Vec::new(),
            assemblies: Vec::new(),
            actions: Vec::new(),
            tool_states: Vec::new(),
            counts: Counts::default(),
            diagnostics: Vec::new(),
            failure: None,
        }
    }
}

#[derive(Serialize, Default)]
pub struct Counts {
    /// Parts (not subassemblies) in the whole build.
    pub parts: usize,
    pub actions: usize,
    pub turnovers: usize,
    pub fallbacks: usize,
    pub triangles: usize,
}

/// A triangle mesh: `positions` are little-endian `u16` triples, each coordinate
/// `min + q / 65535 · size`; `indices` little-endian `u16` or `u32` (`wide`).
#[derive(Serialize)]
pub struct MeshDoc {
    pub min: [f64; 3],
    pub size: [f64; 3],
    pub positions: String,
    pub indices: String,
    pub wide: bool,
}

#[derive(Serialize)]
pub struct SolidDoc {
    pub name: String,
    pub mesh: usize,
    /// Column-major 4×4, as three.js `Matrix4.fromArray` reads it.
    pub matrix: [f64; 16],
    pub colour: String,
}

#[derive(Serialize)]
pub struct RobotDoc {
    pub name: String,
    /// `cell_T_base`.
    pub base: [f64; 16],
    pub links: Vec<LinkDoc>,
    /// Parents before children.
    pub joints: Vec<JointDoc>,
    pub variables: Vec<String>,
    pub home: Vec<f64>,
    pub flange: usize,
}

#[derive(Serialize)]
pub struct LinkDoc {
    pub name: String,
    pub solids: Vec<(usize, [f64; 16])>,
}

#[derive(Serialize)]
pub struct JointDoc {
    pub parent: usize,
    pub child: usize,
    pub origin: [f64; 16],
    pub axis: [f64; 3],
    /// `fixed`, `revolute` or `prismatic`.
    pub kind: &'static str,
    /// `[variable, multiplier, offset]`: the joint's value is `multiplier · q[variable] + offset`.
    pub drive: Option<(usize, f64, f64)>,
}

#[derive(Serialize)]
pub struct ToolDoc {
    pub name: String,
    pub meshes: Vec<usize>,
}

#[derive(Serialize)]
pub struct AssemblyDoc {
    pub name: String,
    /// Dotted path of the placements that lead to it (empty for the root).
    pub path: String,
    /// `cell_T_assembly` where no action says otherwise: the root in its cell, a
    /// subassembly on the fixture it is built on.
    pub rest: [f64; 16],
    pub items: Vec<ItemDoc>,
}

/// A part or a subassembly in its assembly.
#[derive(Serialize)]
pub struct ItemDoc {
    pub name: String,
    /// `assembly_T_item` (for a drawn LDraw part, `assembly_T_ldraw_frame`, in LDU).
    pub matrix: [f64; 16],
    pub mesh: Option<usize>,
    pub colour: String,
    /// The built assembly it is, for a subassembly.
    pub assembly: Option<usize>,
    pub step: usize,
    pub line: usize,
}

#[derive(Serialize)]
pub struct ActionView {
    /// `part`, `subassembly` or `turn_over`.
    pub kind: &'static str,
    pub assembly: usize,
    /// The item placed (none for a turnover).
    pub item: Option<usize>,
    pub part: String,
    pub part_type: String,
    pub grasp: String,
    pub fallback: bool,
    pub step: usize,
    pub step_name: Option<String>,
    pub file: String,
    pub line: usize,
    pub orientation: String,
    /// `cell_T_frame` of the assembly's group during the action (after it, for a turnover):
    /// the assembly frame on its fixture, turned.
    pub frame: [f64; 16],
    pub tool: Option<usize>,
    /// [`ViewDoc::tool_states`] with the fingers open (as planned) and closed on the part.
    pub open: Option<usize>,
    pub closed: Option<usize>,
    pub trajectory: Option<TrajectoryView>,
}

#[derive(Serialize)]
pub struct TrajectoryView {
    pub times: Vec<f64>,
    /// Point after point, one value per variable.
    pub positions: Vec<f64>,
    /// The points where the gripper closes on the part and opens at its place.
    pub close: usize,
    pub open: usize,
}

#[derive(Serialize)]
pub struct FailureDoc {
    /// Items `[assembly, item]` shown as built: the steps before the first that failed.
    pub built: Vec<(usize, usize)>,
    /// Items the errors name.
    pub blocked: Vec<(usize, usize)>,
}

#[derive(Serialize)]
pub struct DiagnosticView {
    pub code: String,
    pub severity: &'static str,
    pub message: String,
    pub file: String,
    pub line: usize,
    pub help: Option<String>,
}

/// What a page is made from.
pub struct ViewInput<'a> {
    pub model: &'a Model,
    pub geometry: &'a Geometry,
    /// The build order; `None` when sequencing failed before any step.
    pub sequence: Option<&'a Sequence>,
    /// `sequence` stops at a step no order builds (`driver::Compiled::stopped`): the
    /// parts the errors name are shown where they would go.
    pub stopped: bool,
    /// The plan document, for its trajectories.
    pub doc: Option<&'a PlanDoc>,
    pub robot: Option<&'a Robot>,
    pub sources: &'a SourceMap,
    pub diagnostics: &'a [Diagnostic],
    /// The LDraw parts library, for parts with LDraw numbers; `None` draws declared solids.
    pub library: Option<std::path::PathBuf>,
    pub source: String,
}

/// The page, as text.
pub fn page(input: &ViewInput) -> String {
    let doc = view_doc(input);
    html(&doc)
}

/// The document embedded as JSON in a page.
pub fn html(doc: &ViewDoc) -> String {
    let data = serde_json::to_string(doc).unwrap_or_default();
    let title = escape_html(&doc.title);
    // Nothing inserted can end the element it is in, and inserted text is never searched
    // for placeholders again.
    let values = [
        ("{{title}}", title),
        ("{{style}}", STYLE.to_string()),
        ("{{three}}", script_safe(THREE)),
        ("{{data}}", script_safe(&data)),
        ("{{script}}", script_safe(SCRIPT)),
    ];
    let mut out = String::with_capacity(TEMPLATE.len() + values.iter().map(|(_, v)| v.len()).sum::<usize>());
    let mut rest = TEMPLATE;
    while let Some(at) = rest.find("{{") {
        out.push_str(&rest[..at]);
        rest = &rest[at..];
        match values.iter().find(|(key, _)| rest.starts_with(key)) {
            Some((key, value)) => {
                out.push_str(value);
                rest = &rest[key.len()..];
            }
            None => {
                out.push_str("{{");
                rest = &rest[2..];
            }
        }
    }
    out.push_str(rest);
    out
}

/// `</script` cannot appear inside a script element; `<\/` means the same in JavaScript
/// strings, regular expressions and JSON strings (the only places it can occur).
fn script_safe(text: &str) -> String {
    text.replace("</", "<\\/").replace("<!--", "<\\!--")
}

fn escape_html(text: &str) -> String {
    text.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

pub fn view_doc(input: &ViewInput) -> ViewDoc {
    let mut builder = Builder::new(input);
    builder.cell();
    builder.robot();
    builder.tools();
    if let Some(root) = input.model.root {
        let index = builder.assembly_items(root, "", "16", 0);
        match input.sequence {
            Some(sequence) => {
                let pose = builder.cell_t_root;
                builder.walk(sequence, root, index, pose, 0);
                if input.stopped {
                    builder.failed(root, index, false);
                }
            }
            None => builder.failed(root, index, true),
        }
    }
    builder.trajectories();
    builder.diagnostics();
    builder.finish()
}

struct Builder<'a> {
    input: &'a ViewInput<'a>,
    meshes: Meshes,
    library: Option<Library>,
    colours: HashMap<String, String>,
    cell_t_root: Pose,
    /// Where subassemblies are built, as the motion stage has them.
    fixtures: crate::motion::Fixtures,
    doc: ViewDoc,
    /// Part type → its mesh and `part_T_mesh` (declared solids) when not drawn from LDraw.
    declared_meshes: HashMap<PartTypeId, usize>,
    tool_states: HashMap<Vec<[u64; 16]>, usize>,
}

impl<'a> Builder<'a> {
    fn new(input: &'a ViewInput<'a>) -> Builder<'a> {
        let model = input.model;
        let root = model.root;
        let cell_t_root = root.and_then(|r| model.assembly(r).placement).map_or(Pose::identity(), |(_, p)| p);
        let mut library = input.library.clone().map(|root| Library::new(Some(root)));
        if let Some(library) = library.as_mut() {
            embed_document_parts(input.sources, library);
        }
        let colours = library
            .as_ref()
            .and_then(|l| l.root())
            .and_then(|root| crate::source::read_regular(&root.join("LDConfig.ldr"), 1 << 20).ok())
            .map(|bytes| ldraw_colours(&String::from_utf8_lossy(&bytes)))
            .unwrap_or_default();
        let title = root.map(|r| model.assembly(r).name.clone()).unwrap_or_default();
        Builder {
            input,
            meshes: Meshes::default(),
            library,
            colours,
            cell_t_root,
            fixtures: crate::motion::Fixtures::new(model, input.geometry, input.robot),
            doc: ViewDoc::empty(title, input.source.clone()),
            declared_meshes: HashMap::new(),
            tool_states: HashMap::new(),
        }
    }

    fn root_cell(&self) -> Option<&'a crate::model::Cell> {
        let model = self.input.model;
        let (cell, _) = model.root.and_then(|r| model.assembly(r).placement)?;
        Some(model.cell(cell))
    }

    fn cell(&mut self) {
        let Some(cell) = self.root_cell() else { return };
        self.doc.feeder = matrix(&cell.feeder.to_homogeneous());
        self.doc.turnover = cell.turnover.as_ref().map(|t| matrix(&t.pose.to_homogeneous()));
        // The shapes geometry built (meshes as their hulls), in the cell frame.
        let Some(root) = self.input.model.root.and_then(|r| self.input.geometry.get(r)) else { return };
        for (name, volume) in &root.obstacles {
            for p in &volume.primitives {
                let mesh = self.meshes.shape(&p.shape);
                let pose = self.cell_t_root * p.pose;
                let colour = if name == "table" { "#c8b99a" } else { "#8a9099" };
                self.doc.cell.push(SolidDoc {
                    name: name.clone(),
                    mesh,
                    matrix: matrix(&pose.to_homogeneous()),
                    colour: colour.to_string(),
                });
            }
        }
    }

    fn robot(&mut self) {
        let (Some(robot), Some(cell)) = (self.input.robot, self.root_cell()) else { return };
        let links = robot
            .links
            .iter()
            .map(|link| LinkDoc {
                name: link.name.clone(),
                solids: link
                    .shapes
                    .iter()
                    .map(|(pose, shape)| (self.meshes.shape(shape), matrix(&pose.to_homogeneous())))
                    .collect(),
            })
            .collect();
        let joints = robot
            .joints
            .iter()
            .map(|j| JointDoc {
                parent: j.parent,
                child: j.child,
                origin: matrix(&j.origin.to_homogeneous()),
                axis: [j.axis.x, j.axis.y, j.axis.z],
                kind: match j.kind {
                    JointKind::Fixed => "fixed",
                    JointKind::Revolute | JointKind::Continuous => "revolute",
                    JointKind::Prismatic => "prismatic",
                },
                drive: match j.drive {
                    Drive::None => None,
                    Drive::Variable(v) => Some((v, 1.0, 0.0)),
                    Drive::Mimic { variable, multiplier, offset } => Some((variable, multiplier, offset)),
                },
            })
            .collect();
        self.doc.robot = Some(RobotDoc {
            name: robot.name.clone(),
            base: matrix(&cell.robot_base.to_homogeneous()),
            links,
            joints,
            variables: robot.variables.iter().map(|v| v.name.clone()).collect(),
            home: cell.home.clone(),
            flange: robot.flange,
        });
    }

    /// Every tool the model declares, its solids meshed at its widest opening (the
    /// solids keep their shapes as the fingers move; only their poses change).
    fn tools(&mut self) {
        for tool in &self.input.model.tools {
            let solids = crate::geometry::tool_solids(tool, tool.kind.opening_max());
            let meshes = solids.iter().map(|(_, shape)| self.meshes.shape(shape)).collect();
            self.doc.tools.push(ToolDoc { name: tool.name.clone(), meshes });
        }
    }

    fn tool_state(&mut self, tool: &crate::model::Tool, opening: f64) -> usize {
        let poses: Vec<[f64; 16]> = crate::geometry::tool_solids(tool, opening)
            .iter()
            .map(|(pose, _)| matrix(&(tool.flange_t_tcp * pose).to_homogeneous()))
            .collect();
        let key: Vec<[u64; 16]> = poses.iter().map(|m| m.map(f64::to_bits)).collect();
        if let Some(&known) = self.tool_states.get(&key) {
            return known;
        }
        self.doc.tool_states.push(poses);
        let index = self.doc.tool_states.len() - 1;
        self.tool_states.insert(key, index);
        index
    }

    /// The items of assembly `id` as one built assembly (a new [`AssemblyDoc`]), its
    /// subassemblies built first. `colour` is the LDraw colour its parts inherit.
    fn assembly_items(&mut self, id: AssemblyId, path: &str, colour: &str, depth: usize) -> usize {
        let model = self.input.model;
        let assembly = model.assembly(id);
        let index = self.doc.assemblies.len();
        let rest = match (depth, self.root_cell()) {
            (0, _) | (_, None) => self.cell_t_root,
            (_, Some(_)) => self.fixtures.at(depth),
        };
        self.doc.assemblies.push(AssemblyDoc {
            name: assembly.name.clone(),
            path: path.to_string(),
            rest: matrix(&rest.to_homogeneous()),
            items: Vec::new(),
        });
        let mut items = Vec::with_capacity(assembly.instances.len());
        for (k, instance) in assembly.instances.iter().enumerate() {
            let line = self.ldraw_line(instance.span);
            let own_colour = match line.as_ref().map(|l| l.colour.as_str()) {
                Some("16") | None => colour.to_string(),
                Some(code) => code.to_string(),
            };
            let name = format!("{path}{}", instance.name);
            let (matrix_of, mesh, sub) = match instance.kind {
                InstanceKind::Part(t) => {
                    self.doc.counts.parts += 1;
                    let (m, mesh) = self.part_mesh(id, k, t, line.as_ref());
                    (m, Some(mesh), None)
                }
                InstanceKind::Subassembly(s) => {
                    let sub = self.assembly_items(s, &format!("{name}."), &own_colour, depth + 1);
                    (matrix(&instance.pose.to_homogeneous()), None, Some(sub))
                }
            };
            let display_colour = match instance.kind {
                InstanceKind::Part(t) if line.is_none() => declared_colour(&model.part_type(t).name),
                _ => self.colour_value(&own_colour),
            };
            items.push(ItemDoc {
                name,
                matrix: matrix_of,
                mesh,
                colour: display_colour,
                assembly: sub,
                step: instance.step + 1,
                line: self.input.sources.line_number(self.input.sources.original(instance.span)),
            });
        }
        self.doc.assemblies[index].items = items;
        index
    }

    /// The mesh of instance `k` of `id` and `assembly_T_mesh`: the LDraw library's faces
    /// when there are some, else the part type's declared body and studs.
    fn part_mesh(
        &mut self,
        id: AssemblyId,
        k: usize,
        part_type: PartTypeId,
        line: Option<&LdrawLine>,
    ) -> ([f64; 16], usize) {
        let model = self.input.model;
        let instance = &model.assembly(id).instances[k];
        let ty = model.part_type(part_type);
        let key =
            line.map(|l| l.key.clone()).or_else(|| ty.ldraw.as_ref().map(|n| format!("{}.dat", n.to_lowercase())));
        if let (Some(key), Some(library)) = (key, self.library.as_mut())
            && let (Some(faces), Some(shape)) = (library.drawn_faces(&key), library.shape(&key))
            && !faces.is_empty()
        {
            let body = if shape.body.is_empty() { shape.studs } else { shape.body };
            let centre_mesh = (body.min + body.max) / 2.0;
            let upright = self.input.geometry.get(id).map(|g| &g.parts[k]);
            let local = upright.map(|p| p.local_bounds);
            if let Some(local) = local {
                // LDraw's frame turned to asmc's (+z up) and scaled to metres, then as the
                // file places it (or as the instance is turned, for a declared part).
                let axes = Matrix3::new(1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, -1.0, 0.0) * crate::ldraw::lower::LDU;
                let linear = match line {
                    Some(l) => axes * l.matrix,
                    None => instance.pose.rotation.to_rotation_matrix().into_inner() * axes,
                };
                let centre_part = Point3::from((local.min + local.max) / 2.0);
                let centre_world = instance.pose * centre_part;
                let translation = centre_world.coords - linear * centre_mesh;
                let mesh = self.meshes.ldraw(&key, &faces);
                let mut m = Matrix4::identity();
                m.fixed_view_mut::<3, 3>(0, 0).copy_from(&linear);
                m.fixed_view_mut::<3, 1>(0, 3).copy_from(&translation);
                return (matrix(&m), mesh);
            }
        }
        let mesh = match self.declared_meshes.get(&part_type) {
            Some(&mesh) => mesh,
            None => {
                let triangles: Vec<[Point3<f64>; 3]> =
                    ty.body.iter().chain(&ty.studs).flat_map(solid_triangles).collect();
                let mesh = self.meshes.add(&triangles);
                self.declared_meshes.insert(part_type, mesh);
                mesh
            }
        };
        (matrix(&instance.pose.to_homogeneous()), mesh)
    }

    fn ldraw_line(&self, span: crate::source::Span) -> Option<LdrawLine> {
        // The model's spans of LDraw instances point at their type-1 lines already.
        let original = self.input.sources.original(span);
        if !crate::ldraw::is_ldraw_path(&self.input.sources.get(original.file).path) {
            return None;
        }
        LdrawLine::parse(self.input.sources.text(original))
    }

    fn colour_value(&self, code: &str) -> String {
        if let Some(hex) = code.strip_prefix("0x2").filter(|h| h.len() == 6) {
            return format!("#{}", hex.to_ascii_lowercase());
        }
        if let Some(known) = self.colours.get(code) {
            return known.clone();
        }
        builtin_colour(code).to_string()
    }

    /// Walks the plan of assembly `id`, built as [`ViewDoc::assemblies`]`[index]` at
    /// `cell_t_assembly`, in the plan document's order: a subassembly's actions before its
    /// placement, a turnover where the orientation changes.
    fn walk(&mut self, sequence: &Sequence, id: AssemblyId, index: usize, cell_t_assembly: Pose, depth: usize) {
        let model = self.input.model;
        let geometry = self.input.geometry;
        let Some(plan) = sequence.get(id) else { return };
        let path = self.doc.assemblies[index].path.clone();
        let assembly = model.assembly(id);
        let cell = self.root_cell();
        let fixture = cell.map(|_| self.fixtures.at(depth + 1));
        let mut orientation = plan.actions.first().map_or(Orientation::ZUp, |a| a.orientation);
        // Subassemblies were listed depth first by `assembly_items`: find each one's index.
        let subs: Vec<Option<usize>> = self.doc.assemblies[index].items.iter().map(|i| i.assembly).collect();
        for action in &plan.actions {
            let instance = &assembly.instances[action.instance];
            let Some(geo) = geometry.view(id, action.orientation) else { continue };
            let frame = matrix(&(cell_t_assembly * geo.turn).to_homogeneous());
            let source = self.input.sources.original(instance.span);
            let file = self.input.sources.get(source.file).path.display().to_string();
            let line = self.input.sources.line_number(source);
            let step_name = assembly.steps.get(instance.step).and_then(|s| s.name.clone());
            if action.orientation != orientation {
                orientation = action.orientation;
                let turn = Turnover { assembly: index, part: String::new(), orientation, frame };
                self.turnover(turn, instance.step + 1, step_name.clone(), file.clone(), line);
            }
            let name = format!("{path}{}", instance.name);
            let (kind, part_type) = match instance.kind {
                InstanceKind::Part(t) => ("part", model.part_type(t).name.clone()),
                InstanceKind::Subassembly(s) => {
                    let sub_index = subs[action.instance].unwrap_or(index);
                    // Built on a fixture of its own, a level deeper, as the motion plans it.
                    if let Some(fixture) = fixture {
                        self.walk(sequence, s, sub_index, fixture, depth + 1);
                    }
                    if let (Some(picked), Some(fixture)) = (action.picked, fixture)
                        && let Some(turned) = geometry.view(s, picked)
                    {
                        let frame = matrix(&(fixture * turned.turn).to_homogeneous());
                        let turn = Turnover { assembly: sub_index, part: name.clone(), orientation: picked, frame };
                        self.turnover(turn, instance.step + 1, step_name.clone(), file.clone(), line);
                    }
                    ("subassembly", model.assembly(s).name.clone())
                }
            };
            // A plan read from a file names its grasps, not the options they are.
            let grasps = &geo.parts[action.instance].grasps;
            let option = grasps.get(action.option).or_else(|| grasps.iter().find(|o| o.grasp == action.grasp));
            let tool_id = model.grasp(action.grasp).tool;
            let tool = model.tool(tool_id);
            let (open, closed) = match option {
                Some(option) => {
                    // The fingers close from the opening they were planned at onto the part.
                    let closed_width = match option.contacts.as_slice() {
                        [a, b] => (a - b).norm().min(option.opening),
                        _ => option.opening,
                    };
                    (Some(self.tool_state(tool, option.opening)), Some(self.tool_state(tool, closed_width)))
                }
                None => (None, None),
            };
            if action.fallback {
                self.doc.counts.fallbacks += 1;
            }
            self.doc.actions.push(ActionView {
                kind,
                assembly: index,
                item: Some(action.instance),
                part: name,
                part_type,
                grasp: model.grasp(action.grasp).name.clone(),
                fallback: action.fallback,
                step: instance.step + 1,
                step_name,
                file,
                line,
                orientation: action.orientation.name(),
                frame,
                tool: open.map(|_| tool_id.0 as usize),
                open,
                closed,
                trajectory: None,
            });
        }
    }

    fn turnover(&mut self, turn: Turnover, step: usize, step_name: Option<String>, file: String, line: usize) {
        self.doc.counts.turnovers += 1;
        self.doc.actions.push(ActionView {
            kind: "turn_over",
            assembly: turn.assembly,
            item: None,
            part: turn.part,
            part_type: String::new(),
            grasp: String::new(),
            fallback: false,
            step,
            step_name,
            file,
            line,
            orientation: turn.orientation.name(),
            frame: turn.frame,
            tool: None,
            open: None,
            closed: None,
            trajectory: None,
        });
    }

    /// The parts the errors name, marked; without a plan (`guess_built`) also the parts of
    /// the steps before the first one an error names, shown as built.
    fn failed(&mut self, root: AssemblyId, index: usize, guess_built: bool) {
        let mut by_span: HashMap<crate::source::Span, (usize, usize)> = HashMap::new();
        self.spans_of(root, index, &mut by_span);
        let errors: Vec<&Diagnostic> =
            self.input.diagnostics.iter().filter(|d| d.severity() == Severity::Error).collect();
        let mut blocked: Vec<(usize, usize)> = errors
            .iter()
            .flat_map(|d| std::iter::once(&d.primary).chain(&d.secondary))
            .filter_map(|label| by_span.get(&label.span).copied())
            .collect();
        blocked.sort_unstable();
        blocked.dedup();
        // The first step of each assembly that holds a blocked item.
        let first_blocked: HashMap<usize, usize> = blocked.iter().fold(HashMap::new(), |mut m, &(a, i)| {
            let step = self.doc.assemblies[a].items[i].step;
            let e = m.entry(a).or_insert(step);
            *e = (*e).min(step);
            m
        });
        let mut built = Vec::new();
        for (a, assembly) in self.doc.assemblies.iter().enumerate().filter(|_| guess_built) {
            let limit = first_blocked.get(&a).copied().unwrap_or(usize::MAX);
            for (i, item) in assembly.items.iter().enumerate() {
                if item.step < limit && !blocked.contains(&(a, i)) {
                    built.push((a, i));
                }
            }
        }
        self.doc.failure = Some(FailureDoc { built, blocked });
    }

    fn diagnostics(&mut self) {
        let sources = self.input.sources;
        self.doc.diagnostics = self
            .input
            .diagnostics
            .iter()
            .map(|d| {
                let span = sources.original(d.primary.span);
                DiagnosticView {
                    code: d.code.as_str().to_string(),
                    severity: match d.severity() {
                        Severity::Error => "error",
                        Severity::Warning => "warning",
                    },
                    message: d.message.clone(),
                    file: sources.get(span.file).path.display().to_string(),
                    line: sources.line_number(span),
                    help: d.help.clone(),
                }
            })
            .collect();
    }

    fn spans_of(&self, id: AssemblyId, index: usize, out: &mut HashMap<crate::source::Span, (usize, usize)>) {
        let assembly = self.input.model.assembly(id);
        for (k, instance) in assembly.instances.iter().enumerate() {
            out.insert(instance.span, (index, k));
            if let (InstanceKind::Subassembly(s), Some(sub)) =
                (&instance.kind, self.doc.assemblies[index].items[k].assembly)
            {
                self.spans_of(*s, sub, out);
            }
        }
    }

    /// Each placement's trajectory from the plan document, in the same order.
    fn trajectories(&mut self) {
        let Some(doc) = self.input.doc else { return };
        let placements = self.doc.actions.iter_mut().filter(|a| a.kind != "turn_over");
        for (view, action) in placements.zip(doc.actions.iter().filter(|a| !a.is_turnover())) {
            let Some(t) = &action.trajectory else { continue };
            let event = |command: &str| t.gripper.iter().find(|e| e.command == command).map(|e| e.point);
            let (Some(close), Some(open)) = (event("close"), event("open")) else { continue };
            view.trajectory = Some(TrajectoryView {
                times: t.points.iter().map(|p| p.time_from_start).collect(),
                positions: t.points.iter().flat_map(|p| p.positions.iter().copied()).collect(),
                close,
                open,
            });
        }
    }

    fn finish(mut self) -> ViewDoc {
        self.doc.counts.actions = self.doc.actions.len();
        self.doc.counts.triangles = self.meshes.triangles;
        self.doc.meshes = self.meshes.docs;
        self.doc
    }
}

/// A turnover of built assembly `assembly` (for a subassembly turned before it is picked
/// up, `part` names its placement) into `orientation`, its group then at `frame`.
struct Turnover {
    assembly: usize,
    part: String,
    orientation: Orientation,
    frame: [f64; 16],
}

/// The fields of an LDraw type-1 line that a drawing keeps.
struct LdrawLine {
    colour: String,
    matrix: Matrix3<f64>,
    key: String,
}

impl LdrawLine {
    fn parse(line: &str) -> Option<LdrawLine> {
        let mut words = line.split_whitespace();
        if words.next()? != "1" {
            return None;
        }
        let colour = words.next()?.to_string();
        let numbers: Vec<f64> = words.by_ref().take(12).map(|w| w.parse().ok()).collect::<Option<_>>()?;
        let name: Vec<&str> = words.collect();
        if numbers.len() != 12 || name.is_empty() || numbers.iter().any(|v| !v.is_finite()) {
            return None;
        }
        let m = &numbers[3..];
        Some(LdrawLine {
            colour,
            matrix: Matrix3::new(m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7], m[8]),
            key: crate::ldraw::read::key_of(&name.join(" ")),
        })
    }
}

/// Parts embedded in the LDraw documents read (packed models), so that they are drawn.
fn embed_document_parts(sources: &SourceMap, library: &mut Library) {
    for path in sources.paths() {
        if !crate::ldraw::is_ldraw_path(path) {
            continue;
        }
        let Some(id) = sources.find(path) else { continue };
        let text = &sources.get(id).text;
        let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        let mut ignored = Vec::new();
        for file in crate::ldraw::read::read(id, &name, text, &mut ignored) {
            if file.is_part {
                library.embed(file);
            }
        }
    }
}

/// `LDConfig.ldr`'s `0 !COLOUR name CODE n VALUE #rrggbb ...` lines.
fn ldraw_colours(text: &str) -> HashMap<String, String> {
    let mut out = HashMap::new();
    for line in text.lines() {
        let words: Vec<&str> = line.split_whitespace().collect();
        if words.len() < 3 || words[0] != "0" || words[1] != "!COLOUR" {
            continue;
        }
        let after = |key: &str| words.iter().position(|w| *w == key).and_then(|i| words.get(i + 1));
        if let (Some(code), Some(value)) = (after("CODE"), after("VALUE"))
            && value.len() == 7
            && value.starts_with('#')
        {
            out.insert(code.to_string(), value.to_ascii_lowercase());
        }
    }
    out
}

/// The common LDraw colours, for a library without `LDConfig.ldr`.
fn builtin_colour(code: &str) -> &'static str {
    match code {
        "0" => "#1b2a34",
        "1" => "#1e5aa8",
        "2" => "#00852b",
        "4" => "#b40000",
        "14" => "#fac80a",
        "15" => "#f4f4f4",
        "19" => "#d7ba8c",
        "25" => "#d67923",
        "70" => "#5f3109",
        "71" => "#8a928d",
        "72" => "#545955",
        _ => "#9ba19d",
    }
}

/// A part type without LDraw colour gets one of a few LEGO colours, by its name, so that
/// types differ and a drawing is the same every time.
fn declared_colour(name: &str) -> String {
    const PALETTE: [&str; 8] = ["#b40000", "#1e5aa8", "#fac80a", "#00852b", "#f4f4f4", "#d67923", "#8a928d", "#1b2a34"];
    let hash = name.bytes().fold(0xcbf2_9ce4_8422_2325_u64, |h, b| (h ^ u64::from(b)).wrapping_mul(0x100_0000_01b3));
    PALETTE[(hash % PALETTE.len() as u64) as usize].to_string()
}

fn matrix(m: &Matrix4<f64>) -> [f64; 16] {
    let mut out = [0.0; 16];
    for (o, v) in out.iter_mut().zip(m.iter()) {
        *o = round(*v);
    }
    out
}

fn round(v: f64) -> f64 {
    let r = (v * 1e7).round() / 1e7;
    if r == 0.0 { 0.0 } else { r }
}

/// A declared solid's faces in the part frame.
fn solid_triangles(solid: &Solid) -> Vec<[Point3<f64>; 3]> {
    let shape = match &solid.shape {
        Shape::Cuboid { half_extents } => SharedShape::cuboid(half_extents.x, half_extents.y, half_extents.z),
        Shape::Sphere { radius } => SharedShape::ball(*radius),
        Shape::Cylinder { radius, half_height } => {
            // parry's cylinders stand on y; the model's on z.
            let turn = Pose::rotation(Vector3::x() * std::f64::consts::FRAC_PI_2);
            let c = parry3d_f64::shape::Cylinder::new(*half_height, *radius);
            let (points, faces) = c.to_trimesh(24);
            return faces.iter().map(|f| f.map(|i| solid.pose * turn * points[i as usize])).collect();
        }
        Shape::Hull { points } => match SharedShape::convex_hull(points) {
            Some(shape) => shape,
            None => return Vec::new(),
        },
        Shape::Mesh { .. } => return Vec::new(),
    };
    shape_triangles(&shape).into_iter().map(|t| t.map(|p| solid.pose * p)).collect()
}

/// A convex shape's faces in its frame.
fn shape_triangles(shape: &SharedShape) -> Vec<[Point3<f64>; 3]> {
    let (points, faces) = if let Some(c) = shape.as_cuboid() {
        c.to_trimesh()
    } else if let Some(c) = shape.as_convex_polyhedron() {
        c.to_trimesh()
    } else if let Some(c) = shape.as_cylinder() {
        c.to_trimesh(24)
    } else if let Some(b) = shape.as_ball() {
        b.to_trimesh(12, 6)
    } else if let Some(m) = shape.as_trimesh() {
        (m.vertices().to_vec(), m.indices().to_vec())
    } else {
        let aabb = shape.compute_local_aabb();
        let half = aabb.half_extents();
        let (points, faces) = parry3d_f64::shape::Cuboid::new(half).to_trimesh();
        let centre = aabb.center().coords;
        (points.into_iter().map(|p| p + centre).collect(), faces)
    };
    faces.iter().map(|f| f.map(|i| points[i as usize])).collect()
}

/// The meshes of a page, each stored once.
#[derive(Default)]
struct Meshes {
    docs: Vec<MeshDoc>,
    by_key: HashMap<String, usize>,
    triangles: usize,
}

impl Meshes {
    fn shape(&mut self, shape: &SharedShape) -> usize {
        let triangles = shape_triangles(shape);
        self.add(&triangles)
    }

    fn ldraw(&mut self, key: &str, faces: &[crate::ldraw::solid::Triangle]) -> usize {
        if let Some(&known) = self.by_key.get(key) {
            return known;
        }
        let triangles: Vec<[Point3<f64>; 3]> = faces.iter().map(|t| t.map(Point3::from)).collect();
        let index = self.add(&triangles);
        self.by_key.insert(key.to_string(), index);
        index
    }

    /// Adds a mesh, or finds the same one (by its packed bytes).
    fn add(&mut self, triangles: &[[Point3<f64>; 3]]) -> usize {
        let doc = pack(triangles);
        let key = format!("{:?}{:?}{}{}", doc.min, doc.size, doc.positions, doc.indices);
        if let Some(&known) = self.by_key.get(&key) {
            return known;
        }
        self.triangles += triangles.len();
        self.docs.push(doc);
        self.by_key.insert(key, self.docs.len() - 1);
        self.docs.len() - 1
    }
}

/// Quantises and packs a mesh, sharing vertices that quantise alike.
fn pack(triangles: &[[Point3<f64>; 3]]) -> MeshDoc {
    let mut min = Vector3::repeat(f64::INFINITY);
    let mut max = Vector3::repeat(f64::NEG_INFINITY);
    for p in triangles.iter().flatten() {
        min = min.inf(&p.coords);
        max = max.sup(&p.coords);
    }
    if triangles.is_empty() {
        min = Vector3::zeros();
        max = Vector3::zeros();
    }
    let size = (max - min).map(|s| if s > 0.0 { s } else { 1.0 });
    let mut vertices: HashMap<[u16; 3], u32> = HashMap::new();
    let mut positions: Vec<u8> = Vec::new();
    let mut indices: Vec<u32> = Vec::with_capacity(triangles.len() * 3);
    for p in triangles.iter().flatten() {
        let q = [0, 1, 2].map(|i| (((p[i] - min[i]) / size[i]) * 65535.0).round().clamp(0.0, 65535.0) as u16);
        let next = vertices.len() as u32;
        let index = *vertices.entry(q).or_insert_with(|| {
            q.iter().for_each(|v| positions.extend(v.to_le_bytes()));
            next
        });
        indices.push(index);
    }
    let wide = vertices.len() > usize::from(u16::MAX);
    let mut index_bytes = Vec::with_capacity(indices.len() * if wide { 4 } else { 2 });
    for i in indices {
        if wide {
            index_bytes.extend(i.to_le_bytes());
        } else {
            index_bytes.extend((i as u16).to_le_bytes());
        }
    }
    MeshDoc {
        min: [round(min.x), round(min.y), round(min.z)],
        size: [size.x, size.y, size.z].map(round),
        positions: base64(&positions),
        indices: base64(&index_bytes),
        wide,
    }
}

/// Standard base64 with padding.
fn base64(bytes: &[u8]) -> String {
    const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [chunk[0], *chunk.get(1).unwrap_or(&0), *chunk.get(2).unwrap_or(&0)];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for (k, shift) in [18, 12, 6, 0].into_iter().enumerate() {
            if k <= chunk.len() {
                out.push(ALPHABET[((n >> shift) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_is_the_standard_one() {
        let cases =
            [("", ""), ("f", "Zg=="), ("fo", "Zm8="), ("foo", "Zm9v"), ("foob", "Zm9vYg=="), ("fooba", "Zm9vYmE=")];
        for (text, expected) in cases {
            assert_eq!(base64(text.as_bytes()), expected, "{text}");
        }
        assert_eq!(base64(&[0xff, 0xfe, 0xfd]), "//79");
    }

    fn unpack(doc: &MeshDoc) -> (Vec<[f64; 3]>, Vec<u32>) {
        let decode = |text: &str| -> Vec<u8> {
            const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
            let values: Vec<u32> = text
                .bytes()
                .filter(|&b| b != b'=')
                .map(|b| ALPHABET.iter().position(|&a| a == b).expect("base64") as u32)
                .collect();
            let mut out = Vec::new();
            for chunk in values.chunks(4) {
                let n = chunk.iter().enumerate().fold(0, |n, (k, v)| n | (v << (18 - 6 * k)));
                out.extend([(n >> 16) as u8, (n >> 8) as u8, n as u8].into_iter().take(chunk.len() - 1));
            }
            out
        };
        let q: Vec<u16> = decode(&doc.positions).chunks(2).map(|c| u16::from_le_bytes([c[0], c[1]])).collect();
        let points =
            q.chunks(3).map(|c| [0, 1, 2].map(|i| doc.min[i] + f64::from(c[i]) / 65535.0 * doc.size[i])).collect();
        let bytes = decode(&doc.indices);
        let indices = if doc.wide {
            bytes.chunks(4).map(|c| u32::from_le_bytes([c[0], c[1], c[2], c[3]])).collect()
        } else {
            bytes.chunks(2).map(|c| u32::from(u16::from_le_bytes([c[0], c[1]]))).collect()
        };
        (points, indices)
    }

    #[test]
    fn a_packed_mesh_shares_vertices_and_keeps_them_within_its_quantum() {
        let cube = shape_triangles(&SharedShape::cuboid(0.5, 0.25, 2.0));
        let doc = pack(&cube);
        let (points, indices) = unpack(&doc);
        assert_eq!(points.len(), 8, "a cube has eight corners");
        assert_eq!(indices.len(), cube.len() * 3);
        for (triangle, corners) in cube.iter().zip(indices.chunks(3)) {
            for (p, &i) in triangle.iter().zip(corners) {
                let q = points[i as usize];
                for axis in 0..3 {
                    assert!((p[axis] - q[axis]).abs() <= doc.size[axis] / 65535.0, "{p:?} came back as {q:?}");
                }
            }
        }
    }

    #[test]
    fn a_mesh_of_over_65535_vertices_has_wide_indices() {
        let triangles: Vec<[Point3<f64>; 3]> = (0..30_000)
            .map(|k| {
                let x = f64::from(k);
                [Point3::new(x, 0.0, 0.0), Point3::new(x, 1.0, 0.0), Point3::new(x, 0.0, 1.0)]
            })
            .collect();
        let doc = pack(&triangles);
        assert!(doc.wide);
        let (points, indices) = unpack(&doc);
        assert_eq!(points.len(), 90_000);
        assert_eq!(indices.iter().max(), Some(&89_999));
    }

    #[test]
    fn nothing_inserted_ends_its_script_or_is_filled_in_again() {
        let mut doc = ViewDoc::empty(String::new(), String::new());
        doc.title = "</script><b>{{data}}</b>".to_string();
        doc.source = "</script><!-- {{three}}".to_string();
        let page = html(&doc);
        let data_start = page.find(r#"<script id="asmc-data" type="application/json">"#).unwrap();
        let data = &page[data_start..];
        let data = &data[..data.find("</script>").unwrap()];
        assert!(data.contains(r#"<\/script><b>{{data}}<\/b>"#), "{data}");
        assert!(data.contains(r#"<\/script><\!-- {{three}}"#), "{data}");
        assert!(page.contains("<title>&lt;/script&gt;&lt;b&gt;{{data}}&lt;/b&gt; · asmc</title>"));
        assert_eq!(page.matches("<script").count(), page.matches("</script>").count());
    }

    #[test]
    fn an_ldraw_line_gives_its_colour_matrix_and_file() {
        let line = LdrawLine::parse("1 71 10 -24 40 0 0 1 0 1 0 -1 0 0 Parts\\3023.DAT").expect("a type-1 line");
        assert_eq!(line.colour, "71");
        assert_eq!(line.key, "parts/3023.dat");
        assert_eq!(line.matrix, Matrix3::new(0.0, 0.0, 1.0, 0.0, 1.0, 0.0, -1.0, 0.0, 0.0));
        let spaced = LdrawLine::parse("1 16 0 0 0 1 0 0 0 1 0 0 0 1 10174 - subModel-1.ldr").expect("a submodel");
        assert_eq!(spaced.key, "10174 - submodel-1.ldr");
        for bad in ["", "2 24 0 0 0 1 1 1", "1 71 0 0 0 1 0 0 0 1 0 0 0 1", "1 71 0 0 0 1 0 0 0 1 0 0 NaN 1 a.dat"] {
            assert!(LdrawLine::parse(bad).is_none(), "{bad}");
        }
    }

    #[test]
    fn colours_come_from_ldconfig_and_direct_colours_from_their_code() {
        let table = ldraw_colours(
            "0 !COLOUR Black CODE 0 VALUE #1B2A34 EDGE #808080\n0 !COLOUR Trans_Clear CODE 47 VALUE #FCFCFC EDGE #C3C3C3 ALPHA 128\n0 // comment",
        );
        assert_eq!(table.get("0").map(String::as_str), Some("#1b2a34"));
        assert_eq!(table.get("47").map(String::as_str), Some("#fcfcfc"));
        assert_eq!(table.len(), 2);
        assert_ne!(declared_colour("std::lego::brick_2x4"), declared_colour("std::lego::plate_6x6"));
    }
}
