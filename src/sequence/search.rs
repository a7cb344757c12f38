//! The search inside one step: problem set-up, the exact dynamic programme, the
//! most-constrained-first heuristic and the reference greedy.

use std::collections::HashMap;

use nalgebra::Vector3;

mod complete;
mod forced;
mod turning;

pub use turning::{Turning, ViewProblem, turning};

use super::Action;
use super::reason::{Obstruction, Order, OtherStep};
use crate::cancel::Cancel;
use crate::geometry::{AssemblyGeometry, Reach, UnionFind};
use crate::graph::{AssemblyGraph, EdgeKind};
use crate::model::{GraspId, Model, Objective, Sequencer};

/// Largest component solved exactly (placed-sets are `u64` masks).
const EXACT_LIMIT: usize = 64;

/// How far (in positions) travel shortening moves one action, and how many sweeps it
/// makes over a step: bounded, so that it stays linear in the step's size.
const TRAVEL_WINDOW: usize = 24;
const TRAVEL_SWEEPS: usize = 8;

pub use crate::model::NODES_PER_SECOND;

/// The search's allowance, in nodes; the same on every machine.
pub struct Budget {
    node_budget: u64,
    pub nodes: u64,
    pub exhausted: bool,
    /// Looked at every [`CANCEL_EVERY`] nodes; once set, the budget counts as spent.
    cancel: Cancel,
    /// A failure is explained (its smallest conflicting set searched for); a probe, which
    /// only asks yes or no, skips that.
    explain: bool,
}

/// How many nodes go between two looks at the cancel flag: a few microseconds of search.
const CANCEL_EVERY: u64 = 1024;

impl Budget {
    pub fn new(which: &Sequencer, cancel: &Cancel) -> Budget {
        let node_budget = match which {
            Sequencer::Exact { time_budget, node_budget } => {
                let from_time = (time_budget.max(0.0) * NODES_PER_SECOND).min(u64::MAX as f64) as u64;
                (*node_budget).min(from_time)
            }
            Sequencer::Greedy => u64::MAX,
        };
        Budget { node_budget, nodes: 0, exhausted: false, cancel: cancel.clone(), explain: true }
    }

    /// A budget as large as this one was at the start, for a search that must run even
    /// when this one is spent.
    pub(super) fn fresh(&self) -> Budget {
        Budget {
            node_budget: self.node_budget,
            nodes: 0,
            exhausted: false,
            cancel: self.cancel.clone(),
            explain: self.explain,
        }
    }

    /// A budget of `per_mille` thousandths of this one's nodes, for one search that must
    /// leave the rest to the others.
    pub fn share(&self, per_mille: u64) -> Budget {
        self.probe(self.node_budget.saturating_mul(per_mille) / 1000)
    }

    /// A small budget for a probe (which part of a step goes in turned some way): a search
    /// it cannot finish counts as a failure, and its own fresh budgets are as small.
    pub fn probe(&self, nodes: u64) -> Budget {
        Budget {
            node_budget: nodes.min(self.node_budget),
            nodes: 0,
            exhausted: false,
            cancel: self.cancel.clone(),
            explain: false,
        }
    }

    /// Whether the compile was cancelled.
    pub fn cancelled(&self) -> bool {
        self.cancel.is_cancelled()
    }

    /// Counts a node; false once the budget is spent.
    fn tick(&mut self) -> bool {
        self.nodes += 1;
        if self.nodes > self.node_budget || (self.nodes.is_multiple_of(CANCEL_EVERY) && self.cancel.is_cancelled()) {
            self.exhausted = true;
        }
        !self.exhausted
    }
}

#[derive(Clone, Debug)]
struct Opt {
    option: usize,
    grasp: GraspId,
    fallback: bool,
    cost: f64,
    /// Local parts that, if placed first, make this option collide.
    conflicts: Vec<usize>,
}

#[derive(Clone, Debug)]
struct Part {
    instance: usize,
    /// Usable options, most preferred first.
    options: Vec<Opt>,
    /// Local parts that must be placed before this one.
    preds: Vec<usize>,
    /// Of them, those the file puts first (the rest are there because this part's
    /// insertion would hit them): a bound in every view, where those are this view's.
    told_after: Vec<usize>,
    /// Local parts this one's insertion sweep hits in this view.
    hits: Vec<usize>,
    /// Local supporters.
    supporters: Vec<usize>,
    /// On the build surface, or on a part of an earlier step.
    supported: bool,
    /// Sideways joints to local parts, which the tool can make in neither order, with the
    /// partner (local) and the way, in words.
    awkward: Vec<(usize, String)>,
    position: Vector3<f64>,
}

pub struct StepProblem {
    /// The view the step is solved in.
    orientation: crate::geometry::Orientation,
    /// The plan's objective puts total grasp cost before the number of fallbacks.
    cost_first: bool,
    /// The objective lists travel (always last).
    shorten_travel: bool,
    parts: Vec<Part>,
    /// Parts that cannot be placed in any order, with the reason.
    dead: Vec<(usize, Obstruction)>,
}

/// Why a step has no order, with the parts concerned and what stands in the way of each.
pub struct Failure {
    pub parts: Vec<(usize, Vec<Obstruction>)>,
    pub why: Unbuildable,
}

/// How sure the sequencer is that a step cannot be built.
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum Unbuildable {
    /// Every order was ruled out; `minimal`: removing any one of the parts makes the rest
    /// buildable.
    Proved { minimal: bool },
    /// The greedy baseline got stuck; an order may exist.
    GreedyStuck,
    /// The search ran out of its budget; the deepest attempt placed `placed` of the `of`
    /// parts of a component, and the parts named are those it left.
    OutOfBudget { placed: usize, of: usize },
}

pub struct Solution {
    pub actions: Vec<Action>,
    pub optimal: bool,
}

/// Per option of a part, the parts it collides with (in a component's indices).
type OptionConflicts = Vec<Vec<u32>>;

/// `(fallbacks, cost)`, compared in that order.
#[derive(Copy, Clone, Debug, PartialEq)]
struct Score {
    fallbacks: u32,
    cost: f64,
}

impl Score {
    const ZERO: Score = Score { fallbacks: 0, cost: 0.0 };

    fn add(self, o: &Opt) -> Score {
        Score { fallbacks: self.fallbacks + o.fallback as u32, cost: self.cost + o.cost }
    }

    /// Fewer fallbacks, then lower cost; or the other way round when `cost_first`.
    fn better(self, other: Score, cost_first: bool) -> bool {
        let fewer_fallbacks = self.fallbacks < other.fallbacks;
        let cheaper = self.cost < other.cost - 1e-9;
        let same_cost = (self.cost - other.cost).abs() <= 1e-9;
        if cost_first {
            cheaper || (same_cost && fewer_fallbacks)
        } else {
            fewer_fallbacks || (self.fallbacks == other.fallbacks && cheaper)
        }
    }

