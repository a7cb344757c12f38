//! Tests of the sequencer a user relies on: exact against greedy, infeasible steps
//! explained, an independent optimality oracle, random LEGO stacks, snapshots of the
//! graph and plan documents, and determinism.
//!
//! Run with `ASMC_BLESS=1` to rewrite `tests/snapshots/*.json` after reviewing changes.

use std::fmt::Write;
use std::path::Path;

use proptest::prelude::*;

use asmc::diag::{self, Code, Diagnostic, Severity};
use asmc::driver::{self, Analyzed, Checked, Planned};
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
/// (`north`, `south`), listed last, on a plate of an earlier step (so that none goes in
/// turned over: the tool presses them onto its studs only from above). In file order
/// each neighbour is pinched first, after which no pinch reaches `mid`; placing `mid`
/// first leaves a free pinch for every brick.
fn ring(cell_header: &str, cell: &str) -> String {
    format!(
        "{cell_header}
use std::lego::{{brick_2x2, brick_1x2, plate_6x6}}

assembly ring in {cell} at (450 mm, 0, 0) {{
    grid (1 stud, 1 stud, 1 plate)
    step \"plate\" {{
        plate: plate_6x6 at (0, 0) level 0
    }}
    step \"ring\" {{
        west: brick_2x2 at (-2, 0) level 1
        east: brick_2x2 at (2, 0) level 1
        north: brick_2x2 at (0, 1.5) level 1
        south: brick_2x2 at (0, -1.5) level 1
        mid: brick_1x2 at (0, 0) level 1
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
    assert!(
        e0801[0].message.contains("greedy sequencer found no order"),
        "greedy proves nothing: {}",
        e0801[0].message
    );

    let exact = compile("ring.asm", &text, Some(exact()));
    let order = exact.order();
    assert_eq!(exact.fallbacks(), 0, "{order:?}");
    // `mid` keeps a pinch only if it comes before both of its neighbours on one axis.
    let pos = |name: &str| order.iter().position(|(p, _, _)| p == name).expect(name);
    let before = |a: &str, b: &str| pos("mid") < pos(a) && pos("mid") < pos(b);
    assert!(before("west", "east") || before("north", "south"), "{order:?}");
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
    assert_eq!(greedy_order.last().expect("six actions"), &("mid".to_string(), "top".to_string(), true));
    assert_eq!(exact.fallbacks(), 0, "{:?}", exact.order());
}

#[test]
fn an_order_no_joint_calls_for_is_found_turned_over() {
    // `top` rests on `bottom`, and a constraint asks for `top` first. Nothing joins
    // sideways or from below, so the first views are upright only, and upright there is no
    // order; upside down there is: `top` on the fixture, then `bottom` pressed onto it.
    let text = "use std::cells::workbench
use std::lego::brick_2x4

assembly stack in workbench at (450 mm, 0, 0) {
    grid (1 stud, 1 stud, 1 plate)
    step \"both\" {
        bottom: brick_2x4 at (0, 0) level 0
        top: brick_2x4 at (0, 0) level 3
    }

    top before bottom
}
";
    let outcome = compile("stack.asm", text, Some(exact()));
    let names: Vec<String> = outcome.order().into_iter().map(|(name, _, _)| name).collect();
    assert_eq!(names, ["top", "bottom"]);
    let actions = &outcome.plan().sequence.assemblies[0].actions;
    assert!(actions.iter().all(|a| a.orientation == asmc::geometry::Orientation::ZDown), "built upside down");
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
        // Only `mid` is to blame; every part of the earlier step in its grasps' way is
        // labelled, once, with the grasps it blocks.
        let rendered = render(&outcome.checked, std::iter::empty());
        let mut labelled: Vec<&str> = Vec::new();
        for label in &d.secondary {
            let text = outcome.checked.program.sources.text(label.span);
            let blocker = ["west", "east", "north", "south"].into_iter().find(|n| text.starts_with(n));
            let blocker = blocker.unwrap_or_else(|| panic!("{text}: {rendered}"));
            assert!(
                label.message.starts_with(&format!("`{blocker}`: placed by an earlier step, blocks `pinch_")),
                "{rendered}"
            );
            labelled.push(blocker);
        }
        labelled.sort_unstable();
        assert_eq!(labelled, ["east", "north", "south", "west"], "{rendered}");
        let why = &d.primary.message;
        assert!(why.contains("every grasp hits a part of an earlier step"), "{why}");
        assert!(why.contains("`pinch_x` hits `west` and `east`"), "{why}");
        assert!(why.contains("`pinch_y` hits `north` and `south`"), "{why}");
        assert!(
            d.message.ends_with("`west`, `east`, `north`, `south` of earlier steps are in the way of every grasp"),
            "{}",
            d.message
        );
        // `relax_steps` builds the steps that shut `mid` out together with its own: `mid`
        // first, then the ring around it. Greedy, in file order, finds no such order.
        let help = d.help.as_deref().unwrap_or("");
        if sequencer == Sequencer::Greedy {
            assert!(help.contains("so move it to step 1 \"neighbours\" or an earlier step"), "{help}");
        } else {
            let relax = help.contains("`--relax-steps`") && help.contains("placing `mid` (step 2) before step 1");
            assert!(relax, "{help}");
        }
        let text = outcome.checked.program.sources.text(d.primary.span);
        assert!(text.starts_with("mid: brick_1x2"), "points at `mid`: {text}");
    }
    let relaxed = compile("late_mid.asm", &format!("{text}\nplan {{\n    relax_steps\n}}\n"), Some(exact()));
    let order: Vec<String> = relaxed.order().into_iter().map(|(part, _, _)| part).collect();
    let at = |name: &str| order.iter().position(|p| p == name);
    assert!(at("mid") < at("west") && at("mid") < at("east"), "{order:?}");
}

