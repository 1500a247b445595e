//! One concrete member of a problem family: the objects, facts, goal and scene the planner works on.

use std::collections::BTreeMap;

use crate::model::{Body, GoalLiteral, GroundAtom, Robot};

/// One concrete member of a problem family: what the planner works on.
#[derive(Clone, Debug, PartialEq)]
pub struct Instance {
    pub problem: String,
    /// The member's name, e.g. `n=3,goal=dining,tray=counter`.
    pub member: String,
    /// `(parameter, label)` in declaration order.
    pub params: Vec<(String, String)>,
    /// Every object of the member, domain constants included: name → type.
    pub objects: BTreeMap<String, String>,
    /// The problem's own objects in declaration order (domain constants are not repeated here);
    /// breadth-first search tries objects in this order.
    pub order: Vec<String>,
    /// The initial state, sorted and without duplicates.
    pub init: Vec<GroundAtom>,
    /// The goal conjunction in declaration order, without duplicates.
    pub goal: Vec<GoalLiteral>,
    pub bodies: Vec<Body>,
    pub robots: Vec<Robot>,
    /// The names objects and bodies have in datasets and feature names (`alias` items):
    /// own name → alias. Names without an alias are absent.
    pub aliases: BTreeMap<String, String>,
}
