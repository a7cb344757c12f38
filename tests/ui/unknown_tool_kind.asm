// A misspelt tool kind (`parallel_griper`): the help suggests `parallel_gripper`.
tool pg80: parallel_griper {
    palm box(157 mm, 83 mm, 93 mm)
    finger box(3.2 mm, 16 mm, 75 mm)
    depth 65 mm
    opening 0 mm .. 80 mm
    length 186 mm
}
