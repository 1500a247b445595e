//! Syntax diagnostics: pest errors and lexical problems turned into [`Diag`]s.

use std::sync::Arc;

use pest::error::{Error, ErrorVariant, InputLocation};

use crate::diag::Diag;
use crate::source::{FileKind, SourceFile, Span};
use crate::syntax::codes;
use crate::syntax::grammar::{describe, Lang};
use crate::syntax::lex::{self, LexError, Tok, MAX_NESTING};

/// The piece of the file that failed to parse: the header or one item.
#[derive(Clone, Copy)]
pub struct Context<'a> {
    pub file: &'a Arc<SourceFile>,
    pub kind: FileKind,
    /// The chunk's byte range in the file.
    pub start: usize,
    pub end: usize,
    /// The item keyword (`action`, ...), or `None` for the header.
    pub keyword: Option<&'static str>,
}

impl Context<'_> {
    fn text(&self) -> &str {
        self.file.text.get(self.start..self.end).unwrap_or("")
    }

    fn keyword_span(&self) -> Option<Span> {
        self.keyword.map(|k| Span::new(self.start, self.start + k.len()))
    }

    fn with_item_label(&self, diag: Diag) -> Diag {
        match (self.keyword, self.keyword_span()) {
            (Some(keyword), Some(span)) if diag.primary.span.start != span.start => {
                diag.with_label(span, format!("in this `{keyword}` item"))
            }
            _ => diag,
        }
    }
}

/// The clause keywords that start a line inside an item.
const CLAUSE_KEYWORDS: &[&str] = &[
    "pre",
    "eff",
    "cost",
    "motion",
    "effort",
    "prepare",
    "using",
    "share",
    "base",
    "joint",
    "gripper",
    "start",
    "when",
    "confidence",
    "support",
    "source",
];

/// Where pest failed, relative to the chunk.
pub fn error_pos<L: Lang>(error: &Error<L>) -> usize {
    match error.location {
        InputLocation::Pos(pos) => pos,
        InputLocation::Span((start, _)) => start,
    }
}

/// The start of the clause line just before `pos`, if the token before `pos` is a clause
/// keyword at the start of its line (not the chunk's first line).
///
/// Clause keywords are contextual, so after a dangling `and` the next line's `confidence` reads
/// as a predicate name and pest fails one token later. Re-parsing the chunk without that line
/// gives the real expectation, which is then reported at the keyword.
pub fn clause_before(text: &str, pos: usize) -> Option<(usize, lex::Token)> {
    let token = lex::Lexer::new(text, 0).take_while(|t| t.start < pos).last()?;
    let word = text.get(token.start..token.end)?;
    if token.kind != Tok::Word || !CLAUSE_KEYWORDS.contains(&word) {
        return None;
    }
    let line_start = text.get(..token.start)?.rfind('\n')? + 1;
    let indent = text.get(line_start..token.start)?;
    indent.chars().all(|c| c == ' ' || c == '\t').then_some((line_start, token))
}

