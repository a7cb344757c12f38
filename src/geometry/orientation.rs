//! The ways an assembly can sit on its build fixture: which of its axes points up (one of
//! six), or, for a joint at a slant, the assembly tilted so that the joint goes straight
//! down. The tool always comes from above, so a part that joins from below or from the
//! side is built with the assembly turned so that its joint goes down.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

use crate::model::{Aabb, Pose};

/// Which axis of the assembly points up while it is built.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Orientation {
    /// As drawn: +z up.
    ZUp,
    /// Upside down: +z down (a half turn about x).
    ZDown,
    /// On its side, +x up.
    XUp,
    /// On its side, +x down.
    XDown,
    /// On its side, +y up.
    YUp,
    /// On its side, +y down.
    YDown,
    /// Tilted: the unit vector `up` of the assembly frame (in ten-thousandths) points up.
    /// Only where a slanted joint calls for it: no axis of the assembly is near `up`.
    Tilted { up: [i16; 3] },
}

/// A tilted orientation's `up` is kept in units of this (four decimals).
const TILT_SCALE: f64 = 10_000.0;

impl Orientation {
    /// Upright first: the order in which the planner prefers them.
    pub const ALL: [Orientation; 6] = [
        Orientation::ZUp,
        Orientation::ZDown,
        Orientation::XUp,
        Orientation::XDown,
        Orientation::YUp,
        Orientation::YDown,
    ];

    /// The orientation in which the assembly direction `up` points up: one of the six
    /// where `up` is near an axis, else tilted.
    pub fn with_up(up: &Vector3<f64>) -> Orientation {
        if let Some(axis) = Orientation::making(&-up) {
            return axis;
        }
        let unit = up.normalize() * TILT_SCALE;
        Orientation::Tilted { up: [unit.x.round() as i16, unit.y.round() as i16, unit.z.round() as i16] }
    }

    /// The name in plans: which axis of the assembly points up, or for a tilted assembly
    /// the direction, `(x, y, z) up`.
    pub fn name(self) -> String {
        match self {
            Orientation::ZUp => "+z up".to_string(),
            Orientation::ZDown => "-z up".to_string(),
            Orientation::XUp => "+x up".to_string(),
            Orientation::XDown => "-x up".to_string(),
            Orientation::YUp => "+y up".to_string(),
            Orientation::YDown => "-y up".to_string(),
            Orientation::Tilted { up } => {
                let [x, y, z] = up.map(|c| f64::from(c) / TILT_SCALE);
                format!("({x:.4}, {y:.4}, {z:.4}) up")
            }
        }
    }

    /// The orientation a plan names, if any.
    pub fn from_name(name: &str) -> Option<Orientation> {
        if let Some(axis) = Orientation::ALL.into_iter().find(|o| o.name() == name) {
            return Some(axis);
        }
        let inner = name.strip_suffix(" up")?.strip_prefix('(')?.strip_suffix(')')?;
        let mut up = [0i16; 3];
        let mut parts = inner.split(", ");
        for c in &mut up {
            let value: f64 = parts.next()?.parse().ok()?;
            if !value.is_finite() || value.abs() > 1.0 {
                return None;
            }
            *c = (value * TILT_SCALE).round() as i16;
        }
        let tilted = Orientation::Tilted { up };
        // Only a name this function would give: a direction near an axis is that axis.
        let canonical = || Orientation::making(&-tilted.up()).is_none() && tilted.name() == name;
        (parts.next().is_none() && up.iter().any(|&c| c != 0) && canonical()).then_some(tilted)
    }

    /// Words for a diagnostic: "upright", "upside down", "on its side (+x up)", "tilted
    /// ((0.0000, 0.1564, 0.9877) up)".
    pub fn words(self) -> String {
        match self {
            Orientation::ZUp => "upright".to_string(),
            Orientation::ZDown => "upside down".to_string(),
            Orientation::Tilted { .. } => format!("tilted ({})", self.name()),
            other => format!("on its side ({})", other.name()),
        }
    }

    /// The assembly direction that points up (a unit vector).
    pub fn up(self) -> Vector3<f64> {
        match self {
            Orientation::ZUp => Vector3::z(),
            Orientation::ZDown => -Vector3::z(),
            Orientation::XUp => Vector3::x(),
            Orientation::XDown => -Vector3::x(),
            Orientation::YUp => Vector3::y(),
            Orientation::YDown => -Vector3::y(),
            Orientation::Tilted { up } => {
                Vector3::new(f64::from(up[0]), f64::from(up[1]), f64::from(up[2])).normalize()
            }
        }
    }

    /// `fixture_R_assembly`: maps [`Orientation::up`] onto +z (a tilted assembly by the
    /// shortest rotation).
    pub fn rotation(self) -> UnitQuaternion<f64> {
        use std::f64::consts::{FRAC_PI_2, PI};
        let (axis, angle) = match self {
            Orientation::ZUp => (Vector3::x_axis(), 0.0),
            Orientation::ZDown => (Vector3::x_axis(), PI),
            Orientation::XUp => (Vector3::y_axis(), -FRAC_PI_2),
            Orientation::XDown => (Vector3::y_axis(), FRAC_PI_2),
            Orientation::YUp => (Vector3::x_axis(), FRAC_PI_2),
            Orientation::YDown => (Vector3::x_axis(), -FRAC_PI_2),
            // Never near -z (that is `ZDown`), so the shortest rotation is defined.
            Orientation::Tilted { .. } => {
                return UnitQuaternion::rotation_between(&self.up(), &Vector3::z())
                    .unwrap_or_else(UnitQuaternion::identity);
            }
        };
        UnitQuaternion::from_axis_angle(&axis, angle)
    }

