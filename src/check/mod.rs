//! Stage 3: give the syntax meaning. Evaluates every item of every loaded module into
//! the SI [`Model`], checking units, value ranges, names, kinds and the structure of
//! assemblies. Errors are collected; an item with errors is left out of the model and
//! everything that does not depend on it is still checked.

mod assembly;
pub use assembly::{GraspFit, grasp_fit};
mod cell;
mod eval;
mod grasp;
mod part;
pub use part::bounds_of;
mod plan;
mod robot;
mod tool;

use std::collections::HashMap;
use std::path::{Path, PathBuf};

pub use eval::{Env, Quantity};

use crate::diag::{Code, Diagnostic, Diagnostics, closest};
use crate::model::{AssemblyId, CellId, GraspId, InstanceKind, Model, PartTypeId, RobotId, ToolId};
use crate::resolve::{ItemKind, ItemRef, Lookup, ModuleId, Program};
use crate::source::{Span, World};
use crate::syntax::ast::{self, Block, DeclKind, Expr, ExprKind, Ident, Stmt};

/// Checks a loaded program. The model holds every item that checked cleanly.
pub fn check(program: &Program, world: &dyn World, diagnostics: &mut Diagnostics) -> Model {
    let mut checker = Checker::new(program, world);
    checker.check_all();
    diagnostics.extend(checker.diagnostics);
    checker.model
}

/// Whether a diagnostic of `code` about `named` (the text it points at), inside a
/// declaration whose statements with syntax errors are left out, holds whatever those
/// statements said: a fault of a statement that is there (a value, a kind, a name that
/// none of the missing ones mentions) or of several that are, and not what the
/// declaration lacks (a property, a part's step, a limit another statement sets).
fn holds_without(code: Code, named: &str, missing: &ast::Incomplete) -> bool {
    match code {
        Code::UnknownName | Code::StepUnknownPart => !missing.words.iter().any(|w| w == named),
        Code::UnknownProperty
        | Code::DuplicateProperty
        | Code::BadArguments
        | Code::UnknownKind
        | Code::MisplacedStatement
        | Code::DuplicateDefinition
        | Code::UnknownModule
        | Code::WrongKind
        | Code::UnknownImport
        | Code::AmbiguousName
        | Code::UnitMismatch
        | Code::MissingUnit
        | Code::NonPositive
        | Code::NotFinite
        | Code::TypeMismatch
        | Code::ConstCycle
        | Code::UnknownUnit
        | Code::PartInTwoSteps
        | Code::BeforeCycle
        | Code::BeforeAgainstSteps
        | Code::RecursiveAssembly
        | Code::DuplicateInstance
        | Code::FileNotFound
        | Code::BadUrdf => true,
        _ => false,
    }
}

/// How deep constants may refer to constants and assemblies contain assemblies: chains
/// beyond this are reported instead of exhausting the stack.
pub const MAX_DEPTH: usize = 128;

/// The most parts an assembly may expand to, subassemblies counted once per placement:
/// beyond it, geometry, plans and motions grow past what a machine holds.
pub const MAX_PARTS: u64 = 200_000;

pub struct Checker<'p> {
    pub program: &'p Program,
    world: &'p dyn World,
    diagnostics: Diagnostics,
    model: Model,
    consts: HashMap<ItemRef, Option<Quantity>>,
    const_stack: Vec<ItemRef>,
    parts: HashMap<ItemRef, Option<PartTypeId>>,
    tools: HashMap<ItemRef, Option<ToolId>>,
    grasps: HashMap<ItemRef, Option<GraspId>>,
    robots: HashMap<ItemRef, Option<RobotId>>,
    /// Each robot's movable joints with their limits, from its URDF.
    robot_joints: HashMap<RobotId, Vec<urdf_rs::Joint>>,
    cells: HashMap<ItemRef, Option<CellId>>,
    /// Assemblies by the span of their name (nested ones have no item of their own).
    assemblies: HashMap<Span, Option<AssemblyId>>,
    assembly_stack: Vec<Span>,
    /// Part types being made from templates, innermost last, with the span of the
    /// template's use.
    instantiating: Vec<(Span, String)>,
    /// Declarations some statements of which had syntax errors, with what is known of
    /// those statements.
    incomplete: Vec<(Span, &'p ast::Incomplete)>,
}

