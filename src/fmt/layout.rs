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
    let spans: Vec<Vec<Span>> = blocks
        .iter()
        .map(|b| b.lines.iter().map(|l| tighten(source, comments, l.span)).collect())
        .collect();
    let flat: Vec<Span> = spans.iter().flatten().copied().collect();
    let mut attached: Vec<Attached> = flat.iter().map(|_| Attached::default()).collect();
    let mut at_end: Vec<&Comment> = Vec::new();

    for comment in comments {
        let at = comment.start;
        let containing = flat.iter().rposition(|s| s.start <= at && at < s.end);
        let (target, trailing) = if comment.trailing {
            match containing.or_else(|| last_ending_before(&flat, at)) {
                Some(index) => (Some(index), true),
                None => (first_starting_after(&flat, at), false),
            }
        } else {
            (containing.or_else(|| first_starting_after(&flat, at)), false)
        };
        match target.and_then(|index| attached.get_mut(index)) {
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
            // the item, is kept: it separates a section comment from what follows.
            let keep_blanks = line.indent == 0;
            for (position, comment) in before.iter().enumerate() {
                out.push_str(&indent);
                out.push_str(&comment.text);
                out.push('\n');
                let next_start = before.get(position + 1).map_or(span.start, |c| c.start);
                if keep_blanks && has_blank_line(gap(source, comment.end, next_start)) {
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

/// The last line (in output order) that ends at or before `at`.
fn last_ending_before(spans: &[Span], at: usize) -> Option<usize> {
    let mut best: Option<(usize, usize)> = None;
    for (index, span) in spans.iter().enumerate() {
        if span.end <= at && best.map_or(true, |(end, _)| span.end >= end) {
            best = Some((span.end, index));
        }
    }
    best.map(|(_, index)| index)
}

/// The first line (in output order) with the smallest start at or after `at`.
fn first_starting_after(spans: &[Span], at: usize) -> Option<usize> {
    let mut best: Option<(usize, usize)> = None;
    for (index, span) in spans.iter().enumerate() {
        if span.start >= at && best.map_or(true, |(start, _)| span.start < start) {
            best = Some((span.start, index));
        }
    }
    best.map(|(_, index)| index)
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
