//! Trajectories re-checked before they are written: each starts where the last ended
//! (the first at home), time runs forward, joints stay within their position, velocity
//! and acceleration limits, the points' velocities lead from each point to the next, the
//! tool reaches the part's place, and the arm is collision-free between points, checked
//! every `step` ([`crate::motion::verification_step`]: a quarter of the planning
//! resolution, or of the default one when that is finer), with what it carries and what
//! stands in the cell at that moment.

use rayon::prelude::*;

use crate::diag::{Code, Diagnostic};
use crate::motion::robot::Variable;
use crate::motion::trajectory::Point;
use crate::motion::{ActionMotion, Arm, Motions, Phase, Task};

/// The slack on limits.
const SLACK: f64 = 1e-6;
/// The tool must reach the place within 1 mm.
const PLACE_TOLERANCE: f64 = 1e-3;

/// The problems of `motions`, collisions checked every `step` of joint-space distance,
/// which also bounds how far the velocities may carry the arm off the next point.
/// The actions are checked in parallel, each on its own; their problems come in the
/// actions' order.
pub fn verify(arm: &Arm, tasks: &[Task], motions: &Motions, step: f64) -> Vec<Diagnostic> {
    verify_with(arm, tasks, motions, step, true)
}

/// [`verify`] without the collision check, for trajectories [`collision`] passed as the
/// planner made them (it screens each action with it, so that an action that fails is
/// planned again rather than the compile failing): each collision check runs once.
pub fn verify_screened(arm: &Arm, tasks: &[Task], motions: &Motions, step: f64) -> Vec<Diagnostic> {
    verify_with(arm, tasks, motions, step, false)
}

fn verify_with(arm: &Arm, tasks: &[Task], motions: &Motions, step: f64, collisions: bool) -> Vec<Diagnostic> {
    let ends: Vec<Vec<f64>> = std::iter::once(arm.home.clone())
        .chain(motions.actions.iter().map(|m| m.points.last().map(|p| p.positions.clone()).unwrap_or_default()))
        .collect();
    let actions: Vec<(usize, (&Task, &ActionMotion))> = tasks.iter().zip(&motions.actions).enumerate().collect();
    actions
        .par_iter()
        .map(|&(k, (task, motion))| verify_action(arm, task, motion, &ends[k], step, collisions))
        .collect::<Vec<_>>()
        .concat()
}

/// The problems of one action's trajectory, which must start at `previous_end`.
fn verify_action(
    arm: &Arm,
    task: &Task,
    motion: &ActionMotion,
    previous_end: &[f64],
    step: f64,
    collisions: bool,
) -> Vec<Diagnostic> {
    let robot = &arm.robot;
    let mut out = Vec::new();
    let fail = |message: String| {
        Diagnostic::new(Code::PlanInvalid, task.span, message)
            .label("this action's trajectory")
            .help("asmc never writes such a trajectory; please report this")
    };
    let Some(first) = motion.points.first() else {
        out.push(fail(format!("`{}` has an empty trajectory", task.name)));
        return out;
    };
    if crate::motion::ik::distance(&first.positions, previous_end) > 1e-9 {
        out.push(fail(format!("the trajectory of `{}` does not start where the last one ended", task.name)));
    }
    for pair in motion.points.windows(2) {
        if pair[1].time <= pair[0].time {
            out.push(fail(format!("the trajectory of `{}` goes back in time", task.name)));
            break;
        }
    }
    for p in &motion.points {
        for (k, v) in robot.variables.iter().enumerate() {
            let outside = !v.continuous && (p.positions[k] < v.lower - SLACK || p.positions[k] > v.upper + SLACK);
            if outside || p.velocities[k].abs() > v.velocity * (1.0 + SLACK) + SLACK {
                out.push(fail(format!("the trajectory of `{}` exceeds the limits of joint `{}`", task.name, v.name)));
            }
        }
    }
    for problem in dynamics(&motion.points, &robot.variables, step) {
        out.push(fail(match problem {
            Dynamics::Acceleration(k) => format!(
                "the trajectory of `{}` exceeds the acceleration limit of joint `{}`",
                task.name, robot.variables[k].name
            ),
            Dynamics::Drift => {
                format!("the velocities of `{}`'s trajectory do not lead from one point to the next", task.name)
            }
        }));
    }
    let at_place =
        motion.points.get(motion.place_index).map(|p| arm.base * robot.flange_pose(&p.positions) * task.flange_t_tcp);
    let reached =
        at_place.is_some_and(|tcp| (tcp.translation.vector - task.place.translation.vector).norm() < PLACE_TOLERANCE);
    if !reached {
        out.push(fail(format!("the trajectory of `{}` does not bring the tool to its place", task.name)));
    }
    // The gripper closes at rest at the pick, and opens at rest at the place.
    let starts = |phase: Phase| motion.phases.iter().find(|(_, p)| *p == phase).map(|(at, _)| *at);
    let at_rest_at = |index: Option<usize>, target: &crate::model::Pose| {
        index.and_then(|i| motion.points.get(i)).is_some_and(|p| {
            let tcp = arm.base * robot.flange_pose(&p.positions) * task.flange_t_tcp;
            p.velocities.iter().all(|v| v.abs() <= SLACK)
                && (tcp.translation.vector - target.translation.vector).norm() < PLACE_TOLERANCE
        })
    };
    if !at_rest_at(starts(Phase::Holding), &task.pick) {
        out.push(fail(format!("the gripper of `{}` does not close at rest at the pick", task.name)));
    }
    if starts(Phase::Released) != Some(motion.place_index) || !at_rest_at(starts(Phase::Released), &task.place) {
        out.push(fail(format!("the gripper of `{}` does not open at rest at the place", task.name)));
    }
    if let Some(contact) = collisions.then(|| collision(arm, task, motion, step)).flatten() {
        out.push(fail(format!("the arm collides during the action of `{}`: {contact}", task.name)));
    }
    out
}

