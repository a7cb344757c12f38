//! Diagnostics: one type for every stage, rendered for people (miette) or for tools
//! (one LSP-shaped JSON object per line).

#![deny(missing_docs)]

mod codes;
mod render;

pub use codes::Code;
pub use render::{render_human, render_json, to_lsp_json};

use crate::source::Span;

/// How serious a diagnostic is; fixed by its [`Code`] (`E…` codes are errors, `W…` warnings).
#[derive(Copy, Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Severity {
    /// The input is wrong: the command fails and writes no output from it.
    Error,
    /// Worth knowing, but not a failure: the compile goes on.
    Warning,
}

/// A span with a message: "collides with this brick".
#[derive(Clone, Debug, PartialEq)]
pub struct Label {
    /// What the label points at.
    pub span: Span,
    /// The text drawn at the span; may be empty.
    pub message: String,
}

/// One problem found in the input: a stable code, a message, the place it is about, other
/// places involved, and what to change.
#[derive(Clone, Debug, PartialEq)]
pub struct Diagnostic {
    /// The registry code; it also fixes the severity.
    pub code: Code,
    /// The headline: what is wrong, in one sentence.
    pub message: String,
    /// The place the problem is about.
    pub primary: Label,
    /// Other places involved, e.g. the part something collides with.
    pub secondary: Vec<Label>,
    /// What to change to fix it, if the compiler can say.
    pub help: Option<String>,
}

impl Diagnostic {
    /// A diagnostic at `span` with no label text, secondary labels or help yet; the
    /// message is cut at [`MAX_TEXT`] characters.
    pub fn new(code: Code, span: Span, message: impl Into<String>) -> Diagnostic {
        Diagnostic {
            code,
            message: capped(message.into()),
            primary: Label { span, message: String::new() },
            secondary: Vec::new(),
            help: None,
        }
    }

    /// The severity of its code.
    pub fn severity(&self) -> Severity {
        self.code.severity()
    }

    /// Sets the text on the primary label.
    pub fn label(mut self, message: impl Into<String>) -> Diagnostic {
        self.primary.message = capped(message.into());
        self
    }

    /// Adds a label on another place involved ("collides with this brick").
    pub fn with_secondary(mut self, span: Span, message: impl Into<String>) -> Diagnostic {
        self.secondary.push(Label { span, message: capped(message.into()) });
        self
    }

    /// Sets the help line: what to change.
    pub fn help(mut self, help: impl Into<String>) -> Diagnostic {
        self.help = Some(capped(help.into()));
        self
    }
}

/// The longest text of a message, label or help line, in characters: what a name or token
/// from the input puts into one is cut there, so a hostile file cannot fill a log.
pub const MAX_TEXT: usize = 2000;

fn capped(text: String) -> String {
    match text.char_indices().nth(MAX_TEXT) {
        None => text,
        Some((cut, _)) => format!("{}… ({} characters in all)", &text[..cut], text.chars().count()),
    }
}

/// Where stages put what they find. Stages never return early on an error: they push it
/// here and go on with what is still valid.
#[derive(Default, Debug)]
pub struct Diagnostics {
    list: Vec<Diagnostic>,
}

impl Diagnostics {
    /// Records one diagnostic.
    pub fn push(&mut self, diagnostic: Diagnostic) {
        self.list.push(diagnostic);
    }

    /// Whether any diagnostic is an error (warnings alone do not stop a compile).
    pub fn has_errors(&self) -> bool {
        self.list.iter().any(|d| d.severity() == Severity::Error)
    }

    /// How many diagnostics are errors.
    pub fn error_count(&self) -> usize {
        self.list.iter().filter(|d| d.severity() == Severity::Error).count()
    }

    /// How many diagnostics there are, errors and warnings.
    pub fn len(&self) -> usize {
        self.list.len()
    }

    /// Whether nothing has been reported.
    pub fn is_empty(&self) -> bool {
        self.list.is_empty()
    }

    /// The diagnostics in the order they were pushed.
    pub fn iter(&self) -> impl Iterator<Item = &Diagnostic> {
        self.list.iter()
    }

    /// Takes over every diagnostic of `other` (a sub-stage's own list).
    pub fn extend(&mut self, other: Diagnostics) {
        self.list.extend(other.list);
    }

    /// Sorted by file and position so output does not depend on the order stages ran in;
    /// exact duplicates (the same file reported twice) are dropped.
    pub fn into_sorted(mut self) -> Vec<Diagnostic> {
        self.list.sort_by(|a, b| {
            let ka = (a.primary.span.file, a.primary.span.start, a.primary.span.end, a.code);
            let kb = (b.primary.span.file, b.primary.span.start, b.primary.span.end, b.code);
            ka.cmp(&kb).then_with(|| a.message.cmp(&b.message))
        });
        self.list.dedup();
        self.list
    }
}

/// "did you mean": the candidate closest to `name`, if it is close enough to be a typo.
pub fn closest<'a>(name: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let mut best: Option<(f64, &str)> = None;
    for candidate in candidates {
        let score = strsim::jaro_winkler(name, candidate);
        let better = match best {
            None => true,
            Some((s, c)) => score > s || (score == s && candidate < c),
        };
        if better {
            best = Some((score, candidate));
        }
    }
    best.filter(|(score, _)| *score >= 0.8).map(|(_, c)| c)
}

/// `n` with the noun in the number it asks for: "1 action", "2 actions", "0 actions".
pub fn count(n: usize, noun: &str) -> String {
    count_as(n, noun, &format!("{noun}s"))
}

/// Like [`count`], for a noun whose plural is not the singular and `s`: "1 trajectory",
/// "2 trajectories".
pub fn count_as(n: usize, singular: &str, plural: &str) -> String {
    format!("{n} {}", if n == 1 { singular } else { plural })
}

/// 2000000 as people write it: 2,000,000.
pub fn thousands(n: u64) -> String {
    let digits = n.to_string();
    let mut out = String::new();
    for (i, d) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i).is_multiple_of(3) {
            out.push(',');
        }
        out.push(d);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closest_finds_typos_only() {
        let names = ["brick_2x4", "brick_2x2", "plate_6x6"];
        assert_eq!(closest("brick_2x5", names), Some("brick_2x2"));
        assert_eq!(closest("plate_6x7", names), Some("plate_6x6"));
        assert_eq!(closest("gripper", names), None);
    }

    #[test]
    fn counts_agree_with_their_nouns() {
        assert_eq!(count(1, "fallback grasp"), "1 fallback grasp");
        assert_eq!(count(2, "fallback grasp"), "2 fallback grasps");
        assert_eq!(count(0, "error"), "0 errors");
        assert_eq!(count_as(1, "trajectory", "trajectories"), "1 trajectory");
        assert_eq!(count_as(3, "trajectory", "trajectories"), "3 trajectories");
    }

    #[test]
    fn codes_are_unique_and_well_formed() {
        let mut seen = std::collections::HashSet::new();
        for code in Code::ALL {
            let text = code.as_str();
            assert!(seen.insert(text), "{text} is used twice");
            assert_eq!(text.len(), 5);
            let expected = if code.severity() == Severity::Error { 'E' } else { 'W' };
            assert!(text.starts_with(expected), "{text} has the wrong letter");
            assert_eq!(Code::parse(text), Some(*code));
        }
    }
}
