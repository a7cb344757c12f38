// Three constants on a cycle (a → b → c → a). All of them are labelled, and each use
// of one of them is not reported again.
const a = b + 1 mm
const b = c + 1 mm
const c = a + 1 mm

part p {
    shape box(a, b, c) at (0, 0, 0)
}