#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Dynamics {
    /// This joint's velocity changes faster than its limit between two points.
    Acceleration(usize),
    /// The velocities, changing at a constant rate between two points, would carry the
    /// arm elsewhere than the second point.
    Drift,
}

/// How the trajectory fails to move as a robot can, each kind of failure once: between
/// consecutive points, the change of each joint's velocity over the time between them
/// must stay within its acceleration limit, and the velocities, changing at a constant
/// rate, must carry the arm to the next point within `tolerance` (joint-space distance).
/// The second rule is what gives the first its meaning: without it, points could claim
/// any velocities at all.
pub fn dynamics(points: &[Point], variables: &[Variable], tolerance: f64) -> Vec<Dynamics> {
    let mut out = Vec::new();
    for pair in points.windows(2) {
        let (a, b) = (&pair[0], &pair[1]);
        let dt = b.time - a.time;
        if dt <= 0.0 {
            // Reported as time going backwards.
            continue;
        }
        for (k, v) in variables.iter().enumerate() {
            let accel = (b.velocities[k] - a.velocities[k]).abs() / dt;
            let problem = Dynamics::Acceleration(k);
            if accel > v.acceleration() * (1.0 + SLACK) + SLACK && !out.contains(&problem) {
                out.push(problem);
            }
        }
        let drift = (0..variables.len())
            .map(|k| (b.positions[k] - a.positions[k] - 0.5 * (a.velocities[k] + b.velocities[k]) * dt).powi(2))
            .sum::<f64>()
            .sqrt();
        if drift > tolerance + SLACK && !out.contains(&Dynamics::Drift) {
            out.push(Dynamics::Drift);
        }
    }
    out
}

/// The first collision of the trajectory, checked every `step` of joint-space distance
/// between its points against the world of its phase, in words.
pub fn collision(arm: &Arm, task: &Task, motion: &ActionMotion, step: f64) -> Option<String> {
    let before = task.scene(arm, false);
    let after = task.scene(arm, true);
    let no_held = Vec::new();
    let phase_at = |i: usize| motion.phases.iter().rev().find(|(from, _)| *from <= i).map_or(Phase::Empty, |p| p.1);
    let mut q: Vec<f64> = Vec::new();
    for (i, pair) in motion.points.windows(2).enumerate() {
        let phase = phase_at(i);
        let (scene, held) = match phase {
            Phase::Empty => (&before, &no_held),
            Phase::Holding => (&before, &task.held),
            Phase::Released => (&after, &no_held),
        };
        let (a, b) = (&pair[0].positions, &pair[1].positions);
        let n = (crate::motion::ik::distance(a, b) / step).ceil().max(1.0) as usize;
        // A segment's first state is the last one's end, checked already in the same
        // world unless the phase changed there.
        let checked_before = i > 0 && phase_at(i - 1) == phase;
        for s in usize::from(checked_before)..=n {
            let t = s as f64 / n as f64;
            q.clear();
            q.extend(a.iter().zip(b).map(|(x, y)| x + (y - x) * t));
            if let Some(contact) = scene.explain(&q, &task.tool, held, &|i| task.part_name(i)) {
                return Some(contact);
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    fn joints() -> Vec<Variable> {
        ["a", "b"]
            .iter()
            .map(|name| Variable { name: name.to_string(), lower: -3.0, upper: 3.0, velocity: 1.0, continuous: false })
            .collect()
    }

    fn point(positions: [f64; 2], velocities: [f64; 2], time: f64) -> Point {
        Point { positions: positions.to_vec(), velocities: velocities.to_vec(), time }
    }

    #[test]
    fn constant_acceleration_within_the_limits_passes() {
        // 2 rad/s² (twice the velocity limit) up to 1 rad/s and down again.
        let points = [
            point([0.0, 0.0], [0.0, 0.0], 0.0),
            point([0.25, 0.0], [1.0, 0.0], 0.5),
            point([0.5, 0.0], [0.0, 0.0], 1.0),
        ];
        assert_eq!(dynamics(&points, &joints(), 1e-6), vec![]);
    }

    #[test]
    fn a_turn_at_speed_is_an_acceleration_and_velocities_that_lie_drift() {
        // At speed along `a` at the corner, at speed along `b` 0.1 s later.
        let turn = [point([1.0, 0.0], [1.0, 0.0], 0.0), point([1.0, 0.1], [0.0, 1.0], 0.1)];
        assert_eq!(
            dynamics(&turn, &joints(), 1e-3),
            vec![Dynamics::Acceleration(0), Dynamics::Acceleration(1), Dynamics::Drift]
        );
        // Moving, while every point claims to be at rest.
        let still = [point([0.0, 0.0], [0.0, 0.0], 0.0), point([0.5, 0.0], [0.0, 0.0], 1.0)];
        assert_eq!(dynamics(&still, &joints(), 1e-3), vec![Dynamics::Drift]);
    }
}
