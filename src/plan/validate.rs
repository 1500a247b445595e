//! The plan validator: replays a plan against the lifted domain semantics.
//!
//! The validator is deliberately independent of the grounder and the search: it reads the action
//! bodies from the domain's AST and evaluates them directly on the instance's objects and a set
//! of ground facts, so a bug in grounding cannot hide itself by also being in the check.
//! docs/reference/validation.md states the semantics and the messages.
//! Integration tests: validate.

pub mod plan_file;

use std::collections::{BTreeMap, BTreeSet};
use std::fmt;

use crate::fmt::cond_text;
use crate::lower::text::float_text;
use crate::lower::Domain;
use crate::model::Step;
use crate::model::{GroundAtom, Instance};
use crate::syntax::ast::{self, ActionDecl, Cond, DomainItem, Effect, NumExpr, Qualifier, Quantifier, Term, TypedVar};

pub use plan_file::{parse_plan, plan_text, PlanParseError};

/// Conditions and effects nested deeper than this are rejected instead of risking the stack; the
/// parser already bounds nesting well below it.
const MAX_DEPTH: usize = 256;

/// A ground state: the facts that hold (closed world: every other fact is false).
pub type State = BTreeSet<GroundAtom>;

/// A plan that replays without error and reaches the goal.
#[derive(Clone, Debug, PartialEq)]
pub struct Validated {
    /// The sum of the steps' action costs (an action without `cost` costs 1).
    pub cost: f64,
    /// The number of steps replayed.
    pub steps: usize,
    /// The state after the last step.
    pub final_state: State,
}

/// Why a plan is not valid.
#[derive(Clone, Debug, PartialEq)]
pub enum FailureKind {
    /// The step names no action of the domain.
    UnknownAction,
    /// Wrong number of arguments, an argument that is no object of the instance, or an object of
    /// the wrong type.
    BadArguments,
    /// The precondition is false; `conjunct` is the first false top-level conjunct, ground.
    PreconditionFalse { conjunct: String },
    /// The plan ends with these goal literals unmet (all of them, in goal order).
    GoalNotReached { unmet: Vec<String> },
    /// The action uses a construct the validator cannot evaluate on a state (e.g. `distance`).
    Unsupported,
}

/// The first thing wrong with a plan.
#[derive(Clone, Debug, PartialEq)]
pub struct Failure {
    /// The failing step, 1-based; `None` when the plan replays but misses the goal.
    pub step: Option<usize>,
    /// The failing step as text, `(place pr2R obj0 tray)`; empty for a missed goal.
    pub action: String,
    pub kind: FailureKind,
    /// The message after the step, e.g. ``precondition `holding(pr2R, obj0)` is false``.
    pub detail: String,
}

impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.step {
            Some(step) => write!(f, "step {step} `{}`: {}", self.action, self.detail),
            None => write!(f, "{}", self.detail),
        }
    }
}

impl std::error::Error for Failure {}

