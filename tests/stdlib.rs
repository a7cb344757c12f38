//! The standard library: it checks cleanly and its parts, tools, grasps and robot have
//! the real dimensions users rely on.

use std::path::Path;

use asmc::driver::{self, Checked};
use asmc::model::{GraspKind, Shape, ToolBody, ToolKind};
use asmc::source::FsWorld;
use asmc::stdlib;

fn std_model() -> Checked {
    let text = "use std::lego\nuse std::tools\nuse std::grasps\nuse std::robots\nuse std::cells\n".to_string();
    driver::check_text(&FsWorld, Path::new("all.asm"), text)
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-9
}

#[test]
fn every_stdlib_module_checks_cleanly() {
    for (path, _) in stdlib::files().filter(|(p, _)| p.extension().is_some_and(|x| x == "asm")) {
        let checked = driver::check_file(&FsWorld, &path).expect("embedded");
        assert!(checked.diagnostics.is_empty(), "{}: {:?}", path.display(), checked.diagnostics);
    }
}

#[test]
fn lego_parts_have_real_dimensions() {
    let checked = std_model();
    assert!(checked.diagnostics.is_empty(), "{:?}", checked.diagnostics);
    let part = |name: &str| {
        checked
            .model
            .part_types
            .iter()
            .find(|p| p.name == format!("std::lego::{name}"))
            .unwrap_or_else(|| panic!("std::lego::{name} exists"))
    };
    let mm = |v: f64| v * 1e3;
    for (name, x, y, z, ldraw) in [
        ("brick_1x1", 7.8, 7.8, 9.6, "3005"),
        ("brick_2x4", 31.8, 15.8, 9.6, "3001"),
        ("brick_2x10", 79.8, 15.8, 9.6, "3006"),
        ("plate_1x2", 15.8, 7.8, 3.2, "3023"),
        ("plate_6x8", 63.8, 47.8, 3.2, "3036"),
        ("tile_2x2", 15.8, 15.8, 3.2, "3068b"),
    ] {
        let p = part(name);
        let e = p.bounds.extent();
        assert!(close(mm(e.x), x) && close(mm(e.y), y) && close(mm(e.z), z), "{name}: {e:?}");
        assert!(close(p.bounds.min.z, 0.0), "{name} stands on its origin");
        assert_eq!(p.ldraw.as_deref(), Some(ldraw));
    }
    let brick = part("brick_2x4");
    assert_eq!(brick.studs.len(), 8);
    for stud in &brick.studs {
        let Shape::Cylinder { radius, half_height } = stud.shape else { panic!("studs are cylinders") };
        assert!(close(radius, 0.0024) && close(half_height * 2.0, 0.0017));
        assert!(close(stud.pose.translation.z, 0.0096 + 0.00085), "studs sit on the top face");
    }
    assert!(part("tile_2x2").studs.is_empty(), "tiles are smooth");
    for size in ["1x1", "1x2", "1x3", "1x4", "1x6", "1x8", "1x10", "2x2", "2x3", "2x4", "2x6", "2x8", "2x10"] {
        part(&format!("brick_{size}"));
    }
    for size in
        ["1x1", "1x2", "1x4", "1x6", "1x8", "2x2", "2x3", "2x4", "2x6", "2x8", "4x4", "4x6", "4x8", "6x6", "6x8"]
    {
        part(&format!("plate_{size}"));
    }
    for size in ["1x1", "1x2", "2x2"] {
        part(&format!("tile_{size}"));
    }
}

#[test]
fn tools_grasps_and_robot_match_the_reference_hardware() {
    let checked = std_model();
    let model = &checked.model;
    let pg70 = model.tools.iter().find(|t| t.name == "std::tools::pg70").expect("pg70");
    let ToolKind::ParallelGripper { opening_max, length, .. } = pg70.kind else { panic!("a gripper") };
    let ToolBody::Gripper { finger, .. } = pg70.body else { panic!("declared by hand") };
    assert!(close(finger.x, 0.0032), "3.2 mm blades");
    assert!(close(opening_max, 0.0582));
    assert!(close(length, 0.186));
    assert!(close(pg70.flange_t_tcp.translation.z, 0.186), "finger tips 186 mm from the flange");

    let grasp = |name: &str| model.grasps.iter().find(|g| g.name == format!("std::grasps::{name}")).expect("grasp");
    assert!(matches!(grasp("pinch_x").kind, GraspKind::Pinch { axis: asmc::model::Axis::X }));
    assert!(matches!(grasp("pinch_y").kind, GraspKind::Pinch { axis: asmc::model::Axis::Y }));
    let top = grasp("top");
    assert!(top.fallback && top.kind == GraspKind::Top);
    assert!(top.cost > grasp("pinch_x").cost && top.cost > grasp("pinch_y").cost, "top is the most expensive");

    let robot = model.robots.iter().find(|r| r.name == "std::robots::kr5_sixx").expect("kr5");
    assert_eq!(
        robot.joints,
        ["shoulder_yaw", "shoulder_pitch", "elbow_pitch", "elbow_roll", "wrist_pitch", "wrist_roll"]
    );
    assert_eq!(robot.flange, "flange");
    let urdf = stdlib::read(&robot.urdf).expect("embedded URDF");
    let parsed = urdf_rs::read_from_string(urdf).expect("valid URDF");
    let a2 = parsed.joints.iter().find(|j| j.name == "shoulder_pitch").expect("A2");
    assert!((a2.limit.lower + 1.7453).abs() < 1e-4 && (a2.limit.upper - 2.3562).abs() < 1e-4);
    assert!(
        parsed.links.iter().all(|l| l.collision.iter().all(|c| !matches!(c.geometry, urdf_rs::Geometry::Mesh { .. }))),
        "primitive collision geometry only"
    );
}
