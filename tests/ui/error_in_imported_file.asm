// An assembly that uses a part whose definition, in an imported file, has an error.
// The error is reported once, in the imported file; the instance that uses the part
// is not reported again.
use "aux/bad_parts.asm"::{good_peg, bad_peg}

assembly pegs {
    step {
        a: good_peg at (0, 0, 0)
        b: bad_peg at (16 mm, 0, 0)
    }
    a before b
}
