//! PDDL problem to our problem AST: objects, init facts, the goal and the metric.

use super::common::Cx;
use super::domain::single_type;
use super::sexp::Sexp;
use crate::numeric::{value_object, VALUE_TYPE};
use crate::source::Span;
use crate::syntax::ast::{Expr, Fact, FactAtom, FactsDecl, Ident, NamePart, NameTemplate, ObjectDecl, ProblemItem};

/// Converts the sections of `(define (problem NAME) ...)`; returns the items and the domain
/// name from `(:domain D)`, if present.
pub fn sections(cx: &mut Cx, sections: &[Sexp]) -> (Vec<ProblemItem>, Option<(String, Span)>) {
    let mut items = Vec::new();
    let mut domain = None;
    // The objects standing for function values, each declared once (see `VALUE_TYPE`).
    let mut values: Vec<(String, Span)> = Vec::new();
    for section in sections {
        let Some(parts) = section.list() else {
            cx.syntax(section.span(), "expected a `(:section ...)`", "not a section");
            continue;
        };
        let rest = parts.get(1..).unwrap_or_default();
        match section.head() {
            Some(":domain") => match rest {
                [Sexp::Atom(name, span)] => domain = Some((name.clone(), *span)),
                _ => cx.syntax(section.span(), "expected `(:domain NAME)`", "malformed `:domain`"),
            },
            Some(":requirements") => cx.requirements(parts),
            Some(":objects") => {
                for (name, span, ty) in cx.typed_list(rest) {
                    if let Some(ty) = single_type(cx, &ty, span) {
                        let name = template(cx, name, span);
                        items.push(ProblemItem::Object(ObjectDecl { name, ty, comps: Vec::new(), span }));
                    }
                }
            }
            Some(":init") => {
                let facts = rest.iter().filter_map(|fact| init_fact(cx, fact, &mut values)).map(Fact::Atom).collect();
                items.push(ProblemItem::Init(FactsDecl { facts, comps: Vec::new(), span: section.span() }));
            }
            Some(":goal") => {
                let mut facts = Vec::new();
                if let [goal] = rest {
                    goal_facts(cx, goal, false, &mut facts);
                } else {
                    cx.syntax(section.span(), "expected `(:goal CONDITION)`", "malformed `:goal`");
                }
                let facts = facts.into_iter().map(Fact::Atom).collect();
                items.push(ProblemItem::Goal(FactsDecl { facts, comps: Vec::new(), span: section.span() }));
            }
            Some(":metric") => {
                let ok = matches!(rest, [Sexp::Atom(dir, _), target]
                    if dir == "minimize" && target.head() == Some("total-cost") && target.list().is_some_and(|p| p.len() == 1));
                if !ok {
                    cx.unsupported(section.span(), "`:metric`", "only `(:metric minimize (total-cost))` is supported");
                }
            }
            Some(other) => {
                let what = format!("`{other}`");
                cx.unsupported(
                    section.span(),
                    &what,
                    "a problem may hold :domain, :requirements, :objects, :init, :goal and :metric sections",
                );
            }
            None => cx.syntax(section.span(), "expected a `(:section ...)`", "not a section"),
        }
    }
    for (name, span) in values {
        let ty = Ident { name: VALUE_TYPE.to_string(), span };
        let name = NameTemplate { parts: vec![NamePart::Lit(name)], span };
        items.push(ProblemItem::Object(ObjectDecl { name, ty, comps: Vec::new(), span }));
    }
    (items, domain)
}

fn template(cx: &Cx, name: &str, span: Span) -> NameTemplate {
    NameTemplate { parts: vec![NamePart::Lit(cx.ident(name, span).name)], span }
}

