//! pest pairs to the syntax tree, with recovery: after a syntax error the parser
//! resumes at the next top-level item, and within the item at the next statement of its
//! block, so one file reports many errors and keeps the statements that parse.

use pest::Parser;
use pest::error::{ErrorVariant, InputLocation};
use pest::iterators::{Pair, Pairs};
use pest::pratt_parser::{Assoc, Op, PrattParser};
use std::cell::RefCell;
use std::sync::LazyLock;

use super::ast::*;
use crate::diag::{Code, Diagnostic};
use crate::source::{FileId, Span};
use crate::units::Unit;

#[derive(pest_derive::Parser)]
#[grammar = "../grammar/asm.pest"]
struct AsmParser;

const ITEM_KEYWORDS: &[&str] = &["use", "const", "part", "tool", "grasp", "robot", "cell", "assembly", "plan"];

/// Parses one file. Always returns a module (possibly missing the items that had
/// errors) and the syntax errors found.
pub fn parse(file: FileId, text: &str) -> (Module, Vec<Diagnostic>) {
    // The parser and every later stage recurse over the tree; bounding its depth keeps
    // hostile input from exhausting the stack.
    if let Some(at) = nesting_too_deep(text) {
        let width = text[at..].chars().next().map_or(0, char::len_utf8);
        let error = Diagnostic::new(
            Code::Syntax,
            Span::new(file, at, at + width),
            format!("brackets nested more than {MAX_NESTING} deep"),
        )
        .label("too deep")
        .help("split the expression, or name parts of it with `const`");
        return (Module { file, items: Vec::new(), unparsed_names: Vec::new() }, vec![error]);
    }
    match AsmParser::parse(Rule::file, text) {
        Ok(pairs) => {
            let mut items = Vec::new();
            let lower = Lower { file, base: 0, errors: RefCell::new(Vec::new()) };
            for pair in pairs {
                lower.file_items(pair, &mut items);
            }
            (Module { file, items, unparsed_names: Vec::new() }, lower.errors.into_inner())
        }
        Err(first_error) => recover(file, text, first_error),
    }
}

const MAX_NESTING: usize = 64;
/// Operands (and prefix signs) in one arithmetic expression.
const MAX_OPERANDS: usize = 64;

/// The offset of the first bracket nested deeper than [`MAX_NESTING`].
fn nesting_too_deep(text: &str) -> Option<usize> {
    let mut depth = 0usize;
    for (i, c) in brackets(text) {
        if matches!(c, '{' | '(' | '[') {
            depth += 1;
            if depth > MAX_NESTING {
                return Some(i);
            }
        } else {
            depth = depth.saturating_sub(1);
        }
    }
    None
}

/// What a character outside comments is to the structure of the text.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
enum Lexeme {
    Open(char),
    Close(char),
    Newline,
    Semicolon,
    Comma,
    /// Any other character of code, strings included (their brackets are text).
    Code,
}

/// The characters of `text` that are not whitespace or comments, with their offsets and
/// what each is: the one lexical scan that recovery, limits and messages share.
fn lexemes(text: &str) -> impl Iterator<Item = (usize, Lexeme)> + '_ {
    let mut chars = text.char_indices().peekable();
    let mut in_string = false;
    let mut in_comment = false;
    let mut escaped = false;
    std::iter::from_fn(move || {
        loop {
            let (i, c) = chars.next()?;
            if c == '\n' {
                // Neither a string nor a comment goes on past the end of its line.
                in_string = false;
                in_comment = false;
                escaped = false;
                return Some((i, Lexeme::Newline));
            }
            if in_comment {
                continue;
            }
            if in_string {
                match c {
                    '\\' if !escaped => escaped = true,
                    '"' if !escaped => in_string = false,
                    _ => escaped = false,
                }
                return Some((i, Lexeme::Code));
            }
            let lexeme = match c {
                '"' => {
                    in_string = true;
                    Lexeme::Code
                }
                '/' if chars.peek().is_some_and(|&(_, next)| next == '/') => {
                    in_comment = true;
                    continue;
                }
                '{' | '(' | '[' => Lexeme::Open(c),
                '}' | ')' | ']' => Lexeme::Close(c),
                ';' => Lexeme::Semicolon,
                ',' => Lexeme::Comma,
                ' ' | '\t' | '\r' | '\u{feff}' => continue,
                _ => Lexeme::Code,
            };
            return Some((i, lexeme));
        }
    })
}

/// The brackets of `text` with their offsets, skipping strings and `//` comments.
fn brackets(text: &str) -> impl Iterator<Item = (usize, char)> + '_ {
    lexemes(text).filter_map(|(i, lexeme)| match lexeme {
        Lexeme::Open(c) | Lexeme::Close(c) => Some((i, c)),
        _ => None,
    })
}

/// Splits the text at the starts of top-level items and parses each chunk alone; a chunk
/// with an error is salvaged statement by statement.
fn recover(file: FileId, text: &str, first_error: pest::error::Error<Rule>) -> (Module, Vec<Diagnostic>) {
    let mut items = Vec::new();
    let mut errors = Vec::new();
    let mut unparsed_names = Vec::new();
    let starts = item_starts(text);
    for (i, &start) in starts.iter().enumerate() {
        let end = starts.get(i + 1).copied().unwrap_or(text.len());
        let chunk = &text[start..end];
        match AsmParser::parse(Rule::file, chunk) {
            Ok(pairs) => {
                let lower = Lower { file, base: start, errors: RefCell::new(Vec::new()) };
                for pair in pairs {
                    lower.file_items(pair, &mut items);
                }
                errors.extend(lower.errors.into_inner());
            }
            Err(error) => {
                let at = start + error_offset(&error);
                let whole = syntax_diagnostic(file, chunk, start, &error);
                let mut salvage =
                    Salvage { file, text, first: Some((at, whole)), errors: Vec::new(), words: Vec::new() };
                match salvage.item(start, end) {
                    Some(decl) => items.push(Item::Decl(decl)),
                    None => unparsed_names.extend(declared_name(file, chunk, start)),
                }
                errors.extend(salvage.errors);
            }
        }
    }
    if errors.is_empty() {
        // Splitting changed the meaning of the text; the whole-file error is the truth.
        errors.push(syntax_diagnostic(file, text, 0, &first_error));
        items.clear();
    }
    (Module { file, items, unparsed_names }, errors)
}

fn error_offset(error: &pest::error::Error<Rule>) -> usize {
    match error.location {
        InputLocation::Pos(p) => p,
        InputLocation::Span((s, _)) => s,
    }
}

