//! A complete search for an order of a step that no one orientation builds: the parts go
//! in in any of the assembly's views, turning it over between them. The same step set up
//! in each view (one [`StepProblem`] per view, over the same members in the same order)
//! says what binds each insertion there.
//!
//! A part goes in in view `v` when the file's earlier parts are placed, something holds
//! it in `v`, its sweep in `v` hits no placed part and one of its grasps in `v` is free.
//! Sweeps and grasps are only ever lost as parts go in, never regained, so a view of a
//! part is *alive* while neither is lost; a state in which some part still to come has no
//! live view is dead. Depth first, three rules keep the search small, each of them sound:
//! - a part that goes in now and takes nothing still live from a part still to come (no
//!   free grasp of a live view, no live view's sweep) goes now and is the only branch;
//! - otherwise the parts that go in in the current view are tried lowest first, and only
//!   then a turn, to the views where the most parts go in first (never two turns in a
//!   row);
//! - every state proved dead is remembered, up to a memory bound.
//!
//! Before it searches, the precedences every order must obey are propagated
//! ([`forced_precedences`]): they often prove at once that there is no order, and
//! otherwise join the file's as bounds on each part.
//!
//! An assembly of which nothing is built yet may also start on the fixture at another
//! level (a chassis whose wheels hang below it): such an *opening* view is the start
//! orientation with the fixture elsewhere, entered only before the first part and closed
//! for good once the assembly is turned (or the first part goes in another view).

use std::collections::{BTreeSet, HashSet};
use std::ops::Bound;

use super::forced::forced_precedences;
use super::{Budget, Solution, StepProblem};
use crate::geometry::Orientation;

/// The step set up in one view.
pub struct ViewProblem {
    pub problem: StepProblem,
    pub orientation: Orientation,
    /// Only the first parts of the assembly may go in in it (see the module's text).
    pub opening: bool,
}

/// The parts placed in one view, one after the other.
pub struct Phase {
    /// The index of the view, in the problems given.
    pub view: usize,
    pub solution: Solution,
}

pub enum Turning {
    /// The phases in order; consecutive phases are in different views.
    Found(Vec<Phase>),
    /// No order exists in these views, turning or not: every branch was explored.
    Infeasible,
    /// The budget ran out first. `left`: the parts (local indices) that the deepest state
    /// reached, over every restart, had still to place.
    OutOfBudget { left: Vec<usize> },
}

/// At most this many bytes of dead states are remembered.
const MEMO_BYTES: usize = 128 << 20;

/// The order moves are tried in. A placement's key is `(class, fallback, height rank, part)`,
/// a turn's `(class, not an opening view, fewer parts ready there, view)`. The classes:
/// placing a part whose one live view is this one ([`URGENT`]); turning to a view where
/// such a part goes in; placing any other part, fewer fallbacks and lower first
/// ([`LATER`]); turning to any other view where parts go in.
type Key = (u8, u32, u32, u32);

const URGENT: u8 = 0;

/// How many of the parts ready in a view, in key order, are looked at for one that takes
/// nothing (a bound per node; one found further on would only have saved a branch).
const HARMLESS_LOOKS: usize = 16;
const LATER: u8 = 2;

/// One view of the step, in the parts' local indices.
pub(super) struct View {
    /// Parts this one holds up in this view.
    held_up: Vec<Vec<u32>>,
    /// Parts whose sweep in this view hits this one.
    hit_by: Vec<Vec<u32>>,
    /// Per option, the parts that make it collide.
    pub(super) options: Vec<Vec<Vec<u32>>>,
    /// `(u, o)`: option `o` of part `u` collides once this part is placed.
    victims: Vec<Vec<(u32, u32)>>,
    fallback: Vec<Vec<bool>>,
    /// Height rank in this view (0 = lowest).
    height: Vec<u32>,
    /// Neither held by joints the tool cannot make this way, nor stopped by what is
    /// already built.
    pub(super) usable: Vec<bool>,
    /// On the fixture, or on a part placed before the step.
    pub(super) supported: Vec<bool>,
    /// Per part, the supporters that can hold it in this view without stopping it: each
    /// with the options (a bit each) it leaves free. A supporter its sweep hits, or that
    /// collides with every grasp, is left out: it can never be the one that holds it.
    pub(super) holders: Vec<Vec<(u32, u64)>>,
    orientation: Orientation,
    opening: bool,
}

#[derive(Clone, Copy)]
enum Move {
    Place { c: u32, option: u32, key: Key, forced: bool },
    Turn { from: usize, to: usize, key: Key },
}

