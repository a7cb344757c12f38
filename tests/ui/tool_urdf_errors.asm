// Grippers described by a URDF: the URDF gives the shape, `jaw` names the joint that
// moves a finger. Each tool below gets one thing wrong.
tool shape_twice: parallel_gripper {
    urdf "aux/gripper.urdf"
    jaw "finger_left", closes
    palm box(80 mm, 60 mm, 50 mm)
    opening 0 .. 50 mm
    length 110 mm
}

tool misspelt_jaw: parallel_gripper {
    urdf "aux/gripper.urdf"
    jaw "finger_lft", closes
    opening 0 .. 50 mm
    length 110 mm
}

tool mimic_jaw: parallel_gripper {
    urdf "aux/gripper.urdf"
    jaw "finger_right", closes
    opening 0 .. 50 mm
    length 110 mm
}

tool fixed_jaw: parallel_gripper {
    urdf "aux/gripper.urdf"
    jaw "camera_mount", closes
    opening 0 .. 50 mm
    length 110 mm
}

tool no_jaw: parallel_gripper {
    urdf "aux/gripper.urdf"
    opening 0 .. 50 mm
    length 110 mm
}

tool sideways_jaw: parallel_gripper {
    urdf "aux/gripper.urdf"
    jaw "finger_left", sideways
    opening 0 .. 50 mm
    length 110 mm
}

tool jaw_without_urdf: parallel_gripper {
    jaw "finger_left", closes
    palm box(80 mm, 60 mm, 50 mm)
    finger box(4 mm, 20 mm, 60 mm)
    depth 60 mm
    opening 0 .. 50 mm
    length 110 mm
}

tool missing_urdf: press {
    urdf "aux/no_such_gripper.urdf"
    length 110 mm
}

tool press_shape_twice: press {
    urdf "aux/gripper.urdf"
    tip cylinder(diameter: 6 mm, height: 60 mm)
    length 110 mm
}
