// A `use` list that names an item the module does not define (`pg_70` for `pg70`).
use std::tools::{pg_70, press}

grasp push: top {
    tool press
}
