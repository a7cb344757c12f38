//! MoveIt's YAML files: planning scenes (collision objects made of boxes, cylinders and
//! spheres, and an allowed-collision matrix) and motion-plan requests (a start state and a
//! joint-space goal), as MoveIt writes them and MotionBenchMaker ships them. A problem set
//! may come as a folder of files or as a `.tar.bz2` archive of one, read in memory.

use std::io::Read;

use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};
use yaml_rust2::{Yaml, YamlLoader};

use crate::pose::Pose;

/// A solid of a collision object.
#[derive(Clone, Debug, PartialEq)]
pub enum Primitive {
    /// Half extents along its x, y and z.
    Box {
        half: Vector3<f64>,
    },
    /// Along its z axis (MoveIt's, as URDF's), centred on its origin.
    Cylinder {
        half_height: f64,
        radius: f64,
    },
    Sphere {
        radius: f64,
    },
}

/// A collision object of the scene: its solids, each at `world_T_primitive` (the object's
/// pose times the primitive's).
#[derive(Clone, Debug, PartialEq)]
pub struct CollisionObject {
    pub id: String,
    pub primitives: Vec<(Pose, Primitive)>,
}

#[derive(Clone, Debug, Default, PartialEq)]
pub struct PlanningScene {
    pub objects: Vec<CollisionObject>,
    /// Pairs of names (links or objects) the scene's allowed-collision matrix lets touch.
    pub allowed: Vec<(String, String)>,
    /// The robot's joint values in the scene, by name.
    pub state: Vec<(String, f64)>,
}

#[derive(Clone, Debug, Default, PartialEq)]
pub struct MotionRequest {
    pub group: String,
    /// Every joint value the start state gives, by name.
    pub start: Vec<(String, f64)>,
    /// The goal's joint constraints, by name: the joints that are planned for.
    pub goal: Vec<(String, f64)>,
}

/// The one document of a YAML text.
fn document(text: &str) -> Result<Yaml, String> {
    let mut documents = YamlLoader::load_from_str(text).map_err(|e| format!("not YAML: {e}"))?;
    match documents.len() {
        0 => Err("the file is empty".to_string()),
        1 => Ok(documents.remove(0)),
        n => Err(format!("{n} YAML documents, where one is expected")),
    }
}

fn number(value: &Yaml) -> Option<f64> {
    match value {
        Yaml::Real(_) => value.as_f64(),
        Yaml::Integer(i) => Some(*i as f64),
        _ => None,
    }
    .filter(|v| v.is_finite())
}

/// `value` as a list of `n` finite numbers (`n = None`: any length).
fn numbers(value: &Yaml, n: Option<usize>, what: &str) -> Result<Vec<f64>, String> {
    let items = value.as_vec().ok_or_else(|| format!("{what} is not a list of numbers"))?;
    let out: Vec<f64> = items
        .iter()
        .map(number)
        .collect::<Option<_>>()
        .ok_or_else(|| format!("{what} holds something that is not a finite number"))?;
    match n {
        Some(n) if out.len() != n => Err(format!(
            "{what} has {}, where {n} {} needed",
            crate::diag::count(out.len(), "number"),
            if n == 1 { "is" } else { "are" }
        )),
        _ => Ok(out),
    }
}

fn strings(value: &Yaml, what: &str) -> Result<Vec<String>, String> {
    let items = value.as_vec().ok_or_else(|| format!("{what} is not a list of names"))?;
    items
        .iter()
        .map(|v| v.as_str().map(str::to_string))
        .collect::<Option<_>>()
        .ok_or_else(|| format!("{what} holds something that is not a name"))
}

/// A `geometry_msgs/Pose`: `position` and `orientation` (x, y, z, w), each optional.
fn pose(value: &Yaml, what: &str) -> Result<Pose, String> {
    if value.is_badvalue() || value.is_null() {
        return Ok(Pose::identity());
    }
    let position = match &value["position"] {
        Yaml::BadValue => vec![0.0; 3],
        p => numbers(p, Some(3), &format!("the position of {what}"))?,
    };
    let rotation = match &value["orientation"] {
        Yaml::BadValue => UnitQuaternion::identity(),
        o => {
            let q = numbers(o, Some(4), &format!("the orientation of {what}"))?;
            let quaternion = Quaternion::new(q[3], q[0], q[1], q[2]);
            let norm = quaternion.norm();
            if !(0.9..=1.1).contains(&norm) {
                return Err(format!("the orientation of {what} is not a unit quaternion (its norm is {norm:.3})"));
            }
            UnitQuaternion::from_quaternion(quaternion)
        }
    };
    Ok(Isometry3::from_parts(Translation3::new(position[0], position[1], position[2]), rotation))
}

