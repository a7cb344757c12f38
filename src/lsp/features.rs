//! What the editor asks about a file: its outline, what a name refers to, what to show
//! on hover, what may be typed next, and the fixes a diagnostic offers. Each answer is
//! computed from the checked program of the file's current text.

use std::collections::BTreeSet;

use lsp_types as lsp;

use super::convert::{offset_of, path_to_uri, position_of, range_of};
use crate::driver::Checked;
use crate::model::Model;
use crate::resolve::{ItemRef, Lookup, Program};
use crate::source::{SourceMap, Span};
use crate::syntax::ast::{self, Decl, DeclKind, Expr, ExprKind, Item, Stmt, UnitName};
use crate::units::Unit;

/// The outline of a file: its items, and inside them their steps and parts.
pub fn symbols(checked: &Checked) -> Vec<lsp::DocumentSymbol> {
    let program = &checked.program;
    let module = program.module(program.entry);
    let sources = &program.sources;
    module
        .ast
        .items
        .iter()
        .filter_map(|item| match item {
            Item::Decl(decl) => Some(decl_symbol(decl, sources)),
            Item::Const(c) => {
                Some(symbol(&c.name.name, "const", lsp::SymbolKind::CONSTANT, c.span, c.name.span, sources))
            }
            Item::Use(_) => None,
        })
        .collect()
}

fn decl_symbol(decl: &Decl, sources: &SourceMap) -> lsp::DocumentSymbol {
    let kind = match decl.kind {
        DeclKind::Part => lsp::SymbolKind::CLASS,
        DeclKind::Tool => lsp::SymbolKind::INTERFACE,
        DeclKind::Grasp => lsp::SymbolKind::METHOD,
        DeclKind::Robot => lsp::SymbolKind::MODULE,
        DeclKind::Cell => lsp::SymbolKind::NAMESPACE,
        DeclKind::Assembly => lsp::SymbolKind::STRUCT,
        DeclKind::Plan => lsp::SymbolKind::OBJECT,
    };
    let (name, selection) = match &decl.name {
        Some(name) => (name.name.clone(), name.span),
        None => (decl.kind.keyword().to_string(), decl.kind_span),
    };
    let mut out = symbol(&name, decl.kind.keyword(), kind, decl.span, selection, sources);
    if let Some(body) = &decl.body {
        out.children = Some(block_symbols(&body.stmts, sources));
    }
    out
}

fn block_symbols(stmts: &[Stmt], sources: &SourceMap) -> Vec<lsp::DocumentSymbol> {
    let mut out = Vec::new();
    for stmt in stmts {
        match stmt {
            Stmt::Instance { name, ty, span, .. } => {
                out.push(symbol(&name.name, &ty.to_text(), lsp::SymbolKind::FIELD, *span, name.span, sources));
            }
            Stmt::Prop { key, values, block: Some(block), span, .. } => {
                let title = match values.first().map(|v| &v.kind) {
                    Some(ExprKind::Str(s)) => format!("{} \"{s}\"", key.name),
                    _ => key.name.clone(),
                };
                let mut s = symbol(&title, "", lsp::SymbolKind::NAMESPACE, *span, key.span, sources);
                s.children = Some(block_symbols(&block.stmts, sources));
                out.push(s);
            }
            _ => {}
        }
    }
    out
}

#[allow(deprecated)] // `deprecated` is a required field of the struct.
fn symbol(
    name: &str,
    detail: &str,
    kind: lsp::SymbolKind,
    span: Span,
    selection: Span,
    sources: &SourceMap,
) -> lsp::DocumentSymbol {
    lsp::DocumentSymbol {
        name: if name.is_empty() { "_".into() } else { name.into() },
        detail: (!detail.is_empty()).then(|| detail.to_string()),
        kind,
        tags: None,
        deprecated: None,
        range: range_of(sources, span),
        selection_range: range_of(sources, selection),
        children: None,
    }
}

/// A name used in the file, and what it is: a path to an item, or a number's unit.
enum Use<'a> {
    Path(&'a ast::Path),
    Unit(Unit, Span, f64),
}

