//! Static numeric functions as the planner sees them: the objects of type `fn-value` that stand
//! for their values, and the cost of an action step read from them.
//!
//! The PDDL reader writes this encoding (`(= (f a) 6)` becomes the fact `f(a, fn-value-6)`), the
//! grounder and the validator read it back; it lives below both so that neither depends on the
//! other (docs/reference/pddl.md, "Action costs").

use crate::model::GroundAtom;
use crate::syntax::ast::{ActionDecl, Cond, Quantifier, Term};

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
