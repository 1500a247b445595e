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
        // A long line is shown from a little before the span (see [`CUT_CONTEXT`]).
        let mut line_start = line_start;
        let mut line_end = line_end;
        if line_end - line_start > LONG_LINE {
            line_start = start.saturating_sub(CUT_CONTEXT).max(line_start);
            while !text.is_char_boundary(line_start) {
                line_start -= 1;
            }
            line_end = start.saturating_add(2 * CUT_CONTEXT).min(line_end);
            while !text.is_char_boundary(line_end) {
                line_end += 1;
            }
        }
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
    source: Windowed<'a>,
}

impl<'a> Miette<'a> {
    /// Wraps a diagnostic, indexing its file's lines.
    pub fn new(diag: &'a Diag, lines: &'a LineStarts) -> Self {
        Miette { diag, source: Windowed { name: &diag.file.path, text: &diag.file.text, lines } }
    }

    fn span(&self, span: Span) -> miette::SourceSpan {
        let text = &self.diag.file.text;
        let mut start = span.start.min(text.len());
        while !text.is_char_boundary(start) {
            start -= 1;
        }
        let mut end = span.end.min(text.len()).max(start);
        // On a long line only the label's start is underlined: the snippet is cut around it.
        if self.on_long_line(start) && end - start > CUT_CONTEXT {
            end = start + CUT_CONTEXT;
        }
        while !text.is_char_boundary(end) {
            end += 1;
        }
        miette::SourceSpan::new(start.into(), end - start)
    }

    /// Whether the line holding byte `offset` is longer than [`LONG_LINE`].
    fn on_long_line(&self, offset: usize) -> bool {
        self.source.line_len(self.source.lines.line_of(offset)) > LONG_LINE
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
            Some(self.diag.primary.text.to_string()),
            self.span(self.diag.primary.span),
        );
        // A secondary label far from the primary one on the same long line would stretch the
        // cut snippet over everything between them, so it is left out (see [`FAR_LABEL`]).
        let primary_line = self.source.lines.line_of(self.diag.primary.span.start);
        let far = move |label: &&Label| {
            self.on_long_line(label.span.start)
                && self.source.lines.line_of(label.span.start) == primary_line
                && label.span.start.abs_diff(self.diag.primary.span.start) > FAR_LABEL
        };
        let secondary = self
            .diag
            .secondary
            .iter()
            .filter(move |label| !far(label))
            .map(|label| miette::LabeledSpan::new_with_span(Some(label.text.to_string()), self.span(label.span)));
        Some(Box::new(std::iter::once(primary).chain(secondary)))
    }
}

/// The byte offsets at which the lines of a text start, so that finding the context of a span
/// does not rescan the file from the beginning (a file with thousands of diagnostics would
/// otherwise be rendered in quadratic time). Line breaks are counted as miette counts them:
/// `\n`, `\r\n` and a lone `\r`.
#[derive(Debug)]
pub struct LineStarts(Vec<usize>);

impl LineStarts {
    pub fn new(text: &str) -> Self {
        let bytes = text.as_bytes();
        let mut starts = vec![0];
        starts.extend((0..bytes.len()).filter(|index| Self::breaks_at(bytes, *index)).map(|index| index + 1));
        LineStarts(starts)
    }

    /// The number of line breaks in `bytes`.
    fn count_breaks(bytes: &[u8]) -> usize {
        (0..bytes.len()).filter(|index| Self::breaks_at(bytes, *index)).count()
    }

    /// Whether a line ends with the byte at `index` (`\r\n` ends at its `\n`).
    fn breaks_at(bytes: &[u8], index: usize) -> bool {
        match bytes.get(index) {
            Some(b'\n') => true,
            Some(b'\r') => bytes.get(index + 1) != Some(&b'\n'),
            _ => false,
        }
    }

    /// The 0-based line holding byte `offset`.
    fn line_of(&self, offset: usize) -> usize {
        self.0.partition_point(|start| *start <= offset).saturating_sub(1)
    }

    /// The byte offset where 0-based `line` starts, or `None` past the last line.
    fn start(&self, line: usize) -> Option<usize> {
        self.0.get(line).copied()
    }
}

