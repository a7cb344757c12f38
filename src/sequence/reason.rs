//! Why a step cannot be built, as data: each part of an unbuildable step carries the
//! [`Obstruction`]s that stand in its way, and [`Infeasible::to_diagnostic`] is the one
//! place that words them and picks the help. Deciding the help from the variants (not from
//! the sentences) means rewording a message cannot change the advice.

use super::{Infeasible, Unbuildable};
use crate::diag::{Code, Diagnostic};
use crate::geometry::{Dropped, Orientation};
use crate::model::{Assembly, GraspId, Model};

/// What stands in the way of one part. Parts are instance indices of the step's assembly.
#[derive(Clone, Debug, PartialEq)]
pub enum Obstruction {
    /// An order between this part and a part of another step that the steps contradict:
    /// `first` must come before `then`, and `other` is the one in the other step.
    /// `first_hangs`: `first` (of a later step) hangs under what it joins, so no order of
    /// the steps lets it go in from above.
    AcrossSteps { order: Order, first: usize, then: usize, other: OtherStep, first_hangs: bool },
    /// Every part it could rest on comes in a later step.
    RestsOnLaterSteps,
    /// No grasp is left: these hit parts earlier steps placed (each grasp with every part
    /// it hits), the rest can never hold it (geometry or reach).
    NoGrasp { hits_earlier: Vec<(GraspId, Vec<usize>)>, dropped: Vec<(GraspId, Dropped)> },
    /// Within the conflicting set: this grasp hits these parts if they are placed first.
    GraspHitsIfFirst { grasp: GraspId, parts: Vec<usize> },
    /// It must come after these parts of the set.
    MustFollow { parts: Vec<usize> },
    /// It rests on one of these parts of the set, none placed yet.
    RestsOn { parts: Vec<usize> },
    /// Nothing holds it but joints the tool, coming from above, cannot make: with each
    /// partner, the way this part would move to join it ("up", "sideways, along +x").
    OnlyJoins { joins: Vec<(usize, String)> },
    /// It joins these parts of the set sideways: the tool, coming from above, can make the
    /// joint in neither order.
    JoinsAgainstTheTool { joins: Vec<(usize, String)> },
    /// None of the above alone: it is part of a set that cannot all be placed.
    DependsOnOthers,
}

/// Where an order between two parts comes from.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Order {
    /// `first` cannot be lowered into place once `then` is there.
    Blocks,
    /// The file says `first before then`.
    Before,
}

/// Which way the other part of an [`Obstruction::AcrossSteps`] lies.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum OtherStep {
    /// An earlier step placed `then`, and this part is `first`.
    Earlier,
    /// `first` comes in a later step, and this part is `then`.
    Later,
}

/// Parts a diagnostic labels, at most; the message counts the others.
const MAX_LABELLED: usize = 8;

/// Labels for parts outside the set that block it (an earlier step's or a later one's):
/// enough for a part walled in on every side, each pinch closed on two or three of them.
const MAX_BLOCKERS_LABELLED: usize = 8;

/// A part outside the step's set that stands in its way.
struct Blocker {
    part: usize,
    how: &'static str,
    /// The grasps of the set's parts it is in the way of, if that is how it blocks.
    grasps: Vec<GraspId>,
}

/// `a`, `a and b`, `a, b and c`.
fn and_list(items: &[String]) -> String {
    match items {
        [] => String::new(),
        [one] => one.clone(),
        [rest @ .., last] => format!("{} and {last}", rest.join(", ")),
    }
}

