//! Layout: puts the printed blocks together with blank lines and the source's comments.
//!
//! Each comment is attached to one printed line by byte offset. A comment on a line of its own
//! goes before the line whose source range contains it, or else before the nearest line that
//! starts after it; a trailing comment goes at the end of the line whose range contains it, or
//! else of the last line that ends before it. Comments after everything go at the end.

use super::printer::Block;
use super::trivia::{has_blank_line, tighten, Comment};
use crate::source::Span;

/// Where the comments attached to one line go.
#[derive(Default)]
struct Attached<'c> {
    before: Vec<&'c Comment>,
    after: Vec<&'c Comment>,
}

/// The text of `source` between two offsets, or `""` when they do not describe a valid range.
fn gap(source: &str, start: usize, end: usize) -> &str {
    if start > end {
        return "";
    }
    source.get(start..end).unwrap_or("")
}

/// Joins the blocks into the final text, every comment kept.
pub fn assemble(blocks: &[Block], comments: &[Comment], source: &str) -> String {
    // Spans as the parser reports them may run on over trailing blanks and comments; attaching
    // by position needs them to end at their last token.
    let spans: Vec<Vec<Span>> =
        blocks.iter().map(|b| b.lines.iter().map(|l| tighten(source, comments, l.span)).collect()).collect();
    let flat: Vec<Span> = spans.iter().flatten().copied().collect();
    let mut attached: Vec<Attached> = flat.iter().map(|_| Attached::default()).collect();
    let mut at_end: Vec<&Comment> = Vec::new();

    let index = LineIndex::new(&flat);
    for comment in comments {
        let at = comment.start;
        let containing = index.containing(at);
        let (target, trailing) = if comment.trailing {
            match containing.or_else(|| index.last_ending_before(at)) {
                Some(line) => (Some(line), true),
                None => (index.first_starting_after(at), false),
            }
        } else {
            (containing.or_else(|| index.first_starting_after(at)), false)
        };
        match target.and_then(|line| attached.get_mut(line)) {
            Some(slot) if trailing => slot.after.push(comment),
            Some(slot) => slot.before.push(comment),
            None => at_end.push(comment),
        }
    }

    let mut out = String::new();
    let mut index = 0;
    let mut previous: Option<(&Block, &[Span])> = None;
    for (block, block_spans) in blocks.iter().zip(&spans) {
        if let Some((prev, prev_spans)) = previous {
            if !grouped(prev, prev_spans, block, block_spans, source) {
                out.push('\n');
            }
        }
        for (line, span) in block.lines.iter().zip(block_spans) {
            let slot = attached.get(index);
            index += 1;
            let indent = " ".repeat(line.indent);
            let (before, after) = match slot {
                Some(slot) => (slot.before.as_slice(), slot.after.as_slice()),
                None => (&[][..], &[][..]),
            };
            // A blank line the source had between an item's leading comments, or between them and
            // the item, is kept: it separates a section comment from what follows. Only blank
            // lines before the item count; those inside it (around comments written within the
            // item) are not part of the gap that decides grouping, and keeping them would make
            // the next run group the items differently.
            let keep_blanks = line.indent == 0;
            for (position, comment) in before.iter().enumerate() {
                out.push_str(&indent);
                out.push_str(&comment.text);
                out.push('\n');
                let next_start = before.get(position + 1).map_or(span.start, |c| c.start).min(span.start);
                if keep_blanks && comment.start < span.start && has_blank_line(gap(source, comment.end, next_start)) {
                    out.push('\n');
                }
            }
            // Only one comment fits at the end of a line; further trailing comments that landed
            // on the same line go on lines of their own just above it, where they stay on
            // reformatting.
            let (extra, last) = match after.split_last() {
                Some((last, extra)) => (extra, Some(last)),
                None => (&[][..], None),
            };
            for comment in extra {
                out.push_str(&indent);
                out.push_str(&comment.text);
                out.push('\n');
            }
            out.push_str(&indent);
            out.push_str(&line.text);
            if let Some(comment) = last {
                out.push_str("  ");
                out.push_str(&comment.text);
            }
            out.push('\n');
        }
        previous = Some((block, block_spans.as_slice()));
    }

    let mut last_end = flat.iter().map(|s| s.end).max().unwrap_or(0);
    for comment in at_end {
        if has_blank_line(gap(source, last_end, comment.start)) {
            out.push('\n');
        }
        out.push_str(&comment.text);
        out.push('\n');
        last_end = comment.end;
    }
    out
}

/// The printed lines' source ranges, sorted for the three lookups comment attachment needs.
struct LineIndex<'s> {
    spans: &'s [Span],
    /// `(start, line)` sorted: the first entry at or after a position is the nearest line after it.
    by_start: Vec<(usize, usize)>,
    /// `(end, line)` sorted: the last entry at or before a position is the last line before it.
    by_end: Vec<(usize, usize)>,
}

