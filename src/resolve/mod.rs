//! Stage 2: load every module a file imports and bind the names each module sees.
//!
//! Input: an entry path and a [`World`]. Output: a [`Program`] (all modules, their
//! syntax trees and scopes) plus diagnostics for unknown modules, import cycles,
//! duplicate definitions and unknown imported items. Looking up what a path means
//! inside expressions and statements is [`Program::lookup`], used by `check`.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

mod sniff;

use crate::diag::{Code, Diagnostic, Diagnostics, closest};
use crate::source::{FileId, SourceMap, Span, World};
use crate::stdlib;
use crate::syntax::{self, ast};

#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ModuleId(pub u32);

/// An item of a module: index into its `ast.items`.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ItemRef {
    pub module: ModuleId,
    pub index: u32,
}

#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Binding {
    Item(ItemRef),
    Module(ModuleId),
    /// A name whose definition or import failed and was reported: uses of it are not
    /// reported again.
    Poisoned,
}

/// What a name is bound to, and where it was bound (for duplicate diagnostics).
#[derive(Clone, Debug)]
struct Bound {
    binding: Binding,
    span: Span,
}

#[derive(Default, Debug)]
pub struct Scope {
    names: HashMap<String, Bound>,
    globs: Vec<ModuleId>,
    /// A glob import failed: any name could have come from it.
    poisoned_glob: bool,
}

pub struct LoadedModule {
    /// How users name it: `std::lego`, or the file path as written.
    pub name: String,
    pub path: PathBuf,
    pub file: FileId,
    pub ast: ast::Module,
    pub scope: Scope,
    /// Local items by name (the module's own definitions, which imports can reach).
    locals: HashMap<String, u32>,
}

pub struct Program {
    pub sources: SourceMap,
    pub modules: Vec<LoadedModule>,
    pub entry: ModuleId,
}

/// The kind of thing an item is, for "expected a tool, found a part".
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum ItemKind {
    Const,
    Decl(ast::DeclKind),
}

impl ItemKind {
    pub fn describe(self) -> &'static str {
        match self {
            ItemKind::Const => "a constant",
            ItemKind::Decl(kind) => match kind {
                ast::DeclKind::Part => "a part",
                ast::DeclKind::Tool => "a tool",
                ast::DeclKind::Grasp => "a grasp",
                ast::DeclKind::Robot => "a robot",
                ast::DeclKind::Cell => "a cell",
                ast::DeclKind::Assembly => "an assembly",
                ast::DeclKind::Plan => "a plan",
            },
        }
    }
}

pub enum Lookup {
    /// The name comes from a definition or import that already has an error.
    Poisoned,
    Found(ItemRef),
    /// The path names a module, not an item.
    Module(ModuleId),
    NotFound {
        suggestion: Option<String>,
    },
    /// Two or more glob imports (`use a::*`, `use b::*`) define the name, and nothing
    /// nearer does: the items, in import order.
    Ambiguous(Vec<ItemRef>),
}

impl Program {
    pub fn module(&self, id: ModuleId) -> &LoadedModule {
        &self.modules[id.0 as usize]
    }

    pub fn item(&self, item: ItemRef) -> &ast::Item {
        &self.module(item.module).ast.items[item.index as usize]
    }

    pub fn item_kind(&self, item: ItemRef) -> ItemKind {
        match self.item(item) {
            ast::Item::Const(_) => ItemKind::Const,
            ast::Item::Decl(d) => ItemKind::Decl(d.kind),
            ast::Item::Use(_) => unreachable!("uses are never bound as items"),
        }
    }

    /// The item's qualified name, e.g. `std::lego::brick_2x4` or `pegs::peg`.
    pub fn qualified_name(&self, item: ItemRef) -> String {
        let module = self.module(item.module);
        let name = match self.item(item) {
            ast::Item::Const(c) => c.name.name.clone(),
            ast::Item::Decl(d) => d.name.as_ref().map(|n| n.name.clone()).unwrap_or_else(|| d.kind.keyword().into()),
            ast::Item::Use(_) => String::new(),
        };
        if item.module == self.entry { name } else { format!("{}::{}", module.name, name) }
    }