// ---------------------------------------------------------------------------------------
// 3. Optimality oracle

/// One step of `rows` x `cols` 2x2 bricks, packed (columns along x, rows along y), in
/// the std workbench (pinch_x, pinch_y, and `top` as the fallback).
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

/// The fewest fallbacks over all orders of a one-step assembly, by exhaustive search
/// over placed sets, from the compiler's graph alone: option `g` of `b` is free while no
/// brick its `grasp` edges point to is placed; a brick uses a fallback iff no
/// non-fallback option is free. `None` if no order places every brick.
fn oracle(checked: &Checked, analyzed: &Analyzed) -> Option<u32> {
    let model = &checked.model;
    let geo = &analyzed.geometry.assemblies[0];
    let graph = &analyzed.graph.assemblies[0];
    let n = geo.parts.len();
    assert!(n <= 24, "too many bricks for brute force");
    assert_eq!(model.assembly(geo.assembly).steps.len(), 1, "one step");
    // Per brick: one (fallback, mask of the bricks it hits) per usable option.
    let mut options: Vec<Vec<(bool, u32)>> =
        geo.parts.iter().map(|p| p.grasps.iter().map(|o| (model.grasp(o.grasp).fallback, 0u32)).collect()).collect();
    let mut grasp_edges = 0;
    for e in &graph.edges {
        assert!(
            matches!(e.kind, EdgeKind::Grasp),
            "a flat layer has only grasp edges (no support, blocks or before): {e:?}"
        );
        grasp_edges += 1;
        let g = e.grasp.expect("grasp edges name their grasp");
        let k = geo.parts[e.from].grasps.iter().position(|o| o.grasp == g).expect("an edge of a usable option");
        options[e.from][k].1 |= 1 << e.to;
    }
    if n > 1 {
        assert!(grasp_edges > 0, "a packed layer has grasp conflicts");
    }
    const UNKNOWN: u8 = u8::MAX;
    const IMPOSSIBLE: u8 = u8::MAX - 1;
    /// Fewest fallbacks to place every brick not in `mask`, memoised in `best`.
    fn go(mask: u32, full: u32, options: &[Vec<(bool, u32)>], best: &mut [u8]) -> u8 {
        if mask == full {
            return 0;
        }
        if best[mask as usize] != UNKNOWN {
            return best[mask as usize];
        }
        let mut result = IMPOSSIBLE;
        for (b, opts) in options.iter().enumerate() {
            if mask & (1 << b) != 0 {
                continue;
            }
            let (mut any_free, mut pinch_free) = (false, false);
            for &(fallback, hits) in opts {
                if hits & mask == 0 {
                    any_free = true;
                    pinch_free |= !fallback;
                }
            }
            if !any_free {
                continue;
            }
            let rest = go(mask | (1 << b), full, options, best);
            if rest != IMPOSSIBLE {
                result = result.min(rest + !pinch_free as u8);
            }
        }
        best[mask as usize] = result;
        result
    }
    let full = ((1u64 << n) - 1) as u32;
    let mut best = vec![UNKNOWN; 1usize << n];
    let r = go(0, full, &options, &mut best);
    (r != IMPOSSIBLE).then_some(r as u32)
}

