// A grasp naming its tool by its full path `std::tools::pg70`, as the help of a
// grasp without a tool suggests, without a `use`. Paths through a module need
// the module imported: `use std::tools`, then `tools::pg70`.
grasp side: pinch(x) {
    tool std::tools::pg70
}
