//! Stage 6: the order. For each assembly, step by step, choose a total order of the
//! step's parts and one grasp for each, such that every part is supported when placed,
//! no part is lowered through a part already placed, and no chosen grasp's tool hits a
//! part already placed. `exact` minimises fallback grasps, then grasp cost, then shortens
//! tool travel by local moves that keep the grasps; `greedy` is the reference design's ORDERACTIONS, kept as a baseline.
//!
//! Within a step, parts that do not interact (no precedence, no grasp conflict between
//! them) are independent, so each connected component is solved on its own: exactly by
//! dynamic programming over placed-sets when it is small enough, else by a heuristic that
//! places the most constrained part first; the result says which.

mod hanging;
mod reason;
mod search;

use crate::cancel::Cancel;
use nalgebra::Vector3;

use crate::geometry::{Geometry, Orientation, Reach};
use crate::graph::Graph;
use crate::model::{AssemblyId, GraspId, InstanceKind, Model, Objective, Sequencer};

/// One placement: an instance of an assembly and the grasp option used.
#[derive(Clone, Debug, PartialEq)]
pub struct Action {
    pub instance: usize,
    /// Index into the instance's `Placed::grasps`.
    pub option: usize,
    pub grasp: GraspId,
    pub fallback: bool,
    /// How the assembly sits on its fixture for this action; a change from the action
    /// before is a turnover.
    pub orientation: Orientation,
    /// For a subassembly whose build leaves it another way up than it goes in: the way it
    /// is turned at the station before it is picked up (a turnover of the subassembly).
    pub picked: Option<Orientation>,
}

/// The sequence of one assembly, in build order.
pub struct AssemblyPlan {
    pub assembly: AssemblyId,
    pub actions: Vec<Action>,
}

impl AssemblyPlan {
    /// How the build leaves the assembly on its fixture: the way its last action sits.
    pub fn sits(&self) -> Orientation {
        self.actions.last().map_or(Orientation::ZUp, |a| a.orientation)
    }
}

pub use hanging::{HandGroup, conflict_groups, hanging_groups};
pub use reason::{Obstruction, Order, OtherStep};
pub use search::{NODES_PER_SECOND, Unbuildable};

/// Why a step cannot be built: the smallest set of parts found that cannot all be placed
/// (or, when the search gave up, the parts it could not place), each with what stands in
/// its way.
#[derive(Clone, Debug)]
pub struct Infeasible {
    pub assembly: AssemblyId,
    pub step: usize,
    /// Instances, with what stands in the way of each.
    pub parts: Vec<(usize, Vec<Obstruction>)>,
    /// Whether letting parts cross step boundaries builds the assembly: `None` when not
    /// tried (or already allowed), else the parts that would cross (empty: it does not
    /// help). The driver finds out by sequencing again.
    pub relaxing: Option<Vec<Crossing>>,
    /// Whether the step was sequenced with `relax_steps` on: merging it with the steps
    /// after it was tried, and did not build it.
    pub relaxed: bool,
    /// With no turnover station in the cell: the turnovers (the instance placed right
    /// after each, the new orientation) that would build the assembly, if some would.
    pub turning: Option<Vec<(usize, Orientation)>>,
    /// Whether the cell has a turnover station, so that turning over was tried.
    pub could_turn: bool,
    /// How the assembly sits when the step fails: the obstructions are those of this view.
    pub orientation: Orientation,
    pub why: Unbuildable,
}

/// How to sequence: the caller's choices over the model's `plan` block.
pub struct Options<'a> {
    /// The sequencer, with its budget.
    pub sequencer: &'a Sequencer,
    /// Let parts cross step boundaries where the steps make the build impossible.
    pub relax_steps: bool,
    /// Stops the search early; the sequence is then incomplete and must not be used.
    pub cancel: &'a Cancel,
    /// Sequence only these assemblies (the others are left out), where given.
    pub only: Option<&'a [AssemblyId]>,
    /// The steps that no search across views built, on this geometry: a run that meets
    /// one again (the same parts to place, placed, and tool position) fails it at once
    /// rather than search again. Shared by the runs on one geometry (the relaxed run
    /// after a failed one).
    pub failed_turns: Option<&'a FailedTurns>,
}

/// What a search across views was given: the assembly, the orientation it started in,
/// the parts to place, the parts placed and where the tool was (its coordinates' bits).
pub type TurnsAsked = (AssemblyId, Orientation, Vec<usize>, Vec<bool>, Option<[u64; 3]>);

/// The searches across views that built nothing ([`Options::failed_turns`]).
pub type FailedTurns = std::cell::RefCell<std::collections::HashSet<TurnsAsked>>;

