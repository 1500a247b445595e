//! A light tokenizer run before pest: item splitting, lexical errors and the nesting guard.
//!
//! pest would report a bad number or an unterminated string as a generic "expected ..." error,
//! and it recurses once per nesting level, so deeply nested input could exhaust the stack. This
//! scanner finds those cases first, with precise spans and dedicated codes, and it finds where
//! each top-level item starts (docs/reference/lexical.md, "Items and recovery").

use crate::source::{FileKind, Span};

/// How deeply brackets, negations, quantifiers and unary minus may nest in one item.
///
/// The bound keeps pest's recursive descent, the AST conversion and every later recursive walk
/// of the AST well inside a 2 MiB thread stack (the default for test threads).
pub const MAX_NESTING: usize = 100;

/// What the scanner found wrong in a chunk: the first lexical problem, if any.
#[derive(Clone, Debug, PartialEq)]
pub enum LexError {
    /// A string literal without its closing quote on the same line.
    UnterminatedString(Span),
    /// A malformed number such as `1.2.3` or `2x`.
    InvalidNumber(Span),
    /// `n-1`: a minus sign directly between two operands; the span covers `n-1`.
    UnspacedMinus(Span),
    /// Nesting beyond [`MAX_NESTING`]; the span is the token that went one level too deep.
    TooDeep(Span),
    /// A character outside strings and comments that no token can contain: a non-ASCII
    /// character or an ASCII control character other than tab, newline and carriage return.
    InvalidCharacter(Span),
}

/// The kinds of token the scanner distinguishes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Tok {
    Word,
    Number,
    BadNumber,
    Str,
    BadStr,
    Punct,
    Other,
}

/// One token: its kind and byte range.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Token {
    pub kind: Tok,
    pub start: usize,
    pub end: usize,
}

/// A scanner over `text` starting at byte `pos`; yields tokens, skipping whitespace and comments.
pub struct Lexer<'a> {
    text: &'a str,
    bytes: &'a [u8],
    pos: usize,
    /// The previous token ended a value (`x`, `1`, `)`), so a following `.` starts a field access.
    prev_value_end: bool,
    /// The previous token was a `.` after a value: digits that follow are a field number.
    field_dot: bool,
}

impl<'a> Lexer<'a> {
    pub fn new(text: &'a str, pos: usize) -> Lexer<'a> {
        Lexer { text, bytes: text.as_bytes(), pos, prev_value_end: false, field_dot: false }
    }

    fn byte(&self, at: usize) -> Option<u8> {
        self.bytes.get(at).copied()
    }

    fn skip_trivia(&mut self) {
        while let Some(b) = self.byte(self.pos) {
            match b {
                b' ' | b'\t' | b'\r' | b'\n' => self.pos += 1,
                b'#' => {
                    self.pos = self
                        .text
                        .get(self.pos..)
                        .and_then(|rest| rest.find('\n'))
                        .map_or(self.bytes.len(), |i| self.pos + i);
                }
                _ => break,
            }
        }
    }

    fn eat_while(&mut self, pred: impl Fn(u8) -> bool) {
        while self.byte(self.pos).is_some_and(&pred) {
            self.pos += 1;
        }
    }

    fn is_digit_at(&self, at: usize) -> bool {
        self.byte(at).is_some_and(|b| b.is_ascii_digit())
    }

    fn number(&mut self) -> Tok {
        self.eat_while(|b| b.is_ascii_digit());
        if self.byte(self.pos) == Some(b'.') && self.is_digit_at(self.pos + 1) {
            self.pos += 1;
            self.eat_while(|b| b.is_ascii_digit());
        }
        if matches!(self.byte(self.pos), Some(b'e' | b'E')) {
            let after_sign =
                if matches!(self.byte(self.pos + 1), Some(b'+' | b'-')) { self.pos + 2 } else { self.pos + 1 };
            if self.is_digit_at(after_sign) {
                self.pos = after_sign;
                self.eat_while(|b| b.is_ascii_digit());
            }
        }
        let mut bad = false;
        loop {
            match self.byte(self.pos) {
                Some(b'.') if self.is_digit_at(self.pos + 1) => {
                    bad = true;
                    self.pos += 1;
                }
                Some(b) if b.is_ascii_alphanumeric() || b == b'_' => {
                    bad = true;
                    self.pos += 1;
                }
                _ => break,
            }
        }
        if bad {
            Tok::BadNumber
        } else {
            Tok::Number
        }
    }

    fn string(&mut self) -> Tok {
        self.pos += 1;
        loop {
            match self.byte(self.pos) {
                None | Some(b'\n') => return Tok::BadStr,
                Some(b'"') => {
                    self.pos += 1;
                    return Tok::Str;
                }
                Some(b'\\') if matches!(self.byte(self.pos + 1), Some(b'"' | b'\\')) => self.pos += 2,
                Some(_) => self.pos += 1,
            }
        }
    }
}

impl Iterator for Lexer<'_> {
    type Item = Token;

