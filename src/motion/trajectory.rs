//! From a path to a trajectory: random shortcutting, smoothing, then timing. A path is
//! timed as one trapezoidal profile along its length in joint space, so every joint stays
//! within its velocity and acceleration limits and the arm stops only at the path's ends.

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

/// Rounds the corners of `path` as OMPL's `smoothBSpline` does: each pass splits every
/// edge at its midpoint and moves each older waypoint halfway towards the midpoint of its
/// two new neighbours (cubic B-spline subdivision), a move kept only if both of its new
/// edges are valid at `resolution`. Afterwards waypoints that lie within `tolerance` of
/// a straight edge joining their neighbours are dropped, where that edge is valid too.
/// The ends never move, and no random choice is made.
pub fn smooth(
    path: &mut Vec<Vec<f64>>,
    passes: usize,
    tolerance: f64,
    resolution: f64,
    valid: &mut dyn FnMut(&[f64]) -> bool,
) {
    if path.len() < 3 {
        return;
    }
    // Moves shorter than this change nothing the collision checker or the timing sees.
    let negligible = resolution * 1e-3;
    let mut current = path.clone();
    let mut changed = false;
    for _ in 0..passes {
        let mut next = Vec::with_capacity(2 * current.len() - 1);
        for pair in current.windows(2) {
            next.push(pair[0].clone());
            next.push(pair[0].iter().zip(&pair[1]).map(|(a, b)| 0.5 * (a + b)).collect());
        }
        next.extend(current.last().cloned());
        let mut moved = false;
        // The older waypoints are at even indices; their neighbours are new midpoints,
        // which lie on edges already known to be valid.
        for i in (2..next.len() - 1).step_by(2) {
            let target: Vec<f64> =
                (0..next[i].len()).map(|k| 0.5 * next[i][k] + 0.25 * (next[i - 1][k] + next[i + 1][k])).collect();
            if distance(&target, &next[i]) <= negligible {
                continue;
            }
            if edge_valid(&next[i - 1], &target, resolution, valid)
                && edge_valid(&target, &next[i + 1], resolution, valid)
            {
                next[i] = target;
                moved = true;
            }
        }
        if !moved {
            break;
        }
        current = next;
        changed = true;
    }
    if changed {
        *path = simplify(&current, tolerance, resolution, valid);
    }
}

/// `path` with the waypoints dropped that lie within `tolerance` of a valid straight
/// edge between the waypoints kept on either side of them.
fn simplify(
    path: &[Vec<f64>],
    tolerance: f64,
    resolution: f64,
    valid: &mut dyn FnMut(&[f64]) -> bool,
) -> Vec<Vec<f64>> {
    let mut out = vec![path[0].clone()];
    let mut anchor = 0;
    while anchor + 1 < path.len() {
        let mut end = anchor + 1;
        while end + 1 < path.len()
            && (anchor + 1..=end).all(|m| off_chord(&path[m], &path[anchor], &path[end + 1]) <= tolerance)
        {
            end += 1;
        }
        // An existing edge needs no check; a new one might graze what the path avoided.
        while end > anchor + 1 && !edge_valid(&path[anchor], &path[end], resolution, valid) {
            end -= 1;
        }
        out.push(path[end].clone());
        anchor = end;
    }
    out
}

/// The distance from `p` to the segment from `a` to `b`.
fn off_chord(p: &[f64], a: &[f64], b: &[f64]) -> f64 {
    let ab: Vec<f64> = a.iter().zip(b).map(|(x, y)| y - x).collect();
    let length2: f64 = ab.iter().map(|x| x * x).sum();
    let along: f64 = p.iter().zip(a).zip(&ab).map(|((p, a), d)| (p - a) * d).sum();
    let t = if length2 > 0.0 { (along / length2).clamp(0.0, 1.0) } else { 0.0 };
    p.iter().zip(a).zip(&ab).map(|((p, a), d)| (p - (a + d * t)).powi(2)).sum::<f64>().sqrt()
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

    fn length(path: &[Vec<f64>]) -> f64 {
        path.windows(2).map(|p| distance(&p[0], &p[1])).sum()
    }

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

    /// Two discs the zig-zag below passes over, 0.3 below its peaks.
    fn clear(q: &[f64]) -> bool {
        [(1.0, 0.3), (3.0, 0.3)].iter().all(|(x, y)| ((q[0] - x).powi(2) + (q[1] - y).powi(2)).sqrt() > 0.4)
    }

    fn zig_zag() -> Vec<Vec<f64>> {
        vec![vec![0.0, 0.0], vec![1.0, 1.0], vec![2.0, 0.0], vec![3.0, 1.0], vec![4.0, 0.0]]
    }

    #[test]
    fn smoothing_rounds_the_corners_without_entering_obstacles() {
        let path = zig_zag();
        let resolution = 0.01;
        let mut valid = |q: &[f64]| clear(q);
        for pair in path.windows(2) {
            assert!(edge_valid(&pair[0], &pair[1], resolution, &mut valid));
        }
        let mut smoothed = path.clone();
        smooth(&mut smoothed, 4, 1e-3, resolution, &mut valid);
        assert_eq!(smoothed.first(), path.first());
        assert_eq!(smoothed.last(), path.last());
        for pair in smoothed.windows(2) {
            assert!(edge_valid(&pair[0], &pair[1], resolution, &mut valid), "{pair:?}");
        }
        assert!(length(&smoothed) < length(&path) - 0.1, "{} rad", length(&smoothed));
        // The discs hold the path up: the unchecked curve would cut into them.
        let mut anything = |_: &[f64]| true;
        let mut free = path.clone();
        smooth(&mut free, 4, 1e-3, resolution, &mut anything);
        assert!(free.iter().any(|q| !clear(q)));
        assert!(smoothed.iter().all(|q| clear(q)));
        let mut again = path.clone();
        smooth(&mut again, 4, 1e-3, resolution, &mut valid);
        assert_eq!(again, smoothed, "no randomness");
    }

    #[test]
    fn smoothing_leaves_a_straight_path_alone() {
        let mut valid = |_: &[f64]| true;
        for path in [vec![vec![0.0, 0.0], vec![1.0, 1.0]], vec![vec![0.0, 0.0], vec![0.5, 0.5], vec![1.0, 1.0]]] {
            let mut smoothed = path.clone();
            smooth(&mut smoothed, 4, 1e-3, 0.01, &mut valid);
            assert_eq!(smoothed, path);
        }
    }
}
