//! A complete search for *some* order of a component: for components the exact
//! programme cannot take (more than 64 parts, or past its budget) when neither the
//! heuristic nor greedy found one. It answers `Infeasible` only when it has looked at every
//! order, so that a step is never called impossible without proof.
//!
//! Depth first, trying the parts in the order a builder would (the best grasp first, then
//! the lowest part, then file order). Three rules keep it small, each of them sound:
//! - a state in which some part still to come has lost every grasp is dead (grasps are
//!   only ever lost, never regained);
//! - a part that can go now and whose placement takes no grasp from any part still to come
//!   goes now and is the only branch: any order that completes without it completes with
//!   it placed first;
//! - every state proved dead is remembered, up to a memory bound.
//!
//! The bookkeeping is incremental (placing a part updates only its neighbours), so a node
//! costs the size of its neighbourhood, not of the component.

use std::collections::{BTreeSet, HashSet};
use std::ops::Bound;

use super::{Budget, StepProblem};

pub(super) enum Outcome {
    /// Local parts with the option each uses, in order.
    Found(Vec<(usize, usize)>),
    /// No order exists: every branch was explored.
    Infeasible,
    /// The budget ran out first. `stuck` holds the local parts the deepest attempt left
    /// unplaced.
    OutOfBudget { stuck: Vec<usize> },
}

/// At most this many bytes of placed-sets are remembered as dead; past it the search goes
/// on without remembering more (slower, never wrong).
const MEMO_BYTES: usize = 256 << 20;

/// Components up to this size get the predecessor closure (`m²/64` words).
const ANCESTOR_LIMIT: usize = 20_000;

/// The order candidates are tried in: fewer fallbacks, lower, earlier in the file.
type Key = (bool, u32, u32);

/// The component in its own indices `0..m`.
struct Local {
    /// Local part index (into `StepProblem::parts`) of each component index.
    parts: Vec<usize>,
    /// Parts that have this one among their predecessors, or among their supporters.
    after: Vec<Vec<u32>>,
    held_up: Vec<Vec<u32>>,
    /// Per option, the parts that make it collide.
    options: Vec<Vec<Vec<u32>>>,
    /// `(u, o)`: option `o` of part `u` collides once this part is placed.
    victims: Vec<Vec<(u32, u32)>>,
    fallback: Vec<Vec<bool>>,
    /// Height rank (0 = lowest).
    height: Vec<u32>,
}

struct State {
    placed: Vec<bool>,
    words: Vec<u64>,
    count: usize,
    unmet_preds: Vec<u32>,
    /// Placed supporters, plus one when the part needs none from the component.
    support: Vec<u32>,
    blocked: Vec<Vec<u32>>,
    free: Vec<u32>,
    /// Unplaced parts with no free option.
    dead: u32,
    /// Options of unplaced parts this part would take if placed now.
    would_block: Vec<u32>,
    key: Vec<Option<Key>>,
    ready: BTreeSet<(Key, u32)>,
    harmless: BTreeSet<u32>,
}

impl StepProblem {
    pub(super) fn complete(&self, component: &[usize], budget: &mut Budget) -> Outcome {
        let local = Local::new(self, component);
        let m = local.parts.len();
        let mut state = State::new(self, &local);
        if !state.rule_out_hopeless(&local) {
            return Outcome::Infeasible;
        }
        let mut dead_states: HashSet<Box<[u64]>> = HashSet::new();
        let memo_limit = MEMO_BYTES / (state.words.len() * 8 + 32);
        // The move made at each depth, with its key and whether it was forced.
        let mut path: Vec<(u32, u32, Key, bool)> = Vec::with_capacity(m);
        let mut deepest: Vec<u32> = Vec::new();
        loop {
            if state.count == m {
                return Outcome::Found(
                    path.iter().map(|&(c, o, _, _)| (local.parts[c as usize], o as usize)).collect(),
                );
            }
            if !budget.tick() {
                let mut placed = vec![false; m];
                for &c in &deepest {
                    placed[c as usize] = true;
                }
                let stuck = (0..m).filter(|&c| !placed[c]).map(|c| local.parts[c]).collect();
                return Outcome::OutOfBudget { stuck };
            }
            let alive = state.dead == 0 && !dead_states.contains(state.words.as_slice());
            let next = if !alive {
                None
            } else if let Some(&c) = state.harmless.first() {
                Some((c, true))
            } else {
                state.ready.first().map(|&(_, c)| (c, false))
            };
            if let Some((c, forced)) = next {
                let key = state.key[c as usize].expect("a ready part has a key");
                let option = state.place(&local, c);
                path.push((c, option, key, forced));
                if path.len() > deepest.len() {
                    deepest = path.iter().map(|p| p.0).collect();
                }
                continue;
            }
            // This state is dead: back up to the nearest choice with an untried sibling.
            loop {
                if state.dead == 0 && dead_states.len() < memo_limit {
                    dead_states.insert(state.words.clone().into_boxed_slice());
                }
                let Some((c, _, key, forced)) = path.pop() else { return Outcome::Infeasible };
                state.unplace(&local, c);
                if forced {
                    continue;
                }
                let sibling = state.ready.range((Bound::Excluded((key, c)), Bound::Unbounded)).next().copied();
                if let Some((key, c)) = sibling {
                    let option = state.place(&local, c);
                    path.push((c, option, key, false));
                    break;
                }
            }
        }
    }
}