/// A line longer than this many bytes is not drawn whole: its snippet is cut around the span.
pub const LONG_LINE: usize = 400;

/// How many bytes of a long line are shown on each side of a span (and how much of a long span).
pub const CUT_CONTEXT: usize = 80;

/// A secondary label farther than this many bytes from the primary one on the same long line is
/// left out: the snippet would stretch over everything between them.
pub const FAR_LABEL: usize = 2_000;

/// A file's text as a miette source that reads only the lines around a span. It hands a window
/// of whole lines to miette's own `str` implementation and shifts the result back, so the
/// snippets are exactly what the whole text would give.
///
/// One thing is deliberately different: the line count. miette's `str` source reports the
/// number of line breaks from the start of the file, while its graphical handler reads it as the
/// number of lines in the snippet when deciding whether two labels' snippets overlap. With the
/// absolute count, two labels thousands of lines apart in a large file were drawn as one snippet
/// with every line in between; with the snippet's own count they are drawn separately.
#[derive(Debug)]
struct Windowed<'a> {
    name: &'a str,
    text: &'a str,
    lines: &'a LineStarts,
}

impl miette::SourceCode for Windowed<'_> {
    fn read_span<'b>(
        &'b self,
        span: &miette::SourceSpan,
        context_lines_before: usize,
        context_lines_after: usize,
    ) -> Result<Box<dyn miette::SpanContents<'b> + 'b>, miette::MietteError> {
        let start = span.offset();
        let end = start.saturating_add(span.len());
        if end > self.text.len() {
            return Err(miette::MietteError::OutOfBounds);
        }
        let first_line = self.lines.line_of(start).saturating_sub(context_lines_before);
        // One spare line after the context, so the window never ends where miette would have
        // looked further.
        let last_line = self.lines.line_of(end).saturating_add(context_lines_after).saturating_add(2);
        if (first_line..=last_line).any(|line| self.line_len(line) > LONG_LINE) {
            return self.cut(start, end);
        }
        let window_start = self.lines.start(first_line).unwrap_or(0);
        let window_end = self.lines.start(last_line).unwrap_or(self.text.len()).max(end);
        let window = self.text.get(window_start..window_end).ok_or(miette::MietteError::OutOfBounds)?;
        let local = miette::SourceSpan::new((start - window_start).into(), span.len());
        let inner = window.read_span(&local, context_lines_before, context_lines_after)?;
        let shifted = miette::SourceSpan::new((inner.span().offset() + window_start).into(), inner.span().len());
        let data = inner.data();
        let line_count = LineStarts::count_breaks(data);
        Ok(Box::new(miette::MietteSpanContents::new_named(
            self.name.to_string(),
            data,
            shifted,
            inner.line() + first_line,
            inner.column(),
            line_count,
        )))
    }
}

