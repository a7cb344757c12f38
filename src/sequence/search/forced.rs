//! Precedences that every order of a step obeys, whatever view each part goes in in,
//! found by propagation before the turning search: they prove many steps impossible at
//! once (where depth-first search would run out of its budget first), and they cut the
//! search where an order exists.
//!
//! A part goes in by one of its *ways*: a view and a grasp. Each way asks that some parts
//! come after the part (its sweep's and its grasp's) and, unless the part stands on the
//! fixture, that one of its holders come before it. Rules, applied until nothing changes:
//! - a way is closed once a part it needs after comes before, or every holder after;
//! - the parts every open way needs after come after;
//! - the one holder every open way could use comes before;
//! - a part with no open way, or a part that comes before itself, proves the step
//!   impossible.

use super::{ViewProblem, turning::View};

/// One way a part goes in.
struct Way {
    /// Must come after the part.
    after: Vec<u32>,
    /// One of them must come before it; `None`: it stands on the fixture, or on a part
    /// placed before the step.
    holders: Option<Vec<u32>>,
}

/// Per part, every part it must come after (those the file puts first among them), or
/// `None`: no order exists.
///
/// Every view counts as open for good, opening views included: a relaxation, so what
/// it proves of the relaxed step holds of the step.
pub(super) fn forced_precedences(
    problems: &[ViewProblem],
    views: &[View],
    after: &[Vec<u32>],
) -> Option<Vec<Vec<u32>>> {
    let m = after.len();
    let mut ways: Vec<Vec<Way>> = (0..m).map(|c| ways_of(problems, views, c)).collect();
    let mut order = Closure::new(m);
    for (first, thens) in after.iter().enumerate() {
        for &then in thens {
            order.add(first, then as usize).ok()?;
        }
    }
    // Each pass either changes something or ends the loop; bounded anyway, since what has
    // been derived is sound at any point.
    const PASSES: usize = 64;
    for _ in 0..PASSES {
        let mut changed = false;
        for (c, ways) in ways.iter_mut().enumerate() {
            let open = |way: &Way| {
                way.after.iter().all(|&q| !order.precedes(q as usize, c))
                    && way.holders.as_ref().is_none_or(|hs| hs.iter().any(|&h| !order.precedes(c, h as usize)))
            };
            let before = ways.len();
            ways.retain(open);
            changed |= ways.len() != before;
            let (first, rest) = ways.split_first()?;
            for &q in &first.after {
                if rest.iter().all(|w| w.after.binary_search(&q).is_ok()) {
                    changed |= order.add(c, q as usize).ok()?;
                }
            }
            let mut holder = None;
            let one_holder = ways.iter().all(|w| match &w.holders {
                Some(hs) => hs.iter().all(|&h| *holder.get_or_insert(h) == h),
                None => false,
            });
            if one_holder && let Some(h) = holder {
                changed |= order.add(h as usize, c).ok()?;
            }
        }
        if !changed {
            break;
        }
    }
    Some((0..m).map(|c| order.firsts(c).map(|p| p as u32).collect()).collect())
}

/// The ways part `c` may go in, over every view where it is usable.
fn ways_of(problems: &[ViewProblem], views: &[View], c: usize) -> Vec<Way> {
    let mut ways = Vec::new();
    for (problem, view) in problems.iter().zip(views) {
        if !view.usable[c] {
            continue;
        }
        let hits = &problem.problem.parts[c].hits;
        for (o, conflicts) in view.options[c].iter().enumerate() {
            let mut after: Vec<u32> = conflicts.iter().copied().chain(hits.iter().map(|&h| h as u32)).collect();
            after.sort_unstable();
            after.dedup();
            // The view's holders already leave out those the sweep hits; past 64 options
            // their masks cannot tell options apart, and any of them counts.
            let leaves = |mask: u64| o >= 64 || mask >> o & 1 == 1;
            let holders = (!view.supported[c])
                .then(|| view.holders[c].iter().filter(|&&(_, mask)| leaves(mask)).map(|&(s, _)| s).collect());
            ways.push(Way { after, holders });
        }
    }
    ways
}

/// A strict order, kept transitively closed, as one row of bits per part.
struct Closure {
    words: usize,
    /// `succ[a]` has bit `b`: `a` comes before `b`.
    succ: Vec<u64>,
    /// `pred[b]` has bit `a`.
    pred: Vec<u64>,
}

struct Cycle;

impl Closure {
    fn new(m: usize) -> Closure {
        let words = m.div_ceil(64).max(1);
        Closure { words, succ: vec![0; m * words], pred: vec![0; m * words] }
    }

    /// The parts that come before `b`.
    fn firsts(&self, b: usize) -> impl Iterator<Item = usize> + '_ {
        bits(&self.pred[b * self.words..(b + 1) * self.words])
    }

    fn precedes(&self, a: usize, b: usize) -> bool {
        self.succ[a * self.words + b / 64] >> (b % 64) & 1 == 1
    }

    /// `a` before `b`, and all that follows from it; whether it was new.
    fn add(&mut self, a: usize, b: usize) -> Result<bool, Cycle> {
        if a == b || self.precedes(b, a) {
            return Err(Cycle);
        }
        if self.precedes(a, b) {
            return Ok(false);
        }
        let w = self.words;
        // Everything up to `a` comes before everything from `b` on.
        let mut firsts = self.pred[a * w..(a + 1) * w].to_vec();
        firsts[a / 64] |= 1 << (a % 64);
        let mut thens = self.succ[b * w..(b + 1) * w].to_vec();
        thens[b / 64] |= 1 << (b % 64);
        for x in bits(&firsts) {
            for (row, add) in self.succ[x * w..(x + 1) * w].iter_mut().zip(&thens) {
                *row |= add;
            }
        }
        for y in bits(&thens) {
            for (row, add) in self.pred[y * w..(y + 1) * w].iter_mut().zip(&firsts) {
                *row |= add;
            }
        }
        Ok(true)
    }
}

fn bits(words: &[u64]) -> impl Iterator<Item = usize> + '_ {
    words.iter().enumerate().flat_map(|(i, &word)| {
        let mut word = word;
        std::iter::from_fn(move || {
            (word != 0).then(|| {
                let bit = word.trailing_zeros() as usize;
                word &= word - 1;
                i * 64 + bit
            })
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_order_is_kept_closed_and_a_cycle_is_refused() {
        let mut order = Closure::new(70);
        assert!(order.add(0, 65).is_ok_and(|new| new));
        assert!(order.add(65, 3).is_ok_and(|new| new));
        assert!(order.precedes(0, 3), "0 < 65 < 3");
        assert!(order.add(0, 3).is_ok_and(|new| !new), "already known");
        assert!(order.add(3, 0).is_err(), "3 < 0 closes a cycle");
        assert!(order.add(5, 5).is_err());
    }
}
