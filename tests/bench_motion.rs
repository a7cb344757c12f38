//! The motion benchmark on MotionBenchMaker's problems (`../shared/data/mbm`, skipped where
//! that folder is absent — a user's own clone; CI always has it): the scenes and requests
//! of every family load, both robot models load, a few problems of each family are solved
//! and every path found is free at the re-check step, and `asmc bench-motion` reports per
//! family.

use std::path::{Path, PathBuf};
use std::process::Command;

use asmc::motion::bench::{self, BenchRobot, Settings, Status};
use asmc::motion::robot::Robot;
use asmc::source::{FileId, FsWorld, Span};

fn mbm() -> Option<PathBuf> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/data/mbm");
    if path.is_dir() {
        Some(path)
    } else {
        eprintln!("skipped: ../shared/data/mbm is absent");
        None
    }
}

fn problems(mbm: &Path, robot: &str) -> Vec<bench::Problem> {
    let bytes = std::fs::read(mbm.join(robot).join("problems.tar.bz2")).expect("the archive");
    let files = asmc::moveit::archive_yaml_files(&bytes).expect("a tar.bz2 archive");
    let (problems, errors) = bench::problems(&files);
    assert!(errors.is_empty(), "{errors:?}");
    problems
}

fn load(path: &Path, link: &str) -> Robot {
    Robot::load(&FsWorld, path, link, Span::new(FileId(0), 0, 0))
        .unwrap_or_else(|d| panic!("{}: {d:?}", path.display()))
}

fn srdf_pairs(path: &Path) -> Vec<(String, String)> {
    let text = std::fs::read_to_string(path).expect("the SRDF");
    asmc::robot::srdf_disabled_pairs(&text).expect("an SRDF").into_iter().map(|(a, b, _)| (a, b)).collect()
}

#[test]
fn every_family_of_both_robots_loads_with_its_obstacles_and_goals() {
    let Some(mbm) = mbm() else { return };
    for (robot, joints) in [("ur5", 6), ("panda", 7)] {
        let problems = problems(&mbm, robot);
        assert_eq!(problems.len(), 700, "{robot}: 7 families of 100");
        let mut families: Vec<&str> = problems.iter().map(|p| p.family.as_str()).collect();
        families.dedup();
        assert_eq!(families.len(), 7, "{families:?}");
        for p in &problems {
            assert_eq!(p.request.goal.len(), joints, "{robot} {} {}", p.family, p.name);
            assert!(!p.scene.objects.is_empty(), "{} {} has obstacles", p.family, p.name);
            assert!(p.scene.objects.iter().all(|o| !o.primitives.is_empty()));
        }
    }
    // The mesh models too: the UR5's mesh paths are `package://meshes/...`, relative to the
    // URDF's folder, and some have no scheme at all.
    let ur5 = load(&mbm.join("ur5/ur5.urdf"), "tool0");
    let shapes: usize = ur5.links.iter().map(|l| l.shapes.len()).sum();
    assert!(shapes > 20, "the UR5's meshes are read as hulls: {shapes}");
    let panda = load(&mbm.join("panda/panda.urdf"), "panda_link8");
    assert!(panda.links.iter().map(|l| l.shapes.len()).sum::<usize>() > 7);
}

#[test]
fn problems_of_every_family_are_solved_and_each_path_is_free_at_the_recheck_step() {
    let Some(mbm) = mbm() else { return };
    let robots = [
        ("ur5/ur5_spherized.urdf", "ur5/ur5.srdf", "base_link"),
        ("panda/panda_spherized.urdf", "panda/panda.srdf", "panda_link0"),
    ];
    for (robot, srdf, link) in robots {
        let model = load(&mbm.join(robot), link);
        let bench_robot = BenchRobot::new(&FsWorld, &model, &srdf_pairs(&mbm.join(srdf)), 1);
        let family_of = robot.split('/').next().expect("a folder");
        let mut all = problems(&mbm, family_of);
        // The first two of each family.
        let mut seen = std::collections::HashMap::<String, usize>::new();
        all.retain(|p| {
            let n = seen.entry(p.family.clone()).or_default();
            *n += 1;
            *n <= 2
        });
        // Bounded by iterations, not time: the same outcome on any machine.
        let settings =
            Settings { timeout: std::time::Duration::from_secs(600), max_iterations: 20_000, ..Settings::default() };
        let (mut valid, mut solved) = (0, 0);
        for problem in &all {
            let outcome = bench::solve(&bench_robot, problem, &settings).expect("the goal names the robot's joints");
            if matches!(outcome.status, Status::Invalid(_)) {
                continue;
            }
            valid += 1;
            if outcome.status != Status::Solved {
                continue;
            }
            solved += 1;
            let path = &outcome.path;
            let goal: Vec<f64> = problem.request.goal.iter().map(|(_, v)| *v).collect();
            assert_eq!(path.last(), Some(&goal), "{} {} ends at the goal", problem.family, problem.name);
            assert!(bench::path_is_free(&bench_robot, problem, path, 0.01), "{} {}", problem.family, problem.name);
            assert!(outcome.checks > 0 && outcome.seconds > 0.0);
        }
        eprintln!("{robot}: {solved} of {valid} valid problems solved");
        assert!(valid >= 12, "{robot}: {valid} of 14 valid");
        assert!(solved * 10 >= valid * 8, "{robot}: {solved} of {valid} solved within 20,000 iterations each");
    }
}

