//! What holds a part: connectors (a stud in a socket, ...) join parts, a joined part holds
//! its partner where the tool can make the joint (moving down), and joints the tool cannot
//! make (up, sideways) are named, never planned through. The verifier checks joints on its
//! own.

use std::path::Path;

use asmc::diag::Code;
use asmc::driver::{self, CompileOptions, Until};
use asmc::graph::EdgeKind;
use asmc::source::FsWorld;

fn compile(text: &str, until: Until) -> driver::Compiled {
    let options = CompileOptions { until, ..CompileOptions::default() };
    driver::compile(&FsWorld, Path::new("joints.asm"), text.to_string(), &options, &|_| {})
}

const HEADER: &str =
    "use std::lego::{plate_1x4, plate_1x2, plate_4x4, brick_1x1, brick_2x2}\nuse std::cells::workbench\n";

fn error_codes(compiled: &driver::Compiled) -> Vec<&'static str> {
    compiled
        .checked
        .diagnostics
        .iter()
        .filter(|d| d.severity() == asmc::diag::Severity::Error)
        .map(|d| d.code.as_str())
        .collect()
}

#[test]
fn a_brick_on_studs_is_joined_both_ways_and_plans() {
    let text = format!(
        "{HEADER}assembly s in workbench at (450 mm, 0, 0) {{\n    grid (1 stud, 1 stud, 1 plate)\n    step {{\n        a: brick_2x2 at (0, 0) level 0\n        b: brick_2x2 at (0, 0) level 3\n        c: brick_2x2 at (1, 0) level 6\n    }}\n}}\n"
    );
    let compiled = compile(&text, Until::Plan);
    let planned = compiled.plan().expect("plans");
    let order: Vec<usize> = planned.sequence.assemblies[0].actions.iter().map(|a| a.instance).collect();
    assert_eq!(order, [0, 1, 2]);
    let geometry = &planned.analyzed.geometry.assemblies[0];
    assert_eq!(geometry.parts[1].joins.iter().filter(|j| j.other == 0).count(), 4, "four studs of a in b");
    assert_eq!(geometry.parts[2].joins.iter().filter(|j| j.other == 1).count(), 2, "c overhangs b by one stud");
    assert!(geometry.parts[2].joins.iter().all(|j| j.goes_down()));
    let edges = &planned.analyzed.graph.assemblies[0].edges;
    let connection =
        |from: usize, to: usize| edges.iter().any(|e| e.kind == EdgeKind::Connection && e.from == from && e.to == to);
    assert!(connection(0, 1) && connection(1, 0) && connection(1, 2));
    assert!(!connection(0, 2), "a and c do not touch");
}

/// The workbench without its turnover station.
const NO_STATION: &str = "use std::robots::kr5_sixx\nuse std::grasps::{pinch_x, pinch_y, top}\ncell bench {\n    robot kr5_sixx at (0, 0, 0)\n    grasps pinch_x, pinch_y, top\n    table box(1 m, 1 m, 20 mm) at (300 mm, 0, -10 mm)\n    feeder at (250 mm, -350 mm, 0)\n}\n";

fn bridge(cell: &str) -> String {
    format!(
        "{HEADER}{NO_STATION}assembly bridge in {cell} at (450 mm, 0, 0) {{\n    grid (1 stud, 1 stud, 1 plate)\n    step {{\n        west: brick_1x1 at (-1.5, 0) level 0\n        east: brick_1x1 at (1.5, 0) level 0\n    }}\n    step {{\n        deck: plate_1x4 at (0, 0) level 3\n        under: plate_1x2 at (0, 0) level 2\n    }}\n}}\n"
    )
}

#[test]
fn a_plate_hanging_under_a_deck_is_named_with_the_way_it_joins() {
    let compiled = compile(&bridge("bench"), Until::Plan);
    assert!(compiled.plan().is_none());
    assert_eq!(error_codes(&compiled), ["E0801"], "no E0702: the deck holds it");
    let d = &compiled.checked.diagnostics[0];
    assert!(d.message.ends_with("no order places `under`"), "{}", d.message);
    assert!(d.primary.message.contains("it only joins `deck` (up)"), "{}", d.primary.message);
    let help = d.help.as_deref().unwrap_or_default();
    assert!(help.contains("no turnover station") && help.contains("over once: upside down before `under`"), "{help}");
    assert!(!help.contains("relax_steps"), "{help}");
}

