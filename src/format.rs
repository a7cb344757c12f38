//! `asmc fmt`: prints a syntax tree back in canonical form, keeping comments.
//!
//! Canonical means: four-space indentation, one statement per line, single spaces
//! between tokens, calls written `name(a, b)`, at most one blank line kept where the
//! author left blank lines. A block with one simple statement that the author wrote on
//! one line stays on one line. Comments stay where they were relative to the code: on
//! their own line before a statement, or at the end of a statement's line.

use crate::diag::Diagnostic;
use crate::source::FileId;
use crate::syntax::{self, ast::*};

/// Formats a whole file; `Err` with the syntax errors if it does not parse.
pub fn format_source(text: &str) -> Result<String, Vec<Diagnostic>> {
    let (module, errors) = syntax::parse(FileId(0), text);
    if !errors.is_empty() {
        return Err(errors);
    }
    let mut printer = Printer {
        src: text,
        comments: comments(text),
        next_comment: 0,
        out: String::new(),
        indent: 0,
        last_end: 0,
        comment_end: None,
    };
    for item in &module.items {
        printer.node_start(item.span().start as usize);
        printer.item(item);
        printer.last_end = item.span().end as usize;
    }
    printer.flush_comments(text.len());
    let mut out = printer.out;
    while out.ends_with("\n\n") {
        out.pop();
    }
    if out.trim().is_empty() {
        out.clear();
    }
    Ok(out)
}

struct Comment {
    start: usize,
    end: usize,
    /// Nothing but whitespace before it on its line.
    own_line: bool,
}

/// Finds `//` comments outside strings.
fn comments(text: &str) -> Vec<Comment> {
    let bytes = text.as_bytes();
    let mut found = Vec::new();
    let mut i = 0;
    let mut in_string = false;
    let mut line_start = 0;
    while i < bytes.len() {
        match bytes[i] {
            b'\n' => {
                in_string = false;
                line_start = i + 1;
            }
            b'\\' if in_string => i += 1,
            b'"' => in_string = !in_string,
            b'/' if !in_string && bytes.get(i + 1) == Some(&b'/') => {
                let end = text[i..].find('\n').map_or(text.len(), |n| i + n);
                let own_line = text[line_start..i].trim().is_empty();
                found.push(Comment { start: i, end, own_line });
                i = end;
                continue;
            }
            _ => {}
        }
        i += 1;
    }
    found
}

struct Printer<'a> {
    src: &'a str,
    comments: Vec<Comment>,
    next_comment: usize,
    out: String,
    indent: usize,
    /// Source offset just past the last node or comment printed.
    last_end: usize,
    /// The length of `out` just after the last comment printed: when nothing came after
    /// it, the last line ends in a comment and cannot take another.
    comment_end: Option<usize>,
}

