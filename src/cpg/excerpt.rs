//! Dataset lines quoted in part: a report about a row shows the part of its line around the
//! error, not the whole line (rows are kilobytes long, and a broken file may hold a line of
//! megabytes, which a report would otherwise print whole, with its neighbours).
//!
//! [`shortened`] gives the diagnostics the human form draws: the same codes, messages, lines
//! and help, pointing into a copy of the file in which every line a report shows (the labelled
//! lines and one line of context either side, as the renderer draws them) is cut to at most
//! [`WIDTH`] bytes around its label, with `…` where text was cut, and other lines are empty.
//! Line numbers stay those of the file; a label on a cut line says how long the line is. The
//! JSON form keeps the original diagnostics, whose columns are the file's.

use std::collections::BTreeMap;
use std::sync::Arc;

use crate::diag::{Diag, Label};
use crate::source::{SourceFile, Span};

/// The most bytes of one line a report shows.
pub const WIDTH: usize = 160;

/// Lines of context the renderer draws before and after a labelled line.
const CONTEXT: usize = 1;

const ELLIPSIS: &str = "…";

/// The diagnostics with long lines cut (see the module documentation); diagnostics whose lines
/// are all short come back unchanged.
pub fn shortened(diags: &[Diag]) -> Vec<Diag> {
    let mut out = Vec::with_capacity(diags.len());
    let mut rest = diags;
    while let Some(first) = rest.first() {
        // Diagnostics come sorted by file, so each run of one file shares one copy.
        let run = rest.iter().take_while(|diag| Arc::ptr_eq(&diag.file, &first.file)).count().max(1);
        let (group, tail) = rest.split_at(run.min(rest.len()));
        out.extend(shorten_file(group));
        rest = tail;
    }
    out
}

/// One shown line of the copy: where it was in the file and where its window is in the copy.
struct Shown {
    /// The line's byte range in the file.
    start: usize,
    end: usize,
    /// The part kept, in the file's offsets.
    window: (usize, usize),
    /// Where the kept part starts in the copy (after a leading ellipsis).
    at: usize,
}

impl Shown {
    fn cut(&self) -> bool {
        self.window != (self.start, self.end)
    }

    /// A file offset on this line as an offset into the copy, clamped to the kept part.
    fn map(&self, offset: usize) -> usize {
        self.at + offset.clamp(self.window.0, self.window.1) - self.window.0
    }
}

fn shorten_file(diags: &[Diag]) -> Vec<Diag> {
    let Some(first) = diags.first() else { return Vec::new() };
    let text: &str = &first.file.text;
    let starts: Vec<usize> = std::iter::once(0).chain(text.match_indices('\n').map(|(i, _)| i + 1)).collect();
    let line_of = |offset: usize| starts.partition_point(|start| *start <= offset).saturating_sub(1);
    let bounds = |line: usize| {
        let start = starts.get(line).copied().unwrap_or(text.len());
        let end = starts.get(line + 1).map_or(text.len(), |next| next - 1);
        (start, end.max(start))
    };
    // Each labelled line with the first labelled offset on it, and the lines drawn around them.
    let mut focus: BTreeMap<usize, usize> = BTreeMap::new();
    for diag in diags {
        for label in std::iter::once(&diag.primary).chain(&diag.secondary) {
            let offset = label.span.start.min(text.len());
            let entry = focus.entry(line_of(offset)).or_insert(offset);
            *entry = (*entry).min(offset);
        }
    }
    let mut drawn: BTreeMap<usize, usize> = BTreeMap::new();
    for (&line, &offset) in &focus {
        for near in line.saturating_sub(CONTEXT)..=line + CONTEXT {
            if near < starts.len() {
                let (start, _) = bounds(near);
                drawn.entry(near).or_insert(if near == line { offset } else { start });
            }
        }
        drawn.insert(line, offset);
    }
    if drawn.keys().all(|&line| {
        let (start, end) = bounds(line);
        end - start <= WIDTH
    }) {
        return diags.to_vec();
    }
    let last = drawn.keys().next_back().copied().unwrap_or(0);
    let mut copy = String::new();
    let mut shown: BTreeMap<usize, Shown> = BTreeMap::new();
    for line in 0..=last {
        if let Some(&offset) = drawn.get(&line) {
            let (start, end) = bounds(line);
            let window = window(text, start, end, offset);
            if window.0 > start {
                copy.push_str(ELLIPSIS);
            }
            let at = copy.len();
            copy.push_str(text.get(window.0..window.1).unwrap_or_default());
            if window.1 < end {
                copy.push_str(ELLIPSIS);
            }
            shown.insert(line, Shown { start, end, window, at });
        }
        copy.push('\n');
    }
    let file = SourceFile::new(first.file.path.clone(), copy);
    let remap = |span: Span| -> (Span, Option<&Shown>) {
        match shown.get(&line_of(span.start.min(text.len()))) {
            Some(line) => {
                let start = line.map(span.start);
                let end = if span.end <= line.end { line.map(span.end) } else { line.map(line.end) };
                (Span::new(start, end.max(start)), Some(line))
            }
            None => (Span::new(0, 0), None),
        }
    };
    diags
        .iter()
        .map(|diag| {
            let (span, line) = remap(diag.primary.span);
            let mut text = diag.primary.text.clone();
            if let Some(line) = line.filter(|line| line.cut()) {
                text.to_mut().push_str(&format!(
                    " (line {} is {} bytes long; shown in part)",
                    line_of(line.start) + 1,
                    line.end - line.start
                ));
            }
            let secondary =
                diag.secondary.iter().map(|label| Label { span: remap(label.span).0, text: label.text.clone() });
            Diag {
                code: diag.code,
                message: diag.message.clone(),
                file: Arc::clone(&file),
                primary: Label { span, text },
                secondary: secondary.collect(),
                help: diag.help.clone(),
            }
        })
        .collect()
}

