//! End-to-end tests of the `asmc` binary: exit codes, output formats, and the examples.

mod common;

use std::path::PathBuf;
use std::process::{Command, Output};

fn asmc(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_asmc"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env("NO_COLOR", "1")
        .output()
        .expect("asmc runs")
}

fn examples() -> Vec<PathBuf> {
    common::asm_files("examples")
}

fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

#[test]
fn every_example_checks_cleanly() {
    let files = examples();
    assert!(files.len() >= 4, "tower, wall, pyramid and a non-LEGO example");
    for file in files {
        let path = file.to_str().expect("utf-8 path");
        let out = asmc(&["check", "--front-end", path]);
        assert_eq!(out.status.code(), Some(0), "{}: {}", file.display(), stderr(&out));
        assert!(out.stderr.is_empty(), "{} has warnings: {}", file.display(), stderr(&out));
        // Through geometry and sequencing, `check` says what `compile --no-motion` says
        // (the wall's fence leaves `pinch_y` no room, W0703).
        let checked = asmc(&["check", "--message-format", "json", path]);
        assert_eq!(checked.status.code(), Some(0), "{}: {}", file.display(), stderr(&checked));
        let plan = tempfile::NamedTempFile::new().expect("temp file");
        let compiled = asmc(&[
            "compile",
            "--no-motion",
            "--message-format",
            "json",
            path,
            "-o",
            plan.path().to_str().expect("utf-8"),
        ]);
        assert_eq!(compiled.status.code(), Some(0), "{}: {}", file.display(), stderr(&compiled));
        assert_eq!(checked.stdout, compiled.stdout, "{}", file.display());
    }
}

#[test]
fn check_reports_geometry_and_sequencing_problems_unless_front_end() {
    // The tool's palm reaches into the part (geometry drops the grasp) and no other grasp
    // is left (sequencing: the step cannot be built).
    let file = "tests/ui/tool_palm_into_part.asm";
    let out = asmc(&["check", "--message-format", "json", file]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("\"W0703\"") && text.contains("\"E0801\""), "{text}");
    let front = asmc(&["check", "--front-end", "--message-format", "json", file]);
    assert_eq!(front.status.code(), Some(0), "{}", stderr(&front));
    assert!(front.stdout.is_empty(), "{}", String::from_utf8_lossy(&front.stdout));
}

/// The allowed-collision matrix is kept in ASMC_CACHE_DIR between runs, unless
/// `--no-cache`; the plan is the same either way.
#[test]
fn the_robot_cache_is_written_unless_no_cache() {
    let dir = tempfile::tempdir().expect("temp dir");
    let run = |no_cache: bool, plan: &str| {
        let mut command = Command::new(env!("CARGO_BIN_EXE_asmc"));
        if no_cache {
            command.arg("--no-cache");
        }
        let out = command
            .args(["compile", "examples/tower.asm", "-o"])
            .arg(dir.path().join(plan))
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .env("ASMC_CACHE_DIR", dir.path().join("cache"))
            .output()
            .expect("asmc runs");
        assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
        std::fs::read(dir.path().join(plan)).expect("the plan")
    };
    let entries = || std::fs::read_dir(dir.path().join("cache")).map_or(0, |d| d.count());
    let uncached = run(true, "a.json");
    assert_eq!(entries(), 0, "--no-cache writes nothing");
    let first = run(false, "b.json");
    assert_eq!(entries(), 1, "one matrix, stored");
    let second = run(false, "c.json");
    assert_eq!(entries(), 1);
    assert!(uncached == first && first == second, "the cache never changes the plan");
}

