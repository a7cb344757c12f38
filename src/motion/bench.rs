//! The motion benchmark: MoveIt planning problems (a scene and a joint-goal request, as
//! MotionBenchMaker ships them) solved with asmc's RRT-Connect and collision checker, the
//! way robotics people compare planners. OMPL's defaults set the range and the edge
//! resolution (fractions of the joint space's extent); every path found is re-checked at
//! a fine step, and a path that fails the re-check is mended edge by edge at that step.

use std::collections::{BTreeMap, HashSet};
use std::sync::Arc;
use std::time::{Duration, Instant};

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use parry3d_f64::shape::SharedShape;

use super::rng::Rng;
use super::rrt::{self, Validity};
use super::scene::{Body, Scene};
use crate::cancel::Cancel;
use crate::moveit::{MotionRequest, PlanningScene, Primitive};
use crate::pose::Pose;
use crate::robot::Robot;

/// One problem: a scene and the request to plan in it.
pub struct Problem {
    /// The scene family (the folder the files are in: `bookshelf_small_panda`).
    pub family: String,
    /// The problem's number within the family (`0042`).
    pub name: String,
    pub scene: PlanningScene,
    pub request: MotionRequest,
}

/// Pairs `sceneNNNN.yaml` with `requestNNNN.yaml` of the same folder, from files given
/// as (path, text). Files of other names are not problems and are skipped; a file that
/// cannot be read, or a scene without its request, is an error naming the path.
pub fn problems(files: &[(String, String)]) -> (Vec<Problem>, Vec<String>) {
    let mut errors = Vec::new();
    // (folder, number) -> (scene, request)
    type File = (String, String);
    let mut pairs: BTreeMap<File, (Option<&File>, Option<&File>)> = BTreeMap::new();
    for file in files {
        let path = file.0.replace('\\', "/");
        let (folder, name) = path.rsplit_once('/').unwrap_or(("", &path));
        let Some(stem) = name.strip_suffix(".yaml") else { continue };
        let (is_scene, number) = match (stem.strip_prefix("scene"), stem.strip_prefix("request")) {
            (Some(n), _) => (true, n),
            (_, Some(n)) => (false, n),
            _ => continue,
        };
        let entry = pairs.entry((folder.to_string(), number.to_string())).or_default();
        if is_scene {
            entry.0 = Some(file);
        } else {
            entry.1 = Some(file);
        }
    }
    let mut out = Vec::new();
    for ((folder, number), pair) in pairs {
        let family = folder.rsplit('/').next().unwrap_or_default().to_string();
        match pair {
            (Some(scene), Some(request)) => {
                let scene_read = crate::moveit::read_scene(&scene.1).map_err(|e| format!("`{}`: {e}", scene.0));
                let request_read = crate::moveit::read_request(&request.1).map_err(|e| format!("`{}`: {e}", request.0));
                match (scene_read, request_read) {
                    (Ok(scene), Ok(request)) => out.push(Problem { family, name: number, scene, request }),
                    (scene, request) => errors.extend(scene.err().into_iter().chain(request.err())),
                }
            }
            (Some(scene), None) => errors.push(format!("`{}` has no `request{number}.yaml` beside it", scene.0)),
            (None, Some(request)) => errors.push(format!("`{}` has no `scene{number}.yaml` beside it", request.0)),
            (None, None) => {}
        }
    }
    (out, errors)
}

/// The solids of a scene as collision bodies, each named by its object.
pub fn bodies(scene: &PlanningScene) -> Vec<Body> {
    // MoveIt's cylinders run along z, parry's along y.
    let z_to_y = Isometry3::from_parts(
        Translation3::identity(),
        UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2),
    );
    let mut out = Vec::new();
    for object in &scene.objects {
        let name: Arc<str> = Arc::from(object.id.as_str());
        for (pose, primitive) in &object.primitives {
            let body = match *primitive {
                Primitive::Box { half } => Body::new(*pose, SharedShape::cuboid(half.x, half.y, half.z)),
                Primitive::Cylinder { half_height, radius } => {
                    Body::new(pose * z_to_y, SharedShape::cylinder(half_height, radius))
                }
                Primitive::Sphere { radius } => Body::new(*pose, SharedShape::ball(radius)),
            };
            out.push(body.of_obstacle(name.clone()));
        }
    }
    out
}

