//! Which parts hold which: a male connector of one part (a stud, a pin end, an axle end)
//! in a female one of another (a socket, a hole), found by position through a spatial
//! hash of the females, never by comparing all pairs.

use nalgebra::{Point3, Vector3};

use crate::model::{Connector, ConnectorKind, ConnectorSource, Pose};

/// How far apart two mating points may lie, metres: LDraw positions are often rounded to
/// a tenth of an LDU (0.04 mm), rounded rotations move a connector a little more, and
/// models built in LDraw editors set half pins 2 LDU (0.8 mm) off the sockets they sit in.
/// Studs are 8 mm apart and plates 3.2 mm thick, so this never mates the wrong pair.
pub const POSITION_TOLERANCE: f64 = 1.0e-3;

/// How far from opposite two mating axes may point: the cosine of the angle between one
/// and the other turned round (about 8 degrees).
pub const AXIS_TOLERANCE: f64 = 0.99;

/// One connection of a part to another.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Join {
    /// The other part (an instance index of the assembly).
    pub other: usize,
    /// This part's connector kind, and the other's.
    pub kind: ConnectorKind,
    pub other_kind: ConnectorKind,
    /// The way this part moves to make the connection, in the assembly frame (unit).
    pub direction: Vector3<f64>,
    /// Where this part's connector came from, and the other's.
    pub sources: [ConnectorSource; 2],
}

/// How close to straight down a joint must go for the tool, which comes from above, to
/// make it: the cosine of the angle (about 8 degrees).
pub const DOWN_TOLERANCE: f64 = 0.99;

impl Join {
    /// Whether this part makes the joint by moving down, as the tool inserts it.
    pub fn goes_down(&self) -> bool {
        -self.direction.z >= DOWN_TOLERANCE
    }

    /// The way this part moves to join, in words: "up", "down", "along +x", ...
    pub fn direction_words(&self) -> String {
        direction_words(&self.direction)
    }
}

/// A unit direction in the assembly frame, in words.
pub fn direction_words(d: &Vector3<f64>) -> String {
    let axes = [("x", d.x), ("y", d.y), ("z", d.z)];
    let (axis, value) =
        axes.iter().fold(("x", 0.0), |best, (a, v)| if v.abs() > f64::abs(best.1) { (a, *v) } else { best });
    let words = match (axis, value > 0.0) {
        ("z", true) => "up".to_string(),
        ("z", false) => "down".to_string(),
        (axis, positive) => format!("sideways, along {}{axis}", if positive { "+" } else { "-" }),
    };
    // No axis-aligned orientation makes such a joint go straight down: say so.
    if value.abs() < DOWN_TOLERANCE {
        let nearest = match (axis, value > 0.0) {
            ("z", true) => "straight up".to_string(),
            ("z", false) => "straight down".to_string(),
            (axis, positive) => format!("{}{axis}", if positive { "+" } else { "-" }),
        };
        format!("{SLANT}, {:.0} deg off {nearest}", value.abs().min(1.0).acos().to_degrees())
    } else {
        words
    }
}

/// How [`direction_words`] starts for a direction along no axis.
pub const SLANT: &str = "at a slant";

/// A connector placed in the assembly frame.
#[derive(Copy, Clone, Debug)]
pub struct Placed {
    pub instance: usize,
    pub kind: ConnectorKind,
    pub origin: Point3<f64>,
    /// +z of the connector: the way its part moves to join.
    pub axis: Vector3<f64>,
    /// Where the connector came from (for the plan's stats).
    pub source: ConnectorSource,
}

impl Placed {
    pub fn new(instance: usize, assembly_t_part: &Pose, connector: &Connector) -> Placed {
        let pose = assembly_t_part * connector.pose;
        Placed {
            instance,
            kind: connector.kind,
            origin: Point3::from(pose.translation.vector),
            axis: pose.rotation * Vector3::z(),
            source: connector.source,
        }
    }
}

/// Whether `male` sits in `female`: kinds that fit, origins together, axes opposite.
pub fn mates(male: &Placed, female: &Placed) -> bool {
    male.instance != female.instance
        && male.kind.fits(female.kind)
        && (male.origin - female.origin).norm() <= POSITION_TOLERANCE
        && male.axis.dot(&female.axis) <= -AXIS_TOLERANCE
}