/// MotionBenchMaker's spherized robots: name, URDF, SRDF, base link.
const SPHERIZED: &[(&str, &str, &str, &str)] = &[
    ("ur5", "ur5/ur5_spherized.urdf", "ur5/ur5.srdf", "base_link"),
    ("panda", "panda/panda_spherized.urdf", "panda/panda.srdf", "panda_link0"),
];

#[test]
fn the_fast_sphere_check_agrees_with_parry_on_100k_random_states_per_robot() {
    let Some(mbm) = mbm() else { return };
    for &(name, robot, srdf, link) in SPHERIZED {
        let model = load(&mbm.join(robot), link);
        let bench_robot = BenchRobot::new(&FsWorld, &model, &srdf_pairs(&mbm.join(srdf)), 1);
        // The first scene of each family.
        let mut all = problems(&mbm, name);
        all.dedup_by(|a, b| a.family == b.family);
        assert_eq!(all.len(), 7);
        let mut rng = asmc::motion::rng::Rng::new(11);
        let (mut hits, mut states) = (0, 0);
        for problem in &all {
            let scene = bench::scene_of(&bench_robot, problem);
            let query = bench::query(&model, &problem.request).expect("a query");
            let mut q = query.full.clone();
            for _ in 0..100_000 / all.len() {
                for &v in &query.planned {
                    let var = &model.variables[v];
                    q[v] = rng.range(var.lower, var.upper);
                }
                let fast = scene.collision(&q, &Vec::new(), &Vec::new());
                let exact = scene.collision_exact(&q, &Vec::new(), &Vec::new());
                assert_eq!(
                    fast.is_some(),
                    exact.is_some(),
                    "{name} {} at {q:?}: {fast:?} vs {exact:?}",
                    problem.family
                );
                hits += exact.is_some() as usize;
                states += 1;
            }
        }
        eprintln!("{name}: {hits} of {states} random states collide");
        assert!(hits > states / 10 && hits < states, "{name}: both answers are common: {hits} of {states}");
    }
}

#[test]
fn the_command_reports_each_family_and_the_whole() {
    let Some(mbm) = mbm() else { return };
    let output = Command::new(env!("CARGO_BIN_EXE_asmc"))
        .arg("bench-motion")
        .arg(mbm.join("ur5/ur5_spherized.urdf"))
        .arg(mbm.join("ur5/problems.tar.bz2"))
        .arg("--srdf")
        .arg(mbm.join("ur5/ur5.srdf"))
        .args(["--limit", "1", "--timeout-ms", "200"])
        .output()
        .expect("asmc runs");
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(output.status.success(), "{stdout}\n{}", String::from_utf8_lossy(&output.stderr));
    for family in ["bookshelf_small_ur5", "box_ur5", "cage_ur5", "table_under_pick_ur5", "all"] {
        let line = stdout.lines().find(|l| l.starts_with(family)).unwrap_or_else(|| panic!("{family}: {stdout}"));
        assert!(line.contains("/1") || family == "all", "{line}");
    }
    assert!(stdout.lines().next().is_some_and(|h| h.contains("median ms") && h.contains("checks/s")), "{stdout}");
}

#[test]
fn a_scene_without_its_request_is_an_error_naming_it() {
    let dir = tempfile::tempdir().expect("a temp dir");
    let family = dir.path().join("box_test");
    std::fs::create_dir(&family).expect("a folder");
    std::fs::write(family.join("scene0001.yaml"), "world:\n  collision_objects: []\n").expect("written");
    let urdf = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/ui/aux/arm_with_hand.urdf");
    let output = Command::new(env!("CARGO_BIN_EXE_asmc"))
        .arg("bench-motion")
        .arg(&urdf)
        .arg(&family)
        .output()
        .expect("asmc runs");
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("E0515") && stderr.contains("scene0001.yaml") && stderr.contains("request0001"),
        "{stderr}"
    );
}

