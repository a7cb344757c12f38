//! Motion planning a user relies on: forward and inverse kinematics of the stdlib arm,
//! the real KR5 and PG70 descriptions (from `../shared/data/urdf`, skipped where that
//! folder is absent — a user's own clone; CI always has it), the tower planned with the
//! real arm, verified trajectories, and the same output for the same seed.

use std::path::{Path, PathBuf};

use proptest::prelude::*;

use asmc::driver::{self, Checked};
use asmc::motion::robot::Robot;
use asmc::source::{FileId, FsWorld, Span};

#[path = "support/real_cell.rs"]
mod real_cell;
use real_cell::{real_cell, real_tower, shared_urdf};

fn stdlib_arm() -> Robot {
    let path = asmc::stdlib::module_path("robots").expect("std::robots").with_file_name("urdf/kr5_sixx.urdf");
    Robot::load(&FsWorld, &path, "flange", Span::new(FileId(0), 0, 0))
        .unwrap_or_else(|d| panic!("the stdlib arm loads: {d:?}"))
}

#[test]
fn forward_kinematics_by_hand() {
    let arm = stdlib_arm();
    // Upper arm straight up, forearm along +x: with the shoulder pitched a quarter turn
    // forward, the upper arm lies along +x too, and the flange drops by the shoulder
    // height above the A2 axis.
    let q0 = arm.flange_pose(&[0.0; 6]).translation.vector;
    assert!((q0 - nalgebra::Vector3::new(0.448, 0.0, 0.693)).norm() < 1e-9);
    let mut q = [0.0; 6];
    q[1] = std::f64::consts::FRAC_PI_2;
    let t = arm.flange_pose(&q).translation.vector;
    // A2 sits at (0.075, 0, 0.333); the flange is 0.373 m forward and 0.36 m above it at
    // q = 0; turning 90° about +y maps (dx, dz) to (dz, -dx).
    let (ax, az) = (0.075, 0.333);
    let (dx, dz) = (0.448 - ax, 0.693 - az);
    assert!((t.x - (ax + dz)).abs() < 1e-6 && (t.z - (az - dx)).abs() < 1e-6, "{t:?}");
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn inverse_kinematics_round_trip(fractions in prop::collection::vec(0.1f64..0.9, 6), seed in any::<u64>()) {
        let arm = stdlib_arm();
        let q: Vec<f64> = arm.variables.iter().zip(&fractions).map(|(v, f)| v.lower + f * (v.upper - v.lower)).collect();
        let target = arm.flange_pose(&q);
        let mut rng = asmc::motion::rng::Rng::new(seed);
        let home = vec![0.0, 0.0, 0.0, 0.0, std::f64::consts::FRAC_PI_2, 0.0];
        let solution = asmc::motion::ik::solve_near(&arm, &target, &home, &[], 48, &mut rng, &mut |_| true);
        let solution = solution.expect("a reachable pose has a solution");
        let reached = arm.flange_pose(&solution);
        prop_assert!((reached.translation.vector - target.translation.vector).norm() < 1e-4);
        prop_assert!(reached.rotation.angle_to(&target.rotation) < 1e-3);
        for (v, x) in arm.variables.iter().zip(&solution) {
            prop_assert!(*x >= v.lower - 1e-9 && *x <= v.upper + 1e-9, "{} = {x} outside its limits", v.name);
        }
    }
}

#[test]
fn shared_urdfs_load_with_meshes_and_mimic_joints() {
    let Some(dir) = shared_urdf() else { return };
    let span = Span::new(FileId(0), 0, 0);
    let kr5 = dir.join("kr5sixx_r650wp/kr5sixx_r650wp_description/robots/kr5sixx_r650wp_description.URDF");
    let arm = Robot::load(&FsWorld, &kr5, "palm", span).map_err(|d| format!("{d:?}")).expect("KR5 loads");
    assert_eq!(arm.variables.len(), 6);
    // Every link's collision mesh is found through package:// and becomes a hull.
    assert!(arm.links.iter().filter(|l| !l.shapes.is_empty()).count() >= 7);
    let palm = arm.flange_pose(&[0.0; 6]).translation.vector;
    assert!((palm - nalgebra::Vector3::new(0.420, 0.0, 0.693)).norm() < 1e-6, "{palm:?}");
    let pg70 = dir.join("schunk_pg70/schunk_pg70_description/robots/schunk_pg70_description.URDF");
    let gripper = Robot::load(&FsWorld, &pg70, "tool_frame", span).map_err(|d| format!("{d:?}")).expect("PG70 loads");
    // One finger drives, the other mimics it: one variable.
    assert_eq!(gripper.variables.len(), 1);
    assert!(gripper.joints.iter().any(|j| matches!(j.drive, asmc::motion::robot::Drive::Mimic { .. })));
}

#[test]
fn a_missing_mesh_names_the_link_and_the_file() {
    let dir = tempfile::tempdir().expect("temp dir");
    let urdf = dir.path().join("arm.urdf");
    std::fs::write(
        &urdf,
        r#"<robot name="a"><link name="base"/><link name="tip"><collision><geometry><mesh filename="package://arm_pkg/meshes/tip.stl"/></geometry></collision></link>
           <joint name="j" type="continuous"><parent link="base"/><child link="tip"/><axis xyz="0 0 1"/></joint></robot>"#,
    )
    .expect("write");
    let errors = match Robot::load(&FsWorld, &urdf, "tip", Span::new(FileId(0), 0, 0)) {
        Ok(_) => panic!("a missing mesh is an error"),
        Err(errors) => errors,
    };
    assert_eq!(errors.len(), 1);
    assert!(errors[0].message.contains("link `tip`") && errors[0].message.contains("tip.stl"), "{}", errors[0].message);
    assert_eq!(errors[0].code.as_str(), "E0512");
}

fn compile_with_motion(path: &Path, text: String) -> (Checked, Option<asmc::motion::Motions>) {
    let mut checked = driver::check_text(&FsWorld, path, text);
    assert!(driver::select_root(&mut checked, None).is_none());
    assert!(!checked.has_errors(), "{:?}", checked.diagnostics);
    let arm = driver::load_arm(&FsWorld, &mut checked).expect("the arm loads");
    let planned = driver::plan_for_arm(&FsWorld, &mut checked, &arm).expect("the tower sequences");
    let motions = driver::plan_motion(&mut checked, &planned, &arm, &asmc::cancel::Cancel::new(), &|| {});
    (checked, motions)
}

