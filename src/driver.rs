//! The pipeline as one call, shared by the CLI, the language server and the tests.

use std::path::Path;

use crate::check;
use crate::diag::{Diagnostic, Diagnostics};
use crate::model::Model;
use crate::resolve::{self, Program};
use crate::source::World;

/// The result of checking one file: every loaded source, the model (with the items that
/// checked cleanly) and all diagnostics, sorted.
pub struct Checked {
    pub program: Program,
    pub model: Model,
    pub diagnostics: Vec<Diagnostic>,
}

impl Checked {
    pub fn has_errors(&self) -> bool {
        self.diagnostics.iter().any(|d| d.severity() == crate::diag::Severity::Error)
    }
}

/// Parses, resolves and checks `path` and everything it imports. `None` when the file
/// itself cannot be read.
pub fn check_file(world: &dyn World, path: &Path) -> Option<Checked> {
    let text = world.read(path).ok()?;
    Some(check_text(world, path, text))
}

/// Like [`check_file`], with the entry file's text given (an editor's unsaved buffer).
pub fn check_text(world: &dyn World, path: &Path, text: String) -> Checked {
    let mut diagnostics = Diagnostics::default();
    let program = resolve::load_text(world, path, text, &mut diagnostics);
    let model = check::check(&program, world, &mut diagnostics);
    Checked { program, model, diagnostics: diagnostics.into_sorted() }
}