/// The connections of every instance (`count` of them), each listed on both parts, in a
/// stable order (by the other part, then the kinds, then the direction).
pub fn joins(count: usize, connectors: &[Placed]) -> Vec<Vec<Join>> {
    // Females by cells of twice the tolerance, sorted by cell; a male looks in its cell
    // and, per axis, the neighbour on the side it is nearer (a female within the
    // tolerance is at most half a cell away): up to 8 cells, in 4 runs of `sorted`, each
    // found by a binary search.
    let size = 2.0 * POSITION_TOLERANCE;
    let cell = |p: &Point3<f64>| [p.x, p.y, p.z].map(|v| (v / size).floor() as i64);
    let mut sorted: Vec<([i64; 3], usize)> =
        connectors.iter().enumerate().filter(|(_, c)| !c.kind.is_male()).map(|(k, c)| (cell(&c.origin), k)).collect();
    sorted.sort_unstable();
    // Males in the same order, so that successive searches stay in the same stretch of
    // `sorted` (and of the cache).
    let mut males: Vec<([i64; 3], usize)> =
        connectors.iter().enumerate().filter(|(_, c)| c.kind.is_male()).map(|(k, c)| (cell(&c.origin), k)).collect();
    males.sort_unstable();
    let mut out: Vec<Vec<Join>> = vec![Vec::new(); count];
    for &(home, m) in &males {
        let male = &connectors[m];
        let at = [male.origin.x, male.origin.y, male.origin.z];
        // Per axis: the home cell, and the neighbour within reach (both, exactly halfway).
        let reach: [([i64; 3], usize); 3] = std::array::from_fn(|a| {
            let fraction = at[a] / size - home[a] as f64;
            let (low, high) = (fraction <= 0.5 + 1e-9, fraction >= 0.5 - 1e-9);
            match (low, high) {
                (true, true) => ([0, -1, 1], 3),
                (true, false) => ([0, -1, 0], 2),
                _ => ([0, 1, 0], 2),
            }
        });
        // Cells sorted by x, y, then z: the cells of one (x, y) are one run.
        let zs = &reach[2].0[..reach[2].1];
        let (z_low, z_high) = (home[2] + zs.iter().min().unwrap_or(&0), home[2] + zs.iter().max().unwrap_or(&0));
        for &dx in &reach[0].0[..reach[0].1] {
            for &dy in &reach[1].0[..reach[1].1] {
                let (low, high) = ([home[0] + dx, home[1] + dy, z_low], [home[0] + dx, home[1] + dy, z_high]);
                let from = sorted.partition_point(|(k, _)| *k < low);
                for &(_, f) in sorted[from..].iter().take_while(|(k, _)| *k <= high) {
                    let female = &connectors[f];
                    if !mates(male, female) {
                        continue;
                    }
                    out[male.instance].push(Join {
                        other: female.instance,
                        kind: male.kind,
                        other_kind: female.kind,
                        direction: male.axis,
                        sources: [male.source, female.source],
                    });
                    out[female.instance].push(Join {
                        other: male.instance,
                        kind: female.kind,
                        other_kind: male.kind,
                        direction: female.axis,
                        sources: [female.source, male.source],
                    });
                }
            }
        }
    }
    // A total order, so the answer does not depend on the order cells are looked in.
    for list in &mut out {
        list.sort_by(|a, b| {
            (a.other, a.kind, a.other_kind).cmp(&(b.other, b.kind, b.other_kind)).then_with(|| {
                a.direction
                    .iter()
                    .zip(b.direction.iter())
                    .map(|(x, y)| x.total_cmp(y))
                    .find(|o| o.is_ne())
                    .unwrap_or(std::cmp::Ordering::Equal)
            })
        });
    }
    out
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_direction_along_no_axis_is_said_to_be_slanted() {
        use super::direction_words;
        assert_eq!(direction_words(&Vector3::new(0.0, 0.0, -1.0)), "down");
        assert_eq!(direction_words(&Vector3::new(0.0, -1.0, 0.0)), "sideways, along -y");
        let rotor = Vector3::new(0.866_025, 0.0, 0.5);
        assert_eq!(direction_words(&rotor), "at a slant, 30 deg off +x");
        assert_eq!(direction_words(&Vector3::new(0.2, 0.0, 0.98).normalize()), "at a slant, 12 deg off straight up");
    }

    use super::*;

    fn at(instance: usize, kind: ConnectorKind, origin: [f64; 3], axis: [f64; 3]) -> Placed {
        Placed {
            instance,
            kind,
            origin: Point3::from(origin),
            axis: Vector3::from(axis).normalize(),
            source: ConnectorSource::Declared,
        }
    }

    #[test]
    fn a_stud_in_a_socket_joins_both_parts_and_says_which_way_each_moves() {
        let stud = at(0, ConnectorKind::Stud, [0.0, 0.0, 0.0096], [0.0, 0.0, 1.0]);
        let socket = at(1, ConnectorKind::Socket, [0.0002, 0.0, 0.0096], [0.0, 0.0, -1.0]);
        let joins = joins(2, &[stud, socket]);
        assert_eq!(joins[0].len(), 1);
        assert_eq!(joins[0][0].other, 1);
        assert_eq!(joins[0][0].direction, Vector3::z(), "the lower part would move up onto the upper");
        assert_eq!(joins[1][0].other, 0);
        assert_eq!(joins[1][0].direction, -Vector3::z(), "the upper part moves down");
    }

    #[test]
    fn no_join_when_apart_misaligned_the_same_part_or_kinds_that_do_not_fit() {
        let stud = at(0, ConnectorKind::Stud, [0.0, 0.0, 0.0], [0.0, 0.0, 1.0]);
        let cases = [
            at(1, ConnectorKind::Socket, [0.0015, 0.0, 0.0], [0.0, 0.0, -1.0]),
            at(1, ConnectorKind::Socket, [0.0, 0.0, 0.0], [0.0, 0.5, -1.0]),
            at(1, ConnectorKind::Socket, [0.0, 0.0, 0.0], [0.0, 0.0, 1.0]),
            at(0, ConnectorKind::Socket, [0.0, 0.0, 0.0], [0.0, 0.0, -1.0]),
            at(1, ConnectorKind::AxleHole, [0.0, 0.0, 0.0], [0.0, 0.0, -1.0]),
            at(1, ConnectorKind::Stud, [0.0, 0.0, 0.0], [0.0, 0.0, -1.0]),
        ];
        for other in cases {
            assert!(joins(2, &[stud, other]).iter().all(Vec::is_empty), "{other:?}");
        }
        let pin = at(0, ConnectorKind::Pin, [0.0, 0.0, 0.0], [1.0, 0.0, 0.0]);
        let hole = at(1, ConnectorKind::PinHole, [0.0, 0.0, 0.0], [-1.0, 0.0, 0.0]);
        assert_eq!(joins(2, &[pin, hole])[1][0].direction, -Vector3::x(), "the beam slides onto the pin");
    }

    #[test]
    fn the_cell_search_finds_what_every_pair_tested_finds() {
        // Connectors scattered over a few cells, near their edges and corners, every kind
        // and axis: the joins are exactly the mating pairs.
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut next = |n: u64| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state % n
        };
        let kinds = [ConnectorKind::Stud, ConnectorKind::Socket, ConnectorKind::Pin, ConnectorKind::PinHole];
        let axes = [[0.0, 0.0, 1.0], [0.0, 0.0, -1.0], [1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]];
        let connectors: Vec<Placed> = (0..400)
            .map(|k| {
                let coordinate = |n: u64| n as f64 * POSITION_TOLERANCE / 4.0;
                at(
                    k % 40,
                    kinds[next(4) as usize],
                    [coordinate(next(12)), coordinate(next(12)), coordinate(next(3))],
                    axes[next(4) as usize],
                )
            })
            .collect();
        let found = joins(40, &connectors);
        let mut expected = vec![0; 40];
        for m in connectors.iter().filter(|c| c.kind.is_male()) {
            for f in connectors.iter().filter(|c| !c.kind.is_male()) {
                if mates(m, f) {
                    expected[m.instance] += 1;
                    expected[f.instance] += 1;
                }
            }
        }
        assert!(expected.iter().sum::<usize>() > 100, "the case has joins to find");
        assert_eq!(found.iter().map(Vec::len).collect::<Vec<_>>(), expected);
    }

    #[test]
    fn neighbours_across_a_cell_boundary_still_mate() {
        let edge = POSITION_TOLERANCE * 2.0;
        let stud = at(0, ConnectorKind::Stud, [edge - 1e-6, 0.0, 0.0], [0.0, 0.0, 1.0]);
        let socket = at(1, ConnectorKind::Socket, [edge + 1e-6, 0.0, 0.0], [0.0, 0.0, -1.0]);
        assert_eq!(joins(2, &[stud, socket])[0].len(), 1);
    }
}