    fn same(self, other: Score) -> bool {
        self.fallbacks == other.fallbacks && (self.cost - other.cost).abs() <= 1e-9
    }
}

/// What is built when a step problem is set up, and how the rest stands.
#[derive(Copy, Clone)]
pub struct Situation<'a> {
    /// Per instance of the assembly: whether it is placed.
    pub placed: &'a [bool],
    /// Per instance: not placed, not a member, and left for a later turn of the
    /// assembly, so what its insertion in this view would hit does not bind the members.
    pub deferred: &'a [bool],
    /// Where the fixture holds the assembly (an underside height in the view), where the
    /// caller chose it; else where the geometry put it.
    pub floor: Option<f64>,
}

impl StepProblem {
    pub fn new(
        model: &Model,
        geo: &AssemblyGeometry,
        graph: &AssemblyGraph,
        reach: &Reach,
        members: &[usize],
        situation: &Situation,
    ) -> StepProblem {
        let Situation { placed, deferred, floor } = *situation;
        let rank = |o: Objective| model.plan.objective.iter().position(|x| *x == o).unwrap_or(usize::MAX);
        let cost_first = rank(Objective::Cost) < rank(Objective::Fallbacks);
        let shorten_travel = model.plan.objective.contains(&Objective::Travel);
        // Each member's place in `members`, by instance: looked up for every edge.
        let mut slot = vec![usize::MAX; geo.parts.len()];
        for (l, &i) in members.iter().enumerate() {
            slot[i] = l;
        }
        let local = |i: usize| slot.get(i).copied().filter(|&l| l != usize::MAX);
        let mut grasp_hits: HashMap<(usize, GraspId), Vec<usize>> = HashMap::new();
        let mut preds: Vec<Vec<usize>> = vec![Vec::new(); members.len()];
        let mut told_after: Vec<Vec<usize>> = vec![Vec::new(); members.len()];
        let mut hits: Vec<Vec<usize>> = vec![Vec::new(); members.len()];
        let mut dead: Vec<(usize, Obstruction)> = Vec::new();
        // Held by nothing but joints the tool cannot make from above (it hangs, or joins
        // sideways): no order builds it in this orientation.
        // Where the fixture holds the assembly: where the geometry put it, or, for an
        // assembly of which nothing is placed yet, at the underside the caller chose.
        let on_base = |part: &crate::geometry::Placed| match floor {
            Some(floor) => (part.bounds.min.z - floor).abs() <= 2.0 * crate::geometry::TOLERANCE,
            None => part.on_base,
        };
        let needs_turning =
            |part: &crate::geometry::Placed| !on_base(part) && part.supporters.is_empty() && !part.joins.is_empty();
        let mut touching: Vec<&crate::graph::Edge> = Vec::new();
        for &i in members {
            touching.extend(graph.edges_from(i));
            touching.extend(graph.edges_to(i).filter(|e| local(e.from).is_none()));
        }
        for e in touching {
            match e.kind {
                EdgeKind::Grasp => {
                    if let Some(g) = e.grasp {
                        grasp_hits.entry((e.from, g)).or_default().push(e.to);
                    }
                }
                EdgeKind::Blocks | EdgeKind::Before => {
                    let order = if e.kind == EdgeKind::Blocks { Order::Blocks } else { Order::Before };
                    let across = |other| {
                        let hangs =
                            order == Order::Blocks && other == OtherStep::Later && needs_turning(&geo.parts[e.from]);
                        Obstruction::AcrossSteps { order, first: e.from, then: e.to, other, first_hangs: hangs }
                    };
                    match (local(e.from), local(e.to)) {
                        (Some(a), Some(b)) => {
                            preds[b].push(a);
                            match order {
                                Order::Blocks => hits[a].push(b),
                                Order::Before => told_after[b].push(a),
                            }
                        }
                        (Some(a), None) if placed[e.to] => dead.push((a, across(OtherStep::Earlier))),
                        // A part of this step left for a later turn of the assembly is
                        // checked in its own view when it goes in; what its insertion
                        // here would hit does not bind.
                        (None, Some(_)) if deferred[e.from] && order == Order::Blocks => {}
                        (None, Some(b)) if !placed[e.from] => dead.push((b, across(OtherStep::Later))),
                        _ => {}
                    }
                }
                EdgeKind::Support | EdgeKind::Contact | EdgeKind::Connection => {}
            }
        }
        let mut parts = Vec::with_capacity(members.len());
        for (l, &i) in members.iter().enumerate() {
            let placed_part = &geo.parts[i];
            let mut options = Vec::new();
            let mut killed = Vec::new();
            for (oi, option) in placed_part.grasps.iter().enumerate() {
                if !reach.usable(geo.assembly, geo.orientation, i, oi) {
                    continue;
                }
                let hits = grasp_hits.get(&(i, option.grasp)).map(Vec::as_slice).unwrap_or(&[]);
                let grasp = model.grasp(option.grasp);
                let mut earlier: Vec<usize> = hits.iter().copied().filter(|&a| placed[a]).collect();
                earlier.sort_unstable();
                earlier.dedup();
                if !earlier.is_empty() {
                    killed.push((option.grasp, earlier));
                    continue;
                }
                let conflicts = hits.iter().filter_map(|&a| local(a)).collect();
                options.push(Opt {
                    option: oi,
                    grasp: option.grasp,
                    fallback: grasp.fallback,
                    cost: grasp.cost,
                    conflicts,
                });
            }
            // Most preferred first, under the plan's objective: the search relies on the
            // first free option being the best one.
            let key = |o: &Opt| {
                if cost_first { (o.cost, o.fallback as u8 as f64) } else { (o.fallback as u8 as f64, o.cost) }
            };
            options.sort_by(|a, b| key(a).partial_cmp(&key(b)).unwrap_or(std::cmp::Ordering::Equal));
            if options.is_empty() {
                let unreachable = reach.dropped(geo.assembly, geo.orientation, i);
                let dropped = placed_part.dropped.iter().map(|(g, why)| (*g, why)).chain(unreachable);
                let dropped = dropped.map(|(g, why)| (g, why.clone())).collect();
                dead.push((l, Obstruction::NoGrasp { hits_earlier: killed, dropped }));
            }
            let supported = on_base(placed_part) || placed_part.supporters.iter().any(|&s| placed[s]);
            let supporters: Vec<usize> = placed_part.supporters.iter().filter_map(|&s| local(s)).collect();
            if needs_turning(placed_part) {
                let joins = placed_part.joins.iter().map(|j| (j.other, j.direction_words())).collect();
                dead.push((l, Obstruction::OnlyJoins { joins }));
            } else if !supported && supporters.is_empty() {
                dead.push((l, Obstruction::RestsOnLaterSteps));
            }
            // Sideways: neither part can be placed after the other. (A joint made upwards
            // only orders the two, as a part resting on another does.)
            let awkward = placed_part
                .joins
                .iter()
                .filter(|j| j.direction.z.abs() < crate::geometry::DOWN_TOLERANCE && !placed_part.joins_down(j.other))
                .filter_map(|j| local(j.other).map(|o| (o, j.direction_words())))
                .collect();
            let b = placed_part.bounds;
            parts.push(Part {
                instance: i,
                options,
                preds: std::mem::take(&mut preds[l]),
                told_after: std::mem::take(&mut told_after[l]),
                hits: std::mem::take(&mut hits[l]),
                supporters,
                supported,
                awkward,
                position: (b.min + b.max) / 2.0,
            });
        }
        dead.sort_by_key(|(l, _)| *l);
        dead.dedup_by_key(|(l, _)| *l);
        StepProblem { cost_first, shorten_travel, orientation: geo.orientation, parts, dead }
    }