/// A pest failure as one diagnostic at the failure position. With `clause`, the error came from
/// re-parsing the chunk cut before that clause keyword, which is reported as what was found.
pub fn from_pest<L: Lang>(cx: Context<'_>, error: &Error<L>, clause: Option<lex::Token>) -> Diag {
    let pos = match error.location {
        InputLocation::Pos(pos) => pos,
        InputLocation::Span((start, _)) => start,
    };
    let positives = match &error.variant {
        ErrorVariant::ParsingError { positives, .. } => positives,
        ErrorVariant::CustomError { .. } => {
            // pest's own stack guard fired: report it like the lexical nesting bound.
            let span = Span::new(cx.start + pos, cx.start + pos);
            return cx.with_item_label(too_deep(cx.file, span));
        }
    };
    let mut expected: Vec<&str> = positives.iter().filter_map(|r| describe(r.kind())).collect();
    expected.sort_unstable();
    expected.dedup();
    // Operators that could continue the expression or condition before the error are noise
    // when something else was expected too: `box(1, 2)` should say "expected `,`".
    const CONTINUATIONS: &[&str] = &["`*`", "`+`", "`-`", "`/`", "`.`", "`[`", "`(`", "`{`", "name", "`and`", "`or`"];
    if expected.iter().any(|e| !CONTINUATIONS.contains(e)) {
        expected.retain(|e| !CONTINUATIONS.contains(e));
    }
    let at_file_end = cx.end >= cx.file.text.len();
    let end_word = match (cx.keyword, at_file_end) {
        (_, true) => "end of file",
        (None, false) => "end of header",
        (Some(_), false) => "end of item",
    };
    let expected: Vec<&str> = expected.into_iter().map(|e| if e == "end of item" { end_word } else { e }).collect();
    let list = or_list(&expected);
    let text = cx.text();
    let token = clause.or_else(|| lex::token_at(text, pos));
    let diag = match token {
        Some(token) => {
            let span = Span::new(cx.start + token.start, cx.start + token.end);
            let found = text.get(token.start..token.end).unwrap_or("");
            let message = if expected.is_empty() {
                format!("unexpected `{found}`")
            } else {
                format!("expected {list}, found `{found}`")
            };
            let label =
                if expected.is_empty() { "unexpected here".to_string() } else { format!("expected {list} here") };
            let mut diag = Diag::new(&codes::SYNTAX_ERROR, cx.file, span, message, label);
            if let Some(help) = token_help(&expected, found, token.kind).or_else(|| synopsis(cx.kind, cx.keyword)) {
                diag = diag.with_help(help);
            }
            diag
        }
        None => {
            let end = cx.start + lex::last_token_end(text, pos);
            let span = Span::new(end, end);
            let message = format!("unexpected {end_word}, expected {list}");
            let mut diag =
                Diag::new(&codes::SYNTAX_ERROR, cx.file, span, message, format!("expected {list} after this"));
            if let Some(help) = synopsis(cx.kind, cx.keyword) {
                diag = diag.with_help(help);
            }
            diag
        }
    };
    cx.with_item_label(diag)
}

/// A lexical problem found by the pre-scan.
pub fn from_lex(cx: Context<'_>, error: &LexError) -> Diag {
    let file = cx.file;
    let diag = match error {
        LexError::UnterminatedString(span) => Diag::new(
            &codes::UNTERMINATED_STRING,
            file,
            span.shifted(cx.start),
            "unterminated string",
            "this string has no closing `\"`",
        )
        .with_help("close the string with `\"` on the same line; strings cannot span lines"),
        LexError::InvalidNumber(span) => {
            let text = cx.text().get(span.start..span.end).unwrap_or("");
            Diag::new(
                &codes::INVALID_NUMBER,
                file,
                span.shifted(cx.start),
                format!("invalid number `{text}`"),
                "not a number",
            )
            .with_help("a number is digits with at most one `.` and an optional exponent, e.g. `1.5` or `2e-3`")
        }
        LexError::UnspacedMinus(span) => {
            let text = cx.text().get(span.start..span.end).unwrap_or("");
            let spaced = text.replacen('-', " - ", 1);
            Diag::new(
                &codes::UNSPACED_MINUS,
                file,
                span.shifted(cx.start),
                format!("`{text}` is not a subtraction"),
                "minus sign without spaces",
            )
            .with_help(format!("write `{spaced}` to subtract; without spaces a `-` joins the parts of a name"))
        }
        LexError::TooDeep(span) => too_deep(file, span.shifted(cx.start)),
        LexError::InvalidCharacter(span) => {
            let text = cx.text().get(span.start..span.end).unwrap_or("");
            let shown = match text.chars().next() {
                Some(c) if c.is_control() => format!("U+{:04X}", u32::from(c)),
                Some(c) => format!("`{c}`"),
                None => String::new(),
            };
            Diag::new(&codes::INVALID_CHARACTER, file, span.shifted(cx.start), format!("unexpected character {shown}"), "not allowed here")
                .with_help("names use ASCII letters, digits, `_` and `-`; other characters may appear only in strings and comments")
        }
    };
    cx.with_item_label(diag)
}

fn too_deep(file: &Arc<SourceFile>, span: Span) -> Diag {
    Diag::new(
        &codes::NESTING_TOO_DEEP,
        file,
        span,
        "nesting too deep",
        format!("more than {MAX_NESTING} levels deep here"),
    )
    .with_help("split the condition or expression into simpler parts")
}

