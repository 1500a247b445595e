//! Ground atoms and goal literals: facts over concrete objects.

use crate::source::Span;

/// A fact over concrete objects: `on(kitchen_counter, obj0)`.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct GroundAtom {
    pub pred: String,
    pub args: Vec<String>,
}

impl GroundAtom {
    /// `on(kitchen_counter, obj0)`.
    pub fn text(&self) -> String {
        format!("{}({})", self.pred, self.args.join(", "))
    }
}

/// One conjunct of a member's goal: a fact that must hold (or, negated, must not).
#[derive(Clone, Debug, PartialEq)]
pub struct GoalLiteral {
    pub positive: bool,
    pub atom: GroundAtom,
    /// The goal fact in the problem file it was instantiated from.
    pub span: Span,
}