#[test]
fn a_plate_hanging_under_a_deck_is_built_with_one_turnover_at_a_station() {
    let compiled = compile(&bridge("workbench"), Until::Plan);
    let planned = compiled.plan().unwrap_or_else(|| panic!("{:?}", compiled.checked.diagnostics));
    let model = &compiled.checked.model;
    let assembly = model.assembly(planned.sequence.assemblies[0].assembly);
    let placed: Vec<(&str, String)> = planned.sequence.assemblies[0]
        .actions
        .iter()
        .map(|a| (assembly.instances[a.instance].name.as_str(), a.orientation.name()))
        .collect();
    assert_eq!(placed[..3].iter().map(|p| p.1.as_str()).collect::<Vec<_>>(), ["+z up"; 3], "{placed:?}");
    assert_eq!(placed[2].0, "deck", "{placed:?}");
    assert_eq!(placed[3], ("under", "-z up".to_string()), "the deck goes on upright, then the bridge is turned");
    assert_eq!(planned.sequence.turnovers, 1);
    // Upside down, the tool comes from what was below: between the pillars, so it holds
    // `under` across its narrow side.
    let under = &planned.sequence.assemblies[0].actions[3];
    assert!(model.grasp(under.grasp).name.ends_with("pinch_y"), "{}", model.grasp(under.grasp).name);
}

#[test]
fn a_side_joint_is_never_planned_from_above() {
    // A block with a stud on its +x face, and a plate standing on its edge whose socket
    // takes that stud: both stand on the base plate, so each is supported, but the joint
    // goes sideways, and the tool can make it in neither order, unless a station turns the
    // assembly on its side.
    let text = format!(
        "{HEADER}part side_stud_block {{\n    shape box(7.8 mm, 7.8 mm, 9.6 mm) at (0, 0, 4.8 mm)\n    connector stud at (4 mm, 0, 4.8 mm) rot (0, 90 deg, 0)\n    connector socket rot (180 deg, 0, 0)\n}}\n\
         part side_socket_panel {{\n    shape box(3.2 mm, 7.8 mm, 9.6 mm) at (0, 0, 4.8 mm)\n    connector socket at (-1.6 mm, 0, 4.8 mm) rot (0, -90 deg, 0)\n}}\n\
         {NO_STATION}assembly side in bench at (450 mm, 0, 0) {{\n    grid (1 stud, 1 stud, 1 plate)\n    step {{ base: plate_4x4 at (0, 0) level 0 }}\n    step {{\n        block: side_stud_block at (-0.5, 0.5) level 1\n        panel: side_socket_panel at (1.6 mm, 4 mm, 3.2 mm)\n    }}\n}}\n"
    );
    let graph = compile(&text, Until::Graph);
    assert!(!graph.checked.has_errors(), "{:?}", graph.checked.diagnostics);
    let geometry = &graph.analyzed().expect("geometry").geometry.assemblies[0];
    let panel_joins: Vec<_> = geometry.parts[2].joins.iter().filter(|j| j.other == 1).collect();
    assert_eq!(panel_joins.len(), 1, "{:?}", geometry.parts[2].joins);
    assert_eq!(panel_joins[0].direction_words(), "sideways, along -x");
    let compiled = compile(&text, Until::Plan);
    assert!(compiled.plan().is_none(), "a sideways joint made from above would be a wrong plan");
    assert_eq!(error_codes(&compiled), ["E0801"]);
    let d = &compiled.checked.diagnostics[0];
    let labels: Vec<&str> =
        std::iter::once(d.primary.message.as_str()).chain(d.secondary.iter().map(|l| l.message.as_str())).collect();
    assert!(labels.iter().any(|l| l.contains("it joins `block` (sideways, along -x)")), "{labels:?}");
    assert!(labels.iter().any(|l| l.contains("it joins `panel` (sideways, along +x)")), "{labels:?}");
    let help = d.help.as_deref().unwrap_or_default();
    assert!(help.contains("over once: on its side (+x up) before `panel`"), "{help}");

    let turned = compile(&text.replace("in bench at", "in workbench at"), Until::Plan);
    let planned = turned.plan().unwrap_or_else(|| panic!("{:?}", turned.checked.diagnostics));
    let ways: Vec<String> = planned.sequence.assemblies[0].actions.iter().map(|a| a.orientation.name()).collect();
    assert_eq!(ways, ["+z up", "+z up", "+x up"], "the block on the base upright, the panel from above on its side");
}