/// Reads an item with a syntax error again piece by piece: its header, then each
/// statement of its block, and of the blocks of those, on its own. Each statement with
/// an error is reported; the others make a declaration marked incomplete. Only an item
/// whose brackets all match is split, so a missing bracket is still one error.
struct Salvage<'t> {
    file: FileId,
    text: &'t str,
    /// The error the parse of the whole item found, at its offset: it had the context of
    /// the item, so it is reported in place of the error of the piece that holds it.
    first: Option<(usize, Diagnostic)>,
    errors: Vec<Diagnostic>,
    /// The words of the statements left out.
    words: Vec<String>,
}

impl Salvage<'_> {
    /// The declaration of the item `start..end`, if its header parses; its errors are in
    /// `self.errors` in any case.
    fn item(&mut self, start: usize, end: usize) -> Option<Decl> {
        let chunk = &self.text[start..end];
        let declares = DeclKind::from_keyword(&first_word(chunk)).is_some();
        let Some((open, close)) = block_of(chunk).filter(|_| declares) else {
            self.errors.extend(self.first.take().map(|(_, d)| d));
            return None;
        };
        let (open, close) = (start + open, start + close);
        let head = match AsmParser::parse(Rule::decl_head, &self.text[start..open]) {
            Ok(mut pairs) => Some(pairs.next().expect("grammar: decl_head")),
            Err(error) => {
                self.piece_error(start, open, error);
                None
            }
        };
        let stmts = self.block(open, close);
        if self.errors.is_empty() {
            // Each piece parses alone, but not all together: the item's own error says
            // why, and the item is not read.
            self.errors.extend(self.first.take().map(|(_, whole)| whole));
            return None;
        }
        // pest places an error where a rule last failed, which can be a statement before
        // the one a piece's own parse shows is wrong: then that error is not the truth.
        self.first = None;
        let head = head?;
        let lower = Lower { file: self.file, base: start, errors: RefCell::new(Vec::new()) };
        let body = Block { stmts, span: Span::new(self.file, open, close + 1) };
        let mut decl = lower.decl_parts(head.into_inner(), Some(body));
        decl.span = decl.kind_span.to(Span::new(self.file, close, close + 1));
        decl.incomplete = Some(Incomplete { words: std::mem::take(&mut self.words) });
        self.errors.extend(lower.errors.into_inner());
        Some(decl)
    }

    /// The statements of the block whose braces are at `open` and `close` that parse.
    fn block(&mut self, open: usize, close: usize) -> Vec<Stmt> {
        let inside = open + 1;
        statements(&self.text[inside..close])
            .into_iter()
            .filter_map(|(start, end)| self.statement(inside + start, inside + end))
            .collect()
    }

    fn statement(&mut self, start: usize, end: usize) -> Option<Stmt> {
        let piece = &self.text[start..end];
        let error = match AsmParser::parse(Rule::stmt_alone, piece) {
            Ok(mut pairs) => {
                let stmt = pairs.next().and_then(|p| p.into_inner().next()).expect("grammar: stmt_alone");
                let lower = Lower { file: self.file, base: start, errors: RefCell::new(Vec::new()) };
                let stmt = lower.stmt(stmt);
                self.errors.extend(lower.errors.into_inner());
                return Some(stmt);
            }
            Err(error) => error,
        };
        // A statement with a block of its own (`step "base" { ... }`): its head, then
        // each statement of the block.
        let Some((open, close)) = block_of(piece) else {
            self.piece_error(start, end, error);
            return None;
        };
        let (open, close) = (start + open, start + close);
        match AsmParser::parse(Rule::prop_head, &self.text[start..open]) {
            Ok(mut pairs) => {
                let head = pairs.next().expect("grammar: prop_head");
                let stmts = self.block(open, close);
                let lower = Lower { file: self.file, base: start, errors: RefCell::new(Vec::new()) };
                let block = Block { stmts, span: Span::new(self.file, open, close + 1) };
                let stmt = lower.prop(head.into_inner(), Some(block), Span::new(self.file, start, close + 1));
                self.errors.extend(lower.errors.into_inner());
                Some(stmt)
            }
            Err(head_error) => {
                // The statement's own error is the better one where it is in the head:
                // the head alone ends where the statement goes on.
                let error = if start + error_offset(&error) < open { error } else { head_error };
                self.piece_error(start, open, error);
                self.block(open, close);
                None
            }
        }
    }

    /// Reports the error of the piece `start..end`, and keeps its words.
    fn piece_error(&mut self, start: usize, end: usize, error: pest::error::Error<Rule>) {
        let diagnostic = match self.first.take_if(|(at, _)| (start..=end).contains(at)) {
            Some((_, whole)) => whole,
            None => syntax_diagnostic(self.file, &self.text[start..], start, &at_end_of_statement(error)),
        };
        self.errors.push(diagnostic);
        self.words.extend(words(&self.text[start..end]));
    }
}

/// A piece was parsed alone, so the end of its text is where the statement ends, not the
/// end of the file: what the piece expected there is said without it.
fn at_end_of_statement(mut error: pest::error::Error<Rule>) -> pest::error::Error<Rule> {
    if let ErrorVariant::ParsingError { positives, .. } = &mut error.variant
        && positives.contains(&Rule::EOI)
    {
        positives.retain(|r| *r != Rule::EOI);
        if positives.is_empty() {
            error.variant = ErrorVariant::CustomError { message: "the end of the statement".to_string() };
        }
    }
    error
}

/// The block of a one-line head: the offsets of its `{` and of the matching `}`, where
/// every bracket up to there matches and only line ends follow. `None` for text of
/// another shape.
fn block_of(text: &str) -> Option<(usize, usize)> {
    let mut lexemes = lexemes(text);
    let mut open = Vec::new();
    let mut started = false;
    let brace = loop {
        let (i, lexeme) = lexemes.next()?;
        match lexeme {
            Lexeme::Newline | Lexeme::Semicolon if !started => {}
            Lexeme::Newline if !open.is_empty() => {}
            Lexeme::Newline | Lexeme::Semicolon => return None,
            Lexeme::Open('{') if open.is_empty() => break i,
            Lexeme::Open(c) => {
                started = true;
                open.push(c);
            }
            Lexeme::Close(c) => {
                if open.pop().map(closing) != Some(c) {
                    return None;
                }
            }
            Lexeme::Comma | Lexeme::Code => started = true,
        }
    };
    let mut open = vec!['{'];
    let close = loop {
        let (i, lexeme) = lexemes.next()?;
        match lexeme {
            Lexeme::Open(c) => open.push(c),
            Lexeme::Close(c) => {
                if open.pop().map(closing) != Some(c) {
                    return None;
                }
                if open.is_empty() {
                    break i;
                }
            }
            _ => {}
        }
    };
    lexemes.all(|(_, l)| matches!(l, Lexeme::Newline | Lexeme::Semicolon)).then_some((brace, close))
}

