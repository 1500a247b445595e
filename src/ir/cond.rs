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
    /// `a = b` or (with `negated`) `a != b`.
    Equal {
        left: Term,
        right: Term,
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

    /// The top-level conjuncts without `true` (a non-conjunction is its own single conjunct).
    pub fn conjuncts(&self) -> Vec<&Cond> {
        let mut out = Vec::new();
        let mut stack = vec![self];
        // Iterative, so no depth bound is needed; the order is the written order.
        while let Some(cond) = stack.pop() {
            match cond {
                Cond::And(items, _) => stack.extend(items.iter().rev()),
                Cond::True(_) => {}
                other => out.push(other),
            }
        }
        out
    }
}
