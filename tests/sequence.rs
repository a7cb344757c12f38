//! Tests of the sequencer a user relies on: exact against greedy, infeasible steps
//! explained, an independent optimality oracle, random LEGO stacks, snapshots of the
//! graph and plan documents, and determinism.
//!
//! Run with `ASMC_BLESS=1` to rewrite `tests/snapshots/*.json` after reviewing changes.

use std::fmt::Write;
use std::path::Path;

use proptest::prelude::*;

use asmc::diag::{self, Code, Diagnostic, Severity};
use asmc::driver::{self, Checked, Planned};
use asmc::graph::EdgeKind;
use asmc::model::Sequencer;
use asmc::source::FsWorld;

// ---------------------------------------------------------------------------------------
// Helpers

/// An exact sequencer with a budget no test here comes near, so `optimal` is a proof.
fn exact() -> Sequencer {
    Sequencer::Exact { time_budget: 600.0, node_budget: 50_000_000 }
}

/// Checks `text` as the file `path` and chooses its root; panics on any front-end error.
fn checked(path: &str, text: &str) -> Checked {
    let mut checked = driver::check_text(&FsWorld, Path::new(path), text.to_string());
    let extra = driver::select_root(&mut checked, None);
    assert!(extra.is_none() && !checked.has_errors(), "{path} does not check:\n{}", render(&checked, extra.iter()));
    checked
}

fn read_example(name: &str) -> (String, String) {
    let path = format!("examples/{name}.asm");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    (path, text)
}

fn render<'a>(checked: &'a Checked, extra: impl Iterator<Item = &'a Diagnostic>) -> String {
    let mut out = String::new();
    for d in checked.diagnostics.iter().chain(extra) {
        out.push_str(&diag::render_human(d, &checked.program.sources, false));
    }
    out
}

fn errors(checked: &Checked) -> Vec<&Diagnostic> {
    checked.diagnostics.iter().filter(|d| d.severity() == Severity::Error).collect()
}

/// The outcome of compiling one text with one sequencer.
struct Outcome {
    checked: Checked,
    planned: Option<Planned>,
}

impl Outcome {
    fn fallbacks(&self) -> usize {
        self.planned.as_ref().expect("a plan").sequence.fallbacks()
    }

    /// The plan, which `driver::plan` has verified; panics with the diagnostics if none.
    fn plan(&self) -> &Planned {
        match &self.planned {
            Some(p) => {
                let errors = errors(&self.checked);
                assert!(errors.is_empty(), "a plan with errors:\n{}", render(&self.checked, std::iter::empty()));
                p
            }
            None => panic!("no plan:\n{}", render(&self.checked, std::iter::empty())),
        }
    }

    fn plan_json(&self, source: &str) -> String {
        let planned = self.plan();
        let doc = asmc::emit::plan_doc::plan_doc(
            &self.checked.model,
            &planned.analyzed.geometry,
            &planned.sequence,
            &self.checked.program.sources,
            source,
        );
        to_json(&doc)
    }

    /// `(part, grasp short name, fallback)` in build order, across all assemblies.
    fn order(&self) -> Vec<(String, String, bool)> {
        let planned = self.plan();
        let model = &self.checked.model;
        planned
            .sequence
            .assemblies
            .iter()
            .flat_map(|a| {
                let assembly = model.assembly(a.assembly);
                a.actions.iter().map(move |x| {
                    let grasp = model.grasp(x.grasp).name.rsplit("::").next().unwrap_or("").to_string();
                    (assembly.instances[x.instance].name.clone(), grasp, x.fallback)
                })
            })
            .collect()
    }
}

/// Compiles `text` with `sequencer` (`None`: the file's own plan settings).
fn compile(path: &str, text: &str, sequencer: Option<Sequencer>) -> Outcome {
    let mut checked = checked(path, text);
    let planned = driver::plan(&FsWorld, &mut checked, sequencer);
    Outcome { checked, planned }
}