impl Printer<'_> {
    fn line(&mut self, text: &str) {
        for _ in 0..self.indent {
            self.out.push_str("    ");
        }
        self.out.push_str(text.trim_end());
        self.out.push('\n');
    }

    fn blank_between(&self, from: usize, to: usize) -> bool {
        let gap = self.src.get(from..to).unwrap_or("");
        let mut newlines = 0;
        for c in gap.chars() {
            if c == '\n' {
                newlines += 1;
                if newlines >= 2 {
                    return true;
                }
            } else if !c.is_whitespace() {
                newlines = 0;
            }
        }
        false
    }

    fn at_block_start(&self) -> bool {
        self.out.is_empty() || self.out.ends_with("{\n") || self.out.ends_with("\n\n")
    }

    fn separate(&mut self, to: usize) {
        if self.blank_between(self.last_end, to) && !self.at_block_start() {
            self.out.push('\n');
        }
    }

    /// Prints the comments that start before `pos`.
    fn flush_comments(&mut self, pos: usize) {
        while let Some(comment) = self.comments.get(self.next_comment) {
            if comment.start >= pos {
                break;
            }
            let (start, end, own_line) = (comment.start, comment.end, comment.own_line);
            let text = self.src[start..end].trim_end().to_string();
            let line_ends_in_comment = self.comment_end == Some(self.out.len());
            if !own_line && self.out.ends_with('\n') && !self.out.trim().is_empty() && !line_ends_in_comment {
                self.out.pop();
                self.out.push(' ');
                self.out.push_str(&text);
                self.out.push('\n');
            } else {
                self.separate(start);
                self.line(&text);
            }
            self.last_end = end;
            self.comment_end = Some(self.out.len());
            self.next_comment += 1;
        }
    }

    fn node_start(&mut self, pos: usize) {
        self.flush_comments(pos);
        self.separate(pos);
    }

    fn item(&mut self, item: &Item) {
        match item {
            Item::Use(u) => {
                let module = match &u.module {
                    ModuleRef::Std(p) => p.to_text(),
                    ModuleRef::File { path, .. } if u.ldraw => format!("ldraw {}", quote(path)),
                    ModuleRef::File { path, .. } => quote(path),
                };
                let tail = match &u.tail {
                    UseTail::Module => String::new(),
                    UseTail::Alias(a) => format!(" as {}", a.name),
                    UseTail::Glob(_) => "::*".to_string(),
                    UseTail::Single { item, alias: None } => format!("::{}", item.name),
                    UseTail::Single { item, alias: Some(a) } => format!("::{} as {}", item.name, a.name),
                    UseTail::List(names) => {
                        format!("::{{{}}}", names.iter().map(|n| n.name.as_str()).collect::<Vec<_>>().join(", "))
                    }
                };
                self.line(&format!("use {module}{tail}"));
            }
            Item::Const(c) => self.line(&format!("const {} = {}", c.name.name, expr(&c.value))),
            Item::Decl(d) => {
                let mut head = d.kind.keyword().to_string();
                if let Some(name) = &d.name {
                    head.push(' ');
                    head.push_str(&name.name);
                }
                if let Some(params) = &d.params {
                    let params: Vec<String> = params
                        .iter()
                        .map(|p| match &p.default {
                            Some(default) => format!("{}: {} = {}", p.name.name, p.ty.name, expr(default)),
                            None => format!("{}: {}", p.name.name, p.ty.name),
                        })
                        .collect();
                    head.push_str(&format!("({})", params.join(", ")));
                }
                if let Some(base) = &d.base {
                    head.push_str(": ");
                    head.push_str(&base.path.to_text());
                    if let Some(args) = &base.args {
                        head.push_str(&format!("({})", args_text(args)));
                    }
                }
                if let Some(placement) = &d.placement {
                    head.push_str(&format!(" in {}{}", placement.cell.to_text(), pose(&placement.pose)));
                }
                self.with_block(head, d.body.as_ref());
            }
        }
    }

    /// Prints `head { ... }`: on one line when the author did and it is simple.
    fn with_block(&mut self, head: String, block: Option<&Block>) {
        let Some(block) = block else {
            self.line(&head);
            return;
        };
        let (start, end) = (block.span.start as usize, block.span.end as usize);
        let has_comment = self.comments[self.next_comment..].iter().any(|c| c.start > start && c.start < end);
        let one_line = !self.src[start..end].contains('\n') && !has_comment;
        if block.stmts.is_empty() && !has_comment {
            self.line(&format!("{head} {{}}"));
            return;
        }
        if one_line
            && let [stmt] = block.stmts.as_slice()
            && !matches!(stmt, Stmt::Prop { block: Some(_), .. })
        {
            self.line(&format!("{head} {{ {} }}", stmt_head(stmt)));
            return;
        }
        self.line(&format!("{head} {{"));
        self.last_end = start + 1;
        self.indent += 1;
        for stmt in &block.stmts {
            let span = stmt.span();
            self.node_start(span.start as usize);
            self.stmt(stmt);
            self.last_end = span.end as usize;
        }
        self.flush_comments(end.saturating_sub(1));
        self.indent -= 1;
        self.line("}");
        self.last_end = end;
    }

    fn stmt(&mut self, stmt: &Stmt) {
        match stmt {
            Stmt::Prop { block: Some(block), .. } => self.with_block(stmt_head(stmt), Some(block)),
            _ => self.line(&stmt_head(stmt)),
        }
    }
}

/// A statement without its block.
fn stmt_head(stmt: &Stmt) -> String {
    match stmt {
        Stmt::Before { first, then, .. } => format!("{} before {}", first.name, then.name),
        Stmt::Instance { name, ty, args, pose: p, .. } => {
            let args = args.as_ref().map(|a| format!("({})", args_text(a))).unwrap_or_default();
            format!("{}: {}{args}{}", name.name, ty.to_text(), pose(p))
        }
        Stmt::Call { call: c, pose: p, .. } => format!("{}{}", call(c), pose(p)),
        Stmt::Prop { key, values, pose: p, .. } => {
            let mut text = key.name.clone();
            if !values.is_empty() {
                text.push(' ');
                text.push_str(&values.iter().map(expr).collect::<Vec<_>>().join(", "));
            }
            text.push_str(&pose(p));
            text
        }
    }
}