/// Where the statements of a block's inside (whose brackets match) are: each from its
/// first character to the line end or `;` outside brackets that ends it. A line that
/// ends in `,` goes on, as a list of values does.
fn statements(inside: &str) -> Vec<(usize, usize)> {
    let mut pieces = Vec::new();
    let mut depth = 0usize;
    let mut start = None;
    let mut after_comma = false;
    for (i, lexeme) in lexemes(inside) {
        let ends_statement = match lexeme {
            Lexeme::Newline => depth == 0 && !after_comma,
            Lexeme::Semicolon => depth == 0,
            _ => false,
        };
        match lexeme {
            Lexeme::Open(_) => depth += 1,
            Lexeme::Close(_) => depth = depth.saturating_sub(1),
            _ => {}
        }
        if ends_statement {
            pieces.extend(start.take().map(|s| (s, i)));
        } else if lexeme != Lexeme::Newline {
            start.get_or_insert(i);
        }
        if lexeme != Lexeme::Newline {
            after_comma = lexeme == Lexeme::Comma && depth == 0;
        }
    }
    pieces.extend(start.map(|s| (s, inside.len())));
    pieces
}

/// The words of `text` outside comments (and inside strings, which may hold a name too).
fn words(text: &str) -> Vec<String> {
    let mut words = Vec::new();
    let mut word = String::new();
    let mut in_string = false;
    let mut chars = text.chars().peekable();
    while let Some(c) = chars.next() {
        if c.is_ascii_alphanumeric() || c == '_' {
            word.push(c);
            continue;
        }
        if !word.is_empty() && !word.starts_with(|c: char| c.is_ascii_digit()) {
            words.push(std::mem::take(&mut word));
        }
        word.clear();
        match c {
            '"' => in_string = !in_string,
            '\\' if in_string => {
                chars.next();
            }
            '\n' => in_string = false,
            '/' if !in_string && chars.peek() == Some(&'/') => while chars.next_if(|&c| c != '\n').is_some() {},
            _ => {}
        }
    }
    if !word.is_empty() && !word.starts_with(|c: char| c.is_ascii_digit()) {
        words.push(word);
    }
    words
}

/// The word a chunk starts with, after blank lines and comments.
fn first_word(chunk: &str) -> String {
    let code = chunk.lines().map(str::trim_start).find(|l| !l.is_empty() && !l.starts_with("//")).unwrap_or("");
    code.chars().take_while(|c| c.is_ascii_alphanumeric() || *c == '_').collect()
}

/// The name a chunk that failed to parse declares: `part NAME ...`, `const NAME = ...`.
fn declared_name(file: FileId, chunk: &str, base: usize) -> Option<Ident> {
    let trimmed = chunk.trim_start();
    let offset = chunk.len() - trimmed.len();
    let keyword: String = trimmed.chars().take_while(|c| c.is_ascii_alphanumeric() || *c == '_').collect();
    if keyword == "use" || !ITEM_KEYWORDS.contains(&keyword.as_str()) {
        return None;
    }
    let rest = &trimmed[keyword.len()..];
    let name_start = offset + keyword.len() + (rest.len() - rest.trim_start().len());
    let name: String = chunk[name_start..].chars().take_while(|c| c.is_ascii_alphanumeric() || *c == '_').collect();
    if name.is_empty() || name.starts_with(|c: char| c.is_ascii_digit()) {
        return None;
    }
    let span = Span::new(file, base + name_start, base + name_start + name.len());
    Some(Ident { name, span })
}

/// Byte offsets where a top-level item may start: lines that begin in column 0 with an
/// item keyword, outside braces (or, where a brace was left open, opening a new block).
fn item_starts(text: &str) -> Vec<usize> {
    let mut starts = vec![0];
    let mut depth: i32 = 0;
    let mut offset = 0;
    for line in text.split_inclusive('\n') {
        let word: String = line.chars().take_while(|c| c.is_ascii_alphanumeric() || *c == '_').collect();
        if offset > 0 && ITEM_KEYWORDS.contains(&word.as_str()) {
            let code = line.split("//").next().unwrap_or("").trim_end();
            if depth <= 0 || code.ends_with('{') {
                starts.push(offset);
                depth = 0;
            }
        }
        depth += brace_delta(line);
        offset += line.len();
    }
    starts
}

fn brace_delta(line: &str) -> i32 {
    brackets(line)
        .map(|(_, c)| match c {
            '{' => 1,
            '}' => -1,
            _ => 0,
        })
        .sum()
}

fn syntax_diagnostic(file: FileId, chunk: &str, base: usize, error: &pest::error::Error<Rule>) -> Diagnostic {
    let (start, end) = match error.location {
        InputLocation::Pos(p) => (p, p),
        InputLocation::Span((s, e)) => (s, e),
    };
    let open = open_brackets(&chunk[..start]);
    let rest_is_blank = chunk[start..].lines().all(|l| {
        let code = l.split("//").next().unwrap_or("");
        code.trim().is_empty()
    });
    if rest_is_blank && let Some((bracket, at)) = never_closed(&chunk[..start]) {
        let close = closing(bracket);
        return Diagnostic::new(
            Code::Syntax,
            Span::new(file, base + at, base + at + 1),
            format!("`{bracket}` is never closed"),
        )
        .label(format!("this `{bracket}` has no matching `{close}`"))
        .help(format!("add the `{close}` that ends it"));
    }
    let found = describe_found(chunk, start);
    let token_end = if end > start { end } else { start + found_len(chunk, start) };
    let mut expected = match &error.variant {
        ErrorVariant::ParsingError { positives, .. } => describe_expected(positives),
        ErrorVariant::CustomError { message } => message.clone(),
    };
    // pest lists rules, not literal tokens: inside brackets the likely fix is a comma or
    // the closing bracket.
    if let Some(&(bracket, _)) = open.last()
        && bracket != '{'
        && expected.contains("an operator")
    {
        if let ErrorVariant::ParsingError { positives, .. } = &error.variant {
            // The comma that ends a one-element tuple is said first already.
            let others: Vec<Rule> = positives.iter().copied().filter(|r| *r != Rule::tuple_comma).collect();
            expected = describe_expected(&others);
        }
        expected = format!("`,` or `{}` (or {expected})", closing(bracket));
    }
    let span = Span::new(file, base + start, base + token_end);
    Diagnostic::new(Code::Syntax, span, format!("expected {expected}, found {found}"))
        .label(format!("expected {expected}"))
        .help(syntax_help(chunk, start))
}