/// Replays `plan` from the instance's initial state and checks that it reaches the goal.
///
/// `domain_ast` supplies the action bodies, `domain` the type hierarchy, `instance` the objects,
/// the initial state and the goal.
pub fn validate(
    domain_ast: &ast::DomainFile,
    domain: &Domain,
    instance: &Instance,
    plan: &[Step],
) -> Result<Validated, Failure> {
    // The first declaration of a name wins, as in lowering, which reports the duplicate.
    let mut actions: BTreeMap<&str, &ActionDecl> = BTreeMap::new();
    for item in &domain_ast.items {
        if let DomainItem::Action(action) = item {
            actions.entry(action.name.name.as_str()).or_insert(action);
        }
    }
    let ctx = Ctx { domain, instance };
    let mut state: State = instance.init.iter().cloned().collect();
    let mut cost = 0.0;
    for (index, step) in plan.iter().enumerate() {
        let number = index + 1;
        let shown = shown_step(&ctx, actions.keys().copied(), step).text();
        let fail =
            |kind: FailureKind, detail: String| Failure { step: Some(number), action: shown.clone(), kind, detail };
        let Some(action) = resolve_name(&step.action, actions.keys().copied()).and_then(|name| actions.get(name))
        else {
            return Err(fail(
                FailureKind::UnknownAction,
                format!("unknown action `{}` in domain `{}`", step.action, domain_ast.name.name),
            ));
        };
        let env = bind_arguments(&ctx, action, step).map_err(|detail| fail(FailureKind::BadArguments, detail))?;
        if let Some(pre) = &action.pre {
            for conjunct in crate::lower::text::conjuncts(pre) {
                match ctx.holds(&state, conjunct, &env, 0) {
                    Ok(true) => {}
                    Ok(false) => {
                        let text = ground_text(conjunct, &env);
                        return Err(fail(
                            FailureKind::PreconditionFalse { conjunct: text.clone() },
                            format!("precondition `{text}` is false"),
                        ));
                    }
                    Err(why) => return Err(fail(FailureKind::Unsupported, why)),
                }
            }
        }
        let mut deletes = Vec::new();
        let mut adds = Vec::new();
        ctx.collect_effects(&state, &action.effects, &env, &mut deletes, &mut adds, 0)
            .map_err(|why| fail(FailureKind::Unsupported, why))?;
        // All deletes of the step go first, then all adds: a fact both deleted and added holds.
        state.retain(|fact| !deletes.iter().any(|pattern| pattern.matches(fact)));
        state.extend(adds);
        cost += crate::numeric::step_cost(action, &|var| env.get(var).cloned(), &instance.init);
    }
    let unmet: Vec<String> = instance
        .goal
        .iter()
        .filter(|literal| state.contains(&literal.atom) != literal.positive)
        .map(|literal| if literal.positive { literal.atom.text() } else { format!("not {}", literal.atom.text()) })
        .collect();
    if !unmet.is_empty() {
        let listed = unmet.iter().map(|text| format!("`{text}`")).collect::<Vec<_>>().join(", ");
        let (noun, verb) = if unmet.len() == 1 { ("literal", "is") } else { ("literals", "are") };
        return Err(Failure {
            step: None,
            action: String::new(),
            detail: format!("goal not reached after {} steps: goal {noun} {listed} {verb} false", plan.len()),
            kind: FailureKind::GoalNotReached { unmet },
        });
    }
    Ok(Validated { cost, steps: plan.len(), final_state: state })
}

/// The name itself if it is known, else the one known name equal to it ignoring case (IPC plans
/// are often written in a different case than the domain).
fn resolve_name<'a>(name: &str, known: impl Iterator<Item = &'a str> + Clone) -> Option<&'a str> {
    if let Some(exact) = known.clone().find(|candidate| *candidate == name) {
        return Some(exact);
    }
    let mut folded = known.filter(|candidate| candidate.eq_ignore_ascii_case(name));
    match (folded.next(), folded.next()) {
        (Some(only), None) => Some(only),
        _ => None,
    }
}

/// The step with the names that resolve spelled as the domain and the problem spell them, so
/// that messages about a lowercased IPC plan show `pr2R`, not `pr2r`.
fn shown_step<'a>(ctx: &Ctx<'_>, actions: impl Iterator<Item = &'a str> + Clone, step: &Step) -> Step {
    let objects = ctx.instance.objects.keys().map(String::as_str);
    Step {
        action: resolve_name(&step.action, actions).unwrap_or(&step.action).to_string(),
        args: step.args.iter().map(|arg| resolve_name(arg, objects.clone()).unwrap_or(arg).to_string()).collect(),
    }
}

