//! UI tests: every `tests/ui/*.asm` (and LDraw `*.ldr`, `*.mpd`) is checked (and, if its first line is
//! `// mode: compile`, also given the compiler's later stages: root selection, geometry,
//! sequencing and verification; `// verify: FILE` verifies that plan file instead) and its diagnostics are compared
//! with the snapshot `tests/ui/NAME.stderr` beside it. An input with the line
//! `// expect: plan` (in LDraw, `0 // expect: plan`) must plan: its snapshot ends with the
//! plan's actions and where each puts its part in the root's frame, and it need not have
//! diagnostics. Run with `ASMC_BLESS=1` to write the snapshots after reviewing the changes.

mod common;

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use asmc::diag::{self, Code};
use asmc::driver;
use asmc::source::{FsWorld, World};

/// The file system without an LDraw parts library, whatever the environment says, so
/// snapshots are the same on every machine. LDraw inputs embed the parts they need.
struct UiWorld;

impl World for UiWorld {
    fn read(&self, path: &Path) -> std::io::Result<String> {
        FsWorld.read(path)
    }
    fn read_bytes(&self, path: &Path) -> std::io::Result<Vec<u8>> {
        FsWorld.read_bytes(path)
    }
    fn ldraw_library(&self) -> Option<PathBuf> {
        None
    }
}

fn ui_inputs() -> Vec<PathBuf> {
    let mut inputs = common::asm_files("tests/ui");
    inputs.extend(common::files_with(&["ldr", "mpd"], "tests/ui"));
    inputs.sort();
    inputs
}

/// The diagnostics of one input, rendered as the CLI renders them without colour, then,
/// if it expects a plan, the plan; and whether it did.
fn render(input: &Path) -> (String, Vec<Code>, bool) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let relative = input.strip_prefix(root).expect("input is in the project");
    let text = String::from_utf8_lossy(&std::fs::read(input).expect("input is readable")).into_owned();
    let motion = text.starts_with("// mode: motion");
    let compile = motion || text.starts_with("// mode: compile") || text.starts_with("0 // mode: compile");
    let expect_plan = text.lines().any(|l| matches!(l.trim(), "// expect: plan" | "0 // expect: plan"));
    assert!(!expect_plan || compile, "{}: `expect: plan` needs `mode: compile`", input.display());
    let mut plan = String::new();
    // Cargo runs tests in the package root, so relative paths resolve and snapshots
    // show the same paths on every machine.
    let (checked, diagnostics) = if compile {
        let until = if motion { driver::Until::Motion } else { driver::Until::Plan };
        let options = driver::CompileOptions { until, ..driver::CompileOptions::default() };
        let compiled = driver::compile(&UiWorld, relative, text, &options, &|_| {});
        let mut diagnostics = compiled.checked.diagnostics.clone();
        if expect_plan {
            let planned = compiled.planned.as_ref().unwrap_or_else(|| {
                let rendered: String = diagnostics
                    .iter()
                    .map(|d| diag::render_human(d, &compiled.checked.program.sources, false))
                    .collect();
                panic!("{} expects a plan and has none:\n{rendered}", input.display())
            });
            plan = plan_summary(&compiled.checked, planned);
        }
        // `// verify: FILE` checks that plan file (relative to tests/ui) instead.
        if let (Some(planned), Some(plan)) = (&compiled.planned, text_directive(input, "// verify: ")) {
            let text = std::fs::read_to_string(input.parent().expect("dir").join(plan)).expect("plan file");
            let doc: asmc::emit::plan_doc::PlanDoc = serde_json::from_str(&text).expect("a plan document");
            let plan = asmc::emit::plan_doc::plan_input(&compiled.checked.model, &doc).expect("names resolve");
            diagnostics.extend(asmc::verify::verify(&compiled.checked.model, &planned.analyzed.geometry, &plan));
        }
        (compiled.checked, diagnostics)
    } else {
        let checked = driver::check_text(&UiWorld, relative, text);
        let diagnostics = checked.diagnostics.clone();
        (checked, diagnostics)
    };
    let mut out = String::new();
    for d in &diagnostics {
        out.push_str(&diag::render_human(d, &checked.program.sources, false));
    }
    out.push_str(&plan);
    (out, diagnostics.iter().map(|d| d.code).collect(), expect_plan)
}