/// The oracle's optimum for a packed layer, and the exact sequencer's result on it.
fn oracle_and_exact(rows: usize, cols: usize) -> (u32, Outcome) {
    let text = packed_layer(rows, cols);
    let outcome = compile("layer.asm", &text, Some(exact()));
    let oracle = oracle(&outcome.checked, &outcome.plan().analyzed).expect("a packed layer is buildable");
    (oracle, outcome)
}

fn assert_exact_is_optimal(rows: usize, cols: usize) -> u32 {
    let started = std::time::Instant::now();
    let (oracle, outcome) = oracle_and_exact(rows, cols);
    let planned = outcome.plan();
    let got = planned.sequence.fallbacks() as u32;
    eprintln!("{rows}x{cols}: oracle {oracle}, exact {got} ({:.2?})", started.elapsed());
    assert_eq!(got, oracle, "{rows}x{cols}: {:?}", outcome.order());
    assert!(planned.sequence.optimal, "{rows}x{cols} is proved optimal");
    assert!(!planned.sequence.budget_exhausted, "{rows}x{cols}");
    assert_eq!(planned.sequence.assemblies[0].actions.len(), rows * cols);
    oracle
}

#[test]
fn exact_matches_brute_force_on_packed_layers() {
    let mut table = Vec::new();
    for rows in 1..=4 {
        for cols in 1..=5 {
            if (rows, cols) == (4, 5) {
                continue; // its own test, below
            }
            table.push(((rows, cols), assert_exact_is_optimal(rows, cols)));
        }
    }
    eprintln!("optimum per rows x cols: {table:?}");
    // Sanity of the oracle itself: one row or one column always has a free pinch across
    // it; two bricks side by side cannot both keep the pinch along their joint, and the
    // last of a 2x2 block has a neighbour placed on both axes.
    let at = |r: usize, c: usize| table.iter().find(|(k, _)| *k == (r, c)).expect("measured").1;
    for k in 1..=5 {
        assert_eq!(at(1, k), 0);
    }
    for k in 1..=4 {
        assert_eq!(at(k, 1), 0);
    }
    assert_eq!(at(2, 2), 1);
    // Transposing the layer swaps the pinches: the same optimum.
    for r in 1..=4 {
        for c in 1..=4 {
            assert_eq!(at(r, c), at(c, r), "{r}x{c}");
        }
    }
}

#[test]
fn brute_force_optimum_of_a_4x5_layer_is_4() {
    // "A pinch needs both neighbours on its axis free": 4 presses for 4 x 5 bricks.
    let text = packed_layer(4, 5);
    let mut checked = checked("layer.asm", &text);
    let analyzed = driver::analyze(&FsWorld, &mut checked).expect("a root");
    assert!(errors(&checked).is_empty(), "{}", render(&checked, std::iter::empty()));
    assert_eq!(analyzed.geometry.assemblies[0].parts.len(), 20);
    // Each brick's pinch_x hits its neighbours along x, pinch_y those along y; `top`
    // hits nothing: 2 * (4 * 4) + 2 * (3 * 5) grasp edges.
    assert_eq!(analyzed.graph.assemblies[0].edges.len(), 2 * 4 * 4 + 2 * 3 * 5);
    assert_eq!(oracle(&checked, &analyzed), Some(4));
}

#[test]
fn exact_is_optimal_on_a_4x5_layer() {
    assert_eq!(assert_exact_is_optimal(4, 5), 4);
}

// ---------------------------------------------------------------------------------------
// 4. Random LEGO stacks