/// How each problem is solved.
#[derive(Clone, Debug)]
pub struct Settings {
    /// The longest extension, as a fraction of the joint space's extent (OMPL: 0.2).
    pub range: f64,
    /// Edges are checked every this fraction of the extent (OMPL: 0.01).
    pub resolution: f64,
    /// The time each problem may take.
    pub timeout: Duration,
    /// The most RRT iterations each problem may take: with a long timeout, a bound that
    /// makes the outcome the same on any machine.
    pub max_iterations: u64,
    pub seed: u64,
    /// The step (rad) every path found is re-checked at.
    pub recheck: f64,
}

impl Default for Settings {
    fn default() -> Settings {
        Settings {
            range: 0.2,
            resolution: 0.01,
            timeout: Duration::from_secs(1),
            max_iterations: u64::MAX,
            seed: 1,
            recheck: 0.01,
        }
    }
}

#[derive(Clone, Debug, PartialEq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// A path was found and, mended where needed, passes the re-check.
    Solved,
    /// No path within the time.
    Failed,
    /// The start or the goal is itself in collision or beyond the limits: no planner can
    /// solve it. The reason, in words.
    Invalid(String),
}

#[derive(Clone, Debug, serde::Serialize)]
pub struct Outcome {
    pub family: String,
    pub name: String,
    pub status: Status,
    /// Planning time: until the RRT's path (the mending not included).
    pub seconds: f64,
    /// State checks made while planning.
    pub checks: u64,
    /// The RRT's raw path collides at the re-check step.
    pub raw_collides: bool,
    /// Time spent mending the raw path's edges that failed the re-check.
    pub mend_seconds: f64,
    /// The final path, from start to goal, in the planned joints (empty unless solved).
    #[serde(skip)]
    pub path: Vec<Vec<f64>>,
}

/// A robot ready for the benchmark: its allowed link pairs by index.
pub struct BenchRobot<'a> {
    pub robot: &'a Robot,
    pub allowed: HashSet<(usize, usize)>,
}

impl<'a> BenchRobot<'a> {
    /// The pairs asmc's own pipeline allows (links bolted together; pairs that collide in
    /// none or nearly all of its sampled configurations, as MoveIt's setup assistant
    /// finds them), and `allowed` on top: the SRDF's pairs, by name (names the robot does
    /// not have are ignored, as MoveIt does). Cached through `world`.
    pub fn new(
        world: &dyn crate::source::World,
        robot: &'a Robot,
        allowed: &[(String, String)],
        seed: u64,
    ) -> BenchRobot<'a> {
        let sampled = super::scene::cached_allowed_collisions(world, robot, &Vec::new(), super::ACM_SAMPLES, seed);
        let mut out = BenchRobot { robot, allowed: sampled };
        out.allow(allowed);
        out
    }

    /// The allowed pairs by name, sorted: what a peer planner needs to check the same.
    pub fn allowed_names(&self) -> Vec<(String, String)> {
        let mut out: Vec<(String, String)> = self
            .allowed
            .iter()
            .filter(|(a, b)| *a < self.robot.links.len() && *b < self.robot.links.len())
            .map(|&(a, b)| (self.robot.links[a].name.clone(), self.robot.links[b].name.clone()))
            .collect();
        out.sort();
        out
    }

    fn allow(&mut self, pairs: &[(String, String)]) {
        let link = |name: &str| self.robot.links.iter().position(|l| l.name == name);
        let found: Vec<(usize, usize)> =
            pairs.iter().filter_map(|(a, b)| Some((link(a)?, link(b)?))).map(|(a, b)| (a.min(b), a.max(b))).collect();
        self.allowed.extend(found);
    }
}