fn closing(bracket: char) -> char {
    match bracket {
        '(' => ')',
        '[' => ']',
        _ => '}',
    }
}

/// The brackets left open at the end of `text`, with their offsets.
fn open_brackets(text: &str) -> Vec<(char, usize)> {
    let mut stack = Vec::new();
    for (i, c) in brackets(text) {
        if matches!(c, '{' | '(' | '[') {
            stack.push((c, i));
        } else {
            stack.pop();
        }
    }
    stack
}

/// The bracket of `text` that is never closed. A `}` that begins its line indented as the
/// line of an outer `{` is, and less than the brackets opened since, is taken to close
/// that `{`: the one it skips is what lacks its end (a step's `}`, not the assembly's).
fn never_closed(text: &str) -> Option<(char, usize)> {
    let line_start = |at: usize| text[..at].rfind('\n').map_or(0, |i| i + 1);
    let indent = |at: usize| text[line_start(at)..].chars().take_while(|c| matches!(c, ' ' | '\t')).count();
    let mut stack: Vec<(char, usize, usize)> = Vec::new();
    let mut skipped = None;
    for (i, c) in brackets(text) {
        if matches!(c, '{' | '(' | '[') {
            stack.push((c, i, indent(i)));
            continue;
        }
        if c == '}' && skipped.is_none() && text[line_start(i)..i].trim().is_empty() {
            let depth = indent(i);
            if let Some(outer) = stack.iter().rposition(|&(b, _, d)| b == '{' && d == depth)
                && outer + 1 < stack.len()
                && stack[outer + 1..].iter().all(|&(_, _, d)| d > depth)
            {
                skipped = stack.last().map(|&(b, at, _)| (b, at));
                stack.truncate(outer + 1);
            }
        }
        stack.pop();
    }
    skipped.or(stack.last().map(|&(b, at, _)| (b, at)))
}

fn syntax_help(chunk: &str, at: usize) -> String {
    let rest = &chunk[at..];
    if rest.starts_with('(') && chunk[..at].ends_with(' ') {
        return "a call has no space before `(`: write `name(...)`".to_string();
    }
    "statements end at the end of a line (or `;`); see docs/language.md for the grammar".to_string()
}

fn found_len(chunk: &str, at: usize) -> usize {
    let rest = &chunk[at..];
    let word = rest.chars().take_while(|c| c.is_alphanumeric() || *c == '_').map(char::len_utf8).sum::<usize>();
    if word > 0 { word } else { rest.chars().next().map_or(0, char::len_utf8) }
}

fn describe_found(chunk: &str, at: usize) -> String {
    let len = found_len(chunk, at);
    match &chunk[at..at + len] {
        "" => "end of file".to_string(),
        "\n" => "end of line".to_string(),
        token if token.chars().count() > MAX_QUOTED => {
            let head: String = token.chars().take(MAX_QUOTED).collect();
            format!("`{head}…` ({} characters)", token.chars().count())
        }
        token if token.chars().any(char::is_control) => format!("`{}`", token.escape_debug()),
        token => format!("`{token}`"),
    }
}

/// The most characters of a token a message quotes.
const MAX_QUOTED: usize = 40;

fn describe_expected(rules: &[Rule]) -> String {
    let mut names: Vec<&str> = rules.iter().map(|r| rule_name(*r)).collect();
    names.sort_unstable();
    names.dedup();
    match names.len() {
        0 => "something else".to_string(),
        1 => names[0].to_string(),
        n => format!("{} or {}", names[..n - 1].join(", "), names[n - 1]),
    }
}

fn rule_name(rule: Rule) -> &'static str {
    match rule {
        Rule::EOI => "end of file",
        Rule::file | Rule::item => "an item (`part`, `tool`, `assembly`, `use`, ...)",
        Rule::use_item | Rule::kw_use => "`use`",
        Rule::module => "a module path or file name",
        Rule::ldraw_module | Rule::kw_ldraw => "`ldraw \"file\"`",
        Rule::use_list => "`::{...}`",
        Rule::use_glob => "`::*`",
        Rule::use_one => "`::name`",
        Rule::use_alias | Rule::kw_as => "`as`",
        Rule::const_item | Rule::kw_const => "`const`",
        Rule::decl | Rule::decl_kw | Rule::decl_head => "a declaration",
        Rule::params => "parameters",
        Rule::param => "a parameter",
        Rule::base => "`:` and a kind",
        Rule::in_clause | Rule::kw_in => "`in`",
        Rule::block => "`{`",
        Rule::stmt
        | Rule::prop
        | Rule::instance
        | Rule::call_stmt
        | Rule::before
        | Rule::stmt_alone
        | Rule::prop_head => "a statement",
        Rule::values => "a value",
        Rule::pose => "a pose",
        Rule::at | Rule::kw_at => "`at`",
        Rule::level | Rule::kw_level => "`level`",
        Rule::rot | Rule::kw_rot => "`rot`",
        Rule::kw_before => "`before`",
        Rule::expr | Rule::range_hi | Rule::arith | Rule::primary | Rule::prefix => "an expression",
        Rule::infix | Rule::add | Rule::sub | Rule::mul | Rule::div => "an operator",
        Rule::neg | Rule::pos => "a sign",
        Rule::quantity | Rule::number => "a number",
        Rule::unit | Rule::unknown_unit | Rule::unit_follows => "a unit",
        Rule::string | Rule::string_inner => "a string",
        Rule::boolean => "`true` or `false`",
        Rule::list => "a list `[...]`",
        Rule::parens => "`(`",
        Rule::tuple_comma => "`,`",
        Rule::call => "a call",
        Rule::args => "arguments `(...)`",
        Rule::arg => "an argument",
        Rule::path_expr | Rule::path => "a name",
        Rule::ident => "a name",
        Rule::ident_char => "a letter or digit",
        Rule::reserved => "a keyword",
        Rule::WHITESPACE | Rule::COMMENT | Rule::nl | Rule::sep => "whitespace",
    }
}