impl Windowed<'_> {
    /// The length in bytes of 0-based `line` (0 past the last line), its break included.
    fn line_len(&self, line: usize) -> usize {
        match (self.lines.start(line), self.lines.start(line + 1)) {
            (Some(start), Some(next)) => next - start,
            (Some(start), None) => self.text.len().saturating_sub(start),
            _ => 0,
        }
    }

    /// The span with at most [`CUT_CONTEXT`] bytes of its line on either side and no context
    /// lines, for a span on a long line: the snippet shows the part of the line that matters
    /// (a 10 MB line would otherwise be drawn whole), with the real line and column.
    fn cut(&self, start: usize, end: usize) -> Result<Box<dyn miette::SpanContents<'_> + '_>, miette::MietteError> {
        let line = self.lines.line_of(start);
        let line_start = self.lines.start(line).unwrap_or(0);
        let end_line = self.lines.line_of(end);
        let end_line_end = self.lines.start(end_line + 1).map_or(self.text.len(), |next| next.saturating_sub(1));
        let mut cut_start = start.saturating_sub(CUT_CONTEXT).max(line_start);
        while !self.text.is_char_boundary(cut_start) {
            cut_start -= 1;
        }
        let mut cut_end = end.saturating_add(CUT_CONTEXT).min(end_line_end.max(end)).min(self.text.len());
        while !self.text.is_char_boundary(cut_end) {
            cut_end += 1;
        }
        let data = self.text.get(cut_start..cut_end).ok_or(miette::MietteError::OutOfBounds)?;
        let column = self.text.get(line_start..start).map_or(0, |s| s.chars().count());
        Ok(Box::new(miette::MietteSpanContents::new_named(
            self.name.to_string(),
            data.as_bytes(),
            miette::SourceSpan::new(cut_start.into(), cut_end - cut_start),
            line,
            column,
            LineStarts::count_breaks(data.as_bytes()),
        )))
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
    let diags = crate::diag::cap(diags);
    // Diagnostics come sorted by file, so one index serves a whole run of them.
    let mut index: Option<(&std::sync::Arc<crate::source::SourceFile>, LineStarts)> = None;
    for diag in diags.iter() {
        if !out.is_empty() {
            out.push('\n');
        }
        let lines = match index.take() {
            Some((file, lines)) if std::sync::Arc::ptr_eq(file, &diag.file) => lines,
            _ => LineStarts::new(&diag.file.text),
        };
        let mut report = String::new();
        // Rendering into a String cannot fail on the writer's side; if miette itself fails on a
        // malformed span, the plain rendering still shows the diagnostic.
        if handler.render_report(&mut report, &Miette::new(diag, &lines)).is_err() {
            report = plain(std::slice::from_ref(diag));
        }
        out.push_str(&report);
        if !out.ends_with('\n') {
            out.push('\n');
        }
        index = Some((&diag.file, lines));
    }
    out
}

/// Without the `fancy` feature, human output is the plain rendering.
#[cfg(not(feature = "fancy"))]
pub fn human(diags: &[Diag], style: HumanStyle) -> String {
    let _ = style;
    plain(diags)
}

/// One diagnostic in `--format json` output. A diagnostic with no place in a source file (a
/// usage or IO error) has the same keys, with `null` positions and no labels, so that every
/// command's JSON has one shape of diagnostic.
#[derive(serde::Serialize)]
struct JsonDiag<'a> {
    code: &'static str,
    name: &'static str,
    severity: Severity,
    file: Option<&'a str>,
    line: Option<usize>,
    column: Option<usize>,
    end_line: Option<usize>,
    end_column: Option<usize>,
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
    serde_json::to_string_pretty(&json_values(diags)?)
}

/// The diagnostics of [`json`] as JSON values, for a document that holds them under a key.
pub fn json_values(diags: &[Diag]) -> Result<Vec<serde_json::Value>, serde_json::Error> {
    let diags = crate::diag::cap(diags);
    diags
        .iter()
        .map(|diag| {
            let primary = json_label(diag, &diag.primary, true);
            let (line, column, end_line, end_column) =
                (primary.line, primary.column, primary.end_line, primary.end_column);
            let labels = std::iter::once(primary)
                .chain(diag.secondary.iter().map(|label| json_label(diag, label, false)))
                .collect();
            serde_json::to_value(JsonDiag {
                code: diag.code.code,
                name: diag.code.name,
                severity: diag.severity(),
                file: Some(&diag.file.path),
                line: Some(line),
                column: Some(column),
                end_line: Some(end_line),
                end_column: Some(end_column),
                message: &diag.message,
                help: diag.help.as_deref(),
                labels,
            })
        })
        .collect()
}

/// A diagnostic without a place in a source file (a usage, IO or internal error) in the shape
/// of [`json`]'s objects: positions `null`, no labels; `file` names the path it is about, if any.
pub fn json_unplaced(
    code: &'static crate::diag::Code,
    file: Option<&str>,
    message: &str,
    help: Option<&str>,
) -> Result<serde_json::Value, serde_json::Error> {
    serde_json::to_value(JsonDiag {
        code: code.code,
        name: code.name,
        severity: code.severity,
        file,
        line: None,
        column: None,
        end_line: None,
        end_column: None,
        message,
        help,
        labels: Vec::new(),
    })
}

