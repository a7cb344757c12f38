// Robot files that urdf-rs would read into the wrong robot, or not read with a useful
// message: each is named, with the line, before anything is built from it.
// A second link of one name (its empty geometry would replace the real one's):
robot duplicate_link { urdf "aux/dup_link.urdf"; flange "flange"; home [0 deg, 0 deg] }
// Two joints of one name:
robot duplicate_joint { urdf "aux/dup_joint.urdf"; flange "flange"; home [0 deg, 0 deg] }
// A link no joint holds (it would become part of the base):
robot orphan { urdf "aux/orphan_link.urdf"; flange "flange"; home [0 deg, 0 deg] }
// A joint that closes a loop back to the base:
robot looped { urdf "aux/loop.urdf"; flange "flange"; home [0 deg, 0 deg] }
// A revolute joint about a zero axis (it would silently turn about x):
robot zero_axis { urdf "aux/zero_axis.urdf"; flange "flange"; home [0 deg, 0 deg] }
// A misspelled `<child>`:
robot misspelled { urdf "aux/misspelled_child.urdf"; flange "flange"; home [0 deg, 0 deg] }
// A mimic of a joint that does not exist:
robot mimic { urdf "aux/mimic_unknown.urdf"; flange "flange"; home [0 deg] }
// A xacro file not yet expanded, and an SDF file:
robot xacro { urdf "aux/unexpanded.urdf"; flange "flange"; home [0 deg, 0 deg] }
robot sdf { urdf "aux/arm.sdf"; flange "flange"; home [0 deg, 0 deg] }