    fn next(&mut self) -> Option<Token> {
        self.skip_trivia();
        let start = self.pos;
        let first = self.byte(start)?;
        let field_dot = std::mem::take(&mut self.field_dot);
        let kind = if is_ident_start(first) {
            self.pos = word_end(self.bytes, start);
            Tok::Word
        } else if first.is_ascii_digit() && field_dot {
            self.eat_while(|b| b.is_ascii_digit());
            Tok::Number
        } else if first.is_ascii_digit() || (first == b'.' && self.is_digit_at(start + 1) && !self.prev_value_end) {
            self.number()
        } else if first == b'"' {
            self.string()
        } else if first.is_ascii() && !first.is_ascii_control() {
            let two = self.bytes.get(start..start + 2);
            self.pos += match two {
                Some(b"..") | Some(b"!=") | Some(b"<=") | Some(b">=") => 2,
                _ => 1,
            };
            if first == b'.' && self.pos == start + 1 && self.prev_value_end {
                self.field_dot = true;
            }
            Tok::Punct
        } else {
            let width = self.text.get(start..).and_then(|rest| rest.chars().next()).map_or(1, char::len_utf8);
            self.pos += width;
            Tok::Other
        };
        self.prev_value_end = match kind {
            Tok::Word | Tok::Number => true,
            Tok::Punct => matches!(first, b')' | b']' | b'}'),
            _ => false,
        };
        Some(Token { kind, start, end: self.pos })
    }
}

pub fn is_ident_start(b: u8) -> bool {
    b.is_ascii_alphabetic() || b == b'_'
}

pub fn is_ident_char(b: u8) -> bool {
    b.is_ascii_alphanumeric() || b == b'_'
}

/// The end of the identifier starting at `start`, hyphenated parts included.
pub fn word_end(bytes: &[u8], start: usize) -> usize {
    let mut pos = start;
    while bytes.get(pos).copied().is_some_and(is_ident_char) {
        pos += 1;
    }
    while bytes.get(pos) == Some(&b'-') && bytes.get(pos + 1).is_some_and(u8::is_ascii_alphabetic) {
        pos += 1;
        while bytes.get(pos).copied().is_some_and(is_ident_char) {
            pos += 1;
        }
    }
    pos
}

/// Per bracket level: prefix operators (`not`, unary `-`) still open, quantifiers seen, and
/// binary or postfix operators in the current expression.
#[derive(Default)]
struct Level {
    prefixes: usize,
    quants: usize,
    ops: usize,
}

/// Scans a chunk for the first lexical problem; spans are relative to `text`.
///
/// The nesting measure is an upper bound on the depth of the parse tree and of the AST: every
/// open bracket, plus every `not`, `forall`, `exists` and unary `-` inside the open brackets, plus
/// the binary (`+ - * /`) and postfix (`.0`, `[i]`) operators of each open expression, which the
/// grammar matches in a loop but which build left-nested trees. A prefix operator's operand ends
/// at the next `and`, `or`, `,` or binary operator of its level, so those reset the level's
/// prefix count, unless a quantifier at that level could still be open: its `where` filter may
/// contain `and` while its body is still to come. An expression ends at `,`, which resets the
/// operator count.
pub fn check(text: &str) -> Option<LexError> {
    let bytes = text.as_bytes();
    let mut levels: Vec<Level> = vec![Level::default()];
    let mut depth = 0usize;
    let mut prev: Option<Token> = None;
    for token in Lexer::new(text, 0) {
        let span = Span::new(token.start, token.end);
        match token.kind {
            Tok::BadStr => return Some(LexError::UnterminatedString(span)),
            Tok::BadNumber => return Some(LexError::InvalidNumber(span)),
            Tok::Word => match text.get(token.start..token.end) {
                Some("not") => {
                    depth += 1;
                    if let Some(level) = levels.last_mut() {
                        level.prefixes += 1;
                    }
                }
                Some("forall" | "exists") => {
                    depth += 1;
                    if let Some(level) = levels.last_mut() {
                        level.quants += 1;
                    }
                }
                Some("and" | "or") => reset(&mut levels, &mut depth),
                _ => {}
            },
            Tok::Punct => match bytes.get(token.start).copied() {
                Some(b'(' | b'[' | b'{') => {
                    if bytes.get(token.start) == Some(&b'[') && prev.is_some_and(|p| is_value_end(text, p)) {
                        operator(&mut levels, &mut depth);
                    }
                    depth += 1;
                    levels.push(Level::default());
                }
                Some(b')' | b']' | b'}') if levels.len() > 1 => {
                    if let Some(level) = levels.pop() {
                        depth = depth.saturating_sub(1 + level.prefixes + level.quants + level.ops);
                    }
                }
                Some(b',') => {
                    reset(&mut levels, &mut depth);
                    if let Some(level) = levels.last_mut() {
                        depth = depth.saturating_sub(level.ops);
                        level.ops = 0;
                    }
                }
                Some(b'+' | b'*' | b'/') => {
                    reset(&mut levels, &mut depth);
                    operator(&mut levels, &mut depth);
                }
                Some(b'.') if token.end == token.start + 1 && prev.is_some_and(|p| is_value_end(text, p)) => {
                    operator(&mut levels, &mut depth);
                }
                Some(b'-') => {
                    let after_value = prev.is_some_and(|p| is_value_end(text, p));
                    let next = bytes.get(token.end).copied();
                    if after_value {
                        let tight = prev.is_some_and(|p| p.end == token.start)
                            && next.is_some_and(|b| b.is_ascii_alphanumeric() || b == b'_' || b == b'.' || b == b'(');
                        if tight {
                            let left = prev.map_or(token.start, |p| p.start);
                            let right = Lexer::new(text, token.end).next().map_or(token.end, |t| t.end);
                            return Some(LexError::UnspacedMinus(Span::new(left, right)));
                        }
                        reset(&mut levels, &mut depth);
                        operator(&mut levels, &mut depth);
                    } else if !next.is_some_and(|b| b.is_ascii_digit() || b == b'.') {
                        depth += 1;
                        if let Some(level) = levels.last_mut() {
                            level.prefixes += 1;
                        }
                    }
                }
                _ => {}
            },
            Tok::Other => return Some(LexError::InvalidCharacter(span)),
            Tok::Number | Tok::Str => {}
        }
        if depth > MAX_NESTING {
            return Some(LexError::TooDeep(span));
        }
        prev = Some(token);
    }
    None
}