impl Obstruction {
    /// In words, for the part's label.
    pub fn describe(&self, part: usize, model: &Model, assembly: &Assembly) -> String {
        let name = |i: usize| format!("`{}`", assembly.instances[i].name);
        let names = |parts: &[usize], join: &str| parts.iter().map(|&i| name(i)).collect::<Vec<_>>().join(join);
        let grasp = |g: GraspId| format!("`{}`", short(&model.grasp(g).name));
        match self {
            Obstruction::AcrossSteps { order, first, then, other, .. } => {
                let what = match order {
                    Order::Blocks => {
                        format!("{} cannot be lowered into place once {} is there", name(*first), name(*then))
                    }
                    Order::Before => format!(
                        "the file says `{} before {}`",
                        assembly.instances[*first].name, assembly.instances[*then].name
                    ),
                };
                match other {
                    OtherStep::Earlier => format!("{what}, and an earlier step places {}", name(*then)),
                    OtherStep::Later => format!("{what}, but {} comes in a later step", name(*first)),
                }
            }
            Obstruction::RestsOnLaterSteps => format!("{} rests only on parts of later steps", name(part)),
            Obstruction::NoGrasp { hits_earlier, dropped } => {
                let mut text = if hits_earlier.is_empty() {
                    "no grasp can hold it".to_string()
                } else {
                    let hits: Vec<String> = hits_earlier
                        .iter()
                        .map(|(g, parts)| {
                            let names: Vec<String> = parts.iter().map(|&p| name(p)).collect();
                            format!("{} hits {}", grasp(*g), and_list(&names))
                        })
                        .collect();
                    format!("every grasp hits a part of an earlier step: {}", hits.join("; "))
                };
                for (g, why) in dropped {
                    text.push_str(&format!("; {} {}", grasp(*g), why.describe()));
                }
                text
            }
            Obstruction::GraspHitsIfFirst { grasp: g, parts } => {
                let first = match parts.as_slice() {
                    [one] => format!("if {} goes in first", name(*one)),
                    _ => "if they go in first".to_string(),
                };
                format!("grasp {} hits {} {first}", grasp(*g), names(parts, ", "))
            }
            Obstruction::MustFollow { parts } => format!("must come after {}", names(parts, ", ")),
            Obstruction::RestsOn { parts } => format!("rests on {}", names(parts, " or ")),
            Obstruction::OnlyJoins { joins } => format!(
                "nothing holds it from below: it only joins {}, which the tool, coming from above, cannot do",
                joint_list(joins, &name)
            ),
            Obstruction::JoinsAgainstTheTool { joins } => format!(
                "it joins {}, which the tool, coming from above, can make in neither order",
                joint_list(joins, &name)
            ),
            Obstruction::DependsOnOthers => "its placement depends on the others".to_string(),
        }
    }

    /// Parts outside the step's set that stand in the way, with how they do: every part
    /// every grasp hits.
    fn blockers(&self) -> Vec<Blocker> {
        match self {
            Obstruction::AcrossSteps { then, other: OtherStep::Earlier, .. } => {
                vec![Blocker { part: *then, how: "placed by an earlier step", grasps: Vec::new() }]
            }
            Obstruction::AcrossSteps { first, other: OtherStep::Later, .. } => {
                vec![Blocker { part: *first, how: "comes in a later step", grasps: Vec::new() }]
            }
            Obstruction::NoGrasp { hits_earlier, .. } => hits_earlier
                .iter()
                .flat_map(|(g, parts)| {
                    parts.iter().map(|&part| Blocker { part, how: "placed by an earlier step", grasps: vec![*g] })
                })
                .collect(),
            _ => Vec::new(),
        }
    }

    /// Whether a step boundary is what stands in the way.
    fn crosses_steps(&self) -> bool {
        match self {
            Obstruction::AcrossSteps { .. } | Obstruction::RestsOnLaterSteps => true,
            Obstruction::NoGrasp { hits_earlier, .. } => !hits_earlier.is_empty(),
            _ => false,
        }
    }

    /// Whether the robot's reach rules out a grasp here.
    fn out_of_reach(&self) -> bool {
        matches!(self, Obstruction::NoGrasp { dropped, .. } if dropped.iter().any(|(_, d)| matches!(d, Dropped::Unreachable { .. })))
    }
}

/// Partners with the way the part moves to join each, once each.
fn joint_list(joins: &[(usize, String)], name: &dyn Fn(usize) -> String) -> String {
    let mut seen: Vec<(usize, &str)> = Vec::new();
    for (p, how) in joins {
        if !seen.iter().any(|(q, h)| q == p && h == how) {
            seen.push((*p, how));
        }
    }
    let list: Vec<String> = seen.iter().map(|(p, how)| format!("{} ({how})", name(*p))).collect();
    list.join(", ")
}

/// The reasons of one part, joined.
fn describe_all(part: usize, reasons: &[Obstruction], model: &Model, assembly: &Assembly) -> String {
    if reasons.is_empty() {
        // Only a search that gave up names a part it has no reason for.
        return "still to place when the search stopped".to_string();
    }
    let texts: Vec<String> = reasons.iter().map(|r| r.describe(part, model, assembly)).collect();
    texts.join("; ")
}