/// A ground atom `(p a b)`; arguments must be object names.
fn fact_atom(cx: &mut Cx, expr: &Sexp, negated: bool) -> Option<FactAtom> {
    let parts = expr.list()?;
    let (pred, pred_span) = parts.first().and_then(|p| p.atom().map(|a| (a, p.span())))?;
    let mut args = Vec::new();
    for arg in parts.iter().skip(1) {
        match arg {
            Sexp::Atom(name, span) if !name.starts_with('?') => args.push(Expr::Name(template(cx, name, *span))),
            other => {
                cx.syntax(other.span(), "expected an object name", "facts take object names only");
                return None;
            }
        }
    }
    Some(FactAtom { negated, pred: cx.ident(pred, pred_span), args, span: expr.span() })
}

/// One `:init` element; `(= (total-cost) 0)` is dropped (every plan's cost starts at zero), and
/// `(= (f a b) 6)` becomes the fact `f(a, b, fn-value-6)` (see `VALUE_TYPE`), its value object
/// recorded in `values`.
fn init_fact(cx: &mut Cx, fact: &Sexp, values: &mut Vec<(String, Span)>) -> Option<FactAtom> {
    match fact.head() {
        Some("=") => {
            let Some([_, target, Sexp::Atom(value, value_span)]) = fact.list() else {
                cx.numeric(fact.span(), "in `:init`");
                return None;
            };
            let number = value.parse::<f64>().ok().filter(|v| v.is_finite() && *v >= 0.0);
            let is_total_cost = target.head() == Some("total-cost") && target.list().is_some_and(|p| p.len() == 1);
            match number {
                Some(v) if is_total_cost && v == 0.0 => None,
                Some(v) if !is_total_cost && target.list().is_some_and(|p| p.len() > 1) => {
                    let mut atom = fact_atom(cx, target, false)?;
                    let name = value_object(v);
                    if !values.iter().any(|(n, _)| *n == name) {
                        values.push((name.clone(), *value_span));
                    }
                    atom.args.push(Expr::Name(NameTemplate { parts: vec![NamePart::Lit(name)], span: *value_span }));
                    atom.span = fact.span();
                    Some(atom)
                }
                _ => {
                    cx.numeric(fact.span(), "in `:init`");
                    None
                }
            }
        }
        Some("not") => {
            cx.unsupported(fact.span(), "`not` in `:init`", "the initial state is closed-world: leave the fact out");
            None
        }
        Some(_) => {
            let atom = fact_atom(cx, fact, false);
            if atom.is_none() {
                cx.syntax(fact.span(), "expected a fact `(p a b)`", "not a ground atom");
            }
            atom
        }
        None => {
            cx.syntax(fact.span(), "expected a fact `(p a b)`", "not a ground atom");
            None
        }
    }
}

/// Flattens a goal conjunction of literals. The tree depth is bounded by the reader.
fn goal_facts(cx: &mut Cx, goal: &Sexp, negated: bool, out: &mut Vec<FactAtom>) {
    let rest = goal.list().and_then(|p| p.get(1..)).unwrap_or_default();
    match goal.head() {
        None if goal.list().is_some_and(<[Sexp]>::is_empty) => {}
        Some("and") if !negated => {
            for part in rest {
                goal_facts(cx, part, false, out);
            }
        }
        Some("not") if !negated => match rest {
            [inner] => goal_facts(cx, inner, true, out),
            _ => cx.syntax(goal.span(), "`not` takes one atom", "expected `(not (p ...))`"),
        },
        Some(op @ ("and" | "not" | "or" | "imply" | "exists" | "forall" | "=" | "when")) => {
            let what = format!("`{op}` in a goal");
            cx.unsupported(goal.span(), &what, "a goal is a conjunction of literals: `(and (p a) (not (q b)))`");
        }
        Some(_) => match fact_atom(cx, goal, negated) {
            Some(atom) => out.push(atom),
            None => cx.syntax(goal.span(), "expected a goal literal `(p a b)`", "not a ground atom"),
        },
        None => cx.syntax(goal.span(), "expected a goal literal `(p a b)`", "not a ground atom"),
    }
}