static PRATT: LazyLock<PrattParser<Rule>> = LazyLock::new(|| {
    PrattParser::new()
        .op(Op::infix(Rule::add, Assoc::Left) | Op::infix(Rule::sub, Assoc::Left))
        .op(Op::infix(Rule::mul, Assoc::Left) | Op::infix(Rule::div, Assoc::Left))
        .op(Op::prefix(Rule::neg) | Op::prefix(Rule::pos))
});

/// Lowers pest pairs of one chunk; `base` is the chunk's offset in the file.
struct Lower {
    file: FileId,
    base: usize,
    /// Limits exceeded while lowering (the grammar cannot express them).
    errors: RefCell<Vec<Diagnostic>>,
}

impl Lower {
    fn span(&self, pair: &Pair<Rule>) -> Span {
        let s = pair.as_span();
        Span::new(self.file, self.base + s.start(), self.base + s.end())
    }

    fn file_items(&self, pair: Pair<Rule>, items: &mut Vec<Item>) {
        for inner in pair.into_inner() {
            match inner.as_rule() {
                Rule::use_item => items.push(Item::Use(self.use_item(inner))),
                Rule::const_item => items.push(Item::Const(self.const_item(inner))),
                Rule::decl => items.push(Item::Decl(self.decl(inner))),
                Rule::EOI => {}
                other => unreachable!("file contains {other:?}"),
            }
        }
    }

    fn ident(&self, pair: Pair<Rule>) -> Ident {
        Ident { name: pair.as_str().to_string(), span: self.span(&pair) }
    }

    fn path(&self, pair: Pair<Rule>) -> Path {
        let span = self.span(&pair);
        let segments = pair.into_inner().map(|p| self.ident(p)).collect();
        Path { segments, span }
    }

    fn string_value(&self, pair: Pair<Rule>) -> String {
        let inner = pair.into_inner().next().map(|p| p.as_str()).unwrap_or("");
        let mut out = String::with_capacity(inner.len());
        let mut chars = inner.chars();
        while let Some(c) = chars.next() {
            if c == '\\' {
                match chars.next() {
                    Some('n') => out.push('\n'),
                    Some('t') => out.push('\t'),
                    Some(other) => out.push(other),
                    None => {}
                }
            } else {
                out.push(c);
            }
        }
        out
    }

    fn use_item(&self, pair: Pair<Rule>) -> Use {
        let span = self.span(&pair);
        let mut inner = pair.into_inner();
        let _kw = inner.next();
        let module_pair = inner.next().expect("grammar: use has a module");
        let ldraw = module_pair.as_rule() == Rule::ldraw_module;
        let target =
            module_pair.into_inner().find(|p| p.as_rule() != Rule::kw_ldraw).expect("grammar: module has content");
        let module = match target.as_rule() {
            Rule::string => ModuleRef::File { span: self.span(&target), path: self.string_value(target) },
            Rule::path => ModuleRef::Std(self.path(target)),
            other => unreachable!("module is {other:?}"),
        };
        let tail = match inner.next() {
            None => UseTail::Module,
            Some(t) => match t.as_rule() {
                Rule::use_list => UseTail::List(t.into_inner().map(|p| self.ident(p)).collect()),
                Rule::use_glob => UseTail::Glob(self.span(&t)),
                Rule::use_one => {
                    let mut parts = t.into_inner();
                    let item = self.ident(parts.next().expect("grammar: use_one item"));
                    let alias = parts
                        .next()
                        .and_then(|a| a.into_inner().find(|p| p.as_rule() == Rule::ident))
                        .map(|a| self.ident(a));
                    UseTail::Single { item, alias }
                }
                Rule::use_alias => {
                    let alias = t.into_inner().find(|p| p.as_rule() == Rule::ident).expect("grammar: alias");
                    UseTail::Alias(self.ident(alias))
                }
                other => unreachable!("use tail is {other:?}"),
            },
        };
        // A name after a space, `use std::robots ::kr5_sixx`, continues the path: the same
        // as `use std::robots::kr5_sixx`, which is what the formatter writes.
        let (module, tail) = match (module, tail) {
            (ModuleRef::Std(mut path), UseTail::Single { item, alias }) => {
                path.span = path.span.to(item.span);
                path.segments.push(item);
                (ModuleRef::Std(path), alias.map_or(UseTail::Module, UseTail::Alias))
            }
            other => other,
        };
        // `use std::robots::kr5_sixx [as arm]` names one item of a module.
        let (module, tail) = match (module, tail) {
            (ModuleRef::Std(mut path), tail @ (UseTail::Module | UseTail::Alias(_)))
                if path.segments.len() == 3 && path.segments[0].name == "std" =>
            {
                let item = path.segments.pop().expect("three segments");
                path.span = path.segments[0].span.to(path.segments[1].span);
                let alias = if let UseTail::Alias(a) = tail { Some(a) } else { None };
                (ModuleRef::Std(path), UseTail::Single { item, alias })
            }
            other => other,
        };
        Use { module, ldraw, tail, span }
    }

    fn const_item(&self, pair: Pair<Rule>) -> Const {
        let span = self.span(&pair);
        let mut inner = pair.into_inner().filter(|p| p.as_rule() != Rule::kw_const);
        let name = self.ident(inner.next().expect("grammar: const name"));
        let value = self.expr(inner.next().expect("grammar: const value"));
        Const { name, value, span }
    }

    fn decl(&self, pair: Pair<Rule>) -> Decl {
        let span = self.span(&pair);
        let mut decl = self.decl_parts(pair.into_inner(), None);
        decl.span = span;
        decl
    }

    /// A declaration from the pairs of its header (and block), or of a `decl_head` and
    /// the block salvaged for it; its span is the keyword's until the caller sets it.
    fn decl_parts(&self, parts: Pairs<Rule>, body: Option<Block>) -> Decl {
        let mut decl = Decl {
            kind: DeclKind::Part,
            kind_span: Span::new(self.file, self.base, self.base),
            name: None,
            params: None,
            base: None,
            placement: None,
            body,
            incomplete: None,
            span: Span::new(self.file, self.base, self.base),
        };
        for inner in parts {
            match inner.as_rule() {
                Rule::decl_kw => {
                    decl.kind = DeclKind::from_keyword(inner.as_str()).expect("grammar: decl keyword");
                    decl.kind_span = self.span(&inner);
                }
                Rule::ident => decl.name = Some(self.ident(inner)),
                Rule::params => decl.params = Some(inner.into_inner().map(|p| self.param(p)).collect()),
                Rule::base => {
                    let span = self.span(&inner);
                    let mut parts = inner.into_inner();
                    let path = self.path(parts.next().expect("grammar: base path"));
                    let args = parts.next().map(|a| self.args(a));
                    decl.base = Some(Base { path, args, span });
                }
                Rule::in_clause => {
                    let span = self.span(&inner);
                    let mut cell = None;
                    let mut pose = Pose::default();
                    for part in inner.into_inner() {
                        match part.as_rule() {
                            Rule::kw_in => {}
                            Rule::path => cell = Some(self.path(part)),
                            Rule::pose => pose = self.pose(part),
                            other => unreachable!("in clause has {other:?}"),
                        }
                    }
                    decl.placement = Some(InClause { cell: cell.expect("grammar: in clause cell"), pose, span });
                }
                Rule::block => decl.body = Some(self.block(inner)),
                Rule::EOI => {}
                other => unreachable!("decl has {other:?}"),
            }
        }
        decl.span = decl.kind_span;
        decl
    }

