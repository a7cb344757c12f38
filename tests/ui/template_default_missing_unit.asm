// A template parameter whose default lacks a unit, used by a part that relies on the
// default. One mistake, so one error.
part slab(height: length = 5) {
    shape box(7.8 mm, 7.8 mm, height) at (0, 0, 1.6 mm)
}

part slab_default: slab()