pub struct Sequence {
    pub assemblies: Vec<AssemblyPlan>,
    pub infeasible: Vec<Infeasible>,
    pub sequencer: &'static str,
    /// Every component was solved exactly within the budget.
    pub optimal: bool,
    /// The budget ran out somewhere; the best plan found is used.
    pub budget_exhausted: bool,
    pub nodes: u64,
    /// Tool travel, metres: the distances between the centres of consecutive placements
    /// within each assembly, summed.
    pub travel: f64,
    /// Turnovers, summed over the assemblies.
    pub turnovers: usize,
}

impl Sequence {
    pub fn get(&self, id: AssemblyId) -> Option<&AssemblyPlan> {
        self.assemblies.iter().find(|a| a.assembly == id)
    }
    pub fn fallbacks(&self) -> usize {
        self.assemblies.iter().flat_map(|a| &a.actions).filter(|a| a.fallback).count()
    }
}

/// The nodes a probe may expand: which orientation builds a whole step, or which part of
/// it goes in one way. (About 50 ms; a probe that runs out counts as a no.)
const PROBE_NODES: u64 = 50_000;

/// The most step problems the probes for turning one assembly set up: each costs time
/// linear in the step, so this keeps turning a big model to seconds.
const MAX_PROBES: usize = 1000;

/// The most nodes all the probes for turning one assembly expand (about a second): past
/// that, each probe counts as a no.
const PROBE_TOTAL: u64 = 1_000_000;

/// The most parts of a phase that is searched for the largest set that goes in; a bigger
/// one takes what a greedy order places.
const SEARCHED_PHASE: usize = 64;

/// The most other undersides the fixture is tried at for an assembly not yet begun.
const MAX_FLOORS: usize = 4;

/// The most phases (turnovers, plus one) one step is split into.
const MAX_PHASES: usize = 12;

/// The share of the sequencer's node budget (in thousandths) that the search across
/// orientations may expand for one step: 300,000 nodes by default.
const TURNING_SHARE: u64 = 300;

/// Why the search across orientations found no order for a step.
enum TurningFailed {
    /// No order exists, in any orientation, turning or not.
    Proved,
    /// It ran out of its share of the budget; the members its deepest attempt left.
    OutOfBudget(Vec<usize>),
    /// The orientation the assembly is in has no view set up (none to start from).
    NotSetUp,
}

/// How many following steps an impossible step may be merged with under `relax_steps`.
const MAX_MERGED_STEPS: usize = 3;

/// A part placed before a part of an earlier step (only with `relax_steps`).
#[derive(Clone, Debug, PartialEq)]
pub struct Crossing {
    pub assembly: AssemblyId,
    pub instance: usize,
    /// The part's own step and the earliest earlier step still unfinished when it was placed.
    pub step: usize,
    pub before_step: usize,
}

/// Every action placed while a part of an earlier step was still to come.
pub fn crossings(model: &Model, assembly: AssemblyId, order: &[usize]) -> Vec<Crossing> {
    let instances = &model.assembly(assembly).instances;
    let mut out = Vec::new();
    // The smallest step among the parts placed after each position.
    let mut later_min = vec![usize::MAX; order.len() + 1];
    for k in (0..order.len()).rev() {
        later_min[k] = later_min[k + 1].min(instances[order[k]].step);
    }
    for (k, &i) in order.iter().enumerate() {
        let step = instances[i].step;
        if later_min[k + 1] < step {
            out.push(Crossing { assembly, instance: i, step, before_step: later_min[k + 1] });
        }
    }
    out
}