/// Bricks of std::lego: name, studs along x, studs along y (unrotated).
const BRICKS: [(&str, usize, usize); 7] = [
    ("brick_1x1", 1, 1),
    ("brick_1x2", 2, 1),
    ("brick_1x3", 3, 1),
    ("brick_1x4", 4, 1),
    ("brick_2x2", 2, 2),
    ("brick_2x3", 3, 2),
    ("brick_2x4", 4, 2),
];
/// The base plate is 8 x 8 studs; bricks go up to this many courses high.
const SIDE: usize = 8;
const COURSES: usize = 3;

/// A candidate brick: kind, turned a quarter turn, stud corner (taken modulo the room).
type Candidate = (usize, bool, usize, usize);

/// An `.asm` stack from candidates, step by step: a brick goes where the courses under
/// its whole footprint are already filled (a height map in studs), so bodies never
/// overlap and every brick rests fully on the plate or on bricks of its own or an
/// earlier step. Candidates that do not fit are skipped. Returns the text and the number
/// of bricks.
fn lego_stack(steps: &[Vec<Candidate>]) -> (String, usize) {
    let mut uses: Vec<&str> = vec!["plate_8x8"];
    uses.extend(BRICKS.iter().map(|b| b.0));
    let mut out = format!(
        "use std::lego::{{{}}}\nuse std::cells::workbench\n\nassembly stack in workbench at (450 mm, 0, 0) {{\n    grid (1 stud, 1 stud, 1 plate)\n    step \"base\" {{\n        base: plate_8x8 at (0, 0) level 0\n    }}\n",
        uses.join(", ")
    );
    let mut height = [[0usize; SIDE]; SIDE];
    let mut count = 0;
    for (s, step) in steps.iter().enumerate() {
        let mut body = String::new();
        for &(kind, turned, x, y) in step {
            let (name, nx, ny) = BRICKS[kind];
            let (fx, fy) = if turned { (ny, nx) } else { (nx, ny) };
            let (x0, y0) = (x % (SIDE - fx + 1), y % (SIDE - fy + 1));
            let course = height[x0][y0];
            let flat = (x0..x0 + fx).all(|i| (y0..y0 + fy).all(|j| height[i][j] == course));
            if !flat || course >= COURSES {
                continue;
            }
            for column in &mut height[x0..x0 + fx] {
                for h in &mut column[y0..y0 + fy] {
                    *h += 1;
                }
            }
            let cx = x0 as f64 + fx as f64 / 2.0 - SIDE as f64 / 2.0;
            let cy = y0 as f64 + fy as f64 / 2.0 - SIDE as f64 / 2.0;
            let rot = if turned { " rot 90 deg" } else { "" };
            let _ = writeln!(body, "        k{count}: {name} at ({cx}, {cy}) level {}{rot}", 1 + 3 * course);
            count += 1;
        }
        if !body.is_empty() {
            let _ = write!(out, "    step \"s{}\" {{\n{body}    }}\n", s + 1);
        }
    }
    out.push_str("}\n");
    (out, count)
}

fn candidates() -> impl Strategy<Value = Vec<Vec<Candidate>>> {
    let brick = (0..BRICKS.len(), any::<bool>(), 0..SIDE, 0..SIDE);
    prop::collection::vec(prop::collection::vec(brick, 1..=6), 1..=4)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn random_stacks_plan_verify_and_are_deterministic(steps in candidates()) {
        let (text, bricks) = lego_stack(&steps);
        let exact1 = compile("stack.asm", &text, Some(exact()));
        // `plan` verifies: a plan comes back only if the verifier accepts it.
        prop_assert!(exact1.planned.is_some(), "no plan for\n{text}\n{}", render(&exact1.checked, std::iter::empty()));
        prop_assert!(errors(&exact1.checked).is_empty(), "{}", render(&exact1.checked, std::iter::empty()));
        let sequence = &exact1.plan().sequence;
        prop_assert_eq!(sequence.assemblies[0].actions.len(), bricks + 1);
        prop_assert!(sequence.optimal, "small steps are solved exactly:\n{}", text);
        // The plate is too wide for the gripper: pressed, always.
        prop_assert_eq!(&exact1.order()[0], &("base".to_string(), "top".to_string(), true));

        let greedy = compile("stack.asm", &text, Some(Sequencer::Greedy));
        if greedy.planned.is_some() {
            prop_assert!(
                exact1.fallbacks() <= greedy.fallbacks(),
                "exact {} > greedy {} on\n{}", exact1.fallbacks(), greedy.fallbacks(), text
            );
        }

        let exact2 = compile("stack.asm", &text, Some(exact()));
        prop_assert!(exact1.plan_json("stack.asm") == exact2.plan_json("stack.asm"), "plan JSON differs between runs:\n{}", text);
    }
}

