//! Between the compiler's values and the protocol's: file URIs and paths, UTF-16
//! positions and byte offsets, [`Diagnostic`]s and LSP diagnostics.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::str::FromStr;

use lsp_types as lsp;

use crate::diag::{Diagnostic, Severity};
use crate::source::{SourceMap, Span};

/// The path a `file:` URI names; `None` for any other scheme.
pub fn uri_to_path(uri: &lsp::Uri) -> Option<PathBuf> {
    let text = uri.as_str();
    let rest = text.strip_prefix("file://")?;
    // `file:///path` or `file://localhost/path`.
    let rest = rest.strip_prefix("localhost").unwrap_or(rest);
    if !rest.starts_with('/') {
        return None;
    }
    let bytes = rest.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%'
            && i + 2 < bytes.len()
            && let (Some(hi), Some(lo)) = (hex(bytes[i + 1]), hex(bytes[i + 2]))
        {
            out.push(hi * 16 + lo);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    let decoded = String::from_utf8(out).ok()?;
    Some(PathBuf::from(decoded))
}

fn hex(b: u8) -> Option<u8> {
    (b as char).to_digit(16).map(|d| d as u8)
}

/// The `file:` URI of an absolute `path`, with every byte outside the unreserved set
/// and `/` percent-encoded.
pub fn path_to_uri(path: &Path) -> lsp::Uri {
    let absolute = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
    let mut text = String::from("file://");
    for &b in absolute.to_string_lossy().as_bytes() {
        if b.is_ascii_alphanumeric() || b"-._~/".contains(&b) {
            text.push(b as char);
        } else {
            text.push_str(&format!("%{b:02X}"));
        }
    }
    lsp::Uri::from_str(&text).unwrap_or_else(|_| lsp::Uri::from_str("file:///").expect("a valid URI"))
}

/// The byte offset in `text` of an LSP position (UTF-16 columns); past the end of a line
/// is its end, past the last line the text's end.
pub fn offset_of(text: &str, position: lsp::Position) -> usize {
    let mut line_start = 0;
    for _ in 0..position.line {
        match text[line_start..].find('\n') {
            Some(i) => line_start += i + 1,
            None => return text.len(),
        }
    }
    let line_end = text[line_start..].find('\n').map_or(text.len(), |i| line_start + i);
    let mut units = 0;
    for (i, c) in text[line_start..line_end].char_indices() {
        if units >= position.character {
            return line_start + i;
        }
        units += c.len_utf16() as u32;
    }
    line_end
}

/// The LSP position of byte `offset` in `text`.
pub fn position_of(text: &str, offset: usize) -> lsp::Position {
    let mut offset = offset.min(text.len());
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    let before = &text[..offset];
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    lsp::Position {
        line: before.matches('\n').count() as u32,
        character: before[line_start..].encode_utf16().count() as u32,
    }
}

/// The range a span covers in its file, which `sources` holds.
pub fn range_of(sources: &SourceMap, span: Span) -> lsp::Range {
    let file = sources.get(span.file);
    let (start, end) = (file.position(span.start as usize), file.position(span.end as usize));
    lsp::Range {
        start: lsp::Position { line: start.line, character: start.character },
        end: lsp::Position { line: end.line, character: end.character },
    }
}

/// The replacement a "did you mean `X`?" help offers, if it is one.
pub fn suggestion(help: &str) -> Option<&str> {
    let rest = help.strip_prefix("did you mean `")?;
    let end = rest.find('`')?;
    (rest[end..] == *"`?").then(|| &rest[..end])
}

/// `diagnostics` as LSP diagnostics, grouped by the file each one's primary label is in
/// (a derived file, such as the `.asm` an LDraw model is read as, counts as the file it
/// came from). The help goes into the message; a did-you-mean's replacement into `data`,
/// for the code action.
pub fn diagnostics_by_file(diagnostics: &[Diagnostic], sources: &SourceMap) -> BTreeMap<PathBuf, Vec<lsp::Diagnostic>> {
    let mut by_file: BTreeMap<PathBuf, Vec<lsp::Diagnostic>> = BTreeMap::new();
    for d in diagnostics {
        let span = sources.original(d.primary.span);
        let path = sources.get(span.file).path.clone();
        let related: Vec<lsp::DiagnosticRelatedInformation> = d
            .secondary
            .iter()
            .map(|label| {
                let span = sources.original(label.span);
                lsp::DiagnosticRelatedInformation {
                    location: lsp::Location {
                        uri: path_to_uri(&sources.get(span.file).path),
                        range: range_of(sources, span),
                    },
                    message: label.message.clone(),
                }
            })
            .collect();
        let mut message = d.message.clone();
        if !d.primary.message.is_empty() {
            message.push_str(&format!("\n{}", d.primary.message));
        }
        if let Some(help) = &d.help {
            message.push_str(&format!("\nhelp: {help}"));
        }
        let data = d.help.as_deref().and_then(suggestion).map(|s| serde_json::json!({ "replacement": s }));
        by_file.entry(path).or_default().push(lsp::Diagnostic {
            range: range_of(sources, span),
            severity: Some(match d.severity() {
                Severity::Error => lsp::DiagnosticSeverity::ERROR,
                Severity::Warning => lsp::DiagnosticSeverity::WARNING,
            }),
            code: Some(lsp::NumberOrString::String(d.code.as_str().to_string())),
            source: Some("asmc".into()),
            message,
            related_information: (!related.is_empty()).then_some(related),
            data,
            ..lsp::Diagnostic::default()
        });
    }
    by_file
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn positions_count_utf16_units_both_ways() {
        let text = "ab\nä𝄞x\n";
        // `𝄞` is two UTF-16 units and four bytes.
        let x = text.find('x').expect("x");
        let at = position_of(text, x);
        assert_eq!(at, lsp::Position { line: 1, character: 3 });
        assert_eq!(offset_of(text, at), x);
        assert_eq!(offset_of(text, lsp::Position { line: 0, character: 99 }), 2, "past a line's end is its end");
        assert_eq!(offset_of(text, lsp::Position { line: 9, character: 0 }), text.len());
    }

    #[test]
    fn file_uris_round_trip_with_spaces_and_non_ascii() {
        let path = Path::new("/tmp/a b/tür#1.asm");
        let uri = path_to_uri(path);
        assert_eq!(uri.as_str(), "file:///tmp/a%20b/t%C3%BCr%231.asm");
        assert_eq!(uri_to_path(&uri).as_deref(), Some(path));
        let other = lsp::Uri::from_str("untitled:Untitled-1").expect("a URI");
        assert_eq!(uri_to_path(&other), None);
    }

    #[test]
    fn a_did_you_mean_help_offers_its_replacement() {
        assert_eq!(suggestion("did you mean `brick_2x4`?"), Some("brick_2x4"));
        assert_eq!(suggestion("did you mean `std::lego`?"), Some("std::lego"));
        assert_eq!(suggestion("raise the timeout"), None);
        assert_eq!(suggestion("did you mean `<child>` where it says `<chlid>`?"), None);
    }
}
