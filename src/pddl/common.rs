//! What the domain and problem converters share: the conversion context, name mapping, typed
//! lists, requirements and literal atoms.

use std::sync::Arc;

use super::codes;
use super::sexp::Sexp;
use crate::diag::Diag;
use crate::source::{SourceFile, Span};
use crate::syntax::ast::Ident;

/// The requirements the reader accepts. `:adl` is accepted because it is exactly the union of
/// flags below (plus :strips and :typing), all of which are supported.
pub const SUPPORTED_REQUIREMENTS: &[&str] = &[
    ":strips",
    ":typing",
    ":negative-preconditions",
    ":equality",
    ":conditional-effects",
    ":action-costs",
    ":disjunctive-preconditions",
    ":existential-preconditions",
    ":universal-preconditions",
    ":quantified-preconditions",
    ":adl",
];

/// Our language's reserved words: a PDDL name equal to one gets a `_` appended.
const RESERVED: &[&str] =
    &["and", "or", "not", "forall", "exists", "where", "true", "count", "distance", "misplaced", "for", "in"];

/// A name of a typed list with its span and its type(s): none (untyped, so `object`), one, or
/// the members of an `either`.
pub type TypedName<'s> = (&'s str, Span, Vec<(&'s str, Span)>);

/// The conversion state of one file.
pub struct Cx<'f> {
    pub file: &'f Arc<SourceFile>,
    pub diags: Vec<Diag>,
}

impl<'f> Cx<'f> {
    pub fn new(file: &'f Arc<SourceFile>) -> Self {
        Cx { file, diags: Vec::new() }
    }

    pub fn syntax(&mut self, span: Span, message: impl Into<String>, label: impl Into<std::borrow::Cow<'static, str>>) {
        self.diags.push(Diag::new(&codes::PDDL_SYNTAX_ERROR, self.file, span, message, label));
    }

    pub fn unsupported(&mut self, span: Span, what: &str, help: &str) {
        self.diags.push(
            Diag::new(
                &codes::PDDL_UNSUPPORTED_CONSTRUCT,
                self.file,
                span,
                format!("unsupported PDDL construct {what}"),
                "not in the supported subset",
            )
            .with_help(help.to_string()),
        );
    }

    pub fn numeric(&mut self, span: Span, what: &str) {
        self.diags.push(
            Diag::new(
                &codes::PDDL_NUMERIC_FLUENT,
                self.file,
                span,
                format!("unsupported numeric expression {what}"),
                "numeric fluents are not supported",
            )
            .with_help("only `(increase (total-cost) N)` with a constant `N` and `(= (total-cost) 0)` are read"),
        );
    }

    /// An identifier for a PDDL name (symbol or variable without its `?`).
    pub fn ident(&self, raw: &str, span: Span) -> Ident {
        Ident { name: map_name(raw), span }
    }

    /// Checks a `:requirements` section, reporting every flag outside the subset.
    pub fn requirements(&mut self, items: &[Sexp]) {
        for item in items.iter().skip(1) {
            match item.atom() {
                Some(flag) if SUPPORTED_REQUIREMENTS.contains(&flag) => {}
                Some(flag) => {
                    let flag = flag.to_string();
                    self.diags.push(
                        Diag::new(
                            &codes::PDDL_UNSUPPORTED_REQUIREMENT,
                            self.file,
                            item.span(),
                            format!("unsupported PDDL requirement `{flag}`"),
                            "outside the supported subset",
                        )
                        .with_help(format!("supported requirements: {}", SUPPORTED_REQUIREMENTS.join(" "))),
                    );
                }
                None => self.syntax(item.span(), "a requirement must be a `:flag`", "expected a requirement"),
            }
        }
    }

    /// Splits a typed list `a b - t c - (either u v) d` into names with their types; an untyped
    /// name gets no type (the caller uses `object`). Names are returned raw (lowercased).
    pub fn typed_list<'s>(&mut self, items: &'s [Sexp]) -> Vec<TypedName<'s>> {
        let mut out = Vec::new();
        let mut pending: Vec<(&'s str, Span)> = Vec::new();
        let mut iter = items.iter();
        while let Some(item) = iter.next() {
            match item {
                Sexp::Atom(text, span) if text == "-" => {
                    let types = match iter.next() {
                        Some(Sexp::Atom(ty, span)) => vec![(ty.as_str(), *span)],
                        Some(list @ Sexp::List(parts, _)) if list.head() == Some("either") => parts
                            .iter()
                            .skip(1)
                            .filter_map(|part| part.atom().map(|name| (name, part.span())))
                            .collect(),
                        Some(other) => {
                            self.syntax(other.span(), "expected a type after `-`", "not a type");
                            Vec::new()
                        }
                        None => {
                            self.syntax(*span, "expected a type after `-`", "the type is missing");
                            Vec::new()
                        }
                    };
                    for (name, span) in pending.drain(..) {
                        out.push((name, span, types.clone()));
                    }
                }
                Sexp::Atom(text, span) => pending.push((text.as_str(), *span)),
                Sexp::List(_, span) => self.syntax(*span, "expected a name in a typed list", "not a name"),
            }
        }
        for (name, span) in pending {
            out.push((name, span, Vec::new()));
        }
        out
    }
}

/// Maps a lowercased PDDL name to one of our identifiers: `?` is dropped, characters outside
/// `[a-z0-9_-]` become `_`, a `-` not followed by a letter (our hyphen parts start with one)
/// becomes `_`, a leading digit or `-` gets a `_` prefix, and reserved words get a `_` suffix.
/// Distinct PDDL names could in principle map to one identifier (`a.b` and `a_b`); no IPC
/// benchmark does this, and lowering reports the resulting duplicate if one ever does.
pub fn map_name(raw: &str) -> String {
    let raw = raw.strip_prefix('?').unwrap_or(raw);
    let chars: Vec<char> = raw.chars().collect();
    let mut out = String::with_capacity(raw.len() + 1);
    for (i, &c) in chars.iter().enumerate() {
        let next_is_letter = chars.get(i + 1).is_some_and(|n| n.is_ascii_alphabetic());
        let mapped = match c {
            'a'..='z' | 'A'..='Z' | '0'..='9' | '_' => c,
            '-' if i > 0 && next_is_letter => '-',
            _ => '_',
        };
        if i == 0 && !(mapped.is_ascii_alphabetic() || mapped == '_') {
            out.push('_');
        }
        out.push(mapped);
    }
    if out.is_empty() || out == "_" {
        out.push_str("x_");
    }
    if RESERVED.contains(&out.as_str()) {
        out.push('_');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::map_name;

    #[test]
    fn names_map_to_identifiers() {
        assert_eq!(map_name("rest-on"), "rest-on");
        assert_eq!(map_name("?x"), "x");
        assert_eq!(map_name("p-1"), "p_1");
        assert_eq!(map_name("1st"), "_1st");
        assert_eq!(map_name("in"), "in_");
        assert_eq!(map_name("a.b"), "a_b");
        assert_eq!(map_name("x-"), "x_");
        assert_eq!(map_name("_"), "_x_");
    }
}