/// `reach`: the grasps the robot cannot use (empty without a robot).
pub fn sequence(model: &Model, geometry: &Geometry, graph: &Graph, reach: &Reach, options: &Options) -> Sequence {
    let Options { sequencer: which, relax_steps: relax, cancel, only, failed_turns } = *options;
    let mut budget = search::Budget::new(which, cancel);
    let mut out = Sequence {
        assemblies: Vec::new(),
        infeasible: Vec::new(),
        sequencer: match which {
            Sequencer::Greedy => "greedy",
            Sequencer::Exact { .. } => "exact",
        },
        optimal: matches!(which, Sequencer::Exact { .. }),
        budget_exhausted: false,
        nodes: 0,
        travel: 0.0,
        turnovers: 0,
    };
    let can_turn = model.root_cell().is_some_and(|c| c.turnover.is_some());
    let rank = |o: Objective| model.plan.objective.iter().position(|x| *x == o).unwrap_or(usize::MAX);
    let turnovers_first = rank(Objective::Turnovers) <= rank(Objective::Fallbacks);
    for geo in &geometry.assemblies {
        let id = geo.assembly;
        if only.is_some_and(|only| !only.contains(&id)) {
            continue;
        }
        let views = Views {
            model,
            geometry,
            graph,
            reach,
            which,
            relax,
            assembly: id,
            failed_turns,
            probes: Default::default(),
            probe_nodes: Default::default(),
        };
        let orientations = geometry.orientations(id);
        // Upright first; another start only where upright needs turnovers or fails, and
        // only one whose first step goes in whole that way. The fewest turnovers win,
        // upright on a tie.
        let mut best: Option<Built> = None;
        for &start in &orientations {
            if cancel.is_cancelled() || best.as_ref().is_some_and(|b| b.infeasible.is_none() && b.turns.is_empty()) {
                break;
            }
            // With a station, the upright build already turned wherever it could: another
            // start can only save turnovers, so it is tried only for a build that needed
            // some. Without one, the start is the only way to turn.
            let upright_failed = best.as_ref().is_some_and(|b| b.infeasible.is_some());
            if start != Orientation::ZUp
                && ((can_turn && upright_failed) || !views.first_step_goes_in(start, can_turn, &mut budget))
            {
                continue;
            }
            let built = views.build(start, can_turn, &mut budget);
            if best.as_ref().is_none_or(|b| built.rank(turnovers_first) < b.rank(turnovers_first)) {
                best = Some(built);
            }
        }
        let Some(mut built) = best else { continue };
        // Without a station: would one have built it?
        if built.infeasible.is_some() && !can_turn && orientations.len() > 1 {
            let mut trial = budget.fresh();
            let turning = views.build(orientations[0], true, &mut trial);
            budget.nodes += trial.nodes;
            if turning.infeasible.is_none()
                && let Some(infeasible) = &mut built.infeasible
            {
                infeasible.turning = Some(turning.turns);
            }
        }
        out.optimal &= built.optimal;
        out.travel += built.travel;
        out.turnovers += built.turns.len();
        out.infeasible.extend(built.infeasible);
        out.assemblies.push(AssemblyPlan { assembly: id, actions: built.actions });
    }
    if can_turn {
        out.turnovers += turn_subassemblies_for_placing(model, geometry, &mut out.assemblies);
    }
    out.budget_exhausted = budget.exhausted;
    out.optimal &= !budget.exhausted;
    out.nodes = budget.nodes;
    out
}

/// A step that the search across views gave up on is not proved impossible: the parts
/// its deepest attempt left (first those `failure` says what stops the way the assembly
/// sits), and how far it got.
fn gave_up_turning(failure: search::Failure, left: &[usize], of: usize) -> search::Failure {
    let (mut parts, _): (Vec<_>, Vec<_>) = failure.parts.into_iter().partition(|(p, _)| left.contains(p));
    for &i in left {
        if !parts.iter().any(|(p, _)| *p == i) {
            parts.push((i, Vec::new()));
        }
    }
    search::Failure { parts, why: Unbuildable::OutOfBudget { placed: of - left.len(), of } }
}

/// Sets [`Action::picked`] on every placement of a subassembly that its build leaves one
/// way up and that goes in another (its parent is turned meanwhile, or it goes in at a
/// slant): the station turns it that way first, so that the tool takes it from above.
/// Returns how many turnovers that adds.
fn turn_subassemblies_for_placing(model: &Model, geometry: &Geometry, plans: &mut [AssemblyPlan]) -> usize {
    let sits: Vec<(AssemblyId, Orientation)> = plans.iter().map(|p| (p.assembly, p.sits())).collect();
    let mut added = 0;
    for plan in plans.iter_mut() {
        let assembly = model.assembly(plan.assembly);
        for action in &mut plan.actions {
            let InstanceKind::Subassembly(sub) = assembly.instances[action.instance].kind else { continue };
            let Some(view) = geometry.view(plan.assembly, action.orientation) else { continue };
            let sits = sits.iter().find(|(a, _)| *a == sub).map_or(Orientation::ZUp, |(_, o)| *o);
            let goes_in = Orientation::of_any_placement(&(view.turn * assembly.instances[action.instance].pose));
            if goes_in != sits && geometry.view(sub, goes_in).is_some() {
                action.picked = Some(goes_in);
                added += 1;
            }
        }
    }
    added
}

/// One assembly built from one starting orientation.
struct Built {
    actions: Vec<Action>,
    /// Each turnover: the instance placed right after it and the new orientation.
    turns: Vec<(usize, Orientation)>,
    infeasible: Option<Infeasible>,
    optimal: bool,
    travel: f64,
}

/// The state of a build where a group of steps began.
struct Begun {
    /// The group's first step.
    step: usize,
    /// How many actions and turnovers came before it.
    actions: usize,
    turns: usize,
    placed: Vec<bool>,
    current: Orientation,
    tool_at: Option<Vector3<f64>>,
    travel: f64,
    optimal: bool,
}