/// Binds the action's parameters to the step's arguments, checking arity, objects and types.
fn bind_arguments(ctx: &Ctx<'_>, action: &ActionDecl, step: &Step) -> Result<Env, String> {
    if action.params.len() != step.args.len() {
        return Err(format!(
            "action `{}` takes {} arguments, the step gives {}",
            action.name.name,
            action.params.len(),
            step.args.len()
        ));
    }
    let mut env = Env::new();
    for (param, arg) in action.params.iter().zip(&step.args) {
        let Some(object) = resolve_name(arg, ctx.instance.objects.keys().map(String::as_str)) else {
            return Err(format!("unknown object `{arg}` for parameter `{}`", param.name.name));
        };
        let ty = ctx.instance.objects.get(object).map_or("", String::as_str);
        if !ctx.domain.types.is_subtype(ty, &param.ty.name) {
            return Err(format!(
                "object `{object}` of type `{ty}` cannot bind parameter `{}` of type `{}`",
                param.name.name, param.ty.name
            ));
        }
        env.insert(param.name.name.clone(), object.to_string());
    }
    Ok(env)
}

/// Variable name → object name.
type Env = BTreeMap<String, String>;

/// A delete pattern: `None` arguments are `_` and match any object.
struct Pattern {
    pred: String,
    args: Vec<Option<String>>,
}

impl Pattern {
    /// The fact itself when the pattern has no `_`, so that it can be looked up directly.
    fn ground(&self) -> Option<GroundAtom> {
        let args = self.args.iter().cloned().collect::<Option<Vec<String>>>()?;
        Some(GroundAtom { pred: self.pred.clone(), args })
    }

    fn matches(&self, fact: &GroundAtom) -> bool {
        fact.pred == self.pred
            && fact.args.len() == self.args.len()
            && fact.args.iter().zip(&self.args).all(|(have, want)| want.as_ref().map_or(true, |want| want == have))
    }
}

/// The odometer behind [`Ctx::bindings`].
struct Bindings<'a> {
    domains: Vec<(&'a str, Vec<&'a str>)>,
    indices: Vec<usize>,
    env: Env,
    done: bool,
}

impl Iterator for Bindings<'_> {
    type Item = Env;

    fn next(&mut self) -> Option<Env> {
        if self.done {
            return None;
        }
        let mut binding = self.env.clone();
        for ((name, objects), index) in self.domains.iter().zip(&self.indices) {
            binding.insert((*name).to_string(), (*objects.get(*index)?).to_string());
        }
        // Advance the last variable first; when every position wraps, all bindings are out.
        self.done = true;
        for ((_, objects), index) in self.domains.iter().zip(self.indices.iter_mut()).rev() {
            *index += 1;
            if *index < objects.len() {
                self.done = false;
                break;
            }
            *index = 0;
        }
        Some(binding)
    }
}

struct Ctx<'a> {
    domain: &'a Domain,
    instance: &'a Instance,
}