/// `a`, `b`, `c` and 12 more.
fn listed(names: &[String]) -> String {
    if names.len() <= MAX_LABELLED {
        names.join(", ")
    } else {
        format!("{} and {} more", names[..MAX_LABELLED].join(", "), names.len() - MAX_LABELLED)
    }
}

impl Infeasible {
    /// Each part of the set with what stands in its way, in the words of the diagnostic's
    /// labels: for a drawing of the step, which has no source lines to point at.
    pub fn reasons(&self, model: &Model) -> Vec<(usize, String)> {
        let assembly = model.assembly(self.assembly);
        self.parts.iter().map(|(i, reasons)| (*i, describe_all(*i, reasons, model, assembly))).collect()
    }

    /// E0801 (proved), E0805 (budget) or, for greedy, E0801 saying greedy is stuck: the
    /// first part is the primary label, the others of the set and the parts of other steps
    /// that block them are secondary labels.
    pub fn to_diagnostic(&self, model: &Model) -> Diagnostic {
        let assembly = model.assembly(self.assembly);
        let step = assembly.steps.get(self.step);
        let step_name = step.and_then(|s| s.name.clone()).map(|n| format!(" \"{n}\"")).unwrap_or_default();
        let names: Vec<String> = self.parts.iter().map(|(i, _)| format!("`{}`", assembly.instances[*i].name)).collect();
        // The reasons hold where the assembly sits; say so when that is not upright.
        let sits = match self.orientation {
            Orientation::ZUp => String::new(),
            other => format!(", {} by then,", other.words()),
        };
        let which = format!("step {}{step_name} of `{}`{sits}", self.step + 1, assembly.name);
        let (code, message) = match self.why {
            Unbuildable::GreedyStuck => (
                Code::NoValidOrder,
                format!("the greedy sequencer found no order for {which}: it is stuck on {}", names.join(", ")),
            ),
            Unbuildable::OutOfBudget { placed, of } => (
                Code::SequencerGaveUp,
                format!(
                    "the sequencer found no order for {which} within its budget, and has not proved that none exists: its deepest attempt placed {placed} of {} and left {}",
                    crate::diag::count(of, "part"),
                    listed(&names)
                ),
            ),
            Unbuildable::Proved { minimal } => (
                Code::NoValidOrder,
                format!(
                    "{which} cannot be built: no order places {}{}",
                    listed(&names),
                    if minimal { "" } else { " (not proved minimal)" }
                ),
            ),
        };
        let Some((first, reasons)) = self.parts.first() else {
            return Diagnostic::new(code, assembly.span, message).help("change the step");
        };
        let mut d = Diagnostic::new(code, assembly.instances[*first].span, message)
            .label(describe_all(*first, reasons, model, assembly));
        for (i, reasons) in self.parts.iter().skip(1).take(MAX_LABELLED - 1) {
            d = d.with_secondary(assembly.instances[*i].span, describe_all(*i, reasons, model, assembly));
        }
        let blockers = self.blockers();
        for b in blockers.iter().take(MAX_BLOCKERS_LABELLED) {
            let grasps: Vec<String> = b.grasps.iter().map(|&g| format!("`{}`", short(&model.grasp(g).name))).collect();
            let blocks = if grasps.is_empty() { String::new() } else { format!(", blocks {}", and_list(&grasps)) };
            d = d.with_secondary(
                assembly.instances[b.part].span,
                format!("`{}`: {}{blocks}", assembly.instances[b.part].name, b.how),
            );
        }
        // Every part in the way of a grasp, in the message too: the labels stop at
        // `MAX_BLOCKERS_LABELLED`, and a terminal may not show them all.
        let in_the_way: Vec<String> = blockers
            .iter()
            .filter(|b| !b.grasps.is_empty())
            .map(|b| format!("`{}`", assembly.instances[b.part].name))
            .collect();
        if matches!(self.why, Unbuildable::Proved { .. }) && !in_the_way.is_empty() {
            d.message.push_str(&format!(
                "; {} of earlier steps {} in the way of every grasp",
                listed(&in_the_way),
                if in_the_way.len() == 1 { "is" } else { "are" }
            ));
        }
        d.help(self.help(model))
    }