/// How many lines starting before a position are looked at to find one containing it. Printed
/// lines do not overlap, so the nearest one decides; the margin only guards odd parser spans.
const CONTAINING_WINDOW: usize = 8;

impl<'s> LineIndex<'s> {
    fn new(spans: &'s [Span]) -> LineIndex<'s> {
        let mut by_start: Vec<(usize, usize)> = spans.iter().enumerate().map(|(i, s)| (s.start, i)).collect();
        let mut by_end: Vec<(usize, usize)> = spans.iter().enumerate().map(|(i, s)| (s.end, i)).collect();
        by_start.sort_unstable();
        by_end.sort_unstable();
        LineIndex { spans, by_start, by_end }
    }

    /// The last line (in output order) whose range contains `at`.
    fn containing(&self, at: usize) -> Option<usize> {
        let before = self.by_start.partition_point(|&(start, _)| start <= at);
        let window = self.by_start.get(before.saturating_sub(CONTAINING_WINDOW)..before).unwrap_or(&[]);
        window
            .iter()
            .filter(|&&(_, line)| self.spans.get(line).is_some_and(|s| at < s.end))
            .map(|&(_, line)| line)
            .max()
    }

    /// The last line (in output order) among those ending latest at or before `at`.
    fn last_ending_before(&self, at: usize) -> Option<usize> {
        let count = self.by_end.partition_point(|&(end, _)| end <= at);
        count.checked_sub(1).and_then(|i| self.by_end.get(i)).map(|&(_, line)| line)
    }

    /// The first line (in output order) among those starting earliest at or after `at`.
    fn first_starting_after(&self, at: usize) -> Option<usize> {
        let first = self.by_start.partition_point(|&(start, _)| start < at);
        self.by_start.get(first).map(|&(_, line)| line)
    }
}

/// True when two consecutive blocks stay together without a blank line: both are one-line items
/// of the same kind and the source had no blank line between them.
fn grouped(prev: &Block, prev_spans: &[Span], next: &Block, next_spans: &[Span], source: &str) -> bool {
    let (Some(a), Some(b)) = (prev.group, next.group) else {
        return false;
    };
    if a != b {
        return false;
    }
    let end = prev_spans.iter().map(|s| s.end).max().unwrap_or(0);
    let start = next_spans.iter().map(|s| s.start).min().unwrap_or(0);
    !has_blank_line(gap(source, end, start))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fmt::printer::Line;
    use crate::fmt::trivia::comments;

    fn line(indent: usize, text: &str, start: usize, end: usize) -> Line {
        Line { indent, text: text.to_string(), span: Span { start, end } }
    }

    /// Lays out one block per `(group, lines)` for `source`, whose spans the lines point into.
    fn lay(source: &str, blocks: Vec<(Option<&'static str>, Vec<Line>)>) -> String {
        let blocks: Vec<Block> = blocks.into_iter().map(|(group, lines)| Block { group, lines }).collect();
        assemble(&blocks, &comments(source), source)
    }

    #[test]
    fn own_line_comment_goes_before_the_next_line() {
        let source = "type a\n# about b\ntype b\n";
        let out = lay(
            source,
            vec![(Some("type"), vec![line(0, "type a", 0, 6)]), (Some("type"), vec![line(0, "type b", 17, 23)])],
        );
        assert_eq!(out, "type a\n# about b\ntype b\n");
    }

    #[test]
    fn blank_line_in_the_gap_separates_groups() {
        let source = "type a\n\n\ntype b\n";
        let out = lay(
            source,
            vec![(Some("type"), vec![line(0, "type a", 0, 6)]), (Some("type"), vec![line(0, "type b", 9, 15)])],
        );
        assert_eq!(out, "type a\n\ntype b\n");
    }

    #[test]
    fn trailing_comment_stays_on_its_line() {
        let source = "action x()  # why\n  pre p()\n";
        let out = lay(source, vec![(None, vec![line(0, "action x()", 0, 10), line(2, "pre p()", 22, 27)])]);
        assert_eq!(out, "action x()  # why\n  pre p()\n");
    }

    #[test]
    fn comments_after_everything_go_at_the_end() {
        let source = "type a\n\n# one\n\n# two\n";
        let out = lay(source, vec![(Some("type"), vec![line(0, "type a", 0, 6)])]);
        assert_eq!(out, "type a\n\n# one\n\n# two\n");
    }

    #[test]
    fn spans_running_over_trailing_comments_are_tightened() {
        // The first line's span reaches into the next item, as a parser's may.
        let source = "type a  # mine\n# next\ntype b\n";
        let out = lay(
            source,
            vec![(Some("type"), vec![line(0, "type a", 0, 22)]), (Some("type"), vec![line(0, "type b", 22, 28)])],
        );
        assert_eq!(out, "type a  # mine\n# next\ntype b\n");
    }
}
