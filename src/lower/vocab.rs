//! The resolved vocabulary of a domain: the symbol table problems and rules are checked against.
//!
//! It sits apart from `lower::domain` (which builds it) so that the resolver (`lower::cond`),
//! which reads it, and the domain lowering, which uses the resolver, form no cycle.

use std::collections::BTreeMap;

use crate::ir::types::TypeTable;

/// The resolved vocabulary of a domain: what problems and rules are checked against.
#[derive(Clone, Debug, Default)]
pub struct Domain {
    pub name: String,
    /// False when the unit has no domain file: then names cannot be checked at all.
    pub declared: bool,
    pub types: TypeTable,
    /// Constant name → type.
    pub constants: BTreeMap<String, String>,
    /// Predicate name → parameters `(name, type)`.
    pub predicates: BTreeMap<String, Vec<(String, String)>>,
    /// Action name → parameters `(name, type)`.
    pub actions: BTreeMap<String, Vec<(String, String)>>,
    /// Auxiliary name → the type of its variable.
    pub auxiliaries: BTreeMap<String, String>,
}

impl Domain {
    /// The constants and objects-to-be: every type's declared constants, by type (subtypes
    /// included), sorted.
    pub fn constants_of(&self, ty: &str) -> Vec<&str> {
        self.constants.iter().filter(|(_, t)| self.types.is_subtype(t, ty)).map(|(n, _)| n.as_str()).collect()
    }
}
