//! PDDL domain to our domain AST: types, constants, predicates, functions, actions.

use super::common::Cx;
use super::sexp::Sexp;
use crate::ir::types::ROOT_TYPE;
use crate::numeric::VALUE_TYPE;
use crate::source::Span;
use crate::syntax::ast::{
    ActionDecl, Atom, Cond, ConstantDecl, DomainItem, Effect, Ident, Number, PredicateDecl, Quantifier, Term, TypeDecl,
    TypedVar,
};

/// Converts the body of `(define (domain NAME) ...)` (the sections after the name).
pub fn sections(cx: &mut Cx, sections: &[Sexp]) -> Vec<DomainItem> {
    let mut types: Vec<TypeDecl> = Vec::new();
    let mut items = Vec::new();
    let mut total_cost = false;
    let mut value_type = false;
    for section in sections {
        let Some(parts) = section.list() else {
            cx.syntax(section.span(), "expected a `(:section ...)`", "not a section");
            continue;
        };
        let rest = parts.get(1..).unwrap_or_default();
        match section.head() {
            Some(":requirements") => cx.requirements(parts),
            Some(":types") => declare_types(cx, rest, &mut types),
            Some(":constants") => {
                for (name, span, ty) in cx.typed_list(rest) {
                    if let Some(ty) = single_type(cx, &ty, span) {
                        items.push(DomainItem::Constant(ConstantDecl { name: cx.ident(name, span), ty, span }));
                    }
                }
            }
            Some(":predicates") => {
                for pred in rest {
                    if let Some(decl) = predicate(cx, pred) {
                        items.push(DomainItem::Predicate(decl));
                    }
                }
            }
            Some(":functions") => {
                let declared = functions(cx, rest);
                if declared.total_cost {
                    total_cost = true;
                }
                if !declared.predicates.is_empty() && !value_type {
                    value_type = true;
                    let span = section.span();
                    let name = Ident { name: VALUE_TYPE.to_string(), span };
                    types.push(TypeDecl { name, supertypes: Vec::new(), span });
                }
                items.extend(declared.predicates.into_iter().map(DomainItem::Predicate));
            }
            Some(":action") => {
                if let Some(action) = action(cx, section, parts) {
                    items.push(DomainItem::Action(Box::new(action)));
                }
            }
            Some(other) => {
                let what = format!("`{other}`");
                cx.unsupported(section.span(), &what, "a domain may hold :requirements, :types, :constants, :predicates, :functions (only total-cost) and :action sections");
            }
            None => cx.syntax(section.span(), "expected a `(:section ...)`", "not a section"),
        }
    }
    // With `(total-cost)` declared, the metric is the sum of the increases: an action without
    // one is free (PDDL's semantics), not the default cost 1 of our language.
    if total_cost {
        for item in &mut items {
            if let DomainItem::Action(action) = item {
                if action.cost.is_none() {
                    action.cost = Some(Number { value: 0.0, int: true, span: action.span });
                }
            }
        }
    }
    let mut all: Vec<DomainItem> = types.into_iter().map(DomainItem::Type).collect();
    all.extend(items);
    all
}

/// `a b - c` declares `type a: c` and `type b: c`; a type listed twice collects both parents;
/// `object` itself is implicit in our language and never declared, nor kept as a supertype.
fn declare_types(cx: &mut Cx, rest: &[Sexp], types: &mut Vec<TypeDecl>) {
    for (name, span, parents) in cx.typed_list(rest) {
        if name == ROOT_TYPE {
            continue;
        }
        let ident = cx.ident(name, span);
        let supers: Vec<Ident> =
            parents.iter().filter(|(p, _)| *p != ROOT_TYPE).map(|(p, s)| cx.ident(p, *s)).collect();
        match types.iter_mut().find(|decl| decl.name.name == ident.name) {
            Some(decl) => {
                for sup in supers {
                    if !decl.supertypes.iter().any(|s| s.name == sup.name) {
                        decl.supertypes.push(sup);
                    }
                }
            }
            None => types.push(TypeDecl { name: ident, supertypes: supers, span }),
        }
    }
}

/// The one type of a constant, parameter or object; `either` is only supported in `:types`.
pub fn single_type(cx: &mut Cx, types: &[(&str, Span)], at: Span) -> Option<Ident> {
    match types {
        [] => Some(Ident { name: ROOT_TYPE.to_string(), span: at }),
        [(ty, span)] => Some(cx.ident(ty, *span)),
        [(_, span), ..] => {
            cx.unsupported(
                *span,
                "`either` here",
                "`either` is supported only as a supertype in `:types`; declare a common supertype instead",
            );
            None
        }
    }
}

