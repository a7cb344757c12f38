//! Property tests of front-end invariants on randomly damaged input.

mod common;

use std::path::{Path, PathBuf};
use std::sync::LazyLock;

use proptest::prelude::*;
use proptest::strategy::ValueTree;

use asmc::diag::{self, Severity};
use asmc::driver;
use asmc::source::FsWorld;

fn examples() -> Vec<(PathBuf, Vec<u8>)> {
    common::asm_files("examples")
        .into_iter()
        .map(|p| {
            let bytes = std::fs::read(&p).expect("readable");
            (Path::new("examples").join(p.file_name().expect("name")), bytes)
        })
        .collect()
}

#[derive(Debug, Clone)]
enum Edit {
    Insert(f64, u8),
    Delete(f64, usize),
    Replace(f64, u8),
}

fn edit() -> impl Strategy<Value = Edit> {
    // Bytes that matter to the grammar, plus arbitrary ones (invalid UTF-8 included).
    let byte = prop_oneof![prop::sample::select(b"{}()[],:;.\"\n -+*/%0123456789abcxyz_".to_vec()), any::<u8>(),];
    prop_oneof![
        (0.0..1.0f64, byte.clone()).prop_map(|(p, b)| Edit::Insert(p, b)),
        (0.0..1.0f64, 1usize..12).prop_map(|(p, n)| Edit::Delete(p, n)),
        (0.0..1.0f64, byte).prop_map(|(p, b)| Edit::Replace(p, b)),
    ]
}

fn apply(bytes: &mut Vec<u8>, edit: &Edit) {
    let at = |p: f64, len: usize| ((p * len as f64) as usize).min(len);
    match *edit {
        Edit::Insert(p, b) => {
            let i = at(p, bytes.len());
            bytes.insert(i, b);
        }
        Edit::Delete(p, n) => {
            let i = at(p, bytes.len());
            let end = (i + n).min(bytes.len());
            bytes.drain(i..end);
        }
        Edit::Replace(p, b) => {
            if !bytes.is_empty() {
                let i = at(p, bytes.len() - 1);
                bytes[i] = b;
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 160, ..ProptestConfig::default() })]

    /// Damaged input never panics, in any stage; every diagnostic has a code and a span
    /// inside its file; and an input without errors still yields a compilable model or
    /// a diagnostic saying why not.
    #[test]
    fn random_edits_never_panic_and_always_explain(which in 0usize..16, edits in prop::collection::vec(edit(), 1..6)) {
        let examples = examples();
        let (path, original) = &examples[which % examples.len()];
        let mut bytes = original.clone();
        for e in &edits {
            apply(&mut bytes, e);
        }
        let text = String::from_utf8_lossy(&bytes).into_owned();
        let mut checked = driver::check_text(&FsWorld, path, text);
        let extra = driver::select_root(&mut checked, None);
        let sources = &checked.program.sources;
        for d in checked.diagnostics.iter().chain(extra.iter()) {
            prop_assert!(!d.code.as_str().is_empty());
            for label in std::iter::once(&d.primary).chain(d.secondary.iter()) {
                let file = sources.get(label.span.file);
                prop_assert!(label.span.start <= label.span.end);
                prop_assert!((label.span.end as usize) <= file.text.len(), "{d:?}");
                prop_assert!(file.text.is_char_boundary(label.span.start as usize));
                prop_assert!(file.text.is_char_boundary(label.span.end as usize));
            }
            let _ = diag::render_json(d, sources);
            let _ = diag::render_human(d, sources, false);
        }
        let has_errors = checked.diagnostics.iter().chain(extra.iter()).any(|d| d.severity() == Severity::Error);
        if !has_errors {
            prop_assert!(checked.model.root.is_some(), "no error, yet nothing to compile");
            // The later stages take whatever the front end accepts: they may refuse it
            // with a diagnostic, never panic or write a plan with errors beside it.
            let planned = driver::plan(&FsWorld, &mut checked, None);
            let errors = checked.diagnostics.iter().any(|d| d.severity() == Severity::Error);
            prop_assert!(planned.is_some() != errors, "a plan and errors, or neither");
        }
    }
}

