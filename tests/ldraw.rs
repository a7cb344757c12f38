//! End-to-end tests on real LDraw models. They read `../shared/data/ldraw` (models) and
//! `../shared/data/ldraw-parts` (the parts library) beside the project, and are skipped
//! where that folder is absent (a user's own clone); CI always has it.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use asmc::diag::{self, Code, Severity};
use asmc::driver::{self, Checked};
use asmc::model::{InstanceKind, Model, Sequencer};
use asmc::source::{Configured, FsWorld};

fn shared() -> Option<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/data");
    if dir.join("ldraw").is_dir() && dir.join("ldraw-parts").is_dir() {
        Some(dir)
    } else {
        eprintln!("skipped: ../shared/data is absent");
        None
    }
}

fn world(shared: &Path) -> Configured<FsWorld> {
    Configured {
        library: Some(shared.join("ldraw-parts")),
        shadow: Some(shared.join("ldraw-shadow")),
        ..Configured::new(FsWorld)
    }
}

/// The shared models: file, parts after flattening submodels, steps over the distinct
/// model files, and `None` if this robot and tool can build it, else the error it gets
/// (see `ferrari_...` below). The tractor's axles hang from the chassis by the studs of
/// their wheel holders (4600): their joints go up, which the tool, coming from above,
/// cannot make, so the workbench's station turns the tractor over for them
/// (`the_tractor_is_turned_over_for_its_axles`).
const MODELS: &[(&str, usize, usize, Option<Code>)] = &[
    ("ldraw_sample_pyramid.ldr", 13, 4, None),
    ("omr_4017-1_sea_helicopter.ldr", 13, 1, None),
    ("omr_4096_micro_wheels_qb_formula1.mpd", 22, 7, None),
    ("omr_40191_ferrari_f12_berlinetta.mpd", 44, 19, None),
    ("cbots_tractor.mpd", 20, 15, None),
];

fn rendered(checked: &Checked) -> String {
    checked.diagnostics.iter().map(|d| diag::render_human(d, &checked.program.sources, false)).collect()
}

fn check(shared: &Path, path: &Path, text: String) -> Checked {
    let mut checked = driver::check_text(&world(shared), path, text);
    let extra = driver::select_root(&mut checked, None);
    assert!(extra.is_none(), "{}: no root", path.display());
    assert!(!checked.has_errors(), "{} does not check:\n{}", path.display(), rendered(&checked));
    checked
}

fn check_model(shared: &Path, name: &str) -> Checked {
    let path = shared.join("ldraw").join(name);
    let bytes = std::fs::read(&path).expect("model");
    check(shared, &path, String::from_utf8_lossy(&bytes).into_owned())
}

/// Parts of the root after flattening its subassemblies (one placed twice counts twice).
fn flat_parts(model: &Model, id: asmc::model::AssemblyId) -> usize {
    model
        .assembly(id)
        .instances
        .iter()
        .map(|i| match i.kind {
            InstanceKind::Part(_) => 1,
            InstanceKind::Subassembly(s) => flat_parts(model, s),
        })
        .sum()
}

/// Steps over the distinct assemblies the root uses.
fn distinct_steps(model: &Model, id: asmc::model::AssemblyId, seen: &mut Vec<asmc::model::AssemblyId>) -> usize {
    if seen.contains(&id) {
        return 0;
    }
    seen.push(id);
    let assembly = model.assembly(id);
    let mut steps = assembly.steps.len();
    for i in &assembly.instances {
        if let InstanceKind::Subassembly(s) = i.kind {
            steps += distinct_steps(model, s, seen);
        }
    }
    steps
}

/// Each action's part, grasp and fallback, in order.
fn actions(checked: &mut Checked, shared: &Path, sequencer: Sequencer) -> Result<Vec<String>, Vec<Code>> {
    let planned = driver::plan(&world(shared), checked, Some(sequencer));
    let Some(planned) = planned else {
        return Err(checked.diagnostics.iter().filter(|d| d.severity() == Severity::Error).map(|d| d.code).collect());
    };
    let model = &checked.model;
    let doc = asmc::emit::plan_doc::plan_doc(
        model,
        &planned.analyzed.geometry,
        &planned.sequence,
        &checked.program.sources,
        "m",
    );
    let problems = asmc::emit::plan_doc::verify_doc(model, &planned.analyzed.geometry, &doc);
    assert!(problems.is_empty(), "the plan as written fails the verifier: {:?}", problems[0].message);
    Ok(doc
        .actions
        .iter()
        .filter(|a| !a.is_turnover())
        .map(|a| format!("{} {} {}", a.part, a.grasp, a.fallback))
        .collect())
}

fn exact() -> Sequencer {
    Sequencer::Exact { time_budget: 60.0, node_budget: 10_000_000 }
}

#[test]
fn shared_models_have_their_parts_and_steps() {
    let Some(shared) = shared() else { return };
    for &(name, parts, steps, _) in MODELS {
        let checked = check_model(&shared, name);
        let root = checked.model.root.expect("root");
        assert_eq!(flat_parts(&checked.model, root), parts, "{name}: parts");
        assert_eq!(distinct_steps(&checked.model, root, &mut Vec::new()), steps, "{name}: steps");
    }
}