/// The joints a request plans for, and where they start and end.
pub struct Query {
    /// The planned joints, as variable indices.
    pub planned: Vec<usize>,
    /// The full configuration the other joints keep (the start state's values, else zero
    /// within the limits).
    pub full: Vec<f64>,
    pub start: Vec<f64>,
    pub goal: Vec<f64>,
}

impl Query {
    /// A validity test of planned-joint configurations in `scene`: the other joints keep
    /// their values.
    fn validity<'s>(&self, scene: &'s Scene<'s>) -> QueryValidity<'s> {
        QueryValidity { scene, planned: self.planned.clone(), full: self.full.clone(), states: Vec::new() }
    }

    /// The full configuration at `q` of the planned joints.
    fn full_at(&self, q: &[f64]) -> Vec<f64> {
        let mut state = self.full.clone();
        for (k, &v) in self.planned.iter().enumerate() {
            state[v] = q[k];
        }
        state
    }
}

/// [`Query::validity`]: planned joints set into full configurations, one state or a
/// batch at a time.
struct QueryValidity<'s> {
    scene: &'s Scene<'s>,
    planned: Vec<usize>,
    full: Vec<f64>,
    /// Full configurations of a batch, one after another.
    states: Vec<f64>,
}

impl rrt::Validity for QueryValidity<'_> {
    fn valid(&mut self, q: &[f64]) -> bool {
        for (k, &v) in self.planned.iter().enumerate() {
            self.full[v] = q[k];
        }
        self.scene.valid(&self.full, &Vec::new(), &Vec::new())
    }

    fn all_valid(&mut self, states: &[&[f64]]) -> bool {
        let dims = self.full.len();
        for chunk in states.chunks(rrt::BATCH) {
            self.states.clear();
            for q in chunk {
                for (k, &v) in self.planned.iter().enumerate() {
                    self.full[v] = q[k];
                }
                self.states.extend_from_slice(&self.full);
            }
            let mut full: [&[f64]; rrt::BATCH] = [&[]; rrt::BATCH];
            for (slot, q) in full.iter_mut().zip(self.states.chunks_exact(dims)) {
                *slot = q;
            }
            if !self.scene.all_valid(&full[..chunk.len()], &Vec::new(), &Vec::new()) {
                return false;
            }
        }
        true
    }
}

pub fn query(robot: &Robot, request: &MotionRequest) -> Result<Query, String> {
    let index = |name: &str| robot.variables.iter().position(|v| v.name == name);
    let mut planned = Vec::with_capacity(request.goal.len());
    let mut goal = Vec::with_capacity(request.goal.len());
    for (name, value) in &request.goal {
        let v = index(name).ok_or_else(|| format!("the goal names joint `{name}`, which the robot does not move"))?;
        planned.push(v);
        goal.push(*value);
    }
    let mut full: Vec<f64> = robot.variables.iter().map(|v| 0.0f64.clamp(v.lower, v.upper)).collect();
    for (name, value) in &request.start {
        if let Some(v) = index(name) {
            full[v] = *value;
        }
    }
    let start = planned.iter().map(|&v| full[v]).collect();
    Ok(Query { planned, full, start, goal })
}

/// The scene of a problem for the robot: its obstacles, and the robot's allowed pairs
/// with the scene's own on top.
pub fn scene_of<'a>(bench: &BenchRobot<'a>, problem: &Problem) -> Scene<'a> {
    let robot = bench.robot;
    let link = |name: &str| robot.links.iter().position(|l| l.name == name);
    let mut allowed = bench.allowed.clone();
    allowed.extend(
        problem.scene.allowed.iter().filter_map(|(a, b)| Some((link(a)?, link(b)?))).map(|(a, b)| (a.min(b), a.max(b))),
    );
    Scene::new(robot, Pose::identity(), bodies(&problem.scene), &allowed)
}