/// The plan JSON of `text` compiled with motion, or the codes of its errors.
fn compile_with_motion(text: &str) -> Result<String, Vec<String>> {
    let mut checked = driver::check_text(&FsWorld, Path::new("stack.asm"), text.to_string());
    if driver::select_root(&mut checked, None).is_some() || checked.has_errors() {
        return Err(errors(&checked).iter().map(|d| d.code.as_str().to_string()).collect());
    }
    let failed = |checked: &Checked| errors(checked).iter().map(|d| d.code.as_str().to_string()).collect();
    let Some(arm) = driver::load_arm(&FsWorld, &mut checked) else { return Err(failed(&checked)) };
    let Some(planned) = driver::plan_for_arm(&FsWorld, &mut checked, &arm) else {
        return Err(failed(&checked));
    };
    let Some(motions) = driver::plan_motion(&mut checked, &planned, &arm, &asmc::cancel::Cancel::new(), &|| {}) else {
        return Err(failed(&checked));
    };
    let (geometry, sequence) = (&planned.analyzed.geometry, &planned.sequence);
    let mut doc =
        asmc::emit::plan_doc::plan_doc(&checked.model, geometry, sequence, &checked.program.sources, "stack.asm");
    asmc::emit::plan_doc::add_motions(&mut doc, &motions);
    Ok(serde_json::to_string(&doc).expect("JSON"))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 16, failure_persistence: None, ..ProptestConfig::default() })]

    /// Random stacks on the workbench get motion for every action that the verifier accepts
    /// (a planner the verifier disagrees with would give E0802), the same on every run.
    #[test]
    fn random_stacks_get_verified_motion_deterministically(steps in candidates()) {
        let (text, _) = lego_stack(&steps);
        let first = compile_with_motion(&text);
        if let Err(codes) = &first {
            prop_assert!(!codes.iter().any(|c| c == "E0802"), "the verifier rejected a planned motion:\n{}", text);
            // Within the workbench every stack is in reach: nothing else may fail either.
            prop_assert!(codes.is_empty(), "{:?} for\n{}", codes, text);
        }
        let second = compile_with_motion(&text);
        prop_assert!(first == second, "the plan differs between runs:\n{}", text);
    }
}

#[test]
fn lego_stack_generator_stacks_bricks() {
    // The generator itself: a 2x4 on the plate, a 2x2 on it, one that would overhang
    // (skipped), and a 1x1 on the plate in the next step.
    let (text, bricks) =
        lego_stack(&[vec![(6, false, 0, 0), (4, false, 0, 0), (4, false, 3, 0)], vec![(0, false, 7, 7)]]);
    assert_eq!(bricks, 3, "{text}");
    assert!(text.contains("k0: brick_2x4 at (-2, -3) level 1\n"), "{text}");
    assert!(text.contains("k1: brick_2x2 at (-3, -3) level 4\n"), "{text}");
    assert!(text.contains("k2: brick_1x1 at (3.5, 3.5) level 1\n"), "{text}");
    let outcome = compile("stack.asm", &text, Some(exact()));
    assert_eq!(outcome.order().len(), 4);
}

// ---------------------------------------------------------------------------------------
// 5. Snapshots of the graph and plan documents