#[test]
fn shared_models_plan_and_verify_or_say_why_not() {
    let Some(shared) = shared() else { return };
    for &(name, parts, _, refusal) in MODELS {
        let mut checked = check_model(&shared, name);
        let outcome = actions(&mut checked, &shared, exact());
        let greedy = actions(&mut check_model(&shared, name), &shared, Sequencer::Greedy);
        match (&outcome, refusal) {
            (Ok(actions), None) => {
                // Every part once, plus one action per subassembly placement.
                let names: Vec<&str> = actions.iter().map(|a| a.split(' ').next().expect("a name")).collect();
                let placements = names.iter().filter(|n| names.iter().any(|m| m.starts_with(&format!("{n}.")))).count();
                assert_eq!(names.len() - placements, parts, "{name}: {actions:?}");
                let fallbacks = |a: &Vec<String>| a.iter().filter(|x| x.ends_with("true")).count();
                if let Ok(g) = &greedy {
                    assert!(fallbacks(actions) <= fallbacks(g), "{name}: exact uses more fallbacks than greedy");
                }
            }
            (Err(codes), Some(expected)) => assert!(codes.iter().all(|c| *c == expected), "{name}: {codes:?}"),
            (other, _) => panic!("{name}: expected {}, got {other:?}", refusal.map_or("a plan", |c| c.as_str())),
        }
    }
}

#[test]
fn imported_asm_checks_and_compiles_like_the_ldraw_file() {
    let Some(shared) = shared() else { return };
    let dir = tempfile::tempdir().expect("temp dir");
    for &(name, parts, steps, refusal) in MODELS {
        let direct = check_model(&shared, name);
        let derived = PathBuf::from(format!("{}.asm", shared.join("ldraw").join(name).display()));
        let id = direct.program.sources.find(&derived).expect("the LDraw file's .asm text");
        let text = direct.program.sources.get(id).text.to_string();
        let text = asmc::format::format_source(&text).expect("the import is well formed");
        let path = dir.path().join(name).with_extension("asm");
        std::fs::write(&path, &text).expect("write");
        let mut imported = check(&shared, &path, text);
        let root = imported.model.root.expect("root");
        assert_eq!(flat_parts(&imported.model, root), parts, "{name}: parts of the import");
        assert_eq!(distinct_steps(&imported.model, root, &mut Vec::new()), steps, "{name}: steps of the import");
        let mut direct = direct;
        let from_ldraw = actions(&mut direct, &shared, exact());
        let from_asm = actions(&mut imported, &shared, exact());
        assert_eq!(from_ldraw.is_ok(), refusal.is_none(), "{name}");
        assert_eq!(from_ldraw, from_asm, "{name}: the import plans differently");
    }
}

#[test]
fn an_asm_file_places_an_ldraw_model_in_its_own_cell() {
    let Some(shared) = shared() else { return };
    let dir = tempfile::tempdir().expect("temp dir");
    let model = shared.join("ldraw/omr_4096_micro_wheels_qb_formula1.mpd");
    let text = format!(
        "use ldraw \"{}\" as f1\nuse std::robots::kr5_sixx\nuse std::grasps::{{pinch_x, pinch_y, top}}\n\n\
         cell bench {{\n    robot kr5_sixx at (0, 0, 0)\n    grasps pinch_x, pinch_y, top\n    feeder at (0, -400 mm, 0)\n}}\n\n\
         assembly build: f1 in bench at (350 mm, 100 mm, 0)\n",
        model.display()
    );
    let path = dir.path().join("f1.asm");
    std::fs::write(&path, &text).expect("write");
    let mut checked = check(&shared, &path, text);
    let plan = actions(&mut checked, &shared, exact()).expect("the car plans in this cell");
    assert_eq!(plan.iter().filter(|a| a.starts_with("m4096_qb_formula1_1 ")).count(), 1, "{plan:?}");
    let root = checked.model.root.expect("root");
    assert_eq!(checked.model.assembly(root).name, "build");
}

#[test]
fn the_tractor_is_turned_over_for_its_axles() {
    let Some(shared) = shared() else { return };
    let mut checked = check_model(&shared, "cbots_tractor.mpd");
    let planned = driver::plan(&world(&shared), &mut checked, Some(exact())).expect("plans");
    let root = checked.model.root.expect("root");
    let assembly = checked.model.assembly(root);
    let built = planned.sequence.get(root).expect("the root's actions");
    let ways: Vec<(&str, String)> =
        built.actions.iter().map(|a| (assembly.instances[a.instance].name.as_str(), a.orientation.name())).collect();
    // The tractor once, and its chassis and both axles, each built upright, once each at
    // the station so that they go in upside down.
    assert_eq!(planned.sequence.turnovers, 4, "{ways:?}");
    let turned: Vec<&str> = built
        .actions
        .iter()
        .filter(|a| a.picked == Some(asmc::geometry::Orientation::ZDown))
        .map(|a| assembly.instances[a.instance].name.as_str())
        .collect();
    assert_eq!(turned, ["chassis_1", "rear_axle_1", "front_axle_1"], "{ways:?}");
    assert_eq!(ways[0].0, "chassis_1", "{ways:?}");
    for axle in ["rear_axle_1", "front_axle_1"] {
        assert!(
            ways[1..3].contains(&(axle, "-z up".to_string())),
            "the axles go in upside down, onto the chassis: {ways:?}"
        );
    }
    assert!(ways[3..].iter().all(|(_, way)| *way == "+z up"), "the rest upright: {ways:?}");
}

#[test]
fn plan_sources_point_at_ldraw_lines_through_submodels() {
    let Some(shared) = shared() else { return };
    let mut checked = check_model(&shared, "omr_4096_micro_wheels_qb_formula1.mpd");
    let planned = driver::plan(&world(&shared), &mut checked, Some(exact())).expect("plans");
    let doc = asmc::emit::plan_doc::plan_doc(
        &checked.model,
        &planned.analyzed.geometry,
        &planned.sequence,
        &checked.program.sources,
        "tractor",
    );
    let text = std::fs::read_to_string(shared.join("ldraw/omr_4096_micro_wheels_qb_formula1.mpd")).expect("model");
    let lines: Vec<&str> = text.lines().collect();
    for action in &doc.actions {
        assert!(action.source.file.ends_with("omr_4096_micro_wheels_qb_formula1.mpd"), "{}", action.source.file);
        let line = lines[action.source.line - 1];
        assert!(line.starts_with("1 "), "{}: line {} is `{line}`", action.part, action.source.line);
        let depth = action.part.matches('.').count();
        assert_eq!(action.source.via.len(), depth, "{}", action.part);
        for via in &action.source.via {
            assert!(lines[via.line - 1].trim_end().to_lowercase().ends_with(".ldr"), "via line {}", via.line);
        }
    }
}