fn pose(pose: &Pose) -> String {
    pose.clauses.iter().map(|c| format!(" {} {}", c.kind.keyword(), expr(&c.value))).collect()
}

fn args_text(args: &[Arg]) -> String {
    args.iter()
        .map(|a| match &a.name {
            Some(name) => format!("{}: {}", name.name, expr(&a.value)),
            None => expr(&a.value),
        })
        .collect::<Vec<_>>()
        .join(", ")
}

fn call(c: &Call) -> String {
    format!("{}({})", c.callee.to_text(), args_text(&c.args))
}

fn quote(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\t' => out.push_str("\\t"),
            other => out.push(other),
        }
    }
    out.push('"');
    out
}

pub fn expr(e: &Expr) -> String {
    match &e.kind {
        ExprKind::Number { text, unit, .. } => match unit {
            Some((unit, _)) => format!("{text} {}", unit.text()),
            None => text.clone(),
        },
        ExprKind::Str(s) => quote(s),
        ExprKind::Bool(b) => b.to_string(),
        ExprKind::Path(p) => p.to_text(),
        ExprKind::Call(c) => call(c),
        ExprKind::List(items) => format!("[{}]", items.iter().map(expr).collect::<Vec<_>>().join(", ")),
        ExprKind::Tuple(items) if items.len() == 1 => format!("({},)", expr(&items[0])),
        ExprKind::Tuple(items) => format!("({})", items.iter().map(expr).collect::<Vec<_>>().join(", ")),
        ExprKind::Paren(inner) => format!("({})", expr(inner)),
        ExprKind::Range(lo, hi) => format!("{} .. {}", expr(lo), expr(hi)),
        ExprKind::Unary(op, inner) => format!("{}{}", if *op == UnOp::Neg { "-" } else { "+" }, expr(inner)),
        ExprKind::Binary(op, lhs, rhs) => format!("{} {} {}", expr(lhs), op.symbol(), expr(rhs)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fmt(text: &str) -> String {
        format_source(text).expect("parses")
    }

    #[test]
    fn canonical_spacing_and_comments() {
        let text = "// head\npart  peg{\n  shape cylinder( radius:4mm,height : 20mm )   // body\n\n\n  frame top at(0,0,20 mm)\n}\n";
        let expected = "// head\npart peg {\n    shape cylinder(radius: 4 mm, height: 20 mm) // body\n\n    frame top at (0, 0, 20 mm)\n}\n";
        assert_eq!(fmt(text), expected);
        assert_eq!(fmt(expected), expected);
    }

    #[test]
    fn a_word_in_the_place_of_a_unit_is_kept_as_written() {
        // It is a unit `check` reports, not a syntax error, so the file formats.
        assert_eq!(fmt("const a = 90  dgr\nconst b = 5mmm\n"), "const a = 90 dgr\nconst b = 5 mmm\n");
    }

    #[test]
    fn one_line_blocks_stay_one_line() {
        let text = "part brick_1x1: brick(1, 1) { ldraw \"3005\" }\n";
        assert_eq!(fmt(text), text);
    }

    #[test]
    fn semicolons_become_lines_and_comments_before_closing_brace_stay() {
        let text = "plan { sequencer greedy; relax_steps\n  // later\n}\n";
        assert_eq!(fmt(text), "plan {\n    sequencer greedy\n    relax_steps\n    // later\n}\n");
    }

    #[test]
    fn single_item_imports_keep_their_form() {
        let text = "use std::robots::kr5_sixx as arm\nuse \"cell.asm\"::bench\nuse std::lego::{brick_2x4, plate_6x6}\n";
        assert_eq!(fmt(text), text);
    }

    #[test]
    fn a_trailing_comment_never_joins_another_comment() {
        // Two comments that end lines of one statement (or follow another comment after
        // a `;`) cannot both end its one formatted line: the second gets a line of its own.
        let text = "part a {\n    shape box(1 mm, // width\n        2 mm, 3 mm) // depth\n}\n";
        let expected = "part a {\n    shape box(1 mm, 2 mm, 3 mm) // width\n    // depth\n}\n";
        assert_eq!(fmt(text), expected);
        assert_eq!(fmt(expected), expected);
        let text = "// one\n;// two\npart a {}\n";
        let expected = "// one\n// two\npart a {}\n";
        assert_eq!(fmt(text), expected);
        assert_eq!(fmt(expected), expected);
    }

    #[test]
    fn strings_with_slashes_are_not_comments() {
        let text = "robot r {\n    urdf \"a//b.urdf\"\n}\n";
        assert_eq!(fmt(text), text);
    }
}