fn typed_vars(cx: &mut Cx, items: &[Sexp]) -> Option<Vec<TypedVar>> {
    let mut vars = Vec::new();
    for (name, span, ty) in cx.typed_list(items) {
        if !name.starts_with('?') {
            cx.syntax(span, format!("expected a variable, found `{name}`"), "variables start with `?`");
            return None;
        }
        let ty = single_type(cx, &ty, span)?;
        vars.push(TypedVar { name: cx.ident(name, span), ty, span });
    }
    Some(vars)
}

fn predicate(cx: &mut Cx, pred: &Sexp) -> Option<PredicateDecl> {
    let (Some(name), Some(parts)) = (pred.head(), pred.list()) else {
        cx.syntax(pred.span(), "expected a predicate `(name ?x - type ...)`", "not a predicate declaration");
        return None;
    };
    let name_span = parts.first().map_or(pred.span(), Sexp::span);
    let mut params = typed_vars(cx, parts.get(1..).unwrap_or_default())?;
    // PDDL allows `(in ?obj ?obj)` in a declaration (logistics does it), where the names are
    // documentation only; ours must be distinct, so repeats get a numeric suffix.
    let mut seen: Vec<String> = Vec::new();
    for param in &mut params {
        let base = param.name.name.clone();
        let mut n = 1;
        while seen.contains(&param.name.name) {
            n += 1;
            param.name.name = format!("{base}_{n}");
        }
        seen.push(param.name.name.clone());
    }
    Some(PredicateDecl { name: cx.ident(name, name_span), params, span: pred.span() })
}

/// What a `:functions` section declares: `total-cost`, and the other functions as predicates
/// with a trailing `fn-value` parameter (see [`VALUE_TYPE`]).
struct Functions {
    total_cost: bool,
    predicates: Vec<PredicateDecl>,
}

/// `(total-cost)` and functions of objects with a `number` result (optionally `- number`).
fn functions(cx: &mut Cx, rest: &[Sexp]) -> Functions {
    let mut out = Functions { total_cost: false, predicates: Vec::new() };
    let mut iter = rest.iter().peekable();
    while let Some(item) = iter.next() {
        if item.atom() == Some("-") {
            match iter.next() {
                Some(ty) if ty.atom() == Some("number") => {}
                Some(ty) => cx.numeric(ty.span(), "with a result type other than `number`"),
                None => cx.syntax(item.span(), "expected a type after `-`", "the type is missing"),
            }
            continue;
        }
        if item.head() == Some("total-cost") && item.list().is_some_and(|p| p.len() == 1) {
            out.total_cost = true;
            continue;
        }
        match predicate(cx, item) {
            Some(mut decl) if !decl.params.is_empty() => {
                let span = item.span();
                let value = Ident { name: VALUE_TYPE.to_string(), span };
                decl.params.push(TypedVar { name: Ident { name: format!("{VALUE_TYPE}-0"), span }, ty: value, span });
                out.predicates.push(decl);
            }
            Some(_) => cx.numeric(item.span(), "in `:functions` (a numeric fluent without arguments)"),
            None => {}
        }
    }
    out
}

fn action(cx: &mut Cx, section: &Sexp, parts: &[Sexp]) -> Option<ActionDecl> {
    let Some((name, name_span)) = parts.get(1).and_then(|n| n.atom().map(|a| (a, n.span()))) else {
        cx.syntax(section.span(), "expected the action's name after `:action`", "the name is missing");
        return None;
    };
    let mut action = ActionDecl {
        name: cx.ident(name, name_span),
        params: Vec::new(),
        pre: None,
        effects: Vec::new(),
        cost: None,
        motion: Vec::new(),
        // PDDL has no effort roles: an imported action charges nothing (docs/reference/effort.md).
        effort: None,
        span: section.span(),
    };
    let mut cost_terms: Vec<Atom> = Vec::new();
    let mut iter = parts.iter().skip(2);
    while let Some(key) = iter.next() {
        let Some(value) = iter.next() else {
            cx.syntax(key.span(), "a keyword without a value", "expected a value after this");
            return None;
        };
        match key.atom() {
            Some(":parameters") => action.params = typed_vars(cx, value.list().unwrap_or_default())?,
            // An unreadable precondition drops the whole action (like an item with a syntax
            // error): keeping it without one would make it applicable everywhere.
            Some(":precondition") => action.pre = Some(cond(cx, value)?).filter(|c| !matches!(c, Cond::True(_))),
            Some(":effect") => {
                let mut cost = Cost::default();
                effects(cx, value, &mut action.effects, Some(&mut cost))?;
                if cost.any {
                    let total = cost.constant;
                    action.cost = Some(Number { value: total, int: total.fract() == 0.0, span: value.span() });
                }
                cost_terms.extend(cost.terms);
            }
            Some(other) => {
                let what = format!("`{other}`");
                cx.unsupported(key.span(), &what, "an action may have :parameters, :precondition and :effect");
                return None;
            }
            None => {
                cx.syntax(key.span(), "expected an action keyword", "not `:parameters`, `:precondition` or `:effect`");
                return None;
            }
        }
    }
    // Each cost read from a function becomes `exists fn-value-K: fn-value: f(args, fn-value-K)`
    // (see [`VALUE_TYPE`]), after the precondition proper.
    if !cost_terms.is_empty() {
        let span = action.span;
        let mut conjuncts: Vec<Cond> = action.pre.take().into_iter().collect();
        for (k, mut atom) in cost_terms.into_iter().enumerate() {
            let var = Ident { name: format!("{VALUE_TYPE}-{}", k + 1), span };
            atom.args.push(Term::Name(var.clone()));
            let ty = Ident { name: VALUE_TYPE.to_string(), span };
            conjuncts.push(Cond::Quant {
                quant: Quantifier::Exists,
                vars: vec![TypedVar { name: var, ty, span }],
                filter: None,
                body: Box::new(Cond::Atom(atom)),
                span,
            });
        }
        action.pre = Some(Cond::And(conjuncts, span));
    }
    Some(action)
}