#[test]
fn ferrari_plates_clipped_under_the_base_go_in_upside_down() {
    // Its second step clips a 1x4 plate under the car base (10039), its studs up into the
    // base's hollow underside: upright it would go in through the base, so the car is
    // turned over and the plate lowered into the hollow, which the base's solid body (its
    // boxes, not its bounding box) leaves free for the plate and the fingers.
    let Some(shared) = shared() else { return };
    let mut checked = check_model(&shared, "omr_40191_ferrari_f12_berlinetta.mpd");
    let planned = driver::plan(&world(&shared), &mut checked, Some(exact())).expect("plans");
    let car = checked.model.assemblies.iter().position(|a| a.name == "m40191_ferrari_f12_berlinetta").expect("the car");
    let car = asmc::model::AssemblyId(car as u32);
    let assembly = checked.model.assembly(car);
    let built = planned.sequence.get(car).expect("the car's actions");
    let ways: Vec<(&str, String)> =
        built.actions.iter().map(|a| (assembly.instances[a.instance].name.as_str(), a.orientation.name())).collect();
    let base = ways.iter().position(|(n, _)| *n == "ldraw_10039_1").expect("the base");
    let plate = ways.iter().position(|(n, _)| *n == "plate_1x4_1").expect("the plate");
    assert!(base < plate, "{ways:?}");
    assert_ne!(ways[plate].1, "+z up", "the plate goes in with the car turned over: {ways:?}");
    assert!(planned.sequence.turnovers >= 1, "{ways:?}");
}

#[test]
fn cli_compiles_and_verifies_an_mpd_file() {
    let Some(shared) = shared() else { return };
    let dir = tempfile::tempdir().expect("temp dir");
    let model = shared.join("ldraw/omr_4096_micro_wheels_qb_formula1.mpd");
    let library = shared.join("ldraw-parts");
    let plan = dir.path().join("plan.json");
    let asmc = env!("CARGO_BIN_EXE_asmc");
    let status = Command::new(asmc)
        .args(["compile", "--no-motion", "--ldraw-library"])
        .arg(&library)
        .arg(&model)
        .arg("-o")
        .arg(&plan)
        .env_remove("LDRAWDIR")
        .output()
        .expect("runs");
    assert!(status.status.success(), "{}", String::from_utf8_lossy(&status.stderr));
    let verified = Command::new(asmc)
        .args(["verify", "--ldraw-library"])
        .arg(&library)
        .arg(&model)
        .arg(&plan)
        .env_remove("LDRAWDIR")
        .output()
        .expect("runs");
    assert!(verified.status.success(), "{}", String::from_utf8_lossy(&verified.stderr));
    let imported = dir.path().join("f1.asm");
    let import = Command::new(asmc)
        .arg("import")
        .arg(&model)
        .arg("-o")
        .arg(&imported)
        .env("LDRAWDIR", &library)
        .output()
        .expect("runs");
    assert!(import.status.success(), "{}", String::from_utf8_lossy(&import.stderr));
    let text = std::fs::read_to_string(&imported).expect("written");
    assert!(text.contains("assembly m4096_main in workbench at (400 mm, 0, 0)"), "{text}");
    // Without a library the parts std::lego lacks are reported by number and line.
    let bare = Command::new(asmc).arg("check").arg(&model).env_remove("LDRAWDIR").output().expect("runs");
    assert_eq!(bare.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&bare.stderr);
    assert!(stderr.contains("E0902") && stderr.contains("LDraw part `4600` not found"), "{stderr}");
}

/// `asmc` with the shared parts and shadow libraries, whatever the environment says.
fn asmc_with_libraries(shared: &Path) -> Command {
    let mut command = Command::new(env!("CARGO_BIN_EXE_asmc"));
    command
        .arg("--ldraw-library")
        .arg(shared.join("ldraw-parts"))
        .arg("--ldraw-shadow")
        .arg(shared.join("ldraw-shadow"))
        .env_remove("LDRAWDIR")
        .env_remove("LDRAW_SHADOW")
        .env("NO_COLOR", "1");
    command
}

fn succeeds(output: std::process::Output) -> String {
    let stderr = String::from_utf8_lossy(&output.stderr).into_owned();
    assert!(output.status.success(), "{stderr}");
    stderr
}

#[test]
fn ldraw_instructions_place_a_subassembly_asmc_formed_by_a_file_of_its_own() {
    // The androbot's upper torso: a tile the tool cannot reach inside the shell it rests
    // in is joined to the shell first (W0806), as `torsoup_group_1`.
    let Some(shared) = shared() else { return };
    let dir = tempfile::tempdir().expect("temp dir");
    let model = shared.join("ldraw-dev/moc_horvath_androbot_mech_new.mpd");
    let out = dir.path().join("androbot.mpd");
    let stderr = succeeds(
        asmc_with_libraries(&shared)
            .args(["compile", "--no-motion", "--emit", "ldraw"])
            .arg(&model)
            .arg("-o")
            .arg(&out)
            .output()
            .expect("runs"),
    );
    assert!(stderr.contains("W0806") && stderr.contains("torsoup_group_1"), "{stderr}");
    let text = std::fs::read_to_string(&out).expect("instructions");
    let sections: Vec<&str> = text.lines().filter_map(|l| l.strip_prefix("0 FILE ")).collect();
    let mut distinct = sections.clone();
    distinct.sort_unstable();
    distinct.dedup();
    assert_eq!(distinct.len(), sections.len(), "each file once: {sections:?}");
    assert!(sections.contains(&"torsoup_group_1.ldr"), "{sections:?}");
    let placing = text.lines().filter(|l| l.starts_with("1 ") && l.ends_with(" torsoup_group_1.ldr")).count();
    assert_eq!(placing, 1, "one line places the formed subassembly");
    // Every part where the model has it.
    let source = String::from_utf8_lossy(&std::fs::read(&model).expect("model")).into_owned();
    assert_eq!(common::ldraw_parts(&text), common::ldraw_parts(&source));
}