    /// The parts outside the set that stand in its way, once each, with every grasp each
    /// one blocks.
    fn blockers(&self) -> Vec<Blocker> {
        let mut out: Vec<Blocker> = Vec::new();
        for (_, reasons) in &self.parts {
            for b in reasons.iter().flat_map(Obstruction::blockers) {
                if self.parts.iter().any(|(p, _)| *p == b.part) {
                    continue;
                }
                match out.iter_mut().find(|o| o.part == b.part) {
                    Some(o) => {
                        for g in b.grasps {
                            if !o.grasps.contains(&g) {
                                o.grasps.push(g);
                            }
                        }
                    }
                    None => out.push(b),
                }
            }
        }
        out
    }

    /// What to change, decided from the obstructions.
    fn help(&self, model: &Model) -> String {
        let assembly = model.assembly(self.assembly);
        match self.why {
            Unbuildable::GreedyStuck => {
                return "greedy takes the parts in file order without search; the exact sequencer (`sequencer exact`, the default) may find an order".to_string();
            }
            Unbuildable::OutOfBudget { .. } => {
                return format!(
                    "raise the search budget (`sequencer exact(nodes: N)` in the `plan` block; `budget: T` counts as T x {} nodes), or split the step",
                    crate::diag::thousands(super::NODES_PER_SECOND as u64)
                );
            }
            Unbuildable::Proved { .. } => {}
        }
        if let Some(turns) = self.turning.as_ref().filter(|t| !t.is_empty()) {
            let shown: Vec<String> = turns
                .iter()
                .take(MAX_BLOCKERS_LABELLED)
                .map(|(i, o)| format!("{} before `{}`", o.words(), assembly.instances[*i].name))
                .collect();
            let more = turns.len().saturating_sub(MAX_BLOCKERS_LABELLED);
            let more = if more > 0 { format!(" and {more} more") } else { String::new() };
            return format!(
                "the cell has no turnover station: declare one (`turnover at (x, y, z)` in the cell) and asmc turns `{}` over {}: {}{more}; or build the parts that join from below or the side as a subassembly",
                assembly.name,
                if turns.len() == 1 { "once".to_string() } else { format!("{} times", turns.len()) },
                shown.join(", ")
            );
        }
        let reasons = || self.parts.iter().flat_map(|(_, r)| r);
        let has_before = assembly.before.iter().any(|b| self.parts.iter().any(|(i, _)| *i == b.first || *i == b.then));
        let from_below = reasons().any(|r| matches!(r, Obstruction::AcrossSteps { order: Order::Blocks, .. }));
        let hanging = self.parts.iter().find_map(|(part, reasons)| {
            reasons.iter().find_map(|r| match r {
                Obstruction::OnlyJoins { .. } | Obstruction::JoinsAgainstTheTool { .. } => Some(part),
                Obstruction::AcrossSteps { first, first_hangs: true, .. } => Some(first),
                _ => None,
            })
        });
        let slanted = self.parts.iter().find_map(|(part, reasons)| {
            reasons.iter().find_map(|r| match r {
                Obstruction::OnlyJoins { joins } | Obstruction::JoinsAgainstTheTool { joins } => joins
                    .iter()
                    .find(|(_, way)| way.starts_with(crate::geometry::connect::SLANT))
                    .map(|(other, _)| (*part, *other)),
                _ => None,
            })
        });
        // An order found across the steps is the surest way out: said first, unless the
        // file's own `before` constraints are what conflicts.
        if let Some(crossings) = self.relaxing.as_ref().filter(|c| !c.is_empty() && !has_before) {
            let names: Vec<String> = crossings
                .iter()
                .take(MAX_BLOCKERS_LABELLED)
                .map(|c| {
                    format!(
                        "`{}` (step {}) before step {}",
                        assembly.instances[c.instance].name,
                        c.step + 1,
                        c.before_step + 1
                    )
                })
                .collect();
            let more = crossings.len().saturating_sub(MAX_BLOCKERS_LABELLED);
            let more = if more > 0 { format!(" and {more} more") } else { String::new() };
            format!(
                "the steps as written make this impossible, but an order that crosses them exists: `--relax-steps` (or `relax_steps` in the plan) builds it, placing {}{more}",
                names.join(", ")
            )
        } else if reasons().any(Obstruction::out_of_reach) {
            "the arm cannot hold these parts where they go: move the assembly closer to the robot (`assembly ... in CELL at (...)`), or the robot closer to it".to_string()
        } else if let Some((part, other)) = slanted {
            format!(
                "`{}` joins `{}` along a slanted axis, and it does not go in with the assembly tilted so that the joint goes straight down either: put `{}` and what it joins into a subassembly (an LDraw submodel) drawn with that joint along one of its axes, placed as one unit",
                assembly.instances[part].name, assembly.instances[other].name, assembly.instances[part].name
            )
        } else if let Some(part) = hanging.filter(|_| self.could_turn) {
            format!(
                "`{}` joins from below or the side, and no orientation asmc tried, turning `{}` over between parts, places it: put `{}` with what it joins into a subassembly that is placed as one unit",
                assembly.instances[*part].name, assembly.name, assembly.instances[*part].name
            )
        } else if let Some(part) = hanging {
            format!(
                "asmc lowers every part from above, and `{}` joins from below or the side: build `{}` turned, or put `{}` with what it joins into a subassembly that is placed as one unit",
                assembly.instances[*part].name, assembly.name, assembly.instances[*part].name
            )
        } else if assembly.interlocking && from_below && self.could_turn {
            format!(
                "a part goes in from below or the side once a part of an earlier step is there, and no orientation asmc tried, turning `{}` over between parts, places it: build the parts that go in that way as a subassembly placed as one unit",
                assembly.name
            )
        } else if assembly.interlocking && from_below {
            format!(
                "asmc lowers every part from above, and here a part goes in from below or the side: it needs `{}` turned over (or a side insertion); in LDraw, a submodel built the other way up and placed as one unit does this",
                assembly.name
            )
        } else if has_before {
            "drop or reverse a `before` constraint among these parts, or let a part move to another step".to_string()
        } else if reasons().any(Obstruction::crosses_steps) {
            // `relax_steps` is named only where a relaxed run found an order (above): here
            // it either was not tried or builds nothing.
            let fix = self.step_change(assembly);
            if self.relaxed {
                format!("`relax_steps` is on, and building this step together with the next ones does not help: {fix}")
            } else if self.relaxing.is_some() {
                format!("no order that crosses the step boundaries builds it either (asmc tried): {fix}")
            } else {
                fix
            }
        } else {
            "add a grasp that reaches these parts (a `top` grasp with a press tool reaches parts no pinch can), or change the step".to_string()
        }
    }
}