/// The `total-cost` increases of an action's effect: constants add up, function terms are kept.
#[derive(Default)]
struct Cost {
    constant: f64,
    any: bool,
    terms: Vec<Atom>,
}

/// An argument: `?x` is the variable `x`, anything else a constant.
pub fn term(cx: &mut Cx, arg: &Sexp) -> Option<Term> {
    match arg {
        Sexp::Atom(name, span) => Some(Term::Name(cx.ident(name, *span))),
        Sexp::List(_, span) => {
            cx.unsupported(
                *span,
                "a nested term",
                "arguments are variables or constants; object fluents are not supported",
            );
            None
        }
    }
}

fn atom(cx: &mut Cx, expr: &Sexp) -> Option<Atom> {
    let parts = expr.list()?;
    let (pred, pred_span) = parts.first().and_then(|p| p.atom().map(|a| (a, p.span())))?;
    let args = parts.iter().skip(1).map(|arg| term(cx, arg)).collect::<Option<Vec<_>>>()?;
    Some(Atom { qualifier: None, pred: cx.ident(pred, pred_span), args, span: expr.span() })
}

/// A goal description. The tree is at most [`super::sexp::MAX_DEPTH`] deep, bounding recursion.
pub fn cond(cx: &mut Cx, expr: &Sexp) -> Option<Cond> {
    let span = expr.span();
    let Some(parts) = expr.list() else {
        cx.syntax(span, "expected a condition in parentheses", "not a condition");
        return None;
    };
    let rest = parts.get(1..).unwrap_or_default();
    match expr.head() {
        None if parts.is_empty() => Some(Cond::True(span)),
        None => {
            cx.syntax(span, "expected a condition", "a list must start with a name");
            None
        }
        Some("and") => Some(Cond::And(rest.iter().map(|c| cond(cx, c)).collect::<Option<_>>()?, span)),
        Some("or") => Some(Cond::Or(rest.iter().map(|c| cond(cx, c)).collect::<Option<_>>()?, span)),
        Some("not") => match rest {
            [inner] => Some(match cond(cx, inner)? {
                Cond::Equal { left, right, negated, span } => Cond::Equal { left, right, negated: !negated, span },
                other => Cond::Not(Box::new(other), span),
            }),
            _ => {
                cx.syntax(span, "`not` takes one condition", "expected `(not C)`");
                None
            }
        },
        Some("imply") => match rest {
            [left, right] => {
                let left = cond(cx, left)?;
                let right = cond(cx, right)?;
                Some(Cond::Or(vec![Cond::Not(Box::new(left), span), right], span))
            }
            _ => {
                cx.syntax(span, "`imply` takes two conditions", "expected `(imply A B)`");
                None
            }
        },
        Some(q @ ("exists" | "forall")) => match rest {
            [vars, body] => {
                let vars = typed_vars(cx, vars.list().unwrap_or_default())?;
                let body = cond(cx, body)?;
                let quant = if q == "exists" { Quantifier::Exists } else { Quantifier::Forall };
                Some(Cond::Quant { quant, vars, filter: None, body: Box::new(body), span })
            }
            _ => {
                cx.syntax(span, format!("`{q}` takes a variable list and a condition"), "malformed quantifier");
                None
            }
        },
        Some("=") => match rest {
            [left, right] => {
                if left.list().is_some() || right.list().is_some() {
                    cx.numeric(span, "in a comparison");
                    return None;
                }
                Some(Cond::Equal { left: term(cx, left)?, right: term(cx, right)?, negated: false, span })
            }
            _ => {
                cx.syntax(span, "`=` takes two terms", "expected `(= a b)`");
                None
            }
        },
        Some(op @ ("<" | "<=" | ">" | ">=")) => {
            let what = format!("`{op}`");
            cx.numeric(span, &what);
            None
        }
        Some(_) => atom(cx, expr).map(Cond::Atom),
    }
}

