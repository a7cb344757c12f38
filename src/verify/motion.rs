//! Trajectories re-checked before they are written: each starts where the last ended
//! (the first at home), time runs forward, joints stay within their position and
//! velocity limits, the tool reaches the part's place, and the arm is collision-free
//! between points at four times the planner's resolution, with what it carries and
//! what stands in the cell at that moment.

use crate::diag::{Code, Diagnostic};
use crate::motion::{ActionMotion, Arm, Motions, Phase, Task};

/// How much finer than planning the verifier checks, and the slack on limits.
pub const FINER: f64 = 4.0;
const SLACK: f64 = 1e-6;
/// The tool must reach the place within 1 mm.
const PLACE_TOLERANCE: f64 = 1e-3;

pub fn verify(arm: &Arm, tasks: &[Task], motions: &Motions, resolution: f64) -> Vec<Diagnostic> {
    let robot = &arm.robot;
    let mut out = Vec::new();
    let mut previous_end: Vec<f64> = arm.home.clone();
    for (task, motion) in tasks.iter().zip(&motions.actions) {
        let fail = |message: String| {
            Diagnostic::new(Code::PlanInvalid, task.span, message)
                .label("this action's trajectory")
                .help("asmc never writes such a trajectory; please report this")
        };
        let Some(first) = motion.points.first() else {
            out.push(fail(format!("`{}` has an empty trajectory", task.name)));
            continue;
        };
        if crate::motion::ik::distance(&first.positions, &previous_end) > 1e-9 {
            out.push(fail(format!("the trajectory of `{}` does not start where the last one ended", task.name)));
        }
        previous_end = motion.points.last().map(|p| p.positions.clone()).unwrap_or_default();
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
                    out.push(fail(format!(
                        "the trajectory of `{}` exceeds the limits of joint `{}`",
                        task.name, v.name
                    )));
                }
            }
        }
        let at_place = motion
            .points
            .get(motion.place_index)
            .map(|p| arm.base * robot.flange_pose(&p.positions) * task.flange_t_tcp);
        let reached = at_place
            .is_some_and(|tcp| (tcp.translation.vector - task.place.translation.vector).norm() < PLACE_TOLERANCE);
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
        if let Some(contact) = first_collision(arm, task, motion, resolution / FINER) {
            out.push(fail(format!("the arm collides during the action of `{}`: {contact}", task.name)));
        }
    }
    out
}

/// The first collision of the trajectory, checked every `step` of joint-space distance
/// between its points against the world of its phase, in words.
pub fn first_collision(arm: &Arm, task: &Task, motion: &ActionMotion, step: f64) -> Option<String> {
    let before = task.scene(arm, false);
    let after = task.scene(arm, true);
    let no_held = Vec::new();
    let phase_at = |i: usize| motion.phases.iter().rev().find(|(from, _)| *from <= i).map_or(Phase::Empty, |p| p.1);
    for (i, pair) in motion.points.windows(2).enumerate() {
        let (scene, held) = match phase_at(i) {
            Phase::Empty => (&before, &no_held),
            Phase::Holding => (&before, &task.held),
            Phase::Released => (&after, &no_held),
        };
        let (a, b) = (&pair[0].positions, &pair[1].positions);
        let n = (crate::motion::ik::distance(a, b) / step).ceil().max(1.0) as usize;
        for s in 0..=n {
            let t = s as f64 / n as f64;
            let q: Vec<f64> = a.iter().zip(b).map(|(x, y)| x + (y - x) * t).collect();
            if let Some(contact) = scene.collision(&q, &task.tool, held) {
                let names = |i: usize| task.part_names.get(i).cloned().unwrap_or_default();
                return Some(scene.describe(&contact, &names));
            }
        }
    }
    None
}