    fn param(&self, pair: Pair<Rule>) -> Param {
        let span = self.span(&pair);
        let mut inner = pair.into_inner();
        let name = self.ident(inner.next().expect("grammar: param name"));
        let ty = self.ident(inner.next().expect("grammar: param type"));
        let default = inner.next().map(|e| self.expr(e));
        Param { name, ty, default, span }
    }

    fn block(&self, pair: Pair<Rule>) -> Block {
        let span = self.span(&pair);
        let stmts = pair.into_inner().map(|p| self.stmt(p)).collect();
        Block { stmts, span }
    }

    fn stmt(&self, pair: Pair<Rule>) -> Stmt {
        let span = self.span(&pair);
        match pair.as_rule() {
            Rule::before => {
                let mut idents = pair.into_inner().filter(|p| p.as_rule() == Rule::ident);
                let first = self.ident(idents.next().expect("grammar: before lhs"));
                let then = self.ident(idents.next().expect("grammar: before rhs"));
                Stmt::Before { first, then, span }
            }
            Rule::instance => {
                let mut inner = pair.into_inner();
                let name = self.ident(inner.next().expect("grammar: instance name"));
                let ty = self.path(inner.next().expect("grammar: instance type"));
                let mut args = None;
                let mut pose = Pose::default();
                for rest in inner {
                    match rest.as_rule() {
                        Rule::args => args = Some(self.args(rest)),
                        Rule::pose => pose = self.pose(rest),
                        other => unreachable!("instance has {other:?}"),
                    }
                }
                Stmt::Instance { name, ty, args, pose, span }
            }
            Rule::call_stmt => {
                let mut inner = pair.into_inner();
                let call = self.call(inner.next().expect("grammar: call"));
                let pose = inner.next().map(|p| self.pose(p)).unwrap_or_default();
                Stmt::Call { call, pose, span }
            }
            Rule::prop => self.prop(pair.into_inner(), None, span),
            other => unreachable!("statement is {other:?}"),
        }
    }

    /// A property from its pairs (with its block), or from a `prop_head` and the block
    /// salvaged for it.
    fn prop(&self, mut parts: Pairs<Rule>, mut block: Option<Block>, span: Span) -> Stmt {
        let key = self.ident(parts.next().expect("grammar: prop key"));
        let mut values = Vec::new();
        let mut pose = Pose::default();
        for rest in parts {
            match rest.as_rule() {
                Rule::values => values = rest.into_inner().map(|e| self.expr(e)).collect(),
                Rule::pose => pose = self.pose(rest),
                Rule::block => block = Some(self.block(rest)),
                Rule::EOI => {}
                other => unreachable!("prop has {other:?}"),
            }
        }
        Stmt::Prop { key, values, pose, block, span }
    }

    fn pose(&self, pair: Pair<Rule>) -> Pose {
        let clauses = pair
            .into_inner()
            .map(|clause| {
                let span = self.span(&clause);
                let kind = match clause.as_rule() {
                    Rule::at => PoseClauseKind::At,
                    Rule::level => PoseClauseKind::Level,
                    Rule::rot => PoseClauseKind::Rot,
                    other => unreachable!("pose clause is {other:?}"),
                };
                let value = clause.into_inner().find(|p| p.as_rule() == Rule::expr).expect("grammar: clause value");
                PoseClause { kind, value: self.expr(value), span }
            })
            .collect();
        Pose { clauses }
    }

    fn args(&self, pair: Pair<Rule>) -> Vec<Arg> {
        pair.into_inner()
            .map(|arg| {
                let span = self.span(&arg);
                let mut name = None;
                let mut value = None;
                for part in arg.into_inner() {
                    match part.as_rule() {
                        Rule::ident => name = Some(self.ident(part)),
                        Rule::expr => value = Some(self.expr(part)),
                        other => unreachable!("arg has {other:?}"),
                    }
                }
                Arg { name, value: value.expect("grammar: arg value"), span }
            })
            .collect()
    }

    fn call(&self, pair: Pair<Rule>) -> Call {
        let span = self.span(&pair);
        let mut inner = pair.into_inner();
        let callee = self.path(inner.next().expect("grammar: callee"));
        let args = self.args(inner.next().expect("grammar: call args"));
        Call { callee, args, span }
    }

    fn expr(&self, pair: Pair<Rule>) -> Expr {
        match pair.as_rule() {
            Rule::expr => {
                let span = self.span(&pair);
                let mut items: Vec<Pair<Rule>> = pair.into_inner().collect();
                let hi = match items.last() {
                    Some(last) if last.as_rule() == Rule::range_hi => items.pop(),
                    _ => None,
                };
                let lo = self.arith(items);
                match hi {
                    None => lo,
                    Some(hi) => {
                        let hi = self.arith(hi.into_inner().collect());
                        Expr { kind: ExprKind::Range(Box::new(lo), Box::new(hi)), span }
                    }
                }
            }
            other => self.primary(pair, other),
        }
    }