struct State {
    placed: Vec<bool>,
    /// `placed` as bits, then one word for [`State::memo_key`].
    words: Vec<u64>,
    count: usize,
    view: usize,
    /// The last move was a turn.
    just_turned: bool,
    /// The file's earlier parts not yet placed.
    unmet: Vec<u32>,
    /// Per view and part: placed supporters, plus one when the part needs none.
    support: Vec<Vec<u32>>,
    /// Per view, part and option: the placed parts it collides with.
    blocked: Vec<Vec<Vec<u32>>>,
    /// Per view and part: options not blocked.
    free: Vec<Vec<u32>>,
    /// Per view and part: placed parts its sweep hits.
    swept: Vec<Vec<u32>>,
    /// Per view: whether the search may still go (or stay) there.
    open: Vec<bool>,
    /// Per part: its live views.
    live_views: Vec<u32>,
    /// Unplaced parts without a live view.
    dead: u32,
    key: Vec<Vec<Option<Key>>>,
    ready: Vec<BTreeSet<Key>>,
    /// Per part: added to its height rank in its keys (0 on the first try).
    jitter: Vec<u32>,
    /// A part still to come lost a view since [`State::stranded`] last looked.
    lost: bool,
    /// Scratch for [`State::touched_by`], kept to save allocating at every move, and
    /// its marks of the (view, part) pairs already listed: those equal to `generation`.
    touched: Vec<(usize, u32, bool)>,
    stamp: Vec<u32>,
    generation: u32,
}

