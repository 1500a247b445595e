//! The trivia lexer: recovers the comments the parser skips, with byte offsets, for the formatter.
//!
//! The pest grammar treats comments as silent whitespace, so the AST has no trace of them. This
//! lexer scans the raw text a second time and knows just enough of the token structure to tell a
//! comment from a `#` inside a string literal.

use logos::Logos;

use crate::source::Span;

/// The lexical classes the trivia scan distinguishes; everything else is code.
#[derive(Logos, Debug, Clone, Copy, PartialEq, Eq)]
enum Trivia {
    #[regex(r"#[^\n]*")]
    Comment,
    /// A string literal, lexed only so that a `#` inside it is not taken for a comment. An
    /// unterminated string stops at the end of the line, like the parser's string rule.
    #[regex(r#""([^"\\\n]|\\[^\n])*"?"#)]
    Str,
    #[token("\n")]
    Newline,
    #[regex(r"[ \t\r\f]+")]
    Space,
    #[regex(r#"[^#"\n \t\r\f]+"#)]
    Code,
}

/// One comment of the source.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Comment {
    /// Byte offset of the `#`.
    pub start: usize,
    /// Byte offset just past the comment's last non-blank character.
    pub end: usize,
    /// The comment from `#` on, trailing blanks removed.
    pub text: String,
    /// True when code precedes the comment on its line (`pre a(x)  # why`).
    pub trailing: bool,
}

/// Every comment of `text`, in source order.
pub fn comments(text: &str) -> Vec<Comment> {
    let mut out = Vec::new();
    let mut code_on_line = false;
    let mut lexer = Trivia::lexer(text);
    while let Some(token) = lexer.next() {
        match token {
            Ok(Trivia::Comment) => {
                let span = lexer.span();
                let raw = lexer.slice();
                let trimmed = raw.trim_end();
                out.push(Comment {
                    start: span.start,
                    end: span.start + trimmed.len(),
                    text: trimmed.to_string(),
                    trailing: code_on_line,
                });
            }
            Ok(Trivia::Newline) => code_on_line = false,
            Ok(Trivia::Space) => {}
            Ok(Trivia::Str | Trivia::Code) | Err(()) => code_on_line = true,
        }
    }
    out
}

/// The comment texts of `text`, sorted: the multiset the soundness check compares.
pub fn comment_texts(text: &str) -> Vec<String> {
    let mut texts: Vec<String> = comments(text).into_iter().map(|c| c.text).collect();
    texts.sort();
    texts
}

/// Shrinks `span` so that it runs from its first to its last token, without the blanks and
/// comments around them that a parser's spans may include. `comments` must be in source order.
pub fn tighten(text: &str, comments: &[Comment], span: Span) -> Span {
    let mut start = span.start;
    let mut end = span.end.min(text.len());
    // Each round skips at least one comment or stops, so both loops end.
    loop {
        let Some(slice) = text.get(start..end) else {
            return span;
        };
        start = end - slice.trim_start().len();
        let index = comments.partition_point(|c| c.start < start);
        match comments.get(index) {
            Some(comment) if comment.start == start && comment.end <= end => start = comment.end,
            _ => break,
        }
    }
    loop {
        let Some(slice) = text.get(start..end) else {
            return span;
        };
        end = start + slice.trim_end().len();
        let index = comments.partition_point(|c| c.end < end);
        match comments.get(index) {
            Some(comment) if comment.end == end && comment.start >= start => end = comment.start,
            _ => break,
        }
    }
    Span { start, end }
}

/// True when a comment starts strictly inside `span`.
pub fn comment_inside(comments: &[Comment], span: Span) -> bool {
    let index = comments.partition_point(|c| c.start <= span.start);
    comments.get(index).is_some_and(|c| c.start < span.end)
}

/// True when `text` contains a blank line: two newlines with only blanks between them.
pub fn has_blank_line(text: &str) -> bool {
    let mut lines = text.split('\n');
    // The first and last pieces are the rests of the lines the gap starts and ends on, not lines
    // of their own, so only the pieces in between count.
    lines.next();
    let inner: Vec<&str> = lines.collect();
    let count = inner.len();
    inner.iter().take(count.saturating_sub(1)).any(|line| line.trim().is_empty())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(src: &str, expect: &[(&str, bool)]) {
        let got: Vec<(String, bool)> = comments(src).into_iter().map(|c| (c.text, c.trailing)).collect();
        let want: Vec<(String, bool)> = expect.iter().map(|(t, b)| (t.to_string(), *b)).collect();
        assert_eq!(got, want);
    }

    #[test]
    fn own_line_and_trailing_comments() {
        check("# a\ntype x  # b  \n  # c\n", &[("# a", false), ("# b", true), ("# c", false)]);
    }

    #[test]
    fn hash_inside_string_is_not_a_comment() {
        check("source hand dataset \"a # b\" # real\n", &[("# real", true)]);
        check("dataset \"a \\\" # b\"\n", &[]);
    }

    #[test]
    fn offsets_point_at_the_hash() {
        let found = comments("ab # c \n");
        let offsets: Vec<(usize, usize)> = found.iter().map(|c| (c.start, c.end)).collect();
        assert_eq!(offsets, vec![(3, 6)]);
    }

    #[test]
    fn spans_are_tightened_to_their_last_token() {
        let text = "param n in 1..3  # how many\n\n# the objects\nobject";
        let found = comments(text);
        let tight = tighten(text, &found, Span { start: 11, end: 43 });
        assert_eq!(text.get(tight.start..tight.end), Some("1..3"));
        assert!(!comment_inside(&found, tight));
        assert!(comment_inside(&found, Span { start: 11, end: 43 }));
        let text = "# a\n\n  rules r for d";
        let tight = tighten(text, &comments(text), Span { start: 0, end: text.len() });
        assert_eq!(text.get(tight.start..tight.end), Some("rules r for d"));
    }

    #[test]
    fn blank_lines_are_detected_between_newlines_only() {
        assert!(has_blank_line("x\n\ny"));
        assert!(has_blank_line("x\n  \t\ny"));
        assert!(!has_blank_line("x\ny"));
        assert!(!has_blank_line("x\n# c\ny"));
        assert!(!has_blank_line("  "));
        assert!(has_blank_line(")\n\n# c\n"));
    }
}