    /// Every name `module` can use unqualified, sorted: its own items and imports (an
    /// item, or `None` for a module) and the items its glob imports bring.
    pub fn names_in_scope(&self, module: ModuleId) -> Vec<(String, Option<ItemRef>)> {
        let scope = &self.module(module).scope;
        let mut names: Vec<(String, Option<ItemRef>)> = scope
            .names
            .iter()
            .filter_map(|(name, bound)| match bound.binding {
                Binding::Item(item) => Some((name.clone(), Some(item))),
                Binding::Module(_) => Some((name.clone(), None)),
                Binding::Poisoned => None,
            })
            .collect();
        for &glob in &scope.globs {
            let target = self.module(glob);
            names.extend(
                target.locals.iter().map(|(name, &index)| (name.clone(), Some(ItemRef { module: glob, index }))),
            );
        }
        names.sort_by(|a, b| a.0.cmp(&b.0));
        names
    }

    /// What `path` means in `module`.
    pub fn lookup(&self, module: ModuleId, path: &ast::Path) -> Lookup {
        let scope = &self.module(module).scope;
        let first = &path.segments[0].name;
        if path.is_single() {
            if let Some(bound) = scope.names.get(first) {
                return match bound.binding {
                    Binding::Item(item) => Lookup::Found(item),
                    Binding::Module(m) => Lookup::Module(m),
                    Binding::Poisoned => Lookup::Poisoned,
                };
            }
            let mut found: Vec<ItemRef> = Vec::new();
            for &glob in &scope.globs {
                if let Some(&index) = self.module(glob).locals.get(first) {
                    let item = ItemRef { module: glob, index };
                    if !found.contains(&item) {
                        found.push(item);
                    }
                }
            }
            match found.len() {
                0 => {}
                1 => return Lookup::Found(found[0]),
                _ => return Lookup::Ambiguous(found),
            }
            if scope.poisoned_glob {
                return Lookup::Poisoned;
            }
            let mut candidates: Vec<&str> = scope.names.keys().map(String::as_str).collect();
            for &glob in &scope.globs {
                candidates.extend(self.module(glob).locals.keys().map(String::as_str));
            }
            return Lookup::NotFound { suggestion: closest(first, candidates).map(str::to_string) };
        }
        if let Some(Bound { binding: Binding::Poisoned, .. }) = scope.names.get(first) {
            return Lookup::Poisoned;
        }
        let Some(&Bound { binding: Binding::Module(mut current), .. }) = scope.names.get(first) else {
            let modules = scope.names.iter().filter(|(_, b)| matches!(b.binding, Binding::Module(_)));
            let suggestion = closest(first, modules.map(|(n, _)| n.as_str())).map(|m| {
                let rest: Vec<&str> = path.segments[1..].iter().map(|s| s.name.as_str()).collect();
                format!("{m}::{}", rest.join("::"))
            });
            return Lookup::NotFound { suggestion };
        };
        let segments = &path.segments[1..];
        for (i, segment) in segments.iter().enumerate() {
            let target = self.module(current);
            match target.locals.get(&segment.name) {
                Some(&index) if i + 1 == segments.len() => return Lookup::Found(ItemRef { module: current, index }),
                _ => {
                    // A nested module path through a module's own imports.
                    if let Some(Bound { binding: Binding::Module(next), .. }) = target.scope.names.get(&segment.name)
                        && i + 1 < segments.len()
                    {
                        current = *next;
                        continue;
                    }
                    let suggestion = closest(&segment.name, target.locals.keys().map(String::as_str)).map(|s| {
                        let mut prefix: Vec<&str> = path.segments[..=i].iter().map(|s| s.name.as_str()).collect();
                        prefix.push(s);
                        prefix.join("::")
                    });
                    return Lookup::NotFound { suggestion };
                }
            }
        }
        Lookup::Module(current)
    }
}

/// Loads `entry`, given as text (a file's contents, an editor's unsaved buffer), and
/// everything it imports.
pub fn load_text(world: &dyn World, entry: &Path, text: String, diagnostics: &mut Diagnostics) -> Program {
    let mut loader = Loader { world, sources: SourceMap::default(), modules: Vec::new(), by_path: HashMap::new() };
    let entry_id = if crate::ldraw::is_ldraw_path(entry) {
        let mode = crate::ldraw::write::Mode::Standalone {
            cell: "workbench",
            cell_module: "std::cells",
            x: crate::ldraw::DEFAULT_DISTANCE,
        };
        loader.add_ldraw(entry.display().to_string(), entry.to_path_buf(), &text, &mode, None, diagnostics)
    } else {
        loader.add_module(entry.display().to_string(), entry.to_path_buf(), text, None, diagnostics)
    };
    let mut stack = vec![(entry_id, None)];
    loader.load_imports(entry_id, &mut stack, diagnostics);
    let mut program = Program { sources: loader.sources, modules: loader.modules, entry: entry_id };
    bind_scopes(&mut program, &loader.by_path, diagnostics);
    program
}

