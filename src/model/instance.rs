//! One concrete member of a problem family: the objects, facts, goal and scene the planner works on.

use std::collections::BTreeMap;

use crate::model::{Body, GoalLiteral, GroundAtom, Robot};

/// An object of a member by its position in [`Instance::objects`] (name order, domain constants
/// included): how the decision names the auxiliary objects it avoids and grounding the objects a
/// ground action binds, so planning leaves avoided objects out without comparing names.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct ObjectId(pub u32);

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
    /// Static numeric function values (PDDL's `(= (f a) 6)`), which action costs read.
    pub values: NumericTable,
}

/// Static numeric function values: function → argument objects → value.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct NumericTable {
    values: BTreeMap<String, BTreeMap<Vec<String>, f64>>,
}

impl NumericTable {
    /// Sets the value of `function(args)`; a second value for the same arguments replaces the first.
    pub fn insert(&mut self, function: &str, args: Vec<String>, value: f64) {
        self.values.entry(function.to_string()).or_default().insert(args, value);
    }

    /// The value of `function(args)`, if it has one.
    pub fn get(&self, function: &str, args: &[String]) -> Option<f64> {
        self.values.get(function)?.get(args).copied()
    }

    /// Every `(function, args, value)`, sorted by function, then arguments.
    pub fn iter(&self) -> impl Iterator<Item = (&str, &[String], f64)> {
        self.values.iter().flat_map(|(function, by_args)| {
            by_args.iter().map(move |(args, value)| (function.as_str(), args.as_slice(), *value))
        })
    }

    /// True when no function has a value.
    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }
}

impl Instance {
    /// The ids of the member's objects, `(name, id)` in name order.
    pub fn object_ids(&self) -> impl Iterator<Item = (&str, ObjectId)> {
        self.objects.keys().zip(0u32..).map(|(name, id)| (name.as_str(), ObjectId(id)))
    }

    /// The name of the object with id `id`.
    pub fn object_name(&self, id: ObjectId) -> Option<&str> {
        self.objects.keys().nth(id.0 as usize).map(String::as_str)
    }

    /// The body declared `of` object `object` (lowering admits at most one per object).
    pub fn body_of(&self, object: &str) -> Option<&Body> {
        self.bodies.iter().find(|body| body.object.as_deref() == Some(object))
    }

    /// Every body that is an object, as `(object, body)` in declaration order.
    pub fn object_bodies(&self) -> impl Iterator<Item = (&str, &crate::model::Body)> {
        self.bodies.iter().filter_map(|body| body.object.as_deref().map(|object| (object, body)))
    }
}