/// A cell whose obstacles come from a MoveIt planning scene: the tower builds around the
/// scene's objects where they leave the arm room, and the scene put on the feeder stops
/// it, the object in the way named.
#[test]
fn a_cells_scene_supplies_obstacles_the_arm_must_not_hit() {
    let dir = tempfile::tempdir().expect("a temp dir");
    let scene = "world:\n  collision_objects:\n    - id: crate\n      primitives:\n        - type: box\n          dimensions: [0.2, 0.2, 0.2]\n      primitive_poses:\n        - position: [0, 0, 0.1]\n          orientation: [0, 0, 0, 1]\n    - id: post\n      primitives:\n        - type: cylinder\n          dimensions: [0.3, 0.02]\n        - type: sphere\n          dimensions: [0.03]\n      primitive_poses:\n        - position: [0, 0, 0.15]\n        - position: [0, 0, 0.33]\n";
    std::fs::write(dir.path().join("scene.yaml"), scene).expect("written");
    let cell = |at: &str| {
        format!(
            "use std::lego::brick_2x4\nuse std::robots::kr5_sixx\nuse std::grasps::{{pinch_x, pinch_y, top}}\n\n\
             cell bay {{\n    robot kr5_sixx at (0, 0, 0)\n    grasps pinch_x, pinch_y, top\n    scene \"scene.yaml\" at {at}\n    feeder at (300 mm, -250 mm, 0)\n}}\n\n\
             assembly tower in bay at (450 mm, 0, 0) {{\n    step {{ a: brick_2x4 at (0, 0, 0) }}\n    step {{ b: brick_2x4 at (0, 0, 9.6 mm) }}\n}}\n"
        )
    };
    let run = |text: String, emit: &str| {
        let file = dir.path().join("main.asm");
        std::fs::write(&file, text).expect("written");
        Command::new(env!("CARGO_BIN_EXE_asmc"))
            .args(["compile", "--emit", emit])
            .arg(&file)
            .output()
            .expect("asmc runs")
    };
    // Out of the way, behind the robot: the model lists the scene's solids as fixtures,
    // and the tower plans.
    let model = run(cell("(-400 mm, 300 mm, 0)"), "model");
    let text = String::from_utf8_lossy(&model.stdout);
    assert!(model.status.success(), "{}", String::from_utf8_lossy(&model.stderr));
    for name in ["\"crate\"", "\"post#1\"", "\"post#2\""] {
        assert!(text.contains(name), "{name} in {text}");
    }
    let plan = run(cell("(-400 mm, 300 mm, 0)"), "plan");
    assert!(plan.status.success(), "{}", String::from_utf8_lossy(&plan.stderr));
    // On the feeder: every pick is inside the crate.
    let blocked = run(cell("(300 mm, -250 mm, 0)"), "plan");
    let stderr = String::from_utf8_lossy(&blocked.stderr);
    assert!(!blocked.status.success(), "a crate on the feeder stops the build");
    assert!(
        ["`crate` of the cell", "`post#1` of the cell", "`post#2` of the cell"].iter().any(|n| stderr.contains(n)),
        "what stops the arm is named by its scene object: {stderr}"
    );
}

#[test]
fn the_eight_lane_check_agrees_with_the_one_state_check_on_random_and_boundary_states() {
    // SIMD vs scalar: f32 lanes with radii grown and shrunk by a margin, f64 for the
    // states the margin leaves undecided. Random states, and pairs of states bisected 60
    // times across contact (where f32 alone would get answers wrong).
    let Some(mbm) = mbm() else { return };
    let lanes = asmc::motion::spheres::LANES;
    for &(name, robot, srdf, link) in SPHERIZED {
        let model = load(&mbm.join(robot), link);
        let bench_robot = BenchRobot::new(&FsWorld, &model, &srdf_pairs(&mbm.join(srdf)), 1);
        let mut all = problems(&mbm, name);
        all.dedup_by(|a, b| a.family == b.family);
        let mut rng = asmc::motion::rng::Rng::new(12);
        let (mut boundary, mut checked) = (0, 0);
        for problem in &all {
            let scene = bench::scene_of(&bench_robot, problem);
            let query = bench::query(&model, &problem.request).expect("a query");
            let random = |rng: &mut asmc::motion::rng::Rng| {
                let mut q = query.full.clone();
                for &v in &query.planned {
                    let var = &model.variables[v];
                    q[v] = rng.range(var.lower, var.upper);
                }
                q
            };
            let hit = |q: &[f64]| scene.collision(q, &Vec::new(), &Vec::new()).is_some();
            let mut states: Vec<Vec<f64>> = (0..100_000 / all.len()).map(|_| random(&mut rng)).collect();
            // Pairs of a free and a colliding state, bisected to the contact between them.
            let mut found = 0;
            while found < 300 {
                let (mut free, mut blocked) = (random(&mut rng), random(&mut rng));
                if hit(&free) == hit(&blocked) {
                    continue;
                }
                if hit(&free) {
                    std::mem::swap(&mut free, &mut blocked);
                }
                for _ in 0..60 {
                    let middle: Vec<f64> = free.iter().zip(&blocked).map(|(a, b)| (a + b) / 2.0).collect();
                    if hit(&middle) { blocked = middle } else { free = middle }
                }
                states.push(free);
                states.push(blocked);
                found += 1;
                boundary += 2;
            }
            for chunk in states.chunks(lanes) {
                let chunk: Vec<&[f64]> = chunk.iter().map(|q| q.as_slice()).collect();
                let together = scene.collisions(&chunk, &Vec::new(), &Vec::new());
                for (l, q) in chunk.iter().enumerate() {
                    assert_eq!(together >> l & 1 == 1, hit(q), "{name} {}: lane {l} of {q:?}", problem.family);
                }
                let any = !scene.all_valid(&chunk, &Vec::new(), &Vec::new());
                assert_eq!(any, together != 0, "{name} {}: any of {chunk:?}", problem.family);
                checked += chunk.len();
            }
        }
        eprintln!("{name}: {checked} states agree, {boundary} of them bisected to contact");
    }
}