impl<'p> Checker<'p> {
    fn new(program: &'p Program, world: &'p dyn World) -> Checker<'p> {
        Checker {
            program,
            world,
            diagnostics: Diagnostics::default(),
            model: Model::default(),
            consts: HashMap::new(),
            const_stack: Vec::new(),
            parts: HashMap::new(),
            tools: HashMap::new(),
            grasps: HashMap::new(),
            robots: HashMap::new(),
            robot_joints: HashMap::new(),
            cells: HashMap::new(),
            assemblies: HashMap::new(),
            assembly_stack: Vec::new(),
            instantiating: Vec::new(),
            incomplete: program
                .modules
                .iter()
                .flat_map(|m| &m.ast.items)
                .filter_map(|item| match item {
                    ast::Item::Decl(d) => d.incomplete.as_ref().map(|i| (d.span, i)),
                    _ => None,
                })
                .collect(),
        }
    }

    /// `id`, unless the declaration `item` is incomplete: then it is checked but not used,
    /// and what uses it says nothing more (its syntax errors were reported).
    pub fn complete<T>(&self, item: ItemRef, id: T) -> Option<T> {
        Some(id).filter(|_| self.decl(item).incomplete.is_none())
    }

    pub fn report(&mut self, mut diagnostic: Diagnostic) {
        let primary = diagnostic.primary.span;
        let within = |span: &Span| span.file == primary.file && span.start <= primary.start && primary.end <= span.end;
        if let Some((_, missing)) = self.incomplete.iter().find(|(span, _)| within(span)) {
            let named = self.program.sources.text(primary).rsplit("::").next().unwrap_or("");
            if !holds_without(diagnostic.code, named, missing) {
                return;
            }
        }
        // An error inside a template body is the user's arguments' doing: point at them.
        if let Some((span, name)) = self.instantiating.last() {
            diagnostic = diagnostic
                .with_secondary(*span, format!("while making `{name}` from the template with these arguments"));
        }
        self.diagnostics.push(diagnostic);
    }

    fn check_all(&mut self) {
        let program = self.program;
        let mut plans = Vec::new();
        let mut roots = Vec::new();
        for (m, module) in program.modules.iter().enumerate() {
            let module_id = ModuleId(m as u32);
            for (i, item) in module.ast.items.iter().enumerate() {
                let item_ref = ItemRef { module: module_id, index: i as u32 };
                match item {
                    ast::Item::Use(_) => {}
                    ast::Item::Const(c) => {
                        self.const_value(item_ref, c.name.span);
                    }
                    ast::Item::Decl(decl) => {
                        if decl.name.is_none() && decl.kind != DeclKind::Plan {
                            self.report(
                                Diagnostic::new(
                                    Code::MisplacedStatement,
                                    decl.kind_span,
                                    format!("this {} has no name", decl.kind.keyword()),
                                )
                                .label("a name is needed here")
                                .help(format!("write `{} name {{ ... }}`", decl.kind.keyword())),
                            );
                            continue;
                        }
                        match decl.kind {
                            DeclKind::Part => {
                                self.part_type(item_ref);
                            }
                            DeclKind::Tool => {
                                self.tool(item_ref);
                            }
                            DeclKind::Grasp => {
                                self.grasp(item_ref);
                            }
                            DeclKind::Robot => {
                                self.robot(item_ref);
                            }
                            DeclKind::Cell => {
                                self.cell(item_ref);
                            }
                            DeclKind::Assembly => {
                                let id = self.top_assembly(item_ref);
                                if module_id == program.entry && decl.placement.is_some() {
                                    roots.push((id, decl.span));
                                }
                            }
                            DeclKind::Plan => {
                                if module_id == program.entry {
                                    plans.push(decl);
                                }
                            }
                        }
                    }
                }
            }
        }
        for (i, plan) in plans.iter().enumerate() {
            if i == 0 {
                if let Some(settings) = self.plan(program.entry, plan) {
                    self.model.plan = settings;
                }
            } else {
                self.report(
                    Diagnostic::new(Code::DuplicateDefinition, plan.kind_span, "a second `plan` block")
                        .label("defined again here")
                        .with_secondary(plans[0].kind_span, "first defined here")
                        .help("a file has at most one `plan`; merge them"),
                );
            }
        }
        self.size_checks();
        if let [(Some(root), _)] = roots.as_slice() {
            self.model.root = Some(*root);
            self.grasp_fit_checks(*root);
        }
    }

    /// Every assembly's nesting depth and the parts it expands to (a subassembly placed
    /// twice is built twice), whatever order the assemblies were written in: a deep or
    /// exponential nesting is reported here, before any later stage expands it. Only the
    /// innermost assembly over a limit is reported, not each one that contains it.
    fn size_checks(&mut self) {
        let n = self.model.assemblies.len();
        // (depth, parts, over a limit itself or through a child)
        let mut size: Vec<Option<(usize, u64, bool)>> = vec![None; n];
        // On the way down: a cycle cannot reach here (E0506 breaks it), but it would not loop.
        let mut visiting = vec![false; n];
        for start in 0..n {
            let mut stack = vec![(start, false)];
            while let Some((a, children_done)) = stack.pop() {
                if size[a].is_some() {
                    continue;
                }
                let children = self.model.assemblies[a].instances.iter().filter_map(|i| match i.kind {
                    InstanceKind::Subassembly(c) => Some(c.0 as usize),
                    InstanceKind::Part(_) => None,
                });
                if !children_done {
                    if visiting[a] {
                        continue;
                    }
                    visiting[a] = true;
                    stack.push((a, true));
                    stack.extend(children.filter(|&c| size[c].is_none() && !visiting[c]).map(|c| (c, false)));
                    continue;
                }
                let (mut depth, mut parts, mut inherited) = (1, 0u64, false);
                for instance in &self.model.assemblies[a].instances {
                    match instance.kind {
                        InstanceKind::Part(_) => parts = parts.saturating_add(1),
                        InstanceKind::Subassembly(c) => {
                            let (d, p, over) = size[c.0 as usize].unwrap_or((1, 0, false));
                            depth = depth.max(d + 1);
                            parts = parts.saturating_add(p);
                            inherited |= over;
                        }
                    }
                }
                let too_deep = depth > MAX_DEPTH;
                let too_large = parts > MAX_PARTS;
                if (too_deep || too_large) && !inherited {
                    let assembly = &self.model.assemblies[a];
                    let diagnostic = if too_deep {
                        Diagnostic::new(
                            Code::RecursiveAssembly,
                            assembly.span,
                            format!("`{}` nests subassemblies {depth} deep, more than {MAX_DEPTH}", assembly.name),
                        )
                        .label("too deep")
                        .help("flatten some levels of subassemblies")
                    } else {
                        let count = if parts == u64::MAX {
                            "more than 18 billion billion".to_string()
                        } else {
                            crate::diag::thousands(parts)
                        };
                        Diagnostic::new(
                            Code::TooManyParts,
                            assembly.span,
                            format!(
                                "`{}` expands to {count} parts through its subassemblies, more than {}",
                                assembly.name,
                                crate::diag::thousands(MAX_PARTS)
                            ),
                        )
                        .label("each placement of a subassembly builds all of its parts again")
                        .help("place the large subassemblies fewer times, or build fewer copies")
                    };
                    self.report(diagnostic);
                }
                size[a] = Some((depth, parts, inherited || too_deep || too_large));
            }
        }
    }

    /// What `path` means in `module`, as [`Program::lookup`]; an ambiguous name is
    /// reported here and then counts as poisoned.
    pub fn lookup(&mut self, module: ModuleId, path: &ast::Path) -> Lookup {
        match self.program.lookup(module, path) {
            Lookup::Ambiguous(items) => {
                let name = path.to_text();
                // How the module is written in a `use`: a file's path is quoted.
                let written = |item: &ItemRef| {
                    let module = &self.program.module(item.module).name;
                    if module.ends_with(".asm") { format!("\"{module}\"") } else { module.clone() }
                };
                let modules: Vec<String> = items.iter().map(|i| format!("`{}::*`", written(i))).collect();
                let all = if modules.len() == 2 { "both" } else { "all" };
                let mut d = Diagnostic::new(
                    Code::AmbiguousName,
                    path.span,
                    format!("`{name}` is ambiguous: {} {all} define it", modules.join(" and ")),
                )
                .label("which one?");
                for item in &items {
                    let span = self.item_name_span(*item);
                    d = d.with_secondary(span, format!("defined in `{}`", self.program.module(item.module).name));
                }
                let first = written(&items[0]);
                self.report(d.help(format!(
                    "import the one you mean by name, e.g. `use {first}::{name}`: a named import wins over `*`"
                )));
                Lookup::Poisoned
            }
            other => other,
        }
    }

    /// Resolves `path` in `module` to an item that must be of `kind`.
    pub fn resolve_decl(&mut self, module: ModuleId, path: &ast::Path, kind: DeclKind) -> Option<ItemRef> {
        let expected = ItemKind::Decl(kind).describe();
        let wrong_kind = format!(", but {expected} is needed here");
        let label = format!("expected {expected}");
        let defined_here = format!("`{}` is defined here", path.to_text());
        let help = format!("name {expected} here");
        let expected = Expected {
            kinds: &[ItemKind::Decl(kind)],
            wrong_kind: &wrong_kind,
            wrong_kind_label: &label,
            defined_here: Some(&defined_here),
            wrong_kind_help: &help,
            not_module: expected,
            module_label: &label,
            unknown: expected,
        };
        self.resolve_kind(module, path, &expected, || None).map(|(item, _)| item)
    }

    /// Resolves `path` in `module` to an item of one of `expected.kinds`, with its kind.
    /// A module or an item of another kind is reported as E0305, a name that is not
    /// found as E0301 (suggesting `also()` where the program has no closer name); a
    /// poisoned or ambiguous name was reported already. Each is `None`.
    pub fn resolve_kind(
        &mut self,
        module: ModuleId,
        path: &ast::Path,
        expected: &Expected,
        also: impl FnOnce() -> Option<String>,
    ) -> Option<(ItemRef, ItemKind)> {
        match self.lookup(module, path) {
            Lookup::Found(item) => {
                let found = self.program.item_kind(item);
                if expected.kinds.contains(&found) {
                    return Some((item, found));
                }
                let mut d = Diagnostic::new(
                    Code::WrongKind,
                    path.span,
                    format!("`{}` is {}{}", path.to_text(), found.describe(), expected.wrong_kind),
                )
                .label(expected.wrong_kind_label);
                if let Some(defined_here) = expected.defined_here {
                    d = d.with_secondary(self.item_name_span(item), defined_here);
                }
                self.report(d.help(expected.wrong_kind_help));
                None
            }
            Lookup::Poisoned | Lookup::Ambiguous(_) => None,
            Lookup::Module(_) => {
                self.report(
                    Diagnostic::new(
                        Code::WrongKind,
                        path.span,
                        format!("`{}` is a module, not {}", path.to_text(), expected.not_module),
                    )
                    .label(expected.module_label)
                    .help("name an item of the module: `module::item`"),
                );
                None
            }
            Lookup::NotFound { suggestion } => {
                self.unknown_name(path, suggestion.or_else(also), expected.unknown);
                None
            }
        }
    }

    pub fn item_name_span(&self, item: ItemRef) -> Span {
        match self.program.item(item) {
            ast::Item::Decl(d) => d.name.as_ref().map_or(d.kind_span, |n| n.span),
            ast::Item::Const(c) => c.name.span,
            ast::Item::Use(u) => u.span,
        }
    }

    pub fn decl(&self, item: ItemRef) -> &'p ast::Decl {
        match self.program.item(item) {
            ast::Item::Decl(d) => d,
            _ => unreachable!("item {item:?} is not a declaration"),
        }
    }

    pub fn const_value(&mut self, item: ItemRef, used_at: Span) -> Option<Quantity> {
        if let Some(value) = self.consts.get(&item) {
            return *value;
        }
        let ast::Item::Const(c) = self.program.item(item) else { return None };
        if let Some(pos) = self.const_stack.iter().position(|&i| i == item) {
            let mut diag = Diagnostic::new(
                Code::ConstCycle,
                c.name.span,
                format!("`{}` is defined in terms of itself", c.name.name),
            )
            .label("this constant")
            .help("give one constant on the cycle a value that does not refer back");
            for &other in &self.const_stack[pos + 1..] {
                diag = diag.with_secondary(self.item_name_span(other), "part of the cycle");
            }
            if used_at != c.name.span {
                diag = diag.with_secondary(used_at, "used here");
            }
            self.report(diag);
            for &other in &self.const_stack[pos..] {
                self.consts.insert(other, None);
            }
            return None;
        }
        if self.const_stack.len() >= MAX_DEPTH {
            self.report(
                Diagnostic::new(
                    Code::ConstCycle,
                    c.name.span,
                    format!("constants refer to each other more than {MAX_DEPTH} deep"),
                )
                .label("this one is too deep")
                .help("give some constant on the chain a direct value"),
            );
            self.consts.insert(item, None);
            return None;
        }
        self.const_stack.push(item);
        let value = self.eval(Env::module(item.module), &c.value);
        self.const_stack.pop();
        // A cycle found below already fixed this constant's value to `None`.
        let value = if self.consts.contains_key(&item) { None } else { value };
        self.consts.insert(item, value);
        value
    }

    /// A path relative to the directory of the module's file.
    pub fn relative_path(&self, module: ModuleId, file: &str) -> PathBuf {
        let base = self.program.module(module).path.parent().unwrap_or(Path::new(""));
        base.join(file)
    }

    pub fn require_file(&mut self, path: &Path, span: Span, what: &str) -> Option<String> {
        match self.world.read(path) {
            Ok(text) => Some(text),
            Err(error) => {
                self.report(
                    Diagnostic::new(Code::FileNotFound, span, format!("cannot read {what} `{}`", path.display()))
                        .label(error.to_string())
                        .help("paths are relative to the file that names them"),
                );
                None
            }
        }
    }

    pub fn require_binary_file(&mut self, path: &Path, span: Span, what: &str) -> bool {
        match self.world.read_bytes(path) {
            Ok(_) => true,
            Err(error) => {
                self.report(
                    Diagnostic::new(Code::FileNotFound, span, format!("cannot read {what} `{}`", path.display()))
                        .label(error.to_string())
                        .help("paths are relative to the file that names them"),
                );
                false
            }
        }
    }

    /// Groups a block's properties by key, reporting unknown keys and statements that
    /// do not belong in this kind of block.
    pub fn props<'b>(&mut self, block: Option<&'b Block>, allowed: &[&'static str], context: &str) -> Props<'b> {
        let mut props = Props { entries: Vec::new(), suggested: Vec::new(), had_errors: false };
        let Some(block) = block else { return props };
        for stmt in &block.stmts {
            match stmt {
                Stmt::Prop { key, values, pose, block, span } => {
                    if allowed.contains(&key.name.as_str()) {
                        props.entries.push(Prop { key, values, pose, block: block.as_ref(), span: *span });
                    } else {
                        if let Some(s) = self.unknown_property(key, allowed, context) {
                            props.suggested.push(s);
                        }
                        props.had_errors = true;
                    }
                }
                other => {
                    self.misplaced(other, context);
                    props.had_errors = true;
                }
            }
        }
        props
    }

    /// Reports an unknown property; returns the property it was probably meant to be.
    pub fn unknown_property(&mut self, key: &Ident, allowed: &[&'static str], context: &str) -> Option<&'static str> {
        let suggestion = closest(&key.name, allowed.iter().copied());
        let help = match suggestion {
            Some(s) => format!("did you mean `{s}`? {context} has {}", allowed.join(", ")),
            None => format!("{context} has {}", allowed.join(", ")),
        };
        self.report(
            Diagnostic::new(Code::UnknownProperty, key.span, format!("unknown property `{}` in {context}", key.name))
                .label("not a property here")
                .help(help),
        );
        suggestion
    }

    pub fn misplaced(&mut self, stmt: &Stmt, context: &str) {
        let what = match stmt {
            Stmt::Before { .. } => "an ordering constraint",
            Stmt::Instance { .. } => "a part instance",
            Stmt::Call { .. } => "a bare call",
            Stmt::Prop { .. } => "this property",
        };
        self.report(
            Diagnostic::new(Code::MisplacedStatement, stmt.span(), format!("{what} is not allowed in {context}"))
                .label("not allowed here")
                .help(match stmt {
                    Stmt::Before { .. } | Stmt::Instance { .. } => {
                        "instances and `before` belong in an `assembly`".to_string()
                    }
                    Stmt::Call { call, .. } => format!(
                        "a call has no space before `(`; if `{}` is a property, put a space before its value: `{} (...)`",
                        call.callee.to_text(),
                        call.callee.to_text()
                    ),
                    Stmt::Prop { .. } => format!("see docs/language.md for what {context} contains"),
                }),
        );
    }

    /// The single value of a property; reports a missing value, extra values, and a pose
    /// or block where none belongs.
    pub fn single<'b>(&mut self, prop: &Prop<'b>, what: &str) -> Option<&'b Expr> {
        self.single_value(prop, what, false)
    }

    /// [`Checker::single`] on a property that may also carry a pose.
    pub fn single_value<'b>(&mut self, prop: &Prop<'b>, what: &str, pose_allowed: bool) -> Option<&'b Expr> {
        self.no_extras(prop, pose_allowed);
        match prop.values {
            [value] => Some(value),
            [] => {
                self.report(
                    Diagnostic::new(Code::TypeMismatch, prop.key.span, format!("`{}` needs a value", prop.key.name))
                        .label(format!("expected {what}"))
                        .help(format!("write `{} <{what}>`", prop.key.name)),
                );
                None
            }
            [_, extra, ..] => {
                self.report(
                    Diagnostic::new(Code::TypeMismatch, extra.span, format!("`{}` takes one value", prop.key.name))
                        .label("unexpected extra value")
                        .help(format!("`{}` is {what}", prop.key.name)),
                );
                None
            }
        }
    }

    /// Reports a pose (unless `pose_allowed`) or a block on a property that has neither.
    pub fn no_extras(&mut self, prop: &Prop, pose_allowed: bool) {
        if !pose_allowed && let Some(clause) = prop.pose.clauses.first() {
            self.report(
                Diagnostic::new(Code::MisplacedStatement, clause.span, format!("`{}` has no pose", prop.key.name))
                    .label("unexpected pose")
                    .help("remove the `at`/`level`/`rot` clause"),
            );
        }
        if let Some(block) = prop.block {
            self.report(
                Diagnostic::new(Code::MisplacedStatement, block.span, format!("`{}` takes no block", prop.key.name))
                    .label("unexpected block")
                    .help("remove the `{ ... }`"),
            );
        }
    }
}

