//! The standard library, written in the language itself and embedded in the binary so
//! that `use std::lego` works wherever asmc is installed.

use std::path::{Path, PathBuf};

/// Prefix of the virtual paths under which stdlib files are found.
pub const ROOT: &str = "<std>";

static FILES: &[(&str, &str)] = &[
    ("lego.asm", include_str!("../stdlib/lego.asm")),
    ("tools.asm", include_str!("../stdlib/tools.asm")),
    ("grasps.asm", include_str!("../stdlib/grasps.asm")),
    ("robots.asm", include_str!("../stdlib/robots.asm")),
    ("cells.asm", include_str!("../stdlib/cells.asm")),
    ("urdf/kr5_sixx.urdf", include_str!("../stdlib/urdf/kr5_sixx.urdf")),
];

/// The module names that `use std::NAME` accepts.
pub fn module_names() -> impl Iterator<Item = &'static str> {
    FILES.iter().filter_map(|(name, _)| name.strip_suffix(".asm")).filter(|n| !n.contains('/'))
}

/// `std::lego` → `<std>/lego.asm`, if that module exists.
pub fn module_path(name: &str) -> Option<PathBuf> {
    module_names().any(|m| m == name).then(|| Path::new(ROOT).join(format!("{name}.asm")))
}

/// The text of a stdlib file, given its virtual path.
pub fn read(path: &Path) -> Option<&'static str> {
    let rest = path.strip_prefix(ROOT).ok()?;
    let rest = rest.to_str()?.replace('\\', "/");
    FILES.iter().find(|(name, _)| *name == rest).map(|(_, text)| *text)
}

/// Every embedded file, for tests and `asmc fmt --check` of the stdlib.
pub fn files() -> impl Iterator<Item = (PathBuf, &'static str)> {
    FILES.iter().map(|(name, text)| (Path::new(ROOT).join(name), *text))
}

pub fn is_std(path: &Path) -> bool {
    path.starts_with(ROOT)
}