    /// The instances a greedy order places before it is stuck (all of them when it is
    /// not): a set that surely goes in, for splitting a step into turns.
    pub fn greedy_prefix(&self) -> Vec<usize> {
        if !self.dead.is_empty() {
            return Vec::new();
        }
        let mut placed = vec![false; self.parts.len()];
        let mut out = Vec::new();
        loop {
            let is_placed = |x: usize| placed[x];
            // Lowest first: what goes on top of a part covers it, and its grasps with it.
            let next = (0..self.parts.len())
                .filter(|&b| !placed[b] && self.ready(b, &is_placed, &|_| true).is_some())
                .min_by(|&a, &b| self.parts[a].position.z.total_cmp(&self.parts[b].position.z));
            let Some(b) = next else { break };
            placed[b] = true;
            out.push(self.parts[b].instance);
        }
        out
    }

    /// For the local parts `component` lists (`index` gives each local part's place
    /// there, `u32::MAX` outside): each one's options' colliding parts among them, sorted,
    /// and each one's victims, `(part, option)` pairs it makes collide once placed; all in
    /// the component's indices.
    fn conflicts_within(&self, component: &[usize], index: &[u32]) -> (Vec<OptionConflicts>, Vec<Vec<(u32, u32)>>) {
        let mut victims = vec![Vec::new(); component.len()];
        let mut options = Vec::with_capacity(component.len());
        for (c, &l) in component.iter().enumerate() {
            let mine: Vec<Vec<u32>> = self.parts[l]
                .options
                .iter()
                .map(|o| {
                    let mut v: Vec<u32> = o.conflicts.iter().map(|&x| index[x]).filter(|&x| x != u32::MAX).collect();
                    v.sort_unstable();
                    v.dedup();
                    v
                })
                .collect();
            for (o, conflicts) in mine.iter().enumerate() {
                for &x in conflicts {
                    victims[x as usize].push((c as u32, o as u32));
                }
            }
            options.push(mine);
        }
        (options, victims)
    }

    /// Each of `component`'s local parts' rank by height (0 = lowest; ties in its order).
    fn height_ranks(&self, component: &[usize]) -> Vec<u32> {
        let mut by_height: Vec<u32> = (0..component.len() as u32).collect();
        by_height.sort_by(|&a, &b| {
            let za = self.parts[component[a as usize]].position.z;
            let zb = self.parts[component[b as usize]].position.z;
            za.total_cmp(&zb).then(a.cmp(&b))
        });
        let mut height = vec![0; component.len()];
        for (rank, &c) in by_height.iter().enumerate() {
            height[c as usize] = rank as u32;
        }
        height
    }

    /// The instances that go in in no order (in this view), whatever the others do.
    pub fn dead_instances(&self) -> Vec<usize> {
        self.dead.iter().map(|(l, _)| self.parts[*l].instance).collect()
    }

    /// The step's order, or why there is none.
    /// `start` is where the tool last placed a part, for travel.
    pub fn solve(
        &self,
        which: &Sequencer,
        budget: &mut Budget,
        start: Option<Vector3<f64>>,
    ) -> Result<Solution, Failure> {
        if !self.dead.is_empty() {
            let parts = self.dead.iter().map(|(l, why)| (self.parts[*l].instance, vec![why.clone()])).collect();
            return Err(Failure { parts, why: Unbuildable::Proved { minimal: true } });
        }
        self.order(which, budget, start).map_err(|(set, among, why)| Failure { parts: self.explain(&set, &among), why })
    }

    /// `solve` for a step without dead parts; a failure names local parts.
    fn order(
        &self,
        which: &Sequencer,
        budget: &mut Budget,
        start: Option<Vector3<f64>>,
    ) -> Result<Solution, (Vec<usize>, Vec<usize>, Unbuildable)> {
        let all: Vec<usize> = (0..self.parts.len()).collect();
        if matches!(which, Sequencer::Greedy) {
            return match self.greedy(&all) {
                Some(order) => Ok(Solution { actions: self.actions(&order), optimal: false }),
                None => Err((all.clone(), all, Unbuildable::GreedyStuck)),
            };
        }
        let mut order = Vec::with_capacity(self.parts.len());
        let mut optimal = true;
        for component in self.components() {
            let exact = if component.len() <= EXACT_LIMIT { Some(self.exact(&component, budget)) } else { None };
            let found = match exact {
                Some(Exact::Solved(order)) => order,
                Some(Exact::Infeasible) if !budget.explain => {
                    return Err((component.clone(), component, Unbuildable::Proved { minimal: false }));
                }
                Some(Exact::Infeasible) => {
                    let (minimal, proved) = self.minimal_infeasible(&component, budget);
                    return Err((minimal.clone(), minimal, Unbuildable::Proved { minimal: proved }));
                }
                Some(Exact::OutOfBudget) | None => match self.without_proof(&component, budget) {
                    Ok((found, proved_optimal)) => {
                        optimal &= proved_optimal;
                        found
                    }
                    Err(failure) => return Err(self.fail(&component, failure, budget)),
                },
            };
            order.extend(found);
        }
        if self.shorten_travel {
            self.shorten(&mut order, start);
        }
        Ok(Solution { actions: self.actions(&order), optimal })
    }

