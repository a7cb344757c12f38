// A gripper whose fingers reach further below the palm (`depth`) than they are long:
// the finger box is only 40 mm in z.
tool stubby: parallel_gripper {
    palm box(157 mm, 83 mm, 93 mm)
    finger box(3.2 mm, 16 mm, 40 mm)
    depth 65 mm
    opening 0 mm .. 58.2 mm
    length 186 mm
}
