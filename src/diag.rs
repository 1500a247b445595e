//! Diagnostics: the one currency every stage reports problems in.
//!
//! A [`Diag`] names a registered [`Code`] (stable code, kebab-case name, doc entry), a file, a
//! primary labelled span, optional secondary labels and a help line. Stages build them with the
//! constructors in their own `err.rs`/lint files; the CLI renders them with miette (human) or as
//! JSON ([`render`]). Message style follows Cedar's guide: lowercase, no trailing period, user
//! identifiers in backticks, the explanation in `help`, the location in labels.

pub mod render;

use std::borrow::Cow;
use std::sync::Arc;

use crate::source::{SourceFile, Span};

/// How bad a diagnostic is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Severity {
    Error,
    Warning,
}

/// A registered diagnostic kind: stable code, name and the documentation `irsc explain` prints.
#[derive(Debug)]
pub struct Code {
    /// Stable code: `E....` for errors, `W....` for warnings. Never reused once published.
    pub code: &'static str,
    /// Kebab-case name, e.g. `unknown-predicate`.
    pub name: &'static str,
    pub severity: Severity,
    /// One line: what the diagnostic reports.
    pub summary: &'static str,
    /// Why it matters.
    pub why: &'static str,
    /// A minimal input that triggers it (source text in the relevant language).
    pub example: &'static str,
    /// What to write instead (may be empty).
    pub fix: &'static str,
}

/// A labelled span in a diagnostic.
#[derive(Clone, Debug)]
pub struct Label {
    pub span: Span,
    /// Borrowed when static: most labels and helps are fixed texts, and a lint may report a
    /// million findings before the cap picks the ones shown.
    pub text: Cow<'static, str>,
}

/// One reported problem.
#[derive(Clone, Debug)]
pub struct Diag {
    pub code: &'static Code,
    pub message: String,
    pub file: Arc<SourceFile>,
    pub primary: Label,
    pub secondary: Vec<Label>,
    pub help: Option<Cow<'static, str>>,
}

impl Diag {
    /// Creates a diagnostic of `code` at `span` with a message and the primary label's text.
    pub fn new(
        code: &'static Code,
        file: &Arc<SourceFile>,
        span: Span,
        message: impl Into<String>,
        label: impl Into<Cow<'static, str>>,
    ) -> Diag {
        Diag {
            code,
            message: message.into(),
            file: Arc::clone(file),
            primary: Label { span, text: label.into() },
            secondary: Vec::new(),
            help: None,
        }
    }

    /// Adds the help line.
    pub fn with_help(mut self, help: impl Into<Cow<'static, str>>) -> Diag {
        self.help = Some(help.into());
        self
    }

    /// Adds a secondary label (context such as the enclosing action or rule).
    pub fn with_label(mut self, span: Span, text: impl Into<Cow<'static, str>>) -> Diag {
        self.secondary.push(Label { span, text: text.into() });
        self
    }

    pub fn severity(&self) -> Severity {
        self.code.severity
    }

    pub fn is_error(&self) -> bool {
        self.code.severity == Severity::Error
    }

    /// The 1-based line and column of the primary span's start.
    pub fn line_col(&self) -> (usize, usize) {
        self.file.line_col(self.primary.span.start)
    }

    /// The order of diagnostics: by file, position, code, then message (deterministic output).
    /// Borrowed, so that sorting tens of thousands of diagnostics allocates nothing.
    pub fn sort_key(&self) -> (&str, usize, usize, &'static str, &str) {
        (self.file.path.as_str(), self.primary.span.start, self.primary.span.end, self.code.code, &self.message)
    }
}

/// More diagnostics in one file than are shown.
pub static ERRORS_OMITTED: Code = Code {
    code: "E0408",
    name: "diagnostics-omitted",
    severity: Severity::Error,
    summary: "a file has more diagnostics than are shown; the rest are counted",
    why: "A file full of errors (a binary, a file in another language) would otherwise print \
          hundreds of megabytes. The first 200 diagnostics of each file are shown, at most \
          1,000 in one command, and this closing entry counts the others (`and 12,345 more \
          errors`). The exit status and the summary line count every diagnostic.",
    example: "# a file with 5,000 syntax errors",
    fix: "# fix the errors shown and check again",
};

/// More warnings in one file than are shown (no error left out).
pub static WARNINGS_OMITTED: Code = Code {
    code: "W0409",
    name: "warnings-omitted",
    severity: Severity::Warning,
    summary: "a file has more warnings than are shown; the rest are counted",
    why: "As `diagnostics-omitted`, for a file whose omitted diagnostics are all warnings (a \
          domain with 100,000 unused types): the closing entry counts them.",
    example: "# a domain with 100,000 unused types",
    fix: "# fix the warnings shown and check again",
};

/// The codes of this module: the closing counts of [`cap`].
pub static ALL: &[&Code] = &[&ERRORS_OMITTED, &WARNINGS_OMITTED];

/// How many diagnostics of one file are shown.
pub const SHOWN_PER_FILE: usize = 200;

/// How many diagnostics one command shows in all, so that its output stays near a megabyte.
pub const SHOWN_IN_ALL: usize = 1_000;