#[test]
fn ldraw_instructions_keep_the_models_lines_in_the_plans_order() {
    // The tractor has submodels in submodels, one built twice, and turnovers of its own and
    // of the submodels it places.
    let Some(shared) = shared() else { return };
    let dir = tempfile::tempdir().expect("temp dir");
    let model = shared.join("ldraw/cbots_tractor.mpd");
    let (plan, out) = (dir.path().join("plan.json"), dir.path().join("tractor.mpd"));
    let compile = |emit: &str, input: &Path, output: &Path| {
        succeeds(
            asmc_with_libraries(&shared)
                .args(["compile", "--no-motion", "--emit", emit])
                .arg(input)
                .arg("-o")
                .arg(output)
                .output()
                .expect("runs"),
        )
    };
    compile("plan", &model, &plan);
    compile("ldraw", &model, &out);
    let doc: asmc::emit::plan_doc::PlanDoc =
        serde_json::from_str(&std::fs::read_to_string(&plan).expect("plan")).expect("a plan");
    let source = String::from_utf8_lossy(&std::fs::read(&model).expect("model")).into_owned();
    let text = std::fs::read_to_string(&out).expect("instructions");
    // Every part as the source places it: its file, colour, matrix and position.
    let parts = common::ldraw_parts(&text);
    assert_eq!(parts.len(), 20);
    assert_eq!(parts, common::ldraw_parts(&source));
    // One step per action: each of the plan's actions is named once, a submodel's steps
    // name each copy's, and every section goes in the plan's order.
    let steps = common::ldraw_steps(&text);
    let mut named: Vec<usize> = steps.iter().flat_map(|s| s.actions.iter().copied()).collect();
    named.sort_unstable();
    assert_eq!(named, (0..doc.actions.len()).collect::<Vec<_>>());
    let terminators = text.lines().filter(|l| *l == "0 STEP" || l.starts_with("0 ROTSTEP")).count();
    assert_eq!(terminators, steps.len());
    let sections: Vec<&str> = text.lines().filter_map(|l| l.strip_prefix("0 FILE ")).collect();
    assert_eq!(
        sections,
        [
            "full_assembly.ldr",
            "chassis.ldr",
            "rear_axle.ldr",
            "rear_wheel_and_tire.ldr",
            "front_axle.ldr",
            "front_wheel_and_tire.ldr"
        ]
    );
    for section in &sections {
        let firsts: Vec<usize> = steps.iter().filter(|s| s.section == *section).map(|s| s.actions[0]).collect();
        assert!(firsts.windows(2).all(|w| w[0] < w[1]), "{section}: {firsts:?}");
    }
    let wheel: Vec<&Vec<usize>> =
        steps.iter().filter(|s| s.section == "rear_wheel_and_tire.ldr").map(|s| &s.actions).collect();
    assert_eq!(wheel, [&vec![8, 11], &vec![9, 12]], "the rear wheel is built twice");
    for step in &steps {
        let action = &doc.actions[step.actions[0]];
        let source_line = source.lines().nth(action.source.line - 1).expect("the action's line").trim();
        match (action.kind.as_str(), action.part.is_empty()) {
            // A placement is its own line of the source, in the section of its assembly.
            ("part" | "subassembly", _) => assert_eq!(step.lines, [source_line], "action {}", action.index),
            // The tractor itself turned over: the view turns with it, back to the usual
            // view when it is upright again.
            ("turn_over", true) => {
                assert!(step.lines.is_empty());
                let expected = if action.orientation == "+z up" { "0 ROTSTEP END" } else { "0 ROTSTEP 180 0 0 REL" };
                assert_eq!(step.end, expected, "action {}", action.index);
            }
            // A submodel turned before it is placed: a step of its parent, whose view stays.
            (kind, named) => {
                assert_eq!((kind, named), ("turn_over", false));
                assert_eq!((step.lines.len(), step.end.as_str()), (0, "0 STEP"), "action {}", action.index);
            }
        }
    }
    // The tractor is built upside down first: the step placing the chassis shows it so.
    let chassis = steps.iter().find(|s| s.lines.iter().any(|l| l.ends_with(" chassis.ldr"))).expect("the chassis");
    assert_eq!(chassis.end, "0 ROTSTEP 180 0 0 REL");
    // asmc reads the instructions cleanly, and builds the same parts from them.
    let check = succeeds(asmc_with_libraries(&shared).arg("check").arg(&out).output().expect("runs"));
    assert_eq!(check, "");
    let again = dir.path().join("again.mpd");
    compile("ldraw", &out, &again);
    let again = std::fs::read_to_string(&again).expect("instructions");
    assert_eq!(common::ldraw_parts(&again), parts);
    assert_eq!(common::ldraw_steps(&again).len(), steps.len());
    // Imported as `.asm`, its parts are written from their poses, in the LDraw parts' own
    // frames: the same matrices and positions, the model moved as a whole.
    let imported = dir.path().join("tractor.asm");
    succeeds(asmc_with_libraries(&shared).arg("import").arg(&model).arg("-o").arg(&imported).output().expect("runs"));
    let from_asm = dir.path().join("from_asm.mpd");
    compile("ldraw", &imported, &from_asm);
    let placements = |parts: Vec<common::LdrawPart>| {
        let mut numbers: Vec<[i64; 12]> = parts.into_iter().map(|(_, _, numbers)| numbers).collect();
        let corner: Vec<i64> = (9..12).map(|k| numbers.iter().map(|n| n[k]).min().unwrap_or(0)).collect();
        for n in &mut numbers {
            for k in 0..3 {
                n[9 + k] -= corner[k];
            }
        }
        numbers.sort_unstable();
        numbers
    };
    let written = common::ldraw_parts(&std::fs::read_to_string(&from_asm).expect("instructions"));
    assert_eq!(placements(written), placements(parts));
}