    /// An order for a component the exact programme could not solve: the better of the
    /// heuristic's and greedy's (greedy runs unless the heuristic's meets the lower bound),
    /// else the complete search's. The flag says whether the order is proved optimal.
    fn without_proof(
        &self,
        component: &[usize],
        budget: &mut Budget,
    ) -> Result<(Vec<(usize, usize)>, bool), complete::Outcome> {
        let heuristic = self.heuristic(component);
        if let Some(order) = &heuristic
            && self.meets_bound(order)
        {
            return Ok((heuristic.unwrap_or_default(), true));
        }
        let greedy = self.greedy(component);
        let best = match (heuristic, greedy) {
            (Some(h), Some(g)) => Some(if self.score(&g).better(self.score(&h), self.cost_first) { g } else { h }),
            (h, g) => h.or(g),
        };
        if let Some(order) = best {
            let optimal = self.meets_bound(&order);
            return Ok((order, optimal));
        }
        // Both are stuck, which proves nothing: search every order, on a budget of its own
        // so that a spent exact search still leaves it room.
        let mut own = budget.fresh();
        let outcome = self.complete(component, &mut own);
        budget.nodes += own.nodes;
        match outcome {
            complete::Outcome::Found(order) => {
                let optimal = self.meets_bound(&order);
                Ok((order, optimal))
            }
            other => Err(other),
        }
    }