    /// Operators and operands in source order; a lone operand needs no precedence parsing.
    fn arith(&self, mut items: Vec<Pair<Rule>>) -> Expr {
        if items.len() > 2 * MAX_OPERANDS {
            let span = self.span(&items[0]).to(self.span(&items[items.len() - 1]));
            self.errors.borrow_mut().push(
                Diagnostic::new(Code::Syntax, span, format!("this expression has more than {MAX_OPERANDS} operands"))
                    .label("too long")
                    .help("split it into constants with `const`"),
            );
            return Expr { kind: ExprKind::Number { value: 0.0, text: "0".to_string(), unit: None }, span };
        }
        if items.len() == 1 {
            let only = items.pop().expect("one item");
            let rule = only.as_rule();
            return self.primary(only, rule);
        }
        PRATT
            .map_primary(|p| self.primary(p.clone(), p.as_rule()))
            .map_prefix(|op, rhs| {
                let span = self.span(&op).to(rhs.span);
                let op = if op.as_rule() == Rule::neg { UnOp::Neg } else { UnOp::Pos };
                Expr { kind: ExprKind::Unary(op, Box::new(rhs)), span }
            })
            .map_infix(|lhs, op, rhs| {
                let span = lhs.span.to(rhs.span);
                let op = match op.as_rule() {
                    Rule::add => BinOp::Add,
                    Rule::sub => BinOp::Sub,
                    Rule::mul => BinOp::Mul,
                    Rule::div => BinOp::Div,
                    other => unreachable!("infix is {other:?}"),
                };
                Expr { kind: ExprKind::Binary(op, Box::new(lhs), Box::new(rhs)), span }
            })
            .parse(items.into_iter())
    }

