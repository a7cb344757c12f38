// A template parameter with a type the language does not have (`int`, for `count`).
// The type is reported; the uses of `n` in the body should not be reported again.
part slab(n: int) {
    shape box(n * 8 mm - 0.2 mm, 7.8 mm, 3.2 mm) at (0, 0, 1.6 mm)
}

part slab_4: slab(4)