fn json_label<'a>(diag: &Diag, label: &'a Label, primary: bool) -> JsonLabel<'a> {
    let (line, column) = diag.file.line_col(label.span.start);
    let (end_line, end_column) = diag.file.line_col(label.span.end);
    JsonLabel { primary, line, column, end_line, end_column, text: &label.text }
}

#[cfg(test)]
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

    /// The same diagnostic with miette reading the whole text, the reference for [`Windowed`].
    #[derive(Debug)]
    struct WholeText<'a> {
        inner: Miette<'a>,
        source: miette::NamedSource<String>,
    }

    impl std::fmt::Display for WholeText<'_> {
        fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            self.inner.fmt(f)
        }
    }

    impl std::error::Error for WholeText<'_> {}

    impl miette::Diagnostic for WholeText<'_> {
        fn code<'b>(&'b self) -> Option<Box<dyn std::fmt::Display + 'b>> {
            self.inner.code()
        }
        fn severity(&self) -> Option<miette::Severity> {
            self.inner.severity()
        }
        fn help<'b>(&'b self) -> Option<Box<dyn std::fmt::Display + 'b>> {
            self.inner.help()
        }
        fn source_code(&self) -> Option<&dyn miette::SourceCode> {
            Some(&self.source)
        }
        fn labels(&self) -> Option<Box<dyn Iterator<Item = miette::LabeledSpan> + '_>> {
            self.inner.labels()
        }
    }

    #[cfg(feature = "fancy")]
    #[test]
    fn windowed_source_renders_like_the_whole_text() {
        let long: String = (0..60).map(|i| format!("line {i} of the file\n")).collect();
        let texts = [long.clone(), long.replace('\n', "\r\n"), long.replace('\n', "\r"), long.trim_end().to_string()];
        let handler = miette::GraphicalReportHandler::new_themed(miette::GraphicalTheme::none()).with_width(80);
        for text in &texts {
            let file = SourceFile::new("f.irs", text.as_str());
            let len = text.len();
            let line = |n: usize| text.find(&format!("line {n} ")).unwrap();
            let spans = [
                (Span::new(0, 4), None),
                (Span::new(line(40), line(40) + 4), Some(Span::new(line(2), line(2) + 4))),
                (Span::new(line(10), line(13) + 3), Some(Span::new(line(11), line(11) + 2))),
                (Span::new(line(59), len), Some(Span::new(line(58), line(58) + 1))),
                (Span::new(len, len), None),
            ];
            let lines = LineStarts::new(text);
            for (primary, secondary) in spans {
                let mut diag = Diag::new(&TEST_CODE, &file, primary, "m", "primary").with_help("h");
                if let Some(span) = secondary {
                    diag = diag.with_label(span, "secondary");
                }
                let mut windowed = String::new();
                handler.render_report(&mut windowed, &Miette::new(&diag, &lines)).unwrap();
                let whole = WholeText {
                    inner: Miette::new(&diag, &lines),
                    source: miette::NamedSource::new("f.irs", text.clone()),
                };
                let mut reference = String::new();
                handler.render_report(&mut reference, &whole).unwrap();
                assert_eq!(windowed, reference, "span {primary:?} in {:?}", &text[..20]);
            }
        }
    }

    #[cfg(feature = "fancy")]
    #[test]
    fn labels_far_apart_get_separate_snippets() {
        let text: String = (0..60).map(|i| format!("line {i} of the file\n")).collect();
        let file = SourceFile::new("f.irs", text.as_str());
        let line = |n: usize| text.find(&format!("line {n} ")).unwrap();
        let diag = Diag::new(&TEST_CODE, &file, Span::new(line(35), line(35) + 4), "m", "primary")
            .with_label(Span::new(line(20), line(20) + 4), "secondary");
        let rendered = human(&[diag], HumanStyle { fancy: false, width: 80 });
        assert!(rendered.contains("line 20 of") && rendered.contains("line 35 of"), "{rendered}");
        assert!(!rendered.contains("line 27 of"), "the lines between the labels are drawn: {rendered}");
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