    fn primary(&self, pair: Pair<Rule>, rule: Rule) -> Expr {
        let span = self.span(&pair);
        let kind = match rule {
            Rule::quantity => {
                let whole = pair.as_str();
                let start = pair.as_span().start();
                let unit = pair.into_inner().next();
                let number_end = unit.as_ref().map_or(whole.len(), |u| u.as_span().start() - start);
                let text = whole[..number_end].trim_end().to_string();
                let value = if text.contains('_') { text.replace('_', "").parse() } else { text.parse() };
                let unit = unit.map(|u| {
                    let unit = match Unit::from_symbol(u.as_str()) {
                        Some(unit) => UnitName::Known(unit),
                        None => UnitName::Unknown(u.as_str().to_string()),
                    };
                    (unit, self.span(&u))
                });
                ExprKind::Number { value: value.unwrap_or(f64::NAN), text, unit }
            }
            Rule::string => ExprKind::Str(self.string_value(pair)),
            Rule::boolean => ExprKind::Bool(pair.as_str() == "true"),
            Rule::list => ExprKind::List(pair.into_inner().map(|e| self.expr(e)).collect()),
            Rule::parens => {
                let mut trailing_comma = false;
                let mut items = Vec::new();
                for inner in pair.into_inner() {
                    match inner.as_rule() {
                        Rule::tuple_comma => trailing_comma = true,
                        _ => items.push(self.expr(inner)),
                    }
                }
                if items.len() == 1 && !trailing_comma {
                    ExprKind::Paren(Box::new(items.pop().expect("one item")))
                } else {
                    ExprKind::Tuple(items)
                }
            }
            Rule::call => ExprKind::Call(self.call(pair)),
            Rule::path_expr => ExprKind::Path(self.path(pair.into_inner().next().expect("grammar: path"))),
            Rule::expr => return self.expr(pair),
            other => unreachable!("primary is {other:?}"),
        };
        Expr { kind, span }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse_ok(text: &str) -> Module {
        let (module, errors) = parse(FileId(0), text);
        assert!(errors.is_empty(), "{errors:#?}");
        module
    }

    #[test]
    fn spans_point_at_the_source() {
        let text = "part peg {\n    shape cylinder(radius: 4 mm, height: 20 mm)\n}\n";
        let module = parse_ok(text);
        let Item::Decl(decl) = &module.items[0] else { panic!("not a decl") };
        assert_eq!(decl.kind, DeclKind::Part);
        let name = decl.name.as_ref().expect("named");
        assert_eq!(&text[name.span.range()], "peg");
        let Stmt::Prop { key, values, .. } = &decl.body.as_ref().expect("body").stmts[0] else { panic!() };
        assert_eq!(&text[key.span.range()], "shape");
        assert_eq!(&text[values[0].span.range()], "cylinder(radius: 4 mm, height: 20 mm)");
    }

    #[test]
    fn call_needs_no_space_and_tuple_property_has_one() {
        let module = parse_ok("grasp g {\n    approach (0, 0, -1)\n    box(1 mm, 2 mm, 3 mm)\n}\n");
        let Item::Decl(decl) = &module.items[0] else { panic!() };
        let stmts = &decl.body.as_ref().expect("body").stmts;
        assert!(matches!(&stmts[0], Stmt::Prop { values, .. } if matches!(values[0].kind, ExprKind::Tuple(_))));
        assert!(matches!(&stmts[1], Stmt::Call { .. }));
    }

    #[test]
    fn precedence_and_units() {
        let module = parse_ok("const a = 1 stud - 2 * 0.1 mm\n");
        let Item::Const(c) = &module.items[0] else { panic!() };
        let ExprKind::Binary(BinOp::Sub, lhs, rhs) = &c.value.kind else { panic!("{:?}", c.value) };
        assert!(matches!(lhs.kind, ExprKind::Number { unit: Some((UnitName::Known(Unit::Stud), _)), .. }));
        assert!(matches!(rhs.kind, ExprKind::Binary(BinOp::Mul, _, _)));
    }

    #[test]
    fn newline_ends_a_flag_property() {
        let module = parse_ok("grasp top {\n    fallback\n    tool press\n}\n");
        let Item::Decl(decl) = &module.items[0] else { panic!() };
        assert_eq!(decl.body.as_ref().expect("body").stmts.len(), 2);
    }

    #[test]
    fn a_space_before_the_last_name_of_a_use_parses_as_formatted() {
        for (spaced, joined) in [
            ("use std ::lego\n", "use std::lego\n"),
            ("use std ::lego as bricks\n", "use std::lego as bricks\n"),
            ("use std::lego ::brick_2x4 as b\n", "use std::lego::brick_2x4 as b\n"),
            ("use std::lego::brick_2x4 ::x\n", "use std::lego::brick_2x4::x\n"),
        ] {
            let (Item::Use(spaced), Item::Use(joined)) = (&parse_ok(spaced).items[0], &parse_ok(joined).items[0])
            else {
                panic!("not uses")
            };
            assert_eq!(spaced.module_text(), joined.module_text());
            let names = |tail: &UseTail| match tail {
                UseTail::Module => "module".to_string(),
                UseTail::Alias(a) => format!("module as {}", a.name),
                UseTail::Single { item, alias } => format!("{} as {:?}", item.name, alias.as_ref().map(|a| &a.name)),
                other => panic!("{other:?}"),
            };
            assert_eq!(names(&spaced.tail), names(&joined.tail));
        }
        // After a file name, `::name` is one item of the file, space or not.
        let module = parse_ok("use \"pegs.asm\" ::peg\n");
        assert!(matches!(&module.items[0], Item::Use(u) if matches!(&u.tail, UseTail::Single { .. })));
    }

    #[test]
    fn recovery_reports_errors_in_several_items() {
        let text = "part a {\n    shape box(1 mm 2 mm)\n}\npart b {\n    shape box(1 mm, 1 mm, 1 mm)\n}\npart c {\n    frame = 3\n}\n";
        let (module, errors) = parse(FileId(0), text);
        assert_eq!(errors.len(), 2, "{errors:#?}");
        assert!(errors.iter().all(|e| e.code == Code::Syntax));
        // `a` and `c` are kept without the statement that has the error, marked incomplete.
        let incomplete: Vec<bool> =
            module.items.iter().map(|item| matches!(item, Item::Decl(d) if d.incomplete.is_some())).collect();
        assert_eq!(incomplete, [true, false, true]);
    }

    fn decl_of(module: &Module, index: usize) -> &Decl {
        match &module.items[index] {
            Item::Decl(d) => d,
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn every_statement_with_an_error_is_reported_and_the_others_kept() {
        let text = "assembly t {\n    a: b at (0 0)\n    c: b at (0, 0); d: b = 1\n    step \"s\" {\n        c\n        e before\n    }\n    f: b at (1, 2)\n}\n";
        let (module, errors) = parse(FileId(0), text);
        let at: Vec<&str> = errors.iter().map(|e| &text[e.primary.span.range()]).collect();
        assert_eq!(at, ["0", "=", "\n"], "{errors:#?}");
        let decl = decl_of(&module, 0);
        assert_eq!(decl.name.as_ref().map(|n| n.name.as_str()), Some("t"));
        assert_eq!(&text[decl.span.range()], text.trim_end());
        let stmts = &decl.body.as_ref().expect("body").stmts;
        let kept: Vec<&str> = stmts.iter().map(|s| &text[s.span().range()]).collect();
        assert_eq!(kept, ["c: b at (0, 0)", "step \"s\" {\n        c\n        e before\n    }", "f: b at (1, 2)"]);
        let Stmt::Prop { block: Some(step), .. } = &stmts[1] else { panic!("{:?}", stmts[1]) };
        assert_eq!(step.stmts.len(), 1);
        // Every name the lost statements mention, so that none is reported as unknown.
        let words = &decl.incomplete.as_ref().expect("incomplete").words;
        assert_eq!(words, &["a", "b", "at", "d", "b", "e", "before"]);
    }

    #[test]
    fn a_statement_that_ends_too_early_or_goes_on_says_so() {
        let text = "part p {\n    shape box(1 mm, 1 mm, 1 mm)\n    x before y z\n    frame = 1\n}\n";
        let (module, errors) = parse(FileId(0), text);
        let messages: Vec<&str> = errors.iter().map(|e| e.message.as_str()).collect();
        assert_eq!(
            messages,
            [
                "expected the end of the statement, found `z`",
                "expected `before`, `{`, a pose or an expression, found `=`"
            ]
        );
        assert_eq!(decl_of(&module, 0).body.as_ref().expect("body").stmts.len(), 1);
    }

    #[test]
    fn an_unmatched_bracket_inside_an_item_is_one_error() {
        for text in [
            "part p {\n    shape box(1 mm, 1 mm\n    frame = 1\n}\npart q {\n    x = 1\n}\n",
            "assembly t {\n    step {\n        a\n    a: b at (0, 0)\n    x = 1\n}\n",
        ] {
            let (module, errors) = parse(FileId(0), text);
            assert_eq!(errors.len(), if text.contains("part q") { 2 } else { 1 }, "{text}: {errors:#?}");
            assert!(module.items.iter().all(|item| matches!(item, Item::Decl(d) if d.incomplete.is_some())));
        }
    }

    #[test]
    fn a_missing_close_brace_is_blamed_on_the_block_its_indentation_leaves_open() {
        let text = "assembly t {\n    a: b at (0, 0)\n    step {\n        a\n}\n";
        let (_, errors) = parse(FileId(0), text);
        assert_eq!(errors.len(), 1, "{errors:#?}");
        assert_eq!(errors[0].message, "`{` is never closed");
        assert_eq!(errors[0].primary.span.start as usize, text.find("step {").expect("step") + 5);
        // Indented as nothing open, the `}` closes the innermost brace.
        assert_eq!(never_closed("a {\n  b {\n  c\n    }\n"), Some(('{', 2)));
    }

    #[test]
    fn only_declarations_are_read_piece_by_piece() {
        let (module, errors) = parse(FileId(0), "use std::lego::{a b}\npart p {\n    x = 1\n}\n");
        assert_eq!(errors.len(), 2, "{errors:#?}");
        assert_eq!(module.items.len(), 1);
        assert_eq!(words("x \"y z\" // w\n_v 3d"), ["x", "y", "z", "_v"]);
    }

    #[test]
    fn bracket_scan_skips_strings_and_comments() {
        let text = "a { \"}{(\\\"\" // }}\n ( ] }";
        let found: Vec<char> = brackets(text).map(|(_, c)| c).collect();
        assert_eq!(found, ['{', '(', ']', '}']);
        assert_eq!(open_brackets("part a { x (1, \"(\""), [('{', 7), ('(', 11)]);
        assert_eq!(brace_delta("{ { } // }"), 1);
    }

    #[test]
    fn hostile_nesting_and_length_are_errors_not_stack_overflows() {
        let deep = format!("const a = {}1{}\n", "(".repeat(100_000), ")".repeat(100_000));
        let (_, errors) = parse(FileId(0), &deep);
        assert_eq!(errors.len(), 1);
        assert!(errors[0].message.contains("nested"));
        let long = format!("const a = {}1\n", "1 + ".repeat(100_000));
        let (_, errors) = parse(FileId(0), &long);
        assert_eq!(errors.len(), 1);
        assert!(errors[0].message.contains("operands"), "{errors:?}");
        let signs = format!("const a = {}1\n", "-".repeat(100_000));
        let (_, errors) = parse(FileId(0), &signs);
        assert_eq!(errors.len(), 1);
    }

    #[test]
    fn unclosed_brace_is_one_error_and_later_items_survive() {
        let text = "part a {\n    shape box(1 mm, 1 mm, 1 mm)\n\npart b {\n    shape box(1 mm, 1 mm, 1 mm)\n}\n";
        let (module, errors) = parse(FileId(0), text);
        assert_eq!(errors.len(), 1);
        assert_eq!(module.items.len(), 1);
    }
}
