//! PDDL import: the supported subset of PDDL domains and problems, read into our AST.
//!
//! The reader turns `.pddl` text into the same [`ast::DomainFile`] and [`ast::ProblemFile`] the
//! `.irsd`/`.irsp` parsers produce, so lowering, checking and planning run unchanged. It never
//! panics and never fails outright: like [`crate::syntax`], it returns what it could build and
//! every diagnostic (codes E05xx, [`codes`]). docs/reference/pddl.md states the subset and the
//! mapping.
//!
//! ```text
//! (define (domain gripper) (:requirements :strips :typing)
//!   (:types room ball)
//!   (:predicates (at ?b - ball ?r - room))
//!   (:action move ...))
//! ```

pub mod codes;
mod common;
mod domain;
pub mod export;
mod problem;
pub mod sexp;

use std::sync::Arc;

pub use common::{map_name, SUPPORTED_REQUIREMENTS};

use crate::source::{SourceFile, Span};
use crate::syntax::ast;
use crate::syntax::Parsed;
use common::Cx;
use sexp::Sexp;

/// Reads a PDDL domain file (`(define (domain NAME) ...)`).
pub fn parse_domain(file: &Arc<SourceFile>) -> Parsed<ast::DomainFile> {
    let mut cx = Cx::new(file);
    let tree = sexp::read(file, &mut cx.diags).unwrap_or_default();
    let ast = define(&mut cx, &tree, "domain").map(|(name, span, rest)| {
        let items = domain::sections(&mut cx, rest);
        ast::DomainFile { name, items, span }
    });
    Parsed { ast, diags: cx.diags }
}

/// Reads a PDDL problem file (`(define (problem NAME) (:domain D) ...)`).
pub fn parse_problem(file: &Arc<SourceFile>) -> Parsed<ast::ProblemFile> {
    let mut cx = Cx::new(file);
    let tree = sexp::read(file, &mut cx.diags).unwrap_or_default();
    let ast = define(&mut cx, &tree, "problem").map(|(name, span, rest)| {
        let (items, domain) = problem::sections(&mut cx, rest);
        let domain = match domain {
            Some((domain, domain_span)) => cx.ident(&domain, domain_span),
            None => {
                cx.syntax(span, "the problem has no `(:domain NAME)` section", "expected `(:domain NAME)`");
                ast::Ident { name: String::new(), span }
            }
        };
        ast::ProblemFile { name, domain, items, span }
    });
    Parsed { ast, diags: cx.diags }
}

/// The PDDL file's own spelling of every name `map_name` changes (`slow0-0` for `slow0_0`),
/// keyed by our identifier, so that plans are written back in the names Fast Downward and VAL
/// expect. Atoms are read as the reader reads them (lowercased); a file that does not read gives
/// an empty table.
pub fn original_names(file: &Arc<SourceFile>) -> std::collections::BTreeMap<String, String> {
    let mut table = std::collections::BTreeMap::new();
    let mut diags = Vec::new();
    let mut stack: Vec<&Sexp> = Vec::new();
    let tree = sexp::read(file, &mut diags).unwrap_or_default();
    stack.extend(tree.iter());
    while let Some(item) = stack.pop() {
        match item {
            Sexp::Atom(text, _) => {
                let original = text.to_ascii_lowercase();
                let mapped = map_name(&original);
                if mapped != original && !original.starts_with('?') && !original.starts_with(':') {
                    table.entry(mapped).or_insert(original);
                }
            }
            Sexp::List(items, _) => stack.extend(items.iter()),
        }
    }
    table
}

/// True if the path names a PDDL file (`.pddl`, any case).
pub fn is_pddl_path(path: &str) -> bool {
    std::path::Path::new(path).extension().is_some_and(|ext| ext.eq_ignore_ascii_case("pddl"))
}

/// Checks the `(define (KIND NAME) SECTION...)` frame; returns the name, the file's span and the
/// sections. An empty tree (nothing read, or nesting too deep, already reported) gives `None`.
fn define<'t>(cx: &mut Cx, tree: &'t [Sexp], kind: &str) -> Option<(ast::Ident, Span, &'t [Sexp])> {
    if tree.is_empty() && !cx.diags.is_empty() {
        return None;
    }
    let (top, extra) = match tree {
        [top, extra @ ..] => (top, extra),
        [] => {
            cx.syntax(Span::new(0, 0), format!("expected `(define ({kind} NAME) ...)`"), "the file is empty");
            return None;
        }
    };
    for item in extra {
        cx.syntax(item.span(), "text after the `define` form", "nothing may follow the definition");
    }
    let parts = top.list().unwrap_or_default();
    let header = parts.get(1);
    let name = header.and_then(|h| match h.list() {
        Some([Sexp::Atom(k, _), Sexp::Atom(name, span)]) if k == kind => Some(cx.ident(name, *span)),
        _ => None,
    });
    match (top.head(), name) {
        (Some("define"), Some(name)) => Some((name, top.span(), parts.get(2..).unwrap_or_default())),
        _ => {
            cx.syntax(top.span(), format!("expected `(define ({kind} NAME) ...)`"), format!("not a PDDL {kind}"));
            None
        }
    }
}