/// An effect, flattened into `out`. `cost` collects top-level `(increase (total-cost) N)`; it is
/// `None` inside `forall`/`when`, where a cost would be conditional, which we do not support.
fn effects(cx: &mut Cx, expr: &Sexp, out: &mut Vec<Effect>, mut cost: Option<&mut Cost>) -> Option<()> {
    let span = expr.span();
    let Some(parts) = expr.list() else {
        cx.syntax(span, "expected an effect in parentheses", "not an effect");
        return None;
    };
    let rest = parts.get(1..).unwrap_or_default();
    match expr.head() {
        None if parts.is_empty() => {}
        Some("and") => {
            for part in rest {
                effects(cx, part, out, cost.as_deref_mut())?;
            }
        }
        Some("not") => match rest {
            [inner] if inner.head().is_some() => out.push(Effect::Delete(atom(cx, inner)?)),
            _ => {
                cx.syntax(span, "`not` in an effect takes one atom", "expected `(not (p ...))`");
                return None;
            }
        },
        Some("forall") => match rest {
            [vars, body] => {
                let vars = typed_vars(cx, vars.list().unwrap_or_default())?;
                let (filter, body) = when_parts(cx, body)?;
                out.push(Effect::Forall { vars, filter, body, span });
            }
            _ => {
                cx.syntax(span, "`forall` takes a variable list and an effect", "malformed `forall`");
                return None;
            }
        },
        Some("when") => {
            // A conditional effect outside `forall`: a `forall` over no variables (see pddl.md).
            let (filter, body) = when_parts(cx, expr)?;
            out.push(Effect::Forall { vars: Vec::new(), filter, body, span });
        }
        Some("increase") => {
            let (value, term) = match rest {
                [target, amount]
                    if target.head() == Some("total-cost") && target.list().is_some_and(|p| p.len() == 1) =>
                {
                    match amount {
                        Sexp::Atom(value, _) => {
                            (value.parse::<f64>().ok().filter(|v| v.is_finite() && *v >= 0.0), None)
                        }
                        // Arithmetic (`(+ (f ?x) 1)`) would need numeric expressions.
                        Sexp::List(..) if matches!(amount.head(), Some("+" | "-" | "*" | "/")) => (None, None),
                        Sexp::List(..) => (None, atom(cx, amount).filter(|a| !a.args.is_empty())),
                    }
                }
                _ => (None, None),
            };
            match (value, term, cost) {
                (Some(value), _, Some(total)) => {
                    total.constant += value;
                    total.any = true;
                }
                (None, Some(term), Some(total)) => {
                    total.any = true;
                    total.terms.push(term);
                }
                (Some(_), _, None) | (None, Some(_), None) => {
                    cx.numeric(span, "inside `forall` or `when`");
                    return None;
                }
                (None, None, _) => {
                    cx.numeric(
                        span,
                        "`increase` with an amount that is neither a number nor a function of the parameters",
                    );
                    return None;
                }
            }
        }
        Some(op @ ("decrease" | "assign" | "scale-up" | "scale-down")) => {
            let what = format!("`{op}`");
            cx.numeric(span, &what);
            return None;
        }
        Some(_) => out.push(Effect::Add(atom(cx, expr)?)),
        None => {
            cx.syntax(span, "expected an effect", "a list must start with a name");
            return None;
        }
    }
    Some(())
}

/// Splits `(when C E)` into its condition and effects; any other effect has no condition.
fn when_parts(cx: &mut Cx, expr: &Sexp) -> Option<(Option<Box<Cond>>, Vec<Effect>)> {
    let mut body = Vec::new();
    if expr.head() == Some("when") {
        let rest = expr.list().and_then(|p| p.get(1..)).unwrap_or_default();
        let [condition, effect] = rest else {
            cx.syntax(expr.span(), "`when` takes a condition and an effect", "expected `(when C E)`");
            return None;
        };
        let condition = cond(cx, condition)?;
        effects(cx, effect, &mut body, None)?;
        return Some((Some(Box::new(condition)), body));
    }
    effects(cx, expr, &mut body, None)?;
    Some((None, body))
}
