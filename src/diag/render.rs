//! Rendering diagnostics: plain text for snapshots, human text through miette, and the JSON
//! array of `--format json`.

use crate::diag::{Diag, Label, Severity};
use crate::source::Span;

/// One diagnostic a line, deterministic and colour-free, for tests and logs:
/// `path:line:col: error[E0101] unknown-predicate: message (help: ...)`, followed by the
/// offending source line and a caret line under the primary span.
pub fn plain(diags: &[Diag]) -> String {
    let mut out = String::new();
    for diag in diags {
        let (line, column) = diag.line_col();
        let severity = match diag.severity() {
            Severity::Error => "error",
            Severity::Warning => "warning",
        };
        out.push_str(&format!(
            "{}:{}:{}: {}[{}] {}: {}\n",
            diag.file.path, line, column, severity, diag.code.code, diag.code.name, diag.message
        ));
        let text = &diag.file.text;
        let start = diag.primary.span.start.min(text.len());
        let line_start = text.get(..start).and_then(|s| s.rfind('\n')).map_or(0, |i| i + 1);
        let line_end = text.get(start..).and_then(|s| s.find('\n')).map_or(text.len(), |i| start + i);
        let source_line = text.get(line_start..line_end).unwrap_or("");
        out.push_str(&format!("  | {source_line}\n"));
        let pad = text.get(line_start..start).map_or(0, |s| s.chars().count());
        let width =
            text.get(start..diag.primary.span.end.min(line_end).max(start)).map_or(1, |s| s.chars().count().max(1));
        out.push_str(&format!("  | {}{} {}\n", " ".repeat(pad), "^".repeat(width), diag.primary.text));
        for label in &diag.secondary {
            let (l, c) = diag.file.line_col(label.span.start);
            out.push_str(&format!("  = note: {}:{}:{}: {}\n", diag.file.path, l, c, label.text));
        }
        if let Some(help) = &diag.help {
            out.push_str(&format!("  = help: {help}\n"));
        }
    }
    out
}

/// A diagnostic as miette sees it: the wrapper that lets miette's graphical handler draw a
/// [`Diag`] (code shown as `E0101 unknown-predicate`, primary and secondary labels, help).
#[derive(Debug)]
pub struct Miette<'a> {
    diag: &'a Diag,
    source: miette::NamedSource<String>,
}

impl<'a> Miette<'a> {
    pub fn new(diag: &'a Diag) -> Self {
        let source = miette::NamedSource::new(diag.file.path.clone(), diag.file.text.to_string());
        Miette { diag, source }
    }

    fn span(&self, span: Span) -> miette::SourceSpan {
        let text = &self.diag.file.text;
        let mut start = span.start.min(text.len());
        while !text.is_char_boundary(start) {
            start -= 1;
        }
        let mut end = span.end.min(text.len()).max(start);
        while !text.is_char_boundary(end) {
            end += 1;
        }
        miette::SourceSpan::new(start.into(), end - start)
    }
}

impl std::fmt::Display for Miette<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.diag.message)
    }
}

impl std::error::Error for Miette<'_> {}

impl miette::Diagnostic for Miette<'_> {
    fn code<'b>(&'b self) -> Option<Box<dyn std::fmt::Display + 'b>> {
        Some(Box::new(format!("{} {}", self.diag.code.code, self.diag.code.name)))
    }

    fn severity(&self) -> Option<miette::Severity> {
        Some(match self.diag.severity() {
            Severity::Error => miette::Severity::Error,
            Severity::Warning => miette::Severity::Warning,
        })
    }

    fn help<'b>(&'b self) -> Option<Box<dyn std::fmt::Display + 'b>> {
        self.diag.help.as_ref().map(|help| Box::new(help) as Box<dyn std::fmt::Display + 'b>)
    }

    fn source_code(&self) -> Option<&dyn miette::SourceCode> {
        Some(&self.source)
    }

    fn labels(&self) -> Option<Box<dyn Iterator<Item = miette::LabeledSpan> + '_>> {
        let primary = miette::LabeledSpan::new_primary_with_span(
            Some(self.diag.primary.text.clone()),
            self.span(self.diag.primary.span),
        );
        let secondary = self
            .diag
            .secondary
            .iter()
            .map(|label| miette::LabeledSpan::new_with_span(Some(label.text.clone()), self.span(label.span)));
        Some(Box::new(std::iter::once(primary).chain(secondary)))
    }
}

/// How [`human`] draws.
#[derive(Clone, Copy, Debug)]
pub struct HumanStyle {
    /// ANSI colours and unicode box drawing; off for pipes, files and `NO_COLOR`.
    pub fancy: bool,
    /// The line width to wrap at.
    pub width: usize,
}

/// Renders diagnostics with miette's graphical handler, one report after another, separated by
/// a blank line.
#[cfg(feature = "fancy")]
pub fn human(diags: &[Diag], style: HumanStyle) -> String {
    let theme = if style.fancy { miette::GraphicalTheme::unicode() } else { miette::GraphicalTheme::none() };
    let handler = miette::GraphicalReportHandler::new_themed(theme).with_width(style.width).with_links(false);
    let mut out = String::new();
    for diag in diags {
        if !out.is_empty() {
            out.push('\n');
        }
        let mut report = String::new();
        // Rendering into a String cannot fail on the writer's side; if miette itself fails on a
        // malformed span, the plain rendering still shows the diagnostic.
        if handler.render_report(&mut report, &Miette::new(diag)).is_err() {
            report = plain(std::slice::from_ref(diag));
        }
        out.push_str(&report);
        if !out.ends_with('\n') {
            out.push('\n');
        }
    }
    out
}

