//! From a path to a trajectory: random shortcutting, then timing. A path is timed as one
//! trapezoidal profile along its length in joint space, so every joint stays within its
//! velocity and acceleration limits and the arm stops only at the path's ends.

use super::ik::distance;
use super::rng::Rng;
use super::rrt::edge_valid;

#[derive(Clone, Debug, PartialEq)]
pub struct Point {
    pub positions: Vec<f64>,
    pub velocities: Vec<f64>,
    pub time: f64,
}

/// Replaces sub-paths by straight segments where those are valid, `attempts` times.
pub fn shortcut(
    path: &mut Vec<Vec<f64>>,
    attempts: usize,
    resolution: f64,
    rng: &mut Rng,
    valid: &mut dyn FnMut(&[f64]) -> bool,
) {
    for _ in 0..attempts {
        if path.len() < 3 {
            return;
        }
        let i = rng.below(path.len() - 2);
        let j = i + 2 + rng.below(path.len() - i - 2);
        if edge_valid(&path[i], &path[j], resolution, valid) {
            path.drain(i + 1..j);
        }
    }
}

/// Timing of `path` starting at `start_time`: one trapezoid along its joint-space length,
/// its speed limited by the joint whose limits bind first on any segment.
pub fn time_path(path: &[Vec<f64>], max_velocity: &[f64], max_acceleration: &[f64], start_time: f64) -> Vec<Point> {
    let n = path.first().map_or(0, Vec::len);
    let mut lengths = vec![0.0];
    let mut speed = f64::INFINITY;
    let mut accel = f64::INFINITY;
    for pair in path.windows(2) {
        let d = distance(&pair[0], &pair[1]);
        lengths.push(lengths.last().copied().unwrap_or(0.0) + d);
        if d <= 0.0 {
            continue;
        }
        for k in 0..n {
            let rate = (pair[1][k] - pair[0][k]).abs() / d;
            if rate > 0.0 {
                speed = speed.min(max_velocity[k] / rate);
                accel = accel.min(max_acceleration[k] / rate);
            }
        }
    }
    let total = lengths.last().copied().unwrap_or(0.0);
    if total <= 0.0 || !speed.is_finite() {
        let q = path.first().cloned().unwrap_or_default();
        return vec![Point { velocities: vec![0.0; q.len()], positions: q, time: start_time }];
    }
    // Accelerate for `ta`, cruise at `v`, decelerate for `ta`.
    let (v, ta) = if speed * speed / accel >= total {
        ((total * accel).sqrt(), (total / accel).sqrt())
    } else {
        (speed, speed / accel)
    };
    let cruise = (total - v * ta) / v;
    let duration = 2.0 * ta + cruise.max(0.0);
    // Arc length at time t, and speed along the path.
    let at = |t: f64| -> (f64, f64) {
        if t < ta {
            (0.5 * accel * t * t, accel * t)
        } else if t < ta + cruise {
            (0.5 * v * ta + v * (t - ta), v)
        } else {
            let r = (duration - t).max(0.0);
            (total - 0.5 * accel * r * r, accel * r)
        }
    };
    // Time at arc length s (the inverse of `at`).
    let time_of = |s: f64| -> f64 {
        let s1 = 0.5 * v * ta;
        if s <= s1 {
            (2.0 * s / accel).sqrt()
        } else if s <= total - s1 {
            ta + (s - s1) / v
        } else {
            duration - (2.0 * (total - s).max(0.0) / accel).sqrt()
        }
    };
    let sample = |s: f64, speed: f64| -> (Vec<f64>, Vec<f64>) {
        let k = lengths.partition_point(|&l| l < s).clamp(1, path.len() - 1);
        let (a, b) = (&path[k - 1], &path[k]);
        let seg = lengths[k] - lengths[k - 1];
        let f = if seg > 0.0 { ((s - lengths[k - 1]) / seg).clamp(0.0, 1.0) } else { 1.0 };
        let positions = (0..n).map(|j| a[j] + (b[j] - a[j]) * f).collect();
        let velocities = (0..n).map(|j| if seg > 0.0 { (b[j] - a[j]) / seg * speed } else { 0.0 }).collect();
        (positions, velocities)
    };
    let mut times: Vec<f64> = lengths.iter().map(|&s| time_of(s)).collect();
    times.extend([ta, ta + cruise.max(0.0)]);
    times.sort_by(f64::total_cmp);
    times.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
    times
        .into_iter()
        .map(|t| {
            let (s, speed) = at(t);
            let (positions, velocities) = sample(s, speed);
            Point { positions, velocities, time: start_time + t }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn timing_respects_the_limits_and_ends_at_rest() {
        let path = vec![vec![0.0, 0.0], vec![1.0, 0.5], vec![2.0, 0.0]];
        let points = time_path(&path, &[1.0, 0.2], &[2.0, 2.0], 3.0);
        assert_eq!(points.first().map(|p| p.time), Some(3.0));
        assert_eq!(points.first().map(|p| p.positions.clone()), Some(vec![0.0, 0.0]));
        let last = points.last().expect("points");
        assert!((last.positions[0] - 2.0).abs() < 1e-9 && last.positions[1].abs() < 1e-9);
        assert!(last.velocities.iter().all(|v| v.abs() < 1e-9));
        for p in &points {
            assert!(p.velocities[0].abs() <= 1.0 + 1e-9 && p.velocities[1].abs() <= 0.2 + 1e-9, "{p:?}");
        }
        for pair in points.windows(2) {
            assert!(pair[1].time > pair[0].time);
            // The average speed between points stays within the limits too.
            let dt = pair[1].time - pair[0].time;
            assert!((pair[1].positions[1] - pair[0].positions[1]).abs() / dt <= 0.2 + 1e-6);
        }
    }
}