impl Local {
    fn new(problem: &StepProblem, component: &[usize]) -> Local {
        let m = component.len();
        let mut index = vec![u32::MAX; problem.parts.len()];
        for (c, &l) in component.iter().enumerate() {
            index[l] = c as u32;
        }
        let inside = |l: &usize| (index[*l] != u32::MAX).then_some(index[*l]);
        let mut after = vec![Vec::new(); m];
        let mut held_up = vec![Vec::new(); m];
        let mut fallback = Vec::with_capacity(m);
        for (c, &l) in component.iter().enumerate() {
            let part = &problem.parts[l];
            for p in part.preds.iter().filter_map(inside) {
                after[p as usize].push(c as u32);
            }
            for s in part.supporters.iter().filter_map(inside) {
                held_up[s as usize].push(c as u32);
            }
            fallback.push(part.options.iter().map(|o| o.fallback).collect());
        }
        let (options, victims) = problem.conflicts_within(component, &index);
        for list in after.iter_mut().chain(held_up.iter_mut()) {
            list.sort_unstable();
            list.dedup();
        }
        let height = problem.height_ranks(component);
        Local { parts: component.to_vec(), after, held_up, options, victims, fallback, height }
    }
}

impl State {
    fn new(problem: &StepProblem, local: &Local) -> State {
        let m = local.parts.len();
        let inside: HashSet<usize> = local.parts.iter().copied().collect();
        let mut unmet_preds = vec![0; m];
        let mut support = vec![0; m];
        for (c, &l) in local.parts.iter().enumerate() {
            let part = &problem.parts[l];
            unmet_preds[c] = part.preds.iter().filter(|p| inside.contains(p)).count() as u32;
            // A supporter outside the sub-problem (dropped while looking for a minimal
            // conflict) counts as there: dropping a part drops its constraints.
            let needs_none = part.supported || part.supporters.iter().any(|s| !inside.contains(s));
            support[c] = needs_none as u32;
        }
        let would_block = (0..m).map(|c| local.victims[c].len() as u32).collect();
        let free: Vec<u32> = local.options.iter().map(|o| o.len() as u32).collect();
        let dead = free.iter().filter(|&&f| f == 0).count() as u32;
        let mut state = State {
            placed: vec![false; m],
            words: vec![0; m.div_ceil(64).max(1)],
            count: 0,
            unmet_preds,
            support,
            blocked: local.options.iter().map(|o| vec![0; o.len()]).collect(),
            free,
            dead,
            would_block,
            key: vec![None; m],
            ready: BTreeSet::new(),
            harmless: BTreeSet::new(),
        };
        for c in 0..m as u32 {
            state.refresh(local, c);
        }
        state
    }