    /// The failure of a component that `without_proof` could not order: the parts to
    /// name, the parts their reasons may mention, and how sure it is.
    fn fail(
        &self,
        component: &[usize],
        outcome: complete::Outcome,
        budget: &mut Budget,
    ) -> (Vec<usize>, Vec<usize>, Unbuildable) {
        match outcome {
            complete::Outcome::OutOfBudget { stuck } => {
                let why = Unbuildable::OutOfBudget { placed: component.len() - stuck.len(), of: component.len() };
                (stuck, component.to_vec(), why)
            }
            _ if !budget.explain => (component.to_vec(), component.to_vec(), Unbuildable::Proved { minimal: false }),
            _ => {
                // Proved: shrink the set while the budget lasts. A large one loses runs of
                // parts at a time first, halving the run, so that a small conflict among
                // many parts costs a few searches, not one per part; the last round takes
                // out one part at a time.
                let mut own = budget.fresh();
                let mut set: Vec<usize> = component.to_vec();
                let mut minimal = true;
                let mut run = if set.len() > EXACT_LIMIT { set.len() / 2 } else { 1 };
                'shrink: loop {
                    let mut i = 0;
                    while i < set.len() {
                        let end = (i + run).min(set.len());
                        let without: Vec<usize> = set[..i].iter().chain(&set[end..]).copied().collect();
                        match self.complete(&without, &mut own) {
                            complete::Outcome::Infeasible if !without.is_empty() => set = without,
                            complete::Outcome::OutOfBudget { .. } => {
                                minimal = false;
                                break 'shrink;
                            }
                            _ => i = end,
                        }
                    }
                    if run == 1 {
                        break;
                    }
                    run /= 2;
                }
                budget.nodes += own.nodes;
                (set.clone(), set, Unbuildable::Proved { minimal })
            }
        }
    }

    fn score(&self, order: &[(usize, usize)]) -> Score {
        order.iter().fold(Score::ZERO, |s, &(l, o)| s.add(&self.parts[l].options[o]))
    }

    /// Whether a component's order scores the lower bound that ignores interactions
    /// (each part with its best grasp), which proves it optimal.
    fn meets_bound(&self, order: &[(usize, usize)]) -> bool {
        order.iter().all(|&(l, o)| {
            let options = &self.parts[l].options;
            let chosen = &options[o];
            let fewest_fallbacks = options.iter().all(|x| x.fallback >= chosen.fallback);
            let cheapest = options.iter().all(|x| x.cost >= chosen.cost - 1e-9);
            fewest_fallbacks && cheapest
        })
    }

    /// Tool travel: the distance between the centres of consecutive placements.
    fn travel_between(&self, a: Option<Vector3<f64>>, b: Option<usize>) -> f64 {
        match (a, b) {
            (Some(a), Some(b)) => (self.parts[b].position - a).norm(),
            _ => 0.0,
        }
    }

    /// Shortens tool travel without changing any grasp: moves one action at a time to
    /// another position within a window (or-opt) where every constraint still holds and
    /// the path gets shorter, for a bounded number of sweeps. The grasp score is
    /// unchanged, so an optimal order stays optimal.
    fn shorten(&self, order: &mut Vec<(usize, usize)>, start: Option<Vector3<f64>>) {
        let n = order.len();
        if n < 2 {
            return;
        }
        let mut position_of = vec![usize::MAX; self.parts.len()];
        for (k, &(l, _)) in order.iter().enumerate() {
            position_of[l] = k;
        }
        let at = |order: &[(usize, usize)], k: usize| order.get(k).map(|&(l, _)| self.parts[l].position);
        for _ in 0..TRAVEL_SWEEPS {
            let mut improved = false;
            for i in 0..n {
                let (x, xo) = order[i];
                let before_x = if i > 0 { at(order, i - 1) } else { start };
                let after_x = order.get(i + 1).map(|&(l, _)| l);
                let removal_gain = self.travel_between(before_x, Some(x))
                    + self.travel_between(Some(self.parts[x].position), after_x)
                    - after_x.map_or(0.0, |b| self.travel_between(before_x, Some(b)));
                // Neighbours in the list without `x`: the gap `j` lies between r[j-1] and r[j].
                let reduced = |k: usize| if k < i { order.get(k) } else { order.get(k + 1) };
                let mut best: Option<(f64, usize)> = None;
                let lo = i.saturating_sub(TRAVEL_WINDOW);
                let hi = (i + TRAVEL_WINDOW).min(n - 1);
                for j in lo..=hi {
                    if j == i {
                        continue;
                    }
                    let left = if j > 0 { reduced(j - 1).map(|&(l, _)| self.parts[l].position) } else { start };
                    let right = reduced(j).map(|&(l, _)| l);
                    let insertion = self.travel_between(left, Some(x))
                        + self.travel_between(Some(self.parts[x].position), right)
                        - right.map_or(0.0, |b| self.travel_between(left, Some(b)));
                    let delta = insertion - removal_gain;
                    if delta < -1e-9
                        && best.is_none_or(|(d, _)| delta < d)
                        && self.may_move(order, &position_of, i, j, (x, xo))
                    {
                        best = Some((delta, j));
                    }
                }
                if let Some((_, j)) = best {
                    let moved = order.remove(i);
                    order.insert(j, moved);
                    for k in i.min(j)..=i.max(j) {
                        position_of[order[k].0] = k;
                    }
                    improved = true;
                }
            }
            if !improved {
                break;
            }
        }
    }

    /// Whether moving the action at `from` to position `to` keeps every constraint: the
    /// parts it jumps over are the only ones whose relation to it changes.
    fn may_move(
        &self,
        order: &[(usize, usize)],
        position_of: &[usize],
        from: usize,
        to: usize,
        (x, xo): (usize, usize),
    ) -> bool {
        let part = &self.parts[x];
        if to < from {
            // `x` now comes before order[to..from].
            let jumped = &order[to..from];
            if jumped.iter().any(|(y, _)| part.preds.contains(y)) {
                return false;
            }
            if !part.supported && !part.supporters.iter().any(|&s| position_of[s] < to) {
                return false;
            }
            jumped.iter().all(|&(y, yo)| !self.parts[y].options[yo].conflicts.contains(&x))
        } else {
            // `x` now comes after order[from+1..=to].
            let jumped = &order[from + 1..=to];
            let conflicts = &part.options[xo].conflicts;
            jumped.iter().all(|&(y, _)| {
                let other = &self.parts[y];
                !conflicts.contains(&y)
                    && !other.preds.contains(&x)
                    && (other.supported || other.supporters.iter().any(|&s| s != x && position_of[s] < position_of[y]))
            })
        }
    }

    fn actions(&self, order: &[(usize, usize)]) -> Vec<Action> {
        order
            .iter()
            .map(|&(l, o)| {
                let opt = &self.parts[l].options[o];
                Action {
                    instance: self.parts[l].instance,
                    option: opt.option,
                    grasp: opt.grasp,
                    fallback: opt.fallback,
                    orientation: self.orientation,
                    picked: None,
                }
            })
            .collect()
    }

    /// Connected components of the interaction graph, each sorted, in order of their
    /// first part.
    fn components(&self) -> Vec<Vec<usize>> {
        let mut sets = UnionFind::new(self.parts.len());
        for (b, part) in self.parts.iter().enumerate() {
            for &a in part.preds.iter().chain(&part.supporters) {
                sets.union(a, b);
            }
            for o in &part.options {
                for &a in &o.conflicts {
                    sets.union(a, b);
                }
            }
        }
        sets.groups()
    }

    /// Whether `b` may be placed now, and with which option (the most preferred free one).
    fn ready(&self, b: usize, placed: &dyn Fn(usize) -> bool, present: &dyn Fn(usize) -> bool) -> Option<usize> {
        let part = &self.parts[b];
        if part.preds.iter().any(|&p| present(p) && !placed(p)) {
            return None;
        }
        // A supporter outside the sub-problem (dropped while looking for a minimal
        // conflict) counts as there: dropping a part removes its constraints.
        if !part.supported && !part.supporters.iter().any(|&s| !present(s) || placed(s)) {
            return None;
        }
        part.options.iter().position(|o| !o.conflicts.iter().any(|&c| present(c) && placed(c)))
    }

    fn exact(&self, component: &[usize], budget: &mut Budget) -> Exact {
        let bit: HashMap<usize, u32> = component.iter().enumerate().map(|(i, &l)| (l, i as u32)).collect();
        let mask_of = |locals: &mut dyn Iterator<Item = &usize>| {
            locals.filter_map(|x| bit.get(x)).fold(0u64, |m, &k| m | (1 << k))
        };
        let masks: Vec<Masks> = component
            .iter()
            .map(|&l| {
                let part = &self.parts[l];
                let me = bit[&l];
                let hurts = component
                    .iter()
                    .filter(|&&u| {
                        self.parts[u].options.iter().any(|o| o.conflicts.iter().any(|c| bit.get(c) == Some(&me)))
                    })
                    .filter_map(|u| bit.get(u))
                    .fold(0u64, |m, &k| m | (1 << k));
                Masks {
                    hurts,
                    pred: mask_of(&mut part.preds.iter()),
                    sup: mask_of(&mut part.supporters.iter()),
                    // A supporter outside the sub-problem (dropped while looking for a
                    // minimal conflict) counts as there: dropping a part drops its constraints.
                    supported: part.supported || part.supporters.iter().any(|s| !bit.contains_key(s)),
                    options: part.options.iter().map(|o| mask_of(&mut o.conflicts.iter())).collect(),
                }
            })
            .collect();
        let full: u64 = if component.len() == 64 { u64::MAX } else { (1u64 << component.len()) - 1 };
        let mut memo: Memo = Memo::default();
        let mut search = Dp { problem: self, component, masks: &masks, memo: &mut memo, budget, out_of_budget: false };
        let best = search.cost_to_go(0, full);
        if search.out_of_budget {
            return Exact::OutOfBudget;
        }
        let Some(mut remaining) = best else { return Exact::Infeasible };
        // Walk the optimum; among equally good next parts, the nearest to the last one.
        let mut state = 0u64;
        let mut order = Vec::with_capacity(component.len());
        let mut last: Option<Vector3<f64>> = None;
        while state != full {
            let mut choice: Option<(f64, usize, usize, Score)> = None;
            for (i, &l) in component.iter().enumerate() {
                let Some(o) = masks[i].ready(i, state) else { continue };
                let next = state | (1 << i);
                let rest = if next == full { Some(Score::ZERO) } else { memo.get(&next).copied().flatten() };
                let Some(rest) = rest else { continue };
                let total = rest.add(&self.parts[l].options[o]);
                if !total.same(remaining) {
                    continue;
                }
                let travel = last.map_or(0.0, |p| (self.parts[l].position - p).norm());
                if choice.as_ref().is_none_or(|c| travel < c.0 - 1e-12) {
                    choice = Some((travel, l, o, rest));
                }
            }
            let Some((_, l, o, rest)) = choice else { return Exact::Infeasible };
            order.push((l, o));
            state |= 1 << bit[&l];
            last = Some(self.parts[l].position);
            remaining = rest;
        }
        Exact::Solved(order)
    }

    /// Most constrained first: of the parts that can go now, the one whose best free
    /// grasp is best, that takes the last preferred grasp from the fewest others. Keys
    /// are kept in an ordered set and recomputed only around each placed part, so a
    /// step costs O(n log n) for bounded neighbourhoods.
    fn heuristic(&self, component: &[usize]) -> Option<Vec<(usize, usize)>> {
        let n = self.parts.len();
        let mut in_component = vec![false; n];
        for &b in component {
            in_component[b] = true;
        }
        let mut hurt_by: Vec<Vec<usize>> = vec![Vec::new(); n];
        let mut neighbours: Vec<Vec<usize>> = vec![Vec::new(); n];
        let mut successors: Vec<Vec<usize>> = vec![Vec::new(); n];
        for &u in component {
            for o in &self.parts[u].options {
                for &c in &o.conflicts {
                    hurt_by[c].push(u);
                    neighbours[u].push(c);
                }
            }
            for &p in self.parts[u].preds.iter().chain(&self.parts[u].supporters) {
                successors[p].push(u);
            }
        }
        for list in hurt_by.iter_mut().chain(neighbours.iter_mut()).chain(successors.iter_mut()) {
            list.sort_unstable();
            list.dedup();
        }
        let mut placed = vec![false; n];
        type Key = (u64, u32, usize, usize);
        let key_of = |b: usize, placed: &[bool]| -> Option<(Key, usize)> {
            if placed[b] {
                return None;
            }
            let present = |x: usize| in_component[x];
            let o = self.ready(b, &|x| placed[x], &present)?;
            let fallback = self.parts[b].options[o].fallback as u32;
            let alive = |u: usize, with_b: bool| {
                self.parts[u].options.iter().any(|opt| {
                    !opt.fallback && !opt.conflicts.iter().any(|&c| (present(c) && placed[c]) || (with_b && c == b))
                })
            };
            let damage =
                hurt_by[b].iter().filter(|&&u| !placed[u] && u != b && alive(u, false) && !alive(u, true)).count();
            let cost = if self.cost_first { (self.parts[b].options[o].cost * 1e6).round() as u64 } else { 0 };
            Some(((cost, fallback, damage, b), o))
        };
        let mut keys: Vec<Option<(Key, usize)>> = vec![None; n];
        let mut queue: std::collections::BTreeSet<(Key, usize)> = std::collections::BTreeSet::new();
        for &b in component {
            keys[b] = key_of(b, &placed);
            if let Some((k, o)) = keys[b] {
                queue.insert((k, o));
            }
        }
        let mut order = Vec::with_capacity(component.len());
        while order.len() < component.len() {
            let (key, o) = queue.pop_first()?;
            let b = key.3;
            placed[b] = true;
            keys[b] = None;
            order.push((b, o));
            let mut affected: Vec<usize> = Vec::new();
            affected.extend(&successors[b]);
            affected.extend(&neighbours[b]);
            for &u in &hurt_by[b] {
                affected.push(u);
                affected.extend(&neighbours[u]);
            }
            affected.sort_unstable();
            affected.dedup();
            for u in affected {
                if placed[u] || !in_component[u] {
                    continue;
                }
                let fresh = key_of(u, &placed);
                if fresh != keys[u] {
                    if let Some(old) = keys[u] {
                        queue.remove(&old);
                    }
                    if let Some(new) = fresh {
                        queue.insert(new);
                    }
                    keys[u] = fresh;
                }
            }
        }
        Some(order)
    }

    /// The reference design's ORDERACTIONS: parts in file order, each with its first free
    /// grasp in preference order (the fallback last); the first part that fits goes next.
    fn greedy(&self, all: &[usize]) -> Option<Vec<(usize, usize)>> {
        let mut placed = vec![false; self.parts.len()];
        let mut order = Vec::with_capacity(all.len());
        while order.len() < all.len() {
            let is_placed = |x: usize| placed[x];
            let next = all
                .iter()
                .find_map(|&b| if placed[b] { None } else { self.ready(b, &is_placed, &|_| true).map(|o| (b, o)) });
            let (b, o) = next?;
            placed[b] = true;
            order.push((b, o));
        }
        Some(order)
    }

    /// Deletion filter: drop each part whose removal leaves the rest still unbuildable.
    fn minimal_infeasible(&self, component: &[usize], budget: &mut Budget) -> (Vec<usize>, bool) {
        let mut set: Vec<usize> = component.to_vec();
        let mut i = 0;
        while i < set.len() {
            let mut without = set.clone();
            without.remove(i);
            match self.exact(&without, budget) {
                Exact::Infeasible if !without.is_empty() => set = without,
                Exact::OutOfBudget => return (set, false),
                _ => i += 1,
            }
        }
        (set, true)
    }

    /// What stands in the way of each part of `set` among the parts of `among`.
    fn explain(&self, set: &[usize], among: &[usize]) -> Vec<(usize, Vec<Obstruction>)> {
        let instances =
            |locals: &mut dyn Iterator<Item = usize>| locals.map(|l| self.parts[l].instance).collect::<Vec<_>>();
        set.iter()
            .map(|&l| {
                let part = &self.parts[l];
                let mut reasons: Vec<Obstruction> = part
                    .options
                    .iter()
                    .filter_map(|o| {
                        let parts = instances(&mut o.conflicts.iter().copied().filter(|c| among.contains(c)));
                        (!parts.is_empty()).then_some(Obstruction::GraspHitsIfFirst { grasp: o.grasp, parts })
                    })
                    .collect();
                let awkward: Vec<(usize, String)> = part
                    .awkward
                    .iter()
                    .filter(|(o, _)| among.contains(o))
                    .map(|(o, how)| (self.parts[*o].instance, how.clone()))
                    .collect();
                let preds = instances(
                    &mut part
                        .preds
                        .iter()
                        .copied()
                        .filter(|p| among.contains(p) && !part.awkward.iter().any(|(o, _)| o == p)),
                );
                if !awkward.is_empty() {
                    reasons.push(Obstruction::JoinsAgainstTheTool { joins: awkward });
                }
                if !preds.is_empty() {
                    reasons.push(Obstruction::MustFollow { parts: preds });
                }
                if !part.supported {
                    reasons.push(Obstruction::RestsOn { parts: instances(&mut part.supporters.iter().copied()) });
                }
                if reasons.is_empty() {
                    reasons.push(Obstruction::DependsOnOthers);
                }
                (part.instance, reasons)
            })
            .collect()
    }
}