#[test]
fn the_verifier_rejects_a_joint_made_upwards() {
    let text = format!(
        "{HEADER}assembly s in workbench at (450 mm, 0, 0) {{\n    grid (1 stud, 1 stud, 1 plate)\n    step {{\n        a: brick_2x2 at (0, 0) level 0\n        b: brick_2x2 at (0, 0) level 3\n    }}\n}}\n"
    );
    let compiled = compile(&text, Until::Plan);
    let planned = compiled.plan().expect("plans");
    let model = &compiled.checked.model;
    let grasp = planned.sequence.assemblies[0].actions[0].grasp;
    let id = planned.sequence.assemblies[0].assembly;
    let reversed = asmc::verify::PlanInput {
        assemblies: vec![(id, vec![placing(1, grasp), placing(0, grasp)])],
        relax_steps: false,
        crossings: Vec::new(),
    };
    let problems = asmc::verify::verify(model, &planned.analyzed.geometry, &reversed);
    assert!(problems.iter().all(|d| d.code == Code::PlanInvalid));
    let messages: Vec<&str> = problems.iter().map(|d| d.message.as_str()).collect();
    assert!(messages.iter().any(|m| m.contains("`a` joins `b`, already placed, by moving up")), "{messages:?}");
    assert!(messages.iter().any(|m| m.contains("`b` is placed with nothing under it")), "{messages:?}");
}

fn placing(instance: usize, grasp: asmc::model::GraspId) -> asmc::verify::PlannedAction {
    asmc::verify::PlannedAction {
        instance,
        grasp,
        orientation: asmc::geometry::Orientation::ZUp,
        picked: None,
        held_by: None,
    }
}

#[test]
fn the_verifier_rejects_a_turnover_in_a_cell_without_a_station() {
    let turned = compile(&bridge("workbench"), Until::Plan);
    let planned = turned.plan().expect("plans with a turnover");
    let id = planned.sequence.assemblies[0].assembly;
    let input = asmc::verify::PlanInput {
        assemblies: vec![(id, planned.sequence.assemblies[0].actions.iter().map(Into::into).collect())],
        relax_steps: false,
        crossings: Vec::new(),
    };
    assert!(asmc::verify::verify(&turned.checked.model, &planned.analyzed.geometry, &input).is_empty());
    // The same actions in the cell without a station.
    let bench = compile(&bridge("bench"), Until::Graph);
    let analyzed = bench.analyzed().expect("geometry");
    let problems = asmc::verify::verify(&bench.checked.model, &analyzed.geometry, &input);
    let messages: Vec<&str> = problems.iter().map(|d| d.message.as_str()).collect();
    assert_eq!(
        messages,
        ["`bridge` is turned over before `under` is placed, and the cell has no turnover station"],
        "{messages:?}"
    );
}

/// What the independent verifier says of `planned`, a plan of `model`.
fn verified(model: &asmc::model::Model, planned: &driver::Planned) -> Vec<asmc::diag::Diagnostic> {
    let input = asmc::verify::PlanInput::of_sequence(model, &planned.sequence, false);
    asmc::verify::verify(model, &planned.analyzed.geometry, &input)
}