fn operator(levels: &mut [Level], depth: &mut usize) {
    if let Some(level) = levels.last_mut() {
        level.ops += 1;
        *depth += 1;
    }
}

fn reset(levels: &mut [Level], depth: &mut usize) {
    if let Some(level) = levels.last_mut() {
        if level.quants == 0 {
            *depth = depth.saturating_sub(level.prefixes);
            level.prefixes = 0;
        }
    }
}

fn is_value_end(text: &str, token: Token) -> bool {
    match token.kind {
        Tok::Number => true,
        Tok::Word => !matches!(
            text.get(token.start..token.end),
            Some("and" | "or" | "not" | "where" | "in" | "for" | "at" | "yaw" | "on" | "rpy" | "axis")
        ),
        Tok::Punct => matches!(text.as_bytes().get(token.start), Some(b')' | b']' | b'}')),
        _ => false,
    }
}

/// The token starting at or after `pos`, if any.
pub fn token_at(text: &str, pos: usize) -> Option<Token> {
    Lexer::new(text, pos).next()
}

/// The end of the last token that ends at or before `pos` (0 if there is none).
pub fn last_token_end(text: &str, pos: usize) -> usize {
    Lexer::new(text, 0).take_while(|t| t.end <= pos).last().map_or(0, |t| t.end)
}

/// One top-level item: its byte range and the keyword that starts it.
#[derive(Clone, Debug, PartialEq)]
pub struct Chunk {
    pub start: usize,
    pub end: usize,
    pub keyword: &'static str,
    /// Set when the keyword belongs to another language's items (e.g. `rule` in a domain file).
    pub foreign: Option<FileKind>,
}

/// The item keywords of each language.
pub fn item_keywords(kind: FileKind) -> &'static [&'static str] {
    match kind {
        FileKind::Domain => &["type", "constant", "predicate", "action", "auxiliary"],
        FileKind::Problem => &["param", "object", "init", "goal", "body", "robot", "alias", "abstract"],
        FileKind::Rules => &["rule"],
    }
}

const ALL_KINDS: [FileKind; 3] = [FileKind::Domain, FileKind::Problem, FileKind::Rules];