/// Without the `fancy` feature, human output is the plain rendering.
#[cfg(not(feature = "fancy"))]
pub fn human(diags: &[Diag], style: HumanStyle) -> String {
    let _ = style;
    plain(diags)
}

/// One diagnostic in `--format json` output.
#[derive(serde::Serialize)]
struct JsonDiag<'a> {
    code: &'static str,
    name: &'static str,
    severity: Severity,
    file: &'a str,
    line: usize,
    column: usize,
    end_line: usize,
    end_column: usize,
    message: &'a str,
    help: Option<&'a str>,
    labels: Vec<JsonLabel<'a>>,
}

/// A label in JSON output; `primary` marks the one the top-level position comes from.
#[derive(serde::Serialize)]
struct JsonLabel<'a> {
    primary: bool,
    line: usize,
    column: usize,
    end_line: usize,
    end_column: usize,
    text: &'a str,
}

/// The `--format json` output: one JSON array with an object per diagnostic. Lines and columns
/// are 1-based, columns count characters, and the end position is exclusive.
pub fn json(diags: &[Diag]) -> Result<String, serde_json::Error> {
    let entries: Vec<JsonDiag<'_>> = diags
        .iter()
        .map(|diag| {
            let primary = json_label(diag, &diag.primary, true);
            let (line, column, end_line, end_column) =
                (primary.line, primary.column, primary.end_line, primary.end_column);
            let labels = std::iter::once(primary)
                .chain(diag.secondary.iter().map(|label| json_label(diag, label, false)))
                .collect();
            JsonDiag {
                code: diag.code.code,
                name: diag.code.name,
                severity: diag.severity(),
                file: &diag.file.path,
                line,
                column,
                end_line,
                end_column,
                message: &diag.message,
                help: diag.help.as_deref(),
                labels,
            }
        })
        .collect();
    serde_json::to_string_pretty(&entries)
}

fn json_label<'a>(diag: &Diag, label: &'a Label, primary: bool) -> JsonLabel<'a> {
    let (line, column) = diag.file.line_col(label.span.start);
    let (end_line, end_column) = diag.file.line_col(label.span.end);
    JsonLabel { primary, line, column, end_line, end_column, text: &label.text }
}

#[cfg(test)]
#[allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::indexing_slicing,
    reason = "tests report failure by panicking"
)]
mod tests {
    use super::*;
    use crate::diag::Code;
    use crate::source::SourceFile;

    static TEST_CODE: Code = Code {
        code: "E0999",
        name: "test-code",
        severity: Severity::Error,
        summary: "a test",
        why: "tests",
        example: "x",
        fix: "y",
    };

    fn sample() -> Diag {
        let file = SourceFile::new("rules/a.irs", "rules a for d\n\nrule r: use tray\n  when init holdng(x, _)\n");
        let start = file.text.find("holdng").unwrap();
        let rule = file.text.find("rule r").unwrap();
        Diag::new(&TEST_CODE, &file, Span::new(start, start + 6), "unknown predicate `holdng`", "not declared")
            .with_label(Span::new(rule, rule + 6), "in rule `r`")
            .with_help("did you mean `holding`?")
    }

    #[test]
    fn json_has_positions_labels_and_help() {
        let value: serde_json::Value = serde_json::from_str(&json(&[sample()]).unwrap()).unwrap();
        let entry = &value[0];
        assert_eq!(entry["code"], "E0999");
        assert_eq!(entry["name"], "test-code");
        assert_eq!(entry["severity"], "error");
        assert_eq!(entry["file"], "rules/a.irs");
        assert_eq!((entry["line"].as_u64(), entry["column"].as_u64()), (Some(4), Some(13)));
        assert_eq!((entry["end_line"].as_u64(), entry["end_column"].as_u64()), (Some(4), Some(19)));
        assert_eq!(entry["help"], "did you mean `holding`?");
        assert_eq!(entry["labels"][0]["primary"], true);
        assert_eq!(entry["labels"][1]["text"], "in rule `r`");
        assert_eq!((entry["labels"][1]["line"].as_u64(), entry["labels"][1]["column"].as_u64()), (Some(3), Some(1)));
        assert_eq!(json(&[]).unwrap(), "[]");
    }

    #[cfg(feature = "fancy")]
    #[test]
    fn human_shows_code_name_location_labels_and_help() {
        let text = human(&[sample()], HumanStyle { fancy: false, width: 80 });
        assert!(text.starts_with("E0999 test-code\n"), "{text}");
        assert!(text.contains("x unknown predicate `holdng`"), "{text}");
        assert!(text.contains("[rules/a.irs:4:13]"), "{text}");
        assert!(text.contains("not declared"), "{text}");
        assert!(text.contains("in rule `r`"), "{text}");
        assert!(text.contains("help: did you mean `holding`?"), "{text}");
        assert!(text.is_ascii(), "no colour or unicode without `fancy`: {text}");
    }

    #[cfg(feature = "fancy")]
    #[test]
    fn human_survives_spans_out_of_range_and_inside_characters() {
        let file = SourceFile::new("a.irs", "café\n");
        let diag = Diag::new(&TEST_CODE, &file, Span::new(4, 400), "m", "l");
        let text = human(&[diag], HumanStyle { fancy: false, width: 80 });
        assert!(text.contains("E0999 test-code"), "{text}");
    }
}
