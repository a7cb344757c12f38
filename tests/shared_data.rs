//! The real robot descriptions in `../shared/data/urdf` load as `robot` declarations.
//! These tests read `../shared` beside the project; they skip (and say so) when it is
//! absent, as in a user's own clone. CI always has it.

use std::path::{Path, PathBuf};

use asmc::driver;
use asmc::source::FsWorld;

fn shared() -> Option<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/data/urdf");
    if dir.is_dir() {
        Some(dir.canonicalize().expect("canonical path"))
    } else {
        eprintln!("skipped: ../shared/data/urdf is not present");
        None
    }
}

#[test]
fn the_real_kr5_urdf_loads_as_a_robot() {
    let Some(urdf) = shared() else { return };
    let file = urdf.join("kr5sixx_r650wp/kr5sixx_r650wp_description/robots/kr5sixx_r650wp_description.URDF");
    let text = format!(
        "robot kr5 {{\n    urdf \"{}\"\n    flange \"palm\"\n    home [0 deg, 0 deg, 0 deg, 0 deg, 90 deg, 0 deg]\n}}\n",
        file.display()
    );
    let checked = driver::check_text(&FsWorld, Path::new("real_kr5.asm"), text);
    assert!(checked.diagnostics.is_empty(), "{:?}", checked.diagnostics);
    let robot = &checked.model.robots[0];
    assert_eq!(robot.joints.len(), 6);
    assert_eq!(robot.joints[0], "shoulder_yaw");
}

#[test]
fn a_home_outside_the_real_joint_limits_is_reported() {
    let Some(urdf) = shared() else { return };
    let file = urdf.join("kr5sixx_r650wp/kr5sixx_r650wp_description/robots/kr5sixx_r650wp_description.URDF");
    // A2 (shoulder_pitch) stops at -100 degrees.
    let text = format!(
        "robot kr5 {{\n    urdf \"{}\"\n    flange \"palm\"\n    home [0 deg, -120 deg, 0 deg, 0 deg, 0 deg, 0 deg]\n}}\n",
        file.display()
    );
    let checked = driver::check_text(&FsWorld, Path::new("real_kr5.asm"), text);
    let codes: Vec<&str> = checked.diagnostics.iter().map(|d| d.code.as_str()).collect();
    assert_eq!(codes, ["E0405"]);
    assert!(checked.diagnostics[0].message.contains("shoulder_pitch"));
}

#[test]
fn the_real_pg70_urdf_has_one_movable_jaw_and_a_mimic() {
    let Some(urdf) = shared() else { return };
    let file = urdf.join("schunk_pg70/schunk_pg70_description/robots/schunk_pg70_description.URDF");
    let text = format!(
        "robot pg70 {{\n    urdf \"{}\"\n    flange \"tool_frame\"\n    home [0 mm, 0 mm]\n}}\n",
        file.display()
    );
    let checked = driver::check_text(&FsWorld, Path::new("real_pg70.asm"), text);
    // `gripper_b` mimics `gripper_a` (with no multiplier), so it is not a joint of its
    // own: the gripper has one movable joint and `home` must have one value.
    let codes: Vec<&str> = checked.diagnostics.iter().map(|d| d.code.as_str()).collect();
    assert_eq!(codes, ["E0405"], "{:?}", checked.diagnostics);
    assert!(checked.diagnostics[0].message.contains("has 1 movable joint"), "{}", checked.diagnostics[0].message);
}
