//! Property tests of the robot loader. Random serial robot files (some numbers zero,
//! NaN, huge or tiny), and the standard KR5's URDF damaged: names duplicated, links
//! dropped, parents swapped, axes zeroed, numbers made NaN, huge or tiny, the file cut
//! short. Each one either gives E0512 diagnostics, each with a help, or loads as a robot
//! whose forward kinematics is finite everywhere and whose scene checks run; none panics.
//! The edits that would make urdf-rs read another robot than the file describes (a second
//! link or joint of one name, a link no joint holds, a zero axis) are always refused. A
//! damaged file that still plans gives trajectories that keep the arm the file describes
//! (posed here by the file's own joint tree) out of a post in the cell.

use std::path::{Path, PathBuf};

use proptest::prelude::*;

use asmc::motion::robot::Robot;
use asmc::source::{FileId, Span, World};

struct OneUrdf(String);

impl World for OneUrdf {
    fn read(&self, _: &Path) -> std::io::Result<String> {
        Ok(self.0.clone())
    }
}

fn kr5() -> String {
    std::fs::read_to_string("stdlib/urdf/kr5_sixx.urdf").expect("the standard KR5")
}

#[derive(Debug, Clone)]
enum Damage {
    /// A second `<link name=...>` of an existing link's name, empty.
    DuplicateLink(usize),
    /// A second joint of an existing joint's name, fixing a new link to the base.
    DuplicateJoint(usize),
    /// A link no joint holds.
    OrphanLink,
    /// The n-th link element removed.
    DropLink(usize),
    /// The n-th joint's parent and child swapped.
    SwapParent(usize),
    /// The n-th axis set to `0 0 0`.
    ZeroAxis(usize),
    /// The n-th number of an attribute replaced.
    Number(usize, &'static str),
    /// The file cut at this fraction.
    Cut(f64),
}

fn damage() -> impl Strategy<Value = Damage> {
    prop_oneof![
        (0usize..8).prop_map(Damage::DuplicateLink),
        (0usize..7).prop_map(Damage::DuplicateJoint),
        Just(Damage::OrphanLink),
        (0usize..8).prop_map(Damage::DropLink),
        (0usize..7).prop_map(Damage::SwapParent),
        (0usize..6).prop_map(Damage::ZeroAxis),
        (0usize..200, prop::sample::select(vec!["NaN", "inf", "-1e300", "1e300", "1e-300", "0", "-0.5"]))
            .prop_map(|(n, v)| Damage::Number(n, v)),
        (0.0..1.0f64).prop_map(Damage::Cut),
    ]
}

/// The byte ranges of each `<tag ...>...</tag>` or `<tag .../>` element, in order.
fn elements(text: &str, tag: &str) -> Vec<(usize, usize)> {
    let open = format!("<{tag} ");
    let close = format!("</{tag}>");
    let mut out = Vec::new();
    let mut from = 0;
    while let Some(start) = text[from..].find(&open).map(|i| i + from) {
        let head_end = text[start..].find('>').map_or(text.len(), |i| start + i + 1);
        let end = if text[..head_end].ends_with("/>") {
            head_end
        } else {
            text[start..].find(&close).map_or(text.len(), |i| start + i + close.len())
        };
        out.push((start, end));
        from = end;
    }
    out
}

fn name_of(element: &str) -> String {
    let at = element.find("name=\"").expect("a name") + 6;
    element[at..].split('"').next().expect("quoted").to_string()
}

/// Applies `damage`; `true` when the result describes another robot than urdf-rs would
/// read from it, so that loading must refuse it.
fn apply(text: &str, damage: &Damage) -> (String, bool) {
    let links = elements(text, "link");
    let joints = elements(text, "joint");
    let before_end = text.rfind("</robot>").expect("a robot");
    let insert = |extra: &str| format!("{}{extra}\n{}", &text[..before_end], &text[before_end..]);
    match damage {
        Damage::DuplicateLink(n) => {
            let (s, e) = links[n % links.len()];
            (insert(&format!("<link name=\"{}\"/>", name_of(&text[s..e]))), true)
        }
        Damage::DuplicateJoint(n) => {
            let (s, e) = joints[n % joints.len()];
            let base = name_of(&text[links[0].0..links[0].1]);
            let joint = format!(
                "<link name=\"extra\"/><joint name=\"{}\" type=\"fixed\"><parent link=\"{base}\"/><child link=\"extra\"/></joint>",
                name_of(&text[s..e])
            );
            (insert(&joint), true)
        }
        Damage::OrphanLink => (
            insert(
                "<link name=\"loose\"><collision><geometry><box size=\"0.1 0.1 0.1\"/></geometry></collision></link>",
            ),
            true,
        ),
        Damage::DropLink(n) => {
            let (s, e) = links[n % links.len()];
            (format!("{}{}", &text[..s], &text[e..]), false)
        }
        Damage::SwapParent(n) => {
            let (s, e) = joints[n % joints.len()];
            let joint = &text[s..e];
            let parent = joint.split("<parent link=\"").nth(1).and_then(|r| r.split('"').next()).expect("parent");
            let child = joint.split("<child link=\"").nth(1).and_then(|r| r.split('"').next()).expect("child");
            let swapped = joint
                .replace(&format!("<parent link=\"{parent}\""), "<parent link=\"\u{1}\"")
                .replace(&format!("<child link=\"{child}\""), &format!("<child link=\"{parent}\""))
                .replace("<parent link=\"\u{1}\"", &format!("<parent link=\"{child}\""));
            (format!("{}{swapped}{}", &text[..s], &text[e..]), false)
        }
        Damage::ZeroAxis(n) => {
            let axes: Vec<usize> = text.match_indices("<axis xyz=\"").map(|(i, _)| i + 11).collect();
            let at = axes[n % axes.len()];
            let end = at + text[at..].find('"').expect("quoted");
            (format!("{}0 0 0{}", &text[..at], &text[end..]), true)
        }
        Damage::Number(n, value) => {
            // The n-th number inside an attribute value, outside comments.
            let code_start = text.find("<robot").expect("robot");
            let mut numbers = Vec::new();
            let bytes = text.as_bytes();
            let mut i = code_start;
            let mut in_value = false;
            while i < bytes.len() {
                match bytes[i] {
                    b'"' => in_value = !in_value,
                    b'-' | b'0'..=b'9' | b'.' if in_value => {
                        let start = i;
                        while i < bytes.len() && matches!(bytes[i], b'-' | b'0'..=b'9' | b'.' | b'e') {
                            i += 1;
                        }
                        numbers.push((start, i));
                        continue;
                    }
                    _ => {}
                }
                i += 1;
            }
            let (s, e) = numbers[n % numbers.len()];
            (format!("{}{value}{}", &text[..s], &text[e..]), false)
        }
        Damage::Cut(fraction) => {
            let mut at = (text.len() as f64 * fraction) as usize;
            while !text.is_char_boundary(at) {
                at -= 1;
            }
            (text[..at].to_string(), false)
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn a_damaged_robot_file_is_refused_or_loads_as_a_sound_robot(damage in damage()) {
        let (text, must_refuse) = apply(&kr5(), &damage);
        let path = PathBuf::from("kr5_damaged.urdf");
        let loaded = Robot::load(&OneUrdf(text), &path, "flange", Span::new(FileId(0), 0, 0));
        match loaded {
            Err(diagnostics) => {
                prop_assert!(!diagnostics.is_empty());
                for d in &diagnostics {
                    prop_assert_eq!(d.code.as_str(), "E0512");
                    prop_assert!(d.help.is_some(), "{}", d.message);
                }
            }
            Ok(robot) => {
                prop_assert!(!must_refuse, "{:?} loaded", damage);
                for j in &robot.joints {
                    prop_assert!(j.axis.iter().all(|v| v.is_finite()) && (j.axis.norm() - 1.0).abs() < 1e-9);
                }
                for q in [robot.variables.iter().map(|v| v.lower).collect::<Vec<_>>(), robot.variables.iter().map(|v| v.upper).collect()] {
                    for pose in robot.link_poses(&q) {
                        prop_assert!(pose.translation.vector.iter().all(|v| v.is_finite()), "{:?}: {:?}", damage, pose);
                    }
                }
            }
        }
    }
}

/// A random serial robot file: 1 to 7 joints of random types, axes and origins (some
/// zero, huge or tiny), box, cylinder and sphere links (some of zero or negative size).
fn random_robot() -> impl Strategy<Value = String> {
    let number = prop_oneof![
        40 => -1.0..1.0f64,
        1 => prop::sample::select(vec![0.0, 1e-300, -1e300, 1e300, f64::NAN, f64::INFINITY]),
    ];
    let joint = (
        prop::sample::select(vec!["revolute", "continuous", "prismatic", "fixed", "floating", "planar"]),
        [number.clone(), number.clone(), number.clone()],
        [number.clone(), number.clone(), number.clone()],
        (number.clone(), number.clone()),
    );
    let link = (0usize..4, [number.clone(), number.clone(), number]);
    prop::collection::vec((joint, link), 1..8).prop_map(|chain| {
        let mut text = String::from("<?xml version=\"1.0\"?>\n<robot name=\"random\">\n<link name=\"l0\"/>\n");
        for (k, ((kind, axis, origin, (a, b)), (shape, size))) in chain.iter().enumerate() {
            // Mostly ordered limits; NaN stays NaN.
            let (lower, upper) = if a <= b { (a, b) } else { (b, a) };
            // Sizes mostly positive; the special values stay as they are (bar their sign).
            let size = size.map(f64::abs);
            let geometry = match shape {
                0 => format!("<box size=\"{} {} {}\"/>", size[0], size[1], size[2]),
                1 => format!("<cylinder radius=\"{}\" length=\"{}\"/>", size[0], size[1]),
                2 => format!("<sphere radius=\"{}\"/>", size[0]),
                _ => String::new(),
            };
            let collision = if geometry.is_empty() {
                String::new()
            } else {
                format!("<collision><geometry>{geometry}</geometry></collision>")
            };
            text.push_str(&format!("<link name=\"l{}\">{collision}</link>\n", k + 1));
            text.push_str(&format!(
                "<joint name=\"j{k}\" type=\"{kind}\"><parent link=\"l{k}\"/><child link=\"l{}\"/><origin xyz=\"{} {} {}\"/><axis xyz=\"{} {} {}\"/><limit lower=\"{lower}\" upper=\"{upper}\" effort=\"1\" velocity=\"1\"/></joint>\n",
                k + 1,
                origin[0],
                origin[1],
                origin[2],
                axis[0],
                axis[1],
                axis[2]
            ));
        }
        text.push_str("</robot>\n");
        text
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn a_random_robot_file_is_refused_or_loads_and_checks_soundly(text in random_robot()) {
        let flange = format!("l{}", text.matches("<joint ").count());
        let loaded = Robot::load(&OneUrdf(text.clone()), Path::new("random.urdf"), &flange, Span::new(FileId(0), 0, 0));
        match loaded {
            Err(diagnostics) => {
                prop_assert!(!diagnostics.is_empty());
                prop_assert!(diagnostics.iter().all(|d| d.code.as_str() == "E0512" && d.help.is_some()));
            }
            Ok(robot) => {
                let allowed = asmc::motion::scene::allowed_collisions(&robot, &Vec::new(), 20, 1);
                let scene = asmc::motion::scene::Scene::new(&robot, nalgebra::Isometry3::identity(), Vec::new(), &allowed);
                let mut rng = asmc::motion::rng::Rng::new(5);
                for _ in 0..20 {
                    let q: Vec<f64> = robot.variables.iter().map(|v| rng.range(v.lower, v.upper)).collect();
                    for pose in robot.link_poses(&q) {
                        prop_assert!(pose.translation.vector.iter().all(|v| v.is_finite()), "{}", text);
                    }
                    let _ = scene.valid(&q, &Vec::new(), &Vec::new());
                }
            }
        }
    }
}

#[test]
fn random_robot_files_load_often_enough_to_test_the_loaded_ones() {
    // A generator that only made broken files would test only the refusals.
    let mut runner = proptest::test_runner::TestRunner::new(ProptestConfig { cases: 200, ..ProptestConfig::default() });
    let loaded = std::sync::atomic::AtomicUsize::new(0);
    runner
        .run(&random_robot(), |text| {
            let flange = format!("l{}", text.matches("<joint ").count());
            if Robot::load(&OneUrdf(text), Path::new("random.urdf"), &flange, Span::new(FileId(0), 0, 0)).is_ok() {
                loaded.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            }
            Ok(())
        })
        .expect("runs");
    let loaded = loaded.into_inner();
    assert!(loaded >= 40, "only {loaded} of 200 random robots load");
}

/// Link poses of a URDF by its own joint tree, computed here from the file (not by asmc's
/// loader): `world_T_link` for each link with collision boxes, cylinders or spheres, and
/// those shapes. Joint values by name; mimics follow their joint.
fn independent_link_shapes(
    urdf: &urdf_rs::Robot,
    values: &std::collections::HashMap<&str, f64>,
) -> Vec<(nalgebra::Isometry3<f64>, parry3d_f64::shape::SharedShape)> {
    use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
    let origin = |p: &urdf_rs::Pose| {
        Isometry3::from_parts(
            Translation3::new(p.xyz[0], p.xyz[1], p.xyz[2]),
            UnitQuaternion::from_euler_angles(p.rpy[0], p.rpy[1], p.rpy[2]),
        )
    };
    let value = |joint: &urdf_rs::Joint| match &joint.mimic {
        Some(m) => {
            values.get(m.joint.as_str()).copied().unwrap_or(0.0) * m.multiplier.unwrap_or(1.0) + m.offset.unwrap_or(0.0)
        }
        None => values.get(joint.name.as_str()).copied().unwrap_or(0.0),
    };
    let mut out = Vec::new();
    for link in &urdf.links {
        let mut pose = Isometry3::identity();
        let mut name = link.name.as_str();
        while let Some(joint) = urdf.joints.iter().find(|j| j.child.link == name) {
            let axis = Vector3::new(joint.axis.xyz[0], joint.axis.xyz[1], joint.axis.xyz[2]).normalize();
            let motion = match joint.joint_type {
                urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous => {
                    Isometry3::from_parts(Translation3::identity(), UnitQuaternion::new(axis * value(joint)))
                }
                urdf_rs::JointType::Prismatic => {
                    Isometry3::from_parts(Translation3::from(axis * value(joint)), UnitQuaternion::identity())
                }
                _ => Isometry3::identity(),
            };
            pose = origin(&joint.origin) * motion * pose;
            name = &joint.parent.link;
        }
        for c in &link.collision {
            let shape = match &c.geometry {
                urdf_rs::Geometry::Box { size } => {
                    parry3d_f64::shape::SharedShape::cuboid(size[0] / 2.0, size[1] / 2.0, size[2] / 2.0)
                }
                urdf_rs::Geometry::Cylinder { radius, length } => {
                    // URDF cylinders stand along z, parry's along y.
                    let upright = Isometry3::rotation(Vector3::x() * std::f64::consts::FRAC_PI_2);
                    out.push((
                        pose * origin(&c.origin) * upright,
                        parry3d_f64::shape::SharedShape::cylinder(length / 2.0, *radius),
                    ));
                    continue;
                }
                urdf_rs::Geometry::Sphere { radius } => parry3d_f64::shape::SharedShape::ball(*radius),
                _ => continue,
            };
            out.push((pose * origin(&c.origin), shape));
        }
    }
    out
}

/// The cell of the tower below: a 40 mm post stands beside the way from the feeder to the
/// tower, where a wrongly modelled arm would pass through it.
const POST_CENTRE: [f64; 3] = [0.40, -0.19, 0.15];
const POST_HALF: [f64; 3] = [0.02, 0.02, 0.15];

fn tower_beside_a_post(urdf: &str) -> String {
    format!(
        r#"use std::grasps::{{pinch_x, pinch_y, top}}
use std::lego::brick_2x4
robot damaged {{
    urdf "{urdf}"
    flange "flange"
    home [0 deg, 0 deg, 0 deg, 0 deg, 90 deg, 0 deg]
}}
cell bench {{
    robot damaged at (0, 0, 0)
    grasps pinch_x, pinch_y, top
    table box(800 mm, 800 mm, 20 mm) at (300 mm, 0, -10 mm)
    fixture "post", box(40 mm, 40 mm, 300 mm) at (400 mm, -190 mm, 150 mm)
    feeder at (250 mm, -350 mm, 0)
}}
assembly tower in bench at (450 mm, 0, 0) {{
    step {{
        a: brick_2x4 at (0, 0, 0)
        b: brick_2x4 at (0, 0, 9.6 mm)
    }}
}}
"#
    )
}

/// The joint names of a plan's trajectories, and their points.
type JointsAndPoints = (Vec<String>, Vec<Vec<f64>>);

/// Compiles the tower with `urdf_text` as the arm, with motion. `Err` with the codes of
/// the diagnostics where it is refused; `Ok` with the joint names and every trajectory
/// point, in order.
fn plan_tower(urdf_text: &str) -> Result<JointsAndPoints, Vec<String>> {
    let dir = tempfile::tempdir().expect("temp dir");
    std::fs::write(dir.path().join("arm.urdf"), urdf_text).expect("write");
    let path = dir.path().join("tower.asm");
    let text = tower_beside_a_post("arm.urdf");
    let options = asmc::driver::CompileOptions { until: asmc::driver::Until::Motion, ..Default::default() };
    let compiled = asmc::driver::compile(&asmc::source::FsWorld, &path, text, &options, &|_| {});
    match compiled.motions {
        Some(motions) => {
            let points = motions.actions.iter().flat_map(|a| a.points.iter().map(|p| p.positions.clone())).collect();
            Ok((motions.joint_names, points))
        }
        None => Err(compiled.checked.diagnostics.iter().map(|d| d.code.as_str().to_string()).collect()),
    }
}

/// The first trajectory configuration (points and 0.01 rad steps between them) where a
/// link of `urdf`, posed by [`independent_link_shapes`], is inside the post.
fn first_point_in_the_post(urdf: &urdf_rs::Robot, names: &[String], points: &[Vec<f64>]) -> Option<Vec<f64>> {
    use nalgebra::Isometry3;
    let post = parry3d_f64::shape::Cuboid::new(POST_HALF.into());
    let post_pose = Isometry3::translation(POST_CENTRE[0], POST_CENTRE[1], POST_CENTRE[2]);
    let hits = |q: &[f64]| {
        let values = names.iter().map(String::as_str).zip(q.iter().copied()).collect();
        independent_link_shapes(urdf, &values).iter().any(|(pose, shape)| {
            parry3d_f64::query::intersection_test(pose, shape.as_ref(), &post_pose, &post).unwrap_or(true)
        })
    };
    for pair in points.windows(2) {
        let longest = pair[0].iter().zip(&pair[1]).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        let steps = (longest / 0.01).ceil().max(1.0) as usize;
        for k in 0..=steps {
            let t = k as f64 / steps as f64;
            let q: Vec<f64> = pair[0].iter().zip(&pair[1]).map(|(a, b)| a + (b - a) * t).collect();
            if hits(&q) {
                return Some(q);
            }
        }
    }
    None
}

#[test]
fn the_undamaged_arm_plans_the_tower_beside_the_post_and_the_recheck_sees_a_wrong_arm() {
    // The property below is only worth its cases if the undamaged arm plans, and if the
    // re-check finds a trajectory through the post when the arm it checks is not the one
    // planned: here the plan's trajectory replayed on the arm with its shoulder turned by
    // a quarter, so it swings through the post.
    let text = kr5();
    let (names, points) = plan_tower(&text).unwrap_or_else(|codes| panic!("the KR5 is refused: {codes:?}"));
    let urdf = urdf_rs::read_from_string(&text).expect("parses");
    assert_eq!(first_point_in_the_post(&urdf, &names, &points), None, "the verified plan is clear of the post");
    // The tower stands on the x axis: turning the shoulder by the post's bearing swings
    // the arm from the tower towards the post.
    let post_bearing = POST_CENTRE[1].atan2(POST_CENTRE[0]);
    let turned: Vec<Vec<f64>> = points
        .iter()
        .map(|q| {
            let mut q = q.clone();
            q[0] += post_bearing;
            q
        })
        .collect();
    assert!(first_point_in_the_post(&urdf, &names, &turned).is_some(), "the re-check finds the post");
    // And damaged files that still plan are common enough for the property to see them.
    let planned = (0..20).filter(|n| plan_tower(&apply(&text, &Damage::Number(n * 3, "0")).0).is_ok()).count();
    assert!(planned >= 5, "only {planned} of 20 files with a number zeroed plan");
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, failure_persistence: None, ..ProptestConfig::default() })]

    /// A damaged robot file that asmc accepts gives a plan that is safe for the robot the
    /// file describes: every point of every trajectory, re-posed by the file's own joint
    /// tree computed here, keeps the arm out of the post.
    #[test]
    fn a_damaged_robot_is_refused_or_its_plan_is_clear_of_the_cell(damage in damage()) {
        let (text, must_refuse) = apply(&kr5(), &damage);
        match plan_tower(&text) {
            Err(codes) => prop_assert!(!codes.is_empty()),
            Ok((names, points)) => {
                prop_assert!(!must_refuse, "{:?} planned", damage);
                let urdf = urdf_rs::read_from_string(&text).expect("asmc read it");
                let hit = first_point_in_the_post(&urdf, &names, &points);
                prop_assert!(hit.is_none(), "{:?}: the arm is in the post at {:?}", damage, hit);
            }
        }
    }
}
