//! Layout: puts the printed blocks together with blank lines and the source's comments.
//!
//! Each comment is attached to one printed line by byte offset. A comment on a line of its own
//! goes before the line whose source range contains it, or else before the nearest line that
//! starts after it; a trailing comment goes at the end of the line whose range contains it, or
//! else of the last line that ends before it. Comments after everything go at the end.

use super::printer::{Block, Line};
use super::trivia::{has_blank_line, Comment};

/// Where the comments attached to one line go.
#[derive(Default)]
struct Attached {
    before: Vec<String>,
    after: Vec<String>,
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
    let lines: Vec<&Line> = blocks.iter().flat_map(|b| b.lines.iter()).collect();
    let mut attached: Vec<Attached> = lines.iter().map(|_| Attached::default()).collect();
    let mut at_end: Vec<&Comment> = Vec::new();

    for comment in comments {
        let at = comment.start;
        let containing = lines.iter().rposition(|l| l.span.start <= at && at < l.span.end);
        let (target, trailing) = if comment.trailing {
            match containing.or_else(|| last_ending_before(&lines, at)) {
                Some(index) => (Some(index), true),
                None => (first_starting_after(&lines, at), false),
            }
        } else {
            (containing.or_else(|| first_starting_after(&lines, at)), false)
        };
        match target.and_then(|index| attached.get_mut(index)) {
            Some(slot) if trailing => slot.after.push(comment.text.clone()),
            Some(slot) => slot.before.push(comment.text.clone()),
            None => at_end.push(comment),
        }
    }

    let mut out = String::new();
    let mut index = 0;
    let mut previous: Option<&Block> = None;
    for block in blocks {
        if let Some(prev) = previous {
            if !grouped(prev, block, source) {
                out.push('\n');
            }
        }
        for line in &block.lines {
            let slot = attached.get(index);
            index += 1;
            let indent = " ".repeat(line.indent);
            let (before, after) = match slot {
                Some(slot) => (slot.before.as_slice(), slot.after.as_slice()),
                None => (&[][..], &[][..]),
            };
            // Only one comment fits at the end of a line; further trailing comments that landed
            // on the same line go on lines of their own just above it, where they stay on
            // reformatting.
            let (extra, last) = match after.split_last() {
                Some((last, extra)) => (extra, Some(last)),
                None => (&[][..], None),
            };
            for text in before.iter().chain(extra) {
                out.push_str(&indent);
                out.push_str(text);
                out.push('\n');
            }
            out.push_str(&indent);
            out.push_str(&line.text);
            if let Some(text) = last {
                out.push_str("  ");
                out.push_str(text);
            }
            out.push('\n');
        }
        previous = Some(block);
    }

    if let Some(first) = at_end.first() {
        let last_end = lines.iter().map(|l| l.span.end).max().unwrap_or(0);
        if has_blank_line(gap(source, last_end, first.start)) {
            out.push('\n');
        }
        for comment in at_end {
            out.push_str(&comment.text);
            out.push('\n');
        }
    }
    out
}

/// The last line (in output order) that ends at or before `at`.
fn last_ending_before(lines: &[&Line], at: usize) -> Option<usize> {
    let mut best: Option<(usize, usize)> = None;
    for (index, line) in lines.iter().enumerate() {
        if line.span.end <= at && best.map_or(true, |(end, _)| line.span.end >= end) {
            best = Some((line.span.end, index));
        }
    }
    best.map(|(_, index)| index)
}

/// The first line (in output order) with the smallest start at or after `at`.
fn first_starting_after(lines: &[&Line], at: usize) -> Option<usize> {
    let mut best: Option<(usize, usize)> = None;
    for (index, line) in lines.iter().enumerate() {
        if line.span.start >= at && best.map_or(true, |(start, _)| line.span.start < start) {
            best = Some((line.span.start, index));
        }
    }
    best.map(|(_, index)| index)
}

/// True when two consecutive blocks stay together without a blank line: both are one-line items
/// of the same kind and the source had no blank line between them.
fn grouped(prev: &Block, next: &Block, source: &str) -> bool {
    let (Some(a), Some(b)) = (prev.group, next.group) else {
        return false;
    };
    if a != b {
        return false;
    }
    let end = prev.lines.iter().map(|l| l.span.end).max().unwrap_or(0);
    let start = next.lines.iter().map(|l| l.span.start).min().unwrap_or(0);
    !has_blank_line(gap(source, end, start))
}