/// A `sensor_msgs/JointState`'s names with their positions.
fn joint_state(value: &Yaml, what: &str) -> Result<Vec<(String, f64)>, String> {
    if value.is_badvalue() {
        return Ok(Vec::new());
    }
    let names = strings(&value["name"], &format!("the joint names of {what}"))?;
    let positions = numbers(&value["position"], Some(names.len()), &format!("the joint positions of {what}"))?;
    Ok(names.into_iter().zip(positions).collect())
}

fn primitive(value: &Yaml, what: &str) -> Result<Primitive, String> {
    let kind = value["type"].as_str().ok_or_else(|| format!("{what} has no `type`"))?;
    let dimensions = numbers(&value["dimensions"], None, &format!("the dimensions of {what}"))?;
    let positive = |count: usize| {
        if dimensions.len() != count {
            Err(format!(
                "{what} is a {kind} with {}, where {count} {} needed",
                crate::diag::count(dimensions.len(), "dimension"),
                if count == 1 { "is" } else { "are" }
            ))
        } else if let Some(bad) = dimensions.iter().find(|d| **d <= 0.0) {
            Err(format!("{what} is a {kind} with a dimension of {bad}: each must be above zero"))
        } else {
            Ok(())
        }
    };
    match kind {
        "box" => {
            positive(3)?;
            Ok(Primitive::Box { half: Vector3::new(dimensions[0], dimensions[1], dimensions[2]) / 2.0 })
        }
        // shape_msgs/SolidPrimitive: CYLINDER_HEIGHT = 0, CYLINDER_RADIUS = 1.
        "cylinder" => {
            positive(2)?;
            Ok(Primitive::Cylinder { half_height: dimensions[0] / 2.0, radius: dimensions[1] })
        }
        "sphere" => {
            positive(1)?;
            Ok(Primitive::Sphere { radius: dimensions[0] })
        }
        other => Err(format!("{what} is a `{other}`: asmc reads boxes, cylinders and spheres")),
    }
}

/// Reads a planning scene (`moveit_msgs/PlanningScene` as YAML).
pub fn read_scene(text: &str) -> Result<PlanningScene, String> {
    let doc = document(text)?;
    if doc.as_hash().is_none() {
        return Err("it is not a planning scene: its top level is not a mapping".to_string());
    }
    let mut scene = PlanningScene {
        state: joint_state(&doc["robot_state"]["joint_state"], "the robot state")?,
        ..Default::default()
    };
    let objects = match &doc["world"]["collision_objects"] {
        Yaml::BadValue | Yaml::Null => &Vec::new(),
        list => list.as_vec().ok_or("`world.collision_objects` is not a list")?,
    };
    for (k, object) in objects.iter().enumerate() {
        let id = object["id"].as_str().map_or_else(|| format!("object {}", k + 1), str::to_string);
        let what = format!("collision object `{id}`");
        if object["meshes"].as_vec().is_some_and(|m| !m.is_empty()) {
            return Err(format!("{what} has meshes: asmc reads boxes, cylinders and spheres"));
        }
        let object_pose = pose(&object["pose"], &what)?;
        let primitives = match &object["primitives"] {
            Yaml::BadValue | Yaml::Null => &Vec::new(),
            list => list.as_vec().ok_or_else(|| format!("the primitives of {what} are not a list"))?,
        };
        let poses = match &object["primitive_poses"] {
            Yaml::BadValue | Yaml::Null => &Vec::new(),
            list => list.as_vec().ok_or_else(|| format!("the primitive poses of {what} are not a list"))?,
        };
        if poses.len() != primitives.len() {
            return Err(format!(
                "{what} has {} and {}",
                crate::diag::count(primitives.len(), "primitive"),
                crate::diag::count(poses.len(), "primitive pose")
            ));
        }
        let mut solids = Vec::with_capacity(primitives.len());
        for (p, (solid, at)) in primitives.iter().zip(poses).enumerate() {
            let part = format!("primitive {} of {what}", p + 1);
            solids.push((object_pose * pose(at, &part)?, primitive(solid, &part)?));
        }
        scene.objects.push(CollisionObject { id, primitives: solids });
    }
    let acm = &doc["allowed_collision_matrix"];
    if !acm.is_badvalue() {
        let names = strings(&acm["entry_names"], "the allowed-collision matrix's entry names")?;
        let rows = acm["entry_values"].as_vec().ok_or("the allowed-collision matrix's entry values are not a list")?;
        if rows.len() != names.len() {
            return Err(format!(
                "the allowed-collision matrix has {} and {}",
                crate::diag::count(names.len(), "name"),
                crate::diag::count(rows.len(), "row")
            ));
        }
        for (a, row) in rows.iter().enumerate() {
            let values = row.as_vec().filter(|r| r.len() == names.len()).ok_or_else(|| {
                format!(
                    "row {} of the allowed-collision matrix does not have {}",
                    a + 1,
                    crate::diag::count(names.len(), "value")
                )
            })?;
            for (b, value) in values.iter().enumerate().skip(a + 1) {
                if value
                    .as_bool()
                    .ok_or_else(|| format!("row {} of the allowed-collision matrix holds a non-boolean", a + 1))?
                {
                    scene.allowed.push((names[a].clone(), names[b].clone()));
                }
            }
        }
    }
    Ok(scene)
}

