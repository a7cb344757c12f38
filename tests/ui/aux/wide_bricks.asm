// Bricks of a wider family, for the UI tests: one of them shares its name with
// `std::lego::brick_2x4`.
part brick_2x4 {
    shape box(40 mm, 20 mm, 9.6 mm) at (0, 0, 4.8 mm)
}

part slab_2x6 {
    shape box(60 mm, 20 mm, 9.6 mm) at (0, 0, 4.8 mm)
}
