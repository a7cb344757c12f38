//! The plan document (`asmc compile`, `--emit plan`), its text form (`--emit plan-text`),
//! and reading a plan file back for `asmc verify`.

use serde::{Deserialize, Serialize};
use std::fmt::Write;

use super::model_json::PoseDoc;
use crate::diag::{Code, Diagnostic};
use crate::geometry::{Geometry, Orientation};
use crate::model::{AssemblyId, ConnectorSource, InstanceKind, Model};
use crate::sequence::Sequence;
use crate::source::{SourceMap, Span};
use crate::verify::PlanInput;

#[derive(Serialize, Deserialize)]
pub struct PlanDoc {
    pub format: String,
    pub version: u32,
    pub source: String,
    /// `cell_T_assembly` of the root assembly.
    #[serde(default)]
    pub assembly_pose: Option<PoseDoc>,
    pub actions: Vec<ActionDoc>,
    /// With `relax_steps`: parts placed before a part of an earlier step.
    #[serde(default)]
    pub crossings: Vec<CrossingDoc>,
    /// The subassemblies asmc formed of parts that hang (`hanging group`, W0806), in the
    /// order it formed them: `asmc verify` forms them again before it checks the actions.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub formed: Vec<FormedDoc>,
    #[serde(default)]
    pub stats: Option<StatsDoc>,
}

#[derive(Serialize, Deserialize)]
pub struct FormedDoc {
    /// The assembly whose parts it took.
    pub assembly: String,
    /// The new subassembly's name, which the actions that build it name.
    pub subassembly: String,
    /// Its parts, by their names in `assembly`.
    pub parts: Vec<String>,
    /// `assembly_T_subassembly`: where the subassembly's frame lies, on its lowest
    /// underside.
    pub pose: PoseDoc,
}

impl FormedDoc {
    /// What the model records of a formed subassembly, written down.
    pub fn new(model: &Model, formed: &crate::model::Formed) -> FormedDoc {
        FormedDoc {
            assembly: model.assembly(formed.parent).name.clone(),
            subassembly: model.assembly(formed.subassembly).name.clone(),
            parts: model.assembly(formed.subassembly).instances.iter().map(|i| i.name.clone()).collect(),
            pose: PoseDoc::new(&formed.pose),
        }
    }
}

#[derive(Serialize, Deserialize)]
pub struct CrossingDoc {
    pub assembly: String,
    /// As in `actions[].part`.
    pub part: String,
    /// The part's own 1-based step.
    pub step: usize,
    /// The earliest (1-based) earlier step not yet finished when it was placed.
    pub before_step: usize,
}

#[derive(Serialize, Deserialize)]
pub struct ActionDoc {
    pub index: usize,
    /// `part`, `subassembly` (placing a whole subassembly), or `turn_over` (the assembly
    /// is set on the cell's turnover station and taken back in `orientation`).
    pub kind: String,
    /// The (sub)assembly this action builds.
    pub assembly: String,
    /// How `assembly` sits on its fixture during this action (after it, for a
    /// `turn_over`): which of its axes points up, `+z up` as drawn.
    #[serde(default = "upright")]
    pub orientation: String,
    /// `fixture_T_assembly` when the assembly is turned: the frame `grasp_pose` and
    /// `approach` are in is the fixture's, where the assembly frame lies upright.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub turn: Option<PoseDoc>,
    /// Unique in the plan: parts of a placed subassembly are `placement.part`. Empty for
    /// a `turn_over`, as are `part_type` and `grasp`.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub part: String,
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub part_type: String,
    /// 1-based step of `assembly` (for a `turn_over`, of the part placed next).
    pub step: usize,
    #[serde(default)]
    pub step_name: Option<String>,
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub grasp: String,
    #[serde(default)]
    pub fallback: bool,
    pub source: SourceDoc,
    /// `fixture_T_tcp` at the placed pose: in the frame of `assembly` when it is upright.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub grasp_pose: Option<PoseDoc>,
    /// Distance between the fingers, metres (0 for a press).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub opening: Option<f64>,
    /// Direction the part moves while placed, in the frame of `grasp_pose`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub approach: Option<[f64; 3]>,
    /// The arm's motion for this action (absent with `--no-motion`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub trajectory: Option<TrajectoryDoc>,
    /// How much work the motion planner did for it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub planning: Option<PlanningDoc>,
    /// What holds the placed part or subassembly once it is in (absent for a `turn_over`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub held_by: Option<HeldByDoc>,
}