#[test]
fn the_real_kr5_plans_the_tower() {
    let Some(dir) = shared_urdf() else { return };
    let text = real_tower(&dir);
    let (checked, motions) = compile_with_motion(Path::new("real_tower.asm"), text);
    let motions = motions.unwrap_or_else(|| panic!("no motion: {:?}", checked.diagnostics));
    assert_eq!(motions.actions.len(), 7);
    assert_eq!(motions.joint_names.len(), 6);
    // The gripper is the PG70's own URDF. Its finger mesh (a blade hanging from a mounting
    // block) is cut into several convex pieces, so the fingers do not swell into the part
    // they hold; the housing stays one hull.
    let tool = checked.model.tools.iter().find(|t| t.name == "pg70_on_palm").expect("tool");
    let asmc::model::ToolBody::Urdf(urdf) = &tool.body else { panic!("the tool comes from its URDF") };
    let shapes = |name: &str| urdf.robot.links.iter().find(|l| l.name == name).map_or(0, |l| l.shapes.len());
    assert_eq!(shapes("tool_frame"), 1);
    assert!(shapes("gripper_a_frame") > 1 && shapes("gripper_b_frame") > 1);
    for action in &motions.actions {
        assert!(action.points.len() >= 4);
        assert!(action.points.last().expect("points").velocities.iter().all(|v| v.abs() < 1e-9), "ends at rest");
    }
}

#[test]
fn the_coarsest_resolution_plans_but_verifies_at_the_default_step() {
    let text = std::fs::read_to_string("examples/tower.asm").expect("example");
    let text = text.replace("resolution: 0.01 rad", "resolution: 0.1 rad");
    assert!(text.contains("resolution: 0.1 rad"));
    let (checked, motions) = compile_with_motion(Path::new("examples/tower.asm"), text);
    // `plan_motion` verifies what it plans: at the default resolution's step, not 0.1 rad's.
    assert!(motions.is_some(), "{:?}", checked.diagnostics);
    let arm = asmc::motion::Arm::load(&FsWorld, &checked.model).map_err(|d| format!("{d:?}")).expect("the arm");
    let coarse = &checked.model.plan.motion;
    let default = asmc::model::MotionSettings { resolution: None, ..coarse.clone() };
    assert_eq!(asmc::motion::resolution(&arm.robot, coarse), 0.1);
    let step = asmc::motion::verification_step(&arm.robot, coarse);
    assert_eq!(step, asmc::motion::verification_step(&arm.robot, &default));
    assert!(step < 0.1 / 4.0, "{step}");
}

/// A tool whose shape is the test gripper's URDF (fingers 50 mm apart when open, tips
/// 110 mm from the mount): its solids follow the jaw to each opening.
fn urdf_tool(direction: &str) -> asmc::model::Tool {
    let text = format!(
        "tool g: parallel_gripper {{\n    urdf \"aux/gripper.urdf\"\n    jaw \"finger_left\", {direction}\n    opening 0 .. 50 mm\n    length 110 mm\n}}\n"
    );
    let checked = driver::check_text(&FsWorld, Path::new("tests/ui/tool.asm"), text);
    assert!(!checked.has_errors(), "{:?}", checked.diagnostics);
    checked.model.tools.into_iter().find(|t| t.name == "g").expect("the tool")
}

/// The x extent of the solids wholly within the bottom `height` of the tool.
fn spread_near_tips(solids: &[asmc::geometry::ToolSolid], height: f64) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    for (pose, shape) in solids {
        let aabb = shape.compute_aabb(pose);
        if aabb.mins.z >= -height - 1e-9 {
            out.push((aabb.mins.x, aabb.maxs.x));
        }
    }
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    out
}

#[test]
fn a_urdf_gripper_opens_its_jaw_to_each_opening() {
    let tool = urdf_tool("closes");
    // The tips are at the TCP; the fingers are 60 mm long, the housing above them.
    let solids = asmc::geometry::tool_solids(&tool, 0.03);
    let fingers = spread_near_tips(&solids, 0.06);
    assert_eq!(fingers.len(), 2, "{fingers:?}");
    assert!((fingers[0].1 + 0.015).abs() < 1e-9 && (fingers[1].0 - 0.015).abs() < 1e-9, "{fingers:?}");
    let lowest = solids.iter().map(|(p, s)| s.compute_aabb(p).mins.z).fold(f64::INFINITY, f64::min);
    let highest = solids.iter().map(|(p, s)| s.compute_aabb(p).maxs.z).fold(f64::NEG_INFINITY, f64::max);
    assert!((lowest + 0.11).abs() < 1e-9 && highest.abs() < 1e-9, "from the mount face to the tips");
    // Fully open, and closed to 10 mm.
    let open = spread_near_tips(&asmc::geometry::tool_solids(&tool, 0.05), 0.06);
    assert!((open[0].1 + 0.025).abs() < 1e-9 && (open[1].0 - 0.025).abs() < 1e-9, "{open:?}");
    let narrow = spread_near_tips(&asmc::geometry::tool_solids(&tool, 0.01), 0.06);
    assert!((narrow[0].1 + 0.005).abs() < 1e-9, "{narrow:?}");
    // `opens` reads the same joint as each finger's distance from the centre: asked for
    // 30 mm, the joint is set to 15 mm, which on this URDF leaves the fingers 20 mm apart.
    let opens = spread_near_tips(&asmc::geometry::tool_solids(&urdf_tool("opens"), 0.03), 0.06);
    assert!((opens[0].1 + 0.01).abs() < 1e-9, "{opens:?}");
}

/// The file system, with a cache in memory that counts what is stored.
#[derive(Default)]
struct MemoryCache {
    store: std::sync::Mutex<std::collections::BTreeMap<String, Vec<u8>>>,
    puts: std::sync::atomic::AtomicUsize,
}

impl asmc::source::World for MemoryCache {
    fn read(&self, path: &Path) -> std::io::Result<String> {
        FsWorld.read(path)
    }
    fn read_bytes(&self, path: &Path) -> std::io::Result<Vec<u8>> {
        FsWorld.read_bytes(path)
    }
    fn cache_get(&self, key: &str) -> Option<Vec<u8>> {
        self.store.lock().expect("lock").get(key).cloned()
    }
    fn cache_put(&self, key: &str, bytes: &[u8]) {
        self.puts.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
        self.store.lock().expect("lock").insert(key.to_string(), bytes.to_vec());
    }
}

