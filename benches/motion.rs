//! The motion stage on the tower example: forward kinematics, inverse kinematics, one
//! collision check of the whole arm (with tool and held part) against the tower, an
//! RRT-Connect query in the tower cell, smoothing and timing a path with a corner, and
//! the whole compile with motion (the tower, and a 400-brick stack the arm reaches all over).

use std::path::Path;
use std::time::{Duration, Instant};

use criterion::{Criterion, criterion_group, criterion_main};

use asmc::driver;
use asmc::motion::{self, ik, rng::Rng, rrt, trajectory};
use asmc::source::FsWorld;

#[path = "../tests/support/real_cell.rs"]
mod real_cell;

fn tower() -> driver::Checked {
    let path = Path::new("examples/tower.asm");
    checked(path, std::fs::read_to_string(path).expect("the example"))
}

fn checked(path: &Path, text: String) -> driver::Checked {
    let mut checked = driver::check_text(&FsWorld, path, text);
    assert!(driver::select_root(&mut checked, None).is_none());
    checked
}

/// The real KR5 with the real PG70 (meshes as convex pieces): one collision check with
/// the tower in place, and the whole compile with motion. Skipped without ../shared.
fn real_arm_bench(c: &mut Criterion) {
    let Some(dir) = real_cell::shared_urdf() else { return };
    let text = real_cell::real_tower(&dir);
    let path = Path::new("real_tower.asm");
    let mut model = checked(path, text.clone());
    let arm = driver::load_arm(&FsWorld, &mut model).expect("the arm");
    let planned = driver::plan_for_arm(&FsWorld, &mut model, &arm).expect("sequenced");
    let motions =
        driver::plan_motion(&mut model, &planned, &arm, &asmc::cancel::Cancel::new(), &|| {}).expect("motion");
    let tasks = motion::tasks(&model.model, &planned.analyzed.geometry, &planned.sequence, &arm);
    let (task, last) = (tasks.last().expect("tasks"), motions.actions.last().expect("actions"));
    let scene = task.scene(&arm, false);
    let at_place = &last.points[last.place_index].positions;
    let mut group = c.benchmark_group("motion (real KR5 and PG70)");
    group.bench_function("collision check", |b| b.iter(|| scene.valid(at_place, &task.tool, &task.held)));
    group.sample_size(10);
    group.bench_function("compile tower with motion", |b| {
        b.iter(|| {
            let mut model = checked(path, text.clone());
            let arm = driver::load_arm(&FsWorld, &mut model).expect("the arm");
            let planned = driver::plan_for_arm(&FsWorld, &mut model, &arm).expect("sequenced");
            driver::plan_motion(&mut model, &planned, &arm, &asmc::cancel::Cancel::new(), &|| {}).expect("motion")
        })
    });
    group.finish();
}

fn motion_bench(c: &mut Criterion) {
    let mut checked = tower();
    let arm = driver::load_arm(&FsWorld, &mut checked).expect("the arm");
    let planned = driver::plan_for_arm(&FsWorld, &mut checked, &arm).expect("sequenced");
    let tasks = motion::tasks(&checked.model, &planned.analyzed.geometry, &planned.sequence, &arm);
    // The last part: the whole tower but it stands in the cell.
    let task = tasks.last().expect("tasks");
    let scene = task.scene(&arm, false);
    let to_base = arm.base.inverse();
    let target = to_base * task.place_above * task.flange_t_tcp.inverse();
    let mut rng = Rng::new(1);
    let goal = ik::solve_near(&arm.robot, &target, &arm.home, &[], 24, &mut rng, &mut |q| {
        scene.valid(q, &task.tool, &task.held)
    })
    .expect("the place is reachable");
    let mut group = c.benchmark_group("motion");
    group.bench_function("fk", |b| b.iter(|| arm.robot.link_poses(&arm.home)));
    group.bench_function("ik", |b| b.iter(|| ik::solve_from(&arm.robot, &target, &arm.home)));
    group.bench_function("collision check", |b| b.iter(|| scene.valid(&goal, &task.tool, &task.held)));
    let bounds: Vec<(f64, f64)> = arm.robot.variables.iter().map(|v| (v.lower, v.upper)).collect();
    group.bench_function("rrt_connect home to above the last place", |b| {
        b.iter(|| {
            let settings = rrt::Settings {
                range: 0.3,
                resolution: 0.01,
                deadline: Instant::now() + Duration::from_secs(5),
                max_iterations: 100_000,
                cancel: asmc::cancel::Cancel::new(),
            };
            let mut counts = rrt::Counts::default();
            let mut valid = |q: &[f64]| scene.valid(q, &task.tool, &task.held);
            rrt::plan(&arm.home, &goal, &bounds, &settings, &mut Rng::new(3), &mut valid, &mut counts).expect("a path")
        })
    });
    // The tower's free moves are straight; a detour out to the side and back, as a planner
    // might return among obstacles, gives smoothing and timing a corner to work on.
    let mut aside: Vec<f64> = arm.home.iter().zip(&goal).map(|(a, b)| 0.5 * (a + b)).collect();
    aside[0] += 0.8;
    aside[1] -= 0.4;
    aside[2] += 0.3;
    let detour = vec![arm.home.clone(), aside, goal.clone()];
    let resolution = 0.01;
    let mut valid = |q: &[f64]| scene.valid(q, &task.tool, &task.held);
    assert!(detour.windows(2).all(|p| rrt::edge_valid(&p[0], &p[1], resolution, &mut valid)));
    group.bench_function("smooth a detour", |b| {
        b.iter(|| {
            let mut path = detour.clone();
            trajectory::smooth(&mut path, 4, resolution / 8.0, resolution, &mut valid);
            path
        })
    });
    let mut smoothed = detour.clone();
    trajectory::smooth(&mut smoothed, 4, resolution / 8.0, resolution, &mut valid);
    let velocity: Vec<f64> = arm.robot.variables.iter().map(|v| v.velocity).collect();
    let acceleration: Vec<f64> = arm.robot.variables.iter().map(|v| v.acceleration()).collect();
    group.bench_function("time the smoothed detour", |b| {
        b.iter(|| trajectory::time_path(&smoothed, &velocity, &acceleration, resolution / 8.0, 0.0))
    });
    group.sample_size(10);
    group.bench_function("compile tower with motion", |b| {
        b.iter(|| {
            let mut checked = tower();
            let arm = driver::load_arm(&FsWorld, &mut checked).expect("the arm");
            let planned = driver::plan_for_arm(&FsWorld, &mut checked, &arm).expect("sequenced");
            driver::plan_motion(&mut checked, &planned, &arm, &asmc::cancel::Cancel::new(), &|| {}).expect("motion")
        })
    });
    // Four layers of 10 x 10 bricks, every one of which the arm reaches: sequence,
    // trajectories and their verification.
    let stack = asmc::generate::reachable_brick_stack(400);
    group.bench_function("compile 400-brick stack with motion", |b| {
        b.iter(|| {
            let mut model = self::checked(Path::new("stack.asm"), stack.clone());
            let arm = driver::load_arm(&FsWorld, &mut model).expect("the arm");
            let planned = driver::plan_for_arm(&FsWorld, &mut model, &arm).expect("sequenced");
            driver::plan_motion(&mut model, &planned, &arm, &asmc::cancel::Cancel::new(), &|| {}).expect("motion")
        })
    });
    group.finish();
}