#[test]
fn ldraw_instructions_give_a_mirrored_submodel_its_own_build() {
    // A tower placed as itself and mirrored is two assemblies built apart: the file keeps
    // its name and its lines, and the mirrored build is a section of its own with the
    // same lines, which the mirrored placement names.
    let dir = tempfile::tempdir().expect("temp dir");
    let model = dir.path().join("two.mpd");
    let source = "0 FILE main.ldr\n0 Two towers\n1 4 0 0 0 1 0 0 0 1 0 0 0 1 3958.dat\n0 STEP\n\
         1 1 -40 -24 10 1 0 0 0 1 0 0 0 1 tower.ldr\n1 2 40 -24 10 -1 0 0 0 1 0 0 0 1 tower.ldr\n0 STEP\n\
         0 FILE tower.ldr\n0 Tower\n1 16 0 0 0 1 0 0 0 1 0 0 0 1 3004.dat\n0 STEP\n1 14 10 -24 0 1 0 0 0 1 0 0 0 1 3005.dat\n";
    std::fs::write(&model, source).expect("write");
    let out = dir.path().join("out.mpd");
    let asmc = || {
        let mut command = Command::new(env!("CARGO_BIN_EXE_asmc"));
        command.env_remove("LDRAWDIR").env_remove("LDRAW_SHADOW");
        command
    };
    let run = |input: &Path, output: &Path| {
        succeeds(
            asmc()
                .args(["compile", "--no-motion", "--emit", "ldraw"])
                .arg(input)
                .arg("-o")
                .arg(output)
                .output()
                .expect("runs"),
        )
    };
    run(&model, &out);
    let text = std::fs::read_to_string(&out).expect("instructions");
    assert_eq!(common::ldraw_parts(&text), common::ldraw_parts(source));
    let sections: Vec<&str> = text.lines().filter_map(|l| l.strip_prefix("0 FILE ")).collect();
    assert_eq!(sections, ["main.ldr", "tower.ldr", "tower_mirrored.ldr"]);
    assert!(text.contains("\n1 1 -40 -24 10 1 0 0 0 1 0 0 0 1 tower.ldr\n"), "{text}");
    assert!(text.contains("\n1 2 40 -24 10 -1 0 0 0 1 0 0 0 1 tower_mirrored.ldr\n"), "{text}");
    let steps = common::ldraw_steps(&text);
    assert_eq!(steps.len(), 7, "a plate, two towers of two bricks, and their placements");
    for tower in ["tower.ldr", "tower_mirrored.ldr"] {
        let lines: Vec<&str> =
            steps.iter().filter(|s| s.section == tower).flat_map(|s| s.lines.iter().map(String::as_str)).collect();
        assert_eq!(
            lines,
            ["1 16 0 0 0 1 0 0 0 1 0 0 0 1 3004.dat", "1 14 10 -24 0 1 0 0 0 1 0 0 0 1 3005.dat"],
            "{tower}"
        );
    }
    // An `.asm` assembly that places the LDraw tower as a subassembly writes its line from
    // its pose, and the tower's section as the file: the bricks land where the model has them.
    let pair = dir.path().join("pair.asm");
    let pair_text = "use ldraw \"two.mpd\"::tower\nuse std::lego::plate_6x6\nuse std::cells::workbench\n\n\
         assembly pair in workbench at (400 mm, 0, 0) {\n    step {\n        base: plate_6x6 at (0, 0, 0)\n    }\n    step {\n\
         left: tower at (-16 mm, 4 mm, 3.2 mm)\n        right: tower at (16 mm, -4 mm, 3.2 mm) rot 180 deg\n    }\n}\n";
    std::fs::write(&pair, pair_text).expect("write");
    let pair_out = dir.path().join("pair.mpd");
    run(&pair, &pair_out);
    let written = std::fs::read_to_string(&pair_out).expect("instructions");
    let sections: Vec<&str> = written.lines().filter_map(|l| l.strip_prefix("0 FILE ")).collect();
    assert_eq!(sections, ["pair.ldr", "tower.ldr"], "{written}");
    let placed = |checked: &Checked| {
        let mut out = Vec::new();
        common::flat_poses(&checked.model, checked.model.root.expect("root"), asmc::pose::Pose::identity(), &mut out);
        out
    };
    let world = FsWorld;
    let original = placed(&driver::check_text(&world, &pair, pair_text.to_string()));
    let read_back = placed(&driver::check_text(&world, &pair_out, written.clone()));
    assert_eq!(original.len(), 5);
    assert_eq!(common::same_up_to_a_shift(&original, &read_back), Ok(()), "{written}");
}

// ---------------------------------------------------------------------------------------
// Robustness: random LDraw documents (no ../shared needed)

mod random {
    use super::*;
    use proptest::prelude::*;

    /// No parts library, whatever the environment says: only std::lego parts resolve.
    struct NoLibrary;

    impl asmc::source::World for NoLibrary {
        fn read(&self, path: &Path) -> std::io::Result<String> {
            asmc::source::World::read(&FsWorld, path)
        }
        fn ldraw_library(&self) -> Option<PathBuf> {
            None
        }
    }