/// Bytes shaped like the language: its keywords and punctuation in random order, so that
/// random inputs get past the first token.
fn token_soup() -> impl Strategy<Value = Vec<u8>> {
    let token = prop::sample::select(vec![
        "use ",
        "std::lego::*",
        "part ",
        "tool ",
        "grasp ",
        "robot ",
        "cell ",
        "assembly ",
        "plan ",
        "step ",
        "const ",
        "p",
        "q",
        " in ",
        " at ",
        "(",
        ")",
        "{",
        "}",
        "[",
        "]",
        ",",
        ":",
        "\n",
        " mm",
        " deg",
        " level ",
        "1",
        "-2.5",
        "box(1 mm, 2 mm, 3 mm)",
        "brick_2x2",
        "\"x.asm\"",
        "ldraw ",
        "array(",
        "shape ",
        "before ",
        "rot ",
        "0 FILE a.ldr\n",
        "1 16 0 0 0 1 0 0 0 1 0 0 0 1 3001.dat\n",
        "0 STEP\n",
        "1 16 0 0 0 1 0 0 0 1 0 0 0 1 a.ldr\n",
    ]);
    prop::collection::vec(token, 0..80).prop_map(|tokens| tokens.concat().into_bytes())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, failure_persistence: None, ..ProptestConfig::default() })]

    /// The fuzz targets' bodies (`asmc::fuzzing`, run by `cargo +nightly fuzz`), on random
    /// bytes and on random token soup, as `.asm` and as LDraw.
    #[test]
    fn fuzz_target_bodies_hold_on_random_inputs(
        bytes in prop_oneof![prop::collection::vec(any::<u8>(), 0..600), token_soup()],
        ldraw in any::<bool>(),
    ) {
        asmc::fuzzing::source(&bytes, ldraw);
        asmc::fuzzing::ldraw_reader(&bytes);
        asmc::fuzzing::format(&bytes);
    }
}

/// The examples and the standard library's `.asm` files, the texts that relaying starts from.
static SHIPPED: LazyLock<Vec<String>> = LazyLock::new(|| {
    let files: Vec<PathBuf> = ["examples", "stdlib"].into_iter().flat_map(common::asm_files).collect();
    files.iter().map(|p| std::fs::read_to_string(p).expect("readable")).collect()
});

