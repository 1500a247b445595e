//! Number and conjunct helpers of the messages and comparison keys; the one-line text of
//! conditions, atoms and terms is the formatter's ([`crate::fmt::cond_text`] and its siblings).

use crate::syntax::ast::Cond;

/// Formats a float the way the languages write numbers (`3`, `0.5`, `-2.25`).
pub fn float_text(value: f64) -> String {
    if value.fract() == 0.0 && value.abs() < 1e15 {
        format!("{}", value as i64)
    } else {
        format!("{value}")
    }
}

/// The conjuncts of a condition, nested `and`s flattened and `true` dropped.
pub fn conjuncts(cond: &Cond) -> Vec<&Cond> {
    let mut out = Vec::new();
    let mut stack = vec![cond];
    while let Some(next) = stack.pop() {
        match next {
            Cond::And(items, _) => stack.extend(items.iter().rev()),
            Cond::True(_) => {}
            other => out.push(other),
        }
    }
    out
}
