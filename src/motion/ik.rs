//! Inverse kinematics: damped least squares on the flange pose, within the joint limits,
//! from several seeds; the solution nearest the previous configuration wins.

use nalgebra::{DMatrix, DVector, Vector3};

use super::rng::Rng;
use super::robot::Robot;
use crate::model::Pose;

/// Position and orientation tolerances of a solution: 10 µm and 0.1 mrad.
pub const POSITION_TOLERANCE: f64 = 1e-5;
pub const ANGLE_TOLERANCE: f64 = 1e-4;
const ITERATIONS: usize = 200;
const DAMPING: f64 = 0.02;
/// The longest step in joint space per iteration, radians (or metres).
const MAX_STEP: f64 = 0.4;
/// How far each step of [`toward_rest`] moves a redundant arm towards its rest, and at
/// most how many steps it takes.
const NULL_SPACE_GAIN: f64 = 0.3;
const NULL_SPACE_STEPS: usize = 20;

/// The 6-vector from `current` to `target`: position, then rotation (axis × angle).
fn error(current: &Pose, target: &Pose) -> [f64; 6] {
    let dp = target.translation.vector - current.translation.vector;
    let dr = (target.rotation * current.rotation.inverse()).scaled_axis();
    [dp.x, dp.y, dp.z, dr.x, dr.y, dr.z]
}

fn converged(e: &[f64; 6]) -> bool {
    Vector3::new(e[0], e[1], e[2]).norm() < POSITION_TOLERANCE
        && Vector3::new(e[3], e[4], e[5]).norm() < ANGLE_TOLERANCE
}

/// One solution from `seed`, or `None` if it does not converge within the limits.
/// Levenberg–Marquardt style: a damped least-squares step, accepted only if it reduces
/// the error (else the damping grows), and never longer than `MAX_STEP`.
pub fn solve_from(robot: &Robot, target: &Pose, seed: &[f64]) -> Option<Vec<f64>> {
    let n = robot.variables.len();
    let mut q = seed.to_vec();
    clamp(robot, &mut q);
    let mut current = robot.flange_pose(&q);
    let mut e = error(&current, target);
    let mut damping = DAMPING;
    for _ in 0..ITERATIONS {
        if converged(&e) {
            return Some(q);
        }
        let jacobian = jacobian_at(robot, &q, &current);
        let jt = jacobian.transpose();
        let mut square = &jacobian * &jt;
        for d in 0..6 {
            square[(d, d)] += damping * damping;
        }
        let mut step = jt * square.lu().solve(&DVector::from_column_slice(&e))?;
        let length = step.norm();
        if length > MAX_STEP {
            step *= MAX_STEP / length;
        }
        let mut next = q.clone();
        for k in 0..n {
            next[k] += step[k];
        }
        clamp(robot, &mut next);
        let pose = robot.flange_pose(&next);
        let e_next = error(&pose, target);
        if norm(&e_next) < norm(&e) {
            q = next;
            current = pose;
            e = e_next;
            damping = (damping * 0.5).max(1e-4);
        } else {
            damping *= 4.0;
            if damping > 10.0 {
                break;
            }
        }
    }
    converged(&e).then_some(q)
}

/// The flange's Jacobian at `q` (whose flange pose is `current`), by forward
/// differences: FK is cheap and this works for any tree.
fn jacobian_at(robot: &Robot, q: &[f64], current: &Pose) -> DMatrix<f64> {
    let n = robot.variables.len();
    let h = 1e-7;
    let mut jacobian = DMatrix::<f64>::zeros(6, n);
    for k in 0..n {
        let mut moved = q.to_vec();
        moved[k] += h;
        let d = error(current, &robot.flange_pose(&moved));
        for r in 0..6 {
            jacobian[(r, k)] = d[r] / h;
        }
    }
    jacobian
}

/// For an arm with more joints than the six a pose needs: `q` (a solution for `target`)
/// moved through the joint motion that leaves the flange in place, towards `rest`, as
/// far as that brings it closer (each step projected into the Jacobian's null space and
/// then put back on the target).
pub fn toward_rest(robot: &Robot, target: &Pose, q: Vec<f64>, rest: &[f64]) -> Vec<f64> {
    let n = robot.variables.len();
    if n <= 6 {
        return q;
    }
    let mut q = q;
    for _ in 0..NULL_SPACE_STEPS {
        let current = robot.flange_pose(&q);
        let jacobian = jacobian_at(robot, &q, &current);
        let jt = jacobian.transpose();
        let mut square = &jacobian * &jt;
        for d in 0..6 {
            square[(d, d)] += DAMPING * DAMPING;
        }
        let Some(projector) = square.lu().solve(&jacobian) else { break };
        let null = DMatrix::<f64>::identity(n, n) - &jt * projector;
        let pull = DVector::from_iterator(n, rest.iter().zip(&q).map(|(r, x)| NULL_SPACE_GAIN * (r - x)));
        let step = null * pull;
        let moved: Vec<f64> = q.iter().zip(step.iter()).map(|(x, d)| x + d).collect();
        match solve_from(robot, target, &moved) {
            Some(next) if distance(&next, rest) + 1e-9 < distance(&q, rest) => q = next,
            _ => break,
        }
    }
    q
}

fn norm(e: &[f64; 6]) -> f64 {
    e.iter().map(|v| v * v).sum::<f64>().sqrt()
}

fn clamp(robot: &Robot, q: &mut [f64]) {
    for (x, v) in q.iter_mut().zip(&robot.variables) {
        if !v.continuous {
            *x = x.clamp(v.lower, v.upper);
        }
    }
}

/// Distance in joint space.
pub fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum::<f64>().sqrt()
}