    const MATRICES: &[&str] = &[
        "1 0 0 0 1 0 0 0 1",
        "0 0 1 0 1 0 -1 0 0",
        "-1 0 0 0 1 0 0 0 -1",
        "-1 0 0 0 1 0 0 0 1",
        "1 0 0 0 0 0 0 0 1",
        "2 0 0 0 1 0 0 0 1",
        "0.7071 0 0.7071 0 1 0 -0.7071 0 0.7071",
    ];
    const TARGETS: &[&str] = &["3001.dat", "3003.dat", "3020.dat", "3005.dat", "sub0.ldr", "SUB1.LDR", "missing.dat"];

    fn line() -> impl Strategy<Value = String> {
        prop_oneof![
            4 => (0..TARGETS.len(), 0..MATRICES.len(), -3i32..4, -6i32..1, -3i32..4).prop_map(|(t, m, x, y, z)| {
                format!("1 4 {} {} {} {} {}", x * 20, y * 8, z * 20, MATRICES[m], TARGETS[t])
            }),
            1 => Just("0 STEP".to_string()),
            1 => Just("0 ROTSTEP 0 90 0 ABS".to_string()),
            1 => (0..3usize).prop_map(|k| format!("0 FILE sub{k}.ldr")),
            1 => Just("0 NOFILE".to_string()),
            1 => "[ -~]{0,40}",
            1 => prop::collection::vec(any::<u8>(), 0..12).prop_map(|b| String::from_utf8_lossy(&b).into_owned()),
            1 => (2..6u8, prop::collection::vec(-50i32..50, 0..13))
                .prop_map(|(k, v)| format!("{k} 16 {}", v.iter().map(|n| n.to_string()).collect::<Vec<_>>().join(" "))),
        ]
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 96, failure_persistence: None, ..ProptestConfig::default() })]

        #[test]
        fn random_documents_give_diagnostics_on_ldraw_lines_never_panics(
            lines in prop::collection::vec(line(), 0..24),
            crlf in any::<bool>(),
        ) {
            let text = lines.join(if crlf { "\r\n" } else { "\n" });
            let path = Path::new("random.mpd");
            let mut checked = driver::check_text(&NoLibrary, path, text.clone());
            let ldraw_file = checked.program.sources.find(path).expect("the LDraw text is a source");
            for d in &checked.diagnostics {
                for label in std::iter::once(&d.primary).chain(&d.secondary) {
                    let file = checked.program.sources.get(label.span.file);
                    prop_assert!(label.span.end as usize <= file.text.len() && label.span.start <= label.span.end);
                    let in_stdlib = file.path.starts_with(asmc::stdlib::ROOT);
                    // The `.asm` text made from the model never has an error of its own:
                    // everything points at the LDraw lines.
                    prop_assert!(
                        label.span.file == ldraw_file || in_stdlib,
                        "{} points into {}:\n{}\n{}", d.code.as_str(), file.path.display(), text, file.text
                    );
                }
            }
            if driver::select_root(&mut checked, None).is_none() && !checked.has_errors() {
                let _ = driver::plan(&NoLibrary, &mut checked, None);
            }
        }
    }
}

#[test]
fn convex_hulls_on_request() {
    let Some(shared) = shared() else { return };
    let world = Configured {
        library: Some(shared.join("ldraw-parts")),
        body: asmc::source::LdrawBody::Hull,
        ..Configured::new(FsWorld)
    };
    let path = shared.join("ldraw/omr_4017-1_sea_helicopter.ldr");
    let text = String::from_utf8_lossy(&std::fs::read(&path).expect("model")).into_owned();
    let mut checked = driver::check_text(&world, &path, text);
    assert!(driver::select_root(&mut checked, None).is_none() && !checked.has_errors(), "{}", rendered(&checked));
    let hulls = checked
        .model
        .part_types
        .iter()
        .filter(|p| p.body.iter().any(|s| matches!(s.shape, asmc::model::Shape::Hull { .. })))
        .count();
    assert!(hulls >= 5, "{hulls} parts have hulls");
    // A hull lies inside the bounding box the default gives the same part.
    let boxes = check_model(&shared, "omr_4017-1_sea_helicopter.ldr");
    for part in &checked.model.part_types {
        let Some(same) = boxes.model.part_types.iter().find(|p| p.name == part.name) else { continue };
        let (h, b) = (part.bounds, same.bounds);
        assert!((h.min - b.min).min() >= -1e-9 && (b.max - h.max).min() >= -1e-9, "{}: {h:?} outside {b:?}", part.name);
    }
    assert!(driver::plan(&world, &mut checked, Some(exact())).is_some(), "{}", rendered(&checked));
}

/// A packed MPD carries its parts flattened: `54200.dat` (a 1 x 1 cheese slope) without the
/// subpart the shadow library gives its socket. Its joints come from the library's copy,
/// so the slope on a bracket's side stud is held (built on the bracket's side), not E0702.
#[test]
fn a_packed_part_gets_its_joints_from_the_library_copy() {
    let Some(shared) = shared() else { return };
    let text = "0 FILE main.ldr\n0 main\n1 0 0 0 0 1 0 0 0 1 0 0 0 1 parts/3020.dat\n0 STEP\n\
                1 14 0 -8 0 -1 0 0 0 1 0 0 0 -1 parts/2436a.dat\n0 STEP\n\
                1 36 -30 2 14 0 0 1 -1 0 0 0 -1 0 parts/54200.dat\n0 STEP\n\
                0 FILE parts/54200.dat\n0 Slope Brick 31 1 x 1 x 0.667\n0 Name: 54200.dat\n\
                0 !LDRAW_ORG Part UPDATE 2004-01\n\
                4 16 -10 0 -10 10 0 -10 10 0 10 -10 0 10\n4 16 -10 -16 10 10 -16 10 10 0 10 -10 0 10\n\
                4 16 -10 -16 10 10 -16 10 10 0 -10 -10 0 -10\n";
    let path = Path::new("packed.mpd");
    let checked = check(&shared, path, text.to_string());
    let model = &checked.model;
    let slope = model.part_types.iter().find(|p| p.name.contains("54200")).expect("the slope's type");
    assert!(
        slope.connectors.iter().any(|c| c.kind == asmc::model::ConnectorKind::Socket),
        "the library's 54200 has a socket: {:?}",
        slope.connectors
    );
    let mut checked = checked;
    let planned = driver::plan(&world(&shared), &mut checked, Some(exact()));
    assert!(planned.is_some(), "{}", rendered(&checked));
}