/// Compares `actual` with `tests/snapshots/NAME`, or writes it when `ASMC_BLESS` is set.
fn snapshot(name: &str, actual: &str) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/snapshots").join(name);
    if std::env::var_os("ASMC_BLESS").is_some() {
        std::fs::create_dir_all(path.parent().expect("a directory")).expect("create tests/snapshots");
        std::fs::write(&path, actual).expect("write snapshot");
        return;
    }
    let Ok(expected) = std::fs::read_to_string(&path) else {
        panic!("{} is missing (ASMC_BLESS=1 to write it)", path.display());
    };
    if expected != actual {
        let first = expected.lines().zip(actual.lines()).position(|(a, b)| a != b).unwrap_or(0);
        panic!(
            "{} differs (ASMC_BLESS=1 to update) from line {}:\n--- expected\n{}\n+++ actual\n{}",
            path.display(),
            first + 1,
            expected.lines().skip(first).take(12).collect::<Vec<_>>().join("\n"),
            actual.lines().skip(first).take(12).collect::<Vec<_>>().join("\n"),
        );
    }
}

fn graph_json(path: &str, text: &str) -> String {
    let mut checked = checked(path, text);
    let analyzed = driver::analyze(&FsWorld, &mut checked).expect("a root");
    assert!(errors(&checked).is_empty(), "{}", render(&checked, std::iter::empty()));
    let doc = asmc::emit::graph_doc::graph_doc(
        &checked.model,
        &analyzed.geometry,
        &analyzed.graph,
        &checked.program.sources,
        path,
    );
    to_json(&doc)
}

fn snapshot_example(name: &str) {
    let (path, text) = read_example(name);
    let graph = graph_json(&path, &text);
    let plan = compile(&path, &text, None).plan_json(&path);
    for doc in [&graph, &plan] {
        assert!(!doc.contains(env!("CARGO_MANIFEST_DIR")), "absolute paths in the document");
        assert!(doc.contains(&format!("\"source\": \"{path}\"")), "the source is `{path}`");
    }
    snapshot(&format!("{name}.graph.json"), &graph);
    snapshot(&format!("{name}.plan.json"), &plan);
}

#[test]
fn snapshot_tower() {
    snapshot_example("tower");
}

#[test]
fn snapshot_pyramid() {
    snapshot_example("pyramid");
}

// ---------------------------------------------------------------------------------------
// 6. Determinism, and the examples

#[test]
fn wall_plan_is_byte_identical_across_runs() {
    let (path, text) = read_example("wall");
    let first = compile(&path, &text, None).plan_json(&path);
    let second = compile(&path, &text, None).plan_json(&path);
    assert!(first == second, "two compilations of {path} differ");
    assert!(first.contains("\"sequencer\": \"exact\""));
    assert_eq!(graph_json(&path, &text), graph_json(&path, &text));
}

#[test]
fn examples_plan_with_exact_no_worse_than_greedy() {
    for name in ["pegs", "pyramid", "tower", "wall"] {
        let (path, text) = read_example(name);
        let greedy = compile(&path, &text, Some(Sequencer::Greedy));
        let exact = compile(&path, &text, Some(exact()));
        let (g, e) = (greedy.fallbacks(), exact.fallbacks());
        eprintln!("{name}: greedy {g} fallbacks, exact {e}");
        assert!(e <= g, "{name}: exact {e} > greedy {g}");
        assert!(exact.plan().sequence.optimal, "{name}");
    }
}

// ---------------------------------------------------------------------------------------
// The verifier and the diagnostics on plans edited by hand, and greedy's failure

/// `outcome`'s plan, as the plan file `asmc verify` reads, with `part` held by `grasp`.
fn plan_input_with(outcome: &Outcome, part: &str, grasp: &str) -> asmc::verify::PlanInput {
    let planned = outcome.plan();
    let model = &outcome.checked.model;
    let mut doc = asmc::emit::plan_doc::plan_doc(
        model,
        &planned.analyzed.geometry,
        &planned.sequence,
        &outcome.checked.program.sources,
        "plan.asm",
    );
    let action = doc.actions.iter_mut().find(|a| a.part == part).expect("an action placing the part");
    assert_ne!(action.grasp, grasp, "a different grasp");
    action.grasp = grasp.to_string();
    asmc::emit::plan_doc::plan_input(model, &doc).expect("names resolve")
}