/// The diagnostics to show: the first [`SHOWN_PER_FILE`] of each file (at most
/// [`SHOWN_IN_ALL`] in all, in the given order), each file's omitted ones replaced by one
/// closing diagnostic that counts them ("and 12,345 more errors"), placed after the file's
/// last shown one. Borrowed when nothing is omitted.
pub fn cap(diags: &[Diag]) -> std::borrow::Cow<'_, [Diag]> {
    if diags.len() <= SHOWN_PER_FILE {
        return std::borrow::Cow::Borrowed(diags);
    }
    let mut shown: Vec<Diag> = Vec::new();
    let mut total = 0usize;
    let mut at = 0usize;
    let mut capped = false;
    while let Some(first) = diags.get(at) {
        // One file's run: diagnostics come grouped by file (sorted by path).
        let run =
            diags.get(at..).map_or(0, |rest| rest.iter().take_while(|d| Arc::ptr_eq(&d.file, &first.file)).count());
        let run = run.max(1);
        let group = diags.get(at..at + run).unwrap_or_default();
        let keep = group.len().min(SHOWN_PER_FILE).min(SHOWN_IN_ALL.saturating_sub(total));
        shown.extend(group.iter().take(keep).cloned());
        total += keep;
        let rest = group.get(keep..).unwrap_or_default();
        if !rest.is_empty() {
            capped = true;
            shown.push(omitted(first, rest, keep));
        }
        at += run;
    }
    if capped {
        std::borrow::Cow::Owned(shown)
    } else {
        std::borrow::Cow::Borrowed(diags)
    }
}

/// The closing diagnostic counting `rest`, at the first omitted one's position.
fn omitted(first: &Diag, rest: &[Diag], shown: usize) -> Diag {
    let errors = rest.iter().filter(|d| d.is_error()).count();
    let warnings = rest.len() - errors;
    let count = |n: usize, noun: &str| format!("{} more {noun}{}", thousands(n as u64), if n == 1 { "" } else { "s" });
    let what = match (errors, warnings) {
        (0, w) => count(w, "warning"),
        (e, 0) => count(e, "error"),
        (e, w) => format!("{} and {}", count(e, "error"), count(w, "warning")),
    };
    let code = if errors > 0 { &ERRORS_OMITTED } else { &WARNINGS_OMITTED };
    let span = rest.first().map_or_else(|| first.primary.span, |d| d.primary.span);
    Diag::new(code, &first.file, span, format!("and {what} in this file"), "the first one not shown")
        .with_help(format!("{shown} diagnostics of this file are shown; fix them and check again to see the rest"))
}

/// `1 file`, `2 files`: a count and its noun as every message prints them.
pub fn plural(count: usize, noun: &str) -> String {
    if count == 1 {
        format!("{count} {noun}")
    } else {
        format!("{count} {noun}s")
    }
}

/// [`plural`] with thousands separators: `1 member`, `10,000 rules`.
pub fn counted(n: u64, noun: &str) -> String {
    if n == 1 {
        format!("1 {noun}")
    } else {
        format!("{} {noun}s", thousands(n))
    }
}

/// A whole number with thousands separators, as messages print counts: `12,345`.
pub fn thousands(n: u64) -> String {
    let digits = n.to_string();
    let mut out = String::new();
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i).is_multiple_of(3) {
            out.push(',');
        }
        out.push(c);
    }
    out
}

/// Sorts diagnostics deterministically and drops exact duplicates (same key, so adjacent).
pub fn sort_and_dedup(diags: &mut Vec<Diag>) {
    diags.sort_by(|a, b| a.sort_key().cmp(&b.sort_key()));
    diags.dedup_by(|a, b| a.sort_key() == b.sort_key());
}

/// The closest candidate to `name` for a "did you mean" help line, if one is close enough.
pub fn did_you_mean<'a>(name: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let mut best: Option<(f64, &'a str)> = None;
    for candidate in candidates {
        let score = strsim::jaro_winkler(name, candidate);
        // Ties go to the alphabetically first candidate so the help line is deterministic.
        let better = match best {
            None => true,
            Some((best_score, best_name)) => score > best_score || (score == best_score && candidate < best_name),
        };
        if better {
            best = Some((score, candidate));
        }
    }
    best.filter(|(score, _)| *score >= 0.8).map(|(_, name)| name)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cap_keeps_the_first_of_each_file_and_counts_the_rest() {
        let a = SourceFile::new("a.irs", "x");
        let b = SourceFile::new("b.irs", "x");
        let warning = |file: &Arc<SourceFile>| Diag::new(&WARNINGS_OMITTED, file, Span::new(0, 1), "m", "l");
        let mut diags: Vec<Diag> = (0..SHOWN_PER_FILE + 12_345).map(|_| warning(&a)).collect();
        diags.push(warning(&b));
        let shown = cap(&diags);
        assert_eq!(shown.len(), SHOWN_PER_FILE + 2);
        let closing = &shown[SHOWN_PER_FILE];
        assert_eq!(closing.code.code, "W0409", "only warnings were left out");
        assert_eq!(closing.message, "and 12,345 more warnings in this file");
        assert_eq!(shown[SHOWN_PER_FILE + 1].file.path, "b.irs");
        assert!(matches!(cap(&diags[..3]), std::borrow::Cow::Borrowed(_)));
        assert_eq!(thousands(1_234_567), "1,234,567");
        assert_eq!(thousands(12), "12");
        assert_eq!(counted(1, "member"), "1 member");
        assert_eq!(counted(1000, "rule"), "1,000 rules");
        assert_eq!(plural(1, "step"), "1 step");
        assert_eq!(plural(1000, "step"), "1000 steps");
    }
}