/// A random build of stud-joined stacks: per column (3 studs apart, so columns never
/// meet), its parts from the bottom up, each a kind and a step. A part in an earlier step
/// than the one under it must be built upside down, or the assembly turned over.
fn stacks_text(columns: &[Vec<(usize, usize)>], cell: &str, grouped: bool) -> String {
    const KINDS: [(&str, i32); 3] = [("brick_2x2", 3), ("plate_4x4", 1), ("brick_1x1", 3)];
    let steps = columns.iter().flatten().map(|&(_, s)| s).max().unwrap_or(0) + 1;
    let mut members = vec![String::new(); steps];
    for (c, column) in columns.iter().enumerate() {
        let mut level = 0;
        for (k, &(kind, step)) in column.iter().enumerate() {
            let (name, height) = KINDS[kind % KINDS.len()];
            members[step].push_str(&format!("        p{c}_{k}: {name} at ({}, 0) level {level}\n", c * 6));
            level += height;
        }
    }
    let body: String = members.iter().filter(|m| !m.is_empty()).map(|m| format!("    step {{\n{m}    }}\n")).collect();
    let hanging = if grouped { "    hanging group\n" } else { "" };
    format!(
        "use std::lego::{{brick_2x2, plate_4x4, brick_1x1}}\nuse std::cells::workbench\n{NO_STATION}assembly stacks in {cell} at (420 mm, -60 mm, 0) {{\n    grid (1 stud, 1 stud, 1 plate)\n{hanging}{body}}}\n"
    )
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig { cases: 24, ..Default::default() })]

    /// Every plan asmc writes for random stacks, some of which must be built upside down
    /// or turned over, or (`hanging group`) have hanging parts joined first, is one the
    /// independent verifier accepts; where there is none, the compile says why with an
    /// error, and never a plan the verifier rejects.
    #[test]
    fn random_stud_stacks_get_a_verified_plan_or_a_diagnostic(
        columns in proptest::collection::vec(proptest::collection::vec((0usize..3, 0usize..3), 1..4), 1..4),
        station in proptest::bool::ANY,
        grouped in proptest::bool::ANY,
    ) {
        let text = stacks_text(&columns, if station { "workbench" } else { "bench" }, grouped);
        let compiled = compile(&text, Until::Plan);
        match compiled.plan() {
            Some(planned) => {
                let problems = verified(&compiled.checked.model, planned);
                proptest::prop_assert!(problems.is_empty(), "{text}\n{problems:?}");
                proptest::prop_assert!(station || planned.sequence.turnovers == 0, "turned over without a station:\n{text}");
                // Every part once, and each subassembly formed of hanging parts once more.
                let parts: usize = columns.iter().map(Vec::len).sum();
                let formed = compiled.checked.model.formed.len();
                proptest::prop_assert!(grouped || formed == 0, "formed without `hanging group`:\n{text}");
                let placed: usize = planned.sequence.assemblies.iter().map(|a| a.actions.len()).sum();
                proptest::prop_assert_eq!(placed, parts + formed, "{}", text);
            }
            None => {
                let codes = error_codes(&compiled);
                proptest::prop_assert!(!codes.is_empty(), "no plan and no error:\n{text}");
                proptest::prop_assert!(codes.iter().all(|c| ["E0801", "E0805", "E0702", "E0701"].contains(c)), "{codes:?}\n{text}");
            }
        }
    }
}

