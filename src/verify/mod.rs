//! The independent check of a plan: it recomputes support, insertion and tool volumes
//! from the geometry for each action against the parts placed before it, and shares no
//! bookkeeping with the sequencer. Every plan is verified before it is written, and
//! `asmc verify` runs this on any plan file.

pub mod motion;

use crate::diag::{Code, Diagnostic};
use crate::geometry::{self, Geometry, Orientation};
use crate::model::{AssemblyId, GraspId, Model};

/// One placement: the instance, its grasp, and how the assembly sits meanwhile.
#[derive(Clone, Debug, PartialEq)]
pub struct PlannedAction {
    pub instance: usize,
    pub grasp: GraspId,
    pub orientation: Orientation,
    /// A subassembly turned over at the station before it is picked up: how it then sits.
    pub picked: Option<Orientation>,
    /// What the plan says holds it once placed, to be checked (a plan file's `held_by`).
    pub held_by: Option<HeldClaim>,
}

/// A plan's claim of what holds a placed part, by instance indices of its assembly.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct HeldClaim {
    pub fixture: bool,
    pub joints: Vec<usize>,
    pub contact: Vec<usize>,
}

impl From<&crate::sequence::Action> for PlannedAction {
    fn from(a: &crate::sequence::Action) -> PlannedAction {
        PlannedAction {
            instance: a.instance,
            grasp: a.grasp,
            orientation: a.orientation,
            picked: a.picked,
            held_by: None,
        }
    }
}

/// A plan as the verifier sees it: for each built copy of an assembly, its placements in
/// order; a change of orientation between two is a turnover.
pub struct PlanInput {
    pub assemblies: Vec<(AssemblyId, Vec<PlannedAction>)>,
    /// Parts may be placed before parts of earlier steps, if each is listed here as
    /// `(assembly, instance)`.
    pub relax_steps: bool,
    pub crossings: Vec<(AssemblyId, usize)>,
}

impl PlanInput {
    /// The plan `sequence` is, as the verifier sees it: under `relax_steps`, with each part
    /// its order places before a part of an earlier step listed as a crossing.
    pub fn of_sequence(model: &Model, sequence: &crate::sequence::Sequence, relax_steps: bool) -> PlanInput {
        let assemblies =
            sequence.assemblies.iter().map(|a| (a.assembly, a.actions.iter().map(Into::into).collect())).collect();
        let crossings = sequence
            .assemblies
            .iter()
            .flat_map(|a| {
                let order: Vec<usize> = a.actions.iter().map(|x| x.instance).collect();
                crate::sequence::crossings(model, a.assembly, &order)
            })
            .map(|c| (c.assembly, c.instance))
            .collect();
        PlanInput { assemblies, relax_steps, crossings }
    }
}

pub fn verify(model: &Model, geometry: &Geometry, plan: &PlanInput) -> Vec<Diagnostic> {
    let mut out = Vec::new();
    // How each built copy of an assembly is left on its fixture: the orientation of its
    // last placement (upright when it has none).
    let mut ends: std::collections::HashMap<AssemblyId, Vec<Orientation>> = std::collections::HashMap::new();
    for (id, actions) in &plan.assemblies {
        ends.entry(*id).or_default().push(actions.last().map_or(Orientation::ZUp, |a| a.orientation));
    }
    for geo in &geometry.assemblies {
        let assembly = model.assembly(geo.assembly);
        let copies: Vec<&Vec<PlannedAction>> =
            plan.assemblies.iter().filter(|(a, _)| *a == geo.assembly).map(|(_, l)| l).collect();
        if copies.is_empty() {
            out.push(
                Diagnostic::new(
                    Code::PlanInvalid,
                    assembly.span,
                    format!("the plan does not build `{}`", assembly.name),
                )
                .label("never built")
                .help("every assembly and subassembly needs its actions"),
            );
            continue;
        }
        for actions in copies {
            let listed: Vec<usize> =
                plan.crossings.iter().filter(|(a, _)| *a == geo.assembly).map(|(_, i)| *i).collect();
            let how = Copy { actions, crossings: plan.relax_steps.then_some(&listed), ends: &ends };
            verify_assembly(model, geometry, geo.assembly, &how, &mut out);
        }
    }
    out
}

