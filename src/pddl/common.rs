//! What the domain and problem converters share: the conversion context, name mapping, typed
//! lists, requirements and literal atoms.

use std::sync::Arc;

use super::codes;
use super::sexp::Sexp;
use crate::diag::Diag;
use crate::model::GroundAtom;
use crate::source::{SourceFile, Span};
use crate::syntax::ast::{ActionDecl, Cond, Ident, Quantifier, Term};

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

    pub fn syntax(&mut self, span: Span, message: impl Into<String>, label: impl Into<String>) {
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

/// The type of the objects that stand for the values of static numeric functions. A function
/// `(f ?x - t) - number` becomes the predicate `f(x: t, value: fn-value)`, an initial value
/// `(= (f a) 6)` the fact `f(a, fn-value-6)`, and `(increase (total-cost) (f ?x))` the
/// precondition conjunct `exists fn-value-1: fn-value: f(x, fn-value-1)` (an action whose cost is
/// undefined is inapplicable, as in PDDL). `map_name` never produces these names (it never
/// leaves a `-` before a digit), so they cannot clash with the PDDL file's own.
pub const VALUE_TYPE: &str = "fn-value";

/// The object standing for a function value.
pub fn value_object(value: f64) -> String {
    format!("{VALUE_TYPE}-{value}")
}

/// The value a [`value_object`] stands for.
pub fn object_value(name: &str) -> Option<f64> {
    name.strip_prefix(VALUE_TYPE)?.strip_prefix('-')?.parse().ok()
}

/// The function terms an action's cost reads: every top-level precondition conjunct
/// `exists v: fn-value: f(args, v)`, as the function name and its arguments without `v`.
pub fn cost_terms(decl: &ActionDecl) -> Vec<(&str, &[Term])> {
    let mut out = Vec::new();
    let mut stack: Vec<&Cond> = decl.pre.iter().collect();
    // Conjunctions are flattened iteratively: the reader bounds their depth, this loop needs no bound.
    while let Some(cond) = stack.pop() {
        match cond {
            Cond::And(items, _) => stack.extend(items.iter().rev()),
            Cond::Quant { quant: Quantifier::Exists, vars, filter: None, body, .. } => {
                let ([var], Cond::Atom(atom)) = (vars.as_slice(), body.as_ref()) else { continue };
                if var.ty.name != VALUE_TYPE {
                    continue;
                }
                if let Some((Term::Name(last), args)) = atom.args.split_last() {
                    if last.name == var.name.name {
                        out.push((atom.pred.name.as_str(), args));
                    }
                }
            }
            _ => {}
        }
    }
    out
}

/// The cost of one step of an action: its constant cost (1 when it has none) plus the value in
/// `init` of every function term its cost reads; `resolve` gives the object a parameter is bound
/// to. A term without a value adds nothing (the step is then inapplicable anyway).
pub fn step_cost(decl: &ActionDecl, resolve: &dyn Fn(&str) -> Option<String>, init: &[GroundAtom]) -> f64 {
    let mut cost = decl.cost.as_ref().map_or(1.0, |number| number.value);
    for (function, args) in cost_terms(decl) {
        let Some(args) = args
            .iter()
            .map(|t| match t {
                Term::Name(ident) => Some(resolve(&ident.name).unwrap_or_else(|| ident.name.clone())),
                Term::Wildcard(_) => None,
            })
            .collect::<Option<Vec<String>>>()
        else {
            continue;
        };
        let value = init.iter().find_map(|fact| {
            let (last, front) = fact.args.split_last()?;
            (fact.pred == function && front == args.as_slice()).then(|| object_value(last)).flatten()
        });
        cost += value.unwrap_or(0.0);
    }
    cost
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