impl Infeasible {
    /// Which part to move to which step, for a set a step boundary stands in the way of
    /// (no order across the steps builds it, so the file's steps must change).
    fn step_change(&self, assembly: &Assembly) -> String {
        let name = |i: usize| format!("`{}`", assembly.instances[i].name);
        let step = |i: usize| step_words(assembly, assembly.instances[i].step);
        for (part, reasons) in &self.parts {
            for reason in reasons {
                match reason {
                    Obstruction::NoGrasp { hits_earlier, .. } if !hits_earlier.is_empty() => {
                        let mut blockers: Vec<usize> =
                            hits_earlier.iter().flat_map(|(_, p)| p.iter().copied()).collect();
                        blockers.sort_unstable();
                        blockers.dedup();
                        let earliest = blockers.iter().copied().min_by_key(|&b| assembly.instances[b].step);
                        let Some(earliest) = earliest else { continue };
                        let names: Vec<String> = blockers.iter().map(|&b| name(b)).collect();
                        return format!(
                            "{} must go in before {}, so move it to {} or an earlier step, or give the cell a grasp they leave free (a `top` grasp with a press tool reaches parts no pinch can)",
                            name(*part),
                            and_list(&names),
                            step(earliest)
                        );
                    }
                    Obstruction::AcrossSteps { order, first, then, .. } => {
                        let because = match order {
                            Order::Blocks => {
                                format!("{} cannot be lowered into place once {} is there", name(*first), name(*then))
                            }
                            Order::Before => format!(
                                "the file says `{} before {}`",
                                assembly.instances[*first].name, assembly.instances[*then].name
                            ),
                        };
                        return format!(
                            "{because}: move {} to {} or an earlier step, or {} to {} or a later one",
                            name(*first),
                            step(*then),
                            name(*then),
                            step(*first)
                        );
                    }
                    Obstruction::RestsOnLaterSteps => {
                        return format!(
                            "{} rests only on parts of later steps: move it to a step after them, or them to {} or an earlier step",
                            name(*part),
                            step(*part)
                        );
                    }
                    _ => {}
                }
            }
        }
        "change the steps, or add a grasp that reaches these parts".to_string()
    }
}