/// Changes of layout and comments that leave what a file says alone, and leave it
/// parsing most of the time (`relaid_files_mostly_parse`), so that the formatter's checks
/// run on files it formats rather than only on ones it refuses. Positions are fractions of
/// the places the edit applies to.
#[derive(Debug, Clone)]
enum Layout {
    /// A space or a tab beside a space.
    Widen(f64, bool),
    /// A space less (it may join two words).
    Narrow(f64),
    /// A space before or after punctuation (it may split `::` from a name or a call
    /// from its arguments).
    Spread(f64, bool),
    /// A line's indentation removed.
    Dedent(f64),
    /// A blank line.
    Blank(f64),
    /// `\r\n` for `\n`.
    Crlf(f64),
    /// A comment at the end of a line.
    Trailing(f64, &'static str),
    /// A comment on a line of its own, indented so far.
    OwnLine(f64, &'static str, usize),
    /// A line broken after `,`, `(`, `[` or `{`.
    Break(f64),
    /// Two lines made one, joined by `;` or by a space.
    Join(f64, bool),
}

fn layout() -> impl Strategy<Value = Layout> {
    let comment = prop::sample::select(vec!["// note", "//", "// {", "// }", "// a // b", "// \"x\" (", "////"]);
    let at = 0.0..1.0f64;
    prop_oneof![
        (at.clone(), any::<bool>()).prop_map(|(p, tab)| Layout::Widen(p, tab)),
        at.clone().prop_map(Layout::Narrow),
        (at.clone(), any::<bool>()).prop_map(|(p, after)| Layout::Spread(p, after)),
        at.clone().prop_map(Layout::Dedent),
        at.clone().prop_map(Layout::Blank),
        at.clone().prop_map(Layout::Crlf),
        (at.clone(), comment.clone()).prop_map(|(p, c)| Layout::Trailing(p, c)),
        (at.clone(), comment, 0usize..9).prop_map(|(p, c, indent)| Layout::OwnLine(p, c, indent)),
        at.clone().prop_map(Layout::Break),
        (at, any::<bool>()).prop_map(|(p, semicolon)| Layout::Join(p, semicolon)),
    ]
}

/// The offset of one of the bytes of `text` that `is` holds for, `p` of the way through them.
fn nth_byte(text: &str, p: f64, is: impl Fn(u8) -> bool) -> Option<usize> {
    let places: Vec<usize> = text.bytes().enumerate().filter(|&(_, b)| is(b)).map(|(i, _)| i).collect();
    places.get(((p * places.len() as f64) as usize).min(places.len().saturating_sub(1))).copied()
}

fn relay(text: &mut String, edit: &Layout) {
    match *edit {
        Layout::Widen(p, tab) => {
            if let Some(i) = nth_byte(text, p, |b| b == b' ') {
                text.insert(i, if tab { '\t' } else { ' ' });
            }
        }
        Layout::Narrow(p) => {
            if let Some(i) = nth_byte(text, p, |b| b == b' ') {
                text.remove(i);
            }
        }
        Layout::Spread(p, after) => {
            if let Some(i) = nth_byte(text, p, |b| b.is_ascii_punctuation()) {
                text.insert(i + usize::from(after), ' ');
            }
        }
        Layout::Dedent(p) => {
            if let Some(i) = nth_byte(text, p, |b| b == b'\n') {
                let indent = text[i + 1..].len() - text[i + 1..].trim_start_matches([' ', '\t']).len();
                text.replace_range(i + 1..i + 1 + indent, "");
            }
        }
        Layout::Blank(p) => {
            if let Some(i) = nth_byte(text, p, |b| b == b'\n') {
                text.insert(i, '\n');
            }
        }
        Layout::Crlf(p) => {
            if let Some(i) = nth_byte(text, p, |b| b == b'\n') {
                text.insert(i, '\r');
            }
        }
        Layout::Trailing(p, comment) => {
            let i = nth_byte(text, p, |b| b == b'\n').unwrap_or(text.len());
            text.insert_str(i, &format!(" {comment}"));
        }
        Layout::OwnLine(p, comment, indent) => {
            let i = nth_byte(text, p, |b| b == b'\n').map_or(0, |i| i + 1);
            text.insert_str(i, &format!("{}{comment}\n", " ".repeat(indent)));
        }
        Layout::Break(p) => {
            if let Some(i) = nth_byte(text, p, |b| b",([{".contains(&b)) {
                text.insert(i + 1, '\n');
            }
        }
        Layout::Join(p, semicolon) => {
            if let Some(i) = nth_byte(text, p, |b| b == b'\n') {
                text.replace_range(i..i + 1, if semicolon { ";" } else { " " });
            }
        }
    }
}

/// A shipped file, or two of them one after the other, relaid.
fn relaid_source() -> impl Strategy<Value = String> {
    let count = SHIPPED.len();
    (0..count, prop::option::of(0..count), prop::collection::vec(layout(), 0..8)).prop_map(|(first, second, edits)| {
        let mut text = SHIPPED[first].clone();
        if let Some(second) = second {
            text.push('\n');
            text.push_str(&SHIPPED[second]);
        }
        for edit in &edits {
            relay(&mut text, edit);
        }
        text
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, failure_persistence: None, ..ProptestConfig::default() })]

    /// The formatter's fuzz target body on the shipped files with their layout and
    /// comments changed: what parses formats to the same tree and comments, and the
    /// formatted text formats to itself.
    #[test]
    fn formatting_holds_on_relaid_shipped_files(text in relaid_source()) {
        asmc::fuzzing::format(text.as_bytes());
    }
}

/// The formatter's fuzz target body on inputs it once failed on.
#[test]
fn formatting_holds_where_it_once_failed() {
    for text in [
        // Two comments at the ends of lines of one statement were joined into one.
        "part a {\n    shape box(1 mm, // width\n        2 mm, 3 mm) // depth\n}\n",
        "// one\n;// two\npart a {}\n",
        // `use std ::lego` named an item `lego` of a module `std`, and formatted to
        // `use std::lego`, the module.
        "use std ::lego\nuse std::lego::brick_2x4 ::x as y\n",
    ] {
        asmc::fuzzing::format(text.as_bytes());
    }
}

/// Most relaid files still parse, so that `formatting_holds_on_relaid_shipped_files`
/// checks formatting rather than refusal.
#[test]
fn relaid_files_mostly_parse() {
    let mut runner = proptest::test_runner::TestRunner::deterministic();
    let strategy = relaid_source();
    let total = 200;
    let parsed = (0..total)
        .filter(|_| {
            let text = strategy.new_tree(&mut runner).expect("a value").current();
            asmc::syntax::parse(asmc::source::FileId(0), &text).1.is_empty()
        })
        .count();
    assert!(parsed * 2 > total, "only {parsed} of {total} relaid files parse");
}