/// Every path and unit in the entry module, in source order.
fn uses(module: &ast::Module) -> Vec<Use<'_>> {
    let mut out = Vec::new();
    for item in &module.items {
        match item {
            Item::Use(_) => {}
            Item::Const(c) => expr_uses(&c.value, &mut out),
            Item::Decl(d) => {
                if let Some(base) = &d.base {
                    out.push(Use::Path(&base.path));
                    for arg in base.args.iter().flatten() {
                        expr_uses(&arg.value, &mut out);
                    }
                }
                if let Some(placement) = &d.placement {
                    out.push(Use::Path(&placement.cell));
                    pose_uses(&placement.pose, &mut out);
                }
                for p in d.params.iter().flatten() {
                    if let Some(default) = &p.default {
                        expr_uses(default, &mut out);
                    }
                }
                if let Some(body) = &d.body {
                    stmt_uses(&body.stmts, &mut out);
                }
            }
        }
    }
    out
}

fn stmt_uses<'a>(stmts: &'a [Stmt], out: &mut Vec<Use<'a>>) {
    for stmt in stmts {
        match stmt {
            Stmt::Before { .. } => {}
            Stmt::Instance { ty, args, pose, .. } => {
                out.push(Use::Path(ty));
                for arg in args.iter().flatten() {
                    expr_uses(&arg.value, out);
                }
                pose_uses(pose, out);
            }
            Stmt::Call { call, pose, .. } => {
                call_uses(call, out);
                pose_uses(pose, out);
            }
            Stmt::Prop { values, pose, block, .. } => {
                for v in values {
                    expr_uses(v, out);
                }
                pose_uses(pose, out);
                if let Some(block) = block {
                    stmt_uses(&block.stmts, out);
                }
            }
        }
    }
}

fn pose_uses<'a>(pose: &'a ast::Pose, out: &mut Vec<Use<'a>>) {
    for clause in &pose.clauses {
        expr_uses(&clause.value, out);
    }
}

fn call_uses<'a>(call: &'a ast::Call, out: &mut Vec<Use<'a>>) {
    out.push(Use::Path(&call.callee));
    for arg in &call.args {
        expr_uses(&arg.value, out);
    }
}

fn expr_uses<'a>(expr: &'a Expr, out: &mut Vec<Use<'a>>) {
    match &expr.kind {
        ExprKind::Number { value, unit: Some((UnitName::Known(unit), span)), .. } => {
            out.push(Use::Unit(*unit, *span, *value))
        }
        ExprKind::Number { .. } | ExprKind::Str(_) | ExprKind::Bool(_) => {}
        ExprKind::Path(p) => out.push(Use::Path(p)),
        ExprKind::Call(call) => call_uses(call, out),
        ExprKind::List(items) | ExprKind::Tuple(items) => {
            for e in items {
                expr_uses(e, out);
            }
        }
        ExprKind::Paren(e) | ExprKind::Unary(_, e) => expr_uses(e, out),
        ExprKind::Range(a, b) | ExprKind::Binary(_, a, b) => {
            expr_uses(a, out);
            expr_uses(b, out);
        }
    }
}

/// The use under byte `offset` of the entry file.
fn use_at(program: &Program, offset: usize) -> Option<Use<'_>> {
    let module = &program.module(program.entry).ast;
    let inside = |span: Span| span.start as usize <= offset && offset <= span.end as usize;
    uses(module).into_iter().find(|u| match u {
        Use::Path(p) => inside(p.span),
        Use::Unit(_, span, _) => inside(*span),
    })
}

/// The item a path names, if it names one.
fn item_of(program: &Program, path: &ast::Path) -> Option<ItemRef> {
    match program.lookup(program.entry, path) {
        Lookup::Found(item) => Some(item),
        _ => None,
    }
}

/// Where the item the name under `position` refers to is defined: a file of the
/// project, or the standard library (written out once to the cache folder, so that the
/// editor can open it).
pub fn definition(checked: &Checked, text: &str, position: lsp::Position) -> Option<lsp::Location> {
    let program = &checked.program;
    let Some(Use::Path(path)) = use_at(program, offset_of(text, position)) else { return None };
    let item = item_of(program, path)?;
    let span = name_span(program.item(item));
    let module = program.module(item.module);
    let file_path = if crate::stdlib::is_std(&module.path) { stdlib_copy(&module.path)? } else { module.path.clone() };
    Some(lsp::Location { uri: path_to_uri(&file_path), range: range_of(&program.sources, span) })
}

fn name_span(item: &Item) -> Span {
    match item {
        Item::Decl(d) => d.name.as_ref().map_or(d.kind_span, |n| n.span),
        Item::Const(c) => c.name.span,
        Item::Use(u) => u.span,
    }
}