/// What holds a part where it is placed, among what is there before it.
#[derive(Serialize, Deserialize, Default, PartialEq, Debug)]
pub struct HeldByDoc {
    /// It stands on its assembly's fixture.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub fixture: bool,
    /// Parts already placed that it joins by connectors, making the joint moving down.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub joints: Vec<String>,
    /// Parts already placed that it rests on or presses into without a modelled joint:
    /// held by contact.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub contact: Vec<String>,
}

impl HeldByDoc {
    /// Held by contact alone: no joint, and not on the fixture.
    pub fn contact_only(&self) -> bool {
        !self.fixture && self.joints.is_empty() && !self.contact.is_empty()
    }
}

/// The shape of a ROS `trajectory_msgs/JointTrajectory`.
#[derive(Serialize, Deserialize)]
pub struct TrajectoryDoc {
    pub joint_names: Vec<String>,
    pub points: Vec<TrajectoryPointDoc>,
    /// When the gripper closes on the part and opens again, at points of `points`.
    #[serde(default)]
    pub gripper: Vec<GripperEventDoc>,
}

#[derive(Serialize, Deserialize)]
pub struct GripperEventDoc {
    /// Index into `points`: the arm is at rest there.
    pub point: usize,
    pub time_from_start: f64,
    /// `"close"` (grasp the part) or `"open"` (release it).
    pub command: String,
}

#[derive(Serialize, Deserialize)]
pub struct TrajectoryPointDoc {
    pub positions: Vec<f64>,
    pub velocities: Vec<f64>,
    /// Seconds from the start of this action.
    pub time_from_start: f64,
}

#[derive(Serialize, Deserialize)]
pub struct PlanningDoc {
    /// RRT-Connect iterations.
    pub iterations: u64,
    /// Configurations checked for collision (IK, Cartesian steps and RRT edges).
    pub collision_checks: u64,
}

fn upright() -> String {
    Orientation::ZUp.name().to_string()
}

impl ActionDoc {
    /// Whether the action turns the assembly over rather than placing something.
    pub fn is_turnover(&self) -> bool {
        self.kind == "turn_over"
    }
}

/// Puts each placement's trajectory into the plan document (placements in the same
/// order; turnovers have none).
pub fn add_motions(doc: &mut PlanDoc, motions: &crate::motion::Motions) {
    for (action, motion) in doc.actions.iter_mut().filter(|a| !a.is_turnover()).zip(&motions.actions) {
        action.trajectory = Some(TrajectoryDoc {
            joint_names: motions.joint_names.clone(),
            points: motion
                .points
                .iter()
                .map(|p| TrajectoryPointDoc {
                    positions: p.positions.iter().map(|v| round(*v)).collect(),
                    velocities: p.velocities.iter().map(|v| round(*v)).collect(),
                    time_from_start: round(p.time),
                })
                .collect(),
            gripper: motion
                .phases
                .iter()
                .filter_map(|(at, phase)| {
                    let command = match phase {
                        crate::motion::Phase::Empty => return None,
                        crate::motion::Phase::Holding => "close",
                        crate::motion::Phase::Released => "open",
                    };
                    let time_from_start = round(motion.points.get(*at).map_or(0.0, |p| p.time));
                    Some(GripperEventDoc { point: *at, time_from_start, command: command.to_string() })
                })
                .collect(),
        });
        action.planning =
            Some(PlanningDoc { iterations: motion.iterations, collision_checks: motion.collision_checks });
    }
}