/// What a path must name where it is used ([`Checker::resolve_kind`]), and the words
/// for a path that names something else or nothing.
pub struct Expected<'a> {
    /// The kinds of item that fit.
    pub kinds: &'a [ItemKind],
    /// What follows "`name` is \<its kind\>" for an item of another kind: ", not a number".
    pub wrong_kind: &'a str,
    /// The label on a path to an item of another kind.
    pub wrong_kind_label: &'a str,
    /// The secondary label on that item's name, if it gets one.
    pub defined_here: Option<&'a str>,
    /// The help for an item of another kind.
    pub wrong_kind_help: &'a str,
    /// What follows "`name` is a module, not ".
    pub not_module: &'a str,
    /// The label on a path to a module.
    pub module_label: &'a str,
    /// What a name that is not found was expected to be ([`Checker::unknown_name`]).
    pub unknown: &'a str,
}

/// One property statement of a block.
#[derive(Clone, Copy)]
pub struct Prop<'b> {
    pub key: &'b Ident,
    pub values: &'b [Expr],
    pub pose: &'b ast::Pose,
    pub block: Option<&'b Block>,
    pub span: Span,
}

pub struct Props<'b> {
    entries: Vec<Prop<'b>>,
    /// Known properties that unknown ones were probably meant to be: a misspelt `shpe`
    /// is reported once, not again as a missing `shape`.
    suggested: Vec<&'static str>,
    /// Whether the block had unknown or misplaced statements.
    pub had_errors: bool,
}