/// A name two `*` imports define is E0307 (`tests/ui/ambiguous_glob.asm`); a named import
/// of one of them settles it.
#[test]
fn a_named_import_settles_an_ambiguous_glob_name() {
    let out = asmc(&["check", "tests/ui/aux/ambiguity_settled.asm"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(out.stderr.is_empty(), "{}", stderr(&out));
}

#[test]
fn examples_and_stdlib_are_formatted() {
    let files: Vec<String> =
        examples().iter().chain(&common::asm_files("stdlib")).map(|p| p.display().to_string()).collect();
    let mut args = vec!["fmt", "--check"];
    args.extend(files.iter().map(String::as_str));
    let out = asmc(&args);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
}

#[test]
fn fmt_check_fails_on_unformatted_input_and_fmt_fixes_it() {
    let dir = tempfile::tempdir().expect("tempdir");
    let file = dir.path().join("messy.asm");
    std::fs::write(&file, "part  peg{shape cylinder( radius:4mm,height:20mm )}\n").expect("write");
    let path = file.to_str().expect("utf-8");
    assert_eq!(asmc(&["fmt", "--check", path]).status.code(), Some(1));
    assert_eq!(asmc(&["fmt", path]).status.code(), Some(0));
    assert_eq!(
        std::fs::read_to_string(&file).expect("read"),
        "part peg { shape cylinder(radius: 4 mm, height: 20 mm) }\n"
    );
    assert_eq!(asmc(&["fmt", "--check", path]).status.code(), Some(0));
}

#[test]
fn errors_in_the_input_exit_1_with_every_error_reported() {
    let dir = tempfile::tempdir().expect("tempdir");
    let file = dir.path().join("bad.asm");
    std::fs::write(
        &file,
        "use std::lego::brick_2x4\npart a { shape box(1 mm, 2 deg, 3 mm) }\npart b { shape box(0 mm, 1 mm, 1 mm) }\n",
    )
    .expect("write");
    let out = asmc(&["check", file.to_str().expect("utf-8")]);
    assert_eq!(out.status.code(), Some(1));
    let text = stderr(&out);
    assert!(text.contains("E0401") && text.contains("E0403"), "{text}");
}

#[test]
fn json_messages_are_lsp_shaped_one_per_line() {
    let dir = tempfile::tempdir().expect("tempdir");
    let file = dir.path().join("bad.asm");
    std::fs::write(
        &file,
        "part a {\n    shape box(1 mm, 2 mm, 3 mm)\n}\npart a {\n    shape box(1 mm, 2 mm, 3 mm)\n}\n",
    )
    .expect("write");
    let out = asmc(&["check", "--message-format", "json", file.to_str().expect("utf-8")]);
    assert_eq!(out.status.code(), Some(1));
    let stdout = String::from_utf8(out.stdout).expect("utf-8");
    let lines: Vec<serde_json::Value> =
        stdout.lines().map(|l| serde_json::from_str(l).expect("one JSON object per line")).collect();
    assert_eq!(lines.len(), 1, "{stdout}");
    let d = &lines[0];
    assert_eq!(d["code"], "E0302");
    assert_eq!(d["severity"], 1);
    assert_eq!(d["range"]["start"]["line"], 3);
    assert_eq!(d["range"]["start"]["character"], 5);
    assert_eq!(d["range"]["end"]["character"], 6);
    assert!(d["file"].as_str().expect("file").ends_with("bad.asm"));
    assert_eq!(d["relatedInformation"][0]["location"]["range"]["start"]["line"], 0);
    assert!(d["message"].as_str().expect("message").contains("`a`"));
}

#[test]
fn usage_and_io_errors_exit_2() {
    assert_eq!(asmc(&["check", "does/not/exist.asm"]).status.code(), Some(2));
    assert_eq!(asmc(&["compile", "does/not/exist.asm"]).status.code(), Some(2));
    assert_eq!(asmc(&["frobnicate"]).status.code(), Some(2));
    assert_eq!(asmc(&["check"]).status.code(), Some(2));
    assert_eq!(asmc(&["compile", "examples/tower.asm", "--emit", "nonsense"]).status.code(), Some(2));
    let out = asmc(&["check", "--message-format", "json", "does/not/exist.asm"]);
    let line: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    assert_eq!(line["code"], "E0601");
}

#[test]
fn compile_writes_the_resolved_model() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out_file = dir.path().join("tower.json");
    let out = asmc(&["compile", "examples/tower.asm", "--emit", "model", "-o", out_file.to_str().expect("utf-8")]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let model: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out_file).expect("written")).expect("JSON");
    assert_eq!(model["format"], "asmc-model");
    assert_eq!(model["assembly"], "tower");
    let root = &model["assemblies"][0];
    let instances = root["instances"].as_array().expect("instances");
    assert_eq!(instances.len(), 7);
    // `b` is a 2x4 brick one stud right of centre, one plate up: SI metres.
    let b = instances.iter().find(|i| i["name"] == "b").expect("b");
    assert_eq!(b["type"], "std::lego::brick_2x4");
    let p = b["pose"]["position"].as_array().expect("position");
    assert!((p[0].as_f64().expect("x") - 0.008).abs() < 1e-9);
    assert!((p[2].as_f64().expect("z") - 0.0032).abs() < 1e-9);
    assert_eq!(root["steps"].as_array().expect("steps").len(), 4);
    assert_eq!(model["grasps"][2]["fallback"], true);
    // Same input, same output.
    let again = asmc(&["compile", "examples/tower.asm", "--emit", "model"]);
    assert_eq!(again.stdout, std::fs::read(&out_file).expect("written"));
}

#[test]
fn compile_without_a_cell_placement_says_so() {
    let dir = tempfile::tempdir().expect("tempdir");
    let file = dir.path().join("parts.asm");
    std::fs::write(&file, "part a { shape box(1 mm, 2 mm, 3 mm) }\n").expect("write");
    let path = file.to_str().expect("utf-8");
    assert_eq!(asmc(&["check", path]).status.code(), Some(0));
    let out = asmc(&["compile", path]);
    assert_eq!(out.status.code(), Some(1));
    assert!(stderr(&out).contains("E0510"));
}

#[test]
fn explain_prints_the_registry_text() {
    let out = asmc(&["explain", "E0504"]);
    assert_eq!(out.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&out.stdout).contains("cycle"));
    assert_eq!(asmc(&["explain", "X9999"]).status.code(), Some(2));
}

#[test]
fn every_example_compiles_to_a_plan_that_verifies() {
    let dir = tempfile::tempdir().expect("tempdir");
    for file in examples() {
        let path = file.to_str().expect("utf-8");
        let plan = dir.path().join("plan.json");
        let plan_path = plan.to_str().expect("utf-8");
        let out = asmc(&["compile", path, "-o", plan_path]);
        assert_eq!(out.status.code(), Some(0), "{path}: {}", stderr(&out));
        let doc: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&plan).expect("plan")).expect("JSON");
        assert_eq!(doc["format"], "asmc-plan");
        let actions = doc["actions"].as_array().expect("actions");
        let turnovers = actions.iter().filter(|a| a["kind"] == "turn_over").count();
        assert_eq!(doc["stats"]["parts"].as_u64(), Some((actions.len() - turnovers) as u64));
        assert_eq!(doc["stats"]["turnovers"].as_u64(), Some(turnovers as u64));
        let verified = asmc(&["verify", path, plan_path]);
        assert_eq!(verified.status.code(), Some(0), "{path}: {}", stderr(&verified));
    }
}