/// The next of a fixed pseudo-random sequence (SplitMix64).
fn splitmix(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The order of `problems`' step (the same members, one problem per view) starting in
/// view `start`.
///
/// Depth-first search is heavy-tailed here: a wrong choice near the root can cost a
/// subtree no budget covers. So it restarts, on a growing node allowance (1, 1, 2, 1, 1,
/// 2, 4, ... times [`RESTART_NODES`]), each time with the parts of about one height in
/// another order (fixed pseudo-random, the same on every run), and keeps the dead states
/// found so far (dead whatever the order). Only a search that ran out of neither its
/// allowance nor memory proves there is no order.
pub fn turning(problems: &[ViewProblem], start: usize, budget: &mut Budget) -> Turning {
    let views: Vec<View> = problems.iter().map(View::new).collect();
    let told = told_after(&problems[start].problem);
    let Some(firsts) = forced_precedences(problems, &views, &told) else { return Turning::Infeasible };
    let mut after = vec![Vec::new(); told.len()];
    for (then, firsts) in firsts.into_iter().enumerate() {
        for first in firsts {
            after[first as usize].push(then as u32);
        }
    }
    let mut dead_states: HashSet<Box<[u64]>> = HashSet::new();
    let mut deepest = Deepest { count: 0, placed: vec![false; problems[start].problem.parts.len()] };
    for restart in 0u64.. {
        let allowance = RESTART_NODES * luby(restart + 1);
        let mut state = State::new(&views, &after, start, restart);
        match search(&views, &after, &mut state, &mut dead_states, budget, allowance, &mut deepest) {
            Attempt::Found(path) => return Turning::Found(phases(problems, start, &path)),
            Attempt::Infeasible { complete: true } => return Turning::Infeasible,
            Attempt::Infeasible { complete: false } | Attempt::Stopped if budget.exhausted || budget.cancelled() => {
                break;
            }
            Attempt::Infeasible { .. } | Attempt::Stopped => {}
        }
    }
    Turning::OutOfBudget { left: (0..deepest.placed.len()).filter(|&c| !deepest.placed[c]).collect() }
}

/// The state with the most parts placed that a search reached.
struct Deepest {
    count: usize,
    placed: Vec<bool>,
}

/// Nodes of the first restart.
const RESTART_NODES: u64 = 4_000;

/// The Luby sequence (1, 1, 2, 1, 1, 2, 4, 1, ...), `i` from 1.
fn luby(i: u64) -> u64 {
    let mut i = i;
    loop {
        let k = 64 - i.leading_zeros() as u64;
        if i == (1 << k) - 1 {
            return 1 << (k - 1);
        }
        i -= (1 << (k - 1)) - 1;
    }
}

enum Attempt {
    Found(Vec<Move>),
    /// Every branch explored; `complete` unless the memory bound dropped dead states.
    Infeasible {
        complete: bool,
    },
    /// The allowance or the budget ran out.
    Stopped,
}

/// One depth-first search from `state`, expanding at most `allowance` nodes.
fn search(
    views: &[View],
    after: &[Vec<u32>],
    state: &mut State,
    dead_states: &mut HashSet<Box<[u64]>>,
    budget: &mut Budget,
    allowance: u64,
    deepest: &mut Deepest,
) -> Attempt {
    let m = state.placed.len();
    let memo_limit = MEMO_BYTES / (state.words.len() * 8 + 48);
    let mut complete = true;
    let mut path: Vec<Move> = Vec::with_capacity(2 * m);
    for _ in 0..allowance {
        if state.count == m {
            return Attempt::Found(path);
        }
        if state.count > deepest.count {
            deepest.count = state.count;
            deepest.placed.clone_from(&state.placed);
        }
        if !budget.tick() {
            return Attempt::Stopped;
        }
        let alive = state.dead == 0
            && !dead_states.contains(state.memo_key())
            && !(std::mem::take(&mut state.lost) && state.stranded(views, after));
        let next = if alive { state.first_move(views) } else { None };
        if let Some(next) = next {
            state.apply(views, after, next);
            path.push(next);
            continue;
        }
        // This state is dead: back up to the nearest choice with an untried sibling.
        loop {
            if state.dead == 0 {
                if dead_states.len() < memo_limit {
                    dead_states.insert(state.memo_key().into());
                } else {
                    complete = false;
                }
            }
            let Some(last) = path.pop() else { return Attempt::Infeasible { complete } };
            state.undo(views, after, last);
            state.just_turned = matches!(path.last(), Some(Move::Turn { .. }));
            if let Some(sibling) = state.sibling(views, last) {
                state.apply(views, after, sibling);
                path.push(sibling);
                break;
            }
        }
    }
    Attempt::Stopped
}

/// Per local part, the parts the file puts after it (the same in every view).
fn told_after(problem: &StepProblem) -> Vec<Vec<u32>> {
    let mut after = vec![Vec::new(); problem.parts.len()];
    for (c, part) in problem.parts.iter().enumerate() {
        for &p in &part.told_after {
            after[p].push(c as u32);
        }
    }
    for list in &mut after {
        list.sort_unstable();
        list.dedup();
    }
    after
}

/// The path's placements, grouped into phases by view.
fn phases(problems: &[ViewProblem], start: usize, path: &[Move]) -> Vec<Phase> {
    let mut grouped: Vec<(usize, Vec<(usize, usize)>)> = Vec::new();
    let mut v = start;
    for mv in path {
        match *mv {
            Move::Turn { to, .. } => v = to,
            Move::Place { c, option, .. } => match grouped.last_mut() {
                Some((last, order)) if *last == v => order.push((c as usize, option as usize)),
                _ => grouped.push((v, vec![(c as usize, option as usize)])),
            },
        }
    }
    grouped
        .into_iter()
        .map(|(view, order)| {
            let actions = problems[view].problem.actions(&order);
            Phase { view, solution: Solution { actions, optimal: false } }
        })
        .collect()
}

impl View {
    fn new(view: &ViewProblem) -> View {
        let problem = &view.problem;
        let m = problem.parts.len();
        let mut held_up = vec![Vec::new(); m];
        let mut hit_by = vec![Vec::new(); m];
        let mut fallback = Vec::with_capacity(m);
        for (c, part) in problem.parts.iter().enumerate() {
            for &s in &part.supporters {
                held_up[s].push(c as u32);
            }
            for &h in &part.hits {
                hit_by[h].push(c as u32);
            }
            fallback.push(part.options.iter().map(|o| o.fallback).collect());
        }
        for list in held_up.iter_mut().chain(hit_by.iter_mut()) {
            list.sort_unstable();
            list.dedup();
        }
        // Every part of the step, each its own index.
        let all: Vec<usize> = (0..m).collect();
        let index: Vec<u32> = (0..m as u32).collect();
        let (options, victims) = problem.conflicts_within(&all, &index);
        let height = problem.height_ranks(&all);
        let mut usable = vec![true; m];
        for &(l, _) in &problem.dead {
            usable[l] = false;
        }
        let supported = problem.parts.iter().map(|p| p.supported).collect();
        let holders = problem
            .parts
            .iter()
            .zip(&options)
            .map(|(part, options)| {
                // The options (a bit each) that placing `s` leaves free. Past 64 options a
                // mask cannot tell them apart: then any supporter may hold the part.
                let leaves = |s: u32| {
                    if options.len() > 64 {
                        return u64::MAX;
                    }
                    options.iter().enumerate().filter(|(_, c)| !c.contains(&s)).fold(0, |mask, (o, _)| mask | 1 << o)
                };
                let mut holders: Vec<(u32, u64)> = part
                    .supporters
                    .iter()
                    .filter(|s| !part.hits.contains(s))
                    .map(|&s| (s as u32, leaves(s as u32)))
                    .filter(|&(_, leaves)| leaves != 0)
                    .collect();
                holders.sort_unstable();
                holders.dedup();
                holders
            })
            .collect();
        View {
            held_up,
            hit_by,
            options,
            victims,
            fallback,
            height,
            usable,
            supported,
            holders,
            orientation: view.orientation,
            opening: view.opening,
        }
    }
}

impl State {
    /// The state before the step's first part; on restart `restart` (from 0), the parts
    /// of about one height in another order.
    fn new(views: &[View], after: &[Vec<u32>], start: usize, restart: u64) -> State {
        let m = after.len();
        let spread = (m as u64 / 8).max(4);
        let mut seed = restart;
        let jitter =
            (0..m).map(|_| if restart == 0 { 0 } else { (splitmix(&mut seed) % (spread + 1)) as u32 }).collect();
        let mut unmet = vec![0; m];
        for &then in after.iter().flatten() {
            unmet[then as usize] += 1;
        }
        let support = views.iter().map(|v| v.supported.iter().map(|&s| s as u32).collect()).collect();
        let mut state = State {
            placed: vec![false; m],
            words: vec![0; m.div_ceil(64) + 1],
            count: 0,
            view: start,
            just_turned: false,
            unmet,
            support,
            blocked: views.iter().map(|v| v.options.iter().map(|o| vec![0; o.len()]).collect()).collect(),
            free: views.iter().map(|v| v.options.iter().map(|o| o.len() as u32).collect()).collect(),
            swept: vec![vec![0; m]; views.len()],
            open: vec![true; views.len()],
            live_views: vec![0; m],
            dead: 0,
            key: vec![vec![None; m]; views.len()],
            ready: vec![BTreeSet::new(); views.len()],
            jitter,
            lost: false,
            touched: Vec::new(),
            stamp: vec![0; views.len() * m],
            generation: 0,
        };
        for c in 0..m {
            state.live_views[c] = (0..views.len()).filter(|&v| state.live(views, v, c)).count() as u32;
            if state.live_views[c] == 0 {
                state.dead += 1;
            }
            for v in 0..views.len() {
                state.refresh(views, v, c as u32);
            }
        }
        state
    }

    /// Whether some part still to come can never be held, even if every other part that
    /// might be went in (grasps and sweeps aside): a relaxation, so a yes is a proof. Only
    /// a lost view can make it yes, so it is asked only after one.
    fn stranded(&self, views: &[View], after: &[Vec<u32>]) -> bool {
        let m = self.placed.len();
        let mut reached = self.placed.clone();
        let mut unmet = self.unmet.clone();
        let mut held = vec![false; views.len() * m];
        let mut queue: Vec<usize> = Vec::new();
        let goes = |s: usize, unmet: &[u32], held: &[bool]| {
            unmet[s] == 0
                && (0..views.len()).any(|w| self.live(views, w, s) && (self.support[w][s] > 0 || held[w * m + s]))
        };
        for (u, reached) in reached.iter_mut().enumerate() {
            if !*reached && goes(u, &unmet, &held) {
                *reached = true;
                queue.push(u);
            }
        }
        while let Some(x) = queue.pop() {
            for &s in &after[x] {
                unmet[s as usize] -= 1;
            }
            for (w, view) in views.iter().enumerate() {
                for &s in &view.held_up[x] {
                    held[w * m + s as usize] = true;
                }
            }
            let touched = after[x].iter().chain(views.iter().flat_map(|v| &v.held_up[x]));
            for &s in touched {
                let s = s as usize;
                if !reached[s] && goes(s, &unmet, &held) {
                    reached[s] = true;
                    queue.push(s);
                }
            }
        }
        reached.iter().any(|r| !r)
    }

    /// The placed set, the view and whether the last move turned, as one slice (its last
    /// word the view and the turn): looked up at every node, so nothing is allocated.
    fn memo_key(&mut self) -> &[u64] {
        let last = self.words.len() - 1;
        self.words[last] = (self.view as u64) << 1 | self.just_turned as u64;
        &self.words
    }

    /// Whether part `c` may still go in in view `v` some time.
    fn live(&self, views: &[View], v: usize, c: usize) -> bool {
        self.open[v] && views[v].usable[c] && self.free[v][c] > 0 && self.swept[v][c] == 0 && self.holdable(views, v, c)
    }

    /// Whether something holds `c` in view `v`, or may still: a supporter not yet placed
    /// that leaves one of its free options free and is not in its way. Placing parts
    /// only ever takes this away (a supporter placed holds it), so liveness stays
    /// monotone.
    fn holdable(&self, views: &[View], v: usize, c: usize) -> bool {
        if self.support[v][c] > 0 {
            return true;
        }
        let blocked = &self.blocked[v][c];
        let free = match blocked.len() > 64 {
            true => u64::MAX,
            false => blocked.iter().enumerate().filter(|(_, b)| **b == 0).fold(0, |mask, (o, _)| mask | 1 << o),
        };
        views[v].holders[c].iter().any(|&(s, leaves)| !self.placed[s as usize] && leaves & free != 0)
    }

    /// Opens or closes view `v` (an opening view), keeping every part's live views.
    fn set_open(&mut self, views: &[View], v: usize, open: bool) {
        if self.open[v] == open {
            return;
        }
        let was: Vec<bool> = (0..self.placed.len()).map(|c| self.live(views, v, c)).collect();
        self.open[v] = open;
        for (c, was) in was.into_iter().enumerate() {
            self.set_live(views, v, c, was);
            self.refresh(views, v, c as u32);
        }
    }

    /// After the assembly's first part goes in in the current view, or before it is
    /// taken out again: the opening views other than the current one close or reopen.
    fn opening_views(&mut self, views: &[View], open: bool) {
        for v in 0..views.len() {
            if views[v].opening && v != self.view {
                self.set_open(views, v, open);
            }
        }
    }

    /// Recomputes whether `c` goes in now in view `v`, and its key there.
    fn refresh(&mut self, views: &[View], v: usize, c: u32) {
        let i = c as usize;
        let key = if !self.placed[i] && self.unmet[i] == 0 && self.support[v][i] > 0 && self.live(views, v, i) {
            let class = if self.live_views[i] == 1 { URGENT } else { LATER };
            let option = self.blocked[v][i].iter().position(|&b| b == 0);
            option.map(|o| (class, views[v].fallback[i][o] as u32, views[v].height[i] + self.jitter[i], c))
        } else {
            None
        };
        if key != self.key[v][i] {
            if let Some(old) = self.key[v][i] {
                self.ready[v].remove(&old);
            }
            if let Some(new) = key {
                self.ready[v].insert(new);
            }
            self.key[v][i] = key;
        }
    }

    /// Whether placing `c` now takes nothing still live from a part still to come.
    fn harmless(&self, views: &[View], c: usize) -> bool {
        views.iter().enumerate().all(|(w, view)| {
            let takes_grasp = view.victims[c].iter().any(|&(u, o)| {
                let u = u as usize;
                !self.placed[u] && self.live(views, w, u) && self.blocked[w][u][o as usize] == 0
            });
            let takes_sweep =
                view.hit_by[c].iter().any(|&u| !self.placed[u as usize] && self.live(views, w, u as usize));
            !takes_grasp && !takes_sweep
        })
    }

    fn first_move(&self, views: &[View]) -> Option<Move> {
        // The first part closes the opening views: never without a choice.
        if self.count > 0
            && let Some(&key) =
                self.ready[self.view].iter().take(HARMLESS_LOOKS).find(|k| self.harmless(views, k.3 as usize))
        {
            return Some(self.place_move(key, true));
        }
        self.next_move(views, None)
    }

    /// The untried move after `last` at the state `last` was made from (this state, once
    /// `last` is undone).
    fn sibling(&self, views: &[View], last: Move) -> Option<Move> {
        match last {
            Move::Place { forced: true, .. } => None,
            Move::Place { key, .. } | Move::Turn { key, .. } => self.next_move(views, Some(key)),
        }
    }

    /// The first move here whose key comes after `after`: placements and turns in one
    /// order (see [`Key`]).
    fn next_move(&self, views: &[View], after: Option<Key>) -> Option<Move> {
        let from = after.map_or(Bound::Unbounded, Bound::Excluded);
        let place = self.ready[self.view].range((from, Bound::Unbounded)).next().copied();
        let turn = self.turns(views).filter(|(key, _)| after.is_none_or(|a| *key > a)).min();
        match (place, turn) {
            (Some(p), Some((t, _))) if t < p => turn.map(|(key, to)| Move::Turn { from: self.view, to, key }),
            (Some(p), _) => Some(self.place_move(p, false)),
            (None, Some((key, to))) => Some(Move::Turn { from: self.view, to, key }),
            (None, None) => None,
        }
    }

    fn place_move(&self, key: Key, forced: bool) -> Move {
        let c = key.3;
        let option =
            self.blocked[self.view][c as usize].iter().position(|&b| b == 0).expect("a ready part has a free option");
        Move::Place { c, option: option as u32, key, forced }
    }

    /// The views to turn to, with their keys: those where parts go in now (none right
    /// after a turn). An opening view only before the first part (the same orientation,
    /// the fixture elsewhere).
    fn turns<'a>(&'a self, views: &'a [View]) -> impl Iterator<Item = (Key, usize)> + 'a {
        let here = views[self.view].orientation;
        (0..views.len())
            .filter(move |&w| {
                let reachable = match views[w].opening {
                    true => self.count == 0,
                    false => views[w].orientation != here && self.open[w],
                };
                !self.just_turned && w != self.view && reachable
            })
            .filter_map(move |w| {
                let first = self.ready[w].first()?;
                let class = if first.0 == URGENT { URGENT + 1 } else { LATER + 1 };
                Some(((class, !views[w].opening as u32, u32::MAX - self.ready[w].len() as u32, w as u32), w))
            })
    }

    fn apply(&mut self, views: &[View], after: &[Vec<u32>], mv: Move) {
        match mv {
            Move::Turn { from, to, .. } => {
                self.view = to;
                self.just_turned = true;
                if views[from].opening && self.count > 0 {
                    self.set_open(views, from, false);
                }
            }
            Move::Place { c, .. } => {
                self.place(views, after, c as usize);
                self.just_turned = false;
                if self.count == 1 {
                    self.opening_views(views, false);
                }
            }
        }
    }

    /// Undoes `mv`, which was the last move. `just_turned` depends on the move before it,
    /// which the caller's path holds: the caller restores it.
    fn undo(&mut self, views: &[View], after: &[Vec<u32>], mv: Move) {
        match mv {
            Move::Turn { from, .. } => {
                self.view = from;
                if views[from].opening && self.count > 0 {
                    self.set_open(views, from, true);
                }
            }
            Move::Place { c, .. } => {
                if self.count == 1 {
                    self.opening_views(views, true);
                }
                self.unplace(views, after, c as usize);
            }
        }
    }

    fn set_live(&mut self, views: &[View], v: usize, u: usize, was: bool) {
        let now = self.live(views, v, u);
        if was == now {
            return;
        }
        let before = self.live_views[u];
        if now {
            self.live_views[u] += 1;
        } else {
            self.live_views[u] -= 1;
        }
        if !self.placed[u] {
            if before == 0 {
                self.dead -= 1;
            } else if self.live_views[u] == 0 {
                self.dead += 1;
            }
            self.lost |= !now;
        }
        // Its one live view, or no longer: its keys change class.
        if before == 1 || self.live_views[u] == 1 {
            for w in 0..views.len() {
                self.refresh(views, w, u as u32);
            }
        }
    }

    /// The parts whose liveness placing or taking out `i` may change, in each open view,
    /// with their liveness before: the parts it holds up (a supporter they may still
    /// wait for), whose grasps it blocks and whose sweeps it is in. Taken before any
    /// count changes, since each count feeds every other's liveness.
    fn touched_by(&mut self, views: &[View], i: usize) -> Vec<(usize, u32, bool)> {
        let mut touched = std::mem::take(&mut self.touched);
        touched.clear();
        let m = self.placed.len();
        self.generation = self.generation.wrapping_add(1);
        if self.generation == 0 {
            self.stamp.fill(0);
            self.generation = 1;
        }
        for (v, view) in views.iter().enumerate() {
            if !self.open[v] {
                continue;
            }
            let parts = view.held_up[i].iter().chain(view.victims[i].iter().map(|(u, _)| u)).chain(&view.hit_by[i]);
            for &u in parts {
                let seen = &mut self.stamp[v * m + u as usize];
                if *seen != self.generation {
                    *seen = self.generation;
                    touched.push((v, u, false));
                }
            }
        }
        for t in &mut touched {
            t.2 = self.live(views, t.0, t.1 as usize);
        }
        touched
    }

    /// After `touched_by`'s parts' counts changed: their live views and keys.
    fn retouch(&mut self, views: &[View], touched: Vec<(usize, u32, bool)>) {
        for &(v, u, was) in &touched {
            self.set_live(views, v, u as usize, was);
            self.refresh(views, v, u);
        }
        self.touched = touched;
    }

    fn place(&mut self, views: &[View], after: &[Vec<u32>], i: usize) {
        let touched = self.touched_by(views, i);
        self.placed[i] = true;
        self.words[i / 64] |= 1 << (i % 64);
        self.count += 1;
        if self.live_views[i] == 0 {
            self.dead -= 1;
        }
        for &s in &after[i] {
            self.unmet[s as usize] -= 1;
        }
        // A closed view is never reopened before this is undone: its counts can wait.
        for (v, view) in views.iter().enumerate() {
            if !self.open[v] {
                continue;
            }
            self.refresh(views, v, i as u32);
            for &s in &after[i] {
                self.refresh(views, v, s);
            }
            for &s in &view.held_up[i] {
                self.support[v][s as usize] += 1;
            }
            for &(u, o) in &view.victims[i] {
                let (u, o) = (u as usize, o as usize);
                self.blocked[v][u][o] += 1;
                if self.blocked[v][u][o] == 1 {
                    self.free[v][u] -= 1;
                }
            }
            for &u in &view.hit_by[i] {
                self.swept[v][u as usize] += 1;
            }
        }
        self.retouch(views, touched);
    }

    fn unplace(&mut self, views: &[View], after: &[Vec<u32>], i: usize) {
        let touched = self.touched_by(views, i);
        for (v, view) in views.iter().enumerate() {
            if !self.open[v] {
                continue;
            }
            for &u in &view.hit_by[i] {
                self.swept[v][u as usize] -= 1;
            }
            for &(u, o) in &view.victims[i] {
                let (u, o) = (u as usize, o as usize);
                self.blocked[v][u][o] -= 1;
                if self.blocked[v][u][o] == 0 {
                    self.free[v][u] += 1;
                }
            }
            for &s in &view.held_up[i] {
                self.support[v][s as usize] -= 1;
            }
        }
        for &s in &after[i] {
            self.unmet[s as usize] += 1;
        }
        self.placed[i] = false;
        self.words[i / 64] &= !(1 << (i % 64));
        self.count -= 1;
        if self.live_views[i] == 0 {
            self.dead += 1;
        }
        self.retouch(views, touched);
        for v in 0..views.len() {
            if !self.open[v] {
                continue;
            }
            self.refresh(views, v, i as u32);
            for &s in &after[i] {
                self.refresh(views, v, s);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use std::collections::HashMap;

    use nalgebra::Vector3;
    use proptest::prelude::*;

    use super::super::{Opt, Part};
    use super::*;
    use crate::cancel::Cancel;
    use crate::model::{GraspId, Sequencer};
    use crate::sequence::reason::Obstruction;

    /// One part in one view: whether it may go in there at all, what holds it (nothing
    /// listed and `supported`: the fixture), what its sweep hits and its grasps' conflicts.
    #[derive(Clone, Debug)]
    struct Spec {
        usable: bool,
        supported: bool,
        supporters: Vec<usize>,
        hits: Vec<usize>,
        options: Vec<(bool, Vec<usize>)>,
    }

    fn problem(view: &[Spec], told_after: &[Vec<usize>], orientation: Orientation) -> StepProblem {
        let parts = view
            .iter()
            .enumerate()
            .map(|(i, spec)| Part {
                instance: i,
                options: spec
                    .options
                    .iter()
                    .enumerate()
                    .map(|(k, (fallback, conflicts))| Opt {
                        option: k,
                        grasp: GraspId(k as u32),
                        fallback: *fallback,
                        cost: 1.0,
                        conflicts: conflicts.clone(),
                    })
                    .collect(),
                preds: told_after[i].clone(),
                told_after: told_after[i].clone(),
                hits: spec.hits.clone(),
                supporters: spec.supporters.clone(),
                supported: spec.supported,
                awkward: Vec::new(),
                position: Vector3::new(0.0, 0.0, i as f64),
            })
            .collect();
        let dead = view.iter().enumerate().filter(|(_, s)| !s.usable).map(|(i, _)| (i, Obstruction::RestsOnLaterSteps));
        StepProblem { orientation, cost_first: false, shorten_travel: false, parts, dead: dead.collect() }
    }

    fn budget() -> Budget {
        let exact = Sequencer::Exact { time_budget: 1e6, node_budget: 10_000_000 };
        Budget::new(&exact, &Cancel::new())
    }

    /// Whether part `c` goes in in view `view` with `placed` (a bit set) built.
    fn goes_in(view: &[Spec], told_after: &[Vec<usize>], c: usize, placed: u32) -> Option<usize> {
        let has = |x: usize| placed & (1 << x) != 0;
        let s = &view[c];
        let ok = s.usable
            && told_after[c].iter().all(|&p| has(p))
            && (s.supported || s.supporters.iter().any(|&x| has(x)))
            && !s.hits.iter().any(|&h| has(h));
        ok.then(|| s.options.iter().position(|(_, conflicts)| !conflicts.iter().any(|&x| has(x)))).flatten()
    }

    fn brute_force(views: &[Vec<Spec>], told_after: &[Vec<usize>]) -> bool {
        fn feasible(views: &[Vec<Spec>], told: &[Vec<usize>], placed: u32, seen: &mut HashMap<u32, bool>) -> bool {
            let n = told.len();
            if placed == (1 << n) - 1 {
                return true;
            }
            if let Some(&known) = seen.get(&placed) {
                return known;
            }
            let result = (0..n).filter(|&c| placed & (1 << c) == 0).any(|c| {
                views.iter().any(|view| goes_in(view, told, c, placed).is_some())
                    && feasible(views, told, placed | (1 << c), seen)
            });
            seen.insert(placed, result);
            result
        }
        feasible(views, told_after, 0, &mut HashMap::new())
    }

    const ORIENTATIONS: [Orientation; 3] = [Orientation::ZUp, Orientation::ZDown, Orientation::XUp];

    fn problems(views: &[Vec<Spec>], told_after: &[Vec<usize>]) -> Vec<ViewProblem> {
        views
            .iter()
            .zip(ORIENTATIONS)
            .map(|(view, o)| ViewProblem { problem: problem(view, told_after, o), orientation: o, opening: false })
            .collect()
    }

    fn spec(supported: bool, supporters: &[usize], usable: bool) -> Spec {
        Spec {
            usable,
            supported,
            supporters: supporters.to_vec(),
            hits: Vec::new(),
            options: vec![(false, Vec::new())],
        }
    }

    /// Replays the phases against the specs: every insertion valid in its own view.
    fn check(views: &[Vec<Spec>], told_after: &[Vec<usize>], phases: &[Phase]) {
        let mut placed = 0u32;
        for (k, phase) in phases.iter().enumerate() {
            assert!(k == 0 || phases[k - 1].view != phase.view, "two phases in a row in one view");
            for action in &phase.solution.actions {
                let c = action.instance;
                assert!(placed & (1 << c) == 0, "p{c} placed twice");
                let option = goes_in(&views[phase.view], told_after, c, placed);
                assert!(option.is_some(), "p{c} cannot go in in view {}", phase.view);
                let conflicts = &views[phase.view][c].options[action.option].1;
                assert!(!conflicts.iter().any(|&x| placed & (1 << x) != 0), "p{c}'s grasp hits a placed part");
                placed |= 1 << c;
            }
        }
        assert_eq!(placed, (1 << told_after.len()) - 1, "a part is missing");
    }

    #[test]
    fn a_plate_that_hangs_goes_in_once_the_assembly_is_turned_over() {
        // Upright, 1 hangs under 0; upside down, it sits on it.
        let views = vec![
            vec![spec(true, &[], true), spec(false, &[], false)],
            vec![spec(false, &[], true), spec(false, &[0], true)],
        ];
        let told = vec![Vec::new(); 2];
        let Turning::Found(phases) = turning(&problems(&views, &told), 0, &mut budget()) else {
            panic!("no order found")
        };
        check(&views, &told, &phases);
        let views_used: Vec<usize> = phases.iter().map(|p| p.view).collect();
        assert_eq!(views_used, [0, 1]);
    }

    #[test]
    fn a_chassis_whose_wheels_hang_below_it_starts_on_the_fixture_where_it_is() {
        // Upright, nothing stands on the fixture (the wheels hang from the chassis, 0);
        // upside down, the wheels sit on it. The opening view holds the chassis where it is.
        let upright = vec![spec(false, &[], true), spec(false, &[], false), spec(false, &[], false)];
        let down = vec![spec(false, &[], true), spec(false, &[0], true), spec(false, &[0], true)];
        let opening = vec![spec(true, &[], true), spec(false, &[], false), spec(false, &[], false)];
        let told = vec![Vec::new(); 3];
        let mut views = problems(&[upright.clone(), down.clone()], &told);
        let no_opening = turning(&views, 0, &mut budget());
        assert!(matches!(no_opening, Turning::Infeasible), "built with nothing on the fixture");
        views.push(ViewProblem {
            problem: problem(&opening, &told, Orientation::ZUp),
            orientation: Orientation::ZUp,
            opening: true,
        });
        let Turning::Found(phases) = turning(&views, 0, &mut budget()) else { panic!("no order found") };
        check(&[upright, down, opening], &told, &phases);
        let views_used: Vec<usize> = phases.iter().map(|p| p.view).collect();
        assert_eq!(views_used, [2, 1]);
    }

    #[test]
    fn a_part_whose_only_supporter_blocks_its_grasp_is_dead_from_the_start() {
        // 1 rests only on 0, and 0 is in the way of 1's only grasp: it can go in neither
        // before 0 (nothing holds it) nor after (no grasp is free). Known at once, not
        // after every order of what else the step holds was tried.
        let mut held = spec(false, &[0], true);
        held.options = vec![(false, vec![0])];
        let mut views = vec![spec(true, &[], true), held];
        views.extend((0..20).map(|_| spec(true, &[], true)));
        let told = vec![Vec::new(); views.len()];
        let mut budget = budget();
        let outcome = turning(&problems(&[views], &told), 0, &mut budget);
        assert!(matches!(outcome, Turning::Infeasible), "not proved impossible");
        assert_eq!(budget.nodes, 0, "searched before seeing it");
    }

    #[test]
    fn two_parts_each_in_the_way_of_the_others_grasps_are_proved_impossible_before_any_search() {
        // In every view, 0's only grasp hits 1 and 1's hits 0: whichever goes in first
        // blocks the other. The forced precedences (0 before 1, 1 before 0) say so at once.
        let mut first = spec(true, &[], true);
        first.options = vec![(false, vec![1])];
        let mut second = spec(true, &[], true);
        second.options = vec![(false, vec![0])];
        let mut view = vec![first, second];
        view.extend((0..30).map(|_| spec(true, &[], true)));
        let told = vec![Vec::new(); view.len()];
        let views = vec![view.clone(), view];
        let mut budget = budget();
        let outcome = turning(&problems(&views, &told), 0, &mut budget);
        assert!(matches!(outcome, Turning::Infeasible), "not proved impossible");
        assert_eq!(budget.nodes, 0, "searched before seeing it");
    }

    #[test]
    fn a_supporter_in_the_way_of_one_grasp_leaves_the_other() {
        // 1 rests only on 0, which blocks its first grasp but not its second.
        let mut held = spec(false, &[0], true);
        held.options = vec![(false, vec![0]), (true, Vec::new())];
        let views = vec![vec![spec(true, &[], true), held]];
        let told = vec![Vec::new(); 2];
        let Turning::Found(phases) = turning(&problems(&views, &told), 0, &mut budget()) else {
            panic!("no order found")
        };
        check(&views, &told, &phases);
    }

    /// Random parts in three views: each may be unusable in a view, held by the fixture or
    /// by others, and hit or be hit by others' sweeps and grasps there.
    fn instances(max: usize) -> impl Strategy<Value = (Vec<Vec<Spec>>, Vec<Vec<usize>>)> {
        (1..=max).prop_flat_map(|n| {
            let spec = (
                prop::bool::weighted(0.8),
                prop::bool::weighted(0.3),
                prop::collection::vec(0..n, 0..=2),
                prop::collection::vec(0..n, 0..=2),
                prop::collection::vec((any::<bool>(), prop::collection::vec(0..n, 0..=2)), 1..=2),
            )
                .prop_map(|(usable, supported, supporters, hits, options)| Spec {
                    usable,
                    supported,
                    supporters,
                    hits,
                    options,
                });
            let views = prop::collection::vec(prop::collection::vec(spec, n), 1..=3);
            let told = prop::collection::vec(prop::collection::vec(0..n, 0..=1), n);
            (views, told).prop_map(|(mut views, mut told)| {
                for view in &mut views {
                    for (i, s) in view.iter_mut().enumerate() {
                        s.supporters.retain(|&x| x != i);
                        s.hits.retain(|&x| x != i);
                        for (_, c) in &mut s.options {
                            c.retain(|&x| x != i);
                        }
                    }
                }
                for (i, t) in told.iter_mut().enumerate() {
                    t.retain(|&x| x < i);
                }
                (views, told)
            })
        })
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(400))]

        /// Small instances: the search finds an order, turning where it must, exactly when
        /// one exists, and every order it gives is valid in the views it names.
        #[test]
        fn turning_finds_an_order_whenever_one_exists((views, told) in instances(8)) {
            let exists = brute_force(&views, &told);
            match turning(&problems(&views, &told), 0, &mut budget()) {
                Turning::Found(phases) => {
                    prop_assert!(exists);
                    check(&views, &told, &phases);
                }
                Turning::Infeasible => prop_assert!(!exists, "said impossible, but brute force builds it"),
                Turning::OutOfBudget { .. } => prop_assert!(false, "out of budget on {} parts", told.len()),
            }
        }
    }
}