impl Ctx<'_> {
    /// The object a term denotes: a bound variable, else a constant or object name as written.
    fn term(&self, term: &Term, env: &Env) -> Option<String> {
        match term {
            Term::Name(ident) => Some(env.get(&ident.name).cloned().unwrap_or_else(|| ident.name.clone())),
            Term::Wildcard(_) => None,
        }
    }

    fn pattern(&self, atom: &ast::Atom, env: &Env) -> Pattern {
        Pattern { pred: atom.pred.name.clone(), args: atom.args.iter().map(|arg| self.term(arg, env)).collect() }
    }

    /// The instance's objects of `ty` or a subtype, in name order.
    fn objects_of(&self, ty: &str) -> Vec<&str> {
        self.instance
            .objects
            .iter()
            .filter(|(_, object_ty)| self.domain.types.is_subtype(object_ty, ty))
            .map(|(name, _)| name.as_str())
            .collect()
    }

    /// Every binding of `vars` to objects of their types, extending `env`, in lexicographic order.
    /// Bindings are produced one at a time, so a quantifier over several variables never holds
    /// the whole product in memory, and `exists` stops at the first witness.
    fn bindings<'s>(&'s self, vars: &'s [TypedVar], env: &Env) -> Bindings<'s> {
        let domains: Vec<(&'s str, Vec<&'s str>)> =
            vars.iter().map(|var| (var.name.name.as_str(), self.objects_of(&var.ty.name))).collect();
        let done = domains.iter().any(|(_, objects)| objects.is_empty());
        Bindings { indices: vec![0; domains.len()], domains, env: env.clone(), done }
    }

    /// Whether `cond` holds in `state` under `env`.
    fn holds(&self, state: &State, cond: &Cond, env: &Env, depth: usize) -> Result<bool, String> {
        if depth > MAX_DEPTH {
            return Err("condition nested too deeply to evaluate".to_string());
        }
        Ok(match cond {
            Cond::True(_) => true,
            Cond::Atom(atom) => {
                let pattern = self.pattern(atom, env);
                match atom.qualifier {
                    None => match pattern.ground() {
                        Some(fact) => state.contains(&fact),
                        None => state.iter().any(|fact| pattern.matches(fact)),
                    },
                    Some(Qualifier::Init) => self.instance.init.iter().any(|fact| pattern.matches(fact)),
                    Some(Qualifier::Goal) => {
                        self.instance.goal.iter().any(|literal| literal.positive && pattern.matches(&literal.atom))
                    }
                }
            }
            Cond::Equal { left, right, negated, .. } => {
                let equal = match (self.term(left, env), self.term(right, env)) {
                    (Some(left), Some(right)) => left == right,
                    // `_` equals any object.
                    _ => true,
                };
                equal != *negated
            }
            Cond::Compare { left, op, right, .. } => {
                let left = self.number(state, left, env, depth + 1)?;
                let right = self.number(state, right, env, depth + 1)?;
                match op {
                    ast::CmpOp::Lt => left < right,
                    ast::CmpOp::Le => left <= right,
                    ast::CmpOp::Gt => left > right,
                    ast::CmpOp::Ge => left >= right,
                    ast::CmpOp::Eq => left == right,
                    ast::CmpOp::Ne => left != right,
                }
            }
            Cond::Not(inner, _) => !self.holds(state, inner, env, depth + 1)?,
            Cond::And(items, _) => {
                for item in items {
                    if !self.holds(state, item, env, depth + 1)? {
                        return Ok(false);
                    }
                }
                true
            }
            Cond::Or(items, _) => {
                for item in items {
                    if self.holds(state, item, env, depth + 1)? {
                        return Ok(true);
                    }
                }
                false
            }
            Cond::Quant { quant, vars, filter, body, .. } => {
                for binding in self.bindings(vars, env) {
                    let selected = match filter {
                        Some(filter) => self.holds(state, filter, &binding, depth + 1)?,
                        None => true,
                    };
                    if !selected {
                        continue;
                    }
                    let body_holds = self.holds(state, body, &binding, depth + 1)?;
                    match quant {
                        Quantifier::Forall if !body_holds => return Ok(false),
                        Quantifier::Exists if body_holds => return Ok(true),
                        _ => {}
                    }
                }
                matches!(quant, Quantifier::Forall)
            }
        })
    }

    fn number(&self, state: &State, num: &NumExpr, env: &Env, depth: usize) -> Result<f64, String> {
        match num {
            NumExpr::Number(number) => Ok(number.value),
            NumExpr::Count { vars, filter, .. } => {
                let mut count = 0.0;
                for binding in self.bindings(vars, env) {
                    let selected = match filter {
                        Some(filter) => self.holds(state, filter, &binding, depth + 1)?,
                        None => true,
                    };
                    if selected {
                        count += 1.0;
                    }
                }
                Ok(count)
            }
            NumExpr::Distance { .. } => Err("`distance` cannot be evaluated on a symbolic state".to_string()),
            NumExpr::Misplaced(_) => Err("`misplaced` cannot be evaluated on a symbolic state".to_string()),
        }
    }

    /// Collects the step's deletes and adds; every `forall` filter is evaluated on `state`, the
    /// state before the step.
    fn collect_effects(
        &self,
        state: &State,
        effects: &[Effect],
        env: &Env,
        deletes: &mut Vec<Pattern>,
        adds: &mut Vec<GroundAtom>,
        depth: usize,
    ) -> Result<(), String> {
        if depth > MAX_DEPTH {
            return Err("effect nested too deeply to apply".to_string());
        }
        for effect in effects {
            match effect {
                Effect::Add(atom) => {
                    let mut args = Vec::new();
                    for arg in &atom.args {
                        match self.term(arg, env) {
                            Some(object) => args.push(object),
                            None => return Err(format!("`_` in the added fact `{}`", atom.pred.name)),
                        }
                    }
                    adds.push(GroundAtom { pred: atom.pred.name.clone(), args });
                }
                Effect::Delete(atom) => deletes.push(self.pattern(atom, env)),
                Effect::Forall { vars, filter, body, .. } => {
                    for binding in self.bindings(vars, env) {
                        let selected = match filter {
                            Some(filter) => self.holds(state, filter, &binding, depth + 1)?,
                            None => true,
                        };
                        if selected {
                            self.collect_effects(state, body, &binding, deletes, adds, depth + 1)?;
                        }
                    }
                }
            }
        }
        Ok(())
    }
}