enum Exact {
    Solved(Vec<(usize, usize)>),
    Infeasible,
    OutOfBudget,
}

/// One part of a component as bit masks over the component.
struct Masks {
    pred: u64,
    sup: u64,
    supported: bool,
    /// Parts with this one among the conflicts of one of their options.
    hurts: u64,
    /// Per option, most preferred first: the parts that make it collide if placed.
    options: Vec<u64>,
}

impl Masks {
    /// The option part `i` would use if placed now, if it may be placed now.
    fn ready(&self, i: usize, state: u64) -> Option<usize> {
        if state & (1 << i) != 0 || self.pred & !state != 0 || !(self.supported || self.sup & state != 0) {
            return None;
        }
        self.options.iter().position(|&conflicts| conflicts & state == 0)
    }
}

/// Placed-set masks are well spread already: a multiply-shift hash is enough.
#[derive(Default)]
struct MaskHasher(u64);

impl std::hash::Hasher for MaskHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 = (self.0 ^ b as u64).wrapping_mul(0x100_0000_01b3);
        }
    }
    fn write_u64(&mut self, v: u64) {
        self.0 = (v ^ (v >> 29)).wrapping_mul(0xbf58_476d_1ce4_e5b9) ^ (v >> 32);
    }
}

type Memo = HashMap<u64, Option<Score>, std::hash::BuildHasherDefault<MaskHasher>>;