#[derive(Serialize, Deserialize)]
pub struct SourceDoc {
    pub file: String,
    pub line: usize,
    /// For an action inside a subassembly: the placements that lead to it, outermost
    /// first (for an LDraw submodel, the chain of type-1 lines that reference it).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub via: Vec<SourceLine>,
}

#[derive(Clone, Serialize, Deserialize)]
pub struct SourceLine {
    pub file: String,
    pub line: usize,
}

#[derive(Serialize, Deserialize)]
pub struct StatsDoc {
    pub parts: usize,
    pub fallbacks: usize,
    /// Whether the number of fallbacks, then the total grasp cost, is proved minimal.
    pub optimal: bool,
    pub sequencer: String,
    /// The search budget ran out; the plan is the best found.
    pub budget_exhausted: bool,
    /// Search nodes expanded.
    pub nodes: u64,
    /// Tool travel, metres: distances between consecutive placements' centres, summed
    /// over the assemblies.
    #[serde(default)]
    pub travel: f64,
    /// `turn_over` actions.
    #[serde(default)]
    pub turnovers: usize,
    /// Placements held by contact alone (`held_by` has only `contact`).
    #[serde(default)]
    pub held_by_contact: usize,
    /// The connections between parts (a stud in a socket, a pin or an axle in a hole),
    /// each once, by where their connectors came from.
    #[serde(default)]
    pub connections: ConnectionsDoc,
}

/// Connections counted by the source of their two connectors: both declared in `.asm`,
/// both from the Shadow Library, both inferred from LDraw primitives, or one and another.
#[derive(Serialize, Deserialize, Default, Debug, PartialEq, Eq)]
pub struct ConnectionsDoc {
    pub declared: usize,
    pub shadow: usize,
    pub inferred: usize,
    pub mixed: usize,
}

impl ConnectionsDoc {
    /// Every connection of each assembly of `geometry` (its first view: the others are the
    /// same parts turned), counted from its male side.
    pub fn count(geometry: &Geometry) -> ConnectionsDoc {
        let mut out = ConnectionsDoc::default();
        let mut seen = std::collections::HashSet::new();
        for assembly in geometry.assemblies.iter().filter(|a| seen.insert(a.assembly)) {
            for join in assembly.parts.iter().flat_map(|p| &p.joins).filter(|j| j.kind.is_male()) {
                let slot = match join.sources {
                    [a, b] if a != b => &mut out.mixed,
                    [ConnectorSource::Declared, _] => &mut out.declared,
                    [ConnectorSource::Shadow, _] => &mut out.shadow,
                    [ConnectorSource::Inferred, _] => &mut out.inferred,
                };
                *slot += 1;
            }
        }
        out
    }
}

fn round(v: f64) -> f64 {
    let r = (v * 1e9).round() / 1e9;
    if r == 0.0 { 0.0 } else { r }
}

pub fn plan_doc(model: &Model, geometry: &Geometry, sequence: &Sequence, sources: &SourceMap, source: &str) -> PlanDoc {
    let mut actions = Vec::new();
    let mut crossings = Vec::new();
    let root = model.root.expect("a plan has a root");
    flatten(model, geometry, sequence, sources, root, "", &[], &mut actions, &mut crossings);
    PlanDoc {
        format: "asmc-plan".to_string(),
        version: 1,
        source: source.to_string(),
        assembly_pose: model.assembly(root).placement.map(|(_, pose)| PoseDoc::new(&pose)),
        stats: Some(StatsDoc {
            parts: actions.iter().filter(|a| !a.is_turnover()).count(),
            turnovers: actions.iter().filter(|a| a.is_turnover()).count(),
            fallbacks: actions.iter().filter(|a| a.fallback).count(),
            optimal: sequence.optimal,
            sequencer: sequence.sequencer.to_string(),
            budget_exhausted: sequence.budget_exhausted,
            nodes: sequence.nodes,
            travel: round(sequence.travel),
            held_by_contact: actions.iter().filter(|a| a.held_by.as_ref().is_some_and(HeldByDoc::contact_only)).count(),
            connections: ConnectionsDoc::count(geometry),
        }),
        actions,
        crossings,
        formed: model.formed.iter().map(|f| FormedDoc::new(model, f)).collect(),
    }
}

