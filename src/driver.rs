//! The pipeline as one call, shared by the CLI, the language server and the tests.

use std::path::Path;

use crate::check;
use crate::diag::{Code, Diagnostic, Diagnostics};
use crate::model::Model;
use crate::resolve::{self, Program};
use crate::source::{Span, World};
use crate::syntax::ast;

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

/// Chooses the assembly to compile: the one named, or the only one placed in a cell.
/// Returns the diagnostic to report when there is none to choose.
pub fn select_root(checked: &mut Checked, name: Option<&str>) -> Option<Diagnostic> {
    if let Some(name) = name {
        let found = checked.model.assemblies.iter().position(|a| a.name == name && a.placement.is_some());
        checked.model.root = found.map(|i| crate::model::AssemblyId(i as u32));
    }
    if checked.model.root.is_some() || checked.has_errors() {
        return None;
    }
    let entry = checked.program.module(checked.program.entry);
    let placed: Vec<Span> = entry
        .ast
        .items
        .iter()
        .filter_map(|item| match item {
            ast::Item::Decl(d) if d.kind == ast::DeclKind::Assembly && d.placement.is_some() => {
                d.name.as_ref().map(|n| n.span)
            }
            _ => None,
        })
        .collect();
    let file_start = Span::new(entry.file, 0, 0);
    let diagnostic = match (name, placed.as_slice()) {
        (Some(name), _) => {
            Diagnostic::new(Code::NoRootAssembly, file_start, format!("no assembly `{name}` placed in a cell"))
                .label("in this file")
                .help("name an assembly written `assembly NAME in CELL ...` in this file")
        }
        (None, []) => {
            let unplaced = entry.ast.items.iter().find_map(|item| match item {
                ast::Item::Decl(d) if d.kind == ast::DeclKind::Assembly => d.name.as_ref(),
                _ => None,
            });
            match unplaced {
                Some(name) => Diagnostic::new(
                    Code::NoRootAssembly,
                    name.span,
                    format!("nothing to compile: assembly `{}` is not placed in a cell", name.name),
                )
                .label("not placed in a cell")
                .help(format!("place it: `assembly {} in CELL at (x, y, z) {{ ... }}`", name.name)),
                None => {
                    Diagnostic::new(Code::NoRootAssembly, file_start, "nothing to compile: this file has no assembly")
                        .label("in this file")
                        .help("write `assembly name in cell at (x, y, z) { ... }`")
                }
            }
        }
        (None, [first, rest @ ..]) => {
            let mut d = Diagnostic::new(
                Code::NoRootAssembly,
                *first,
                "several assemblies are placed in cells; which one to compile?",
            )
            .label("this one");
            for other in rest {
                d = d.with_secondary(*other, "and this one");
            }
            d.help("choose one with `--assembly NAME`")
        }
    };
    Some(diagnostic)
}

/// The checked model with its geometry and graph (the stages after `check`).
pub struct Analyzed {
    pub geometry: crate::geometry::Geometry,
    pub graph: crate::graph::Graph,
}

/// Runs geometry and graph on the chosen root; their diagnostics join `checked`'s.
pub fn analyze(world: &dyn World, checked: &mut Checked) -> Option<Analyzed> {
    let root = checked.model.root?;
    let mut diagnostics = Diagnostics::default();
    let geometry = crate::geometry::build(&checked.model, root, world, &mut diagnostics);
    let graph = crate::graph::build(&checked.model, &geometry);
    checked.diagnostics.extend(diagnostics.into_sorted());
    Some(Analyzed { geometry, graph })
}
