//! From a path to a trajectory: random shortcutting, smoothing, then timing.
//!
//! A polyline cannot be followed with bounded acceleration unless the arm stops at every
//! corner: the velocity's direction would jump there. The timing therefore turns each
//! interior waypoint within a short window on either side of it, at a speed low enough
//! that the velocity's change across the window stays within every joint's acceleration
//! limit, and the window is short enough that the turn keeps the arm within `tolerance`
//! of the path. The emitted points all lie on the path, and between windows the arm
//! speeds up and slows down along straight segments as fast as its limits allow.

use super::ik::distance;
use super::rng::Rng;
use super::rrt::{Validity, edge_valid};

#[derive(Clone, Debug, PartialEq)]
pub struct Point {
    pub positions: Vec<f64>,
    pub velocities: Vec<f64>,
    pub time: f64,
}

/// Replaces sub-paths by straight segments where those are valid, `attempts` times.
pub fn shortcut(path: &mut Vec<Vec<f64>>, attempts: usize, resolution: f64, rng: &mut Rng, valid: &mut dyn Validity) {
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
pub fn smooth(path: &mut Vec<Vec<f64>>, passes: usize, tolerance: f64, resolution: f64, valid: &mut dyn Validity) {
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
fn simplify(path: &[Vec<f64>], tolerance: f64, resolution: f64, valid: &mut dyn Validity) -> Vec<Vec<f64>> {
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

/// Waypoints closer than this are one: a segment needs a direction.
const SAME: f64 = 1e-12;
/// The corner windows take at most this share of either edge at the corner, so that
/// between two windows the arm has room to change speed.
const WINDOW_SHARE: f64 = 1.0 / 3.0;

/// The timing of `path` from `start_time`, at rest at both ends, within every joint's
/// velocity and acceleration limits.
///
/// Along a straight segment the fastest profile is exact: accelerate at the segment's
/// limit, cruise at its top speed, decelerate. Around an interior waypoint, over a window
/// of length `δ` on each side, the arm's velocity turns from the incoming direction,
/// through the mean of the two directions at the waypoint, to the outgoing one: the turn,
/// `σ·|d_out − d_in|/2` per window at speed `σ`, takes `δ/σ`, which bounds `σ` there;
/// what the turn leaves of each joint's acceleration may still change the speed. The
/// points all lie on the path, but velocities that change linearly between them carry
/// the arm up to `δ·|d_out − d_in|/2` off it, so a window that long must be within
/// `tolerance`. At a sharper corner, the arm instead holds its speed across the window,
/// which halves that distance. The speeds at the knots (the ends of the windows and the
/// waypoints) are found twice, first as if the windows were straight, which bounds what
/// any timing reaches at each corner, then with each turn's share of the acceleration at
/// that bound.
pub fn time_path(
    path: &[Vec<f64>],
    max_velocity: &[f64],
    max_acceleration: &[f64],
    tolerance: f64,
    start_time: f64,
) -> Vec<Point> {
    let mut vertices: Vec<&[f64]> = Vec::with_capacity(path.len());
    for q in path {
        if vertices.last().is_none_or(|last| distance(last, q) > SAME) {
            vertices.push(q);
        }
    }
    let Some(&first) = vertices.first() else { return Vec::new() };
    if vertices.len() < 2 {
        return vec![Point { positions: first.to_vec(), velocities: vec![0.0; first.len()], time: start_time }];
    }
    // The path ends exactly where it was asked to, repeats or not.
    if let (Some(last), Some(end)) = (vertices.last_mut(), path.last()) {
        *last = end;
    }
    let n = first.len();
    let segments: Vec<Segment> = vertices
        .windows(2)
        .map(|pair| {
            let length = distance(pair[0], pair[1]);
            let direction: Vec<f64> = (0..n).map(|k| (pair[1][k] - pair[0][k]) / length).collect();
            let (mut speed, mut accel) = (f64::INFINITY, f64::INFINITY);
            for (k, d) in direction.iter().enumerate() {
                if *d != 0.0 {
                    speed = speed.min(max_velocity[k] / d.abs());
                    accel = accel.min(max_acceleration[k] / d.abs());
                }
            }
            Segment { length, direction, speed, accel }
        })
        .collect();

    let mut corners: Vec<Corner> = (1..segments.len())
        .map(|v| {
            let (a, b) = (&segments[v - 1], &segments[v]);
            let turn: Vec<f64> = (0..n).map(|k| b.direction[k] - a.direction[k]).collect();
            let turn_norm = turn.iter().map(|x| x * x).sum::<f64>().sqrt();
            let share = WINDOW_SHARE * a.length.min(b.length);
            let (window, holds) = if share * turn_norm <= 2.0 * tolerance {
                (share, false)
            } else {
                ((4.0 * tolerance / turn_norm).min(share), true)
            };
            let mut speed = a.speed.min(b.speed);
            for (k, t) in turn.iter().enumerate() {
                if *t != 0.0 {
                    speed = speed.min((2.0 * window * max_acceleration[k] / t.abs()).sqrt());
                }
            }
            let tangent = (0..n).map(|k| 0.5 * (a.direction[k] + b.direction[k])).collect();
            Corner { window, holds, speed, turn, tangent, knot: 0 }
        })
        .collect();

    // Knots: the ends, each interior waypoint and the two ends of its window. Between
    // two knots the arm moves along one segment.
    let mut knots = vec![Knot { segment: 0, at: 0.0, speed: 0.0, tangent: segments[0].direction.clone() }];
    let mut links = Vec::new();
    for (j, segment) in segments.iter().enumerate() {
        if j > 0 {
            let corner = &corners[j - 1];
            links.push(Link::Window { corner: j - 1, segment: j });
            let speed = segment.speed.min(corner.speed);
            knots.push(Knot { segment: j, at: corner.window, speed, tangent: segment.direction.clone() });
        }
        links.push(Link::Free { segment: j });
        if let Some(corner) = corners.get_mut(j) {
            let speed = segment.speed.min(corner.speed);
            let at = segment.length - corner.window;
            knots.push(Knot { segment: j, at, speed, tangent: segment.direction.clone() });
            links.push(Link::Window { corner: j, segment: j });
            corner.knot = knots.len();
            knots.push(Knot { segment: j, at: segment.length, speed: corner.speed, tangent: corner.tangent.clone() });
        } else {
            knots.push(Knot { segment: j, at: segment.length, speed: 0.0, tangent: segment.direction.clone() });
        }
    }
    let lengths: Vec<f64> = (0..links.len())
        .map(|i| match links[i] {
            Link::Window { corner, .. } => corners[corner].window,
            Link::Free { .. } => knots[i + 1].at - knots[i].at,
        })
        .collect();
    // First as if every window were straight, which no timing can beat...
    let straight: Vec<f64> = links
        .iter()
        .map(|link| match *link {
            Link::Window { segment, .. } | Link::Free { segment } => segments[segment].accel,
        })
        .collect();
    let relaxed = fastest(knots.iter().map(|k| k.speed).collect(), &lengths, &straight);
    // ...then no corner faster than that: the lower a corner's top speed, the more of
    // the joints' acceleration its turn leaves to change speed within its window.
    let mut limits: Vec<f64> = knots.iter().map(|k| k.speed).collect();
    for corner in &mut corners {
        let v = corner.knot;
        corner.speed = corner.speed.min(relaxed[v - 1].max(relaxed[v]).max(relaxed[v + 1]));
        for limit in &mut limits[v - 1..=v + 1] {
            *limit = limit.min(corner.speed);
        }
    }
    let accels: Vec<f64> = links
        .iter()
        .map(|link| match *link {
            Link::Free { segment } => segments[segment].accel,
            Link::Window { corner, .. } if corners[corner].holds => 0.0,
            Link::Window { corner, segment } => {
                let c = &corners[corner];
                let mut accel = f64::INFINITY;
                for (k, d) in segments[segment].direction.iter().enumerate() {
                    if *d != 0.0 {
                        // At or below its top speed, the turn takes this much of joint k's
                        // acceleration.
                        let turning = c.speed * c.speed * c.turn[k].abs() / (2.0 * c.window);
                        accel = accel.min((max_acceleration[k] - turning).max(0.0) / d.abs());
                    }
                }
                accel
            }
        })
        .collect();
    let speeds = fastest(limits, &lengths, &accels);
    let free = |i: usize| match links[i] {
        Link::Window { .. } => None,
        Link::Free { segment } => Some((segment, lengths[i])),
    };

    // Every knot, and within each free stretch where the arm stops accelerating or starts
    // to decelerate: (segment, distance along it, speed, unit velocity).
    let mut samples: Vec<(usize, f64, f64, &[f64])> = vec![(0, 0.0, 0.0, &segments[0].direction)];
    for i in 0..links.len() {
        if let Some((segment, length)) = free(i) {
            let s = &segments[segment];
            let (from, to, offset) = (speeds[i], speeds[i + 1], knots[i].at);
            let peak2 = 0.5 * (from * from + to * to) + s.accel * length;
            let breaks = if peak2 <= s.speed * s.speed {
                [Some(((peak2 - from * from) / (2.0 * s.accel), peak2.sqrt())), None]
            } else {
                let top = s.speed * s.speed;
                [
                    Some(((top - from * from) / (2.0 * s.accel), s.speed)),
                    Some((length - (top - to * to) / (2.0 * s.accel), s.speed)),
                ]
            };
            let mut done = 0.0;
            for (along, speed) in breaks.into_iter().flatten() {
                if along - done > SAME && length - along > SAME {
                    samples.push((segment, offset + along, speed, &s.direction));
                    done = along;
                }
            }
        }
        let knot = &knots[i + 1];
        samples.push((knot.segment, knot.at, speeds[i + 1], &knot.tangent));
    }

    let mut points = Vec::with_capacity(samples.len());
    let mut time = start_time;
    for (i, &(segment, at, speed, tangent)) in samples.iter().enumerate() {
        if i > 0 {
            let (from_segment, from_at, from_speed, _) = samples[i - 1];
            // A window's first half starts at the end of the segment before.
            let length = if from_segment == segment { at - from_at } else { at };
            // Each step changes the speed at a constant rate.
            time += 2.0 * length / (from_speed + speed);
        }
        let (a, b) = (vertices[segment], vertices[segment + 1]);
        let positions = if at >= segments[segment].length {
            b.to_vec()
        } else {
            let f = at / segments[segment].length;
            (0..n).map(|k| a[k] + (b[k] - a[k]) * f).collect()
        };
        let velocities = tangent.iter().map(|d| if speed > 0.0 { speed * d } else { 0.0 }).collect();
        points.push(Point { positions, velocities, time });
    }
    points
}

struct Segment {
    length: f64,
    /// Unit vector in joint space.
    direction: Vec<f64>,
    /// The fastest path speed and path acceleration the joints allow along it.
    speed: f64,
    accel: f64,
}

/// A point of the path the timing decides the speed at.
struct Knot {
    /// Where: this far along this segment.
    segment: usize,
    at: f64,
    /// Its speed limit.
    speed: f64,
    /// The velocity at unit speed.
    tangent: Vec<f64>,
}

/// An interior waypoint's window.
struct Corner {
    /// Its length on either side.
    window: f64,
    /// Whether the arm holds its speed across it.
    holds: bool,
    /// The fastest speed through it.
    speed: f64,
    /// The outgoing direction less the incoming one.
    turn: Vec<f64>,
    /// The velocity at the waypoint at unit speed.
    tangent: Vec<f64>,
    /// The waypoint's knot.
    knot: usize,
}

/// How the arm moves between two consecutive knots.
enum Link {
    /// Turning through this corner, on this segment's side of it.
    Window { corner: usize, segment: usize },
    /// Along a segment, as fast as its limits allow.
    Free { segment: usize },
}

/// The fastest speeds at the knots within `limits`, at rest at both ends, where the
/// speed `σ` changes between knots `i` and `i + 1` by `|σ²_{i+1} − σ²_i| ≤ 2·accels[i]·lengths[i]`:
/// forwards, as fast as the arm can speed up; then backwards, as slow as it must be to
/// slow down in time.
fn fastest(mut speeds: Vec<f64>, lengths: &[f64], accels: &[f64]) -> Vec<f64> {
    let reach = |from: f64, i: usize| (from * from + 2.0 * accels[i] * lengths[i]).sqrt();
    for i in 0..lengths.len() {
        speeds[i + 1] = speeds[i + 1].min(reach(speeds[i], i));
    }
    for i in (0..lengths.len()).rev() {
        speeds[i] = speeds[i].min(reach(speeds[i + 1], i));
    }
    speeds
}

#[cfg(test)]
mod tests {
    use super::*;

    fn length(path: &[Vec<f64>]) -> f64 {
        path.windows(2).map(|p| distance(&p[0], &p[1])).sum()
    }

    fn on_path(q: &[f64], path: &[Vec<f64>]) -> bool {
        path.windows(2).any(|p| off_chord(q, &p[0], &p[1]) < 1e-9)
    }

    fn duration(points: &[Point]) -> f64 {
        points.last().map_or(0.0, |p| p.time) - points.first().map_or(0.0, |p| p.time)
    }

    /// Everything a timed path must satisfy, checked from the points alone.
    fn check(points: &[Point], path: &[Vec<f64>], vmax: &[f64], amax: &[f64], tolerance: f64) {
        let (first, last) = (points.first().expect("points"), points.last().expect("points"));
        assert_eq!(first.positions, path[0]);
        assert_eq!(&last.positions, path.last().expect("a path"));
        assert!(first.velocities.iter().chain(&last.velocities).all(|v| *v == 0.0), "at rest at both ends");
        for p in points {
            assert!(on_path(&p.positions, path), "{p:?} is off the path");
            for (v, limit) in p.velocities.iter().zip(vmax) {
                assert!(v.abs() <= limit * (1.0 + 1e-9), "{p:?}");
            }
        }
        for pair in points.windows(2) {
            let (a, b) = (&pair[0], &pair[1]);
            let dt = b.time - a.time;
            assert!(dt > 0.0, "time runs forward");
            let middle: Vec<f64> = a.positions.iter().zip(&b.positions).map(|(x, y)| 0.5 * (x + y)).collect();
            assert!(on_path(&middle, path), "the straight move between {a:?} and {b:?} leaves the path");
            for (k, limit) in amax.iter().enumerate() {
                let accel = (b.velocities[k] - a.velocities[k]).abs() / dt;
                assert!(accel <= limit * (1.0 + 1e-9), "joint {k} accelerates at {accel} between {a:?} and {b:?}");
            }
            // Velocities changing linearly between the points carry the arm where the
            // points say, within the tolerance.
            let drift: f64 = (0..vmax.len())
                .map(|k| (b.positions[k] - a.positions[k] - 0.5 * (a.velocities[k] + b.velocities[k]) * dt).powi(2))
                .sum::<f64>()
                .sqrt();
            assert!(drift <= tolerance * (1.0 + 1e-9), "drift {drift} between {a:?} and {b:?}");
        }
    }

    #[test]
    fn timing_respects_the_limits_and_ends_at_rest() {
        let path = vec![vec![0.0, 0.0], vec![1.0, 0.5], vec![2.0, 0.0]];
        let points = time_path(&path, &[1.0, 0.2], &[2.0, 2.0], 1e-3, 3.0);
        assert_eq!(points[0].time, 3.0);
        check(&points, &path, &[1.0, 0.2], &[2.0, 2.0], 1e-3);
    }

    #[test]
    fn sharp_corners_slow_the_arm_within_its_acceleration() {
        // One trapezoid over the whole length would turn each of these corners at speed,
        // its velocity jumping from one joint to the other between two points.
        let zig = vec![vec![0.0, 0.0], vec![1.0, 0.0], vec![1.0, 0.1], vec![2.0, 0.1]];
        let back = vec![vec![0.0, 0.0], vec![1.0, 0.0], vec![0.0, 0.0]];
        for path in [zig, back] {
            let points = time_path(&path, &[1.0, 1.0], &[2.0, 2.0], 1e-3, 0.0);
            check(&points, &path, &[1.0, 1.0], &[2.0, 2.0], 1e-3);
            // Slower than the straight path of the same length, faster than stopping at
            // every waypoint (each edge from rest to rest).
            let straight = duration(&time_path(&[vec![0.0], vec![length(&path)]], &[1.0], &[2.0], 1e-3, 0.0));
            let stopping: f64 =
                path.windows(2).map(|p| duration(&time_path(p, &[1.0, 1.0], &[2.0, 2.0], 1e-3, 0.0))).sum();
            let total = duration(&points);
            assert!(straight < total && total < stopping, "{straight} s < {total} s < {stopping} s");
        }
    }

    #[test]
    fn gentle_corners_cost_little() {
        // A 2 rad arc as 40 chords: barely slower than the straight line of its length.
        let path: Vec<Vec<f64>> =
            (0..=40).map(|i| vec![(i as f64 * 0.05).sin(), 1.0 - (i as f64 * 0.05).cos()]).collect();
        let points = time_path(&path, &[1.0, 1.0], &[2.0, 2.0], 1e-3, 0.0);
        check(&points, &path, &[1.0, 1.0], &[2.0, 2.0], 1e-3);
        let straight = duration(&time_path(&[vec![0.0], vec![length(&path)]], &[1.0], &[2.0], 1e-3, 0.0));
        assert!(duration(&points) < 1.25 * straight, "{} s against {straight} s", duration(&points));
    }

    #[test]
    fn a_straight_path_takes_the_trapezoid_time() {
        // 1 rad/s, 2 rad/s²: half a second up to speed over 0.25 rad, 1.5 s cruising, and
        // half a second to stop; a waypoint on the line changes nothing.
        for path in [vec![vec![0.0, 0.0], vec![2.0, 0.0]], vec![vec![0.0, 0.0], vec![1.0, 0.0], vec![2.0, 0.0]]] {
            let points = time_path(&path, &[1.0, 1.0], &[2.0, 2.0], 1e-3, 0.0);
            check(&points, &path, &[1.0, 1.0], &[2.0, 2.0], 1e-3);
            assert!((duration(&points) - 2.5).abs() < 1e-9, "{} s", duration(&points));
        }
        // Too short to reach the top speed: up for 0.05 rad and down again.
        let points = time_path(&[vec![0.0], vec![0.1]], &[1.0], &[2.0], 1e-3, 0.0);
        assert!((duration(&points) - 2.0 * 0.05f64.sqrt()).abs() < 1e-9);
    }

    #[test]
    fn a_path_that_stays_put_is_one_point_at_rest() {
        let points = time_path(&[vec![1.0, 2.0], vec![1.0, 2.0]], &[1.0, 1.0], &[2.0, 2.0], 1e-3, 4.0);
        assert_eq!(points, vec![Point { positions: vec![1.0, 2.0], velocities: vec![0.0, 0.0], time: 4.0 }]);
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
        // Rounder corners are faster to follow.
        let time = |p: &[Vec<f64>]| duration(&time_path(p, &[1.0, 1.0], &[2.0, 2.0], 1e-3, 0.0));
        assert!(time(&smoothed) < time(&path), "{} s against {} s", time(&smoothed), time(&path));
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