/// The plan's actions in order, each with the pose it gives its part (or subassembly) in
/// the root assembly's frame, through the subassemblies it is in, to 0.01 mm and 0.01°.
fn plan_summary(checked: &driver::Checked, planned: &driver::Planned) -> String {
    use std::fmt::Write;
    let model = &checked.model;
    let doc = asmc::emit::plan_doc::plan_doc(
        model,
        &planned.analyzed.geometry,
        &planned.sequence,
        &checked.program.sources,
        "ui",
    );
    let number = |v: f64| {
        let text = format!("{v:.2}");
        if text == "-0.00" { "0.00".to_string() } else { text }
    };
    let mut out = format!("plan: {} actions\n", doc.actions.len());
    for action in &doc.actions {
        if action.is_turnover() {
            let _ = writeln!(out, "  turn `{}` over: {}", action.assembly, action.orientation);
            continue;
        }
        let mut assembly = model.assembly(model.root.expect("a root"));
        let mut pose = asmc::pose::Pose::identity();
        for name in action.part.split('.') {
            let instance = assembly.instances.iter().find(|i| i.name == name).expect("the plan names instances");
            pose *= instance.pose;
            if let asmc::model::InstanceKind::Subassembly(id) = instance.kind {
                assembly = model.assembly(id);
            }
        }
        let t = pose.translation.vector * 1000.0;
        let (roll, pitch, yaw) = pose.rotation.euler_angles();
        let _ = writeln!(
            out,
            "  {}: {} at ({}, {}, {}) mm rot ({}, {}, {}) deg{}",
            action.part,
            action.part_type,
            number(t.x),
            number(t.y),
            number(t.z),
            number(roll.to_degrees()),
            number(pitch.to_degrees()),
            number(yaw.to_degrees()),
            if action.orientation == "+z up" { String::new() } else { format!(", built {}", action.orientation) }
        );
    }
    out
}

fn text_directive(input: &Path, prefix: &str) -> Option<String> {
    let text = std::fs::read_to_string(input).ok()?;
    text.lines().find_map(|l| l.strip_prefix(prefix).map(|v| v.trim().to_string()))
}

#[test]
fn ui_snapshots() {
    let bless = std::env::var_os("ASMC_BLESS").is_some();
    let mut failures = Vec::new();
    let mut seen = BTreeSet::new();
    let inputs = ui_inputs();
    for input in &inputs {
        let (actual, codes, expects_plan) = render(input);
        assert!(
            expects_plan || !codes.is_empty(),
            "{} produced no diagnostics: every UI input is a bad input, or expects a plan",
            input.display()
        );
        seen.extend(codes);
        let snapshot = input.with_extension("stderr");
        if bless {
            std::fs::write(&snapshot, &actual).expect("write snapshot");
            continue;
        }
        let expected = std::fs::read_to_string(&snapshot).unwrap_or_default();
        if expected != actual {
            failures.push(format!("--- {} (expected)\n{expected}\n+++ (actual)\n{actual}", snapshot.display()));
        }
    }
    assert!(
        failures.is_empty(),
        "{} UI snapshots differ (ASMC_BLESS=1 to update):\n{}",
        failures.len(),
        failures.join("\n")
    );
    assert!(inputs.len() >= 25, "only {} UI inputs", inputs.len());
    // Every code the checker can produce has a UI test; E0601 is the CLI's own (tests/cli.rs).
    let cli_only = [Code::Io];
    let missing: Vec<&str> =
        Code::ALL.iter().filter(|c| !cli_only.contains(c) && !seen.contains(c)).map(|c| c.as_str()).collect();
    assert!(missing.is_empty(), "no UI test produces {missing:?}");
}