impl<'b> Props<'b> {
    pub fn all<'s>(&'s self, key: &'s str) -> impl Iterator<Item = Prop<'b>> + 's {
        self.entries.iter().filter(move |p| p.key.name == key).copied()
    }

    /// The property if given, reporting every repetition.
    pub fn one(&self, checker: &mut Checker, key: &str) -> Option<Prop<'b>> {
        let mut found = self.all(key);
        let first = found.next()?;
        for again in found {
            checker.report(
                Diagnostic::new(Code::DuplicateProperty, again.key.span, format!("`{key}` given twice"))
                    .label("given again here")
                    .with_secondary(first.key.span, "first given here")
                    .help(format!("`{key}` can appear once; remove one")),
            );
        }
        Some(first)
    }

    /// Like [`Props::one`], and reports when missing.
    pub fn required(
        &self,
        checker: &mut Checker,
        key: &str,
        decl_span: Span,
        context: &str,
        example: &str,
    ) -> Option<Prop<'b>> {
        let found = self.one(checker, key);
        if found.is_none() && !self.suggested.contains(&key) {
            checker.report(
                Diagnostic::new(Code::MissingProperty, decl_span, format!("{context} has no `{key}`"))
                    .label(format!("`{key}` is missing"))
                    .help(format!("add e.g. `{example}`")),
            );
        }
        found
    }
}

/// An expression to hang a diagnostic on where the user wrote nothing.
fn placeholder(span: Span) -> ast::Expr {
    ast::Expr { kind: ExprKind::Tuple(Vec::new()), span }
}