/// A bridge of random length: two 1x1 pillars, a 1xL deck on them (in the first or second
/// step), plates hanging under the deck between the pillars, each of length 1 or 2 at a
/// free place (in the deck's step or a later one), and maybe a tile on top. Returns the
/// text and whether every hanging plate is in the deck's step.
fn hanging_bridge(
    length: usize,
    deck_step: usize,
    hanging: &[(usize, usize, usize)],
    cell: &str,
    grouped: bool,
) -> (String, bool) {
    let length = [4, 6, 8][length % 3];
    let half = length as f64 / 2.0;
    let mut steps = vec![String::new(); deck_step + 3];
    steps[0].push_str(&format!(
        "        west: brick_1x1 at ({}, 0) level 0\n        east: brick_1x1 at ({}, 0) level 0\n",
        -half + 0.5,
        half - 0.5
    ));
    steps[deck_step].push_str(&format!("        deck: plate_1x{length} at (0, 0) level 3\n"));
    // The studs between the pillars, taken from the left.
    let mut free = vec![true; length - 2];
    let mut same_step = true;
    for (k, &(size, at, later)) in hanging.iter().enumerate() {
        let size = 1 + size % 2;
        let start = at % (length - 2);
        if start + size > free.len() || !free[start..start + size].iter().all(|&f| f) {
            continue;
        }
        free[start..start + size].iter_mut().for_each(|f| *f = false);
        let step = deck_step + later % 2;
        same_step &= step == deck_step;
        let x = -half + 1.0 + start as f64 + size as f64 / 2.0;
        steps[step].push_str(&format!("        h{k}: plate_1x{size} at ({x}, 0) level 2\n"));
    }
    if hanging.len() % 2 == 1 {
        steps[deck_step + 2].push_str("        top: plate_1x2 at (0, 0) level 4\n");
    }
    let body: String = steps.iter().filter(|m| !m.is_empty()).map(|m| format!("    step {{\n{m}    }}\n")).collect();
    let hanging_rule = if grouped { "    hanging group\n" } else { "" };
    let text = format!(
        "use std::lego::{{plate_1x1, plate_1x2, plate_1x4, plate_1x6, plate_1x8, brick_1x1}}\nuse std::cells::workbench\n{NO_STATION}assembly bridge in {cell} at (450 mm, 0, 0) {{\n    grid (1 stud, 1 stud, 1 plate)\n{hanging_rule}{body}}}\n"
    );
    (text, same_step && free.iter().any(|f| !f))
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig { cases: 64, ..Default::default() })]

    /// Plates hanging under a deck of their own step are built under `hanging group`, with
    /// a station or without, by joining them to the deck first; every plan verifies,
    /// places each part once and each formed subassembly once, and without `hanging group`
    /// nothing is formed.
    #[test]
    fn plates_hanging_under_a_deck_are_joined_to_it_first_under_hanging_group(
        length in 0usize..3,
        deck_step in 0usize..2,
        hanging in proptest::collection::vec((0usize..2, 0usize..6, 0usize..4), 1..4),
        station in proptest::bool::ANY,
        grouped in proptest::bool::ANY,
    ) {
        let cell = if station { "workbench" } else { "bench" };
        let (text, all_in_the_decks_step) = hanging_bridge(length, deck_step, &hanging, cell, grouped);
        let compiled = compile(&text, Until::Plan);
        match compiled.plan() {
            Some(planned) => {
                let problems = verified(&compiled.checked.model, planned);
                proptest::prop_assert!(problems.is_empty(), "{text}\n{problems:?}");
                let formed = compiled.checked.model.formed.len();
                proptest::prop_assert!(grouped || formed == 0, "formed without `hanging group`:\n{text}");
                let parts: usize = compiled.checked.model.assemblies.iter().map(|a| a.instances.len()).sum();
                let placed: usize = planned.sequence.assemblies.iter().map(|a| a.actions.len()).sum();
                proptest::prop_assert_eq!(placed, parts, "{}", text);
                proptest::prop_assert!(station || planned.sequence.turnovers == 0, "turned over without a station:\n{text}");
            }
            None => {
                let codes = error_codes(&compiled);
                proptest::prop_assert!(!(grouped && all_in_the_decks_step), "not built though grouping builds it: {codes:?}\n{text}");
                proptest::prop_assert!(!codes.is_empty(), "no plan and no error:\n{text}");
                proptest::prop_assert!(codes.iter().all(|c| ["E0801", "E0805"].contains(c)), "{codes:?}\n{text}");
            }
        }
    }
}

/// A rack: a post on a base plate, a part with no connectors touching the post's side
/// (a clip), and another resting on the base plate's studs between them (a tyre). Neither
/// joins anything; `far` hangs in the air with 2 mm to anything.
fn rack(far: bool) -> String {
    let far = if far { "        far: clip at (1.5 stud, -1.5 stud, 14 mm)\n" } else { "" };
    format!(
        "{HEADER}part clip {{\n    shape box(7.8 mm, 7.8 mm, 3.2 mm) at (0, 0, 1.6 mm)\n}}\nassembly rack in workbench at (450 mm, 0, 0) {{\n    grid (1 stud, 1 stud, 1 plate)\n    step {{\n        base: plate_4x4 at (0, 0) level 0\n        post: brick_1x1 at (-1.5, -1.5) level 1\n    }}\n    step {{\n        hook: clip at (-0.5, -1.5) level 3\n        tyre: clip at (1 stud, 1 stud, 4.9 mm)\n{far}    }}\n}}\n"
    )
}

#[test]
fn a_part_no_joint_holds_is_held_by_contact_with_what_it_touches_or_the_studs_it_rests_on() {
    let compiled = compile(&rack(false), Until::Plan);
    let planned = compiled.plan().expect("plans");
    let geometry = &planned.analyzed.geometry.assemblies[0];
    let (post, hook, tyre, base) = (1, 2, 3, 0);
    assert_eq!(geometry.parts[hook].touching, [post], "0.2 mm from the post's side");
    assert_eq!(geometry.parts[tyre].touching, [base], "on the studs, 1.7 mm above the plate's body");
    assert!(geometry.parts[post].touching.is_empty(), "the post joins the base");
    let edges = &planned.analyzed.graph.assemblies[0].edges;
    let contact =
        |from: usize, to: usize| edges.iter().any(|e| e.kind == EdgeKind::Contact && e.from == from && e.to == to);
    assert!(contact(post, hook) && contact(base, tyre));
    assert!(!edges.iter().any(|e| e.kind == EdgeKind::Support && e.to == hook));
    let order: Vec<usize> = planned.sequence.assemblies[0].actions.iter().map(|a| a.instance).collect();
    assert!(order.iter().position(|&i| i == post) < order.iter().position(|&i| i == hook), "{order:?}");
    // The verifier, on its own, accepts the contact and rejects the hook before the post.
    assert!(verified_in_order(&compiled, &order).is_empty());
    let messages = verified_in_order(&compiled, &[base, hook, post, tyre]);
    assert!(messages.iter().any(|m| m == "`hook` is placed with nothing under it"), "{messages:?}");
}