/// Splits a file into its header (`0..header_end`) and items.
///
/// An item starts at a line whose first token is an item keyword not directly followed by `(`.
/// A keyword of another language also starts an item (so it can be reported and skipped), but
/// only at column 0 and never for `init`/`goal`, which are qualifiers in conditions too.
pub fn split_items(text: &str, kind: FileKind) -> (usize, Vec<Chunk>) {
    let bytes = text.as_bytes();
    let own = item_keywords(kind);
    let mut chunks: Vec<Chunk> = Vec::new();
    let mut line_start = 0usize;
    while line_start < bytes.len() {
        let line_end = text.get(line_start..).and_then(|rest| rest.find('\n')).map_or(bytes.len(), |i| line_start + i);
        let mut pos = line_start;
        while matches!(bytes.get(pos), Some(b' ' | b'\t')) {
            pos += 1;
        }
        if bytes.get(pos).copied().is_some_and(is_ident_start) {
            let end = word_end(bytes, pos);
            let mut after = end;
            while matches!(bytes.get(after), Some(b' ' | b'\t')) {
                after += 1;
            }
            let word = text.get(pos..end).unwrap_or("");
            if bytes.get(after) != Some(&b'(') {
                let found = own.iter().find(|k| **k == word).map(|k| (*k, None)).or_else(|| {
                    if pos != line_start || word == "init" || word == "goal" {
                        return None;
                    }
                    ALL_KINDS.iter().filter(|other| **other != kind).find_map(|other| {
                        item_keywords(*other).iter().find(|k| **k == word).map(|k| (*k, Some(*other)))
                    })
                });
                if let Some((keyword, foreign)) = found {
                    if let Some(last) = chunks.last_mut() {
                        last.end = pos;
                    }
                    chunks.push(Chunk { start: pos, end: bytes.len(), keyword, foreign });
                }
            }
        }
        line_start = line_end + 1;
    }
    let header_end = chunks.first().map_or(bytes.len(), |c| c.start);
    (header_end, chunks)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kinds(text: &str) -> Vec<(Tok, &str)> {
        Lexer::new(text, 0).map(|t| (t.kind, text.get(t.start..t.end).unwrap_or("?"))).collect()
    }

    #[test]
    fn lexes_numbers_fields_and_ranges() {
        assert_eq!(
            kinds("t.0.1 1..5, .6 1.2.3 2x 1e-5 \"a\\\"b\" # c"),
            vec![
                (Tok::Word, "t"),
                (Tok::Punct, "."),
                (Tok::Number, "0"),
                (Tok::Punct, "."),
                (Tok::Number, "1"),
                (Tok::Number, "1"),
                (Tok::Punct, ".."),
                (Tok::Number, "5"),
                (Tok::Punct, ","),
                (Tok::Number, ".6"),
                (Tok::BadNumber, "1.2.3"),
                (Tok::BadNumber, "2x"),
                (Tok::Number, "1e-5"),
                (Tok::Str, "\"a\\\"b\""),
            ]
        );
    }

    #[test]
    fn finds_lexical_errors() {
        assert_eq!(check("x = \"abc\n"), Some(LexError::UnterminatedString(Span::new(4, 8))));
        assert_eq!(check("at (1.2.3)"), Some(LexError::InvalidNumber(Span::new(4, 9))));
        assert_eq!(check("for i in 0..n-1"), Some(LexError::UnspacedMinus(Span::new(12, 15))));
        assert_eq!(check("for i in 0..n - 1, -x, (-0.5)"), None);
        assert_eq!(check("rest-on(a, b)"), None);
        assert_eq!(check("on(café)"), Some(LexError::InvalidCharacter(Span::new(6, 8))));
        assert_eq!(check("a\x0bb"), Some(LexError::InvalidCharacter(Span::new(1, 2))));
        assert_eq!(check("\"café\" # é"), None);
    }

    #[test]
    fn bounds_nesting() {
        let deep = "(".repeat(MAX_NESTING + 1);
        assert!(matches!(check(&deep), Some(LexError::TooDeep(_))));
        assert_eq!(check(&"(".repeat(MAX_NESTING)), None);
        let nots = "not ".repeat(MAX_NESTING + 1);
        assert!(matches!(check(&nots), Some(LexError::TooDeep(_))));
        let flat = "not a() and ".repeat(1000);
        assert_eq!(check(&flat), None);
        let quants = "forall x: t where a() and b(): ".repeat(MAX_NESTING + 1);
        assert!(matches!(check(&quants), Some(LexError::TooDeep(_))));
    }

    #[test]
    fn splits_items_at_line_start_keywords() {
        let text = "domain d\n# type x\ntype a\n  type(x)\naction b()\n  pre x\nrule r: use t when true\n";
        let (header_end, chunks) = split_items(text, FileKind::Domain);
        assert_eq!(header_end, 18);
        let summary: Vec<_> =
            chunks.iter().map(|c| (c.keyword, c.foreign, text.get(c.start..c.end).unwrap_or("?"))).collect();
        assert_eq!(
            summary,
            vec![
                ("type", None, "type a\n  type(x)\n"),
                ("action", None, "action b()\n  pre x\n"),
                ("rule", Some(FileKind::Rules), "rule r: use t when true\n"),
            ]
        );
    }

    #[test]
    fn splits_hyphenated_and_longer_words_apart_from_keywords() {
        let (_, chunks) = split_items("domain d\ntypes a\ntype-x a\n  init on(a)\n", FileKind::Domain);
        assert!(chunks.is_empty());
    }
}
