//! The bodies of the fuzz targets (`fuzz/fuzz_targets/`), in the library so that the
//! property tests run the very same checks on their own random inputs where no nightly
//! toolchain (and so no `cargo fuzz`) is at hand, as in CI.

use std::io;
use std::path::{Path, PathBuf};

use crate::diag;
use crate::source::{FileId, World};

/// The standard library and nothing else: a fuzzed input may name any file, and must not
/// reach the disk.
struct StdOnly;

impl World for StdOnly {
    fn read(&self, path: &Path) -> io::Result<String> {
        crate::stdlib::read(path)
            .map(str::to_string)
            .ok_or_else(|| io::Error::new(io::ErrorKind::NotFound, "fuzzing reads the standard library only"))
    }
    fn ldraw_library(&self) -> Option<PathBuf> {
        None
    }
    fn ldraw_shadow(&self) -> Option<PathBuf> {
        None
    }
}

/// The LDraw reader, lowering and `.asm` writer on arbitrary bytes: every diagnostic
/// points into the text, and the written `.asm` parses.
pub fn ldraw_reader(data: &[u8]) {
    use crate::ldraw::{library::Library, lower, read, write};
    let text = String::from_utf8_lossy(data);
    let mut diagnostics = Vec::new();
    let files = read::read(FileId(0), "fuzz.mpd", &text, &mut diagnostics);
    let mut library = Library::new(None);
    let lowered = lower::lower(&files, &mut library, &mut diagnostics);
    let written = write::write(&lowered, "fuzz.mpd", &write::Mode::Module);
    for d in &diagnostics {
        assert!(d.primary.span.end as usize <= text.len());
    }
    assert!(crate::syntax::parse(FileId(1), &written.text).1.is_empty(), "the written .asm parses");
}

/// The whole front end (parse, resolve, check, and for LDraw the reader) on arbitrary
/// bytes, as `.asm` or as an LDraw file: no panic, every label inside its file, and every
/// diagnostic renders for people and as JSON.
pub fn source(data: &[u8], ldraw: bool) {
    let text = String::from_utf8_lossy(data).into_owned();
    let path = Path::new(if ldraw { "fuzz.mpd" } else { "fuzz.asm" });
    let checked = crate::driver::check_text(&StdOnly, path, text);
    for d in &checked.diagnostics {
        for label in std::iter::once(&d.primary).chain(&d.secondary) {
            let file = checked.program.sources.get(label.span.file);
            assert!(label.span.start <= label.span.end && label.span.end as usize <= file.text.len());
        }
        let _ = diag::render_human(d, &checked.program.sources, false);
        let _ = diag::render_json(d, &checked.program.sources);
    }
}

/// The formatter (`asmc fmt`) on arbitrary bytes. A file that parses formats to text that
/// parses to the same syntax tree (spans aside), keeps every comment in order, and
/// formats to itself; a file that does not parse is refused, every diagnostic inside
/// the text.
pub fn format(data: &[u8]) {
    use crate::format::format_source;
    use crate::syntax::parse;
    let text = String::from_utf8_lossy(data);
    let (module, errors) = parse(FileId(0), &text);
    if !errors.is_empty() {
        for d in &errors {
            assert!(d.primary.span.start <= d.primary.span.end && d.primary.span.end as usize <= text.len());
        }
        assert!(format_source(&text).is_err(), "a file with syntax errors is not formatted");
        return;
    }
    let formatted = format_source(&text).expect("a file that parses formats");
    let (reformed, errors) = parse(FileId(0), &formatted);
    assert!(errors.is_empty(), "the formatted text parses: {errors:?}\n--- formatted:\n{formatted}");
    assert_eq!(
        without_spans(&module.items),
        without_spans(&reformed.items),
        "formatting keeps the syntax tree\n--- formatted:\n{formatted}"
    );
    assert_eq!(comments(&text), comments(&formatted), "formatting keeps the comments\n--- formatted:\n{formatted}");
    let again = format_source(&formatted).expect("the formatted text parses");
    assert_eq!(formatted, again, "formatting the formatted text changes it");
}

/// The debug print of syntax tree nodes with every span left out: what the text says,
/// not where.
fn without_spans(items: &[crate::syntax::ast::Item]) -> String {
    /// The length of the span's debug print at the start of `s`, if one starts there.
    fn span_len(s: &str) -> Option<usize> {
        let mut rest = s;
        for literal in ["Span { file: FileId(", "), start: ", ", end: "] {
            rest = rest.strip_prefix(literal)?;
            let digits = rest.len() - rest.trim_start_matches(|c: char| c.is_ascii_digit()).len();
            if digits == 0 {
                return None;
            }
            rest = &rest[digits..];
        }
        rest = rest.strip_prefix(" }")?;
        Some(s.len() - rest.len())
    }
    let printed = format!("{items:?}");
    let mut out = String::with_capacity(printed.len());
    let mut rest = printed.as_str();
    while let Some(at) = rest.find("Span { ") {
        out.push_str(&rest[..at]);
        match span_len(&rest[at..]) {
            Some(len) => {
                out.push_str("Span");
                rest = &rest[at + len..];
            }
            None => {
                out.push_str("Span { ");
                rest = &rest[at + "Span { ".len()..];
            }
        }
    }
    out.push_str(rest);
    out
}

/// The `//` comments of text that parses, trailing whitespace aside, in order. Written
/// from the grammar (a comment runs from `//` outside a string to the end of the line)
/// rather than shared with the formatter, so that a slip in its scan shows.
fn comments(text: &str) -> Vec<&str> {
    let mut found = Vec::new();
    let mut in_string = false;
    let mut chars = text.char_indices().peekable();
    while let Some((i, c)) = chars.next() {
        match c {
            '\\' if in_string => {
                chars.next();
            }
            '"' => in_string = !in_string,
            '/' if !in_string && chars.peek().is_some_and(|&(_, next)| next == '/') => {
                let end = text[i..].find('\n').map_or(text.len(), |n| i + n);
                found.push(text[i..end].trim_end());
                while chars.peek().is_some_and(|&(j, _)| j < end) {
                    chars.next();
                }
            }
            _ => {}
        }
    }
    found
}