struct Loader<'w> {
    world: &'w dyn World,
    sources: SourceMap,
    modules: Vec<LoadedModule>,
    by_path: HashMap<PathBuf, ModuleId>,
}

impl Loader<'_> {
    /// An `.asm` module. When its text does not parse and does not look like asmc at all,
    /// one E0102 says what it seems to be (at `site`, the `use` that named it, if any), and
    /// its text is not kept: no diagnostic quotes a file that may not be asmc's to show.
    fn add_module(
        &mut self,
        name: String,
        path: PathBuf,
        text: String,
        site: Option<Span>,
        diagnostics: &mut Diagnostics,
    ) -> ModuleId {
        let file = self.sources.add(path.clone(), text);
        let (ast, errors) = syntax::parse(file, &self.sources.get(file).text);
        if errors.is_empty() || sniff::looks_like_asmc(&self.sources.get(file).text, &ast) {
            for error in errors {
                diagnostics.push(error);
            }
            return self.add_ast(name, path, file, ast);
        }
        let kind = sniff::what_it_seems(self.sources.get(file).text.as_bytes());
        self.sources.forget_text(file);
        diagnostics.push(not_source(&path, site.unwrap_or(Span::new(file, 0, 0)), "an asmc source file", kind));
        self.add_ast(name, path, file, empty_module(file))
    }

    /// An LDraw model, read as the `.asm` text it stands for; that text's spans map back
    /// to the LDraw lines.
    fn add_ldraw(
        &mut self,
        name: String,
        path: PathBuf,
        text: &str,
        mode: &crate::ldraw::write::Mode,
        site: Option<Span>,
        diagnostics: &mut Diagnostics,
    ) -> ModuleId {
        let ldraw_file = self.sources.add(path.clone(), text.to_string());
        let mut found = Vec::new();
        let display = path.file_name().and_then(|n| n.to_str()).unwrap_or(&name).to_string();
        let (_, written) = crate::ldraw::translate(
            ldraw_file,
            &display,
            text,
            self.world.ldraw_library(),
            self.world.ldraw_shadow(),
            self.world.ldraw_body(),
            mode,
            &mut found,
        );
        if sniff::mostly_malformed(text, &found) {
            // Not LDraw: say so once, and keep none of its lines.
            let kind = sniff::what_it_seems(text.as_bytes());
            self.sources.forget_text(ldraw_file);
            diagnostics.push(not_source(&path, site.unwrap_or(Span::new(ldraw_file, 0, 0)), "an LDraw model", kind));
            return self.add_ast(name, path, ldraw_file, empty_module(ldraw_file));
        }
        for d in found {
            diagnostics.push(d);
        }
        let derived = PathBuf::from(format!("{}.asm", path.display()));
        let file = self.sources.add_derived(derived, written.text, written.origins);
        self.add_parsed(name, path, file, diagnostics)
    }

    fn add_parsed(&mut self, name: String, path: PathBuf, file: FileId, diagnostics: &mut Diagnostics) -> ModuleId {
        let (ast, errors) = syntax::parse(file, &self.sources.get(file).text);
        for error in errors {
            diagnostics.push(error);
        }
        self.add_ast(name, path, file, ast)
    }

    fn add_ast(&mut self, name: String, path: PathBuf, file: FileId, ast: ast::Module) -> ModuleId {
        let id = ModuleId(self.modules.len() as u32);
        let mut locals = HashMap::new();
        for (index, item) in ast.items.iter().enumerate() {
            if let Some(name) = item_name(item) {
                locals.entry(name.name.clone()).or_insert(index as u32);
            }
        }
        self.modules.push(LoadedModule { name, path: path.clone(), file, ast, scope: Scope::default(), locals });
        self.by_path.insert(path, id);
        id
    }

    /// Depth-first, so that a module that imports one of its importers is a cycle.
    fn load_imports(&mut self, id: ModuleId, stack: &mut Vec<(ModuleId, Option<Span>)>, diagnostics: &mut Diagnostics) {
        let uses: Vec<ast::Use> = self.modules[id.0 as usize]
            .ast
            .items
            .iter()
            .filter_map(|i| if let ast::Item::Use(u) = i { Some(u.clone()) } else { None })
            .collect();
        let importer_path = self.modules[id.0 as usize].path.clone();
        for use_item in uses {
            let Some((name, path)) = self.target_path(&importer_path, &use_item.module, diagnostics) else {
                continue;
            };
            if let Some(&existing) = self.by_path.get(&path) {
                if let Some(pos) = stack.iter().position(|&(m, _)| m == existing) {
                    let display = |m: ModuleId| self.modules[m.0 as usize].path.display().to_string();
                    let mut chain: Vec<String> = stack[pos..].iter().map(|&(m, _)| display(m)).collect();
                    chain.push(display(existing));
                    let mut diag = Diagnostic::new(
                        Code::ImportCycle,
                        use_item.module.span(),
                        format!("import cycle: this imports `{}`, which imports this file", display(existing)),
                    )
                    .label("this import closes the cycle");
                    for &(_, via) in &stack[pos + 1..] {
                        if let Some(via) = via {
                            diag = diag.with_secondary(via, "imported here");
                        }
                    }
                    diagnostics.push(diag.help(format!(
                        "the chain is {}; move the shared items into a file both import",
                        chain.join(" → ")
                    )));
                }
                continue;
            }
            let is_ldraw = crate::ldraw::is_ldraw_path(&path);
            let is_asm = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("asm"));
            if !is_ldraw && (use_item.ldraw || !is_asm) {
                let (wanted, help) = if use_item.ldraw {
                    ("an LDraw model", "`use ldraw` reads LDraw models, files ending in .ldr, .mpd or .dat")
                } else {
                    (
                        "an asmc source file",
                        "`use` imports asmc files, ending in .asm (and LDraw models with `use ldraw`)",
                    )
                };
                diagnostics.push(
                    Diagnostic::new(Code::NotSource, use_item.module.span(), format!("`{name}` is not {wanted}"))
                        .label("not read: the file name does not end as it should")
                        .help(help),
                );
                continue;
            }
            let text = match self.world.read_bytes(&path) {
                Ok(bytes) if is_ldraw => {
                    let text = String::from_utf8_lossy(&bytes).into_owned();
                    let site = Some(use_item.module.span());
                    let child =
                        self.add_ldraw(name, path, &text, &crate::ldraw::write::Mode::Module, site, diagnostics);
                    stack.push((child, Some(use_item.module.span())));
                    self.load_imports(child, stack, diagnostics);
                    stack.pop();
                    continue;
                }
                Ok(bytes) => match String::from_utf8(bytes) {
                    Ok(text) => text,
                    Err(_) => {
                        diagnostics.push(
                            Diagnostic::new(
                                Code::UnknownModule,
                                use_item.module.span(),
                                format!("cannot read `{name}`"),
                            )
                            .label("the file is not UTF-8 text")
                            .help("asmc files are UTF-8 text; LDraw models end in .ldr, .mpd or .dat"),
                        );
                        continue;
                    }
                },
                Err(error) => {
                    diagnostics.push(
                        Diagnostic::new(Code::UnknownModule, use_item.module.span(), format!("cannot read `{name}`"))
                            .label(format!("{error}"))
                            .help(format!("file paths are relative to this file; looked for {}", path.display())),
                    );
                    continue;
                }
            };
            let child = self.add_module(name, path, text, Some(use_item.module.span()), diagnostics);
            stack.push((child, Some(use_item.module.span())));
            self.load_imports(child, stack, diagnostics);
            stack.pop();
        }
    }

    fn target_path(
        &self,
        importer: &Path,
        module: &ast::ModuleRef,
        diagnostics: &mut Diagnostics,
    ) -> Option<(String, PathBuf)> {
        match module {
            ast::ModuleRef::Std(path) => {
                let text = path.to_text();
                let found = if path.segments.len() == 2 && path.segments[0].name == "std" {
                    stdlib::module_path(&path.segments[1].name)
                } else {
                    None
                };
                match found {
                    Some(p) => Some((text, p)),
                    None => {
                        let wanted = path.segments.get(1).map_or(text.as_str(), |s| s.name.as_str());
                        let names: Vec<&str> = stdlib::module_names().collect();
                        let module_span = path.segments[0].span.to(path.segments[path.segments.len().min(2) - 1].span);
                        let mut diag = Diagnostic::new(Code::UnknownModule, module_span, format!("no module `{text}`"))
                            .label("not a standard-library module");
                        diag = match closest(wanted, names.iter().copied()) {
                            Some(s) if path.segments[0].name == "std" => diag.help(format!("did you mean `std::{s}`?")),
                            _ => diag.help(format!(
                                "standard modules are {}; a file of your own is imported by its path in quotes, e.g. `use \"parts.asm\"`",
                                names.iter().map(|n| format!("`std::{n}`")).collect::<Vec<_>>().join(", ")
                            )),
                        };
                        diagnostics.push(diag);
                        None
                    }
                }
            }
            ast::ModuleRef::File { path, .. } => {
                let base = importer.parent().unwrap_or(Path::new(""));
                Some((path.clone(), normalize(&base.join(path))))
            }
        }
    }
}

