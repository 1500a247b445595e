//! Actions, their effects, costs and motion constraints, and auxiliary declarations.

use std::fmt;

use serde::Serialize;

use crate::ir::cond::{Atom, Cond, Term};
use crate::ir::{ActionId, Param, PredId};
use crate::source::Span;

/// Effects nested deeper than this are not walked; the parser bounds nesting well below it.
const MAX_DEPTH: usize = 128;

/// One effect of an action.
#[derive(Clone, Debug, PartialEq)]
pub enum Effect {
    Add(Atom),
    /// Deletes every matching fact; `_` matches any object.
    Delete(Atom),
    /// The variables take the slots `first_slot..first_slot + vars.len()`.
    Forall {
        vars: Vec<Param>,
        first_slot: u32,
        filter: Option<Box<Cond>>,
        body: Vec<Effect>,
        span: Span,
    },
}

/// Calls `visit` for every add (`true`) and delete (`false`) atom, nested ones included.
pub fn each_effect_atom(effects: &[Effect], visit: &mut dyn FnMut(&Atom, bool)) {
    fn walk(effects: &[Effect], visit: &mut dyn FnMut(&Atom, bool), depth: usize) {
        if depth > MAX_DEPTH {
            return;
        }
        for effect in effects {
            match effect {
                Effect::Add(atom) => visit(atom, true),
                Effect::Delete(atom) => visit(atom, false),
                Effect::Forall { body, .. } => walk(body, visit, depth + 1),
            }
        }
    }
    walk(effects, visit, 0);
}

/// A static numeric value an action's cost reads: `function(args)` (imported from PDDL, where
/// the function is a predicate with a trailing value argument).
#[derive(Clone, Debug, PartialEq)]
pub struct CostTerm {
    pub function: PredId,
    pub args: Vec<Term>,
}

/// An action's cost: a constant (1 unless written) plus the values of its cost terms.
#[derive(Clone, Debug, PartialEq)]
pub struct Cost {
    pub constant: f64,
    pub terms: Vec<CostTerm>,
    /// The `cost` clause, when written.
    pub span: Option<Span>,
}

/// The geometric constraints the motion planner implements.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum MotionKind {
    Grasp,
    Release,
    RestOn,
    Reach,
    Pour,
    HandOver,
}

impl MotionKind {
    /// Every kind, in the order the reference lists them.
    pub const ALL: [MotionKind; 6] = [
        MotionKind::Grasp,
        MotionKind::Release,
        MotionKind::RestOn,
        MotionKind::Reach,
        MotionKind::Pour,
        MotionKind::HandOver,
    ];

    /// The constraint as the domain language writes it.
    pub fn as_str(self) -> &'static str {
        match self {
            MotionKind::Grasp => "grasp",
            MotionKind::Release => "release",
            MotionKind::RestOn => "rest-on",
            MotionKind::Reach => "reach",
            MotionKind::Pour => "pour",
            MotionKind::HandOver => "hand-over",
        }
    }

    /// The number of arguments the constraint takes.
    pub fn arity(self) -> usize {
        match self {
            MotionKind::HandOver => 3,
            _ => 2,
        }
    }

    /// The kind written this way.
    pub fn from_name(name: &str) -> Option<MotionKind> {
        MotionKind::ALL.into_iter().find(|kind| kind.as_str() == name)
    }
}

/// `grasp(g, o)`: a motion constraint over the action's parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct Motion {
    pub kind: MotionKind,
    /// The parameter position each argument binds.
    pub args: Vec<usize>,
    pub span: Span,
}

/// A lifted action.
#[derive(Clone, Debug, PartialEq)]
pub struct Action {
    pub name: String,
    /// The parameters: slots `0..params.len()` of the precondition and effects.
    pub params: Vec<Param>,
    /// `True` when the action has no `pre` clause.
    pub pre: Cond,
    pub effects: Vec<Effect>,
    pub cost: Cost,
    pub motion: Vec<Motion>,
    /// The `effort ROLE` clause's role; `None` without one (or for an unknown role, which lowering
    /// reports): the step charges nothing in the reference effort.
    pub effort: Option<EffortRole>,
    pub span: Span,
    /// The action's name where it is declared, where lints point.
    pub name_span: Span,
}

/// An action's role in the reference effort; the names are the reference's action prefixes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum EffortRole {
    /// Moves an object (argument 2) to a target (argument 3), e.g. a loaded tray.
    Carry,
    /// Puts an object (argument 2) down on a target (argument 3).
    Place,
    /// Hands an object (argument 2) over at a target (argument 3); charged like `place`.
    Give,
    /// Moves the hand to an object (argument 2) and takes it.
    Pick,
    /// Moves the hand to an object (argument 2) without taking it.
    Reach,
    /// Moves the hand to a source (argument 3) to fill what it holds.
    Fill,
    /// Pours; the reference charges nothing.
    Pour,
    /// A helper takes an object over; the reference charges nothing.
    Hand,
}

impl EffortRole {
    /// Every role, in the order the reference lists its prefixes.
    pub const ALL: [EffortRole; 8] = [
        EffortRole::Carry,
        EffortRole::Place,
        EffortRole::Reach,
        EffortRole::Pick,
        EffortRole::Fill,
        EffortRole::Pour,
        EffortRole::Give,
        EffortRole::Hand,
    ];

    /// The role's word in the domain language.
    pub fn as_str(self) -> &'static str {
        match self {
            EffortRole::Carry => "carry",
            EffortRole::Place => "place",
            EffortRole::Give => "give",
            EffortRole::Pick => "pick",
            EffortRole::Reach => "reach",
            EffortRole::Fill => "fill",
            EffortRole::Pour => "pour",
            EffortRole::Hand => "hand",
        }
    }

    /// The role a word names, if any.
    pub fn from_name(name: &str) -> Option<EffortRole> {
        EffortRole::ALL.into_iter().find(|role| role.as_str() == name)
    }
}

impl fmt::Display for EffortRole {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// An auxiliary declaration: the object type that can share the work, how to prepare it and
/// the actions through which it shares.
#[derive(Clone, Debug, PartialEq)]
pub struct Auxiliary {
    pub name: String,
    /// The auxiliary's variable: slot 0 of `prepare` and of every rule about it.
    pub var: Param,
    /// The preparing sub-goal; bare atoms are facts to achieve, `init`/`goal` atoms ask the problem.
    pub prepare: Cond,
    /// The action subset for the preparing sub-problem (`None`: all actions).
    pub using: Option<Vec<ActionId>>,
    /// The actions through which the object shares the work.
    pub share: Vec<ActionId>,
    pub span: Span,
}