struct Dp<'a> {
    problem: &'a StepProblem,
    component: &'a [usize],
    masks: &'a [Masks],
    memo: &'a mut Memo,
    budget: &'a mut Budget,
    out_of_budget: bool,
}

impl Dp<'_> {
    /// The best score of placing everything not in `state`; `None` if impossible.
    fn cost_to_go(&mut self, state: u64, full: u64) -> Option<Score> {
        if state == full {
            return Some(Score::ZERO);
        }
        if let Some(known) = self.memo.get(&state) {
            return *known;
        }
        if !self.budget.tick() {
            self.out_of_budget = true;
            return None;
        }
        // Dominance: a part that can go now with its best grasp and whose placement takes
        // no grasp from any part still to come is placed now in some optimal order, so it
        // is the only branch.
        let forced = (0..self.component.len())
            .find(|&i| self.masks[i].hurts & !state == 0 && self.masks[i].ready(i, state) == Some(0));
        let mut best: Option<Score> = None;
        for i in 0..self.component.len() {
            if forced.is_some_and(|f| f != i) {
                continue;
            }
            let Some(o) = self.masks[i].ready(i, state) else { continue };
            let opt = &self.problem.parts[self.component[i]].options[o];
            if let Some(rest) = self.cost_to_go(state | (1 << i), full) {
                let total = rest.add(opt);
                if best.is_none_or(|b| total.better(b, self.problem.cost_first)) {
                    best = Some(total);
                }
            }
            if self.out_of_budget {
                return None;
            }
        }
        self.memo.insert(state, best);
        best
    }
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::*;

    /// One random part: options as (fallback, conflicts), predecessors, and supporters
    /// (none: on the surface).
    #[derive(Clone, Debug)]
    struct Spec {
        options: Vec<(bool, Vec<usize>)>,
        preds: Vec<usize>,
        supporters: Vec<usize>,
    }

    /// The problem `StepProblem::new` would build: options most preferred first.
    fn problem(specs: &[Spec]) -> StepProblem {
        let parts = specs
            .iter()
            .enumerate()
            .map(|(i, spec)| Part {
                instance: i,
                options: {
                    let mut options: Vec<Opt> = spec
                        .options
                        .iter()
                        .enumerate()
                        .map(|(k, (fallback, conflicts))| Opt {
                            option: k,
                            grasp: GraspId(k as u32),
                            fallback: *fallback,
                            cost: 1.0 + k as f64,
                            conflicts: conflicts.clone(),
                        })
                        .collect();
                    options.sort_by_key(|o| (o.fallback, o.option));
                    options
                },
                preds: spec.preds.clone(),
                told_after: spec.preds.clone(),
                hits: Vec::new(),
                supporters: spec.supporters.clone(),
                supported: spec.supporters.is_empty(),
                awkward: Vec::new(),
                position: Vector3::new(0.0, 0.0, i as f64 * 1e-3),
            })
            .collect();
        StepProblem {
            orientation: crate::geometry::Orientation::ZUp,
            cost_first: false,
            shorten_travel: false,
            parts,
            dead: Vec::new(),
        }
    }

    /// Whether some order places every part: every subset of placed parts tried, written
    /// without any of the search's rules.
    fn brute_force(specs: &[Spec]) -> bool {
        fn feasible(specs: &[Spec], placed: u32, seen: &mut HashMap<u32, bool>) -> bool {
            let n = specs.len();
            if placed == (1u32 << n) - 1 {
                return true;
            }
            if let Some(&known) = seen.get(&placed) {
                return known;
            }
            let has = |x: usize| placed & (1 << x) != 0;
            let result = (0..n).any(|i| {
                let s = &specs[i];
                !has(i)
                    && s.preds.iter().all(|&p| has(p))
                    && (s.supporters.is_empty() || s.supporters.iter().any(|&x| has(x)))
                    && s.options.iter().any(|(_, conflicts)| !conflicts.iter().any(|&c| has(c)))
                    && feasible(specs, placed | (1 << i), seen)
            });
            seen.insert(placed, result);
            result
        }
        feasible(specs, 0, &mut HashMap::new())
    }

    /// A solution's actions as (local part, index into its sorted options).
    fn local_order(problem: &StepProblem, solution: &Solution) -> Vec<(usize, usize)> {
        let option = |a: &Action| problem.parts[a.instance].options.iter().position(|o| o.option == a.option);
        solution.actions.iter().map(|a| (a.instance, option(a).expect("the action's option"))).collect()
    }

    /// Checks an order against the specs on its own terms; returns its fallbacks.
    fn check_order(specs: &[Spec], problem: &StepProblem, order: &[(usize, usize)]) -> u32 {
        let mut placed = vec![false; specs.len()];
        let mut fallbacks = 0;
        for &(l, o) in order {
            let s = &specs[l];
            let opt = &problem.parts[l].options[o];
            assert!(!placed[l], "p{l} placed twice");
            assert!(s.preds.iter().all(|&p| placed[p]), "p{l} before a predecessor");
            assert!(s.supporters.is_empty() || s.supporters.iter().any(|&x| placed[x]), "p{l} unsupported");
            assert!(!opt.conflicts.iter().any(|&c| placed[c]), "p{l}'s grasp hits a placed part");
            placed[l] = true;
            fallbacks += opt.fallback as u32;
        }
        assert!(placed.iter().all(|&p| p), "a part is missing");
        fallbacks
    }

    /// Random parts: each option collides with a few others, predecessors and
    /// supporters come from anywhere (so cycles and dead ends happen).
    fn specs(max: usize, density: f64) -> impl Strategy<Value = Vec<Spec>> {
        (1..=max).prop_flat_map(move |n| {
            let part = (
                prop::collection::vec(
                    (any::<bool>(), prop::collection::vec(0..n, 0..=(density * n as f64) as usize + 1)),
                    1..=3,
                ),
                prop::collection::vec(0..n, 0..=1),
                prop::collection::vec(0..n, 0..=2),
                any::<bool>(),
            );
            prop::collection::vec(part, n).prop_map(|parts| {
                parts
                    .into_iter()
                    .enumerate()
                    .map(|(i, (mut options, preds, supporters, on_surface))| {
                        for (_, conflicts) in &mut options {
                            conflicts.retain(|&c| c != i);
                            conflicts.sort_unstable();
                            conflicts.dedup();
                        }
                        let mut preds: Vec<usize> = preds.into_iter().filter(|&p| p != i).collect();
                        preds.dedup();
                        let mut supporters: Vec<usize> =
                            if on_surface { Vec::new() } else { supporters.into_iter().filter(|&s| s != i).collect() };
                        supporters.sort_unstable();
                        supporters.dedup();
                        Spec { options, preds, supporters }
                    })
                    .collect()
            })
        })
    }

    fn exact(nodes: u64) -> Sequencer {
        Sequencer::Exact { time_budget: 1e6, node_budget: nodes }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(400))]

        /// Small instances: the sequencer finds an order exactly when one exists, never
        /// uses more fallbacks than greedy, and the complete search agrees with brute force.
        #[test]
        fn sequencer_finds_an_order_whenever_one_exists(specs in specs(9, 0.3)) {
            let problem = problem(&specs);
            let exists = brute_force(&specs);
            let greedy = problem.greedy(&(0..specs.len()).collect::<Vec<_>>());
            let result = problem.order(&exact(10_000_000), &mut Budget::new(&exact(10_000_000), &Cancel::new()), None);
            match &result {
                Ok(solution) => {
                    prop_assert!(exists);
                    let order = local_order(&problem, solution);
                    let fallbacks = check_order(&specs, &problem, &order);
                    if let Some(g) = &greedy {
                        prop_assert!(fallbacks <= problem.score(g).fallbacks);
                    }
                }
                Err((_, _, why)) => {
                    prop_assert_eq!(*why, Unbuildable::Proved { minimal: true });
                    prop_assert!(!exists, "said impossible, but brute force builds it");
                    prop_assert!(greedy.is_none(), "said impossible, but greedy builds it");
                }
            }
            let all: Vec<usize> = (0..specs.len()).collect();
            match problem.complete(&all, &mut Budget::new(&exact(10_000_000), &Cancel::new())) {
                complete::Outcome::Found(order) => {
                    prop_assert!(exists);
                    check_order(&specs, &problem, &order);
                }
                complete::Outcome::Infeasible => prop_assert!(!exists),
                complete::Outcome::OutOfBudget { .. } => prop_assert!(false, "out of budget on {} parts", specs.len()),
            }
        }

    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(96))]

        /// Components too large for the exact programme: an impossibility is claimed only
        /// with proof (greedy finds nothing either), and every order found is valid and no
        /// worse than greedy's.
        #[test]
        fn large_components_are_never_called_impossible_without_proof(specs in specs(120, 0.02)) {
            let problem = problem(&specs);
            let greedy = problem.greedy(&(0..specs.len()).collect::<Vec<_>>());
            let budget = exact(50_000);
            match problem.order(&budget, &mut Budget::new(&budget, &Cancel::new()), None) {
                Ok(solution) => {
                    let order = local_order(&problem, &solution);
                    let fallbacks = check_order(&specs, &problem, &order);
                    if let Some(g) = &greedy {
                        prop_assert!(fallbacks <= problem.score(g).fallbacks);
                    }
                }
                Err((_, _, Unbuildable::Proved { .. })) => prop_assert!(greedy.is_none()),
                Err((_, _, Unbuildable::OutOfBudget { .. })) => prop_assert!(greedy.is_none()),
                Err((_, _, Unbuildable::GreedyStuck)) => prop_assert!(false, "the exact sequencer reported greedy's failure"),
            }
        }
    }

    /// A conflict between two parts of a long chain (each part held by the one before):
    /// 51 rests on 50, whose grasp 51 blocks, and 50's on 51... only those two are named,
    /// and the set is shrunk by runs, not one search per part.
    #[test]
    fn a_conflict_of_two_parts_in_a_large_component_is_named_alone() {
        let n = 200;
        let mut specs: Vec<Spec> = (0..n)
            .map(|i| Spec {
                options: vec![(false, vec![])],
                preds: vec![],
                supporters: if i == 0 { vec![] } else { vec![i - 1] },
            })
            .collect();
        specs[51].options = vec![(false, vec![50])];
        let problem = problem(&specs);
        let mut budget = Budget::new(&exact(10_000_000), &Cancel::new());
        let Err((named, _, why)) = problem.order(&exact(10_000_000), &mut budget, None) else {
            panic!("51 can go in neither before 50 (nothing holds it) nor after (its grasp is blocked)");
        };
        assert_eq!(why, Unbuildable::Proved { minimal: true });
        assert_eq!(named, vec![50, 51]);
        assert!(budget.nodes < 20 * n as u64, "{} nodes: a search per part", budget.nodes);
    }

    /// The trap the heuristic and greedy both fall into: `a` looks harmless to place first
    /// but takes the only grasp of `c`, which needs `b` first. Only search finds `b, c, a`.
    #[test]
    fn complete_search_escapes_a_trap_greedy_falls_into() {
        let specs = vec![
            // a: its grasp is free always; placing it kills c's only grasp.
            Spec { options: vec![(false, vec![])], preds: vec![], supporters: vec![] },
            Spec { options: vec![(false, vec![])], preds: vec![], supporters: vec![] },
            Spec { options: vec![(false, vec![0])], preds: vec![1], supporters: vec![] },
        ];
        let problem = problem(&specs);
        assert!(problem.greedy(&[0, 1, 2]).is_none(), "greedy places a first and is stuck");
        let complete::Outcome::Found(order) =
            problem.complete(&[0, 1, 2], &mut Budget::new(&exact(1000), &Cancel::new()))
        else {
            panic!("the complete search found no order");
        };
        check_order(&specs, &problem, &order);
        assert_eq!(order.iter().map(|x| x.0).collect::<Vec<_>>(), vec![1, 2, 0]);
    }

    #[test]
    fn time_budgets_are_counted_in_nodes() {
        let b = Budget::new(&Sequencer::Exact { time_budget: 0.5, node_budget: u64::MAX }, &Cancel::new());
        assert_eq!(b.node_budget, (0.5 * NODES_PER_SECOND) as u64);
        let b = Budget::new(&Sequencer::Exact { time_budget: 2e19, node_budget: 10 }, &Cancel::new());
        assert_eq!(b.node_budget, 10);
    }

    #[test]
    fn a_cancelled_budget_is_spent_within_a_few_nodes() {
        let cancel = Cancel::new();
        let mut b = Budget::new(&Sequencer::Greedy, &cancel);
        assert!((0..5 * CANCEL_EVERY).all(|_| b.tick()), "an unlimited budget runs on");
        cancel.cancel();
        let more = (0..2 * CANCEL_EVERY).take_while(|_| b.tick()).count() as u64;
        assert!(more < CANCEL_EVERY, "{more} nodes after the cancel");
        assert!(!b.tick() && b.exhausted);
        let mut fresh = b.fresh();
        assert!(!(0..CANCEL_EVERY).all(|_| fresh.tick()), "a fresh budget shares the cancel");
    }
}