/// The diagnostic for a header that could not be read at all.
pub fn missing_header(file: &Arc<SourceFile>, kind: FileKind) -> Diag {
    let text: &str = &file.text;
    let header = header_form(kind);
    let (span, found) = match lex::token_at(text, 0) {
        Some(token) => {
            let word = match token.kind {
                Tok::Word => text.get(token.start..lex::word_end(text.as_bytes(), token.start)),
                _ => text.get(token.start..token.end),
            };
            (Span::new(token.start, token.end), format!("found `{}`", word.unwrap_or("")))
        }
        None => (Span::new(text.len(), text.len()), "found end of file".to_string()),
    };
    let first_word = lex::token_at(text, 0).and_then(|t| text.get(t.start..t.end));
    let help = match (first_word, kind) {
        (Some("problem"), FileKind::Domain | FileKind::Rules) => {
            "this is a problem header; problem files end in `.irsp`".to_string()
        }
        (Some("rules"), FileKind::Domain | FileKind::Problem) => {
            "this is a rule file header; rule files end in `.irs`".to_string()
        }
        (Some("domain"), FileKind::Problem | FileKind::Rules) => {
            "this is a domain header; domain files end in `.irsd`".to_string()
        }
        _ => format!("a {} file starts with its header, e.g. `{}`", kind_name(kind), header_example(kind)),
    };
    Diag::new(&codes::MISSING_HEADER, file, span, format!("expected `{header}`, {found}"), "expected the header here")
        .with_help(help)
}

/// The diagnostic for text after a well-formed header and before the first item.
pub fn text_before_first_item(file: &Arc<SourceFile>, kind: FileKind, at: usize, header_end: usize) -> Diag {
    let text = file.text.get(..header_end).unwrap_or("");
    let token = lex::token_at(text, at);
    let span = token.map_or(Span::new(at, at), |t| Span::new(t.start, t.end));
    let found = token.and_then(|t| text.get(t.start..t.end)).unwrap_or("");
    let keywords = lex::item_keywords(kind);
    let help = match crate::diag::did_you_mean(found, keywords.iter().copied()) {
        Some(keyword) => format!("did you mean `{keyword}`?"),
        None => format!(
            "items start with {} at the start of a line",
            or_list(&keywords.iter().map(|k| format!("`{k}`")).collect::<Vec<_>>())
        ),
    };
    Diag::new(
        &codes::TEXT_BEFORE_FIRST_ITEM,
        file,
        span,
        format!("unexpected `{found}` before the first item"),
        "not part of any item",
    )
    .with_help(help)
}

/// The diagnostic for an item keyword of another language.
pub fn foreign_item(file: &Arc<SourceFile>, kind: FileKind, keyword: &str, foreign: FileKind, start: usize) -> Diag {
    let span = Span::new(start, start + keyword.len());
    let ext = match foreign {
        FileKind::Domain => ".irsd",
        FileKind::Problem => ".irsp",
        FileKind::Rules => ".irs",
    };
    let plural = match keyword {
        "body" => "bodies".to_string(),
        other => format!("{other}s"),
    };
    Diag::new(
        &codes::FOREIGN_ITEM,
        file,
        span,
        format!("`{keyword}` item in a {} file", kind_name(kind)),
        format!("not an item of the {} language", kind_name(kind)),
    )
    .with_help(format!("{plural} belong in a `{ext}` file"))
}

fn token_help(expected: &[&str], found: &str, kind: Tok) -> Option<String> {
    const RESERVED: &[&str] =
        &["and", "or", "not", "forall", "exists", "where", "true", "count", "distance", "misplaced", "for", "in"];
    if kind == Tok::Word && expected.contains(&"identifier") && RESERVED.contains(&found) {
        return Some(format!("`{found}` is a reserved keyword and cannot be used as a name"));
    }
    None
}

fn kind_name(kind: FileKind) -> &'static str {
    match kind {
        FileKind::Domain => "domain",
        FileKind::Problem => "problem",
        FileKind::Rules => "rule",
    }
}

fn header_form(kind: FileKind) -> &'static str {
    match kind {
        FileKind::Domain => "domain NAME",
        FileKind::Problem => "problem NAME for DOMAIN",
        FileKind::Rules => "rules NAME for DOMAIN",
    }
}