impl Built {
    /// Built before not built, then fewer turnovers and fewer fallbacks, in the order the
    /// objective ranks them (turnovers first unless it says otherwise); two that are not
    /// built rank the same (the first tried, upright, is reported).
    fn rank(&self, turnovers_first: bool) -> (bool, usize, usize) {
        let fallbacks = self.actions.iter().filter(|a| a.fallback).count();
        match self.infeasible {
            Some(_) => (true, 0, 0),
            None if turnovers_first => (false, self.turns.len(), fallbacks),
            None => (false, fallbacks, self.turns.len()),
        }
    }
}

/// What sequencing one assembly needs: its views and the caller's choices.
struct Views<'a> {
    model: &'a Model,
    geometry: &'a Geometry,
    graph: &'a Graph,
    reach: &'a Reach,
    which: &'a Sequencer,
    relax: bool,
    assembly: AssemblyId,
    failed_turns: Option<&'a FailedTurns>,
    /// Step problems set up so far for probes, against [`MAX_PROBES`].
    probes: std::cell::Cell<usize>,
    /// Nodes the probes have expanded, against [`PROBE_TOTAL`].
    probe_nodes: std::cell::Cell<u64>,
}

impl Views<'_> {
    /// The problem of placing `members` now in `orientation`. With `can_turn`, the parts
    /// not yet placed and not among them may go in turned some other way, so what their
    /// insertion upright would hit does not bind these (each is checked in its own view
    /// when it goes in).
    fn problem(
        &self,
        orientation: Orientation,
        members: &[usize],
        placed: &[bool],
        can_turn: bool,
    ) -> Option<search::StepProblem> {
        self.problem_on(orientation, members, placed, can_turn, None)
    }

    /// [`Views::problem`], with the fixture holding the assembly at `floor` (an underside
    /// height in the view) where given.
    fn problem_on(
        &self,
        orientation: Orientation,
        members: &[usize],
        placed: &[bool],
        can_turn: bool,
        floor: Option<f64>,
    ) -> Option<search::StepProblem> {
        let geo = self.geometry.view(self.assembly, orientation)?;
        let g = self.graph.view(self.assembly, orientation)?;
        let mut deferred = vec![can_turn; placed.len()];
        for (d, p) in deferred.iter_mut().zip(placed) {
            *d &= !p;
        }
        for &m in members {
            deferred[m] = false;
        }
        let situation = search::Situation { placed, deferred: &deferred, floor };
        Some(search::StepProblem::new(self.model, geo, g, self.reach, members, &situation))
    }

    /// A budget for one probe, while the probes' total lasts.
    fn probe(&self, budget: &search::Budget) -> Option<search::Budget> {
        (self.probe_nodes.get() < PROBE_TOTAL).then(|| budget.probe(PROBE_NODES))
    }

    /// Counts a probe's nodes, in the search's total and the probes' own.
    fn spent(&self, budget: &mut search::Budget, probe: &search::Budget) {
        budget.nodes += probe.nodes;
        self.probe_nodes.set(self.probe_nodes.get() + probe.nodes);
    }

    /// Whether the first step with parts goes in whole in `orientation` (a probe).
    fn first_step_goes_in(&self, orientation: Orientation, can_turn: bool, budget: &mut search::Budget) -> bool {
        let assembly = self.model.assembly(self.assembly);
        let Some(step) = assembly.steps.iter().find(|s| !s.members.is_empty()) else { return false };
        let placed = vec![false; assembly.instances.len()];
        let Some(problem) = self.problem(orientation, &step.members, &placed, can_turn) else { return false };
        let Some(mut probe) = self.probe(budget) else { return false };
        let found = problem.solve(self.which, &mut probe, None).is_ok();
        self.spent(budget, &probe);
        found
    }

    /// The assembly, step by step, starting in `start`; with `can_turn`, turned over
    /// where a step (or what is left of it) cannot be built the way the assembly sits.
    fn build(&self, start: Orientation, can_turn: bool, budget: &mut search::Budget) -> Built {
        let model = self.model;
        let assembly = model.assembly(self.assembly);
        let orientations = self.geometry.orientations(self.assembly);
        let n = assembly.instances.len();
        let mut built = Built { actions: Vec::new(), turns: Vec::new(), infeasible: None, optimal: true, travel: 0.0 };
        let mut placed = vec![false; n];
        let mut current = start;
        let mut tool_at: Option<Vector3<f64>> = None;
        let mut step_index = 0;
        // Where each group of steps began, for `relax_steps` to go back to.
        let mut begun: Vec<Begun> = Vec::new();
        while step_index < assembly.steps.len() && !budget.cancelled() {
            let step = &assembly.steps[step_index];
            begun.push(Begun {
                step: step_index,
                actions: built.actions.len(),
                turns: built.turns.len(),
                placed: placed.clone(),
                current,
                tool_at,
                travel: built.travel,
                optimal: built.optimal,
            });
            let mut outcome = self
                .solve_in(current, &step.members, &placed, can_turn, budget, tool_at)
                .map(|s| (vec![(current, s)], 1));
            // Where the instructions themselves make a step impossible, try it together
            // with the next steps, if allowed.
            if outcome.is_err() && self.relax {
                let mut merged = step.members.clone();
                for extra in 1..=MAX_MERGED_STEPS {
                    let Some(next) = assembly.steps.get(step_index + extra) else { break };
                    merged.extend(&next.members);
                    if let Ok(solution) = self.solve_in(current, &merged, &placed, can_turn, budget, tool_at) {
                        outcome = Ok((vec![(current, solution)], extra + 1));
                        break;
                    }
                }
            }
            outcome = match outcome {
                Err(failure) if can_turn => self
                    .turned(current, &orientations, &step.members, &placed, budget, tool_at, failure)
                    .map(|phases| (phases, 1)),
                other => other,
            };
            // A step the parts of the steps before it shut out (a bush slid onto an axle
            // behind one already there, a plate pushed up under tiles): built together
            // with those steps, from where they began, if allowed.
            if self.relax
                && matches!(&outcome, Err(f) if matches!(f.why, Unbuildable::Proved { .. }))
                && let Some((k, phases)) = self.with_steps_before(&begun, step_index, &orientations, can_turn, budget)
            {
                let from = &begun[k];
                built.actions.truncate(from.actions);
                built.turns.truncate(from.turns);
                built.travel = from.travel;
                built.optimal = from.optimal;
                placed.clone_from(&from.placed);
                current = from.current;
                tool_at = from.tool_at;
                outcome = Ok((phases, step_index + 1 - from.step));
                step_index = from.step;
                begun.truncate(k + 1);
            }
            match outcome {
                Ok((phases, steps_used)) => {
                    for (orientation, solution) in phases {
                        built.optimal &= solution.optimal;
                        let geo = self.geometry.view(self.assembly, orientation).expect("a view solved in");
                        for action in solution.actions {
                            if action.orientation != current {
                                built.turns.push((action.instance, action.orientation));
                                current = action.orientation;
                            }
                            placed[action.instance] = true;
                            let b = geo.parts[action.instance].bounds;
                            let centre = (b.min + b.max) / 2.0;
                            built.travel += tool_at.map_or(0.0, |p: Vector3<f64>| (centre - p).norm());
                            tool_at = Some(centre);
                            built.actions.push(action);
                        }
                    }
                    step_index += steps_used;
                }
                Err(failure) => {
                    built.optimal = false;
                    built.infeasible = Some(Infeasible {
                        assembly: self.assembly,
                        step: step_index,
                        parts: failure.parts,
                        why: failure.why,
                        relaxing: None,
                        relaxed: self.relax,
                        turning: None,
                        could_turn: can_turn,
                        orientation: current,
                    });
                    // What follows depends on this step: sequencing it would only report
                    // the same problem again.
                    break;
                }
            }
        }
        built
    }

    /// `members` placed now in `orientation`, as one step ([`Views::problem`]).
    fn solve_in(
        &self,
        orientation: Orientation,
        members: &[usize],
        placed: &[bool],
        can_turn: bool,
        budget: &mut search::Budget,
        tool_at: Option<Vector3<f64>>,
    ) -> Result<search::Solution, search::Failure> {
        match self.problem(orientation, members, placed, can_turn) {
            Some(problem) => problem.solve(self.which, budget, tool_at),
            None => Err(search::Failure { parts: Vec::new(), why: Unbuildable::Proved { minimal: false } }),
        }
    }

    /// `members`, which do not go in the way the assembly sits (`failure` says why), with
    /// the assembly turned: the whole of them one other way, else in phases found by the
    /// search across views or, where it fails, one view at a time.
    #[allow(clippy::too_many_arguments)]
    fn turned(
        &self,
        current: Orientation,
        orientations: &[Orientation],
        members: &[usize],
        placed: &[bool],
        budget: &mut search::Budget,
        tool_at: Option<Vector3<f64>>,
        failure: search::Failure,
    ) -> Result<Vec<(Orientation, search::Solution)>, search::Failure> {
        let whole = orientations.iter().filter(|&&o| o != current).find_map(|&o| {
            let mut probe = self.probe(budget)?;
            let found = self.solve_in(o, members, placed, true, &mut probe, tool_at);
            self.spent(budget, &probe);
            found.ok().map(|s| vec![(o, s)])
        });
        if let Some(found) = whole {
            return Ok(found);
        }
        let tool_bits = tool_at.map(|p: Vector3<f64>| [p.x.to_bits(), p.y.to_bits(), p.z.to_bits()]);
        let key = (self.assembly, current, members.to_vec(), placed.to_vec(), tool_bits);
        let failed_before = self.failed_turns.is_some_and(|f| f.borrow().contains(&key));
        if failed_before || self.dead_every_way(orientations, members, placed) {
            return Err(failure);
        }
        let (phases, gave_up) = match self.turning_over(current, orientations, members, placed, budget) {
            Ok(phases) => (Some(phases), None),
            // Proved over every view, building in phases, view by view, cannot do better,
            // unless its first phase may stand on the fixture at another level in another
            // view, which the search across views only tries in the view it starts in.
            Err(TurningFailed::Proved) if !self.may_start_on_a_floor(placed) => (None, None),
            Err(failed) => {
                let phases = self.in_phases(current, orientations, members, placed, budget, tool_at);
                (phases, if let TurningFailed::OutOfBudget(left) = failed { Some(left) } else { None })
            }
        };
        if let (None, Some(failed)) = (&phases, self.failed_turns)
            && !budget.cancelled()
        {
            failed.borrow_mut().insert(key);
        }
        phases.ok_or_else(|| match gave_up {
            Some(left) => gave_up_turning(failure, &left, members.len()),
            None => failure,
        })
    }

    /// Under `relax_steps`, step `step` (proved impossible where it stands) built together
    /// with the groups of steps before it, from where the nearest such group began, back
    /// at most [`MAX_MERGED_STEPS`] steps: the index into `begun` gone back to, and the
    /// phases that build all of them.
    fn with_steps_before(
        &self,
        begun: &[Begun],
        step: usize,
        orientations: &[Orientation],
        can_turn: bool,
        budget: &mut search::Budget,
    ) -> Option<(usize, Vec<(Orientation, search::Solution)>)> {
        let assembly = self.model.assembly(self.assembly);
        // The last entry is the failed step's own.
        let earlier = begun.len().checked_sub(1)?;
        for k in (0..earlier).rev() {
            let from = &begun[k];
            if step - from.step > MAX_MERGED_STEPS || budget.cancelled() {
                break;
            }
            let merged: Vec<usize> = assembly.steps[from.step..=step].iter().flat_map(|s| s.members.clone()).collect();
            let found = match self.solve_in(from.current, &merged, &from.placed, can_turn, budget, from.tool_at) {
                Ok(solution) => Ok(vec![(from.current, solution)]),
                Err(failure) if can_turn => {
                    self.turned(from.current, orientations, &merged, &from.placed, budget, from.tool_at, failure)
                }
                Err(failure) => Err(failure),
            };
            if let Ok(phases) = found {
                return Some((k, phases));
            }
        }
        None
    }

    /// Whether some part goes in in no orientation, whatever the order. What makes a part
    /// dead in a view (no grasp free of the placed parts, held only by joints the tool
    /// cannot make, lowered through a placed part) stays so as more parts go in, so no
    /// sequence of turns helps.
    fn dead_every_way(&self, orientations: &[Orientation], members: &[usize], placed: &[bool]) -> bool {
        let mut dead_everywhere: Option<Vec<usize>> = None;
        for &o in orientations {
            let Some(problem) = self.problem(o, members, placed, true) else { continue };
            let dead = problem.dead_instances();
            dead_everywhere = Some(match dead_everywhere {
                None => dead,
                Some(before) => before.into_iter().filter(|i| dead.contains(i)).collect(),
            });
        }
        dead_everywhere.is_some_and(|d| !d.is_empty())
    }

    /// A step that no one orientation builds, as phases, from a search over the orders
    /// that turn the assembly between parts ([`search::turning`]). Where it finds none:
    /// whether that is proved, or the members its deepest attempt left when it ran out of
    /// its budget ([`TURNING_SHARE`]).
    fn turning_over(
        &self,
        start: Orientation,
        orientations: &[Orientation],
        members: &[usize],
        placed: &[bool],
        budget: &mut search::Budget,
    ) -> Result<Vec<(Orientation, search::Solution)>, TurningFailed> {
        let mut problems = Vec::new();
        for &o in orientations {
            if let Some(problem) = self.problem(o, members, placed, true) {
                problems.push(search::ViewProblem { problem, orientation: o, opening: false });
            }
        }
        let first = problems.iter().position(|p| p.orientation == start).ok_or(TurningFailed::NotSetUp)?;
        // An interlocking assembly not yet begun may also start on the fixture at another
        // level.
        for floor in self.floors(start, members, placed) {
            if let Some(problem) = self.problem_on(start, members, placed, true, Some(floor)) {
                problems.push(search::ViewProblem { problem, orientation: start, opening: true });
            }
        }
        let mut own = budget.share(TURNING_SHARE);
        let outcome = search::turning(&problems, first, &mut own);
        budget.nodes += own.nodes;
        match outcome {
            search::Turning::Found(phases) => {
                Ok(phases.into_iter().map(|phase| (problems[phase.view].orientation, phase.solution)).collect())
            }
            search::Turning::Infeasible => Err(TurningFailed::Proved),
            search::Turning::OutOfBudget { left } => {
                Err(TurningFailed::OutOfBudget(left.into_iter().map(|l| members[l]).collect()))
            }
        }
    }

    /// A step that no one orientation builds, as phases: each time, the orientation that
    /// places the most of the parts left (the current one on a tie), found by leaving out
    /// the parts that stop each solve until the rest goes in. `None` when some parts go
    /// in no way at all.
    fn in_phases(
        &self,
        start: Orientation,
        orientations: &[Orientation],
        members: &[usize],
        placed: &[bool],
        budget: &mut search::Budget,
        tool_at: Option<Vector3<f64>>,
    ) -> Option<Vec<(Orientation, search::Solution)>> {
        let mut placed = placed.to_vec();
        let mut left: Vec<usize> = members.to_vec();
        let mut current = start;
        let mut phases = Vec::new();
        let mut tool_at = tool_at;
        while !left.is_empty() {
            if phases.len() >= MAX_PHASES {
                return None;
            }
            let mut best: Option<(Orientation, search::Solution)> = None;
            let mut order: Vec<Orientation> = vec![current];
            order.extend(orientations.iter().copied().filter(|&o| o != current));
            for o in order {
                if let Some(solution) = self.largest_part(o, &left, &placed, budget, tool_at)
                    && let Some(solution) = self.safe_prefix(orientations, &left, &placed, solution)
                    && best.as_ref().is_none_or(|(bo, b)| self.held(o, &solution, &placed) > self.held(*bo, b, &placed))
                {
                    best = Some((o, solution));
                }
                if budget.cancelled() {
                    return None;
                }
            }
            let (o, solution) = best?;
            for action in &solution.actions {
                placed[action.instance] = true;
                left.retain(|&i| i != action.instance);
            }
            if let Some(last) = solution.actions.last() {
                let b = self.geometry.view(self.assembly, o)?.parts[last.instance].bounds;
                tool_at = Some((b.min + b.max) / 2.0);
            }
            current = o;
            phases.push((o, solution));
        }
        Some(phases)
    }

    /// `solution` (a phase of `left`), or its longest beginning after which none of the
    /// parts still left is dead every way: a phase that walls in the parts left (a plate
    /// that hangs under the others, lowered into place once they are turned over, whose
    /// grasps the parts around it would block) is cut back before those parts go in.
    /// Deadness only grows as parts go in, so the longest such beginning is found by
    /// bisection. `None` when even its first action walls some part in.
    fn safe_prefix(
        &self,
        orientations: &[Orientation],
        left: &[usize],
        placed: &[bool],
        mut solution: search::Solution,
    ) -> Option<search::Solution> {
        let walls_in = |count: usize| {
            let mut after = placed.to_vec();
            solution.actions[..count].iter().for_each(|a| after[a.instance] = true);
            let rest: Vec<usize> = left.iter().copied().filter(|&i| !after[i]).collect();
            !rest.is_empty() && self.dead_every_way(orientations, &rest, &after)
        };
        let all = solution.actions.len();
        if !walls_in(all) {
            return Some(solution);
        }
        if walls_in(1) {
            return None;
        }
        // walls_in(low) is false and walls_in(high) true.
        let (mut low, mut high) = (1, all);
        while high - low > 1 {
            let middle = (low + high) / 2;
            if walls_in(middle) {
                high = middle;
            } else {
                low = middle;
            }
        }
        solution.actions.truncate(low);
        solution.optimal = false;
        Some(solution)
    }

    /// The most parts of `left` that go in in `orientation`, now, with the rest left for
    /// later turns: `None` if none do.
    fn largest_part(
        &self,
        orientation: Orientation,
        left: &[usize],
        placed: &[bool],
        budget: &mut search::Budget,
        tool_at: Option<Vector3<f64>>,
    ) -> Option<search::Solution> {
        let mut best = self.largest_part_on(orientation, left, placed, budget, tool_at, None);
        for floor in self.floors(orientation, left, placed) {
            if best.as_ref().is_some_and(|b| b.actions.len() == left.len()) || budget.cancelled() {
                break;
            }
            let found = self.largest_part_on(orientation, left, placed, budget, tool_at, Some(floor));
            if found.as_ref().is_some_and(|f| {
                best.as_ref().is_none_or(|b| self.held(orientation, f, placed) > self.held(orientation, b, placed))
            }) {
                best = found;
            }
        }
        best
    }

    /// How much of the build a phase advances, to compare phases by: the parts it places,
    /// less those that stand on the fixture alone, joined to or resting on nothing
    /// placed (two wheels set down apart are no progress towards the car they belong to),
    /// the first part of an assembly excepted.
    fn held(&self, orientation: Orientation, solution: &search::Solution, placed: &[bool]) -> (usize, usize) {
        let Some(geo) = self.geometry.view(self.assembly, orientation) else { return (0, 0) };
        let mut present = placed.to_vec();
        solution.actions.iter().for_each(|a| present[a.instance] = true);
        let first_of_all = !placed.iter().any(|&p| p);
        let alone = |i: usize| {
            let part = &geo.parts[i];
            !part.joins.iter().any(|j| present[j.other]) && !part.supporters.iter().any(|&s| present[s])
        };
        let loose = solution.actions.iter().filter(|a| alone(a.instance)).count();
        let loose = if first_of_all { loose.saturating_sub(1) } else { loose };
        (solution.actions.len() - loose, solution.actions.len())
    }

    /// Whether the assembly may still stand on the fixture at a level other than its
    /// lowest ([`Views::floors`]): an interlocking one of which nothing is built yet.
    fn may_start_on_a_floor(&self, placed: &[bool]) -> bool {
        self.model.assembly(self.assembly).interlocking && !placed.iter().any(|&p| p)
    }

    /// Where else the fixture may hold an interlocking assembly of which nothing is placed
    /// yet: at the undersides of `members` above the lowest, those of the most parts first
    /// (at most [`MAX_FLOORS`]). A chassis goes on the fixture first, and the wheels that hang
    /// below it go on once it is turned over.
    fn floors(&self, orientation: Orientation, members: &[usize], placed: &[bool]) -> Vec<f64> {
        let Some(geo) = self.geometry.view(self.assembly, orientation) else { return Vec::new() };
        if !self.may_start_on_a_floor(placed) {
            return Vec::new();
        }
        let mut bottoms: Vec<f64> = members.iter().map(|&m| geo.parts[m].bounds.min.z).collect();
        bottoms.sort_by(f64::total_cmp);
        // Each level with the number of parts whose undersides are there.
        let mut levels: Vec<(f64, usize)> = Vec::new();
        for b in bottoms {
            match levels.last_mut() {
                Some((level, count)) if b - *level <= 2.0 * crate::geometry::TOLERANCE => *count += 1,
                _ => levels.push((b, 1)),
            }
        }
        // The lowest is where the geometry already put the fixture; of the others, those
        // most parts stand at first (a chassis's plates, not the wheels' hubs).
        let mut others = levels.split_off(levels.len().min(1));
        others.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.total_cmp(&b.0)));
        others.into_iter().take(MAX_FLOORS).map(|(level, _)| level).collect()
    }

    fn largest_part_on(
        &self,
        orientation: Orientation,
        left: &[usize],
        placed: &[bool],
        budget: &mut search::Budget,
        tool_at: Option<Vector3<f64>>,
        floor: Option<f64>,
    ) -> Option<search::Solution> {
        let mut members: Vec<usize> = left.to_vec();
        while !members.is_empty() {
            // Bounded: a probe that would take longer than the search counts as a no.
            self.probes.set(self.probes.get() + 1);
            if self.probes.get() > MAX_PROBES {
                return None;
            }
            let problem = self.problem_on(orientation, &members, placed, true, floor)?;
            // Parts that go in in no order this way are left out together.
            let dead = problem.dead_instances();
            if !dead.is_empty() {
                members.retain(|i| !dead.contains(i));
                continue;
            }
            if members.len() <= SEARCHED_PHASE {
                // A small set: search it, and where no order places all, leave out one
                // part at a time (the last the failure names), so that the rest may go in.
                let mut probe = self.probe(budget)?;
                let found = problem.solve(self.which, &mut probe, tool_at);
                self.spent(budget, &probe);
                match found {
                    Ok(solution) => return Some(solution),
                    Err(failure) => {
                        let last = failure.parts.last().map(|(i, _)| *i);
                        match last.and_then(|l| members.iter().position(|&i| i == l)) {
                            Some(k) => {
                                members.remove(k);
                            }
                            None => {
                                members.pop();
                            }
                        }
                    }
                }
            } else {
                // A big one, where each search costs the most: what a greedy order places,
                // lowest first, before it is stuck goes in for sure. Where nothing at all
                // is ready (nothing stands on the fixture this way), nothing does.
                let prefix = problem.greedy_prefix();
                if prefix.is_empty() {
                    return None;
                }
                if prefix.len() == members.len() {
                    let mut probe = self.probe(budget)?;
                    let found = problem.solve(self.which, &mut probe, tool_at);
                    self.spent(budget, &probe);
                    return found.ok();
                }
                members = prefix;
            }
            if budget.cancelled() {
                return None;
            }
        }
        None
    }
}