/// Whether `path` (in the request's planned joints) runs from the problem's start to its
/// goal within the limits and free of collisions, checked every `step` along each edge:
/// the check a path reported solved must pass.
pub fn path_is_free(bench: &BenchRobot, problem: &Problem, path: &[Vec<f64>], step: f64) -> bool {
    let Ok(query) = query(bench.robot, &problem.request) else { return false };
    let scene = scene_of(bench, problem);
    let mut valid = query.validity(&scene);
    let (start, goal) = (&query.start, &query.goal);
    path.first() == Some(start)
        && path.last() == Some(goal)
        && valid.valid(start)
        && path.windows(2).all(|pair| rrt::edge_valid(&pair[0], &pair[1], step, &mut valid))
}

/// Solves one problem.
pub fn solve(bench: &BenchRobot, problem: &Problem, settings: &Settings) -> Result<Outcome, String> {
    let robot = bench.robot;
    let query = query(robot, &problem.request)?;
    let (planned, start, goal) = (&query.planned, &query.start, &query.goal);
    let scene = scene_of(bench, problem);
    let mut outcome = Outcome {
        family: problem.family.clone(),
        name: problem.name.clone(),
        status: Status::Failed,
        seconds: 0.0,
        checks: 0,
        raw_collides: false,
        mend_seconds: 0.0,
        path: Vec::new(),
    };
    let mut valid = query.validity(&scene);
    let names = |_: usize| String::new();
    for (which, q) in [("start", start), ("goal", goal)] {
        if !valid.valid(q) {
            let why = scene.explain(&query.full_at(q), &Vec::new(), &Vec::new(), &names).unwrap_or_default();
            outcome.status = Status::Invalid(format!("the {which} is not valid: {why}"));
            return Ok(outcome);
        }
    }
    let bounds: Vec<(f64, f64)> =
        planned.iter().map(|&v| (robot.variables[v].lower, robot.variables[v].upper)).collect();
    let extent = bounds.iter().map(|(lo, hi)| (hi - lo).powi(2)).sum::<f64>().sqrt();
    let checks_before = scene.checks.get();
    let began = Instant::now();
    let rrt_settings = rrt::Settings {
        range: settings.range * extent,
        resolution: settings.resolution * extent,
        deadline: began + settings.timeout,
        max_iterations: settings.max_iterations,
        cancel: Cancel::new(),
    };
    let mut rng = Rng::new(settings.seed);
    let found = rrt::plan(start, goal, &bounds, &rrt_settings, &mut rng, &mut valid, &mut rrt::Counts::default());
    outcome.seconds = began.elapsed().as_secs_f64();
    outcome.checks = scene.checks.get() - checks_before;
    let Some(raw) = found else { return Ok(outcome) };
    // The re-check, and the mending of each edge that fails it at the fine step.
    let mending = Instant::now();
    let fine = rrt::Settings {
        range: settings.range * extent,
        resolution: settings.recheck,
        deadline: mending + settings.timeout,
        max_iterations: settings.max_iterations,
        cancel: Cancel::new(),
    };
    let mut path = vec![raw[0].clone()];
    for pair in raw.windows(2) {
        if rrt::edge_valid(&pair[0], &pair[1], settings.recheck, &mut valid) {
            path.push(pair[1].clone());
            continue;
        }
        outcome.raw_collides = true;
        match rrt::plan(&pair[0], &pair[1], &bounds, &fine, &mut rng, &mut valid, &mut rrt::Counts::default()) {
            Some(detour) => path.extend(detour.into_iter().skip(1)),
            None => {
                outcome.mend_seconds = mending.elapsed().as_secs_f64();
                return Ok(outcome);
            }
        }
    }
    outcome.mend_seconds = mending.elapsed().as_secs_f64();
    outcome.status = Status::Solved;
    outcome.path = path;
    Ok(outcome)
}