/// Reads a motion-plan request (`moveit_msgs/MotionPlanRequest` as YAML) whose goal is a
/// joint configuration.
pub fn read_request(text: &str) -> Result<MotionRequest, String> {
    let doc = document(text)?;
    if doc.as_hash().is_none() {
        return Err("it is not a motion-plan request: its top level is not a mapping".to_string());
    }
    let start = joint_state(&doc["start_state"]["joint_state"], "the start state")?;
    let constraints = doc["goal_constraints"].as_vec().ok_or("it has no `goal_constraints` list")?;
    let [first] = constraints.as_slice() else {
        return Err(format!("it has {} goal constraints: asmc plans to one joint goal", constraints.len()));
    };
    let joints =
        first["joint_constraints"].as_vec().ok_or("its goal has no `joint_constraints` (asmc plans to joint goals)")?;
    let mut goal = Vec::with_capacity(joints.len());
    for (k, joint) in joints.iter().enumerate() {
        let name = joint["joint_name"].as_str().ok_or_else(|| format!("joint constraint {} names no joint", k + 1))?;
        let position = number(&joint["position"])
            .ok_or_else(|| format!("the joint constraint on `{name}` has no finite `position`"))?;
        if goal.iter().any(|(n, _): &(String, f64)| n == name) {
            return Err(format!("the goal constrains `{name}` twice"));
        }
        goal.push((name.to_string(), position));
    }
    if goal.is_empty() {
        return Err("its goal constrains no joint".to_string());
    }
    let group = doc["group_name"].as_str().unwrap_or_default().to_string();
    Ok(MotionRequest { group, start, goal })
}

/// The most bytes an archive may unpack to: far above a benchmark's few megabytes, far
/// below what would exhaust memory.
pub const MAX_UNPACKED: u64 = 1 << 30;