fn to_json<T: serde::Serialize>(doc: &T) -> String {
    let mut text = serde_json::to_string_pretty(doc).expect("serialisable");
    text.push('\n');
    text
}

// ---------------------------------------------------------------------------------------
// 1. Greedy against exact

#[test]
fn wall_exact_uses_fewer_fallbacks_than_greedy() {
    let (path, text) = read_example("wall");
    let greedy = compile(&path, &text, Some(Sequencer::Greedy));
    let exact = compile(&path, &text, Some(exact()));
    let (g, e) = (greedy.fallbacks(), exact.fallbacks());
    eprintln!("wall: greedy {g} fallbacks, exact {e}");
    assert!(e < g, "exact uses {e} fallbacks, greedy {g}");
    // The base plate is pressed (no pinch holds it) and each course needs one press: 5.
    assert_eq!(e, 5, "exact order: {:?}", exact.order());
    assert!(exact.plan().sequence.optimal, "the wall is small enough to be solved exactly");
    assert_eq!(exact.plan().sequence.sequencer, "exact");
    assert_eq!(greedy.plan().sequence.sequencer, "greedy");
    assert!(!greedy.plan().sequence.optimal, "greedy proves nothing");
    // Courses 2 and 4: the 2x2s at the ends go first, the 2x4 between them is pressed.
    let order = exact.order();
    let pos = |name: &str| order.iter().position(|(p, _, _)| p == name).expect(name);
    for (left, mid, right) in [("b1", "b2", "b3"), ("d1", "d2", "d3")] {
        assert!(pos(left) < pos(mid) && pos(right) < pos(mid), "{order:?}");
        assert!(order[pos(mid)].2, "{mid} is pressed: {order:?}");
        assert!(!order[pos(left)].2 && !order[pos(right)].2, "{order:?}");
    }
}

/// A 1x2 brick `mid` between two 2x2s along x (`west`, `east`) and two along y
/// (`north`, `south`), listed last. In file order each neighbour is pinched first, after
/// which no pinch reaches `mid`; placing `mid` first leaves a free pinch for every brick.
fn ring(cell_header: &str, cell: &str) -> String {
    format!(
        "{cell_header}
use std::lego::{{brick_2x2, brick_1x2}}

assembly ring in {cell} at (450 mm, 0, 0) {{
    grid (1 stud, 1 stud, 1 plate)
    step \"ring\" {{
        west: brick_2x2 at (-2, 0) level 0
        east: brick_2x2 at (2, 0) level 0
        north: brick_2x2 at (0, 1.5) level 0
        south: brick_2x2 at (0, -1.5) level 0
        mid: brick_1x2 at (0, 0) level 0
    }}
}}
"
    )
}

const PINCH_ONLY: &str = "use std::robots::kr5_sixx
use std::grasps::{pinch_x, pinch_y}

cell pinch_only {
    robot kr5_sixx at (0, 0, 0)
    grasps pinch_x, pinch_y
    feeder at (250 mm, -300 mm, 0)
}";

#[test]
fn greedy_fails_where_exact_finds_an_order_without_fallbacks() {
    let text = ring(PINCH_ONLY, "pinch_only");
    let greedy = compile("ring.asm", &text, Some(Sequencer::Greedy));
    assert!(greedy.planned.is_none(), "greedy found an order: {:?}", greedy.order());
    let e0801: Vec<&Diagnostic> = greedy.checked.diagnostics.iter().filter(|d| d.code == Code::NoValidOrder).collect();
    assert_eq!(e0801.len(), 1, "{}", render(&greedy.checked, std::iter::empty()));
    assert!(e0801[0].message.contains("`mid`"), "{}", e0801[0].message);
    assert!(e0801[0].message.contains("not proved minimal"), "greedy proves nothing: {}", e0801[0].message);

    let exact = compile("ring.asm", &text, Some(exact()));
    let order = exact.order();
    assert_eq!(exact.fallbacks(), 0, "{order:?}");
    assert_eq!(order[0].0, "mid", "only `mid` first leaves every brick a pinch: {order:?}");
    assert!(exact.plan().sequence.optimal);
}