/// The figures of one scene family (or of all).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Summary {
    pub family: String,
    pub problems: usize,
    /// Problems whose start and goal are valid.
    pub valid: usize,
    pub solved: usize,
    /// Planning time of the solved problems, seconds.
    pub median: f64,
    pub p95: f64,
    pub max: f64,
    /// State checks per second of planning, over every valid problem.
    pub checks_per_second: f64,
    /// Solved problems whose raw path collided at the re-check step (and was mended).
    pub raw_collides: usize,
}

/// The problems as plain text for a peer planner (`benches/peers/`), with the same
/// spheres, link pairs, obstacles, start and goal asmc plans with: the arm
/// ([`super::spheres::SphereArm::peer_text`]), then per problem `problem FAMILY NAME`,
/// `planned` variable indices, the full `start` and `goal` configurations, `bounds` of the
/// planned joints, and its obstacles (`box x y z qw qx qy qz hx hy hz`, `cylinder x y z
/// qw qx qy qz half_height radius` along its z axis, `sphere x y z r`). `None` unless the
/// robot is made of spheres.
pub fn peer_text(bench: &BenchRobot, problems: &[Problem]) -> Option<String> {
    let robot = bench.robot;
    let side = robot.links.len() + 1;
    let mut table = vec![false; side * side];
    for &(a, b) in &bench.allowed {
        table[a * side + b] = true;
        table[b * side + a] = true;
    }
    let arm = super::spheres::SphereArm::new(robot, Pose::identity(), &[], &|a, b| table[a * side + b])?;
    let mut out = format!("asmc-peer 1\nvariables {}\n{}", robot.variables.len(), arm.peer_text());
    let list = |v: &[f64]| v.iter().map(|x| x.to_string()).collect::<Vec<_>>().join(" ");
    for problem in problems {
        let Ok(query) = query(robot, &problem.request) else { continue };
        let mut goal = query.full.clone();
        for (k, &v) in query.planned.iter().enumerate() {
            goal[v] = query.goal[k];
        }
        let planned: Vec<String> = query.planned.iter().map(|v| v.to_string()).collect();
        let bounds: Vec<String> = query
            .planned
            .iter()
            .map(|&v| format!("{} {}", robot.variables[v].lower, robot.variables[v].upper))
            .collect();
        out.push_str(&format!(
            "problem {} {}\nplanned {} {}\nstart {}\ngoal {}\nbounds {}\n",
            problem.family,
            problem.name,
            planned.len(),
            planned.join(" "),
            list(&query.full),
            list(&goal),
            bounds.join(" ")
        ));
        let solids: usize = problem.scene.objects.iter().map(|o| o.primitives.len()).sum();
        out.push_str(&format!("obstacles {solids}\n"));
        for (pose, primitive) in problem.scene.objects.iter().flat_map(|o| &o.primitives) {
            let t = pose.translation.vector;
            let q = pose.rotation;
            let at = format!("{} {} {} {} {} {} {}", t.x, t.y, t.z, q.w, q.i, q.j, q.k);
            out.push_str(&match primitive {
                Primitive::Box { half } => format!("box {at} {} {} {}\n", half.x, half.y, half.z),
                Primitive::Cylinder { half_height, radius } => format!("cylinder {at} {half_height} {radius}\n"),
                Primitive::Sphere { radius } => format!("sphere {} {} {} {radius}\n", t.x, t.y, t.z),
            });
        }
    }
    Some(out)
}

/// Every outcome as a JSON array, one object per problem (its path left out).
pub fn outcomes_json(outcomes: &[Outcome]) -> String {
    let mut text = serde_json::to_string_pretty(outcomes).unwrap_or_else(|_| "[]".to_string());
    text.push('\n');
    text
}