#[test]
fn a_phase_never_walls_in_the_parts_left() {
    // The salt flats speeder's front is one step of 27 parts: two 1x8 plates and a 2x6
    // plate hang under the others, so they go in with the front turned over. Upright, the
    // most parts that go in first include some that block those plates' grasps once
    // turned: the phase is cut back before them, and the front builds. The whole car
    // builds too: its front and middle interlock upright and on the sides the joints
    // call for, and go in one after the other turned on their ends.
    let Some(shared) = shared() else { return };
    let path = shared.join("ldraw-dev/moc_horvath_salt_flats_speeder_new.mpd");
    let bytes = std::fs::read(&path).expect("model");
    let mut checked = check(&shared, &path, String::from_utf8_lossy(&bytes).into_owned());
    let planned = driver::plan(&world(&shared), &mut checked, Some(exact()));
    let planned = planned.unwrap_or_else(|| panic!("{}", rendered(&checked)));
    let model = &checked.model;
    let turned: Vec<_> = planned
        .sequence
        .assemblies
        .iter()
        .filter(|a| model.assembly(a.assembly).name == "front")
        .flat_map(|a| &a.actions)
        .filter(|a| a.orientation != asmc::geometry::Orientation::ZUp)
        .collect();
    assert!(!turned.is_empty(), "the front's hanging plates go in turned over");
}

#[test]
fn the_verifier_rejects_a_subassembly_turned_the_wrong_way() {
    // The tractor's plan turns its chassis upside down at the station before placing it;
    // a plan that turns it on its side instead is rejected, at the chassis.
    let Some(shared) = shared() else { return };
    let mut checked = check_model(&shared, "cbots_tractor.mpd");
    let planned = driver::plan(&world(&shared), &mut checked, Some(exact())).expect("plans");
    let as_planned = |change: &dyn Fn(&mut asmc::verify::PlannedAction, &str)| asmc::verify::PlanInput {
        assemblies: planned
            .sequence
            .assemblies
            .iter()
            .map(|plan| {
                let assembly = checked.model.assembly(plan.assembly);
                let actions = plan
                    .actions
                    .iter()
                    .map(|a| {
                        let mut planned: asmc::verify::PlannedAction = a.into();
                        change(&mut planned, &assembly.instances[a.instance].name);
                        planned
                    })
                    .collect();
                (plan.assembly, actions)
            })
            .collect(),
        relax_steps: false,
        crossings: Vec::new(),
    };
    let geometry = &planned.analyzed.geometry;
    assert!(asmc::verify::verify(&checked.model, geometry, &as_planned(&|_, _| {})).is_empty());
    let sideways = as_planned(&|a, name| {
        if name == "chassis_1" {
            a.picked = Some(asmc::geometry::Orientation::XUp);
        }
    });
    let messages: Vec<String> =
        asmc::verify::verify(&checked.model, geometry, &sideways).into_iter().map(|d| d.message).collect();
    assert_eq!(
        messages,
        ["`chassis_1` is turned on its side (+x up) before it is placed, but it goes in upside down"],
        "{messages:?}"
    );
    // Nor may the plan leave the turn out: the gripper would have to turn the chassis over.
    let unturned = as_planned(&|a, name| {
        if name == "chassis_1" {
            a.picked = None;
        }
    });
    let messages: Vec<String> =
        asmc::verify::verify(&checked.model, geometry, &unturned).into_iter().map(|d| d.message).collect();
    assert_eq!(
        messages,
        ["`chassis_1` is left upright by its build, but goes in upside down, and the plan does not turn it"],
        "{messages:?}"
    );
}

#[test]
fn the_plan_says_what_holds_each_part_and_the_verifier_checks_it() {
    // The tractor's plan, as written: the first plate stands on the fixture, the next joins
    // it by studs, the round brick rests on the chassis by contact (no joint asmc models).
    // A plan that claims a joint that is not there is rejected, at the part.
    use asmc::emit::plan_doc;
    let Some(shared) = shared() else { return };
    let mut checked = check_model(&shared, "cbots_tractor.mpd");
    let planned = driver::plan(&world(&shared), &mut checked, Some(exact())).expect("plans");
    let geometry = &planned.analyzed.geometry;
    let mut doc = plan_doc::plan_doc(&checked.model, geometry, &planned.sequence, &checked.program.sources, "t");
    assert!(plan_doc::verify_doc(&checked.model, geometry, &doc).is_empty());
    let held = |doc: &plan_doc::PlanDoc, part: &str| {
        doc.actions
            .iter()
            .find(|a| a.part == part)
            .and_then(|a| a.held_by.as_ref())
            .map(|h| (h.fixture, h.joints.clone(), h.contact.clone()))
    };
    assert_eq!(held(&doc, "chassis_1.plate_2x3_1"), Some((true, vec![], vec![])));
    assert_eq!(held(&doc, "chassis_1.plate_2x3_2"), Some((false, vec!["chassis_1.plate_2x3_1".to_string()], vec![])));
    assert_eq!(held(&doc, "ldraw_3062b_1"), Some((false, vec![], vec!["chassis_1".to_string()])));
    assert_eq!(doc.stats.as_ref().map(|s| s.held_by_contact), Some(1));
    let brick = doc.actions.iter_mut().find(|a| a.part == "chassis_1.brick_1x2_1").expect("placed");
    brick.held_by.as_mut().expect("said").joints.push("chassis_1.plate_2x3_1".to_string());
    let messages: Vec<String> =
        plan_doc::verify_doc(&checked.model, geometry, &doc).into_iter().map(|d| d.message).collect();
    assert_eq!(messages, ["the plan says `brick_1x2_1` joins `plate_2x3_1`, and it does not"], "{messages:?}");
}

