// Imported by error_in_imported_file.asm: a part library with one broken part.

part good_peg {
    shape cylinder(diameter: 4.8 mm, height: 20 mm) at (0, 0, 10 mm)
}

part bad_peg {
    shape cylinder(diameter: 4.8 mm, height: 20 deg) at (0, 0, 10 mm)
}