#[test]
fn the_allowed_collision_matrix_is_computed_once_and_cached() {
    use std::sync::atomic::Ordering;
    let world = MemoryCache::default();
    let text = std::fs::read_to_string("examples/tower.asm").expect("example");
    let load = |text: &str| {
        let mut checked = driver::check_text(&world, Path::new("examples/tower.asm"), text.to_string());
        assert!(driver::select_root(&mut checked, None).is_none());
        driver::load_arm(&world, &mut checked).expect("the arm loads")
    };
    let first = load(&text);
    assert_eq!(world.puts.load(Ordering::SeqCst), 1, "computed and stored");
    let second = load(&text);
    assert_eq!(world.puts.load(Ordering::SeqCst), 1, "read back, not computed again");
    assert_eq!(first.allowed, second.allowed);
    // A damaged entry is not trusted: the matrix is computed and stored again.
    for bytes in world.store.lock().expect("lock").values_mut() {
        bytes.truncate(bytes.len() / 2);
        bytes.extend_from_slice(b"99 x\n");
    }
    let third = load(&text);
    assert_eq!(world.puts.load(Ordering::SeqCst), 2);
    assert_eq!(first.allowed, third.allowed);
    // Cut at a line boundary, or with one pair changed into another valid pair, it is
    // not trusted either (a count and a checksum end the entry).
    for (damage, expected_puts) in [(0, 3), (1, 4)] {
        for bytes in world.store.lock().expect("lock").values_mut() {
            let text = String::from_utf8(bytes.clone()).expect("text");
            let mut lines: Vec<&str> = text.lines().collect();
            let changed;
            if damage == 0 {
                lines.remove(lines.len() - 2);
            } else {
                let (a, b) = lines[2].split_once(' ').expect("a pair");
                changed = format!("{a} {}", b.parse::<usize>().expect("a link") + 1);
                lines[2] = &changed;
            }
            *bytes = format!("{}\n", lines.join("\n")).into_bytes();
        }
        let again = load(&text);
        assert_eq!(world.puts.load(Ordering::SeqCst), expected_puts, "damage {damage} is noticed");
        assert_eq!(first.allowed, again.allowed);
    }
    // Another seed samples other configurations: another entry.
    let reseeded = text.replace("seed: 7", "seed: 8");
    assert_ne!(reseeded, text);
    load(&reseeded);
    assert_eq!(world.store.lock().expect("lock").len(), 2);
}

/// The motion verifier on the tower's trajectories, each damaged in one way.
#[test]
fn the_motion_verifier_rejects_damaged_trajectories() {
    use asmc::motion::Phase;
    let text = std::fs::read_to_string("examples/tower.asm").expect("example");
    let mut checked = driver::check_text(&FsWorld, Path::new("examples/tower.asm"), text);
    assert!(driver::select_root(&mut checked, None).is_none());
    let arm = driver::load_arm(&FsWorld, &mut checked).expect("the arm loads");
    let planned = driver::plan_for_arm(&FsWorld, &mut checked, &arm).expect("sequenced");
    let motions =
        driver::plan_motion(&mut checked, &planned, &arm, &asmc::cancel::Cancel::new(), &|| {}).expect("motion");
    let model = &checked.model;
    let tasks = asmc::motion::tasks(model, &planned.analyzed.geometry, &planned.sequence, &arm);
    let step = asmc::motion::verification_step(&arm.robot, &model.plan.motion);
    let verify = |m: &asmc::motion::Motions| -> Vec<String> {
        asmc::verify::motion::verify(&arm, &tasks, m, step).into_iter().map(|d| d.message).collect()
    };
    assert!(verify(&motions).is_empty(), "the planned motions pass");
    let damaged = |change: &dyn Fn(&mut asmc::motion::ActionMotion)| {
        let mut copy = asmc::motion::Motions {
            joint_names: motions.joint_names.clone(),
            actions: motions
                .actions
                .iter()
                .map(|a| asmc::motion::ActionMotion {
                    points: a.points.clone(),
                    phases: a.phases.clone(),
                    place_index: a.place_index,
                    iterations: a.iterations,
                    collision_checks: a.collision_checks,
                })
                .collect(),
        };
        change(&mut copy.actions[1]);
        verify(&copy)
    };
    let says = |messages: Vec<String>, what: &str| {
        assert!(messages.iter().any(|m| m.contains(what)), "expected \"{what}\" in {messages:?}");
    };
    says(damaged(&|a| a.points[3].time = a.points[2].time), "goes back in time");
    says(damaged(&|a| a.points[2].velocities[0] = 100.0), "exceeds the limits of joint");
    says(damaged(&|a| a.points[0].positions[1] += 0.1), "does not start where the last one ended");
    // Down through the table: the shoulder pitched far forward halfway through the transfer.
    says(
        damaged(&|a| {
            let i = a.place_index - 3;
            a.points[i].positions[1] = 1.5;
        }),
        "collides",
    );
    says(
        damaged(&|a| {
            let close = a.phases.iter_mut().find(|(_, p)| *p == Phase::Holding).expect("holding");
            close.0 += 1;
        }),
        "does not close at rest at the pick",
    );
    says(damaged(&|a| a.place_index -= 1), "does not bring the tool to its place");
    // The check a compile runs on trajectories its planner screened for collisions with
    // the verifier's own test still finds everything else.
    let mut copy = asmc::motion::Motions {
        joint_names: motions.joint_names.clone(),
        actions: motions
            .actions
            .iter()
            .map(|a| asmc::motion::ActionMotion { points: a.points.clone(), phases: a.phases.clone(), ..*a })
            .collect(),
    };
    assert!(asmc::verify::motion::verify_screened(&arm, &tasks, &copy, step).is_empty());
    copy.actions[1].points[3].time = copy.actions[1].points[2].time;
    let screened = asmc::verify::motion::verify_screened(&arm, &tasks, &copy, step);
    says(screened.into_iter().map(|d| d.message).collect(), "goes back in time");
    assert!(asmc::verify::motion::collision(&arm, &tasks[1], &motions.actions[1], step).is_none());
}

