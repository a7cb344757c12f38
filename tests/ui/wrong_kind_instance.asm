// A part instance whose type is a tool: an assembly contains parts and subassemblies.
use std::tools::pg70

assembly kit {
    step {
        g: pg70 at (0, 0, 0)
    }
}