/// The value at fraction `q` of sorted `values` (nearest rank).
fn quantile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return 0.0;
    }
    let rank = ((q * sorted.len() as f64).ceil() as usize).clamp(1, sorted.len());
    sorted[rank - 1]
}

/// Per family, in name order, then `all` over every outcome.
pub fn summarise(outcomes: &[Outcome]) -> Vec<Summary> {
    let mut families: BTreeMap<&str, Vec<&Outcome>> = BTreeMap::new();
    for o in outcomes {
        families.entry(o.family.as_str()).or_default().push(o);
    }
    let one = |family: &str, list: &[&Outcome]| {
        let mut times: Vec<f64> = list.iter().filter(|o| o.status == Status::Solved).map(|o| o.seconds).collect();
        times.sort_by(f64::total_cmp);
        let valid: Vec<&&Outcome> = list.iter().filter(|o| !matches!(o.status, Status::Invalid(_))).collect();
        let planning: f64 = valid.iter().map(|o| o.seconds).sum();
        let checks: u64 = valid.iter().map(|o| o.checks).sum();
        Summary {
            family: family.to_string(),
            problems: list.len(),
            valid: valid.len(),
            solved: times.len(),
            median: quantile(&times, 0.5),
            p95: quantile(&times, 0.95),
            max: times.last().copied().unwrap_or(0.0),
            checks_per_second: if planning > 0.0 { checks as f64 / planning } else { 0.0 },
            raw_collides: list.iter().filter(|o| o.status == Status::Solved && o.raw_collides).count(),
        }
    };
    let mut out: Vec<Summary> = families.iter().map(|(f, list)| one(f, list)).collect();
    let all: Vec<&Outcome> = outcomes.iter().collect();
    out.push(one("all", &all));
    out
}

/// The summaries as a table.
pub fn table(summaries: &[Summary]) -> String {
    let mut out = format!(
        "{:<24} {:>8} {:>9} {:>10} {:>10} {:>10} {:>12} {:>9}\n",
        "family", "solved", "of valid", "median ms", "p95 ms", "max ms", "checks/s", "raw hits"
    );
    for s in summaries {
        let share = if s.solved > 0 { 100.0 * s.raw_collides as f64 / s.solved as f64 } else { 0.0 };
        out.push_str(&format!(
            "{:<24} {:>8} {:>9} {:>10.3} {:>10.3} {:>10.3} {:>12.0} {:>8.0}%\n",
            s.family,
            s.solved,
            format!("{}/{}", s.valid, s.problems),
            s.median * 1e3,
            s.p95 * 1e3,
            s.max * 1e3,
            s.checks_per_second,
            share
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_take_the_nearest_rank() {
        let v = [1.0, 2.0, 3.0, 4.0];
        assert_eq!(quantile(&v, 0.5), 2.0);
        assert_eq!(quantile(&v, 0.95), 4.0);
        assert_eq!(quantile(&[], 0.5), 0.0);
    }

    #[test]
    fn scenes_pair_with_the_requests_of_their_folder() {
        let scene = "world:\n  collision_objects: []\n".to_string();
        let request =
            "goal_constraints:\n  - joint_constraints:\n      - joint_name: a\n        position: 1\n".to_string();
        let files = vec![
            ("p/box_x/scene0001.yaml".to_string(), scene.clone()),
            ("p/box_x/request0001.yaml".to_string(), request.clone()),
            ("p/cage_x/request0001.yaml".to_string(), request),
            ("p/cage_x/scene0002.yaml".to_string(), scene),
            ("p/README.md".to_string(), String::new()),
        ];
        let (problems, errors) = problems(&files);
        assert_eq!(problems.len(), 1);
        assert_eq!((problems[0].family.as_str(), problems[0].name.as_str()), ("box_x", "0001"));
        assert_eq!(errors.len(), 2, "{errors:?}");
        assert!(errors.iter().any(|e| e.contains("cage_x/scene0002.yaml") && e.contains("request0002")));
    }
}
