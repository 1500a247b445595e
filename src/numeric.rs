//! Static numeric functions: the `fn-value` encoding the PDDL reader writes into the syntax tree,
//! and the numeric table a member's values are read into.
//!
//! Our languages have no numeric facts, so the PDDL reader writes `(= (f a) 6)` as the fact
//! `f(a, fn-value-6)` over an object of type `fn-value` (docs/reference/pddl.md, "Action costs").
//! Lowering a member decodes those facts once, with [`values_of`], into the instance's typed
//! [`NumericTable`], which the grounder's and the validator's costs read; nothing after lowering
//! parses a number out of an object name. The facts and objects themselves stay in the instance:
//! the `exists` conjunct that makes an action with an undefined cost inapplicable reads them, and
//! `irsc pddl export` writes them back as `(= (f a) 6)`.

use crate::model::{Instance, NumericTable};

/// The type of the objects that stand for the values of static numeric functions. A function
/// `(f ?x - t) - number` becomes the predicate `f(x: t, value: fn-value)`, an initial value
/// `(= (f a) 6)` the fact `f(a, fn-value-6)`, and `(increase (total-cost) (f ?x))` the
/// precondition conjunct `exists fn-value-1: fn-value: f(x, fn-value-1)` (an action whose cost is
/// undefined is inapplicable, as in PDDL), which lowering turns into the action's cost term.
/// `map_name` never produces these names (it never leaves a `-` before a digit), so they cannot
/// clash with the PDDL file's own.
pub const VALUE_TYPE: &str = "fn-value";

/// The object standing for a function value.
pub fn value_object(value: f64) -> String {
    format!("{VALUE_TYPE}-{value}")
}

/// The value a [`value_object`] stands for.
pub fn object_value(name: &str) -> Option<f64> {
    name.strip_prefix(VALUE_TYPE)?.strip_prefix('-')?.parse().ok()
}

/// The numeric table of a member: every initial fact whose last argument is an object of type
/// [`VALUE_TYPE`] gives its predicate (the function) the value of that object at the other
/// arguments.
pub fn values_of(instance: &Instance) -> NumericTable {
    let mut table = NumericTable::default();
    for fact in &instance.init {
        let Some((last, args)) = fact.args.split_last() else { continue };
        if instance.objects.get(last).map(String::as_str) != Some(VALUE_TYPE) {
            continue;
        }
        if let Some(value) = object_value(last) {
            table.insert(&fact.pred, args.to_vec(), value);
        }
    }
    table
}
