//! LDraw input: the reader (`read`), part geometry from a parts library (`library`), the
//! parts' connectors from the LDCad shadow library (`connectors`), the lowering of models
//! and submodels to assemblies (`lower`) and the `.asm` text that stands for them
//! (`write`). The resolver loads an LDraw file as that text, so an LDraw
//! model goes through the same checks as a hand-written one.

pub mod connectors;
pub mod library;
pub mod lower;
pub mod read;
pub mod solid;
pub mod write;

use std::path::PathBuf;

use crate::diag::Diagnostic;
use crate::source::FileId;

/// How far from the robot's base an LDraw model compiled on its own is placed, metres:
/// well inside the stdlib arm's reach, on the workbench's table.
pub const DEFAULT_DISTANCE: f64 = 0.4;

/// Whether a path names an LDraw file, by its extension.
pub fn is_ldraw_path(path: &std::path::Path) -> bool {
    path.extension().and_then(|e| e.to_str()).is_some_and(|e| {
        let e = e.to_ascii_lowercase();
        e == "ldr" || e == "mpd" || e == "dat"
    })
}

/// Reads and lowers one LDraw document and writes it as `.asm` text. `library` is the
/// parts library and `shadow` the LDCad shadow library (for connectors).
#[allow(clippy::too_many_arguments)]
pub fn translate(
    file: FileId,
    name: &str,
    text: &str,
    library: Option<PathBuf>,
    shadow: Option<PathBuf>,
    body: crate::source::LdrawBody,
    mode: &write::Mode,
    diagnostics: &mut Vec<Diagnostic>,
) -> (lower::Lowered, write::Written) {
    let files = read::read(file, name, text, diagnostics);
    let mut library = library::Library::new(library).with_shadow(shadow).with_body(body);
    let lowered = lower::lower(&files, &mut library, diagnostics);
    let written = write::write(&lowered, name, mode);
    (lowered, written)
}