#[test]
fn the_plan_counts_connections_by_where_their_connectors_came_from() {
    // Two round 1x1 bricks (3062b) stacked, a 1x1 brick (3005, which is std::lego's
    // brick_1x1) on top. With the Shadow Library the round bricks' connectors are its;
    // without it they are read off the primitives. The 1x1 brick's are declared in std.
    let Some(shared) = shared() else { return };
    let ldr = "0 STEP\n1 4 0 0 0 1 0 0 0 1 0 0 0 1 3062b.dat\n0 STEP\n1 4 0 -24 0 1 0 0 0 1 0 0 0 1 3062b.dat\n\
               0 STEP\n1 4 0 -48 0 1 0 0 0 1 0 0 0 1 3005.dat\n";
    let counts = |shadow: bool| {
        let world = Configured { shadow: shadow.then(|| shared.join("ldraw-shadow")), ..world(&shared) };
        let mut checked = driver::check_text(&world, Path::new("stack.ldr"), ldr.to_string());
        assert!(driver::select_root(&mut checked, None).is_none());
        let planned = driver::plan(&world, &mut checked, Some(exact())).expect("plans");
        let doc = asmc::emit::plan_doc::plan_doc(
            &checked.model,
            &planned.analyzed.geometry,
            &planned.sequence,
            &checked.program.sources,
            "stack.ldr",
        );
        let c = doc.stats.expect("stats").connections;
        (c.declared, c.shadow > 0, c.inferred > 0, c.mixed)
    };
    assert_eq!(counts(true), (0, true, false, 1), "round on round from the shadow library, round to std mixed");
    assert_eq!(counts(false), (0, false, true, 1), "round on round inferred");
    // An imported file keeps the sources in its text.
    let dir = tempfile::tempdir().expect("temp dir");
    std::fs::write(dir.path().join("stack.ldr"), ldr).expect("write");
    let out = Command::new(env!("CARGO_BIN_EXE_asmc"))
        .args(["--ldraw-library", shared.join("ldraw-parts").to_str().expect("utf-8")])
        .args(["--ldraw-shadow", shared.join("ldraw-shadow").to_str().expect("utf-8")])
        .args(["import", "stack.ldr", "-o", "stack.asm"])
        .current_dir(dir.path())
        .output()
        .expect("runs");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = std::fs::read_to_string(dir.path().join("stack.asm")).expect("written");
    assert!(text.contains("connector stud, shadow at"), "{text}");
}

#[test]
fn a_hub_joins_an_axle_anywhere_along_it_both_ways() {
    // An 8-long axle along x, a wheel hub 30 LDU (12 mm) from its middle: the Shadow
    // Library says the axle slides, so the hub's axle hole joins it there, and the hub goes
    // on from either end (+x or -x), never from above.
    let Some(shared) = shared() else { return };
    let text = "0 hub\n1 7 0 -22 0 1 0 0 0 1 0 0 0 1 3707.dat\n1 4 30 -22 0 0 0 1 0 1 0 -1 0 0 3482.dat\n";
    let options = driver::CompileOptions { until: driver::Until::Graph, ..Default::default() };
    let compiled = driver::compile(&world(&shared), Path::new("hub.ldr"), text.to_string(), &options, &|_| {});
    let analyzed = compiled.analyzed().expect("geometry");
    let geometry = &analyzed.geometry.assemblies[0];
    let (axle, hub) = (0, 1);
    let ways: Vec<String> =
        geometry.parts[hub].joins.iter().filter(|j| j.other == axle).map(|j| j.direction_words()).collect();
    assert!(ways.iter().any(|w| w.contains("+x")) && ways.iter().any(|w| w.contains("-x")), "{ways:?}");
    assert!(geometry.parts[hub].joins.iter().all(|j| !j.goes_down()), "{ways:?}");
}

#[test]
fn a_subassembly_that_goes_in_at_a_slant_is_turned_that_way_at_the_station_and_taken_from_above() {
    // The radar truck's dish is built upright and goes into the truck tilted 136° (LDraw
    // line 386). Held from above on its fixture, the tool would have to come at it from
    // below; the station turns it to the slant it goes in at, so that the arm takes it
    // straight down there and sets it in straight down. The plan, motion included, is
    // written and `asmc verify` accepts it.
    let Some(shared) = shared() else { return };
    let dir = tempfile::tempdir().expect("temp dir");
    let model = shared.join("ldraw-dev/omr_889-1_radar_truck_packed.mpd");
    let plan = dir.path().join("plan.json");
    succeeds(asmc_with_libraries(&shared).arg("compile").arg(&model).arg("-o").arg(&plan).output().expect("runs"));
    let doc: asmc::emit::plan_doc::PlanDoc =
        serde_json::from_str(&std::fs::read_to_string(&plan).expect("plan")).expect("a plan");
    let dish = "m889_truck_1.m889_truck_radar_dish_1";
    let placed = doc.actions.iter().position(|a| a.part == dish && a.kind == "subassembly").expect("the dish goes in");
    let turn = &doc.actions[placed - 1];
    assert_eq!((turn.kind.as_str(), turn.part.as_str()), ("turn_over", dish), "turned right before it goes in");
    assert!(turn.orientation.starts_with('(') && turn.orientation.ends_with(") up"), "{}", turn.orientation);
    assert!(doc.actions[placed].trajectory.is_some(), "the dish's placement has a motion");
    succeeds(asmc_with_libraries(&shared).arg("verify").arg(&model).arg(&plan).output().expect("runs"));
}