#[test]
fn greedy_presses_where_exact_pinches_everything() {
    // The same ring in the std workbench, whose `top` press is the fallback.
    let text = ring("use std::cells::workbench", "workbench");
    let greedy = compile("ring.asm", &text, Some(Sequencer::Greedy));
    let exact = compile("ring.asm", &text, Some(exact()));
    let greedy_order = greedy.order();
    assert_eq!(greedy.fallbacks(), 1, "{greedy_order:?}");
    assert_eq!(greedy_order.last().expect("five actions"), &("mid".to_string(), "top".to_string(), true));
    assert_eq!(exact.fallbacks(), 0, "{:?}", exact.order());
}

// ---------------------------------------------------------------------------------------
// 2. Infeasible steps

#[test]
fn infeasible_when_every_grasp_hits_an_earlier_step() {
    // The ring's neighbours in step 1, `mid` alone in step 2: both pinches of `mid` hit
    // bricks that are already there, and the cell has no press.
    let text = format!(
        "{PINCH_ONLY}
use std::lego::{{brick_2x2, brick_1x2}}

assembly ring in pinch_only at (450 mm, 0, 0) {{
    grid (1 stud, 1 stud, 1 plate)
    step \"neighbours\" {{
        west: brick_2x2 at (-2, 0) level 0
        east: brick_2x2 at (2, 0) level 0
        north: brick_2x2 at (0, 1.5) level 0
        south: brick_2x2 at (0, -1.5) level 0
    }}
    step \"middle\" {{
        mid: brick_1x2 at (0, 0) level 0
    }}
}}
"
    );
    for sequencer in [exact(), Sequencer::Greedy] {
        let outcome = compile("late_mid.asm", &text, Some(sequencer.clone()));
        assert!(outcome.planned.is_none(), "{sequencer:?} placed it: {:?}", outcome.order());
        let errors = errors(&outcome.checked);
        assert_eq!(errors.len(), 1, "{}", render(&outcome.checked, std::iter::empty()));
        let d = errors[0];
        assert_eq!(d.code, Code::NoValidOrder);
        assert_eq!(d.code.as_str(), "E0801");
        assert!(
            d.message.starts_with("step 2 \"middle\" of `ring` cannot be built: no order places `mid`"),
            "{}",
            d.message
        );
        // A part that is dead on its own is a proved minimal set, with no other part.
        assert!(!d.message.contains("not proved minimal"), "{}", d.message);
        assert!(d.secondary.is_empty(), "only `mid` is to blame: {}", render(&outcome.checked, std::iter::empty()));
        let why = &d.primary.message;
        assert!(why.contains("every grasp hits a part of an earlier step"), "{why}");
        assert!(why.contains("`pinch_x` hits `west`") || why.contains("`pinch_x` hits `east`"), "{why}");
        assert!(why.contains("`pinch_y` hits `north`") || why.contains("`pinch_y` hits `south`"), "{why}");
        let help = d.help.as_deref().unwrap_or("");
        assert!(help.contains("move a part to another step"), "{help}");
        let text = outcome.checked.program.sources.text(d.primary.span);
        assert!(text.starts_with("mid: brick_1x2"), "points at `mid`: {text}");
    }
}

// ---------------------------------------------------------------------------------------
// 3. Optimality oracle

/// One step of `rows` x `cols` 2x2 bricks, packed (columns along x, rows along y).
fn packed_layer(rows: usize, cols: usize) -> String {
    let mut out = String::from(
        "use std::lego::brick_2x2\nuse std::cells::workbench\n\nassembly layer in workbench at (450 mm, 0, 0) {\n    grid (1 stud, 1 stud, 1 plate)\n    step \"layer\" {\n",
    );
    for r in 0..rows {
        for c in 0..cols {
            let x = 2 * c as i64 - cols as i64 + 1;
            let y = 2 * r as i64 - rows as i64 + 1;
            let _ = writeln!(out, "        b{r}_{c}: brick_2x2 at ({x}, {y}) level 0");
        }
    }
    out.push_str("    }\n}\n");
    out
}

