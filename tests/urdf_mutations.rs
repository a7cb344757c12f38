//! Property tests of the robot loader. Random serial robot files (some numbers zero,
//! NaN, huge or tiny), and the standard KR5's URDF damaged: names duplicated, links
//! dropped, parents swapped, axes zeroed, numbers made NaN, huge or tiny, the file cut
//! short. Each one either gives E0512 diagnostics, each with a help, or loads as a robot
//! whose forward kinematics is finite everywhere and whose scene checks run; none panics.
//! The edits that would make urdf-rs read another robot than the file describes (a second
//! link or joint of one name, a link no joint holds, a zero axis) are always refused.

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
