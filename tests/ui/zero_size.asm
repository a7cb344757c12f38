// A box with zero thickness, e.g. a placeholder left in while sketching a part.
// Collision geometry needs strictly positive sizes.
part sheet {
    shape box(15.8 mm, 15.8 mm, 0 mm) at (0, 0, 0)
}
