//! A box swept along a straight line, as a shape collision queries take as it is: the
//! Minkowski sum of the box and the segment, known by its support function. Building its
//! convex hull instead cost most of what a turned view of a large model took (a sweep at a
//! slant to the box's axes is a hull of its own for every part, turned every way).

use nalgebra::{Point3, Vector3};
use parry3d_f64::bounding_volume::{Aabb, BoundingSphere};
use parry3d_f64::mass_properties::MassProperties;
use parry3d_f64::query::gjk::VoronoiSimplex;
use parry3d_f64::query::point::local_point_projection_on_support_map;
use parry3d_f64::query::{PointProjection, PointQuery, Ray, RayCast, RayIntersection};
use parry3d_f64::shape::{FeatureId, Shape, ShapeType, SupportMap, TypedShape};

/// The box `[-half, half]` and every place it passes through moving by `travel`, in its
/// own frame.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct SweptBox {
    pub half: Vector3<f64>,
    pub travel: Vector3<f64>,
}

impl SupportMap for SweptBox {
    fn local_support_point(&self, dir: &Vector3<f64>) -> Point3<f64> {
        let corner = self.half.zip_map(dir, |h, d| if d < 0.0 { -h } else { h });
        let end = if self.travel.dot(dir) > 0.0 { self.travel } else { Vector3::zeros() };
        Point3::from(corner + end)
    }
}

impl PointQuery for SweptBox {
    fn project_local_point(&self, point: &Point3<f64>, solid: bool) -> PointProjection {
        local_point_projection_on_support_map(self, &mut VoronoiSimplex::new(), point, solid)
    }

    fn project_local_point_and_get_feature(&self, point: &Point3<f64>) -> (PointProjection, FeatureId) {
        (self.project_local_point(point, false), FeatureId::Unknown)
    }
}

impl RayCast for SweptBox {
    fn cast_local_ray_and_get_normal(
        &self,
        ray: &Ray,
        max_time_of_impact: f64,
        solid: bool,
    ) -> Option<RayIntersection> {
        parry3d_f64::query::details::local_ray_intersection_with_support_map_with_params(
            self,
            &mut VoronoiSimplex::new(),
            ray,
            max_time_of_impact,
            solid,
        )
    }
}

impl Shape for SweptBox {
    fn compute_local_aabb(&self) -> Aabb {
        let start = Aabb::new(Point3::from(-self.half), Point3::from(self.half));
        let end = Aabb::new(Point3::from(self.travel - self.half), Point3::from(self.travel + self.half));
        parry3d_f64::bounding_volume::BoundingVolume::merged(&start, &end)
    }

    fn compute_local_bounding_sphere(&self) -> BoundingSphere {
        BoundingSphere::new(Point3::from(self.travel / 2.0), self.half.norm() + self.travel.norm() / 2.0)
    }

    fn clone_dyn(&self) -> Box<dyn Shape> {
        Box::new(*self)
    }

    fn scale_dyn(&self, scale: &Vector3<f64>, _num_subdivisions: u32) -> Option<Box<dyn Shape>> {
        // Scaling along the box's axes keeps it a swept box.
        Some(Box::new(SweptBox {
            half: self.half.component_mul(scale).abs(),
            travel: self.travel.component_mul(scale),
        }))
    }

    /// That of its bounds: nothing here weighs a swept volume.
    fn mass_properties(&self, density: f64) -> MassProperties {
        let bounds = self.compute_local_aabb();
        let mut props = MassProperties::from_cuboid(density, bounds.half_extents());
        props.local_com = bounds.center();
        props
    }

    fn shape_type(&self) -> ShapeType {
        ShapeType::Custom
    }

    fn as_typed_shape(&self) -> TypedShape<'_> {
        TypedShape::Custom(self)
    }

    fn ccd_thickness(&self) -> f64 {
        self.half.min()
    }

    fn ccd_angular_thickness(&self) -> f64 {
        std::f64::consts::FRAC_PI_2
    }

    fn is_convex(&self) -> bool {
        true
    }

    fn as_support_map(&self) -> Option<&dyn SupportMap> {
        Some(self as &dyn SupportMap)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Isometry3;
    use parry3d_f64::query::intersection_test;
    use parry3d_f64::shape::{Ball, ConvexPolyhedron, Cuboid};

    /// The same sweep as the convex hull of the box at both ends.
    fn hull(s: &SweptBox) -> ConvexPolyhedron {
        let mut points = Vec::new();
        for end in [Vector3::zeros(), s.travel] {
            for sx in [-1.0, 1.0] {
                for sy in [-1.0, 1.0] {
                    for sz in [-1.0, 1.0] {
                        points.push(Point3::from(end + s.half.component_mul(&Vector3::new(sx, sy, sz))));
                    }
                }
            }
        }
        ConvexPolyhedron::from_convex_hull(&points).expect("a hull")
    }

    #[test]
    fn a_swept_box_meets_what_the_hull_of_its_two_ends_meets() {
        let swept = SweptBox { half: Vector3::new(0.004, 0.002, 0.001), travel: Vector3::new(0.003, -0.01, 0.02) };
        let as_hull = hull(&swept);
        let probe = Cuboid::new(Vector3::new(0.001, 0.001, 0.001));
        let ball = Ball::new(0.0015);
        let mut differ = Vec::new();
        let mut hits = 0;
        // A grid of probe places through and around the sweep: the two agree on every one
        // more than a hair from the surface.
        for i in -6..=10 {
            for j in -10..=6 {
                for k in -4..=14 {
                    let at = Isometry3::translation(i as f64 * 0.0015, j as f64 * 0.0015, k as f64 * 0.0015);
                    // Touching within a hair: either answer is right.
                    let depth = |other: &dyn Shape| {
                        parry3d_f64::query::contact(&Isometry3::identity(), &as_hull, &at, other, 1e-6)
                            .unwrap()
                            .map_or(f64::INFINITY, |c| c.dist.abs())
                    };
                    if depth(&probe) < 1e-9 || depth(&ball) < 1e-9 {
                        continue;
                    }
                    let me = intersection_test(&Isometry3::identity(), &swept, &at, &probe).unwrap();
                    let it = intersection_test(&Isometry3::identity(), &as_hull, &at, &probe).unwrap();
                    let me_ball = intersection_test(&Isometry3::identity(), &swept, &at, &ball).unwrap();
                    let it_ball = intersection_test(&Isometry3::identity(), &as_hull, &at, &ball).unwrap();
                    hits += me as usize;
                    if me != it || me_ball != it_ball {
                        differ.push((i, j, k));
                    }
                }
            }
        }
        assert!(hits > 50, "the grid goes through the sweep");
        assert!(differ.is_empty(), "swept box and hull disagree at {differ:?}");
    }

    #[test]
    fn its_bounds_hold_both_ends() {
        let swept = SweptBox { half: Vector3::new(1.0, 2.0, 3.0), travel: Vector3::new(-4.0, 0.0, 5.0) };
        let b = swept.compute_local_aabb();
        assert_eq!(b.mins, Point3::new(-5.0, -2.0, -3.0));
        assert_eq!(b.maxs, Point3::new(1.0, 2.0, 8.0));
    }
}
