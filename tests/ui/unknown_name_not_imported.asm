// An instance of a stdlib part that was never imported: the help says to define it or
// import it with `use`.
use std::lego::plate_6x6

assembly tower {
    step {
        base: plate_6x6 at (0, 0, 0)
        a: tile_2x2 at (0, 0, 3.2 mm)
    }
}
