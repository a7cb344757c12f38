// A shape the language does not have: parts are made of boxes, cylinders and meshes.
part ball {
    shape sphere(radius: 4 mm) at (0, 0, 4 mm)
}
