// A tool declared without its kind (`: parallel_gripper` or `: press`).
tool pusher {
    body cylinder(diameter: 40 mm, height: 100 mm)
    tip cylinder(diameter: 6 mm, height: 60 mm)
    length 186 mm
}