/// The `.yaml` files of a `.tar.bz2` archive, with their paths inside it, in archive order.
pub fn archive_yaml_files(bytes: &[u8]) -> Result<Vec<(String, String)>, String> {
    let decoder = bzip2::read::BzDecoder::new(bytes).take(MAX_UNPACKED);
    let mut archive = tar::Archive::new(decoder);
    let mut out = Vec::new();
    for entry in archive.entries().map_err(|e| format!("not a tar.bz2 archive: {e}"))? {
        let mut entry = entry.map_err(|e| format!("a damaged archive: {e}"))?;
        if !entry.header().entry_type().is_file() {
            continue;
        }
        let path = entry.path().map_err(|e| format!("a damaged archive: {e}"))?.to_string_lossy().into_owned();
        if !path.ends_with(".yaml") {
            continue;
        }
        let mut text = String::new();
        entry.read_to_string(&mut text).map_err(|e| format!("`{path}` in the archive cannot be read: {e}"))?;
        out.push((path, text));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    const SCENE: &str = "
robot_state:
  joint_state:
    name: [a, b]
    position: [0.5, -1]
world:
  collision_objects:
    - id: shelf
      pose:
        position: [1, 0, 0]
        orientation: [0, 0, 0.7071067811865476, 0.7071067811865476]
      primitives:
        - type: box
          dimensions: [0.2, 0.4, 0.6]
        - type: cylinder
          dimensions: [0.3, 0.05]
      primitive_poses:
        - position: [0, 1, 0]
          orientation: [0, 0, 0, 1]
        - position: [0, 0, 0.5]
    - id: ball
      primitives:
        - type: sphere
          dimensions: [0.1]
      primitive_poses:
        - orientation: [0, 0, 0, 1]
          position: [0, 0, 2]
allowed_collision_matrix:
  entry_names: [x, y, z]
  entry_values:
    - [false, true, false]
    - [true, false, true]
    - [false, true, false]
";

    #[test]
    fn a_scene_places_each_primitive_at_its_objects_pose_times_its_own() {
        let scene = read_scene(SCENE).expect("a scene");
        assert_eq!(scene.state, vec![("a".to_string(), 0.5), ("b".to_string(), -1.0)]);
        assert_eq!(scene.objects.len(), 2);
        let shelf = &scene.objects[0];
        assert_eq!(shelf.id, "shelf");
        // Turned 90° about z, the primitive's y offset points along -x.
        let at = shelf.primitives[0].0.translation.vector;
        assert!((at - Vector3::new(0.0, 0.0, 0.0)).norm() < 1e-9, "{at}");
        assert_eq!(shelf.primitives[0].1, Primitive::Box { half: Vector3::new(0.1, 0.2, 0.3) });
        assert_eq!(shelf.primitives[1].1, Primitive::Cylinder { half_height: 0.15, radius: 0.05 });
        assert!((shelf.primitives[1].0.translation.vector - Vector3::new(1.0, 0.0, 0.5)).norm() < 1e-9);
        assert_eq!(scene.objects[1].primitives[0].1, Primitive::Sphere { radius: 0.1 });
        assert_eq!(scene.allowed, vec![("x".to_string(), "y".to_string()), ("y".to_string(), "z".to_string())]);
    }

    #[test]
    fn a_request_gives_the_start_and_the_joint_goal() {
        let request = read_request(
            "group_name: arm
start_state:
  joint_state:
    position: [1, 2, 3]
    name: [a, b, c]
goal_constraints:
  - joint_constraints:
      - joint_name: a
        position: -0.5
      - position: 0.25
        joint_name: b
",
        )
        .expect("a request");
        assert_eq!(request.group, "arm");
        assert_eq!(request.start.len(), 3);
        assert_eq!(request.goal, vec![("a".to_string(), -0.5), ("b".to_string(), 0.25)]);
    }

    #[test]
    fn damaged_files_say_what_is_wrong() {
        let cases = [
            ("world: [", "not YAML"),
            ("- 1\n- 2", "not a mapping"),
            (
                "world:\n  collision_objects:\n    - id: w\n      primitives:\n        - type: box\n          dimensions: [1, 2]\n      primitive_poses:\n        - position: [0, 0, 0]",
                "box with 2 dimensions",
            ),
            (
                "world:\n  collision_objects:\n    - id: w\n      primitives:\n        - type: cone\n          dimensions: [1, 2]\n      primitive_poses:\n        - position: [0, 0, 0]",
                "`cone`",
            ),
            (
                "world:\n  collision_objects:\n    - id: w\n      primitives:\n        - type: sphere\n          dimensions: [-1]\n      primitive_poses: []",
                "1 primitive and 0 primitive poses",
            ),
            (
                "world:\n  collision_objects:\n    - id: w\n      primitives:\n        - type: sphere\n          dimensions: [.nan]\n      primitive_poses:\n        - position: [0, 0, 0]",
                "not a finite number",
            ),
            (
                "world:\n  collision_objects:\n    - id: w\n      primitives:\n        - type: sphere\n          dimensions: [1]\n      primitive_poses:\n        - orientation: [0, 0, 0, 0]",
                "not a unit quaternion",
            ),
            (
                "allowed_collision_matrix:\n  entry_names: [a, b]\n  entry_values:\n    - [false, true]",
                "2 names and 1 row",
            ),
        ];
        for (text, expected) in cases {
            let error = read_scene(text).expect_err(text);
            assert!(error.contains(expected), "{text:?}: {error}");
        }
        let error = read_request("goal_constraints:\n  - position_constraints: []").expect_err("no joint goal");
        assert!(error.contains("joint_constraints"), "{error}");
        let error = read_request("goal_constraints:\n  - joint_constraints:\n      - joint_name: a\n")
            .expect_err("no position");
        assert!(error.contains("`a`"), "{error}");
    }

    #[test]
    fn an_archive_that_is_not_one_is_an_error() {
        assert!(archive_yaml_files(b"no archive").is_err());
    }
}