    /// How a subassembly at `view_T_sub` in its parent's view sits: the orientation whose
    /// up axis (in the subassembly's frame) points up there, if it is near enough to one.
    pub fn of_placement(view_t_sub: &Pose) -> Option<Orientation> {
        let up = view_t_sub.rotation.inverse() * Vector3::z();
        Orientation::making(&-up)
    }

    /// How a subassembly at `view_T_sub` sits, slanted or not: [`Orientation::of_placement`]
    /// where an axis is near enough, else tilted, so that the station can turn it that way
    /// before the tool takes it from above.
    pub fn of_any_placement(view_t_sub: &Pose) -> Orientation {
        Orientation::with_up(&(view_t_sub.rotation.inverse() * Vector3::z()))
    }

    /// The orientation in which a part moving `direction` (assembly frame) moves straight
    /// down, if the direction is near enough to an axis.
    pub fn making(direction: &Vector3<f64>) -> Option<Orientation> {
        Orientation::ALL.into_iter().find(|o| -o.up().dot(direction) >= super::DOWN_TOLERANCE)
    }

    /// `view_T_assembly`: the assembly turned this way on the same fixture, its bounds
    /// centred where they were across the fixture and its underside on the same plane.
    pub fn placement(self, bounds: &Aabb) -> Pose {
        let rotation = self.rotation();
        if self == Orientation::ZUp || !bounds.min.iter().chain(bounds.max.iter()).all(|v| v.is_finite()) {
            return Isometry3::from_parts(Translation3::identity(), rotation);
        }
        let corners = (0..8).map(|i| {
            Vector3::new(
                if i & 1 == 0 { bounds.min.x } else { bounds.max.x },
                if i & 2 == 0 { bounds.min.y } else { bounds.max.y },
                if i & 4 == 0 { bounds.min.z } else { bounds.max.z },
            )
        });
        let (mut lo, mut hi) = (Vector3::repeat(f64::INFINITY), Vector3::repeat(f64::NEG_INFINITY));
        for c in corners {
            let r = rotation * c;
            lo = lo.inf(&r);
            hi = hi.sup(&r);
        }
        let centre = (bounds.min + bounds.max) / 2.0;
        let turned_centre = (lo + hi) / 2.0;
        let shift = Vector3::new(centre.x - turned_centre.x, centre.y - turned_centre.y, bounds.min.z - lo.z);
        Isometry3::from_parts(Translation3::from(shift), rotation)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_orientation_turns_its_axis_up() {
        for o in Orientation::ALL {
            let up = o.rotation() * o.up();
            assert!((up - Vector3::z()).norm() < 1e-12, "{o:?}: {up}");
            assert_eq!(Orientation::from_name(&o.name()), Some(o));
        }
    }

    #[test]
    fn a_joint_made_upwards_is_made_upside_down() {
        assert_eq!(Orientation::making(&Vector3::z()), Some(Orientation::ZDown));
        assert_eq!(Orientation::making(&-Vector3::z()), Some(Orientation::ZUp));
        assert_eq!(Orientation::making(&Vector3::x()), Some(Orientation::XDown));
        assert_eq!(Orientation::making(&Vector3::new(1.0, 1.0, 0.0).normalize()), None);
    }

    #[test]
    fn a_slanted_joint_tilts_the_assembly_until_it_goes_straight_down() {
        let joint = Vector3::new(0.0, 0.2588, -0.9659).normalize();
        let tilted = Orientation::with_up(&-joint);
        assert!(matches!(tilted, Orientation::Tilted { .. }), "{tilted:?}");
        let down = tilted.rotation() * joint;
        assert!((down + Vector3::z()).norm() < 1e-3, "{down}");
        assert_eq!(tilted.name(), "(0.0000, -0.2588, 0.9659) up");
        assert_eq!(Orientation::from_name(&tilted.name()), Some(tilted));
        // Near an axis is that axis, and a name asmc would not write is no orientation.
        assert_eq!(Orientation::with_up(&Vector3::new(0.0, 0.01, 1.0)), Orientation::ZUp);
        assert_eq!(Orientation::from_name("(0.0000, 0.0000, 1.0000) up"), None);
        assert_eq!(Orientation::from_name("(0, -0.2588, 0.9659) up"), None);
        assert_eq!(Orientation::from_name("(2.0000, 0.0000, 0.0000) up"), None);
    }

    #[test]
    fn a_turned_assembly_keeps_its_place_on_the_fixture() {
        let bounds = Aabb { min: Vector3::new(0.1, -0.02, 0.0), max: Vector3::new(0.14, 0.02, 0.03) };
        for o in Orientation::ALL {
            let pose = o.placement(&bounds);
            let corners: Vec<Vector3<f64>> = (0..8)
                .map(|i| {
                    let c = Vector3::new(
                        if i & 1 == 0 { bounds.min.x } else { bounds.max.x },
                        if i & 2 == 0 { bounds.min.y } else { bounds.max.y },
                        if i & 4 == 0 { bounds.min.z } else { bounds.max.z },
                    );
                    pose.transform_vector(&c) + pose.translation.vector
                })
                .collect();
            let low = corners.iter().map(|c| c.z).fold(f64::INFINITY, f64::min);
            let mid_x = corners.iter().map(|c| c.x).sum::<f64>() / 8.0;
            assert!(low.abs() < 1e-12 && (mid_x - 0.12).abs() < 1e-12, "{o:?}: {low} {mid_x}");
        }
    }
}
