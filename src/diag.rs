//! Diagnostics: the one currency every stage reports problems in.
//!
//! A [`Diag`] names a registered [`Code`] (stable code, kebab-case name, doc entry), a file, a
//! primary labelled span, optional secondary labels and a help line. Stages build them with the
//! constructors in their own `err.rs`/lint files; the CLI renders them with miette (human) or as
//! JSON ([`render`]). Message style follows Cedar's guide: lowercase, no trailing period, user
//! identifiers in backticks, the explanation in `help`, the location in labels.

pub mod render;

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
    pub text: String,
}

/// One reported problem.
#[derive(Clone, Debug)]
pub struct Diag {
    pub code: &'static Code,
    pub message: String,
    pub file: Arc<SourceFile>,
    pub primary: Label,
    pub secondary: Vec<Label>,
    pub help: Option<String>,
}

impl Diag {
    /// Creates a diagnostic of `code` at `span` with a message and the primary label's text.
    pub fn new(
        code: &'static Code,
        file: &Arc<SourceFile>,
        span: Span,
        message: impl Into<String>,
        label: impl Into<String>,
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
    pub fn with_help(mut self, help: impl Into<String>) -> Diag {
        self.help = Some(help.into());
        self
    }

    /// Adds a secondary label (context such as the enclosing action or rule).
    pub fn with_label(mut self, span: Span, text: impl Into<String>) -> Diag {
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