/// The fewest fallbacks over all orders of one step, by exhaustive search over placed
/// sets, from the compiler's graph alone: option `g` of `b` is free while no brick its
/// `grasp` edges point to is placed; a brick uses a fallback iff no non-fallback option
/// is free. `None` if some set of bricks cannot be completed.
fn oracle(checked: &Checked, planned: &Planned) -> Option<u32> {
    let model = &checked.model;
    let geo = &planned.analyzed.geometry.assemblies[0];
    let graph = &planned.analyzed.graph.assemblies[0];
    let n = geo.parts.len();
    assert!(n <= 24, "too many bricks for brute force");
    // Per brick, per usable option: (fallback, mask of bricks it hits).
    let mut options: Vec<Vec<(bool, u32)>> = geo
        .parts
        .iter()
        .map(|p| p.grasps.iter().map(|o| (model.grasp(o.grasp).fallback, 0u32)).collect())
        .collect();
    let mut grasp_edges = 0;
    for e in &graph.edges {
        if e.kind != EdgeKind::Grasp {
            continue;
        }
        grasp_edges += 1;
        let g = e.grasp.expect("grasp edges name their grasp");
        let k = geo.parts[e.from].grasps.iter().position(|o| o.grasp == g).expect("edge of a usable option");
        options[e.from][k].1 |= 1 << e.to;
    }
    if n > 1 {
        assert!(grasp_edges > 0, "a packed layer has grasp conflicts");
    }
    // best[mask] = fewest fallbacks to place the rest once `mask` is placed.
    const UNKNOWN: u8 = u8::MAX;
    const IMPOSSIBLE: u8 = u8::MAX - 1;
    fn go(mask: u32, n: usize, options: &[Vec<(bool, u32)>], best: &mut [u8]) -> u8 {
        if mask == (1u32 << n) - 1 {
            return 0;
        }
        if best[mask as usize] != UNKNOWN {
            return best[mask as usize];
        }
        let mut result = IMPOSSIBLE;
        for b in 0..n {
            if mask & (1 << b) != 0 {
                continue;
            }
            let free: Vec<bool> = options[b].iter().filter(|(_, hits)| hits & mask == 0).map(|(f, _)| *f).collect();
            if free.is_empty() {
                continue;
            }
            let fallback = !free.iter().any(|f| !f) as u8;
            let rest = go(mask | (1 << b), n, options, best);
            if rest != IMPOSSIBLE {
                result = result.min(rest + fallback);
            }
        }
        best[mask as usize] = result;
        result
    }
    let mut best = vec![UNKNOWN; 1usize << n];
    let r = go(0, n, &options, &mut best);
    (r != IMPOSSIBLE).then_some(r as u32)
}

#[test]
fn exact_matches_brute_force_on_packed_layers() {
    let mut table = Vec::new();
    for rows in 1..=4 {
        for cols in 1..=5 {
            let text = packed_layer(rows, cols);
            let started = std::time::Instant::now();
            let outcome = compile("layer.asm", &text, Some(exact()));
            let planned = outcome.plan();
            let t1 = started.elapsed();
            let oracle = oracle(&outcome.checked, planned).expect("a packed layer is buildable");
            eprintln!("compile {:?}, oracle {:?}", t1, started.elapsed() - t1);
            let got = planned.sequence.fallbacks() as u32;
            eprintln!("{rows}x{cols}: oracle {oracle}, exact {got}, {:?}", started.elapsed());
            table.push(((rows, cols), oracle));
            assert_eq!(got, oracle, "{rows}x{cols}: {:?}", outcome.order());
            assert!(planned.sequence.optimal, "{rows}x{cols} is proved optimal");
            assert!(!planned.sequence.budget_exhausted);
        }
    }
    eprintln!("{table:?}");
}
