//! The one condition evaluator: rule conditions, `prepare` queries, features, lints and problem
//! goal filters, all lowered to the IR, over a member's initial state, goal and scene.

use std::cell::Cell;
use std::collections::BTreeMap;

use crate::ir::types::TypeTable;
use crate::ir::{
    self,
    enumerate::{each_combination, Enumerated, Overflow},
};
use crate::model::Instance;
use crate::syntax::ast::{CmpOp, Qualifier, Quantifier};

/// Conditions nested deeper than this evaluate to false; the parser bounds nesting well below it.
const MAX_DEPTH: usize = 128;

/// Quantifiers and counts over more bindings than this stop early (a guard against runaway
/// families, far above any bundled task).
const MAX_BINDINGS: usize = 1_000_000;

/// An indexed view of one member: facts by predicate, objects by type, body positions.
#[derive(Debug)]
pub struct World<'a> {
    init: crate::hash::Map<&'a str, Vec<&'a [String]>>,
    goal: crate::hash::Map<&'a str, Vec<&'a [String]>>,
    by_type: BTreeMap<&'a str, Vec<&'a str>>,
    bodies: crate::hash::Map<&'a str, [f64; 3]>,
    misplaced: usize,
    /// Evaluation steps (a condition evaluated, a binding visited) left before an evaluation
    /// stops with an [`Overflow`]: unlimited unless a caller with a budget sets it
    /// ([`World::limit_steps`]), as the lints do.
    steps_left: Cell<u64>,
}

impl Default for World<'_> {
    fn default() -> Self {
        World {
            init: crate::hash::Map::default(),
            goal: crate::hash::Map::default(),
            by_type: BTreeMap::new(),
            bodies: crate::hash::Map::default(),
            misplaced: 0,
            steps_left: Cell::new(u64::MAX),
        }
    }
}

impl<'a> World<'a> {
    /// Indexes a member for evaluation. Objects are grouped under every type they belong to.
    pub fn new(instance: &'a Instance, types: &'a TypeTable) -> World<'a> {
        let mut world = World::default();
        for atom in &instance.init {
            world.init.entry(atom.pred.as_str()).or_default().push(atom.args.as_slice());
        }
        for literal in instance.goal.iter().filter(|l| l.positive) {
            world.goal.entry(literal.atom.pred.as_str()).or_default().push(literal.atom.args.as_slice());
        }
        for (name, ty) in &instance.objects {
            for ancestor in types.ancestors(ty) {
                world.by_type.entry(ancestor).or_default().push(name.as_str());
            }
            if !types.contains(ty) {
                world.by_type.entry(ty.as_str()).or_default().push(name.as_str());
            }
        }
        // `distance` reads the reference coordinates, like the reference effort: the learned
        // rules and the datasets are the reference's (docs/reference/effort.md).
        for (object, body) in instance.object_bodies() {
            world.bodies.insert(object, body.reference);
        }
        world.misplaced = misplaced(instance);
        world
    }

    /// Builds a world from loose parts (used while a member is still being instantiated).
    pub fn from_parts(
        init: &'a [crate::model::GroundAtom],
        goal: &'a [crate::model::GroundAtom],
        objects: &'a BTreeMap<String, String>,
        types: &'a TypeTable,
    ) -> World<'a> {
        let mut world = World::default();
        for atom in init {
            world.init.entry(atom.pred.as_str()).or_default().push(atom.args.as_slice());
        }
        for atom in goal {
            world.goal.entry(atom.pred.as_str()).or_default().push(atom.args.as_slice());
        }
        for (name, ty) in objects {
            for ancestor in types.ancestors(ty) {
                world.by_type.entry(ancestor).or_default().push(name.as_str());
            }
        }
        world
    }

    /// The member's objects (constants included) of a type, subtypes included, sorted by name.
    pub fn objects_of(&self, ty: &str) -> &[&'a str] {
        self.by_type.get(ty).map_or(&[], Vec::as_slice)
    }

    /// Allows the evaluations that follow `steps` steps in all; past them an evaluation is an
    /// [`Overflow`] (with `steps_left() == 0`), so a caller's work budget bounds it.
    pub fn limit_steps(&self, steps: u64) {
        self.steps_left.set(steps);
    }

    /// The steps left of the allowance of [`World::limit_steps`].
    pub fn steps_left(&self) -> u64 {
        self.steps_left.get()
    }

    /// Takes one step; an exhausted allowance is an overflow.
    fn step(&self) -> Result<(), Overflow> {
        match self.steps_left.get() {
            0 => Err(Overflow { limit: MAX_BINDINGS }),
            left => {
                self.steps_left.set(left - 1);
                Ok(())
            }
        }
    }
}