#[allow(clippy::too_many_arguments)]
fn flatten(
    model: &Model,
    geometry: &Geometry,
    sequence: &Sequence,
    sources: &SourceMap,
    id: AssemblyId,
    prefix: &str,
    via: &[SourceLine],
    out: &mut Vec<ActionDoc>,
    crossings: &mut Vec<CrossingDoc>,
) {
    let Some(plan) = sequence.get(id) else { return };
    let assembly = model.assembly(id);
    let order: Vec<usize> = plan.actions.iter().map(|a| a.instance).collect();
    for c in crate::sequence::crossings(model, id, &order) {
        crossings.push(CrossingDoc {
            assembly: assembly.name.clone(),
            part: format!("{prefix}{}", assembly.instances[c.instance].name),
            step: c.step + 1,
            before_step: c.before_step + 1,
        });
    }
    let mut orientation = plan.actions.first().map_or(Orientation::ZUp, |a| a.orientation);
    let mut placed = vec![false; assembly.instances.len()];
    // Where the first part went on the fixture: the fixture holds the assembly there until
    // it is turned over (an interlocking model started at another level).
    let mut first_floor: Option<f64> = None;
    let mut turned = false;
    for action in &plan.actions {
        let instance = &assembly.instances[action.instance];
        let name = format!("{prefix}{}", instance.name);
        let Some(geo) = geometry.view(id, action.orientation) else { continue };
        let turn = (action.orientation != Orientation::ZUp).then(|| PoseDoc::new(&geo.turn));
        if action.orientation != orientation {
            orientation = action.orientation;
            turned = true;
            out.push(ActionDoc {
                index: out.len(),
                kind: "turn_over".to_string(),
                assembly: assembly.name.clone(),
                orientation: orientation.name().to_string(),
                turn: turn.clone(),
                part: String::new(),
                part_type: String::new(),
                step: instance.step + 1,
                step_name: assembly.steps.get(instance.step).and_then(|s| s.name.clone()),
                grasp: String::new(),
                fallback: false,
                source: SourceDoc {
                    file: sources.get(assembly.span.file).path.display().to_string(),
                    line: sources.line_number(assembly.span),
                    via: via.to_vec(),
                },
                grasp_pose: None,
                opening: None,
                approach: None,
                trajectory: None,
                planning: None,
                held_by: None,
            });
        }
        let here = SourceLine {
            file: sources.get(instance.span.file).path.display().to_string(),
            line: sources.line_number(instance.span),
        };
        let (kind, part_type) = match instance.kind {
            InstanceKind::Part(t) => ("part", model.part_type(t).name.clone()),
            InstanceKind::Subassembly(s) => {
                let mut inner = via.to_vec();
                inner.push(here.clone());
                flatten(model, geometry, sequence, sources, s, &format!("{name}."), &inner, out, crossings);
                // Turned over at the station before it is picked up: a turnover of the
                // subassembly, named by its instance.
                if let Some(picked) = action.picked {
                    let sub = model.assembly(s);
                    out.push(ActionDoc {
                        index: out.len(),
                        kind: "turn_over".to_string(),
                        assembly: sub.name.clone(),
                        orientation: picked.name().to_string(),
                        turn: geometry.view(s, picked).map(|g| PoseDoc::new(&g.turn)),
                        part: name.clone(),
                        part_type: String::new(),
                        step: instance.step + 1,
                        step_name: assembly.steps.get(instance.step).and_then(|st| st.name.clone()),
                        grasp: String::new(),
                        fallback: false,
                        source: SourceDoc { file: here.file.clone(), line: here.line, via: via.to_vec() },
                        grasp_pose: None,
                        opening: None,
                        approach: None,
                        trajectory: None,
                        planning: None,
                        held_by: None,
                    });
                }
                ("subassembly", model.assembly(s).name.clone())
            }
        };
        let part = &geo.parts[action.instance];
        let floor = *first_floor.get_or_insert(part.bounds.min.z);
        let on_first_floor =
            assembly.interlocking && !turned && (part.bounds.min.z - floor).abs() <= 2.0 * crate::geometry::TOLERANCE;
        let option = &part.grasps[action.option];
        out.push(ActionDoc {
            index: out.len(),
            kind: kind.to_string(),
            assembly: assembly.name.clone(),
            orientation: action.orientation.name().to_string(),
            turn,
            part: name,
            part_type,
            step: instance.step + 1,
            step_name: assembly.steps.get(instance.step).and_then(|s| s.name.clone()),
            grasp: model.grasp(action.grasp).name.clone(),
            fallback: action.fallback,
            source: SourceDoc { file: here.file, line: here.line, via: via.to_vec() },
            grasp_pose: Some(PoseDoc::new(&option.tcp)),
            opening: Some(round(option.opening)),
            approach: Some([round(option.approach.x), round(option.approach.y), round(option.approach.z)]),
            trajectory: None,
            planning: None,
            held_by: Some(held_by(part, &placed, on_first_floor, |k| {
                format!("{prefix}{}", assembly.instances[k].name)
            })),
        });
        placed[action.instance] = true;
    }
}