/// A stdlib file written out where an editor can open it: the cache folder, under the
/// compiler's version, written whole or not at all.
fn stdlib_copy(path: &std::path::Path) -> Option<std::path::PathBuf> {
    let text = crate::stdlib::read(path)?;
    let rest = path.strip_prefix(crate::stdlib::ROOT).ok()?;
    let target = crate::source::cache_dir()?.join(format!("stdlib-{}", env!("CARGO_PKG_VERSION"))).join(rest);
    if std::fs::read_to_string(&target).ok().as_deref() != Some(text) {
        std::fs::create_dir_all(target.parent()?).ok()?;
        crate::atomic::write(&target, text.as_bytes()).ok()?;
    }
    Some(target)
}

/// What to show for the name or unit under `position`, or for the diagnostic there.
pub fn hover(
    checked: &Checked,
    text: &str,
    position: lsp::Position,
    diagnostics: &[lsp::Diagnostic],
) -> Option<lsp::Hover> {
    let program = &checked.program;
    let offset = offset_of(text, position);
    let mut parts: Vec<String> = Vec::new();
    let mut range = None;
    match use_at(program, offset) {
        Some(Use::Path(path)) => {
            if let Some(item) = item_of(program, path) {
                parts.push(describe_item(program, &checked.model, item));
                range = Some(range_of(&program.sources, path.span));
            }
        }
        Some(Use::Unit(unit, span, value)) => {
            let si = value * unit.to_si();
            parts.push(format!("`{} {}` = {} {}", value, unit.symbol(), trim(si), unit.dim().si_unit()));
            range = Some(range_of(&program.sources, span));
        }
        None => {}
    }
    for d in diagnostics {
        let (start, end) = (offset_of(text, d.range.start), offset_of(text, d.range.end));
        if let Some(lsp::NumberOrString::String(code)) = &d.code
            && start <= offset
            && offset <= end.max(start + 1)
            && let Some(code) = crate::diag::Code::parse(code)
        {
            parts.push(format!("**{}**: {}\n\n{}", code.as_str(), code.title(), code.explanation()));
        }
    }
    if parts.is_empty() {
        return None;
    }
    Some(lsp::Hover {
        contents: lsp::HoverContents::Markup(lsp::MarkupContent {
            kind: lsp::MarkupKind::Markdown,
            value: parts.join("\n\n---\n\n"),
        }),
        range,
    })
}

/// A number without trailing zeros.
fn trim(value: f64) -> String {
    let text = format!("{value:.6}");
    let text = text.trim_end_matches('0').trim_end_matches('.');
    if text == "-0" { "0".into() } else { text.into() }
}

/// An item's kind, qualified name and header line, and what the checked model knows of
/// it: a part's size, a grasp's tool and cost.
fn describe_item(program: &Program, model: &Model, item: ItemRef) -> String {
    let name = program.qualified_name(item);
    let ast_item = program.item(item);
    let header = match ast_item {
        Item::Decl(d) => {
            let text = program.sources.get(d.span.file).text.clone();
            let end = d.body.as_ref().map_or(d.span.end, |b| b.span.start) as usize;
            text[d.span.start as usize..end.min(text.len())].trim().to_string()
        }
        Item::Const(c) => {
            let text = program.sources.get(c.span.file).text.clone();
            text[c.span.start as usize..(c.span.end as usize).min(text.len())].trim().to_string()
        }
        Item::Use(_) => String::new(),
    };
    let mut out = format!("{} `{name}`\n\n```asmc\n{header}\n```", program.item_kind(item).describe());
    if let Item::Decl(d) = ast_item {
        match d.kind {
            DeclKind::Part => {
                // Checking names each part type by the item's qualified name.
                let bounds = model.part_types.iter().find(|p| p.name == name).map(|p| crate::check::bounds_of(&p.body));
                if let Some(bounds) = bounds.filter(|b| b.min.x <= b.max.x) {
                    let size = bounds.extent();
                    out.push_str(&format!(
                        "\n\nsize {} × {} × {} mm",
                        trim(size.x * 1e3),
                        trim(size.y * 1e3),
                        trim(size.z * 1e3)
                    ));
                }
            }
            DeclKind::Grasp => {
                if let Some(grasp) = model.grasps.iter().find(|g| g.name == name) {
                    out.push_str(&format!("\n\ntool `{}`, cost {}", model.tool(grasp.tool).name, trim(grasp.cost)));
                }
            }
            _ => {}
        }
    }
    out
}

/// The keywords the language has, for completion.
const KEYWORDS: &[&str] = &[
    "use", "const", "part", "tool", "grasp", "robot", "cell", "assembly", "plan", "step", "before", "at", "level",
    "rot", "in", "as", "true", "false",
];