/// A query with no solution ends in its diagnostic once its iterations are spent: the UI
/// test `motion_no_path` walls the feeder off from the assembly, with 2,000 iterations.
/// Where the clock runs out first (a timeout far shorter than the iterations take), the
/// diagnostic names the timeout instead, and the compile still ends at it.
#[test]
fn an_impossible_query_ends_at_its_iterations_or_its_timeout() {
    let path = Path::new("tests/ui/motion_no_path.asm");
    let text = std::fs::read_to_string(path).expect("the UI input");
    let messages = |checked: &Checked| -> Vec<String> {
        checked.diagnostics.iter().filter(|d| d.code.as_str() == "E0804").map(|d| d.message.clone()).collect()
    };
    let (checked, motions) = compile_with_motion(path, text.clone());
    assert!(motions.is_none());
    let by_iterations = messages(&checked);
    assert_eq!(by_iterations.len(), 2, "{:?}", checked.diagnostics);
    assert!(by_iterations.iter().all(|m| m.ends_with("within 2,000 iterations")), "{by_iterations:?}");

    let clocked = text.replace("rrt_connect(iterations: 2000)", "rrt_connect(iterations: 100000000, timeout: 0.2 s)");
    assert_ne!(clocked, text, "the UI input sets its iterations");
    let started = std::time::Instant::now();
    let (checked, motions) = compile_with_motion(path, clocked);
    let elapsed = started.elapsed().as_secs_f64();
    assert!(motions.is_none());
    let by_clock = messages(&checked);
    assert_eq!(by_clock.len(), 2, "{:?}", checked.diagnostics);
    assert!(by_clock.iter().all(|m| m.ends_with("within 0.2 s")), "{by_clock:?}");
    // Both actions' queries run in parallel, each until its 0.2 s deadline.
    assert!(elapsed < 5.0, "took {elapsed:.1} s");
}

/// The shared LDraw models the sequencer can build, built by the real KR5 with the real
/// PG70 (`use ldraw` in the real cell): every action gets a verified trajectory.
#[test]
fn the_real_arm_builds_the_shared_ldraw_models() {
    let Some(dir) = shared_urdf() else { return };
    let shared = dir.join("../..");
    let world = asmc::source::Configured {
        library: Some(shared.join("data/ldraw-parts")),
        ..asmc::source::Configured::new(FsWorld)
    };
    for (model, parts) in [
        ("ldraw_sample_pyramid.ldr", 13),
        ("omr_4017-1_sea_helicopter.ldr", 13),
        ("omr_4096_micro_wheels_qb_formula1.mpd", 22),
        // Not the tractor: its axles go in with it turned over, and the arm's own motion
        // to a turnover station and back is not planned yet.
    ] {
        let file = shared.join("data/ldraw").join(model);
        let text = format!(
            "{}use ldraw \"{}\" as model\n\nassembly build: model in bench at (400 mm, 0, 0)\n",
            real_cell(&dir),
            file.display()
        );
        let mut checked = driver::check_text(&world, Path::new("real_ldraw.asm"), text);
        assert!(driver::select_root(&mut checked, Some("build")).is_none());
        assert!(!checked.has_errors(), "{model}: {:?}", checked.diagnostics);
        let arm = driver::load_arm(&world, &mut checked).expect("the arm loads");
        let planned = driver::plan_for_arm(&world, &mut checked, &arm)
            .unwrap_or_else(|| panic!("{model} sequences: {:?}", checked.diagnostics));
        let motions = driver::plan_motion(&mut checked, &planned, &arm, &asmc::cancel::Cancel::new(), &|| {})
            .unwrap_or_else(|| panic!("{model} gets motion: {:?}", checked.diagnostics));
        let tasks = asmc::motion::tasks(&checked.model, &planned.analyzed.geometry, &planned.sequence, &arm);
        let placed_parts: usize = planned
            .sequence
            .assemblies
            .iter()
            .map(|plan| {
                let assembly = checked.model.assembly(plan.assembly);
                let is_part = |a: &&asmc::sequence::Action| {
                    matches!(assembly.instances[a.instance].kind, asmc::model::InstanceKind::Part(_))
                };
                plan.actions.iter().filter(is_part).count()
            })
            .sum();
        assert_eq!(motions.actions.len(), tasks.len(), "{model}");
        assert!(placed_parts >= parts, "{model}: {placed_parts} single parts placed, expected at least {parts}");
    }
}

#[test]
fn same_seed_same_trajectories() {
    let text = std::fs::read_to_string("examples/tower.asm").expect("example");
    let path = Path::new("examples/tower.asm");
    let (_, first) = compile_with_motion(path, text.clone());
    let (_, second) = compile_with_motion(path, text);
    let (first, second) = (first.expect("plans"), second.expect("plans"));
    assert_eq!(first.actions.len(), second.actions.len());
    for (a, b) in first.actions.iter().zip(&second.actions) {
        assert_eq!(a.points, b.points);
        assert_eq!(a.iterations, b.iterations);
    }
}

#[test]
fn cli_writes_trajectories_that_verify() {
    let dir = tempfile::tempdir().expect("temp dir");
    let plan = dir.path().join("plan.json");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_asmc"))
        .args(["compile", "examples/tower.asm", "-o"])
        .arg(&plan)
        .output()
        .expect("runs");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let doc: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&plan).expect("plan")).expect("JSON");
    let action = &doc["actions"][0];
    let names = action["trajectory"]["joint_names"].as_array().expect("joint names");
    assert_eq!(names.len(), 6);
    let points = action["trajectory"]["points"].as_array().expect("points");
    assert!(points.len() >= 4);
    assert_eq!(points[0]["time_from_start"], 0.0);
    assert!(action["planning"]["collision_checks"].as_u64().expect("checks") > 0);
}

#[test]
fn subassemblies_are_turned_at_the_station_to_go_in_as_their_parent_needs() {
    // The tractor is built upside down from its chassis on, so its chassis and axles, each
    // built upright on its fixture, are turned over at the station before the arm picks
    // them up: the plan has a turnover for each, the arm's motions verify, and the plan
    // file reads back through the independent verifier.
    let Some(dir) = shared_urdf() else { return };
    let shared = dir.join("../..");
    let world = asmc::source::Configured {
        library: Some(shared.join("data/ldraw-parts")),
        shadow: Some(shared.join("data/ldraw-shadow")),
        ..asmc::source::Configured::new(FsWorld)
    };
    let path = shared.join("data/ldraw/cbots_tractor.mpd");
    let text = std::fs::read_to_string(&path).expect("the tractor");
    let mut checked = driver::check_text(&world, &path, text);
    assert!(driver::select_root(&mut checked, None).is_none());
    let arm = driver::load_arm(&world, &mut checked).expect("the arm loads");
    let planned = driver::plan_for_arm(&world, &mut checked, &arm).expect("the tractor sequences");
    let motions = driver::plan_motion(&mut checked, &planned, &arm, &asmc::cancel::Cancel::new(), &|| {});
    assert!(motions.is_some(), "{:?}", checked.diagnostics);
    let doc = asmc::emit::plan_doc::plan_doc(
        &checked.model,
        &planned.analyzed.geometry,
        &planned.sequence,
        &checked.program.sources,
        "tractor",
    );
    let turned: Vec<&str> =
        doc.actions.iter().filter(|a| a.is_turnover() && !a.part.is_empty()).map(|a| a.part.as_str()).collect();
    assert!(turned.contains(&"chassis_1"), "{turned:?}");
    assert!(turned.contains(&"rear_axle_1") && turned.contains(&"front_axle_1"), "{turned:?}");
    let input = asmc::emit::plan_doc::plan_input(&checked.model, &doc).expect("the plan reads back");
    let problems = asmc::verify::verify(&checked.model, &planned.analyzed.geometry, &input);
    assert!(problems.is_empty(), "{problems:?}");
}

