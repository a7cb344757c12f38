// A hull needs points that span a volume.
part sheet {
    shape hull((0, 0, 0), (10 mm, 0, 0), (0, 10 mm, 0), (10 mm, 10 mm, 0))
}

part wedge {
    shape hull((0, 0, 0), (10 mm, 0, 0), (0, 10 mm, 0), (0, 0, 10 mm), scale: 2)
}
