//! Turning diagnostics into text: miette's report for people, LSP-shaped JSON for tools.

use std::fmt;

use miette::{GraphicalReportHandler, GraphicalTheme, LabeledSpan, NamedSource, SourceSpan};
use serde_json::{Value, json};

use super::{Diagnostic, Label, Severity};
use crate::source::{SourceMap, Span};

/// Renders one diagnostic as a miette report. `color` selects ANSI colours; the UI
/// tests use plain text.
pub fn render_human(diagnostic: &Diagnostic, sources: &SourceMap, color: bool) -> String {
    let theme = if color { GraphicalTheme::unicode() } else { GraphicalTheme::unicode_nocolor() };
    let handler = GraphicalReportHandler::new_themed(theme).with_width(100).with_links(false);
    let report = Report::new(diagnostic, sources);
    let mut out = String::new();
    if handler.render_report(&mut out, &report).is_err() {
        out = format!("{}: {}\n", diagnostic.code.as_str(), diagnostic.message);
    }
    out
}

/// The diagnostic as an LSP `Diagnostic` plus the file it belongs to.
pub fn to_lsp_json(diagnostic: &Diagnostic, sources: &SourceMap) -> Value {
    let primary = &diagnostic.primary;
    let related: Vec<Value> = diagnostic
        .secondary
        .iter()
        .map(|label| {
            json!({
                "location": { "uri": file_uri(sources, label.span), "range": range(sources, label.span) },
                "message": label.message,
            })
        })
        .collect();
    json!({
        "file": sources.get(primary.span.file).path.display().to_string(),
        "range": range(sources, primary.span),
        "severity": match diagnostic.severity() { Severity::Error => 1, Severity::Warning => 2 },
        "code": diagnostic.code.as_str(),
        "source": "asmc",
        "message": diagnostic.message,
        "label": primary.message,
        "help": diagnostic.help,
        "relatedInformation": related,
    })
}

/// One JSON object per line.
pub fn render_json(diagnostic: &Diagnostic, sources: &SourceMap) -> String {
    let mut line = to_lsp_json(diagnostic, sources).to_string();
    line.push('\n');
    line
}

fn range(sources: &SourceMap, span: Span) -> Value {
    let file = sources.get(span.file);
    let start = file.position(span.start as usize);
    let end = file.position(span.end as usize);
    json!({
        "start": { "line": start.line, "character": start.character },
        "end": { "line": end.line, "character": end.character },
    })
}

fn file_uri(sources: &SourceMap, span: Span) -> String {
    let path = &sources.get(span.file).path;
    match std::path::absolute(path) {
        Ok(abs) if path.exists() => format!("file://{}", abs.display()),
        _ => path.display().to_string(),
    }
}

/// Adapts a [`Diagnostic`] to miette. Labels in the primary file are drawn on its source;
/// labels in other files become related reports with their own snippet.
struct Report {
    code: &'static str,
    severity: miette::Severity,
    message: String,
    help: Option<String>,
    source: NamedSource<String>,
    labels: Vec<LabeledSpan>,
    related: Vec<Report>,
}

impl Report {
    fn new(diagnostic: &Diagnostic, sources: &SourceMap) -> Report {
        let file = diagnostic.primary.span.file;
        let mut labels = vec![labeled(&diagnostic.primary, true)];
        let mut related = Vec::new();
        for label in &diagnostic.secondary {
            if label.span.file == file {
                labels.push(labeled(label, false));
            } else {
                related.push(Report {
                    code: "",
                    severity: miette::Severity::Advice,
                    message: label.message.clone(),
                    help: None,
                    source: named_source(sources, label.span),
                    labels: vec![labeled(&Label { span: label.span, message: String::new() }, true)],
                    related: Vec::new(),
                });
            }
        }
        Report {
            code: diagnostic.code.as_str(),
            severity: match diagnostic.severity() {
                Severity::Error => miette::Severity::Error,
                Severity::Warning => miette::Severity::Warning,
            },
            message: diagnostic.message.clone(),
            help: diagnostic.help.clone(),
            source: named_source(sources, diagnostic.primary.span),
            labels,
            related,
        }
    }
}

fn named_source(sources: &SourceMap, span: Span) -> NamedSource<String> {
    let file = sources.get(span.file);
    NamedSource::new(file.path.display().to_string(), file.text.to_string())
}

fn labeled(label: &Label, primary: bool) -> LabeledSpan {
    let span = SourceSpan::new((label.span.start as usize).into(), (label.span.end - label.span.start) as usize);
    let text = (!label.message.is_empty()).then(|| label.message.clone());
    if primary { LabeledSpan::new_primary_with_span(text, span) } else { LabeledSpan::new_with_span(text, span) }
}

impl fmt::Debug for Report {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl fmt::Display for Report {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for Report {}

impl miette::Diagnostic for Report {
    fn code<'a>(&'a self) -> Option<Box<dyn fmt::Display + 'a>> {
        (!self.code.is_empty()).then(|| Box::new(self.code) as Box<dyn fmt::Display>)
    }

    fn severity(&self) -> Option<miette::Severity> {
        Some(self.severity)
    }

    fn help<'a>(&'a self) -> Option<Box<dyn fmt::Display + 'a>> {
        self.help.as_ref().map(|h| Box::new(h) as Box<dyn fmt::Display>)
    }

    fn source_code(&self) -> Option<&dyn miette::SourceCode> {
        Some(&self.source)
    }

    fn labels(&self) -> Option<Box<dyn Iterator<Item = LabeledSpan> + '_>> {
        Some(Box::new(self.labels.iter().cloned()))
    }

    fn related<'a>(&'a self) -> Option<Box<dyn Iterator<Item = &'a dyn miette::Diagnostic> + 'a>> {
        if self.related.is_empty() {
            return None;
        }
        Some(Box::new(self.related.iter().map(|r| r as &dyn miette::Diagnostic)))
    }
}