#[test]
fn ldraw_instructions_of_an_example_read_back_as_its_parts() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out_file = dir.path().join("tower.mpd");
    let out_path = out_file.to_str().expect("utf-8");
    let out = asmc(&["compile", "--no-motion", "examples/tower.asm", "--emit", "ldraw", "-o", out_path]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(!stderr(&out).contains("warning"), "every part has an LDraw number: {}", stderr(&out));
    let text = std::fs::read_to_string(&out_file).expect("written");
    assert!(text.starts_with("0 FILE tower.ldr\n0 tower\n"), "{text}");
    assert!(text.contains("0 // asmc: building instructions of examples/tower.asm"), "{text}");
    // One step per action, each a part with its LDraw number, LDU and −y up: the 6x6 plate
    // (3958) lies on z = 0, its top (LDraw's origin of a plate) one plate, 8 LDU, up.
    let steps = common::ldraw_steps(&text);
    assert_eq!(
        steps.iter().map(|s| s.actions.clone()).collect::<Vec<_>>(),
        (0..7).map(|k| vec![k]).collect::<Vec<_>>()
    );
    assert!(steps.iter().all(|s| s.lines.len() == 1 && s.end == "0 STEP"));
    assert_eq!(steps[0].lines[0], "1 71 0 -8 0 1 0 0 0 1 0 0 0 1 3958.dat");
    let mut numbers: Vec<&str> = steps.iter().map(|s| s.lines[0].rsplit(' ').next().expect("a file")).collect();
    numbers.sort_unstable();
    assert_eq!(numbers, ["3001.dat", "3001.dat", "3001.dat", "3003.dat", "3003.dat", "3004.dat", "3958.dat"]);
    // Read back, the instructions are the tower: its parts at its poses.
    let placed = |path: &std::path::Path| {
        let text = std::fs::read_to_string(path).expect("readable");
        let checked = asmc::driver::check_text(&asmc::source::FsWorld, path, text);
        assert!(checked.diagnostics.is_empty(), "{}: {:?}", path.display(), checked.diagnostics[0].message);
        let mut out = Vec::new();
        common::flat_poses(&checked.model, checked.model.root.expect("a root"), asmc::pose::Pose::identity(), &mut out);
        out
    };
    let tower = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/tower.asm");
    assert_eq!(common::same_up_to_a_shift(&placed(&tower), &placed(&out_file)), Ok(()));
    let again =
        asmc(&["compile", "--no-motion", out_path, "-o", dir.path().join("again.json").to_str().expect("utf-8")]);
    assert!(stderr(&again).contains("planned 7 actions"), "{}", stderr(&again));
    // Parts with no LDraw number are named in a comment where they go, and the user is told.
    let pegs = asmc(&["compile", "--no-motion", "examples/pegs.asm", "--emit", "ldraw"]);
    assert_eq!(pegs.status.code(), Some(0), "{}", stderr(&pegs));
    assert!(
        stderr(&pegs).contains("warning: `peg_30` has no LDraw number: 4 instances written as comments"),
        "{}",
        stderr(&pegs)
    );
    let text = String::from_utf8_lossy(&pegs.stdout);
    let steps = common::ldraw_steps(&text);
    assert_eq!(steps.len(), 9);
    assert!(
        steps.iter().all(|s| s.lines.len() == 1 && s.lines[0].ends_with("has no LDraw number: not drawn")),
        "{text}"
    );
    // Same input, same output.
    let twice = asmc(&["compile", "--no-motion", "examples/pegs.asm", "--emit", "ldraw"]);
    assert_eq!(twice.stdout, pegs.stdout);
}

#[test]
fn graph_exports_json_and_dot() {
    let json = asmc(&["graph", "examples/tower.asm", "--format", "json"]);
    assert_eq!(json.status.code(), Some(0), "{}", stderr(&json));
    let doc: serde_json::Value = serde_json::from_slice(&json.stdout).expect("JSON");
    let edges = doc["assemblies"][0]["edges"].as_array().expect("edges");
    // The tower's point: with `c` and `d` placed, the fingers of `pinch_x` hit them.
    for blocker in ["c", "d"] {
        assert!(edges.iter().any(|e| e["kind"] == "grasp"
            && e["from"] == "e"
            && e["to"] == blocker
            && e["grasp"] == "std::grasps::pinch_x"));
    }
    let dot = asmc(&["graph", "examples/tower.asm", "--format", "dot"]);
    assert_eq!(dot.status.code(), Some(0));
    let text = String::from_utf8(dot.stdout).expect("utf-8");
    assert!(text.starts_with("digraph asmc {") && text.trim_end().ends_with('}'));
    assert_eq!(text.matches("subgraph cluster_a0_s").count(), 4, "one cluster per step");
}