/// `step 2 "walls"` (1-based, with its name where it has one).
fn step_words(assembly: &Assembly, step: usize) -> String {
    match assembly.steps.get(step).and_then(|s| s.name.as_deref()) {
        Some(name) => format!("step {} \"{name}\"", step + 1),
        None => format!("step {}", step + 1),
    }
}

/// A grasp's name without its module path.
fn short(name: &str) -> &str {
    name.rsplit("::").next().unwrap_or(name)
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use super::*;
    use crate::model::AssemblyId;
    use crate::source::FsWorld;

    const TEXT: &str = "use std::lego::{plate_8x8, brick_2x4}
use std::cells::workbench

assembly wall in workbench at (450 mm, 0, 0) {
    grid (1 stud, 1 stud, 1 plate)
    step \"base\" { base: plate_8x8 at (0, 0) level 0 }
    step \"bricks\" {
        a: brick_2x4 at (0, 0) level 1
        b: brick_2x4 at (0, 2) level 1
    }
    step \"top\" { c: brick_2x4 at (0, 1) level 4 }
}
";

    fn model() -> Model {
        let mut diagnostics = crate::diag::Diagnostics::default();
        let program = crate::resolve::load_text(&FsWorld, Path::new("wall.asm"), TEXT.to_string(), &mut diagnostics);
        let model = crate::check::check(&program, &FsWorld, &mut diagnostics);
        assert!(!diagnostics.has_errors(), "{:?}", diagnostics.into_sorted());
        model
    }

    /// `base`, `a`, `b`, `c` are instances 0..4.
    fn proved(parts: Vec<(usize, Vec<Obstruction>)>) -> Infeasible {
        Infeasible {
            assembly: AssemblyId(0),
            step: 1,
            parts,
            why: Unbuildable::Proved { minimal: true },
            relaxing: None,
            relaxed: false,
            turning: None,
            could_turn: false,
            orientation: Orientation::ZUp,
        }
    }

    fn grasp(model: &Model, name: &str) -> GraspId {
        let i = model.grasps.iter().position(|g| g.name.ends_with(name)).expect("a stdlib grasp");
        GraspId(i as u32)
    }

    /// `c` (of a later step) cannot be lowered once `a` is there.
    fn blocked_by_later_c() -> Obstruction {
        Obstruction::AcrossSteps {
            order: Order::Blocks,
            first: 3,
            then: 1,
            other: OtherStep::Later,
            first_hangs: false,
        }
    }

    #[test]
    fn a_step_that_fails_with_the_assembly_turned_says_how_it_sits() {
        let model = model();
        let mut turned = proved(vec![(1, vec![blocked_by_later_c()])]);
        turned.orientation = Orientation::ZDown;
        let d = turned.to_diagnostic(&model);
        assert_eq!(d.message, "step 2 \"bricks\" of `wall`, upside down by then, cannot be built: no order places `a`");
    }

    #[test]
    fn a_part_blocked_by_a_later_part_names_it_and_points_at_it() {
        let model = model();
        let d = proved(vec![(1, vec![blocked_by_later_c()])]).to_diagnostic(&model);
        assert_eq!(d.code, Code::NoValidOrder);
        assert_eq!(d.message, "step 2 \"bricks\" of `wall` cannot be built: no order places `a`");
        assert_eq!(
            d.primary.message,
            "`c` cannot be lowered into place once `a` is there, but `c` comes in a later step"
        );
        let instances = &model.assembly(AssemblyId(0)).instances;
        assert_eq!(d.primary.span, instances[1].span);
        assert_eq!(d.secondary.len(), 1, "the blocking part is labelled");
        assert_eq!(d.secondary[0].span, instances[3].span);
        assert_eq!(d.secondary[0].message, "`c`: comes in a later step");
        // No relaxed run said an order across the steps exists: the help moves a part.
        let help = d.help.unwrap_or_default();
        assert!(!help.contains("relax"), "{help}");
        assert!(
            help.ends_with("move `c` to step 2 \"bricks\" or an earlier step, or `a` to step 3 \"top\" or a later one"),
            "{help}"
        );
    }

    #[test]
    fn a_grasp_beyond_reach_gets_the_move_closer_help_whatever_the_wording() {
        let model = model();
        let pinch = grasp(&model, "pinch_x");
        let stretch = crate::geometry::Stretch { shoulder: "shoulder_pitch".into(), needed: 0.82, reach: 0.7 };
        let beyond = Dropped::Unreachable { stretch, hit: None };
        let no_grasp = Obstruction::NoGrasp { hits_earlier: vec![(pinch, vec![0])], dropped: vec![(pinch, beyond)] };
        let d = proved(vec![(2, vec![no_grasp])]).to_diagnostic(&model);
        assert_eq!(
            d.primary.message,
            "every grasp hits a part of an earlier step: `pinch_x` hits `base`; `pinch_x` is 120 mm beyond the arm's reach: the flange would be 820 mm from the arm's shoulder (joint `shoulder_pitch`), and it gets at most 700 mm from it"
        );
        assert!(d.help.as_deref().is_some_and(|h| h.starts_with("the arm cannot hold these parts")), "{:?}", d.help);
        assert_eq!(d.secondary[0].message, "`base`: placed by an earlier step, blocks `pinch_x`");
    }

    #[test]
    fn conflicts_within_the_set_label_every_part_and_suggest_a_grasp() {
        let model = model();
        let pinch = grasp(&model, "pinch_y");
        let a = vec![Obstruction::GraspHitsIfFirst { grasp: pinch, parts: vec![2] }];
        let b = vec![Obstruction::MustFollow { parts: vec![1] }, Obstruction::RestsOn { parts: vec![0, 1] }];
        let d = proved(vec![(1, a), (2, b)]).to_diagnostic(&model);
        assert_eq!(d.message, "step 2 \"bricks\" of `wall` cannot be built: no order places `a`, `b`");
        assert_eq!(d.primary.message, "grasp `pinch_y` hits `b` if `b` goes in first");
        assert_eq!(d.secondary.len(), 1, "no part outside the set stands in the way");
        assert_eq!(d.secondary[0].message, "must come after `a`; rests on `base` or `a`");
        assert!(d.help.as_deref().is_some_and(|h| h.starts_with("add a grasp")), "{:?}", d.help);
    }

    #[test]
    fn a_search_out_of_budget_says_how_far_it_got_and_how_to_raise_the_budget() {
        let model = model();
        let mut inf = proved(vec![(1, vec![Obstruction::DependsOnOthers]), (2, vec![Obstruction::RestsOnLaterSteps])]);
        inf.why = Unbuildable::OutOfBudget { placed: 1, of: 2 };
        let d = inf.to_diagnostic(&model);
        assert_eq!(d.code, Code::SequencerGaveUp);
        assert!(d.message.contains("placed 1 of 2 parts and left `a`, `b`"), "{}", d.message);
        assert_eq!(d.primary.message, "its placement depends on the others");
        assert_eq!(d.secondary[0].message, "`b` rests only on parts of later steps");
        assert!(d.help.as_deref().is_some_and(|h| h.contains("1,000,000 nodes")), "{:?}", d.help);
        inf.why = Unbuildable::GreedyStuck;
        let d = inf.to_diagnostic(&model);
        assert!(d.message.starts_with("the greedy sequencer found no order"), "{}", d.message);
        assert!(d.help.as_deref().is_some_and(|h| h.contains("`sequencer exact`")), "{:?}", d.help);
    }

    #[test]
    fn a_hanging_part_gets_the_turnover_help_even_across_steps() {
        let model = model();
        let hangs = Obstruction::OnlyJoins {
            joins: vec![(3, "up".into()), (3, "up".into()), (1, "sideways, along +x".into())],
        };
        let d = proved(vec![(2, vec![hangs])]).to_diagnostic(&model);
        assert_eq!(
            d.primary.message,
            "nothing holds it from below: it only joins `c` (up), `a` (sideways, along +x), which the tool, coming from above, cannot do"
        );
        assert!(
            d.help.as_deref().is_some_and(|h| h.contains("`b` joins from below or the side") && h.contains("turned"))
        );
        let later = Obstruction::AcrossSteps {
            order: Order::Blocks,
            first: 3,
            then: 1,
            other: OtherStep::Later,
            first_hangs: true,
        };
        let d = proved(vec![(1, vec![later])]).to_diagnostic(&model);
        assert!(d.help.as_deref().is_some_and(|h| h.contains("`c` joins from below")), "{:?}", d.help);
        assert!(!d.help.as_deref().unwrap_or("").contains("relax_steps"), "moving a step would not help");
    }

    #[test]
    fn relax_steps_is_suggested_only_where_it_helps() {
        let model = model();
        let across = Obstruction::AcrossSteps {
            order: Order::Blocks,
            first: 3,
            then: 1,
            other: OtherStep::Later,
            first_hangs: false,
        };
        let mut inf = proved(vec![(1, vec![across])]);
        inf.relaxing =
            Some(vec![crate::sequence::Crossing { assembly: AssemblyId(0), instance: 3, step: 2, before_step: 1 }]);
        let help = inf.to_diagnostic(&model).help.unwrap_or_default();
        assert!(help.contains("`--relax-steps`") && help.contains("placing `c` (step 3) before step 2"), "{help}");
        inf.relaxing = Some(Vec::new());
        let help = inf.to_diagnostic(&model).help.unwrap_or_default();
        assert!(help.starts_with("no order that crosses the step boundaries builds it either"), "{help}");
        assert!(!help.contains("relax"), "{help}");
        assert!(help.contains("move `c` to step 2"), "{help}");
        // Already relaxed: the help says so, and does not suggest it again.
        inf.relaxing = None;
        inf.relaxed = true;
        let help = inf.to_diagnostic(&model).help.unwrap_or_default();
        assert!(help.starts_with("`relax_steps` is on, and building this step together"), "{help}");
        assert!(!help.contains("--relax-steps") && help.contains("move `c` to step 2"), "{help}");
    }

    #[test]
    fn a_walled_in_part_names_every_part_in_the_way_of_every_grasp() {
        let model = model();
        let (pinch_x, pinch_y) = (grasp(&model, "pinch_x"), grasp(&model, "pinch_y"));
        // `c` (step 3): `pinch_x` closes on `a` and `b`, `pinch_y` on `b` and `base`.
        let walled = Obstruction::NoGrasp {
            hits_earlier: vec![(pinch_x, vec![1, 2]), (pinch_y, vec![0, 2])],
            dropped: Vec::new(),
        };
        let mut inf = proved(vec![(3, vec![walled])]);
        inf.step = 2;
        inf.relaxing = Some(Vec::new());
        let d = inf.to_diagnostic(&model);
        assert_eq!(
            d.message,
            "step 3 \"top\" of `wall` cannot be built: no order places `c`; `a`, `b`, `base` of earlier steps are in the way of every grasp"
        );
        assert_eq!(
            d.primary.message,
            "every grasp hits a part of an earlier step: `pinch_x` hits `a` and `b`; `pinch_y` hits `base` and `b`"
        );
        let labels: Vec<&str> = d.secondary.iter().map(|l| l.message.as_str()).collect();
        assert_eq!(
            labels,
            [
                "`a`: placed by an earlier step, blocks `pinch_x`",
                "`b`: placed by an earlier step, blocks `pinch_x` and `pinch_y`",
                "`base`: placed by an earlier step, blocks `pinch_y`",
            ]
        );
        let instances = &model.assembly(AssemblyId(0)).instances;
        assert_eq!(d.secondary[1].span, instances[2].span, "each label is at its blocker");
        let help = d.help.unwrap_or_default();
        assert!(!help.contains("relax"), "{help}");
        assert!(
            help.ends_with("`c` must go in before `base`, `a` and `b`, so move it to step 1 \"base\" or an earlier step, or give the cell a grasp they leave free (a `top` grasp with a press tool reaches parts no pinch can)"),
            "{help}"
        );
    }

    #[test]
    fn a_before_constraint_across_steps_suggests_dropping_it() {
        let model = model();
        let across = Obstruction::AcrossSteps {
            order: Order::Before,
            first: 1,
            then: 0,
            other: OtherStep::Earlier,
            first_hangs: false,
        };
        let d = proved(vec![(1, vec![across])]).to_diagnostic(&model);
        assert_eq!(d.primary.message, "the file says `a before base`, and an earlier step places `base`");
        assert_eq!(d.secondary[0].message, "`base`: placed by an earlier step");
        // No `before` in the file, so the step boundary is the advice.
        assert!(d.help.as_deref().is_some_and(|h| h.contains("move `a` to step 1 \"base\"")), "{:?}", d.help);
    }
}
