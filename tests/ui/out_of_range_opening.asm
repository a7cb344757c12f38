// A gripper's opening written the wrong way round, `max .. min`: the minimum opening
// is larger than the maximum.
tool wide: parallel_gripper {
    palm box(157 mm, 83 mm, 93 mm)
    finger box(3.2 mm, 16 mm, 75 mm)
    depth 65 mm
    opening 80 mm .. 20 mm
    length 186 mm
}
