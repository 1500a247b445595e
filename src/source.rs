//! Source files and byte spans: what every later stage points back into.

use std::sync::Arc;

/// A half-open byte range `start..end` into one source file.
///
/// INVARIANT: two spans always compare equal. Every AST node carries a span, and the formatter's
/// soundness check and the round-trip tests compare ASTs with `==`; making spans invisible to
/// equality lets those comparisons stay plain derived `PartialEq` instead of a hand-written walk.
/// `Hash` agrees (it hashes nothing) and there is deliberately no `Ord`: code that orders by
/// position compares `start`/`end` explicitly.
#[derive(Clone, Copy, Debug, Default, Eq)]
pub struct Span {
    pub start: usize,
    pub end: usize,
}

impl PartialEq for Span {
    fn eq(&self, _other: &Self) -> bool {
        true
    }
}

impl std::hash::Hash for Span {
    fn hash<H: std::hash::Hasher>(&self, _state: &mut H) {}
}

impl Span {
    /// Creates the span `start..end`, swapping the bounds if they are reversed.
    pub fn new(start: usize, end: usize) -> Self {
        if start <= end {
            Span { start, end }
        } else {
            Span { start: end, end: start }
        }
    }

    /// The smallest span covering both `self` and `other`.
    pub fn join(self, other: Span) -> Span {
        Span::new(self.start.min(other.start), self.end.max(other.end))
    }

    /// The length in bytes.
    pub fn len(self) -> usize {
        self.end - self.start
    }

    /// True for an empty span (a position rather than a range).
    pub fn is_empty(self) -> bool {
        self.start == self.end
    }

    /// The same range shifted right by `offset` bytes (used when a chunk is parsed on its own).
    pub fn shifted(self, offset: usize) -> Span {
        Span::new(self.start + offset, self.end + offset)
    }
}

impl From<Span> for miette::SourceSpan {
    fn from(span: Span) -> Self {
        miette::SourceSpan::new(span.start.into(), span.len())
    }
}

/// One file's name and text, shared by every diagnostic that points into it.
#[derive(Clone, Debug)]
pub struct SourceFile {
    /// The path as the user gave it (or a pseudo-path such as `<stdin>` or `<embedded>/...`).
    pub path: String,
    pub text: Arc<str>,
    /// The byte offset of every line start, built on first use: without it every `line_col`
    /// scans the text from the start, which made 30,000 diagnostics on a 1 MB file take a minute.
    line_starts: std::sync::OnceLock<Vec<usize>>,
}

impl SourceFile {
    /// Wraps text that did not come from disk (tests, embedded defaults, stdin).
    pub fn new(path: impl Into<String>, text: impl Into<Arc<str>>) -> Arc<SourceFile> {
        Arc::new(SourceFile { path: path.into(), text: text.into(), line_starts: std::sync::OnceLock::new() })
    }

    /// The 1-based line and column (in characters) of a byte offset, clamped to the text.
    pub fn line_col(&self, offset: usize) -> (usize, usize) {
        let mut offset = offset.min(self.text.len());
        while !self.text.is_char_boundary(offset) {
            offset -= 1;
        }
        let starts = self
            .line_starts
            .get_or_init(|| std::iter::once(0).chain(self.text.match_indices('\n').map(|(i, _)| i + 1)).collect());
        // The number of line starts at or before `offset` is the 1-based line number.
        let line = starts.partition_point(|start| *start <= offset).max(1);
        let line_start = starts.get(line - 1).copied().unwrap_or(0);
        let column = self.text.get(line_start..offset).map_or(0, |s| s.chars().count()) + 1;
        (line, column)
    }

    /// The text under a span, or `""` if the span does not fall on character boundaries.
    pub fn slice(&self, span: Span) -> &str {
        self.text.get(span.start..span.end).unwrap_or("")
    }
}

/// The kind of a source file, from its extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum FileKind {
    /// `*.irsd`: a planning domain.
    Domain,
    /// `*.irsp`: a problem (possibly a scenario family) with its scene.
    Problem,
    /// `*.irs`: a rule set deciding when to use auxiliary objects.
    Rules,
}

impl FileKind {
    /// The kind a path's extension names, if any.
    pub fn from_path(path: &str) -> Option<FileKind> {
        let ext = std::path::Path::new(path).extension()?.to_str()?;
        match ext {
            "irsd" => Some(FileKind::Domain),
            "irsp" => Some(FileKind::Problem),
            "irs" => Some(FileKind::Rules),
            _ => None,
        }
    }
}
