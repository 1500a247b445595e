//! Conditions over resolved symbols: preconditions, sub-goals, rule conditions and filters.

use crate::ir::{Name, Param, PredId};
use crate::source::Span;
use crate::syntax::ast::{CmpOp, Qualifier, Quantifier};

/// A variable in scope: its slot in the binding environment, and its name for messages.
#[derive(Clone, Debug, PartialEq)]
pub struct Var {
    pub slot: u32,
    pub name: Name,
}

/// An argument: a variable, a named object (a constant or a problem object), or `_`.
#[derive(Clone, Debug, PartialEq)]
pub enum Term {
    Var(Var, Span),
    Object(Name, Span),
    /// Any object: allowed in delete effects and in `init`/`goal` queries.
    Wildcard(Span),
}

impl Term {
    pub fn span(&self) -> Span {
        match self {
            Term::Var(_, span) | Term::Object(_, span) | Term::Wildcard(span) => *span,
        }
    }
}

/// `[init|goal] pred(arg, ...)`.
#[derive(Clone, Debug, PartialEq)]
pub struct Atom {
    pub qualifier: Option<Qualifier>,
    pub pred: PredId,
    pub args: Vec<Term>,
    pub span: Span,
}

/// A numeric feature of a rule condition.
#[derive(Clone, Debug, PartialEq)]
pub enum Num {
    Number(f64, Span),
    /// How many bindings of the variables satisfy the filter.
    Count {
        vars: Vec<Param>,
        first_slot: u32,
        filter: Option<Box<Cond>>,
        span: Span,
    },
    /// The Euclidean distance in metres between two bodies' initial positions.
    Distance {
        from: Term,
        to: Term,
        span: Span,
    },
    /// The number of items whose goal differs from their start.
    Misplaced(Span),
}

/// A condition.
#[derive(Clone, Debug, PartialEq)]
pub enum Cond {
    True(Span),
    Atom(Atom),
    /// `a = b` or (with `negated`) `a != b`. The terms are boxed: an equality is rare in rules
    /// and actions, and two inline terms made it the largest variant, the size of every `Cond`.
    Equal {
        left: Box<Term>,
        right: Box<Term>,
        negated: bool,
        span: Span,
    },
    /// The operands are boxed: a number is large, and most conditions are no comparison.
    Compare {
        left: Box<Num>,
        op: CmpOp,
        right: Box<Num>,
        span: Span,
    },
    Not(Box<Cond>, Span),
    And(Vec<Cond>, Span),
    Or(Vec<Cond>, Span),
    /// The variables take the slots `first_slot..first_slot + vars.len()`.
    Quant {
        quant: Quantifier,
        vars: Vec<Param>,
        first_slot: u32,
        filter: Option<Box<Cond>>,
        body: Box<Cond>,
        span: Span,
    },
}

impl Cond {
    pub fn span(&self) -> Span {
        match self {
            Cond::True(span) | Cond::Not(_, span) | Cond::And(_, span) | Cond::Or(_, span) => *span,
            Cond::Atom(atom) => atom.span,
            Cond::Equal { span, .. } | Cond::Compare { span, .. } | Cond::Quant { span, .. } => *span,
        }
    }

    /// The top-level conjuncts without `true` (a non-conjunction is its own single conjunct), in
    /// the written order. An iterator, not a list: the lints and the decision walk every rule's
    /// conjuncts, and a list per walk was a measurable share of checking 10,000 rules.
    pub fn conjuncts(&self) -> Conjuncts<'_> {
        match self {
            Cond::And(items, _) => Conjuncts { single: None, current: items.iter(), outer: Vec::new() },
            Cond::True(_) => Conjuncts { single: None, current: [].iter(), outer: Vec::new() },
            other => Conjuncts { single: Some(other), current: [].iter(), outer: Vec::new() },
        }
    }
}

/// The iterator of [`Cond::conjuncts`]: nested `and`s are flattened with a stack of the outer
/// lists, which stays empty (allocates nothing) unless a conjunct is itself an `and`.
#[derive(Clone, Debug)]
pub struct Conjuncts<'c> {
    single: Option<&'c Cond>,
    current: std::slice::Iter<'c, Cond>,
    outer: Vec<std::slice::Iter<'c, Cond>>,
}

impl<'c> Iterator for Conjuncts<'c> {
    type Item = &'c Cond;

    fn next(&mut self) -> Option<&'c Cond> {
        if let Some(single) = self.single.take() {
            return Some(single);
        }
        loop {
            match self.current.next() {
                Some(Cond::And(items, _)) => {
                    let outer = std::mem::replace(&mut self.current, items.iter());
                    self.outer.push(outer);
                }
                Some(Cond::True(_)) => {}
                Some(other) => return Some(other),
                None => self.current = self.outer.pop()?,
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn atom(pred: u32) -> Cond {
        Cond::Atom(Atom { qualifier: None, pred: PredId(pred), args: Vec::new(), span: Span::default() })
    }

    fn and(items: Vec<Cond>) -> Cond {
        Cond::And(items, Span::default())
    }

    fn preds(cond: &Cond) -> Vec<u32> {
        cond.conjuncts()
            .map(|c| match c {
                Cond::Atom(a) => a.pred.0,
                _ => u32::MAX,
            })
            .collect()
    }

    #[test]
    fn conjuncts_flatten_nested_ands_in_written_order_and_drop_true() {
        let t = Cond::True(Span::default());
        let cond = and(vec![atom(1), and(vec![t.clone(), and(vec![atom(2), atom(3)]), atom(4)]), and(vec![]), atom(5)]);
        assert_eq!(preds(&cond), vec![1, 2, 3, 4, 5]);
        assert_eq!(preds(&atom(7)), vec![7]);
        assert!(preds(&t).is_empty());
        assert!(preds(&and(vec![t.clone(), and(vec![t])])).is_empty());
        // A disjunction is one conjunct, not flattened.
        let or = Cond::Or(vec![atom(1), atom(2)], Span::default());
        assert_eq!(or.conjuncts().count(), 1);
    }
}