#[test]
fn a_part_that_touches_nothing_still_rests_on_nothing() {
    let compiled = compile(&rack(true), Until::Plan);
    assert_eq!(error_codes(&compiled), ["E0702"]);
    let d = &compiled.checked.diagnostics[0];
    assert_eq!(d.message, "`far` rests on nothing");
    assert!(d.primary.message.contains("mm away"), "{}", d.primary.message);
}

/// A 1x1 brick in the air against a tower's side, with a 1x2 plate on its studs that
/// reaches over nothing: the two hold only each other.
const LEDGE: &str = "use std::lego::{plate_4x4, plate_1x2, brick_1x1, brick_2x2}\nuse std::cells::workbench\nassembly ledge in workbench at (450 mm, 0, 0) {\n    grid (1 stud, 1 stud, 1 plate)\n    step {\n        base: plate_4x4 at (0, 0) level 0\n        tower: brick_2x2 at (0, 0) level 1\n    }\n    step {\n        ledge: brick_1x1 at (1.5, -0.5) level 2\n        lid: plate_1x2 at (2, -0.5) level 5\n    }\n}\n";

#[test]
fn parts_that_hold_only_each_other_are_held_by_contact_with_what_they_touch() {
    let compiled = compile(LEDGE, Until::Plan);
    let planned = compiled.plan().expect("plans");
    let geometry = &planned.analyzed.geometry.assemblies[0];
    let (tower, ledge, lid) = (1, 2, 3);
    assert!(geometry.parts[ledge].touching.contains(&tower), "against the tower's side");
    assert!(geometry.parts[lid].supporters.contains(&ledge), "on the ledge's studs");
    let order: Vec<usize> = planned.sequence.assemblies[0].actions.iter().map(|a| a.instance).collect();
    let at = |i: usize| order.iter().position(|&x| x == i);
    assert!(at(tower) < at(ledge) && at(ledge) < at(lid), "{order:?}");
    // The verifier, on its own, accepts the contact and rejects the ledge before the tower.
    assert!(verified_in_order(&compiled, &order).is_empty());
    let messages = verified_in_order(&compiled, &[0, ledge, tower, lid]);
    assert!(messages.iter().any(|m| m == "`ledge` is placed with nothing under it"), "{messages:?}");
}

#[test]
fn parts_that_hold_only_each_other_and_touch_nothing_rest_on_nothing_together() {
    // Moved half a stud off the tower's side.
    let floating = LEDGE
        .replace("at (1.5, -0.5) level 2", "at (2, -0.5) level 2")
        .replace("at (2, -0.5) level 5", "at (2.5, -0.5) level 5");
    let compiled = compile(&floating, Until::Plan);
    assert_eq!(error_codes(&compiled), ["E0702"]);
    let d = &compiled.checked.diagnostics[0];
    assert_eq!(d.message, "2 parts rest on nothing: `ledge` and 1 more, which hold only one another");
    assert!(d.primary.message.contains("nothing outside these 2 parts holds them"), "{}", d.primary.message);
}

/// What the verifier, on its own, says of the compiled plan's first assembly placed in
/// `order` (each part with the grasp the plan gave it).
fn verified_in_order(compiled: &driver::Compiled, order: &[usize]) -> Vec<String> {
    let planned = compiled.plan().expect("plans");
    let actions = &planned.sequence.assemblies[0].actions;
    let grasp_of = |i: usize| actions.iter().find(|a| a.instance == i).expect("placed").grasp;
    let placed = order.iter().map(|&i| placing(i, grasp_of(i))).collect();
    let input = asmc::verify::PlanInput {
        assemblies: vec![(planned.sequence.assemblies[0].assembly, placed)],
        relax_steps: true,
        crossings: Vec::new(),
    };
    asmc::verify::verify(&compiled.checked.model, &planned.analyzed.geometry, &input)
        .into_iter()
        .map(|d| d.message)
        .collect()
}