/// A connector in the assembly frame: its kind, origin and +z.
type PlacedConnector = (crate::model::ConnectorKind, nalgebra::Point3<f64>, nalgebra::Vector3<f64>);

/// Every connector of an instance of `kind` placed at `pose`, through subassemblies.
fn connectors_of(
    model: &Model,
    kind: &crate::model::InstanceKind,
    pose: &crate::model::Pose,
    depth: usize,
    out: &mut Vec<PlacedConnector>,
) {
    match kind {
        crate::model::InstanceKind::Part(t) => {
            for c in &model.part_type(*t).connectors {
                let at = pose * c.pose;
                out.push((c.kind, nalgebra::Point3::from(at.translation.vector), at.rotation * nalgebra::Vector3::z()));
            }
        }
        // `check` bounds the nesting; the depth guard keeps a malformed model finite.
        crate::model::InstanceKind::Subassembly(a) if depth < 256 => {
            for inner in &model.assembly(*a).instances {
                connectors_of(model, &inner.kind, &(pose * inner.pose), depth + 1, out);
            }
        }
        crate::model::InstanceKind::Subassembly(_) => {}
    }
}

/// `bounds` reaching down to the studs a part may rest on (and grown as [`grown`]).
fn below(bounds: &crate::model::Aabb) -> crate::model::Aabb {
    let mut reach = grown(bounds);
    reach.min.z = bounds.min.z - geometry::STUD_REACH - 1e-3;
    reach
}

/// `bounds` grown by a millimetre, to find parts whose connectors touch its faces.
fn grown(bounds: &crate::model::Aabb) -> crate::model::Aabb {
    let margin = nalgebra::Vector3::repeat(1e-3);
    crate::model::Aabb { min: bounds.min - margin, max: bounds.max + margin }
}

/// Per part of the whole assembly in the view `geo`, whether something holds it: it stands
/// at the fixture's level for its step, or rests on, overlaps (interlocking) or `joins` a
/// part that is held. Reached from the fixture, part to part.
fn held_in_assembly(
    geo: &geometry::AssemblyGeometry,
    assembly: &crate::model::Assembly,
    joins: &dyn Fn(usize, usize) -> bool,
) -> Vec<bool> {
    let n = geo.parts.len();
    // The fixture's level for each step: the lowest underside of it and the steps before.
    let steps = assembly.steps.len().max(1);
    let mut floor = vec![f64::INFINITY; steps];
    for (instance, part) in assembly.instances.iter().zip(&geo.parts) {
        let k = instance.step.min(steps - 1);
        floor[k] = floor[k].min(part.bounds.min.z);
    }
    for k in 1..steps {
        floor[k] = floor[k].min(floor[k - 1]);
    }
    let mut held: Vec<bool> = assembly
        .instances
        .iter()
        .zip(&geo.parts)
        .map(|(instance, part)| {
            let level = if assembly.interlocking { floor[instance.step.min(steps - 1)] } else { 0.0 };
            (part.bounds.min.z - level).abs() <= 2.0 * geometry::TOLERANCE
        })
        .collect();
    let mut queue: Vec<usize> = (0..n).filter(|&a| held[a]).collect();
    while let Some(a) = queue.pop() {
        let holder = &geo.parts[a];
        for b in geo.index.query(&grown(&holder.bounds)) {
            if held[b] || b == a {
                continue;
            }
            let part = &geo.parts[b];
            let rests = holder.bounds.max.z <= part.bounds.min.z + geometry::TOLERANCE
                && geometry::support_probe(&part.bounds, &part.body).intersects(&holder.body);
            let overlaps = assembly.interlocking && part.body.intersects(&holder.body);
            if rests || overlaps || joins(a, b) {
                held[b] = true;
                queue.push(b);
            }
        }
    }
    held
}

