//! The search inside one step: problem set-up, the exact dynamic programme, the
//! most-constrained-first heuristic and the reference greedy.

use std::collections::HashMap;
use std::time::Instant;

use nalgebra::Vector3;

use super::Action;
use crate::geometry::AssemblyGeometry;
use crate::graph::{AssemblyGraph, EdgeKind};
use crate::model::{GraspId, Model, Objective, Sequencer};

/// Largest component solved exactly (placed-sets are `u64` masks).
const EXACT_LIMIT: usize = 64;

/// How far (in positions) travel shortening moves one action, and how many sweeps it
/// makes over a step: bounded, so that it stays linear in the step's size.
const TRAVEL_WINDOW: usize = 24;
const TRAVEL_SWEEPS: usize = 8;

pub struct Budget {
    node_budget: u64,
    deadline: Option<Instant>,
    pub nodes: u64,
    pub exhausted: bool,
}

impl Budget {
    pub fn new(which: &Sequencer, started: Instant) -> Budget {
        match which {
            Sequencer::Exact { time_budget, node_budget } => Budget {
                node_budget: *node_budget,
                deadline: started.checked_add(std::time::Duration::from_secs_f64(time_budget.max(0.0))),
                nodes: 0,
                exhausted: false,
            },
            Sequencer::Greedy => Budget { node_budget: u64::MAX, deadline: None, nodes: 0, exhausted: false },
        }
    }

