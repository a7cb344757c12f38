// Connector kinds are a fixed set; arrays of them need whole counts from 1; a connector
// comes from `declared`, `shadow` or `inferred`, and takes no third value.
part bad {
    shape box(1 mm, 1 mm, 1 mm)
    connector stub
    connector array(stud, 0, 1, pitch: 8 mm)
    connector 3 mm
    connector stud, shadows
    connector stud, shadow, inferred
    connector socket, inferred at (0, 0, 1 mm)
}