/// The part of the line `start..end` kept around `offset`: at most [`WIDTH`] bytes, a third of
/// them before the offset, on character boundaries.
fn window(text: &str, start: usize, end: usize, offset: usize) -> (usize, usize) {
    if end - start <= WIDTH {
        return (start, end);
    }
    let offset = offset.clamp(start, end);
    let mut from = offset.saturating_sub(WIDTH / 3).max(start);
    let mut to = (from + WIDTH).min(end);
    from = to.saturating_sub(WIDTH).max(start).min(from);
    while from > start && !text.is_char_boundary(from) {
        from -= 1;
    }
    while to > from && !text.is_char_boundary(to) {
        to -= 1;
    }
    (from, to)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cpg::codes;

    fn diag(file: &Arc<SourceFile>, at: usize) -> Diag {
        Diag::new(&codes::INVALID_ROW, file, Span::new(at, at + 5), "this line is not a dataset row", "here")
    }

    #[test]
    fn a_long_line_is_cut_around_the_label_and_says_how_long_it_was() {
        let long = format!("{{\"id\":\"x\",{}BROKEN{}", "a".repeat(1_000_000), "b".repeat(1_000_000));
        let text = format!("{{\"id\":\"short\"}}\n{long}\n{{\"id\":\"next\"}}\n");
        let file = SourceFile::new("d.jsonl", text.clone());
        let at = text.find("BROKEN").unwrap();
        let short = shortened(&[diag(&file, at)]);
        let copy: &str = &short[0].file.text;
        assert!(copy.len() < 3 * WIDTH, "{} bytes", copy.len());
        assert_eq!(short[0].file.slice(short[0].primary.span), "BROKE");
        assert_eq!(short[0].line_col().0, 2, "the line number is the file's");
        let line = copy.lines().nth(1).unwrap();
        assert!(line.starts_with(ELLIPSIS) && line.ends_with(ELLIPSIS), "{line}");
        assert_eq!(copy.lines().next().unwrap(), "{\"id\":\"short\"}", "short context lines are whole");
        assert!(
            short[0].primary.text.ends_with("(line 2 is 2000016 bytes long; shown in part)"),
            "{}",
            short[0].primary.text
        );
        assert_eq!(short[0].message, "this line is not a dataset row");
    }

    #[test]
    fn short_lines_come_back_unchanged_and_far_lines_are_empty() {
        let text = "{\"id\":\"a\"}\nbroken\n";
        let file = SourceFile::new("d.jsonl", text);
        let short = shortened(&[diag(&file, 11)]);
        assert!(Arc::ptr_eq(&short[0].file, &file));
        // A long line far from the label is not in the copy.
        let text = format!("{}\nok\nok\nbroken{}\n", "x".repeat(10_000), "y".repeat(10_000));
        let file = SourceFile::new("d.jsonl", text.clone());
        let short = shortened(&[diag(&file, text.find("broken").unwrap())]);
        let copy: Vec<&str> = short[0].file.text.lines().collect();
        assert_eq!(copy[0], "");
        assert_eq!(copy[2], "ok");
        assert!(copy[3].starts_with("broken") && copy[3].ends_with(ELLIPSIS) && copy[3].len() < WIDTH + 10);
    }

    #[test]
    fn windows_end_on_character_boundaries() {
        let text = "é".repeat(1_000);
        for offset in [0, 1, 2, 999, 1_000, 1_999, 2_000] {
            let (from, to) = window(&text, 0, text.len(), offset);
            assert!(text.is_char_boundary(from) && text.is_char_boundary(to) && to - from <= WIDTH);
        }
    }
}