/// One built copy of an assembly as the plan has it, with what the verifier needs of the
/// rest of the plan.
struct Copy<'a> {
    actions: &'a [PlannedAction],
    /// The parts listed as crossing steps, where the plan relaxes them.
    crossings: Option<&'a Vec<usize>>,
    /// How the built copies of each assembly are left on their fixture.
    ends: &'a std::collections::HashMap<AssemblyId, Vec<Orientation>>,
}

fn verify_assembly(model: &Model, geometry: &Geometry, id: AssemblyId, copy: &Copy, out: &mut Vec<Diagnostic>) {
    let Copy { actions, crossings, ends } = *copy;
    let assembly = model.assembly(id);
    let n = assembly.instances.len();
    let mut placed = vec![false; n];
    let mut last_step = 0;
    // An interlocking model's fixture holds it at the lowest underside of the steps so far.
    let floor_of_step = |geo: &geometry::AssemblyGeometry, step: usize| {
        assembly
            .instances
            .iter()
            .zip(&geo.parts)
            .filter(|(other, _)| other.step <= step)
            .map(|(_, p)| p.bounds.min.z)
            .fold(f64::INFINITY, f64::min)
    };
    let mut floors: std::collections::HashMap<(usize, Orientation), f64> = std::collections::HashMap::new();
    let mut held_anyway: std::collections::HashMap<Orientation, Vec<bool>> = std::collections::HashMap::new();
    let station = model.root_cell().is_some_and(|c| c.turnover.is_some());
    let mut sitting: Option<Orientation> = None;
    let mut turned = false;
    let mut first_bottom: Option<f64> = None;
    let connectors: Vec<Vec<PlacedConnector>> = assembly
        .instances
        .iter()
        .map(|instance| {
            let mut list = Vec::new();
            connectors_of(model, &instance.kind, &instance.pose, 0, &mut list);
            list
        })
        .collect();
    // A stud of one in a socket of the other (or a pin, an axle in a hole): same point,
    // opposite axes, kinds that fit. Written apart from the geometry's spatial hash. The
    // answer is the way part `a` moves to make each joint with `b`.
    let joint_ways = |a: usize, b: usize| -> Vec<nalgebra::Vector3<f64>> {
        let mut ways = Vec::new();
        for (ka, pa, za) in &connectors[a] {
            for (kb, pb, zb) in &connectors[b] {
                let fit = (ka.is_male() && ka.fits(*kb)) || (kb.is_male() && kb.fits(*ka));
                if fit && (pa - pb).norm() <= geometry::POSITION_TOLERANCE && za.dot(zb) < -0.98 {
                    ways.push(*za);
                }
            }
        }
        ways
    };
    for PlannedAction { instance: i, grasp, orientation, picked, held_by } in actions {
        let (i, grasp, orientation, picked) = (*i, *grasp, *orientation, *picked);
        let instance = &assembly.instances[i];
        let violation = |message: String, label: &str, help: &str| {
            Diagnostic::new(Code::PlanInvalid, instance.span, message).label(label.to_string()).help(help.to_string())
        };
        let Some(geo) = geometry.view(id, orientation) else {
            out.push(violation(
                format!(
                    "`{}` is placed with `{}` {}, which no joint of it calls for",
                    instance.name,
                    assembly.name,
                    orientation.words()
                ),
                "an orientation asmc does not build in",
                "build it upright, or the way a part's joint goes down",
            ));
            continue;
        };
        if sitting.is_some_and(|s| s != orientation) && !station {
            out.push(violation(
                format!(
                    "`{}` is turned over before `{}` is placed, and the cell has no turnover station",
                    assembly.name, instance.name
                ),
                "placed after a turnover",
                "declare `turnover at (x, y, z)` in the cell, or build in one orientation",
            ));
        }
        turned |= sitting.is_some_and(|s| s != orientation);
        sitting = Some(orientation);
        if let Some(picked) = picked {
            // A subassembly turned over before it is placed: at a station, and the way it
            // goes in.
            let goes_in = Orientation::of_any_placement(&(geo.turn * instance.pose));
            if !matches!(instance.kind, crate::model::InstanceKind::Subassembly(_)) || goes_in != picked {
                out.push(violation(
                    format!(
                        "`{}` is turned {} before it is placed, but it goes in {}",
                        instance.name,
                        picked.words(),
                        goes_in.words()
                    ),
                    "turned the wrong way",
                    "turn it the way it goes in, or not at all",
                ));
            } else if !station {
                out.push(violation(
                    format!(
                        "`{}` is turned over before it is placed, and the cell has no turnover station",
                        instance.name
                    ),
                    "turned over first",
                    "declare `turnover at (x, y, z)` in the cell, or build it the way it goes in",
                ));
            }
        }
        // A subassembly not turned before it is placed goes in as its build left it: the
        // gripper, coming from above, holds it as it sits and cannot turn it over. (One
        // that goes in at a slant is held with the tool tilted; motion decides that.)
        let goes_in = Orientation::of_placement(&(geo.turn * instance.pose));
        if let (None, crate::model::InstanceKind::Subassembly(sub), Some(goes_in)) = (picked, &instance.kind, goes_in) {
            let sits = ends.get(sub).into_iter().flatten().find(|end| **end != goes_in);
            if let Some(sits) = sits {
                out.push(violation(
                    format!(
                        "`{}` is left {} by its build, but goes in {}, and the plan does not turn it",
                        instance.name,
                        sits.words(),
                        goes_in.words()
                    ),
                    "placed another way up than it was built",
                    "turn it over at the station first (`turnover at (x, y, z)` in the cell), or build it the way it goes in",
                ));
            }
        }
        // The way a part moves to make a joint, in the view: it must go down there.
        let turn = geo.turn.rotation;
        let goes_down = |way: &nalgebra::Vector3<f64>| (turn * way).z <= -0.98;
        let pose = geo.turn * instance.pose;
        if placed[i] {
            out.push(violation(
                format!("`{}` is placed twice", instance.name),
                "placed again",
                "each part is placed once",
            ));
            continue;
        }
        if instance.step < last_step && crossings.is_none() {
            out.push(violation(
                format!(
                    "`{}` (step {}) is placed after a part of step {}",
                    instance.name,
                    instance.step + 1,
                    last_step + 1
                ),
                "out of step order",
                "steps are built in order",
            ));
        }
        last_step = last_step.max(instance.step);
        let part = &geo.parts[i];
        let near = |aabb: &crate::model::Aabb| -> Vec<usize> {
            geo.index.query(aabb).into_iter().filter(|&a| placed[a] && a != i).collect()
        };
        // Support, from the bodies themselves.
        let floor = if assembly.interlocking {
            *floors.entry((instance.step, orientation)).or_insert_with(|| floor_of_step(geo, instance.step))
        } else {
            0.0
        };
        // The first part goes on the fixture wherever its underside is; until the assembly
        // is turned over, the fixture holds it there too.
        let first_floor = *first_bottom.get_or_insert(part.bounds.min.z);
        let at = |level: f64| (part.bounds.min.z - level).abs() <= 2.0 * geometry::TOLERANCE;
        let on_base = at(floor) || (assembly.interlocking && !turned && at(first_floor));
        let probe = geometry::support_probe(&part.bounds, &part.body);
        // In an interlocking model, a part the body overlaps is joined to it and holds it.
        let joined = |a: usize| assembly.interlocking && part.body.intersects(&geo.parts[a].body);
        // A part that nothing holds in the whole assembly, alone or with the parts it holds
        // on to (a clip on a bar, a figure in a seat, a brick in an open hole held only by
        // the tile on its studs: what no connector models), is held by contact with a
        // placed part it touches.
        let held = held_anyway
            .entry(orientation)
            .or_insert_with(|| held_in_assembly(geo, assembly, &|a, b| !joint_ways(a, b).is_empty()));
        let held_by_contact_only = || !on_base && !held[i];
        let b = part.bounds;
        let on_studs_of = |a: usize| {
            connectors[a].iter().any(|(kind, position, axis)| {
                let (p, up) = (geo.turn * position, (turn * axis).z);
                *kind == crate::model::ConnectorKind::Stud
                    && up >= 0.98
                    && p.x >= b.min.x - geometry::STUD_RADIUS
                    && p.x <= b.max.x + geometry::STUD_RADIUS
                    && p.y >= b.min.y - geometry::STUD_RADIUS
                    && p.y <= b.max.y + geometry::STUD_RADIUS
                    && p.z >= b.min.z - geometry::STUD_REACH
                    && p.z <= b.min.z + 2.0 * geometry::TOLERANCE
            })
        };
        let touches = |a: usize| on_studs_of(a) || part.body.within(&geo.parts[a].body, geometry::CONTACT_GAP);
        let supported = on_base
            || near(&probe.aabb).into_iter().any(|a| {
                geo.parts[a].bounds.max.z <= part.bounds.min.z + geometry::TOLERANCE
                    && probe.intersects(&geo.parts[a].body)
            })
            || near(&part.bounds).into_iter().any(joined)
            || near(&grown(&part.bounds)).into_iter().any(|a| joint_ways(i, a).iter().any(goes_down))
            || held_by_contact_only() && near(&below(&part.bounds)).into_iter().any(touches);
        for a in near(&grown(&part.bounds)) {
            // A pin open at both ends joins either way: one way down is enough.
            let ways = joint_ways(i, a);
            if let Some(&way) = ways.first().filter(|_| !ways.iter().any(goes_down)) {
                out.push(
                    violation(
                        format!(
                            "`{}` joins `{}`, already placed, by moving {}: the tool inserts it from above",
                            instance.name,
                            assembly.instances[a].name,
                            crate::geometry::direction_words(&(turn * way))
                        ),
                        "a joint the tool cannot make",
                        "place it before the part it joins this way",
                    )
                    .with_secondary(assembly.instances[a].span, "already placed"),
                );
            }
        }
        if let Some(claim) = held_by {
            let first = !placed.contains(&true);
            let mut wrong: Vec<String> = Vec::new();
            if claim.fixture && !(on_base || first) {
                wrong.push("stands on the fixture".to_string());
            }
            for &j in &claim.joints {
                if !placed[j] || !joint_ways(i, j).iter().any(goes_down) {
                    wrong.push(format!("joins `{}`", assembly.instances[j].name));
                }
            }
            for &c in &claim.contact {
                let rests = probe.intersects(&geo.parts[c].body) || joined(c) || (held_by_contact_only() && touches(c));
                if !placed[c] || !rests {
                    wrong.push(format!("rests on `{}`", assembly.instances[c].name));
                }
            }
            if !wrong.is_empty() {
                out.push(violation(
                    format!("the plan says `{}` {}, and it does not", instance.name, wrong.join(" and ")),
                    "held otherwise",
                    "compile the file again: `held_by` lists only what holds the part when it is placed",
                ));
            }
        }
        if !supported {
            out.push(violation(
                format!("`{}` is placed with nothing under it", instance.name),
                "unsupported when placed",
                "a part it rests on must be placed first",
            ));
        }
        for a in near(&part.sweep.aabb) {
            if !joined(a) && part.sweep.intersects(&geo.parts[a].body) {
                out.push(
                    violation(
                        format!(
                            "`{}` is lowered through `{}`, already placed",
                            instance.name, assembly.instances[a].name
                        ),
                        "collides while inserted",
                        "place it before the part above it",
                    )
                    .with_secondary(assembly.instances[a].span, "already placed"),
                );
            }
        }
        let local = part.local_bounds;
        // The grasp must be one the cell offers, for this kind of part.
        let offered = model.root_cell().is_some_and(|cell| cell.grasps.contains(&grasp));
        let applies = match (&model.grasp(grasp).parts, &instance.kind) {
            (Some(parts), crate::model::InstanceKind::Part(t)) => parts.contains(t),
            _ => true,
        };
        if !offered || !applies {
            out.push(violation(
                format!(
                    "`{}` is held with `{}`, which {}",
                    instance.name,
                    model.grasp(grasp).name,
                    if offered { "does not apply to its part type" } else { "the cell does not offer" }
                ),
                "grasp not available",
                "use one of the cell's grasps",
            ));
        }
        let from_above = assembly.interlocking || orientation != Orientation::ZUp;
        let (grasp_bounds, grasp_pose) = geometry::grasp_frame(from_above, &local, &pose);
        match geometry::grasp_option(model, grasp, &grasp_bounds, &grasp_pose) {
            Err(reason) => out.push(violation(
                format!("`{}` cannot be held with `{}`: {}", instance.name, model.grasp(grasp).name, reason.describe()),
                "impossible grasp",
                "choose another grasp",
            )),
            Ok(option) => {
                if option.volume.aabb.min.z < -geometry::TOLERANCE {
                    out.push(violation(
                        format!(
                            "the tool holding `{}` with `{}` reaches below the build surface",
                            instance.name,
                            model.grasp(grasp).name
                        ),
                        "tool hits the surface",
                        "choose another grasp",
                    ));
                }
                for (name, obstacle) in &geo.obstacles {
                    if obstacle.intersects(&option.volume) {
                        out.push(violation(
                            format!(
                                "the tool holding `{}` with `{}` hits the cell's `{name}`",
                                instance.name,
                                model.grasp(grasp).name
                            ),
                            "tool hits a fixture",
                            "choose another grasp",
                        ));
                    }
                }
                for a in near(&option.volume.aabb) {
                    if option.volume.intersects(&geo.parts[a].body) {
                        out.push(
                            violation(
                                format!(
                                    "the tool holding `{}` with `{}` hits `{}`, already placed",
                                    instance.name,
                                    model.grasp(grasp).name,
                                    assembly.instances[a].name
                                ),
                                "tool collides",
                                "place it earlier, or use another grasp",
                            )
                            .with_secondary(assembly.instances[a].span, "already placed"),
                        );
                    }
                }
            }
        }
        placed[i] = true;
    }
    // With relaxed steps, every part placed while a part of an earlier step was still to
    // come must be listed as a crossing, and nothing else may be.
    if let Some(listed) = crossings {
        let mut later_min = usize::MAX;
        let mut found = Vec::new();
        for &PlannedAction { instance: i, .. } in actions.iter().rev() {
            if later_min < assembly.instances[i].step {
                found.push(i);
            }
            later_min = later_min.min(assembly.instances[i].step);
        }
        for &i in &found {
            if !listed.contains(&i) {
                let instance = &assembly.instances[i];
                out.push(
                    Diagnostic::new(
                        Code::PlanInvalid,
                        instance.span,
                        format!(
                            "`{}` is placed before a part of an earlier step, but the plan does not list the crossing",
                            instance.name
                        ),
                    )
                    .label("unlisted step crossing")
                    .help("list it in `crossings`, or keep the step order"),
                );
            }
        }
        for &i in listed {
            if !found.contains(&i) {
                let instance = &assembly.instances[i];
                out.push(
                    Diagnostic::new(
                        Code::PlanInvalid,
                        instance.span,
                        format!("the plan lists `{}` as a step crossing, but it is not one", instance.name),
                    )
                    .label("listed crossing that does not happen")
                    .help("remove it from `crossings`"),
                );
            }
        }
    }
    let position: Vec<Option<usize>> = {
        let mut pos = vec![None; n];
        for (k, &PlannedAction { instance: i, .. }) in actions.iter().enumerate() {
            pos[i].get_or_insert(k);
        }
        pos
    };
    for constraint in &assembly.before {
        if let (Some(a), Some(b)) = (position[constraint.first], position[constraint.then])
            && a > b
        {
            let (first, then) = (&assembly.instances[constraint.first], &assembly.instances[constraint.then]);
            out.push(
                Diagnostic::new(
                    Code::PlanInvalid,
                    constraint.span,
                    format!("`{}` is placed after `{}`", first.name, then.name),
                )
                .label("this constraint is broken")
                .help(format!("place `{}` first", first.name)),
            );
        }
    }
    for (i, instance) in assembly.instances.iter().enumerate() {
        if !placed[i] {
            out.push(
                Diagnostic::new(Code::PlanInvalid, instance.span, format!("the plan never places `{}`", instance.name))
                    .label("missing from the plan")
                    .help("every part is placed exactly once"),
            );
        }
    }
}
