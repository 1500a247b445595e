//! The s-expression reader under the PDDL front-end: words and lists, lowercased, depth-bounded, split as Fast Downward and VAL split them.

use std::sync::Arc;

use super::codes;
use crate::diag::Diag;
use crate::source::{SourceFile, Span};

/// Deeper nesting than this is rejected: the converters (and lowering after them) walk the tree
/// recursively, so bounding the depth here bounds their stack too. It is our own languages'
/// limit, so an imported AST is never deeper than one the native parsers accept; 250 levels
/// overflowed a test thread's stack in a debug build.
pub const MAX_DEPTH: usize = crate::syntax::lex::MAX_NESTING;

/// One node: a symbol (lowercased, PDDL is case-insensitive) or a parenthesised list.
#[derive(Clone, Debug)]
pub enum Sexp {
    Atom(String, Span),
    List(Vec<Sexp>, Span),
}

impl Sexp {
    pub fn span(&self) -> Span {
        match self {
            Sexp::Atom(_, span) | Sexp::List(_, span) => *span,
        }
    }

    /// The symbol, if this is one.
    pub fn atom(&self) -> Option<&str> {
        match self {
            Sexp::Atom(text, _) => Some(text),
            Sexp::List(..) => None,
        }
    }

    /// The elements, if this is a list.
    pub fn list(&self) -> Option<&[Sexp]> {
        match self {
            Sexp::List(items, _) => Some(items),
            Sexp::Atom(..) => None,
        }
    }

    /// The head symbol of a list, e.g. `and` for `(and ...)`.
    pub fn head(&self) -> Option<&str> {
        self.list().and_then(|items| items.first()).and_then(Sexp::atom)
    }
}

/// Reads every top-level expression of the file. Unbalanced parentheses are reported and
/// repaired (an unclosed list is closed at the end of the file, a stray `)` is skipped), so a
/// tree always comes back; `None` only if nesting exceeded [`MAX_DEPTH`].
pub fn read(file: &Arc<SourceFile>, diags: &mut Vec<Diag>) -> Option<Vec<Sexp>> {
    let text: &str = &file.text;
    let bytes = text.as_bytes();
    // Open lists as (start offset, elements), innermost last; the bottom entry is the file.
    let mut stack: Vec<(usize, Vec<Sexp>)> = vec![(0, Vec::new())];
    let mut pos = 0;
    while let Some(&byte) = bytes.get(pos) {
        match byte {
            b';' => {
                // A comment runs to the end of the line, whichever line break ends it.
                while bytes.get(pos).is_some_and(|&b| b != b'\n' && b != b'\r') {
                    pos += 1;
                }
            }
            b'(' => {
                if stack.len() > MAX_DEPTH {
                    diags.push(
                        Diag::new(
                            &codes::PDDL_NESTING_TOO_DEEP,
                            file,
                            Span::new(pos, pos + 1),
                            format!("parentheses nested more than {MAX_DEPTH} levels deep"),
                            "this list is too deep",
                        )
                        .with_help("flatten the expression; real domains nest a few dozen levels at most"),
                    );
                    return None;
                }
                stack.push((pos, Vec::new()));
                pos += 1;
            }
            b')' => {
                if stack.len() > 1 {
                    if let Some((start, items)) = stack.pop() {
                        let node = Sexp::List(items, Span::new(start, pos + 1));
                        if let Some((_, parent)) = stack.last_mut() {
                            parent.push(node);
                        }
                    }
                } else {
                    diags.push(Diag::new(
                        &codes::PDDL_SYNTAX_ERROR,
                        file,
                        Span::new(pos, pos + 1),
                        "unmatched `)`",
                        "no list is open here",
                    ));
                }
                pos += 1;
            }
            byte if is_space(byte) => pos += 1,
            _ => {
                let start = pos;
                // A `?` always starts a token of its own, even inside a word: `(aircraft?a)` is
                // `aircraft` and `?a`, as Fast Downward and VAL read it.
                pos += 1;
                while bytes.get(pos).is_some_and(|&b| !is_delimiter(b) && b != b'?') {
                    pos += 1;
                }
                let glued_type = byte == b'-' && bytes.get(start + 1).is_some_and(u8::is_ascii_alphabetic);
                if glued_type {
                    // `-t`: VAL reads the separator `-` and the type `t`, Fast Downward a name
                    // `-t`. PDDL names start with a letter, so the file is wrong either way; it is
                    // reported and read as VAL reads it, so the rest of the typed list survives.
                    diags.push(
                        Diag::new(
                            &codes::PDDL_SYNTAX_ERROR,
                            file,
                            Span::new(start, pos),
                            "a `-` glued to the name after it",
                            "PDDL readers disagree on this token",
                        )
                        .with_help("write the type separator apart from the type: `?x - t`"),
                    );
                }
                let split = if glued_type { start + 1 } else { pos };
                if let Some((_, items)) = stack.last_mut() {
                    for (from, to) in [(start, split), (split, pos)] {
                        if from < to {
                            let word = text.get(from..to).unwrap_or_default().to_lowercase();
                            items.push(Sexp::Atom(word, Span::new(from, to)));
                        }
                    }
                }
            }
        }
    }
    while stack.len() > 1 {
        if let Some((start, items)) = stack.pop() {
            diags.push(
                Diag::new(
                    &codes::PDDL_SYNTAX_ERROR,
                    file,
                    Span::new(start, start + 1),
                    "unclosed `(`",
                    "this list is never closed",
                )
                .with_help("add the missing `)`"),
            );
            let node = Sexp::List(items, Span::new(start, text.len()));
            if let Some((_, parent)) = stack.last_mut() {
                parent.push(node);
            }
        }
    }
    stack.pop().map(|(_, items)| items)
}

/// PDDL's blanks: ASCII space, tab, line feed, vertical tab, form feed and carriage return (a
/// lone CR is a line break, as it is for Fast Downward's line reader).
fn is_space(byte: u8) -> bool {
    matches!(byte, b' ' | b'\t' | b'\n' | 0x0b | 0x0c | b'\r')
}

/// A byte that ends a word: a blank, a parenthesis or the start of a comment.
fn is_delimiter(byte: u8) -> bool {
    is_space(byte) || matches!(byte, b'(' | b')' | b';')
}