/// What holds `part` among the parts `placed` so far: the fixture (it stands on it, is
/// the first part, or stands where the first did, `on_first_floor`), joints it makes
/// moving down, and contact with the rest of its supporters.
fn held_by(
    part: &crate::geometry::Placed,
    placed: &[bool],
    on_first_floor: bool,
    name: impl Fn(usize) -> String,
) -> HeldByDoc {
    let mut joints: Vec<usize> =
        part.joins.iter().filter(|j| j.goes_down() && placed[j.other]).map(|j| j.other).collect();
    joints.sort_unstable();
    joints.dedup();
    let contact: Vec<usize> =
        part.supporters.iter().copied().filter(|&a| placed[a] && joints.binary_search(&a).is_err()).collect();
    HeldByDoc {
        fixture: part.on_base || on_first_floor || !placed.contains(&true),
        joints: joints.into_iter().map(&name).collect(),
        contact: contact.into_iter().map(&name).collect(),
    }
}

/// The instructions' own statements in build order, each ending with the index of its
/// grasp in the cell's list, as the reference design printed them.
pub fn plan_text(model: &Model, doc: &PlanDoc, sources: &SourceMap, cell_grasps: &[String]) -> String {
    let mut out = String::new();
    let mut current: Option<(String, usize)> = None;
    for action in &doc.actions {
        if action.is_turnover() {
            let _ = writeln!(out, "// turn {} over: {}", action.assembly, action.orientation);
            continue;
        }
        let key = (action.assembly.clone(), action.step);
        if current.as_ref() != Some(&key) {
            let name = action.step_name.as_ref().map(|n| format!(" \"{n}\"")).unwrap_or_default();
            let _ = writeln!(out, "// {} step {}{name}", action.assembly, action.step);
            current = Some(key);
        }
        let statement =
            find_statement(model, sources, action).unwrap_or_else(|| format!("{}: {}", action.part, action.part_type));
        let index = cell_grasps.iter().position(|g| *g == action.grasp).unwrap_or(0);
        let _ = writeln!(out, "{statement} {index}");
    }
    out
}

fn find_statement(model: &Model, sources: &SourceMap, action: &ActionDoc) -> Option<String> {
    let assembly = model.assemblies.iter().find(|a| a.name == action.assembly)?;
    let local = action.part.rsplit('.').next()?;
    let instance = assembly.instances.iter().find(|i| i.name == local)?;
    let text = sources.text(instance.span).split_whitespace().collect::<Vec<_>>().join(" ");
    Some(if action.part != local { text.replacen(local, &action.part, 1) } else { text })
}