    /// Counts a node; false once the budget is spent. The clock is read every 4096 nodes
    /// so that timing cannot make two runs differ except when a deadline is hit.
    fn tick(&mut self) -> bool {
        self.nodes += 1;
        if self.nodes > self.node_budget {
            self.exhausted = true;
        }
        if self.nodes.is_multiple_of(4096)
            && let Some(deadline) = self.deadline
            && Instant::now() > deadline
        {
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
    /// Local supporters.
    supporters: Vec<usize>,
    /// On the build surface, or on a part of an earlier step.
    supported: bool,
    position: Vector3<f64>,
}

pub struct StepProblem {
    /// The plan's objective puts total grasp cost before the number of fallbacks.
    cost_first: bool,
    /// The objective lists travel (always last).
    shorten_travel: bool,
    parts: Vec<Part>,
    names: Vec<String>,
    /// Parts that cannot be placed in any order, with the reason.
    dead: Vec<(usize, String)>,
}

pub struct Solution {
    pub actions: Vec<Action>,
    pub optimal: bool,
}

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

impl StepProblem {
    pub fn new(
        model: &Model,
        geo: &AssemblyGeometry,
        graph: &AssemblyGraph,
        members: &[usize],
        placed: &[bool],
    ) -> StepProblem {
        let assembly = model.assembly(geo.assembly);
        let rank = |o: Objective| model.plan.objective.iter().position(|x| *x == o).unwrap_or(usize::MAX);
        let cost_first = rank(Objective::Cost) < rank(Objective::Fallbacks);
        let shorten_travel = model.plan.objective.contains(&Objective::Travel);
        let local: HashMap<usize, usize> = members.iter().enumerate().map(|(l, &i)| (i, l)).collect();
        let name = |i: usize| assembly.instances[i].name.clone();
        let mut grasp_hits: HashMap<(usize, GraspId), Vec<usize>> = HashMap::new();
        let mut preds: Vec<Vec<usize>> = vec![Vec::new(); members.len()];
        let mut dead: Vec<(usize, String)> = Vec::new();
        let mut touching: Vec<&crate::graph::Edge> = Vec::new();
        for &i in members {
            touching.extend(graph.edges_from(i));
            touching.extend(graph.edges_to(i).filter(|e| !local.contains_key(&e.from)));
        }
        for e in touching {
            match e.kind {
                EdgeKind::Grasp => {
                    if let Some(g) = e.grasp {
                        grasp_hits.entry((e.from, g)).or_default().push(e.to);
                    }
                }
                EdgeKind::Blocks | EdgeKind::Before => {
                    let what = if e.kind == EdgeKind::Blocks {
                        format!("`{}` cannot be lowered into place once `{}` is there", name(e.from), name(e.to))
                    } else {
                        format!("the file says `{} before {}`", name(e.from), name(e.to))
                    };
                    match (local.get(&e.from), local.get(&e.to)) {
                        (Some(&a), Some(&b)) => preds[b].push(a),
                        (Some(&a), None) if placed[e.to] => {
                            dead.push((a, format!("{what}, and an earlier step places `{}`", name(e.to))))
                        }
                        (None, Some(&b)) if !placed[e.from] => {
                            dead.push((b, format!("{what}, but `{}` comes in a later step", name(e.from))))
                        }
                        _ => {}
                    }
                }
                EdgeKind::Support => {}
            }
        }
        let mut parts = Vec::with_capacity(members.len());
        for (l, &i) in members.iter().enumerate() {
            let placed_part = &geo.parts[i];
            let mut options = Vec::new();
            let mut killed = Vec::new();
            for (oi, option) in placed_part.grasps.iter().enumerate() {
                let hits = grasp_hits.get(&(i, option.grasp)).map(Vec::as_slice).unwrap_or(&[]);
                let grasp = model.grasp(option.grasp);
                if let Some(&earlier) = hits.iter().find(|&&a| placed[a]) {
                    killed.push(format!("`{}` hits `{}`", short(&grasp.name), name(earlier)));
                    continue;
                }
                let conflicts = hits.iter().filter_map(|a| local.get(a).copied()).collect();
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
                let mut reason = "no grasp can hold it".to_string();
                if !killed.is_empty() {
                    reason = format!("every grasp hits a part of an earlier step: {}", killed.join(", "));
                }
                for (g, why) in &placed_part.dropped {
                    reason.push_str(&format!(
                        "; `{}` {}",
                        short(&model.grasp(*g).name),
                        crate::emit::graph_doc::describe_dropped(why)
                    ));
                }
                dead.push((l, reason));
            }
            let supported = placed_part.on_base || placed_part.supporters.iter().any(|&s| placed[s]);
            let supporters: Vec<usize> = placed_part.supporters.iter().filter_map(|s| local.get(s).copied()).collect();
            if !supported && supporters.is_empty() {
                dead.push((l, format!("`{}` rests only on parts of later steps", name(i))));
            }
            let b = placed_part.bounds;
            parts.push(Part {
                instance: i,
                options,
                preds: std::mem::take(&mut preds[l]),
                supporters,
                supported,
                position: (b.min + b.max) / 2.0,
            });
        }
        dead.sort_by_key(|(l, _)| *l);
        dead.dedup_by_key(|(l, _)| *l);
        let names = members.iter().map(|&i| name(i)).collect();
        StepProblem { cost_first, shorten_travel, parts, names, dead }
    }

    /// The step's order, or the parts that cannot all be placed (and whether that set is
    /// proved minimal).
    /// `start` is where the tool last placed a part, for travel.
    pub fn solve(
        &self,
        model: &Model,
        which: &Sequencer,
        budget: &mut Budget,
        start: Option<Vector3<f64>>,
    ) -> Result<Solution, (Vec<(usize, String)>, bool)> {
        if !self.dead.is_empty() {
            return Err((self.dead.iter().map(|(l, why)| (self.parts[*l].instance, why.clone())).collect(), true));
        }
        let all: Vec<usize> = (0..self.parts.len()).collect();
        if matches!(which, Sequencer::Greedy) {
            return match self.greedy(&all) {
                Some(order) => Ok(Solution { actions: self.actions(&order), optimal: false }),
                None => Err((self.explain(model, &all), false)),
            };
        }
        let mut order = Vec::with_capacity(self.parts.len());
        let mut optimal = true;
        for component in self.components() {
            let found = if component.len() <= EXACT_LIMIT {
                match self.exact(&component, budget) {
                    Exact::Solved(order) => Some(order),
                    Exact::Infeasible => {
                        let (minimal, proved) = self.minimal_infeasible(&component, budget);
                        return Err((self.explain(model, &minimal), proved));
                    }
                    Exact::OutOfBudget => self.heuristic(&component).inspect(|o| optimal &= self.meets_bound(o)),
                }
            } else {
                self.heuristic(&component).inspect(|o| optimal &= self.meets_bound(o))
            };
            match found {
                Some(found) => order.extend(found),
                None => return Err((self.explain(model, &component), false)),
            }
        }
        if self.shorten_travel {
            self.shorten(&mut order, start);
        }
        Ok(Solution { actions: self.actions(&order), optimal })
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
                }
            })
            .collect()
    }

    /// Connected components of the interaction graph, each sorted, in order of their
    /// first part.
    fn components(&self) -> Vec<Vec<usize>> {
        let n = self.parts.len();
        let mut parent: Vec<usize> = (0..n).collect();
        fn find(parent: &mut [usize], mut x: usize) -> usize {
            while parent[x] != x {
                parent[x] = parent[parent[x]];
                x = parent[x];
            }
            x
        }
        let union = |a: usize, b: usize, parent: &mut Vec<usize>| {
            let (ra, rb) = (find(parent, a), find(parent, b));
            if ra != rb {
                parent[ra.max(rb)] = ra.min(rb);
            }
        };
        for (b, part) in self.parts.iter().enumerate() {
            for &a in part.preds.iter().chain(&part.supporters) {
                union(a, b, &mut parent);
            }
            for o in &part.options {
                for &a in &o.conflicts {
                    union(a, b, &mut parent);
                }
            }
        }
        let mut groups: HashMap<usize, Vec<usize>> = HashMap::new();
        for i in 0..n {
            let root = find(&mut parent, i);
            groups.entry(root).or_default().push(i);
        }
        let mut out: Vec<Vec<usize>> = groups.into_values().collect();
        out.sort_by_key(|g| g[0]);
        out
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

    /// A sentence per part of `set` saying what stands in its way within the set.
    fn explain(&self, model: &Model, set: &[usize]) -> Vec<(usize, String)> {
        set.iter()
            .map(|&l| {
                let part = &self.parts[l];
                let mut reasons: Vec<String> = part
                    .options
                    .iter()
                    .filter(|o| !o.conflicts.is_empty())
                    .map(|o| {
                        let hits: Vec<String> = o
                            .conflicts
                            .iter()
                            .filter(|c| set.contains(c))
                            .map(|&c| format!("`{}`", self.names[c]))
                            .collect();
                        format!(
                            "grasp `{}` hits {} if placed first",
                            short(&model.grasp(o.grasp).name),
                            hits.join(", ")
                        )
                    })
                    .collect();
                let preds: Vec<String> =
                    part.preds.iter().filter(|p| set.contains(p)).map(|&p| format!("`{}`", self.names[p])).collect();
                if !preds.is_empty() {
                    reasons.push(format!("must come after {}", preds.join(", ")));
                }
                if !part.supported {
                    let sups: Vec<String> = part.supporters.iter().map(|&s| format!("`{}`", self.names[s])).collect();
                    reasons.push(format!("rests on {}", sups.join(" or ")));
                }
                if reasons.is_empty() {
                    reasons.push("its placement depends on the others".to_string());
                }
                (part.instance, reasons.join("; "))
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

fn short(name: &str) -> &str {
    name.rsplit("::").next().unwrap_or(name)
}