#[test]
fn the_panda_mesh_model_plans_a_tower_with_its_obj_meshes() {
    // MotionBenchMaker's Panda (../shared/data/mbm): its collision meshes are Wavefront
    // OBJ files, and its URDF, expanded by xacro, still declares the xacro namespace.
    let panda = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/data/mbm/panda/panda.urdf");
    if !panda.exists() {
        eprintln!("skipped: ../shared/data/mbm is absent");
        return;
    }
    let arm = Robot::load(&FsWorld, &panda, "panda_link8", Span::new(FileId(0), 0, 0))
        .map_err(|d| format!("{d:?}"))
        .expect("the Panda loads");
    assert_eq!(arm.variables.len(), 7);
    assert!(arm.links.iter().filter(|l| !l.shapes.is_empty()).count() >= 8, "every arm link has its mesh");
    let text = format!(
        r#"use std::grasps::{{pinch_x, pinch_y, top}}
use std::lego::brick_2x4
robot panda {{
    urdf "{}"
    flange "panda_link8"
    home [0 deg, -45 deg, 0 deg, -135 deg, 0 deg, 90 deg, 45 deg]
}}
cell bench {{
    robot panda at (0, 0, 0)
    grasps pinch_x, pinch_y, top
    table box(1 m, 1 m, 20 mm) at (300 mm, 0, -10 mm)
    feeder at (300 mm, -300 mm, 0)
}}
assembly tower in bench at (450 mm, 0, 0) {{
    step {{
        a: brick_2x4 at (0, 0, 0)
        b: brick_2x4 at (0, 0, 9.6 mm)
    }}
}}
"#,
        panda.display()
    );
    let (checked, motions) = compile_with_motion(Path::new("panda_tower.asm"), text);
    let motions = motions.unwrap_or_else(|| panic!("no motion: {:?}", checked.diagnostics));
    assert_eq!(motions.actions.len(), 2);
    assert_eq!(motions.joint_names.len(), 7);
}

