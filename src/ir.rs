//! The typed intermediate representation `lower` produces and every later stage reads.
//!
//! The AST says what was written; the IR says what it means. Names are resolved: predicates to
//! [`PredId`]s, variables to binding slots ([`Term::Var`]), actions named by auxiliaries to
//! [`ActionId`]s, motion constraints to closed kinds over parameter positions. Spans stay on the
//! nodes (the IR's source map), so lints and runtime errors still point at text.
//!
//! A slot is a variable's position in the binding environment of its item: an action's
//! parameters are slots `0..n` and every quantifier pushes its variables after the slots in
//! scope, so an evaluator keeps one `Vec` of objects and truncates it when a quantifier ends.
//! An auxiliary's `prepare` and a rule's `when` have the auxiliary's variable in slot 0.

pub mod action;
pub mod cond;
pub mod enumerate;
pub mod rule;
pub mod types;

use std::collections::BTreeMap;

pub use action::{Action, Auxiliary, Cost, CostTerm, Effect, EffortRole, Motion, MotionKind};
pub use cond::{Atom, Cond, Num, Term, Var};
pub use rule::{Rule, RuleSet};
pub use types::{TypeTable, ROOT_TYPE};

use crate::source::Span;

/// A predicate of the domain, by its position in [`Domain::predicates`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct PredId(pub u32);

/// An action of the domain, by its position in [`Domain::actions`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct ActionId(pub u32);

/// An auxiliary declaration of the domain, by its position in [`Domain::auxiliaries`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct AuxId(pub u32);

/// A name the IR repeats many times (variables, objects, types): shared, not copied, so 10,000
/// rules naming the same objects hold one string per name.
pub type Name = std::sync::Arc<str>;

/// A typed parameter or quantified variable: `o: item`.
#[derive(Clone, Debug, PartialEq)]
pub struct Param {
    pub name: Name,
    /// The declared type (the root type when the declared one is unknown, which lowering reports).
    pub ty: Name,
    pub span: Span,
}

/// A predicate with its typed parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct Predicate {
    pub name: String,
    pub params: Vec<Param>,
    pub span: Span,
}

/// The lowered domain: what grounding, validation, the decision and Ψ read.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Domain {
    pub name: String,
    /// False when the unit has no domain file.
    pub declared: bool,
    pub types: TypeTable,
    /// Predicates in declaration order (a duplicate declaration keeps the first).
    pub predicates: Vec<Predicate>,
    /// Constants in declaration order: `(name, type)`.
    pub constants: Vec<(String, String)>,
    /// Actions in declaration order.
    pub actions: Vec<Action>,
    /// Auxiliary declarations in declaration order.
    pub auxiliaries: Vec<Auxiliary>,
    by_name: BTreeMap<String, PredId>,
}

impl Domain {
    /// An empty domain of this name.
    pub fn new(name: &str) -> Domain {
        Domain { name: name.to_string(), declared: true, ..Domain::default() }
    }

    /// The predicate with this id.
    pub fn predicate(&self, id: PredId) -> Option<&Predicate> {
        self.predicates.get(id.0 as usize)
    }

    /// The name of a predicate (empty for an id of another domain).
    pub fn pred_name(&self, id: PredId) -> &str {
        self.predicate(id).map_or("", |p| p.name.as_str())
    }

    /// The id of the predicate of this name.
    pub fn pred_id(&self, name: &str) -> Option<PredId> {
        self.by_name.get(name).copied()
    }

    /// Declares a predicate; a second declaration of a name keeps the first (lowering reports it).
    pub fn declare_pred(&mut self, name: &str, params: Vec<Param>, span: Span) -> PredId {
        if let Some(id) = self.by_name.get(name) {
            return *id;
        }
        let id = PredId(self.predicates.len() as u32);
        self.predicates.push(Predicate { name: name.to_string(), params, span });
        self.by_name.insert(name.to_string(), id);
        id
    }

    /// The action with this id.
    pub fn action(&self, id: ActionId) -> Option<&Action> {
        self.actions.get(id.0 as usize)
    }

    /// The action of this name.
    pub fn action_named(&self, name: &str) -> Option<(ActionId, &Action)> {
        self.actions.iter().enumerate().find(|(_, a)| a.name == name).map(|(i, a)| (ActionId(i as u32), a))
    }

    /// The auxiliary declaration with this id.
    pub fn auxiliary(&self, id: AuxId) -> Option<&Auxiliary> {
        self.auxiliaries.get(id.0 as usize)
    }

    /// The auxiliary declaration of this name.
    pub fn auxiliary_named(&self, name: &str) -> Option<AuxId> {
        self.auxiliaries.iter().position(|a| a.name == name).map(|i| AuxId(i as u32))
    }

    /// The predicates some action adds or deletes: the fluent ones (the others are static).
    pub fn fluents(&self) -> Vec<bool> {
        let mut fluent = vec![false; self.predicates.len()];
        for action in &self.actions {
            action::each_effect_atom(&action.effects, &mut |atom, _| {
                if let Some(slot) = fluent.get_mut(atom.pred.0 as usize) {
                    *slot = true;
                }
            });
        }
        fluent
    }
}