/// The text of a condition with its free variables replaced by their objects: `not busy(pr2R)`.
fn ground_text(cond: &Cond, env: &Env) -> String {
    let mut ground = cond.clone();
    substitute(&mut ground, env, 0);
    cond_text(&ground)
}

fn substitute_term(term: &mut Term, env: &Env) {
    if let Term::Name(ident) = term {
        if let Some(object) = env.get(&ident.name) {
            ident.name.clone_from(object);
        }
    }
}

/// Replaces free variables in place; a quantifier's own variables shadow the outer binding.
fn substitute(cond: &mut Cond, env: &Env, depth: usize) {
    if depth > MAX_DEPTH {
        return;
    }
    match cond {
        Cond::True(_) => {}
        Cond::Atom(atom) => atom.args.iter_mut().for_each(|arg| substitute_term(arg, env)),
        Cond::Equal { left, right, .. } => {
            substitute_term(left, env);
            substitute_term(right, env);
        }
        Cond::Compare { left, right, .. } => {
            substitute_num(left, env, depth + 1);
            substitute_num(right, env, depth + 1);
        }
        Cond::Not(inner, _) => substitute(inner, env, depth + 1),
        Cond::And(items, _) | Cond::Or(items, _) => {
            items.iter_mut().for_each(|item| substitute(item, env, depth + 1));
        }
        Cond::Quant { vars, filter, body, .. } => {
            let inner = shadowed(env, vars);
            if let Some(filter) = filter {
                substitute(filter, &inner, depth + 1);
            }
            substitute(body, &inner, depth + 1);
        }
    }
}

fn substitute_num(num: &mut NumExpr, env: &Env, depth: usize) {
    match num {
        NumExpr::Count { vars, filter: Some(filter), .. } => {
            let inner = shadowed(env, vars);
            substitute(filter, &inner, depth + 1);
        }
        NumExpr::Distance { from, to, .. } => {
            substitute_term(from, env);
            substitute_term(to, env);
        }
        NumExpr::Number(_) | NumExpr::Count { .. } | NumExpr::Misplaced(_) => {}
    }
}

fn shadowed(env: &Env, vars: &[TypedVar]) -> Env {
    let mut inner = env.clone();
    for var in vars {
        inner.remove(&var.name.name);
    }
    inner
}

/// The cost as the CLI prints it: `4`, `2.5`.
pub fn cost_text(cost: f64) -> String {
    float_text(cost)
}