fn empty_module(file: FileId) -> ast::Module {
    ast::Module { file, items: Vec::new(), unparsed_names: Vec::new() }
}

fn not_source(path: &Path, span: Span, wanted: &str, kind: &str) -> Diagnostic {
    Diagnostic::new(Code::NotSource, span, format!("`{}` is not {wanted}: it seems to be {kind}", path.display()))
        .label("its contents are not shown")
        .help("check the path; asmc never prints a file it cannot read as what it should be")
}

/// Removes `.` and `a/..` without touching the file system, so one file imported by two
/// spellings is loaded once.
fn normalize(path: &Path) -> PathBuf {
    let mut out = PathBuf::new();
    for component in path.components() {
        match component {
            std::path::Component::CurDir => {}
            // `..` cancels the folder before it, never another `..` (or the root).
            std::path::Component::ParentDir => match out.components().next_back() {
                Some(std::path::Component::Normal(_)) => {
                    out.pop();
                }
                Some(std::path::Component::RootDir | std::path::Component::Prefix(_)) => {}
                _ => out.push(".."),
            },
            other => out.push(other.as_os_str()),
        }
    }
    out
}

fn item_name(item: &ast::Item) -> Option<&ast::Ident> {
    match item {
        ast::Item::Use(_) => None,
        ast::Item::Const(c) => Some(&c.name),
        ast::Item::Decl(d) => d.name.as_ref(),
    }
}