#[test]
fn links_bolted_together_and_a_many_shaped_tool_are_not_checked_against_each_other() {
    // A cover bolted to the forearm through a mount, its two boxes inside the forearm's,
    // and a tool of two boxes that always overlap the flange's link: each pair collides in
    // every configuration, counted once per configuration however many shapes touch, and
    // links bolted together are one body. Before, the forearm "hit" its cover.
    let dir = tempfile::tempdir().expect("temp dir");
    let urdf = dir.path().join("arm.urdf");
    let boxed = |x: f64| {
        format!(r#"<collision><origin xyz="{x} 0 0"/><geometry><box size="0.05 0.05 0.05"/></geometry></collision>"#)
    };
    std::fs::write(
        &urdf,
        format!(
            r#"<robot name="a"><link name="base"/>
<link name="forearm"><collision><origin xyz="0.2 0 0"/><geometry><box size="0.4 0.1 0.1"/></geometry></collision></link>
<link name="mount"/><link name="cover">{}{}</link>
<link name="flange"><collision><geometry><box size="0.04 0.04 0.04"/></geometry></collision></link>
<joint name="shoulder" type="revolute"><parent link="base"/><child link="forearm"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
<joint name="bolt" type="fixed"><parent link="forearm"/><child link="mount"/></joint>
<joint name="cover_bolt" type="fixed"><parent link="mount"/><child link="cover"/></joint>
<joint name="wrist" type="revolute"><parent link="forearm"/><child link="flange"/><origin xyz="0.4 0 0"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
</robot>"#,
            boxed(0.1),
            boxed(0.2)
        ),
    )
    .expect("write");
    let arm = Robot::load(&FsWorld, &urdf, "flange", Span::new(FileId(0), 0, 0))
        .map_err(|d| format!("{d:?}"))
        .expect("loads");
    let link = |name: &str| arm.links.iter().position(|l| l.name == name).expect("a link");
    let shape = || parry3d_f64::shape::SharedShape::cuboid(0.01, 0.01, 0.01);
    let tool =
        vec![(nalgebra::Isometry3::identity(), shape()), (nalgebra::Isometry3::translation(0.005, 0.0, 0.0), shape())];
    let allowed = asmc::motion::scene::allowed_collisions(&arm, &tool, 200, 1);
    let pair = |a: usize, b: usize| (a.min(b), a.max(b));
    assert!(allowed.contains(&pair(link("forearm"), link("cover"))), "bolted together");
    let tool_link = arm.links.len();
    assert!(allowed.contains(&pair(link("flange"), tool_link)), "the tool on the flange");
    assert!(allowed.contains(&pair(link("forearm"), tool_link)), "the tool on the flange's joint's parent");
}

/// The standard KR5 with the test gripper bolted to its flange, in one URDF, as robots
/// with their own grippers come.
fn kr5_with_its_gripper(dir: &Path) -> PathBuf {
    let arm = std::fs::read_to_string("stdlib/urdf/kr5_sixx.urdf").expect("the KR5");
    let gripper = std::fs::read_to_string("tests/ui/aux/gripper.urdf").expect("the gripper");
    let body = |text: &str| {
        let start = text.find("<robot").and_then(|s| text[s..].find('>').map(|e| s + e + 1)).expect("robot");
        text[start..text.rfind("</robot>").expect("end")].to_string()
    };
    let combined = format!(
        "<?xml version=\"1.0\"?>\n<robot name=\"kr5_with_gripper\">\n{}{}<joint name=\"flange_housing\" type=\"fixed\"><parent link=\"flange\"/><child link=\"housing\"/></joint>\n</robot>\n",
        body(&arm),
        body(&gripper)
    );
    let path = dir.join("kr5_with_gripper.urdf");
    std::fs::write(&path, combined).expect("write");
    path
}

#[test]
fn a_robot_with_its_own_gripper_plans_with_the_jaw_driven_by_the_grasps() {
    let dir = tempfile::tempdir().expect("temp dir");
    let urdf = kr5_with_its_gripper(dir.path());
    let text = format!(
        r#"use std::lego::brick_2x4
robot kr5_hand {{
    urdf "{urdf}"
    flange "flange"
    hand "housing"
    home [0 deg, 0 deg, 0 deg, 0 deg, 90 deg, 0 deg]
}}
tool own: parallel_gripper {{
    urdf "{urdf}"
    root "housing"
    jaw "finger_left", closes
    opening 0 .. 50 mm
    length 110 mm
}}
grasp pinch: pinch(x) {{
    tool own
    contact 50 %
    approach -z
    distance 20 mm
    clearance 1 mm
}}
cell bench {{
    robot kr5_hand at (0, 0, 0)
    grasps pinch
    table box(1 m, 1 m, 20 mm) at (300 mm, 0, -10 mm)
    feeder at (250 mm, -350 mm, 0)
}}
assembly tower in bench at (450 mm, 0, 0) {{
    step {{
        a: brick_2x4 at (0, 0, 0)
        b: brick_2x4 at (0, 0, 9.6 mm)
    }}
}}
"#,
        urdf = urdf.display()
    );
    let (checked, motions) = compile_with_motion(&dir.path().join("own_gripper.asm"), text.clone());
    let motions = motions.unwrap_or_else(|| panic!("no motion: {:?}", checked.diagnostics));
    assert_eq!(motions.actions.len(), 2);
    // The arm's joints only: the fingers are the tool's, set to each grasp's opening.
    assert_eq!(motions.joint_names.len(), 6, "{:?}", motions.joint_names);
    assert!(!motions.joint_names.iter().any(|j| j.starts_with("finger")));
    let robot = &checked.model.robots[0];
    let description = &robot.description;
    assert!(!description.links.iter().any(|l| l.name == "housing"), "the hand is not part of the arm");
    // Without `hand`, the driving finger is an arm joint and `home` needs seven values.
    let whole = text.replace("    hand \"housing\"\n", "");
    let checked = driver::check_text(&FsWorld, &dir.path().join("whole.asm"), whole);
    let messages: Vec<&str> = checked.diagnostics.iter().map(|d| d.message.as_str()).collect();
    assert!(messages.iter().any(|m| m.contains("7 movable joints")), "{messages:?}");
}

#[test]
fn the_motionbenchmaker_robots_build_a_tower() {
    // The UR5 and the Panda of ../shared/data/mbm, each in its mesh and its spherized
    // model. The UR5 stands on a 914.4 mm pedestal in its URDF (lowered onto the table
    // here), takes MoveIt's allowed pairs from its SRDF, and has its Robotiq hand (fixed
    // fingers) cut off by `hand` for the PG70 on `tool0`. The Panda's meshes are OBJ.
    let mbm = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/data/mbm");
    if !mbm.exists() {
        eprintln!("skipped: ../shared/data/mbm is absent");
        return;
    }
    let ur5 = |urdf: &str| {
        format!(
            "robot arm {{\n    urdf \"{}\"\n    srdf \"{}\"\n    flange \"tool0\"\n    hand \"fts_robotside\"\n    home [0 deg, -90 deg, 90 deg, -90 deg, -90 deg, 0 deg]\n}}\n",
            mbm.join("ur5").join(urdf).display(),
            mbm.join("ur5/ur5.srdf").display()
        )
    };
    let panda = |urdf: &str| {
        format!(
            "robot arm {{\n    urdf \"{}\"\n    flange \"panda_link8\"\n    home [0 deg, -45 deg, 0 deg, -135 deg, 0 deg, 90 deg, 45 deg]\n}}\n",
            mbm.join("panda").join(urdf).display()
        )
    };
    for (robot, base_z, joints) in [
        (ur5("ur5.urdf"), "-914.4 mm", 6),
        (ur5("ur5_spherized.urdf"), "-914.4 mm", 6),
        (panda("panda.urdf"), "0", 7),
        (panda("panda_spherized.urdf"), "0", 7),
    ] {
        let text = format!(
            r#"use std::grasps::{{pinch_x, pinch_y, top}}
use std::lego::brick_2x4
{robot}
cell bench {{
    robot arm at (0, 0, {base_z})
    grasps pinch_x, pinch_y, top
    table box(1 m, 1 m, 20 mm) at (300 mm, 0, -10 mm)
    feeder at (300 mm, -300 mm, 0)
}}
assembly tower in bench at (450 mm, 0, 0) {{
    step {{
        a: brick_2x4 at (0, 0, 0)
        b: brick_2x4 at (0, 0, 9.6 mm)
        c: brick_2x4 at (0, 0, 19.2 mm) rot 90 deg
    }}
}}
"#
        );
        let (checked, motions) = compile_with_motion(Path::new("mbm_tower.asm"), text);
        let motions = motions.unwrap_or_else(|| panic!("{robot}: no motion: {:?}", checked.diagnostics));
        assert_eq!(motions.actions.len(), 3, "{robot}");
        assert_eq!(motions.joint_names.len(), joints, "{robot}");
    }
}

#[test]
fn the_panda_builds_a_tower_with_its_feeder_anywhere_within_seventy_percent_of_its_reach() {
    // A 7-joint arm: the MotionBenchMaker Panda (855 mm reach), its feeder 600 mm out at
    // six angles around it, the tower 400 mm out in front.
    let panda = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/data/mbm/panda/panda.urdf");
    if !panda.exists() {
        eprintln!("skipped: ../shared/data/mbm is absent");
        return;
    }
    for degrees in [60.0f64, 120.0, 180.0, 210.0, 270.0, 300.0] {
        let (x, y) = (600.0 * degrees.to_radians().cos(), 600.0 * degrees.to_radians().sin());
        let text = format!(
            r#"use std::grasps::{{pinch_x, pinch_y, top}}
use std::lego::brick_2x4
robot panda {{
    urdf "{}"
    flange "panda_link8"
    home [0 deg, -45 deg, 0 deg, -135 deg, 0 deg, 90 deg, 45 deg]
}}
cell bench {{
    robot panda at (0, 0, 0)
    grasps pinch_x, pinch_y, top
    table box(2 m, 2 m, 20 mm) at (0, 0, -10 mm)
    feeder at ({x:.1} mm, {y:.1} mm, 0)
}}
assembly tower in bench at (400 mm, 0, 0) {{
    step {{
        a: brick_2x4 at (0, 0, 0)
        b: brick_2x4 at (0, 0, 9.6 mm)
    }}
}}
"#,
            panda.display()
        );
        let (checked, motions) = compile_with_motion(Path::new("panda_feeder.asm"), text);
        assert!(motions.is_some(), "feeder at {degrees} deg: {:?}", checked.diagnostics);
    }
}

/// The MotionBenchMaker Panda as franka_description ships it: the hand's finger joints
/// prismatic (0 .. 40 mm each, finger 2 mimicking finger 1), where MotionBenchMaker fixes
/// them open. Written beside a link to the shared meshes.
fn panda_with_moving_fingers(dir: &Path, mbm_panda: &Path) -> PathBuf {
    let mut text = std::fs::read_to_string(mbm_panda.join("panda.urdf")).expect("the Panda");
    for (n, y) in [("1", "0.065"), ("2", "-0.065")] {
        let fixed = format!("<joint name=\"panda_finger_joint{n}\" type=\"fixed\">");
        assert!(text.contains(&fixed), "MotionBenchMaker's finger joint {n} is fixed");
        text = text.replace(&fixed, &format!("<joint name=\"panda_finger_joint{n}\" type=\"prismatic\">"));
        let origin = format!("xyz=\"0 {y} 0.0584\"></origin>");
        assert!(text.contains(&origin), "finger {n} is held open at {y}");
        text = text.replacen(
            &origin,
            "xyz=\"0 0 0.0584\"></origin>\n<limit effort=\"20\" lower=\"0.0\" upper=\"0.04\" velocity=\"0.2\"/>",
            1,
        );
    }
    #[cfg(unix)]
    std::os::unix::fs::symlink(mbm_panda.join("meshes"), dir.join("meshes")).expect("link the meshes");
    let path = dir.join("panda_hand.urdf");
    std::fs::write(&path, text).expect("write");
    path
}

#[test]
#[cfg(unix)]
fn the_panda_builds_a_tower_with_its_own_hand_and_the_fingers_close_on_each_brick() {
    let mbm_panda = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/data/mbm/panda");
    if !mbm_panda.exists() {
        eprintln!("skipped: ../shared/data/mbm is absent");
        return;
    }
    let dir = tempfile::tempdir().expect("temp dir");
    let urdf = panda_with_moving_fingers(dir.path(), &mbm_panda);
    // The hand hangs -45 deg about z under link 8 and closes along its y axis; the tool
    // frame closes along x, so the URDF root sits at -90 deg in the mount frame and the
    // mount at +45 deg on the flange. The finger tips are 112 mm below the hand's origin.
    let text = r#"use std::lego::brick_2x4
robot panda {
    urdf "panda_hand.urdf"
    flange "panda_link8"
    hand "panda_hand"
    home [0 deg, -45 deg, 0 deg, -135 deg, 0 deg, 90 deg, 45 deg]
}
tool franka_hand: parallel_gripper {
    urdf "panda_hand.urdf" rot -90 deg
    root "panda_hand"
    jaw "panda_finger_joint1", opens
    opening 0 .. 80 mm
    length 112 mm
    mount rot 45 deg
}
grasp pinch: pinch(y) {
    tool franka_hand
    contact 50 %
    approach -z
    distance 20 mm
    clearance 1 mm
}
cell bench {
    robot panda at (0, 0, 0)
    grasps pinch
    table box(1 m, 1 m, 20 mm) at (300 mm, 0, -10 mm)
    feeder at (300 mm, -300 mm, 0)
}
assembly tower in bench at (450 mm, 0, 0) {
    step {
        a: brick_2x4 at (0, 0, 0)
        b: brick_2x4 at (0, 0, 9.6 mm)
        c: brick_2x4 at (0, 0, 19.2 mm) rot 90 deg
    }
}
"#;
    let (checked, motions) = compile_with_motion(&dir.path().join("panda_own_hand.asm"), text.to_string());
    let motions = motions.unwrap_or_else(|| panic!("no motion: {:?}", checked.diagnostics));
    assert_eq!(motions.joint_names.len(), 7, "the arm's joints only: {:?}", motions.joint_names);
    // An independent look with the whole URDF, fingers and all: at each place, the two
    // finger frames straddle the brick's grasp point across its 16 mm side, 17.8 mm apart
    // (the brick and a clearance on each side), and the hand is over that point.
    let whole = Robot::load(&FsWorld, &urdf, "panda_grasptarget", Span::new(FileId(0), 0, 0)).expect("loads");
    let link = |name: &str| whole.links.iter().position(|l| l.name == name).expect(name);
    let (left, right, target) = (link("panda_leftfinger"), link("panda_rightfinger"), link("panda_grasptarget"));
    let expected =
        [(0.0048, nalgebra::Vector3::y()), (0.0144, nalgebra::Vector3::y()), (0.024, nalgebra::Vector3::x())];
    for (action, (z, across)) in motions.actions.iter().zip(expected) {
        let arm_q = &action.points[action.place_index].positions;
        let mut q = arm_q.clone();
        q.push(0.0178 / 2.0);
        let poses = whole.link_poses(&q);
        let (l, r) = (poses[left].translation.vector, poses[right].translation.vector);
        let grasp_point = nalgebra::Vector3::new(0.45, 0.0, z);
        // The URDF's grasp target is 105 mm below the hand, the finger tips (the TCP) 112.
        let off = poses[target].translation.vector - grasp_point;
        assert!(
            (off - nalgebra::Vector3::new(0.0, 0.0, 0.007)).norm() < 1e-4,
            "the hand is over the grasp point: {off:?}"
        );
        let between = (l + r) / 2.0 - grasp_point;
        assert!(between.xy().norm() < 1e-4, "the fingers are either side of the grasp point: {between:?}");
        assert!(((l - r).norm() - 0.0178).abs() < 1e-4, "the fingers are 17.8 mm apart: {}", (l - r).norm());
        assert!((l - r).normalize().dot(&across).abs() > 0.999, "they close across the brick's short side");
    }
}

#[test]
fn subassemblies_nested_three_deep_are_built_apart_from_the_feeder_and_each_other() {
    // Three levels of subassemblies, each a 2x4 brick wide. The old layout built each level
    // 0.1 m nearer the feeder than the one above it: the third on the feeder itself, where
    // the tool picking a part came down onto the subassembly being built.
    let text = "use std::lego::brick_2x4\nuse std::cells::workbench\n\n\
        assembly tower in workbench at (400 mm, 0, 0) {\n\
        \x20   assembly one {\n\
        \x20       assembly two {\n\
        \x20           assembly three {\n\
        \x20               step { a: brick_2x4 at (0, 0, 0) }\n\
        \x20               step { b: brick_2x4 at (0, 0, 9.6 mm) }\n\
        \x20           }\n\
        \x20           step { t: three at (0, 0, 0) }\n\
        \x20           step { c: brick_2x4 at (0, 0, 19.2 mm) }\n\
        \x20       }\n\
        \x20       step { w: two at (0, 0, 0) }\n\
        \x20       step { d: brick_2x4 at (0, 0, 28.8 mm) }\n\
        \x20   }\n\
        \x20   step { base: brick_2x4 at (0, 0, 0) }\n\
        \x20   step { o: one at (0, 0, 9.6 mm) }\n\
        }\n";
    let path = Path::new("nested.asm");
    let (checked, motions) = compile_with_motion(path, text.to_string());
    assert!(motions.is_some(), "{:?}", checked.diagnostics);
    let mut again = driver::check_text(&FsWorld, path, text.to_string());
    assert!(driver::select_root(&mut again, None).is_none());
    let arm = driver::load_arm(&FsWorld, &mut again).expect("the arm loads");
    let planned = driver::plan_for_arm(&FsWorld, &mut again, &arm).expect("sequenced");
    let fixtures = asmc::motion::Fixtures::new(&again.model, &planned.analyzed.geometry, Some(&arm.robot));
    let root = again.model.root.expect("root");
    let cell = again.model.cell(again.model.assembly(root).placement.expect("placed").0);
    let feeder = cell.feeder.translation.vector.xy();
    let spots: Vec<_> = (1..=3).map(|d| fixtures.at(d).translation.vector.xy()).collect();
    for (d, spot) in spots.iter().enumerate() {
        // A brick's half diagonal and the gripper's palm, at least, from the feeder.
        assert!((spot - feeder).norm() > 0.12, "level {}: {spot:?} near the feeder", d + 1);
        assert!((spot - fixtures.at(0).translation.vector.xy()).norm() > 0.15, "level {}: {spot:?}", d + 1);
        for other in &spots[d + 1..] {
            assert!((spot - other).norm() > 0.1, "{spot:?} and {other:?} share a place");
        }
    }
}

/// A shared dev model planned with the real cell's KR5 and motion: its tasks, motions and arm.
fn with_motion(name: &str) -> Option<(Vec<asmc::motion::Task>, asmc::motion::Motions, asmc::motion::Arm)> {
    let dir = shared_urdf()?;
    let shared = dir.join("../..");
    let world = asmc::source::Configured {
        library: Some(shared.join("data/ldraw-parts")),
        shadow: Some(shared.join("data/ldraw-shadow")),
        ..asmc::source::Configured::new(FsWorld)
    };
    let path = shared.join("data/ldraw-dev").join(name);
    let text = String::from_utf8_lossy(&std::fs::read(&path).expect("the model")).into_owned();
    let mut checked = driver::check_text(&world, &path, text);
    assert!(driver::select_root(&mut checked, None).is_none());
    let arm = driver::load_arm(&world, &mut checked).expect("the arm loads");
    let planned = driver::plan_for_arm(&world, &mut checked, &arm).expect("it sequences");
    let motions = driver::plan_motion(&mut checked, &planned, &arm, &asmc::cancel::Cancel::new(), &|| {});
    let motions = motions.unwrap_or_else(|| panic!("{name}: {:?}", checked.diagnostics));
    let tasks = asmc::motion::tasks(&checked.model, &planned.analyzed.geometry, &planned.sequence, &arm);
    Some((tasks, motions, arm))
}

#[test]
fn the_arm_goes_home_before_a_turnover() {
    // The manned mech's seat and thighs are turned over between two of their parts: the
    // seat, turned from on its side to upside down, lies where the arm had just backed up
    // from its last part. The action before each turnover ends back at the arm's home, the
    // next starts there, and every trajectory verifies (it did not plan before: E0804).
    let Some((tasks, motions, arm)) = with_motion("moc_horvath_manned_mech_new.mpd") else { return };
    let at_home = |q: &[f64]| asmc::motion::ik::distance(q, &arm.home) < 1e-9;
    let turned: Vec<usize> = (1..tasks.len()).filter(|&k| tasks[k].turned_first).collect();
    assert!(turned.len() >= 3, "the seat and both thighs are turned: {turned:?}");
    for k in turned {
        let before = &motions.actions[k - 1].points;
        assert!(at_home(&before.last().expect("points").positions), "{} ends at home", tasks[k - 1].name);
        assert!(at_home(&motions.actions[k].points[0].positions), "{} starts at home", tasks[k].name);
    }
}

#[test]
fn the_arm_goes_home_where_the_next_tool_opened_for_its_part_would_hit_what_is_placed() {
    // In the salt flats speeder, a wide plate follows a narrow one: where the arm backs up
    // from the narrow one, the gripper opened for the wide plate would hit the part beside
    // it. That action ends at home instead, though nothing is turned, and the whole build
    // verifies (it did not plan before: E0804).
    let Some((tasks, motions, arm)) = with_motion("moc_horvath_salt_flats_speeder_new.mpd") else { return };
    let at_home = |q: &[f64]| asmc::motion::ik::distance(q, &arm.home) < 1e-9;
    let homed = (1..tasks.len())
        .filter(|&k| !tasks[k].turned_first && at_home(&motions.actions[k].points[0].positions))
        .count();
    assert!(homed >= 1, "some action starts at home without a turnover");
}

#[test]
fn a_finger_the_sequencer_lets_lie_flush_against_a_placed_part_is_no_collision_for_the_arm() {
    // The Ferrari 512 S's slopes go in with a finger of the gripper flush against the
    // plate beside them: the sequencer's grasp volume, its boxes 0.05 mm in from each face
    // as the placed parts' are, is clear. The arm's tool has the same boxes, so the same
    // placement is free for the motion stage too (E0803 "the tool hits `plate_1x2_2`"
    // before), and the whole build gets verified trajectories.
    let Some((tasks, motions, _)) = with_motion("omr_40193_ferrari_512_s.mpd") else { return };
    assert_eq!(tasks.len(), motions.actions.len());
    assert!(tasks.iter().any(|t| t.name == "ldraw_54200_2"), "the slope is placed");
}

#[test]
fn a_move_that_needs_thousands_of_iterations_is_found_on_any_machine() {
    // The small shuttle's hardest move, `ldraw_3048b_1` carried from the feeder to above its
    // place, takes RRT-Connect about 5,000 iterations: more than the one second it was
    // allowed on this project's machines, so it failed with E0804 (a faster machine would
    // have found it). Bounded by its iterations, it is found on any machine, the same way.
    let Some((tasks, motions, _)) = with_motion("moc_horvath_small_shuttle_new.mpd") else { return };
    assert_eq!(tasks.len(), motions.actions.len());
    let hardest = motions.actions.iter().map(|a| a.iterations).max().unwrap_or(0);
    assert!(hardest > 2_000, "the hardest move took {hardest} iterations");
}