#[test]
fn verifier_rejects_a_grasp_whose_tool_hits_a_fixture() {
    let (path, text) = read_example("wall");
    let outcome = compile(&path, &text, Some(exact()));
    // The geometry drops `pinch_y` for every wall part ("the tool hits fence").
    let geo = &outcome.plan().analyzed.geometry.assemblies[0];
    assert!(geo.parts.iter().all(|p| !p.dropped.is_empty()));
    let input = plan_input_with(&outcome, "a1", "std::grasps::pinch_y");
    let found = asmc::verify::verify(&outcome.checked.model, &outcome.plan().analyzed.geometry, &input);
    assert!(
        found.iter().any(|d| d.code == Code::PlanInvalid && d.message.contains("`a1`")),
        "pinching `a1` along y puts a finger into the fence, yet the plan verifies"
    );
}

#[test]
fn verifier_rejects_a_grasp_the_cell_does_not_offer() {
    let text = ring(PINCH_ONLY, "pinch_only");
    let outcome = compile("ring.asm", &text, Some(exact()));
    // `std::grasps::top` is in the model (its module is loaded) but not in `pinch_only`.
    let input = plan_input_with(&outcome, "west", "std::grasps::top");
    let found = asmc::verify::verify(&outcome.checked.model, &outcome.plan().analyzed.geometry, &input);
    assert!(
        found.iter().any(|d| d.code == Code::PlanInvalid && d.message.contains("`west`")),
        "`west` is pressed with `top`, which `pinch_only` does not have, yet the plan verifies"
    );
}

#[test]
fn greedy_failure_is_not_reported_as_proved_infeasible() {
    let text = ring(PINCH_ONLY, "pinch_only");
    assert!(compile("ring.asm", &text, Some(exact())).planned.is_some(), "an order exists");
    let greedy = compile("ring.asm", &text, Some(Sequencer::Greedy));
    let d = greedy.checked.diagnostics.iter().find(|d| d.code == Code::NoValidOrder).expect("E0801");
    let said = format!("{} / {}", d.message, d.help.as_deref().unwrap_or(""));
    // The diagnostic must say that it is the greedy sequencer that found no order (or
    // point to the exact one), not that no order exists.
    assert!(said.contains("greedy") || said.contains("exact"), "{said}");
}

// ---------------------------------------------------------------------------------------
// Tool travel

/// One step of 1x1 bricks far apart on a line, declared in the order `studs` gives.
fn bricks_on_a_line(studs: &[i64], objective: &str) -> String {
    let mut out = format!(
        "use std::lego::brick_1x1\nuse std::cells::workbench\n\nplan {{\n    objective {objective}\n}}\n\nassembly line in workbench at (300 mm, 0, 0) {{\n    grid (1 stud, 1 stud, 1 plate)\n    step \"line\" {{\n"
    );
    for (k, x) in studs.iter().enumerate() {
        let _ = writeln!(out, "        b{k}: brick_1x1 at ({x}, 0) level 0");
    }
    out.push_str("    }\n}\n");
    out
}

#[test]
fn travel_is_shortened_without_changing_grasps() {
    // Declared zig-zag: visiting them in file order travels about 5x the span.
    let studs = [0, 40, 4, 44, 8, 48, 12, 52, 16, 56, 20, 60];
    let span = 0.008 * 60.0;
    let shortened = compile("line.asm", &bricks_on_a_line(&studs, "fallbacks, cost, travel"), Some(exact()));
    let kept = compile("line.asm", &bricks_on_a_line(&studs, "fallbacks, cost"), Some(exact()));
    let (short, long) = (shortened.plan().sequence.travel, kept.plan().sequence.travel);
    assert!(long > 4.0 * span, "file order travels {long} m");
    assert!(short <= span + 1e-6, "shortened travel {short} m, the span is {span} m");
    assert_eq!(shortened.fallbacks(), kept.fallbacks());
    assert!(shortened.plan().sequence.optimal);
}

#[test]
fn travel_ranked_above_grasps_is_rejected() {
    let text = bricks_on_a_line(&[0, 4], "travel, fallbacks");
    let checked = driver::check_text(&FsWorld, Path::new("line.asm"), text);
    let codes: Vec<&str> = errors(&checked).iter().map(|d| d.code.as_str()).collect();
    assert_eq!(codes, ["E0405"], "{}", render(&checked, std::iter::empty()));
}

