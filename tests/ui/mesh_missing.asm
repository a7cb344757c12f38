// A part whose mesh file does not exist. Paths are relative to this file.
part bracket {
    shape mesh("meshes/bracket.stl", scale: 0.001)
}