    /// Two arguments that need no search. Ignoring grasps, every part must become placeable
    /// (no cycle of predecessors, a supporter that can itself be placed). And an option
    /// that collides with a part that must come earlier (a predecessor, or one of its
    /// predecessors) can never be used: it is blocked from the start. False when some
    /// part is left without a way in.
    fn rule_out_hopeless(&mut self, local: &Local) -> bool {
        let m = local.parts.len();
        let mut unmet = self.unmet_preds.clone();
        let mut support = self.support.clone();
        let mut order: Vec<u32> =
            (0..m as u32).filter(|&c| unmet[c as usize] == 0 && support[c as usize] > 0).collect();
        let mut queued = vec![false; m];
        for &c in &order {
            queued[c as usize] = true;
        }
        let mut k = 0;
        while k < order.len() {
            let c = order[k] as usize;
            k += 1;
            for &s in &local.after[c] {
                unmet[s as usize] -= 1;
            }
            for &s in &local.held_up[c] {
                support[s as usize] += 1;
            }
            for &s in local.after[c].iter().chain(&local.held_up[c]) {
                let s = s as usize;
                if !queued[s] && unmet[s] == 0 && support[s] > 0 {
                    queued[s] = true;
                    order.push(s as u32);
                }
            }
        }
        if order.len() < m {
            return false;
        }
        if m > ANCESTOR_LIMIT {
            return true;
        }
        // Predecessors, transitively, as bit sets; `order` lists every part after its
        // predecessors.
        let words = m.div_ceil(64);
        let mut before = vec![0u64; m * words];
        let mut preds: Vec<Vec<u32>> = vec![Vec::new(); m];
        for (c, list) in local.after.iter().enumerate() {
            for &s in list {
                preds[s as usize].push(c as u32);
            }
        }
        for &c in &order {
            let c = c as usize;
            for &p in &preds[c] {
                let p = p as usize;
                before[c * words + p / 64] |= 1 << (p % 64);
                for w in 0..words {
                    let inherited = before[p * words + w];
                    before[c * words + w] |= inherited;
                }
            }
        }
        for c in 0..m {
            let earlier = &before[c * words..(c + 1) * words];
            for (o, conflicts) in local.options[c].iter().enumerate() {
                if conflicts.iter().any(|&x| earlier[x as usize / 64] & (1 << (x % 64)) != 0) {
                    self.blocked[c][o] += 1;
                    if self.blocked[c][o] == 1 {
                        self.free[c] -= 1;
                    }
                }
            }
            if self.free[c] == 0 {
                return false;
            }
            self.refresh(local, c as u32);
        }
        true
    }

    /// Recomputes whether `c` may go now, and its key.
    fn refresh(&mut self, local: &Local, c: u32) {
        let i = c as usize;
        let option = self.blocked[i].iter().position(|&b| b == 0);
        let key = match option {
            Some(o) if !self.placed[i] && self.unmet_preds[i] == 0 && self.support[i] > 0 => {
                Some((local.fallback[i][o], local.height[i], c))
            }
            _ => None,
        };
        if key != self.key[i] {
            if let Some(old) = self.key[i] {
                self.ready.remove(&(old, c));
            }
            if let Some(new) = key {
                self.ready.insert((new, c));
            }
            self.key[i] = key;
        }
        if key.is_some() && self.would_block[i] == 0 {
            self.harmless.insert(c);
        } else {
            self.harmless.remove(&c);
        }
    }

    /// Places `c` with its best free option, which it returns.
    fn place(&mut self, local: &Local, c: u32) -> u32 {
        let i = c as usize;
        let option = self.blocked[i].iter().position(|&b| b == 0).expect("a ready part has a free option") as u32;
        self.placed[i] = true;
        self.words[i / 64] |= 1 << (i % 64);
        self.count += 1;
        self.refresh(local, c);
        for &s in &local.after[i] {
            self.unmet_preds[s as usize] -= 1;
            self.refresh(local, s);
        }
        for &s in &local.held_up[i] {
            self.support[s as usize] += 1;
            self.refresh(local, s);
        }
        for &(u, o) in &local.victims[i] {
            let (u, o) = (u as usize, o as usize);
            self.blocked[u][o] += 1;
            if self.blocked[u][o] == 1 {
                self.free[u] -= 1;
                if self.free[u] == 0 && !self.placed[u] {
                    self.dead += 1;
                }
            }
            self.refresh(local, u as u32);
        }
        for conflicts in &local.options[i] {
            for &x in conflicts {
                self.would_block[x as usize] -= 1;
                self.refresh(local, x);
            }
        }
        option
    }

    /// Undoes `place(c)`.
    fn unplace(&mut self, local: &Local, c: u32) {
        let i = c as usize;
        for conflicts in &local.options[i] {
            for &x in conflicts {
                self.would_block[x as usize] += 1;
                self.refresh(local, x);
            }
        }
        for &(u, o) in &local.victims[i] {
            let (u, o) = (u as usize, o as usize);
            self.blocked[u][o] -= 1;
            if self.blocked[u][o] == 0 {
                if self.free[u] == 0 && !self.placed[u] {
                    self.dead -= 1;
                }
                self.free[u] += 1;
            }
            self.refresh(local, u as u32);
        }
        for &s in &local.held_up[i] {
            self.support[s as usize] -= 1;
            self.refresh(local, s);
        }
        for &s in &local.after[i] {
            self.unmet_preds[s as usize] += 1;
            self.refresh(local, s);
        }
        self.placed[i] = false;
        self.words[i / 64] &= !(1 << (i % 64));
        self.count -= 1;
        self.refresh(local, c);
    }
}