/// The verifier's findings on a plan document, as it would be written or was read: the
/// names it uses resolved against `model` (a name that matches nothing is an E0802),
/// then every placement re-checked.
pub fn verify_doc(model: &Model, geometry: &Geometry, doc: &PlanDoc) -> Vec<Diagnostic> {
    match plan_input(model, doc) {
        Ok(input) => crate::verify::verify(model, geometry, &input),
        Err(errors) => errors,
    }
}

/// A plan file's actions as the verifier's input; each name that matches nothing in the
/// model is an E0802, at the assembly it names (or the root).
pub fn plan_input(model: &Model, doc: &PlanDoc) -> Result<PlanInput, Vec<Diagnostic>> {
    let root_span = model
        .root
        .or((!model.assemblies.is_empty()).then_some(AssemblyId(0)))
        .map(|r| model.assembly(r).span)
        .unwrap_or(Span { file: crate::source::FileId(0), start: 0, end: 0 });
    let stale = |span: Span, message: String| {
        Diagnostic::new(Code::PlanInvalid, span, message)
            .label("the assembly the plan is for")
            .help("the plan does not match this file: compile the file again, or give the plan it was made from")
    };
    // (assembly, copy prefix such as `west.`, its actions)
    type Copy = (AssemblyId, String, Vec<crate::verify::PlannedAction>);
    let mut assemblies: Vec<Copy> = Vec::new();
    let mut errors = Vec::new();
    // The orientation each built copy's next placement is in (by assembly and copy
    // prefix), after the turnovers so far; a `turn_over` names only the assembly, and
    // turns the copy whose placement comes next.
    let mut turned: std::collections::HashMap<(String, String), Orientation> = std::collections::HashMap::new();
    let mut pending: std::collections::HashMap<String, Orientation> = std::collections::HashMap::new();
    // Subassemblies (by their path) turned over before they are placed, and how.
    let mut picked: std::collections::HashMap<String, Orientation> = std::collections::HashMap::new();
    for action in &doc.actions {
        let Some(orientation) = Orientation::from_name(&action.orientation) else {
            errors.push(stale(
                root_span,
                format!(
                    "action {} of the plan has the orientation `{}`, which is none of `+z up`, `-z up`, `+x up`, `-x up`, `+y up`, `-y up`",
                    action.index, action.orientation
                ),
            ));
            continue;
        };
        if action.is_turnover() {
            // One that names a part turns that subassembly over before it is placed.
            if action.part.is_empty() {
                pending.insert(action.assembly.clone(), orientation);
            } else {
                picked.insert(action.part.clone(), orientation);
            }
            continue;
        }
        let local = action.part.rsplit('.').next().unwrap_or(&action.part);
        let copy = action.part[..action.part.len() - local.len()].to_string();
        let key = (action.assembly.clone(), copy.clone());
        if let Some(turn) = pending.remove(&action.assembly) {
            turned.insert(key.clone(), turn);
        }
        let expected = *turned.entry(key).or_insert(orientation);
        if expected != orientation {
            errors.push(stale(
                root_span,
                format!(
                    "action {} of the plan places `{}` with `{}` {}, but no `turn_over` before it turns it from {}",
                    action.index,
                    action.part,
                    action.assembly,
                    orientation.name(),
                    expected.name()
                ),
            ));
            continue;
        }
        let Some(id) = model.assemblies.iter().position(|a| a.name == action.assembly).map(|i| AssemblyId(i as u32))
        else {
            errors.push(stale(
                root_span,
                format!("action {} of the plan names no assembly of this file: `{}`", action.index, action.assembly),
            ));
            continue;
        };
        let Some(instance) = model.assembly(id).instances.iter().position(|i| i.name == local) else {
            let span = model.assembly(id).span;
            errors.push(stale(
                span,
                format!(
                    "action {} of the plan names `{local}`, which `{}` has no part of",
                    action.index, action.assembly
                ),
            ));
            continue;
        };
        let Some(grasp) =
            model.grasps.iter().position(|g| g.name == action.grasp).map(|g| crate::model::GraspId(g as u32))
        else {
            let span = model.assembly(id).span;
            errors.push(stale(
                span,
                format!(
                    "action {} of the plan holds `{}` with `{}`, which is no grasp of this file",
                    action.index, action.part, action.grasp
                ),
            ));
            continue;
        };
        let held_by = match &action.held_by {
            None => None,
            Some(claim) => {
                let mut resolve = |names: &[String]| -> Vec<usize> {
                    let mut out = Vec::new();
                    for name in names {
                        let local = name.strip_prefix(copy.as_str()).filter(|l| !l.contains('.'));
                        match local.and_then(|l| model.assembly(id).instances.iter().position(|i| i.name == l)) {
                            Some(k) => out.push(k),
                            None => errors.push(stale(
                                model.assembly(id).span,
                                format!(
                                    "action {} of the plan says `{name}` holds `{}`, and `{}` has no such part",
                                    action.index, action.part, action.assembly
                                ),
                            )),
                        }
                    }
                    out
                };
                let joints = resolve(&claim.joints);
                let contact = resolve(&claim.contact);
                Some(crate::verify::HeldClaim { fixture: claim.fixture, joints, contact })
            }
        };
        let planned =
            crate::verify::PlannedAction { instance, grasp, orientation, picked: picked.remove(&action.part), held_by };
        match assemblies.iter_mut().find(|(a, c, _)| *a == id && *c == copy) {
            Some((_, _, list)) => list.push(planned),
            None => assemblies.push((id, copy, vec![planned])),
        }
    }
    if !errors.is_empty() {
        return Err(errors);
    }
    let mut crossings = Vec::new();
    for c in &doc.crossings {
        let id = model.assemblies.iter().position(|a| a.name == c.assembly).map(|i| AssemblyId(i as u32));
        let local = c.part.rsplit('.').next().unwrap_or(&c.part);
        match id.and_then(|id| model.assembly(id).instances.iter().position(|i| i.name == local).map(|i| (id, i))) {
            Some(found) => crossings.push(found),
            None => errors.push(stale(
                root_span,
                format!("the plan lets `{}` of `{}` cross a step, and this file has no such part", c.part, c.assembly),
            )),
        }
    }
    if !errors.is_empty() {
        return Err(errors);
    }
    Ok(PlanInput {
        assemblies: assemblies.into_iter().map(|(a, _, list)| (a, list)).collect(),
        relax_steps: !doc.crossings.is_empty(),
        crossings,
    })
}

/// A plan file as a sequence, for drawing: each action's option is looked up by grasp.
/// Only the first copy of each subassembly is kept (copies are built alike).
pub fn sequence_from_doc(model: &Model, doc: &PlanDoc) -> Result<Sequence, Vec<Diagnostic>> {
    let input = plan_input(model, doc)?;
    let mut assemblies: Vec<crate::sequence::AssemblyPlan> = Vec::new();
    for (assembly, actions) in input.assemblies {
        if assemblies.iter().any(|a| a.assembly == assembly) {
            continue;
        }
        let actions = actions
            .into_iter()
            .map(|a| crate::sequence::Action {
                instance: a.instance,
                option: usize::MAX,
                grasp: a.grasp,
                fallback: model.grasp(a.grasp).fallback,
                orientation: a.orientation,
                picked: a.picked,
            })
            .collect();
        assemblies.push(crate::sequence::AssemblyPlan { assembly, actions });
    }
    Ok(Sequence {
        assemblies,
        infeasible: Vec::new(),
        sequencer: "file",
        optimal: false,
        budget_exhausted: false,
        nodes: 0,
        travel: 0.0,
        turnovers: 0,
    })
}