/// Applies a comparison operator.
pub fn compare(a: f64, op: CmpOp, b: f64) -> bool {
    match op {
        CmpOp::Lt => a < b,
        CmpOp::Le => a <= b,
        CmpOp::Gt => a > b,
        CmpOp::Ge => a >= b,
        CmpOp::Eq => a == b,
        CmpOp::Ne => a != b,
    }
}

/// The number of objects `o` in a positive binary goal fact `p(s, o)` whose initial state has no
/// `p(s, o)` (they start elsewhere, or nowhere).
pub fn misplaced(instance: &Instance) -> usize {
    let init: std::collections::BTreeSet<(&str, &[String])> =
        instance.init.iter().map(|a| (a.pred.as_str(), a.args.as_slice())).collect();
    let mut objects: std::collections::BTreeSet<&str> = std::collections::BTreeSet::new();
    for literal in instance.goal.iter().filter(|l| l.positive) {
        if let [_, object] = literal.atom.args.as_slice() {
            if !init.contains(&(literal.atom.pred.as_str(), literal.atom.args.as_slice())) {
                objects.insert(object.as_str());
            }
        }
    }
    objects.len()
}

/// The objects bound to a condition's slots, in slot order.
pub type Env<'e> = Vec<&'e str>;

impl<'a> World<'a> {
    /// Evaluates an IR condition with `env` holding the objects of the slots in scope. Bare atoms
    /// ask the initial state, as in rule conditions and problem filters. A quantifier or count
    /// over more than `MAX_BINDINGS` bindings has no defined value: that is an [`Overflow`], never a
    /// guess.
    pub fn truth<'e>(&self, domain: &ir::Domain, cond: &'e ir::Cond, env: &mut Env<'e>) -> Result<bool, Overflow>
    where
        'a: 'e,
    {
        self.truth_at(domain, cond, env, 0)
    }

