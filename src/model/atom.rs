//! Ground atoms and literals: facts over concrete objects, and goal literals with their spans.

use std::ops::Deref;

use serde::Serialize;

use crate::source::Span;

/// A fact over concrete objects: `on(kitchen_counter, obj0)`.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize)]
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

/// A ground atom that must hold or, negated, must not: a goal conjunct or a literal of a Ψ
/// sub-goal. Serialised flat, `{"positive": true, "pred": "on", "args": ["tray", "obj0"]}`.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize)]
pub struct Literal {
    pub positive: bool,
    #[serde(flatten)]
    pub atom: GroundAtom,
}

impl Literal {
    /// `on(tray, obj0)` / `not on(tray, obj0)`.
    pub fn text(&self) -> String {
        if self.positive {
            self.atom.text()
        } else {
            format!("not {}", self.atom.text())
        }
    }

    /// The literal with its sign flipped.
    pub fn negated(self) -> Literal {
        Literal { positive: !self.positive, atom: self.atom }
    }
}

/// One conjunct of a member's goal: the literal and the goal fact in the problem file it was
/// instantiated from, which lints point at.
#[derive(Clone, Debug, PartialEq)]
pub struct GoalLiteral {
    pub literal: Literal,
    pub span: Span,
}

/// A goal literal reads as its literal (`goal.positive`, `goal.atom`): the span is provenance,
/// wanted only where a message points at the goal.
impl Deref for GoalLiteral {
    type Target = Literal;

    fn deref(&self) -> &Literal {
        &self.literal
    }
}