#[test]
fn large_component_at_its_lower_bound_is_proved_optimal() {
    // 70 touching 1x1 bricks in a row: one component (each pinch along x hits the
    // neighbours), too large for the exact search; every brick can be pinched along y,
    // so the heuristic's plan meets the bound and is optimal.
    let studs: Vec<i64> = (0..70).collect();
    let outcome = compile("row.asm", &bricks_on_a_line(&studs, "fallbacks, cost, travel"), Some(exact()));
    assert_eq!(outcome.fallbacks(), 0);
    assert!(outcome.plan().sequence.optimal);
    assert!(outcome.plan().sequence.nodes == 0, "the exact search did not run");
}

/// `layers` layers of four 1x1 bricks in one step on an 8x8 plate: a component too large
/// for the exact programme once it passes 64 parts.
fn tall_step(layers: usize) -> String {
    let mut text = String::from(
        "use std::lego::{plate_8x8, brick_1x1}\nuse std::cells::workbench\n\n\
         assembly column in workbench at (420 mm, 0, 0) {\n    grid (1 stud, 1 stud, 1 plate)\n\
         step \"base\" { base: plate_8x8 at (0, 0) level 0 }\n    step \"all\" {\n",
    );
    for l in 0..layers {
        for (i, x) in [-0.5, 0.5].iter().enumerate() {
            for (j, y) in [-0.5, 0.5].iter().enumerate() {
                let _ = writeln!(text, "        b{l}_{i}_{j}: brick_1x1 at ({x}, {y}) level {}", 1 + 3 * l);
            }
        }
    }
    text.push_str("    }\n}\n");
    text
}

/// A step too large for the exact search is never called impossible when greedy builds
/// it (issue: 17 layers, 68 parts, used to get E0801), and its plan is no worse.
#[test]
fn large_steps_plan_at_least_as_well_as_greedy() {
    for layers in [16, 17, 32] {
        let text = tall_step(layers);
        let path = format!("tall_{layers}.asm");
        let exact = compile(&path, &text, Some(exact()));
        let greedy = compile(&path, &text, Some(Sequencer::Greedy));
        assert_eq!(exact.plan().sequence.assemblies[0].actions.len(), 4 * layers + 1, "{layers} layers");
        assert!(
            exact.fallbacks() <= greedy.fallbacks(),
            "{layers} layers: exact {} > greedy {}",
            exact.fallbacks(),
            greedy.fallbacks()
        );
    }
}

/// A search that stops on its budget gives the same plan, its node count included, on
/// every run: budgets count nodes, never time.
#[test]
fn a_search_out_of_budget_is_byte_identical_across_runs() {
    let text = packed_layer(5, 5);
    let budget = Sequencer::Exact { time_budget: 10.0, node_budget: 20_000 };
    let first = compile("layer.asm", &text, Some(budget.clone()));
    assert!(first.plan().sequence.budget_exhausted, "the 5x5 layer needs more than 20,000 nodes");
    let json = first.plan_json("layer.asm");
    for _ in 0..3 {
        assert!(compile("layer.asm", &text, Some(budget.clone())).plan_json("layer.asm") == json);
    }
    assert!(json.contains("\"nodes\": 20001"), "the budget, counted exactly");
}

/// `budget: T` or `nodes: N` given alone bounds the search by itself: the other, left at
/// its default, does not cut it short (`budget: 120 s` used to stop at the default
/// million nodes, no longer than no budget at all). Given together, the smaller wins.
#[test]
fn a_search_budget_given_alone_is_the_whole_bound() {
    let sequencer = |args: &str| {
        let text = format!("plan {{\n    sequencer exact({args})\n}}\n");
        let checked = driver::check_text(&FsWorld, Path::new("budget.asm"), text);
        assert!(!checked.has_errors(), "{args}: {:?}", checked.diagnostics);
        checked.model.plan.sequencer.clone()
    };
    assert_eq!(sequencer("budget: 120 s"), Sequencer::Exact { time_budget: 120.0, node_budget: 120_000_000 });
    assert_eq!(sequencer("nodes: 50_000_000"), Sequencer::Exact { time_budget: 50.0, node_budget: 50_000_000 });
    assert_eq!(
        sequencer("budget: 2 s, nodes: 5_000_000"),
        Sequencer::Exact { time_budget: 2.0, node_budget: 5_000_000 }
    );
}