fn header_example(kind: FileKind) -> &'static str {
    match kind {
        FileKind::Domain => "domain kitchen",
        FileKind::Problem => "problem serving for kitchen",
        FileKind::Rules => "rules starter for kitchen",
    }
}

/// One line describing an item's form, for the help of syntax errors inside it.
fn synopsis(kind: FileKind, keyword: Option<&str>) -> Option<String> {
    let text = match keyword {
        None => return Some(format!("the header is `{}`, e.g. `{}`", header_form(kind), header_example(kind))),
        Some("type") => "write `type NAME` or `type NAME: SUPERTYPE, ...`",
        Some("constant") => "write `constant NAME: TYPE`",
        Some("predicate") => "write `predicate NAME(v: TYPE, ...)`",
        Some("action") => "an action is `action NAME(v: TYPE, ...)` followed by optional `pre`, `eff`, `cost`, `motion` and `effort` lines, in that order",
        Some("auxiliary") => "an auxiliary is `auxiliary NAME(v: TYPE)` followed by a `prepare` line, an optional `using` line and a `share` line",
        Some("param") => "write `param NAME in LO..HI` or `param NAME in [VALUE, LABEL = VALUE, ...]`",
        Some("object") => "write `object NAME: TYPE`, optionally followed by `for VAR in LO..HI`",
        Some("init") | Some("goal") => "write facts separated by commas, e.g. `init on(table, cup), clear(cup)`, optionally followed by `for VAR in LO..HI`",
        Some("body") => "write `body NAME: SHAPE at (X, Y, Z) [yaw DEG] [on SURFACE]` (`body of OBJECT: ...` for an object's body), with SHAPE `box(SX, SY, SZ)`, `cylinder(R, H)`, `sphere(R)` or `capsule(R, L)`",
        Some("abstract") => "write `abstract TYPE, ...`: the types whose objects have no body",
        Some("alias") => "write `alias NAME as DATASET_NAME`, optionally followed by `for VAR in LO..HI`",
        Some("robot") => "a robot is `robot NAME` followed by `base`, `joint`, `gripper` and `start` lines",
        Some("rule") => "a rule is `rule NAME: use|avoid AUX when COND` followed by optional `weight`, `confidence`, `support` and `source` lines, in that order",
        Some(_) => return None,
    };
    Some(text.to_string())
}

/// `a`, `a or b`, `a, b or c`.
fn or_list<S: AsRef<str>>(items: &[S]) -> String {
    match items {
        [] => String::new(),
        [one] => one.as_ref().to_string(),
        [init @ .., last] => {
            let head: Vec<&str> = init.iter().map(AsRef::as_ref).collect();
            format!("{} or {}", head.join(", "), last.as_ref())
        }
    }
}

/// A parse tree the converter could not handle: either nesting beyond the converter's bound or a
/// grammar/converter mismatch. Both are reported as too deep nesting or a syntax error at the node.
pub fn malformed(cx: Context<'_>, span: Span) -> Diag {
    let diag = Diag::new(&codes::SYNTAX_ERROR, cx.file, span, "this item could not be read", "here")
        .with_help("simplify the item; if it looks correct, please report this as a bug in irs");
    cx.with_item_label(diag)
}

/// A header that starts with the right keyword but does not parse: pest's error, as E0002.
pub fn invalid_header<L: Lang>(cx: Context<'_>, error: &Error<L>) -> Diag {
    let mut diag = from_pest(cx, error, None);
    diag.code = &codes::MISSING_HEADER;
    diag.message = format!("invalid header: {}", diag.message);
    diag.with_help(format!("the header is `{}`, e.g. `{}`", header_form(cx.kind), header_example(cx.kind)))
}

/// Whether `text` starts with the header keyword of `kind`.
pub fn starts_with_header_keyword(text: &str, kind: FileKind) -> bool {
    let keyword = match kind {
        FileKind::Domain => "domain",
        FileKind::Problem => "problem",
        FileKind::Rules => "rules",
    };
    lex::token_at(text, 0).and_then(|t| text.get(t.start..t.end)) == Some(keyword)
}