    fn truth_at<'e>(
        &self,
        domain: &ir::Domain,
        cond: &'e ir::Cond,
        env: &mut Env<'e>,
        depth: usize,
    ) -> Result<bool, Overflow>
    where
        'a: 'e,
    {
        if depth > MAX_DEPTH {
            return Ok(false);
        }
        self.step()?;
        Ok(match cond {
            ir::Cond::True(_) => true,
            ir::Cond::Atom(atom) => {
                let pred = domain.pred_name(atom.pred);
                let facts = match atom.qualifier {
                    Some(Qualifier::Goal) => self.goal.get(pred),
                    Some(Qualifier::Init) | None => self.init.get(pred),
                };
                let Some(facts) = facts else { return Ok(false) };
                let pattern: Vec<Option<&str>> = atom.args.iter().map(|t| slot_value(t, env)).collect();
                facts.iter().any(|args| {
                    args.len() == pattern.len() && args.iter().zip(&pattern).all(|(a, p)| p.is_none_or(|p| p == a))
                })
            }
            ir::Cond::Equal { left, right, negated, .. } => {
                let equal = match (slot_value(left, env), slot_value(right, env)) {
                    (Some(a), Some(b)) => a == b,
                    _ => true,
                };
                equal != *negated
            }
            ir::Cond::Compare { left, op, right, .. } => {
                match (self.value_at(domain, left, env, depth)?, self.value_at(domain, right, env, depth)?) {
                    (Some(a), Some(b)) => compare(a, *op, b),
                    _ => false,
                }
            }
            ir::Cond::Not(inner, _) => !self.truth_at(domain, inner, env, depth + 1)?,
            ir::Cond::And(items, _) => {
                for item in items {
                    if !self.truth_at(domain, item, env, depth + 1)? {
                        return Ok(false);
                    }
                }
                true
            }
            ir::Cond::Or(items, _) => {
                for item in items {
                    if self.truth_at(domain, item, env, depth + 1)? {
                        return Ok(true);
                    }
                }
                false
            }
            ir::Cond::Quant { quant, vars, first_slot, filter, body, .. } => {
                let forall = matches!(quant, Quantifier::Forall);
                // The result once a binding decides the quantifier: a counterexample of `forall`,
                // a witness of `exists`.
                let mut decided = false;
                let end = self.each_env(vars, *first_slot, env, &mut |env| {
                    if let Some(filter) = filter {
                        if !self.truth_at(domain, filter, env, depth + 1)? {
                            return Ok(true);
                        }
                    }
                    let go_on = self.truth_at(domain, body, env, depth + 1)? == forall;
                    decided |= !go_on;
                    Ok(go_on)
                })?;
                if decided {
                    !forall
                } else if end == Enumerated::Overflow {
                    return Err(Overflow { limit: MAX_BINDINGS });
                } else {
                    forall
                }
            }
        })
    }

    /// The value of a numeric feature; `Ok(None)` when it is undefined (distance to a missing body).
    pub fn value<'e>(&self, domain: &ir::Domain, num: &'e ir::Num, env: &mut Env<'e>) -> Result<Option<f64>, Overflow>
    where
        'a: 'e,
    {
        self.value_at(domain, num, env, 0)
    }

    fn value_at<'e>(
        &self,
        domain: &ir::Domain,
        num: &'e ir::Num,
        env: &mut Env<'e>,
        depth: usize,
    ) -> Result<Option<f64>, Overflow>
    where
        'a: 'e,
    {
        Ok(match num {
            ir::Num::Number(value, _) => Some(*value),
            ir::Num::Misplaced(_) => Some(self.misplaced as f64),
            ir::Num::Distance { from, to, .. } => {
                let body = |term: &ir::Term| slot_value(term, env).and_then(|name| self.bodies.get(name));
                match (body(from), body(to)) {
                    (Some(a), Some(b)) => {
                        let squared: f64 = a.iter().zip(b.iter()).map(|(x, y)| (x - y) * (x - y)).sum();
                        Some(squared.sqrt())
                    }
                    _ => None,
                }
            }
            ir::Num::Count { vars, first_slot, filter, .. } => {
                if filter.is_none() {
                    if let [var] = vars.as_slice() {
                        return Ok(Some(self.objects_of(&var.ty).len() as f64));
                    }
                }
                let mut count = 0usize;
                let end = self.each_env(vars, *first_slot, env, &mut |env| {
                    count +=
                        usize::from(filter.as_ref().map_or(Ok(true), |f| self.truth_at(domain, f, env, depth + 1))?);
                    Ok(true)
                })?;
                if end == Enumerated::Overflow {
                    return Err(Overflow { limit: MAX_BINDINGS });
                }
                Some(count as f64)
            }
        })
    }

    /// Calls `visit` with `env` extended by every binding of `vars` (slots from `first_slot`) to
    /// objects of their types, until it returns `Ok(false)`; `env` is restored afterwards. An error
    /// from `visit` ends the enumeration and is returned.
    fn each_env<'e>(
        &self,
        vars: &[ir::Param],
        first_slot: u32,
        env: &mut Env<'e>,
        visit: &mut dyn FnMut(&mut Env<'e>) -> Result<bool, Overflow>,
    ) -> Result<Enumerated, Overflow>
    where
        'a: 'e,
    {
        let domains: Vec<&[&'a str]> = vars.iter().map(|v| self.objects_of(&v.ty)).collect();
        let base = first_slot as usize;
        let saved: Vec<&'e str> = env.get(base..).map(<[&str]>::to_vec).unwrap_or_default();
        let mut failure = None;
        let end = each_combination(&domains, MAX_BINDINGS, &mut |objects| {
            env.truncate(base);
            env.extend(objects.iter().map(|o| -> &'e str { o }));
            self.step().and_then(|()| visit(env)).unwrap_or_else(|overflow| {
                failure = Some(overflow);
                false
            })
        });
        env.truncate(base);
        env.extend(saved);
        match failure {
            Some(overflow) => Err(overflow),
            None => Ok(end),
        }
    }
}

/// The object a term stands for: a slot's object, or the named object; `None` for `_` (and for a
/// slot out of scope, which lowering never produces).
pub(crate) fn slot_value<'e>(term: &'e ir::Term, env: &[&'e str]) -> Option<&'e str> {
    match term {
        ir::Term::Var(var, _) => env.get(var.slot as usize).copied(),
        ir::Term::Object(name, _) => Some(&**name),
        ir::Term::Wildcard(_) => None,
    }
}