#[test]
fn plan_text_ends_each_statement_with_its_grasp_index() {
    let out = asmc(&["compile", "examples/tower.asm", "--emit", "plan-text"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let text = String::from_utf8(out.stdout).expect("utf-8");
    let statements: Vec<&str> = text.lines().filter(|l| !l.starts_with("//")).collect();
    assert_eq!(statements.len(), 7);
    assert!(statements.iter().all(|l| l.rsplit(' ').next().is_some_and(|i| i.parse::<usize>().is_ok())));
    // `e` goes between the bricks that would block its x pinch, with the y pinch (index 1).
    assert!(statements.contains(&"e: brick_1x2 at (0, 0) level 4 1"), "{text}");
}

#[test]
fn render_draws_one_panel_per_action_and_marks_fallbacks() {
    let dir = tempfile::tempdir().expect("tempdir");
    let svg = dir.path().join("wall.svg");
    let plan = dir.path().join("wall.json");
    let out = asmc(&["render", "examples/wall.asm", "-o", svg.to_str().expect("utf-8")]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let text = std::fs::read_to_string(&svg).expect("svg");
    assert!(text.starts_with("<svg ") && text.trim_end().ends_with("</svg>"));
    assert_eq!(asmc(&["compile", "examples/wall.asm", "-o", plan.to_str().expect("utf-8")]).status.code(), Some(0));
    let doc: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&plan).expect("plan")).expect("JSON");
    let actions = doc["actions"].as_array().expect("actions");
    let fallbacks = actions.iter().filter(|a| a["fallback"] == true).count();
    assert_eq!(text.matches(r#"<g class="panel""#).count(), actions.len());
    assert_eq!(text.matches(" (fallback)</text>").count(), fallbacks);
    // Drawing a plan file gives the same picture as drawing the compiled plan.
    let from_file = dir.path().join("from_file.svg");
    let out = asmc(&[
        "render",
        "examples/wall.asm",
        "--plan",
        plan.to_str().expect("utf-8"),
        "-o",
        from_file.to_str().expect("utf-8"),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert_eq!(std::fs::read_to_string(&from_file).expect("svg"), text);
}

#[test]
fn render_draws_every_example_one_panel_per_action_of_its_plan() {
    let dir = tempfile::tempdir().expect("tempdir");
    for file in examples() {
        let path = file.to_str().expect("utf-8 path");
        let name = file.file_stem().and_then(|s| s.to_str()).expect("a name");
        let svg = dir.path().join(format!("{name}.svg"));
        let out = asmc(&["render", path, "-o", svg.to_str().expect("utf-8")]);
        assert_eq!(out.status.code(), Some(0), "{name}: {}", stderr(&out));
        let text = std::fs::read_to_string(&svg).expect("svg");
        assert!(roxmltree::Document::parse(&text).is_ok(), "{name}: well-formed XML");
        let plan = dir.path().join(format!("{name}.json"));
        let made = asmc(&["compile", "--no-motion", path, "-o", plan.to_str().expect("utf-8")]);
        assert_eq!(made.status.code(), Some(0), "{name}: {}", stderr(&made));
        let doc: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&plan).expect("plan")).expect("JSON");
        let actions = doc["actions"].as_array().expect("actions");
        assert_eq!(text.matches(r#"<g class="panel""#).count(), actions.len(), "{name}");
        let turnovers = actions.iter().filter(|a| a["kind"] == "turn_over").count();
        assert_eq!(text.matches(" · turn over</text>").count(), turnovers, "{name}");
        // One scale bar, drawn in every panel.
        assert_eq!(text.matches(r#"<g id="bar">"#).count(), 1, "{name}");
        assert_eq!(text.matches(r##"<use href="#bar""##).count(), actions.len(), "{name}");
        assert!(text.contains(r#"<g class="cell""#) && text.contains(">feeder</text>"), "{name}: the cell");
    }
}

#[test]
fn render_writes_svg_only_and_says_so() {
    let dir = tempfile::tempdir().expect("tempdir");
    let png = dir.path().join("tower.png");
    let out = asmc(&["render", "examples/tower.asm", "-o", png.to_str().expect("utf-8")]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    let text = stderr(&out);
    assert!(text.contains("cannot write `.png`") && text.contains("`.svg`"), "{text}");
    assert!(text.contains("rsvg-convert"), "how to get a PNG: {text}");
    assert!(!png.exists(), "nothing written");
    // The extension is the format, in any case.
    let svg = dir.path().join("tower.SVG");
    let out = asmc(&["render", "examples/tower.asm", "-o", svg.to_str().expect("utf-8")]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(std::fs::read_to_string(&svg).expect("svg").starts_with("<svg "));
}

#[test]
fn render_draws_a_build_that_stops_up_to_the_step_and_fails() {
    let dir = tempfile::tempdir().expect("tempdir");
    let svg = dir.path().join("boxed.svg");
    let input = "tests/ui/infeasible_boxed_in.asm";
    let out = asmc(&["render", input, "-o", svg.to_str().expect("utf-8")]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    let errors = stderr(&out);
    assert!(errors.contains("E0801"), "the diagnostics are printed: {errors}");
    assert!(errors.contains("up to the step that cannot be built"), "{errors}");
    let text = std::fs::read_to_string(&svg).expect("the drawing is written");
    assert!(roxmltree::Document::parse(&text).is_ok());
    // The plate of step 1 is placed; `mid`, `west` and `south` (instances 1, 2, 5) cannot
    // go in, each dashed in the top view of the step's panel and named in its note.
    assert_eq!(text.matches(r#"<g class="panel""#).count(), 2);
    assert!(text.contains(">place plate: plate_6x6 · pinch_x</text>"), "{text}");
    for (i, name) in [(1, "mid"), (2, "west"), (5, "south")] {
        assert!(text.contains(&format!(r##"<use href="#t0-{i}" class="b"/>"##)), "{name}: {text}");
        assert!(text.contains(&format!(". `{name}`: ")), "{name}'s reasons: {text}");
    }
    for i in [0, 3, 4] {
        assert!(!text.contains(&format!(r##"<use href="#t0-{i}" class="b"/>"##)), "instance {i}");
    }
    assert!(text.contains(">cannot be built (E0801)</text>"));
    assert!(text.contains("the build stops at step 2 &quot;ring&quot; of boxed, after 1 placement"), "{text}");
}

#[test]
fn relax_steps_crosses_a_step_boundary_and_lists_it() {
    let input = "tests/ui/infeasible_later_supporter.asm";
    let strict = asmc(&["compile", input]);
    assert_eq!(strict.status.code(), Some(1));
    assert!(stderr(&strict).contains("E0801"));
    let dir = tempfile::tempdir().expect("tempdir");
    let plan = dir.path().join("plan.json");
    let plan_path = plan.to_str().expect("utf-8");
    let relaxed = asmc(&["compile", input, "--relax-steps", "-o", plan_path]);
    assert_eq!(relaxed.status.code(), Some(0), "{}", stderr(&relaxed));
    let doc: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&plan).expect("plan")).expect("JSON");
    let order: Vec<&str> =
        doc["actions"].as_array().expect("actions").iter().map(|a| a["part"].as_str().expect("part")).collect();
    assert_eq!(order, ["under", "lower", "upper"]);
    let crossings = doc["crossings"].as_array().expect("crossings");
    assert_eq!(crossings.len(), 1);
    assert_eq!(crossings[0]["part"], "lower");
    assert_eq!(crossings[0]["step"], 3);
    assert_eq!(crossings[0]["before_step"], 2);
    // The verifier accepts a listed crossing and rejects the same order without the list.
    assert_eq!(asmc(&["verify", input, plan_path]).status.code(), Some(0));
    let mut unlisted = doc.clone();
    unlisted["crossings"] = serde_json::json!([]);
    std::fs::write(&plan, unlisted.to_string()).expect("write");
    let out = asmc(&["verify", input, plan_path]);
    assert_eq!(out.status.code(), Some(1));
    assert!(stderr(&out).contains("E0802"));
}

#[test]
fn relax_steps_is_suggested_only_where_a_relaxed_order_exists() {
    // An order across the steps exists: the help names the flag and the crossing.
    // Words only: the renderer wraps long lines.
    let words = |text: String| text.split_whitespace().collect::<Vec<_>>().join(" ");
    let crossing = words(stderr(&asmc(&["compile", "tests/ui/infeasible_later_supporter.asm"])));
    assert!(crossing.contains("`--relax-steps`") && crossing.contains("placing `lower` (step 3) before"), "{crossing}");
    // The walled-in core: merging steps cannot put it first, with the flag or without.
    // (Its cell's two-joint arm reaches nothing: the order alone is the question here.)
    let input = "tests/ui/infeasible_walled_in_earlier_step.asm";
    for args in [vec!["compile", input, "--no-motion"], vec!["compile", input, "--no-motion", "--relax-steps"]] {
        let out = asmc(&args);
        assert_eq!(out.status.code(), Some(1));
        let text = words(stderr(&out));
        assert!(text.contains("E0801"), "{text}");
        let e0801 = text.split("E0801").nth(1).unwrap_or_else(|| panic!("E0801: {text}"));
        let (_, help) = e0801.split_once("help:").unwrap_or_else(|| panic!("a help line: {text}"));
        assert!(!help.contains("--relax-steps") && !help.contains("(`relax_steps`"), "{args:?}: {help}");
        assert!(help.contains("move it to step 2 \"walls\""), "{args:?}: {help}");
        for blocker in ["west", "east", "north", "south"] {
            assert!(text.contains(&format!("`{blocker}`: placed by an earlier step, blocks `pinch_x`")), "{text}");
        }
    }
    let relaxed = words(stderr(&asmc(&["compile", input, "--no-motion", "--relax-steps"])));
    assert!(relaxed.contains("`relax_steps` is on"), "{relaxed}");
}

#[test]
fn a_pinch_too_narrow_for_a_part_type_is_one_warning_not_one_per_grasp() {
    // `asmc check` runs geometry too here (one assembly in a cell): the cause is W0509's,
    // once, and geometry's W0703 does not repeat it for each pinch.
    let out = asmc(&["check", "tests/ui/pinch_too_wide_reported_once.asm"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let text = stderr(&out);
    assert_eq!(text.matches("W0509").count(), 1, "{text}");
    assert_eq!(text.matches("W0703").count(), 0, "{text}");
    assert!(text.contains("`deck`, another `std::lego::plate_8x8`"), "both plates are named: {text}");
}

#[test]
fn a_part_out_of_reach_is_measured_from_the_shoulder_against_the_flanges_reach() {
    // Words only: the renderer wraps long messages behind a `│`.
    let words = |text: String| text.replace('│', " ").split_whitespace().collect::<Vec<_>>().join(" ");
    // Just beyond (1.05 times the reach) and far beyond: both give the distance.
    for (input, beyond, needed) in [
        ("tests/ui/motion_part_just_beyond_reach.asm", "33 mm", "694 mm"),
        ("tests/ui/motion_assembly_out_of_reach.asm", "up to 466 mm", "up to 1127 mm"),
    ] {
        let out = asmc(&["compile", input]);
        assert_eq!(out.status.code(), Some(1), "{input}");
        let text = words(stderr(&out));
        let said = format!(
            "{beyond} beyond the arm's reach: the flange would be {needed} from the arm's shoulder (joint `shoulder_pitch`), and it gets at most 661 mm from it"
        );
        assert!(text.contains(&said), "{input}: {text}");
        assert!(!text.contains("inverse kinematics finds no arm pose"), "{input}: {text}");
    }
}

#[test]
fn a_tool_pointing_into_the_arm_is_one_error_at_the_robot_and_its_help_fixes_it() {
    let out = asmc(&["compile", "tests/ui/motion_tool_points_into_arm.asm"]);
    assert_eq!(out.status.code(), Some(1));
    let text = stderr(&out);
    // One per tool of the cell, and nothing from the stages after: no reach warnings, no
    // collisions per part, no timeouts.
    assert_eq!(text.matches("E0516").count(), 2, "{text}");
    for later in ["W0703", "E0801", "E0803", "E0804"] {
        assert!(!text.contains(later), "{later}: {text}");
    }
    let help = "`mount at (0, 0, 0) rot (-180 deg, 0, 0)` points it out";
    assert!(text.split_whitespace().collect::<Vec<_>>().join(" ").contains(help), "{text}");
    // A gripper mounted as the help says plans and moves.
    let dir = tempfile::tempdir().expect("temp dir");
    let urdf = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/ui/aux/kr5_flange_backwards.urdf");
    let input = dir.path().join("fixed.asm");
    std::fs::write(
        &input,
        format!(
            r#"use std::lego::brick_2x2

robot backwards_kr5 {{
    urdf "{urdf}"
    flange "flange"
    home [0 deg, 0 deg, 0 deg, 0 deg, 90 deg, 0 deg]
}}

tool flipped: parallel_gripper {{
    palm box(157 mm, 83 mm, 93 mm)
    finger box(3.2 mm, 16 mm, 75 mm)
    depth 65 mm
    opening 0 mm .. 58.2 mm
    length 186 mm
    mount at (0, 0, 0) rot (-180 deg, 0, 0)
}}

grasp pinch: pinch(x) {{
    tool flipped
    contact 50 %
    approach -z
    distance 20 mm
    clearance 1 mm
}}

cell bench {{
    robot backwards_kr5 at (0, 0, 0)
    grasps pinch
    table box(1 m, 1 m, 20 mm) at (300 mm, 0, -10 mm)
    feeder at (250 mm, -350 mm, 0)
}}

assembly small in bench at (450 mm, 0, 0) {{
    grid (1 stud, 1 stud, 1 plate)
    step {{
        brick: brick_2x2 at (0, 0) level 0
    }}
}}
"#
        ),
    )
    .expect("write");
    let plan = dir.path().join("plan.json");
    let out = asmc(&["compile", input.to_str().expect("utf-8"), "-o", plan.to_str().expect("utf-8")]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(plan.exists());
}

#[test]
fn a_plan_for_another_version_of_the_file_is_refused_with_the_names_it_does_not_find() {
    let dir = tempfile::tempdir().expect("temp dir");
    let plan = dir.path().join("plan.json");
    let plan_path = plan.to_str().expect("utf-8");
    let made = asmc(&["compile", "--no-motion", "examples/tower.asm", "-o", plan_path]);
    assert_eq!(made.status.code(), Some(0), "{}", stderr(&made));
    let mut doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&plan).expect("plan")).expect("JSON");
    doc["actions"][1]["part"] = serde_json::json!("gone");
    doc["actions"][2]["grasp"] = serde_json::json!("std::grasps::pinch_z");
    std::fs::write(&plan, doc.to_string()).expect("write");
    for command in ["verify", "render"] {
        let args: Vec<&str> = match command {
            "verify" => vec!["verify", "examples/tower.asm", plan_path],
            _ => vec!["render", "examples/tower.asm", "--plan", plan_path, "-o", "/nonexistent/never-written.svg"],
        };
        let out = asmc(&args);
        assert_eq!(out.status.code(), Some(1), "{command}: {}", stderr(&out));
        let text = stderr(&out);
        assert_eq!(text.matches("E0802").count(), 2, "{command}: both names, each once: {text}");
        assert!(text.contains("action 1 of the plan names `gone`, which `tower` has no part of"), "{text}");
        assert!(text.contains("which is no grasp of this file"), "{text}");
        assert!(text.contains("tower.asm:") && text.contains("assembly tower"), "points at the assembly: {text}");
        assert!(text.contains("compile the file again"), "{text}");
    }
}

#[test]
fn a_plan_that_formed_a_subassembly_verifies_with_it_and_not_without() {
    let dir = tempfile::tempdir().expect("temp dir");
    let plan = dir.path().join("plan.json");
    let plan_path = plan.to_str().expect("utf-8");
    let file = "tests/ui/hanging_plate_grouped.asm";
    let made = asmc(&["compile", "--no-motion", file, "-o", plan_path]);
    assert_eq!(made.status.code(), Some(0), "{}", stderr(&made));
    assert!(stderr(&made).contains("W0806"), "{}", stderr(&made));
    let mut doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&plan).expect("plan")).expect("JSON");
    assert_eq!(doc["formed"][0]["subassembly"], "bridge_group_1", "{doc}");
    assert_eq!(doc["formed"][0]["parts"], serde_json::json!(["deck", "under"]), "{doc}");
    let placed: Vec<&str> =
        doc["actions"].as_array().expect("actions").iter().filter_map(|a| a["part"].as_str()).collect();
    assert_eq!(placed, ["west", "east", "bridge_group_1.under", "bridge_group_1.deck", "bridge_group_1"]);
    for command in ["verify", "render"] {
        let args: Vec<&str> = match command {
            "verify" => vec!["verify", file, plan_path],
            _ => vec!["render", file, "--plan", plan_path, "-o", "/dev/null"],
        };
        let out = asmc(&args);
        assert_eq!(out.status.code(), Some(0), "{command}: {}", stderr(&out));
    }
    // Without the record, the file has no `bridge_group_1`: the plan is refused.
    doc["formed"] = serde_json::json!([]);
    std::fs::write(&plan, doc.to_string()).expect("write");
    let out = asmc(&["verify", file, plan_path]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert!(stderr(&out).contains("names no assembly of this file: `bridge_group_1`"), "{}", stderr(&out));
    // A record naming a part the file lacks is refused by name.
    doc["formed"] = serde_json::json!([{
        "assembly": "bridge", "subassembly": "bridge_group_1", "parts": ["deck", "nope"],
        "pose": {"position": [0.0, 0.0, 0.0064], "quaternion": [0.0, 0.0, 0.0, 1.0]}
    }]);
    std::fs::write(&plan, doc.to_string()).expect("write");
    let out = asmc(&["verify", file, plan_path]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert!(stderr(&out).contains("places no `nope`"), "{}", stderr(&out));
}

#[test]
fn the_objective_order_decides_between_fallbacks_and_cost() {
    // The press is a fallback but cheaper than the pinch: minimising fallbacks first
    // pinches both bricks, minimising cost first presses both.
    let source = |objective: &str| {
        format!(
            "use std::robots::kr5_sixx\nuse std::tools::{{pg70, press}}\n\n\
             grasp dear_pinch: pinch(x) {{\n    tool pg70\n    cost 5\n}}\n\n\
             grasp cheap_press: top {{\n    tool press\n    cost 1\n    fallback\n}}\n\n\
             cell c {{\n    robot kr5_sixx at (0, 0, 0)\n    grasps dear_pinch, cheap_press\n    feeder at (250 mm, -300 mm, 0)\n}}\n\n\
             use std::lego::brick_2x4\n\n\
             assembly pair in c at (450 mm, 0, 0) {{\n    grid (1 stud, 1 stud, 1 plate)\n    step {{\n        a: brick_2x4 at (-3, 0) level 0\n        b: brick_2x4 at (3, 0) level 0\n    }}\n}}\n\n\
             plan {{\n    objective {objective}\n}}\n"
        )
    };
    let dir = tempfile::tempdir().expect("tempdir");
    let mut grasps = Vec::new();
    for objective in ["fallbacks, cost", "cost, fallbacks"] {
        let file = dir.path().join("pair.asm");
        std::fs::write(&file, source(objective)).expect("write");
        let out = asmc(&["compile", file.to_str().expect("utf-8")]);
        assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
        let doc: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
        let used: Vec<String> = doc["actions"]
            .as_array()
            .expect("actions")
            .iter()
            .map(|a| a["grasp"].as_str().expect("grasp").to_string())
            .collect();
        grasps.push(used);
    }
    assert_eq!(grasps[0], ["dear_pinch", "dear_pinch"]);
    assert_eq!(grasps[1], ["cheap_press", "cheap_press"]);
}

#[test]
fn the_summary_line_counts_in_words_that_agree() {
    // One brick, pressed in from the top (the only grasp, a fallback): "1 action, 1
    // fallback grasp", not "1 actions, 1 fallback grasps".
    let dir = tempfile::tempdir().expect("temp dir");
    let file = dir.path().join("one.asm");
    std::fs::write(
        &file,
        "use std::lego::brick_2x4\nuse std::grasps::top\nuse std::robots::kr5_sixx\n\
         cell bench {\n    robot kr5_sixx at (0, 0, 0)\n    grasps top\n    feeder at (250 mm, -300 mm, 0)\n}\n\
         assembly one in bench at (420 mm, 0, 0) {\n    step {\n        a: brick_2x4 at (0, 0, 0)\n    }\n}\n",
    )
    .expect("write");
    let plan = dir.path().join("one.json");
    let out = asmc(&["compile", "--no-motion", file.to_str().expect("utf-8"), "-o", plan.to_str().expect("utf-8")]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(stderr(&out).contains("planned 1 action, 1 fallback grasp ("), "{}", stderr(&out));
    let verified = asmc(&["verify", file.to_str().expect("utf-8"), plan.to_str().expect("utf-8")]);
    assert_eq!(verified.status.code(), Some(0), "{}", stderr(&verified));
    assert!(stderr(&verified).ends_with("the plan is valid (1 action)\n"), "{}", stderr(&verified));
}

#[test]
fn a_plan_built_tilted_verifies_when_read_back() {
    // The blade's pin is at a slant: only the second pass's tilted view builds it, and
    // `verify` reading the plan file sets that view up again.
    let dir = tempfile::tempdir().expect("tempdir");
    let plan = dir.path().join("rotor.json");
    let plan_path = plan.to_str().expect("utf-8");
    let input = "tests/ui/slanted_joint.asm";
    let out = asmc(&["compile", input, "--no-motion", "-o", plan_path]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let doc: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&plan).expect("plan")).expect("JSON");
    let blade = doc["actions"].as_array().expect("actions").iter().find(|a| a["part"] == "blade_1").expect("blade");
    assert_eq!(blade["orientation"], "(0.8660, 0.0000, 0.5000) up");
    let out = asmc(&["verify", input, plan_path]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let out =
        asmc(&["render", input, "--plan", plan_path, "-o", dir.path().join("rotor.svg").to_str().expect("utf-8")]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
}

#[test]
fn an_import_with_errors_writes_nothing_unless_partial() {
    let dir = tempfile::tempdir().expect("tempdir");
    let model = dir.path().join("broken.ldr");
    // A brick std::lego has, then twice a part that no library here has.
    std::fs::write(
        &model,
        "0 Name: broken.ldr\n1 4 0 0 0 1 0 0 0 1 0 0 0 1 3001.dat\n0 STEP\n\
         1 4 0 -24 0 1 0 0 0 1 0 0 0 1 99999.dat\n1 4 0 -48 0 1 0 0 0 1 0 0 0 1 99999.dat\n",
    )
    .expect("write");
    let written = dir.path().join("broken.asm");
    let import = |args: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_asmc"))
            .arg("import")
            .args(args)
            .arg(&model)
            .current_dir(dir.path())
            .env("NO_COLOR", "1")
            .env_remove("LDRAWDIR")
            .output()
            .expect("asmc runs")
    };
    let to_file = import(&["-o", "broken.asm"]);
    assert_eq!(to_file.status.code(), Some(1), "{}", stderr(&to_file));
    assert!(stderr(&to_file).contains("E0902") && stderr(&to_file).contains("--partial"), "{}", stderr(&to_file));
    let summary = format!("error: could not import `{}` due to 1 previous error\n", model.display());
    assert!(stderr(&to_file).contains(&summary), "{}", stderr(&to_file));
    assert!(!written.exists(), "an import with errors wrote {}", written.display());
    let to_stdout = import(&[]);
    assert_eq!(to_stdout.status.code(), Some(1));
    assert!(to_stdout.stdout.is_empty(), "{}", String::from_utf8_lossy(&to_stdout.stdout));

    let partial = import(&["--partial", "-o", "broken.asm"]);
    assert_eq!(partial.status.code(), Some(1), "{}", stderr(&partial));
    let text = std::fs::read_to_string(&written).expect("--partial writes the file");
    let head: Vec<&str> = text.lines().take_while(|l| l.starts_with("//")).collect();
    assert!(head[0].contains("--partial"), "{text}");
    assert!(head.iter().any(|l| l.ends_with("broken.ldr, lines 4, 5: LDraw part `99999` not found (E0902)")), "{text}");
    // What it has is sound: the brick, without the parts that could not be read.
    assert!(text.contains("brick_2x4"), "{text}");
    assert!(text.lines().filter(|l| !l.starts_with("//")).all(|l| !l.contains("99999")), "{text}");
    let checked = asmc(&["check", "--front-end", written.to_str().expect("utf-8")]);
    assert_eq!(checked.status.code(), Some(0), "{}", stderr(&checked));
}

#[test]
fn timings_are_written_for_the_stages_a_failed_compile_ran() {
    let dir = tempfile::tempdir().expect("tempdir");
    let timings = |input: &str| {
        let file = dir.path().join("timings.json");
        let _ = std::fs::remove_file(&file);
        let out = asmc(&["compile", "--no-motion", input, "--timings", file.to_str().expect("utf-8")]);
        assert_eq!(out.status.code(), Some(1), "{input}: {}", stderr(&out));
        let text = std::fs::read_to_string(&file).expect("the timings are written");
        let doc: serde_json::Value = serde_json::from_str(&text).expect("JSON");
        let mut stages: Vec<&str> = doc.as_object().expect("an object").keys().map(String::as_str).collect();
        stages.sort_unstable();
        assert!(doc["total"].as_f64().expect("seconds") >= doc["check"].as_f64().expect("seconds"), "{text}");
        stages.into_iter().map(str::to_string).collect::<Vec<_>>()
    };
    // The front end fails: nothing after it ran.
    assert_eq!(timings("tests/ui/unknown_unit.asm"), ["check", "total"]);
    // Sequencing fails: every stage up to it ran.
    assert_eq!(timings("tests/ui/infeasible_boxed_in.asm"), ["check", "robot", "sequence", "total"]);
}

/// The lines of standard error that are no part of a rendered diagnostic: the summary.
fn summaries(output: &Output) -> Vec<String> {
    stderr(output)
        .lines()
        .filter(|l| l.starts_with("error: ") || l.starts_with("warning: "))
        .map(str::to_string)
        .collect()
}

#[test]
fn each_command_ends_with_the_summary_cargo_would_print() {
    // One per file, with the errors and the warnings it had, or its warnings alone.
    let out =
        asmc(&["check", "tests/ui/tool_palm_into_part.asm", "tests/ui/ldraw_light_source.mpd", "examples/tower.asm"]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert_eq!(
        summaries(&out),
        [
            "error: could not check `tests/ui/tool_palm_into_part.asm` due to 1 previous error; 1 warning emitted",
            "warning: `tests/ui/ldraw_light_source.mpd` generated 2 warnings",
        ]
    );
    let broken = "tests/ui/unknown_unit.asm";
    let dir = tempfile::tempdir().expect("tempdir");
    let svg = dir.path().join("out.svg");
    for (args, failed) in [
        (vec!["compile", "--no-motion", broken], "compile"),
        (vec!["compile", "--emit", "model", broken], "compile"),
        (vec!["graph", broken], "build the graph of"),
        (vec!["render", broken, "-o", svg.to_str().expect("utf-8")], "render"),
    ] {
        let out = asmc(&args);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {}", stderr(&out));
        assert_eq!(
            summaries(&out),
            [format!("error: could not {failed} `{broken}` due to 6 previous errors")],
            "{args:?}"
        );
    }
    let plan = dir.path().join("plan.json");
    let plan = plan.to_str().expect("utf-8");
    assert_eq!(asmc(&["compile", "--no-motion", "examples/tower.asm", "-o", plan]).status.code(), Some(0));
    let out = asmc(&["verify", broken, plan]);
    assert_eq!(summaries(&out), [format!("error: could not verify `{plan}` due to 6 previous errors")]);
    // Tools read JSON, one diagnostic a line, and nothing else.
    let out = asmc(&["check", "--message-format", "json", broken]);
    assert_eq!(out.status.code(), Some(1));
    assert!(out.stderr.is_empty(), "{}", stderr(&out));
}