/// Solutions from the previous configuration, then `extra` seeds, then `random` random
/// seeds; of those `valid` accepts, the one nearest `previous`.
pub fn solve_near(
    robot: &Robot,
    target: &Pose,
    previous: &[f64],
    extra: &[&[f64]],
    random: usize,
    rng: &mut Rng,
    valid: &mut dyn FnMut(&[f64]) -> bool,
) -> Option<Vec<f64>> {
    let mut best: Option<(f64, Vec<f64>)> = None;
    let mut consider = |q: Vec<f64>, best: &mut Option<(f64, Vec<f64>)>| {
        // A redundant arm's solution, brought as near the previous configuration as its
        // spare joint motion allows; the solution as found if that one collides.
        let near = toward_rest(robot, target, q.clone(), previous);
        let candidates = if near == q { vec![q] } else { vec![near, q] };
        for q in candidates {
            let d = distance(&q, previous);
            if best.as_ref().is_none_or(|(b, _)| d < *b) && valid(&q) {
                *best = Some((d, q));
                return;
            }
        }
    };
    if let Some(q) = solve_from(robot, target, previous) {
        consider(q, &mut best);
        // The nearest solution is usually the one from the previous configuration.
        if best.is_some() {
            return best.map(|(_, q)| q);
        }
    }
    for seed in extra {
        if let Some(q) = solve_from(robot, target, seed) {
            consider(q, &mut best);
        }
    }
    for _ in 0..random {
        if best.is_some() {
            break;
        }
        let seed: Vec<f64> = robot.variables.iter().map(|v| rng.range(v.lower, v.upper)).collect();
        if let Some(q) = solve_from(robot, target, &seed) {
            consider(q, &mut best);
        }
    }
    // Last, seeds spread evenly over the joint ranges (the same on every run): a redundant
    // arm's solutions lie in families that random seeds can all miss.
    for k in 0..SPREAD_SEEDS {
        if best.is_some() {
            break;
        }
        if let Some(q) = solve_from(robot, target, &spread_seed(robot, k)) {
            consider(q, &mut best);
        }
    }
    best.map(|(_, q)| q)
}

/// How many evenly spread seeds [`solve_near`] tries when the others find nothing.
pub const SPREAD_SEEDS: usize = 32;

/// The `k`-th seed of a low-discrepancy sequence over the joint ranges: joint `j` at the
/// fractional part of `0.5 + k·α_j`, with `α_j` the square root of the `j`-th prime, so
/// that no two joints move in step.
pub fn spread_seed(robot: &Robot, k: usize) -> Vec<f64> {
    const PRIMES: [f64; 10] = [2.0, 3.0, 5.0, 7.0, 11.0, 13.0, 17.0, 19.0, 23.0, 29.0];
    robot
        .variables
        .iter()
        .enumerate()
        .map(|(j, v)| {
            let alpha = PRIMES[j % PRIMES.len()].sqrt() + (j / PRIMES.len()) as f64;
            let fraction = (0.5 + k as f64 * alpha).fract();
            v.lower + fraction * (v.upper - v.lower)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_redundant_arm_is_brought_towards_its_rest_without_moving_the_flange() {
        // The MotionBenchMaker Panda (7 joints), where ../shared is present.
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/data/mbm/panda/panda.urdf");
        if !path.exists() {
            eprintln!("skipped: ../shared/data/mbm is absent");
            return;
        }
        let span = crate::source::Span::new(crate::source::FileId(0), 0, 0);
        let robot = Robot::load(&crate::source::FsWorld, &path, "panda_link8", span)
            .map_err(|d| format!("{d:?}"))
            .expect("loads");
        let home = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];
        let mut rng = Rng::new(3);
        let (mut before, mut after, mut solved) = (0.0, 0.0, 0);
        for _ in 0..60 {
            let q: Vec<f64> = robot.variables.iter().map(|v| rng.range(v.lower, v.upper)).collect();
            let target = robot.flange_pose(&q);
            let Some(found) = solve_from(&robot, &target, &home) else { continue };
            let moved = toward_rest(&robot, &target, found.clone(), &home);
            assert!(converged(&error(&robot.flange_pose(&moved), &target)), "the flange stays on the target");
            assert!(distance(&moved, &home) <= distance(&found, &home) + 1e-12);
            before += distance(&found, &home);
            after += distance(&moved, &home);
            solved += 1;
        }
        assert!(solved > 20, "{solved}");
        assert!(after < before, "nearer home: {after} against {before}");
    }

    #[test]
    fn spread_seeds_cover_each_joint_range_evenly() {
        let path = crate::stdlib::module_path("robots").expect("std::robots").with_file_name("urdf/kr5_sixx.urdf");
        let robot = Robot::load(
            &crate::source::FsWorld,
            &path,
            "flange",
            crate::source::Span::new(crate::source::FileId(0), 0, 0),
        )
        .map_err(|d| format!("{d:?}"))
        .expect("loads");
        let seeds: Vec<Vec<f64>> = (0..SPREAD_SEEDS).map(|k| spread_seed(&robot, k)).collect();
        assert_eq!(seeds, (0..SPREAD_SEEDS).map(|k| spread_seed(&robot, k)).collect::<Vec<_>>(), "deterministic");
        for (j, v) in robot.variables.iter().enumerate() {
            let mut values: Vec<f64> = seeds.iter().map(|s| (s[j] - v.lower) / (v.upper - v.lower)).collect();
            values.sort_by(f64::total_cmp);
            assert!(values.iter().all(|f| (0.0..1.0).contains(f)));
            // No gap wider than a tenth of the range.
            let widest =
                values.windows(2).map(|w| w[1] - w[0]).fold(values[0] + 1.0 - values[values.len() - 1], f64::max);
            assert!(widest < 0.1, "joint {j}: a gap of {widest}");
        }
    }
}