fn module_binding_name(module: &ast::ModuleRef) -> String {
    match module {
        ast::ModuleRef::Std(path) => path.last().name.clone(),
        ast::ModuleRef::File { path, .. } => {
            Path::new(path).file_stem().and_then(|s| s.to_str()).unwrap_or("module").to_string()
        }
    }
}

fn bind_scopes(program: &mut Program, by_path: &HashMap<PathBuf, ModuleId>, diagnostics: &mut Diagnostics) {
    for index in 0..program.modules.len() {
        let id = ModuleId(index as u32);
        let mut scope = Scope::default();
        let module = &program.modules[index];
        for name in &module.ast.unparsed_names {
            bind(&mut scope, &name.name, Binding::Poisoned, name.span, diagnostics);
        }
        // In source order, so "first defined here" is the one written first.
        for (item_index, item) in module.ast.items.iter().enumerate() {
            let use_item = match item {
                ast::Item::Use(use_item) => use_item,
                other => {
                    if let Some(name) = item_name(other) {
                        let binding = Binding::Item(ItemRef { module: id, index: item_index as u32 });
                        bind(&mut scope, &name.name, binding, name.span, diagnostics);
                    }
                    continue;
                }
            };
            let target = match &use_item.module {
                ast::ModuleRef::Std(path) if path.segments.len() == 2 && path.segments[0].name == "std" => {
                    stdlib::module_path(&path.segments[1].name).and_then(|p| by_path.get(&p).copied())
                }
                ast::ModuleRef::Std(_) => None,
                ast::ModuleRef::File { path, .. } => {
                    let base = module.path.parent().unwrap_or(Path::new(""));
                    by_path.get(&normalize(&base.join(path))).copied()
                }
            };
            let Some(target) = target else {
                // The failed import was reported; what it would have bound is poisoned.
                match &use_item.tail {
                    ast::UseTail::Module => {
                        let name = module_binding_name(&use_item.module);
                        bind(&mut scope, &name, Binding::Poisoned, use_item.module.span(), diagnostics);
                    }
                    ast::UseTail::Alias(alias) | ast::UseTail::Single { alias: Some(alias), .. } => {
                        bind(&mut scope, &alias.name, Binding::Poisoned, alias.span, diagnostics)
                    }
                    ast::UseTail::Single { item, alias: None } => {
                        bind(&mut scope, &item.name, Binding::Poisoned, item.span, diagnostics)
                    }
                    ast::UseTail::List(names) => {
                        for name in names {
                            bind(&mut scope, &name.name, Binding::Poisoned, name.span, diagnostics);
                        }
                    }
                    ast::UseTail::Glob(_) => scope.poisoned_glob = true,
                }
                continue;
            };
            let target_module = &program.modules[target.0 as usize];
            if use_item.ldraw && matches!(use_item.tail, ast::UseTail::Alias(_) | ast::UseTail::Module) {
                // The model's main assembly is the last one its text declares.
                let main = target_module.ast.items.iter().enumerate().rev().find_map(|(i, item)| match item {
                    ast::Item::Decl(d) if d.kind == ast::DeclKind::Assembly => {
                        d.name.as_ref().map(|n| (i, n.name.clone()))
                    }
                    _ => None,
                });
                let (binding, main_name) = match main {
                    Some((i, n)) => (Binding::Item(ItemRef { module: target, index: i as u32 }), n),
                    None => (Binding::Poisoned, String::new()),
                };
                match &use_item.tail {
                    ast::UseTail::Alias(alias) => bind(&mut scope, &alias.name, binding, alias.span, diagnostics),
                    _ if !main_name.is_empty() => {
                        bind(&mut scope, &main_name, binding, use_item.module.span(), diagnostics)
                    }
                    _ => {}
                }
                continue;
            }
            let item_binding = |name: &ast::Ident, diagnostics: &mut Diagnostics| -> Binding {
                match target_module.locals.get(&name.name) {
                    Some(&item_index) => Binding::Item(ItemRef { module: target, index: item_index }),
                    None if target_module.ast.unparsed_names.iter().any(|n| n.name == name.name) => Binding::Poisoned,
                    None => {
                        let mut diag = Diagnostic::new(
                            Code::UnknownImport,
                            name.span,
                            format!("`{}` has no item `{}`", target_module.name, name.name),
                        )
                        .label("not defined there");
                        diag = match closest(&name.name, target_module.locals.keys().map(String::as_str)) {
                            Some(s) => diag.help(format!("did you mean `{s}`?")),
                            None => diag.help(format!("see the items of `{}` in its file", target_module.name)),
                        };
                        diagnostics.push(diag);
                        Binding::Poisoned
                    }
                }
            };
            match &use_item.tail {
                ast::UseTail::Single { item, alias } => {
                    let binding = item_binding(item, diagnostics);
                    let bound_as = alias.as_ref().unwrap_or(item);
                    bind(&mut scope, &bound_as.name, binding, bound_as.span, diagnostics);
                }
                ast::UseTail::Module => {
                    let name = module_binding_name(&use_item.module);
                    bind(&mut scope, &name, Binding::Module(target), use_item.module.span(), diagnostics);
                }
                ast::UseTail::Alias(alias) => {
                    bind(&mut scope, &alias.name, Binding::Module(target), alias.span, diagnostics);
                }
                ast::UseTail::Glob(_) => scope.globs.push(target),
                ast::UseTail::List(names) => {
                    for name in names {
                        let binding = item_binding(name, diagnostics);
                        bind(&mut scope, &name.name, binding, name.span, diagnostics);
                    }
                }
            }
        }
        program.modules[index].scope = scope;
    }
}

fn bind(scope: &mut Scope, name: &str, binding: Binding, span: Span, diagnostics: &mut Diagnostics) {
    if let Some(previous) = scope.names.get(name) {
        if previous.binding == binding || previous.binding == Binding::Poisoned || binding == Binding::Poisoned {
            return;
        }
        diagnostics.push(
            Diagnostic::new(Code::DuplicateDefinition, span, format!("`{name}` is defined twice"))
                .label("defined again here")
                .with_secondary(previous.span, "first defined here")
                .help("rename one of them, or import under another name with `use ... as ...`"),
        );
        return;
    }
    scope.names.insert(name.to_string(), Bound { binding, span });
}