/// What may be typed at `position`: after `std::`, the stdlib's modules; after a number,
/// units; otherwise keywords and the names in scope (with their kinds).
pub fn completion(checked: &Checked, text: &str, position: lsp::Position) -> Vec<lsp::CompletionItem> {
    let offset = offset_of(text, position);
    let before = &text[..offset];
    let word_start = before.rfind(|c: char| !(c.is_alphanumeric() || c == '_' || c == ':')).map_or(0, |i| i + 1);
    let word = &before[word_start..];
    let mut items = Vec::new();
    if let Some(rest) = word.strip_prefix("std::")
        && !rest.contains("::")
    {
        for name in crate::stdlib::module_names() {
            items.push(item(name, lsp::CompletionItemKind::MODULE, "standard library module"));
        }
        return items;
    }
    // Right after a number (and a space): a unit.
    let trimmed = before[..word_start].trim_end();
    if trimmed.ends_with(|c: char| c.is_ascii_digit()) && word_start > trimmed.len() {
        for unit in Unit::ALL {
            let detail = format!("1 {} = {} {}", unit.symbol(), trim(unit.to_si()), unit.dim().si_unit());
            items.push(item(unit.symbol(), lsp::CompletionItemKind::UNIT, &detail));
        }
        return items;
    }
    for keyword in KEYWORDS {
        items.push(item(keyword, lsp::CompletionItemKind::KEYWORD, "keyword"));
    }
    let program = &checked.program;
    let mut seen = BTreeSet::new();
    for (name, item_ref) in program.names_in_scope(program.entry) {
        if !seen.insert(name.clone()) {
            continue;
        }
        let (kind, detail) = match item_ref {
            Some(i) => {
                let kind = match program.item_kind(i) {
                    crate::resolve::ItemKind::Const => lsp::CompletionItemKind::CONSTANT,
                    crate::resolve::ItemKind::Decl(DeclKind::Part) => lsp::CompletionItemKind::CLASS,
                    crate::resolve::ItemKind::Decl(DeclKind::Grasp) => lsp::CompletionItemKind::METHOD,
                    crate::resolve::ItemKind::Decl(DeclKind::Tool) => lsp::CompletionItemKind::INTERFACE,
                    crate::resolve::ItemKind::Decl(_) => lsp::CompletionItemKind::STRUCT,
                };
                (kind, format!("{} {}", program.item_kind(i).describe(), program.qualified_name(i)))
            }
            None => (lsp::CompletionItemKind::MODULE, "module".to_string()),
        };
        items.push(item(&name, kind, &detail));
    }
    items
}

fn item(label: &str, kind: lsp::CompletionItemKind, detail: &str) -> lsp::CompletionItem {
    lsp::CompletionItem {
        label: label.into(),
        kind: Some(kind),
        detail: Some(detail.into()),
        ..lsp::CompletionItem::default()
    }
}

/// The fixes for the diagnostics the editor sends: each did-you-mean replaces the
/// diagnostic's range with its suggestion.
pub fn code_actions(uri: &lsp::Uri, diagnostics: &[lsp::Diagnostic]) -> Vec<lsp::CodeActionOrCommand> {
    diagnostics
        .iter()
        .filter_map(|d| {
            let replacement = d.data.as_ref()?.get("replacement")?.as_str()?.to_string();
            let edit = lsp::TextEdit { range: d.range, new_text: replacement.clone() };
            Some(lsp::CodeActionOrCommand::CodeAction(lsp::CodeAction {
                title: format!("Replace with `{replacement}`"),
                kind: Some(lsp::CodeActionKind::QUICKFIX),
                diagnostics: Some(vec![d.clone()]),
                edit: Some(lsp::WorkspaceEdit {
                    changes: Some([(uri.clone(), vec![edit])].into_iter().collect()),
                    ..lsp::WorkspaceEdit::default()
                }),
                is_preferred: Some(true),
                ..lsp::CodeAction::default()
            }))
        })
        .collect()
}

/// The whole text formatted as `asmc fmt` would, as one edit; `None` when it does not
/// parse (the formatter keeps every comment, so it refuses broken text).
pub fn formatting(text: &str) -> Option<Vec<lsp::TextEdit>> {
    let formatted = crate::format::format_source(text).ok()?;
    if formatted == text {
        return Some(Vec::new());
    }
    let end = position_of(text, text.len());
    Some(vec![lsp::TextEdit {
        range: lsp::Range { start: lsp::Position { line: 0, character: 0 }, end },
        new_text: formatted,
    }])
}