/// One state check of MotionBenchMaker's spherized UR5 and Panda in the first cage scene
/// (the hardest family), over 1,000 random states: the fast sphere path and parry's.
/// Skipped without ../shared.
fn mbm_bench(c: &mut Criterion) {
    use asmc::motion::bench;
    let mbm = Path::new("../shared/data/mbm");
    if !mbm.is_dir() {
        return;
    }
    let mut group = c.benchmark_group("motion (MotionBenchMaker, 1000 random states)");
    for (name, link) in [("ur5", "base_link"), ("panda", "panda_link0")] {
        let urdf = mbm.join(format!("{name}/{name}_spherized.urdf"));
        let robot =
            asmc::robot::Robot::load(&FsWorld, &urdf, link, asmc::source::Span::new(asmc::source::FileId(0), 0, 0))
                .expect("the robot");
        let srdf = std::fs::read_to_string(mbm.join(format!("{name}/{name}.srdf"))).expect("the SRDF");
        let pairs: Vec<(String, String)> =
            asmc::robot::srdf_disabled_pairs(&srdf).expect("an SRDF").into_iter().map(|(a, b, _)| (a, b)).collect();
        let bench_robot = bench::BenchRobot::new(&FsWorld, &robot, &pairs, 1);
        let archive = std::fs::read(mbm.join(format!("{name}/problems.tar.bz2"))).expect("the problems");
        let files = asmc::moveit::archive_yaml_files(&archive).expect("an archive");
        let (problems, _) = bench::problems(&files);
        let problem = problems.iter().find(|p| p.family.starts_with("cage")).expect("a cage problem");
        let scene = bench::scene_of(&bench_robot, problem);
        let query = bench::query(&robot, &problem.request).expect("a query");
        let mut rng = Rng::new(5);
        let states: Vec<Vec<f64>> = (0..1000)
            .map(|_| {
                let mut q = query.full.clone();
                for &v in &query.planned {
                    q[v] = rng.range(robot.variables[v].lower, robot.variables[v].upper);
                }
                q
            })
            .collect();
        let none = Vec::new();
        group.bench_function(format!("{name} spheres"), |b| {
            b.iter(|| states.iter().filter(|q| scene.collision(q, &none, &none).is_some()).count())
        });
        let lanes = asmc::motion::spheres::LANES;
        group.bench_function(format!("{name} spheres, {lanes} states at once"), |b| {
            b.iter(|| {
                states
                    .chunks(lanes)
                    .map(|chunk| {
                        let chunk: Vec<&[f64]> = chunk.iter().map(|q| q.as_slice()).collect();
                        scene.collisions(&chunk, &none, &none).count_ones()
                    })
                    .sum::<u32>()
            })
        });
        group.bench_function(format!("{name} parry"), |b| {
            b.iter(|| states.iter().filter(|q| scene.collision_exact(q, &none, &none).is_some()).count())
        });
    }
    group.finish();
}

criterion_group!(benches, motion_bench, real_arm_bench, mbm_bench);
criterion_main!(benches);
