//! The tower example in a cell with the real KR5 sixx R650 and the real SCHUNK PG70 from
//! `../shared/data/urdf` (absent in a user's own clone: then `shared_urdf` says so and the
//! callers skip). Shared by `tests/motion.rs` and `benches/motion.rs`.

use std::path::{Path, PathBuf};

/// `../shared/data/urdf`, if it is there.
pub fn shared_urdf() -> Option<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/data/urdf");
    if dir.is_dir() {
        Some(dir)
    } else {
        eprintln!("skipped: ../shared/data/urdf is absent");
        None
    }
}

/// A cell `bench` with the real KR5 and the real PG70 from ../shared, and its grasps: the
/// gripper's URDF (approach +x, fingers closing along y) turned onto the tool frame
/// (approach +z, closing along x), mounted on the arm's `palm` link (whose +x points out
/// of the flange, 28 mm beyond the link's origin).
pub fn real_cell(dir: &Path) -> String {
    let urdf = dir.join("kr5sixx_r650wp/kr5sixx_r650wp_description/robots/kr5sixx_r650wp_description.URDF");
    let gripper = dir.join("schunk_pg70/schunk_pg70_description/robots/schunk_pg70_description.URDF");
    format!(
        "robot kr5_real {{\n    urdf \"{}\"\n    flange \"palm\"\n    home [0 deg, 0 deg, 0 deg, 0 deg, 90 deg, 0 deg]\n}}\n\n\
         tool pg70_on_palm: parallel_gripper {{\n    urdf \"{}\" rot (-90 deg, -90 deg, 0)\n    jaw \"gripper_a\", closes\n    opening 0 mm .. 58.2 mm\n    length 186 mm\n    mount at (28 mm, 0, 0) rot (0, 90 deg, 0)\n}}\n\n\
         grasp pinch_x: pinch(x) {{\n    tool pg70_on_palm\n    contact 50 %\n    approach -z\n    distance 20 mm\n    clearance 1 mm\n    cost 1\n}}\n\n\
         grasp pinch_y: pinch(y) {{\n    tool pg70_on_palm\n    contact 50 %\n    approach -z\n    distance 20 mm\n    clearance 1 mm\n    cost 1\n}}\n\n\
         grasp top: top {{\n    tool pg70_on_palm\n    contact 100 %\n    approach -z\n    distance 20 mm\n    cost 10\n    fallback\n}}\n\n\
         cell bench {{\n    robot kr5_real at (0, 0, 0)\n    grasps pinch_x, pinch_y, top\n    table box(800 mm, 800 mm, 20 mm) at (300 mm, 0, -10 mm)\n    feeder at (250 mm, -300 mm, 0)\n}}\n\n",
        urdf.display(),
        gripper.display()
    )
}

/// The tower example in [`real_cell`].
pub fn real_tower(dir: &Path) -> String {
    let tower =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/tower.asm")).expect("example");
    let body = &tower[tower.find("assembly tower").expect("assembly")..];
    format!("use std::lego::{{plate_6x6, brick_2x2, brick_2x4, brick_1x2}}\n\n{}{body}", real_cell(dir))
}
