//! The plan validator: replays a plan against the lifted domain semantics.
//!
//! The validator is deliberately independent of the grounder and the search: it reads the lifted
//! actions of the IR (`ir::Domain`: parameters, `pre` and effects over slots, typed costs) and
//! evaluates them directly on the instance's objects and a set of ground facts, without grounding
//! anything, so a bug in grounding cannot hide itself by also being in the check.
//! docs/reference/validation.md states the semantics and the messages.
//! Integration tests: validate.

pub mod plan_file;

use std::collections::{BTreeMap, BTreeSet};
use std::fmt;
use std::sync::Arc;

use crate::diag::Diag;
use crate::fmt::cond_text;
use crate::ir::enumerate::{each_combination, Enumerated};
use crate::ir::{self, Action, Cond, Effect, Num, Term};
use crate::lower::text::float_text;
use crate::model::Step;
use crate::model::{GroundAtom, Instance};
use crate::source::{SourceFile, Span};
use crate::syntax::ast::{self, Qualifier, Quantifier};

pub use plan_file::{parse_plan, parse_plan_located, plan_text, PlanParseError};

/// Conditions and effects nested deeper than this are rejected instead of risking the stack; the
/// parser already bounds nesting well below it.
const MAX_DEPTH: usize = 256;

/// A quantifier, count or `forall` effect ranging over more bindings than this fails the step
/// with [`FailureKind::TooManyBindings`] instead of running for hours or answering from a part.
pub const MAX_BINDINGS: usize = 1_000_000;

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
    /// A quantifier, count or `forall` effect of the step has more than [`MAX_BINDINGS`]
    /// bindings: the step's truth is not decided, so the plan is not accepted.
    TooManyBindings,
    /// The step names an action or object that no declaration spells exactly and that several
    /// declarations equal ignoring case: which one the plan means is not decided.
    AmbiguousName { candidates: Vec<String> },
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

impl Failure {
    /// The registered code of a failure that is a finding about the plan file's text rather than
    /// about the plan's semantics (so far only [`FailureKind::AmbiguousName`]).
    pub fn code(&self) -> Option<&'static crate::diag::Code> {
        match self.kind {
            FailureKind::AmbiguousName { .. } => Some(&crate::plan::codes::PLAN_NAME_AMBIGUOUS),
            _ => None,
        }
    }

    /// The failure as a diagnostic on the plan file, if it has a [`code`](Self::code): it points
    /// at the failing step, whose span is `spans[step - 1]` ([`parse_plan_located`]).
    pub fn diag(&self, plan: &Arc<SourceFile>, spans: &[Span]) -> Option<Diag> {
        let code = self.code()?;
        let span = self.step.and_then(|step| spans.get(step.checked_sub(1)?)).copied()?;
        let FailureKind::AmbiguousName { candidates } = &self.kind else { return None };
        let spelled = candidates.iter().map(|c| format!("`{c}`")).collect::<Vec<_>>().join(" or ");
        Some(
            Diag::new(code, plan, span, self.detail.clone(), "no declaration is spelled exactly so")
                .with_help(format!("write the name exactly as the task declares it: {spelled}")),
        )
    }
}

/// Why evaluating a step stopped: a failure kind for the step and its message.
struct Stop {
    kind: FailureKind,
    detail: String,
}

impl Stop {
    fn unsupported(detail: &str) -> Stop {
        Stop { kind: FailureKind::Unsupported, detail: detail.to_string() }
    }

    fn overflow() -> Stop {
        Stop {
            kind: FailureKind::TooManyBindings,
            detail: format!("a quantifier ranges over more than {MAX_BINDINGS} bindings"),
        }
    }
}

/// Replays `plan` from the instance's initial state and checks that it reaches the goal.
///
/// `domain` supplies the lifted actions and the type hierarchy, `instance` the objects, the
/// initial state, the numeric values and the goal.
pub fn validate(domain: &ir::Domain, instance: &Instance, plan: &[Step]) -> Result<Validated, Failure> {
    // The first declaration of a name wins, as in lowering, which reports the duplicate.
    let mut actions: BTreeMap<&str, &Action> = BTreeMap::new();
    for action in &domain.actions {
        actions.entry(action.name.as_str()).or_insert(action);
    }
    let ctx = Ctx { domain, instance };
    let mut state: State = instance.init.iter().cloned().collect();
    let mut cost = 0.0;
    for (index, step) in plan.iter().enumerate() {
        let number = index + 1;
        let shown = shown_step(&ctx, actions.keys().copied(), step).text();
        let fail =
            |kind: FailureKind, detail: String| Failure { step: Some(number), action: shown.clone(), kind, detail };
        let action = match resolve_name(&step.action, actions.keys().copied()).map(|name| actions.get(name)) {
            Ok(Some(action)) => *action,
            Err(Resolve::Ambiguous(candidates)) => {
                let stop = ambiguous("action", &step.action, &candidates);
                return Err(fail(stop.kind, stop.detail));
            }
            Ok(None) | Err(Resolve::Unknown) => {
                return Err(fail(
                    FailureKind::UnknownAction,
                    format!("unknown action `{}` in domain `{}`", step.action, domain.name),
                ))
            }
        };
        let mut env = bind_arguments(&ctx, action, step).map_err(|stop| fail(stop.kind, stop.detail))?;
        for conjunct in action.pre.conjuncts() {
            match ctx.holds(&state, conjunct, &mut env, 0) {
                Ok(true) => {}
                Ok(false) => {
                    let text = ground_text(domain, conjunct, &env);
                    return Err(fail(
                        FailureKind::PreconditionFalse { conjunct: text.clone() },
                        format!("precondition `{text}` is false"),
                    ));
                }
                Err(stop) => return Err(fail(stop.kind, stop.detail)),
            }
        }
        let mut deletes = Vec::new();
        let mut adds = Vec::new();
        ctx.collect_effects(&state, &action.effects, &mut env, &mut deletes, &mut adds, 0)
            .map_err(|stop| fail(stop.kind, stop.detail))?;
        // All deletes of the step go first, then all adds: a fact both deleted and added holds.
        state.retain(|fact| !deletes.iter().any(|pattern| pattern.matches(fact)));
        state.extend(adds);
        cost += ctx.step_cost(action, &env);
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
            detail: format!(
                "goal not reached after {}: goal {noun} {listed} {verb} false",
                crate::diag::plural(plan.len(), "step")
            ),
            kind: FailureKind::GoalNotReached { unmet },
        });
    }
    Ok(Validated { cost, steps: plan.len(), final_state: state })
}

/// Why a plan's name resolves to no declaration.
enum Resolve<'a> {
    /// No declaration spells it, even ignoring case.
    Unknown,
    /// No declaration spells it exactly, and these (two or more) equal it ignoring case.
    Ambiguous(Vec<&'a str>),
}

/// The step failure for a name that several declarations equal only ignoring case.
fn ambiguous(what: &str, name: &str, candidates: &[&str]) -> Stop {
    let quoted: Vec<String> = candidates.iter().map(|c| format!("`{c}`")).collect();
    let listed = match quoted.split_last() {
        Some((last, rest)) if !rest.is_empty() => format!("{} and {last}", rest.join(", ")),
        _ => quoted.join(""),
    };
    Stop {
        detail: format!("{what} `{name}` matches {listed} only ignoring case, and none exactly"),
        kind: FailureKind::AmbiguousName { candidates: candidates.iter().map(|c| c.to_string()).collect() },
    }
}

/// The name itself if it is known, else the one known name equal to it ignoring case (IPC plans
/// are often written in a different case than the domain). Exact spelling wins, so a task with
/// both `A` and `a` validates its own plans; several case-insensitive matches are ambiguous.
fn resolve_name<'a>(name: &str, known: impl Iterator<Item = &'a str> + Clone) -> Result<&'a str, Resolve<'a>> {
    if let Some(exact) = known.clone().find(|candidate| *candidate == name) {
        return Ok(exact);
    }
    let folded: Vec<&str> = known.filter(|candidate| candidate.eq_ignore_ascii_case(name)).collect();
    match folded.as_slice() {
        [] => Err(Resolve::Unknown),
        [only] => Ok(only),
        _ => Err(Resolve::Ambiguous(folded)),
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

/// Binds the action's parameters to the step's arguments, checking arity, objects and types; the
/// result holds the object of each parameter slot.
fn bind_arguments<'i>(ctx: &Ctx<'i>, action: &Action, step: &Step) -> Result<Env<'i>, Stop> {
    let bad = |detail: String| Stop { kind: FailureKind::BadArguments, detail };
    if action.params.len() != step.args.len() {
        return Err(bad(format!(
            "action `{}` takes {} arguments, the step gives {}",
            action.name,
            action.params.len(),
            step.args.len()
        )));
    }
    let mut env = Env::new();
    for (param, arg) in action.params.iter().zip(&step.args) {
        let found = resolve_name(arg, ctx.instance.objects.keys().map(String::as_str))
            .map(|name| ctx.instance.objects.get_key_value(name));
        let (object, ty) = match found {
            Ok(Some(entry)) => entry,
            Err(Resolve::Ambiguous(candidates)) => return Err(ambiguous("object", arg, &candidates)),
            Ok(None) | Err(Resolve::Unknown) => {
                return Err(bad(format!("unknown object `{arg}` for parameter `{}`", param.name)))
            }
        };
        if !ctx.domain.types.is_subtype(ty, &param.ty) {
            return Err(bad(format!(
                "object `{object}` of type `{ty}` cannot bind parameter `{}` of type `{}`",
                param.name, param.ty
            )));
        }
        env.push(object.as_str());
    }
    Ok(env)
}

/// The objects bound to the slots in scope: the action's parameters, then the variables of the
/// quantifiers around the node being evaluated.
type Env<'i> = Vec<&'i str>;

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
            && fact.args.iter().zip(&self.args).all(|(have, want)| want.as_ref().is_none_or(|want| want == have))
    }
}

struct Ctx<'i> {
    domain: &'i ir::Domain,
    instance: &'i Instance,
}

impl<'i> Ctx<'i> {
    /// The object a term denotes: the object in the variable's slot, or the named object; `None`
    /// for `_` (and for a slot out of scope, which lowering never produces).
    fn term(&self, term: &Term, env: &Env<'i>) -> Option<String> {
        match term {
            Term::Var(var, _) => env.get(var.slot as usize).map(|object| (*object).to_string()),
            Term::Object(name, _) => Some(name.to_string()),
            Term::Wildcard(_) => None,
        }
    }

    fn pattern(&self, atom: &ir::Atom, env: &Env<'i>) -> Pattern {
        Pattern {
            pred: self.domain.pred_name(atom.pred).to_string(),
            args: atom.args.iter().map(|arg| self.term(arg, env)).collect(),
        }
    }

    /// The instance's objects of `ty` or a subtype, in name order.
    fn objects_of(&self, ty: &str) -> Vec<&'i str> {
        self.instance
            .objects
            .iter()
            .filter(|(_, object_ty)| self.domain.types.is_subtype(object_ty, ty))
            .map(|(name, _)| name.as_str())
            .collect()
    }

    /// Calls `visit` with `env` extended by every binding of `vars` (from slot `first_slot`), in
    /// lexicographic order, through the one binding enumerator; `visit` returns whether to go on.
    /// More than [`MAX_BINDINGS`] bindings are an overflow: the evaluation has no result.
    fn each_binding(
        &self,
        vars: &[ir::Param],
        first_slot: u32,
        env: &mut Env<'i>,
        visit: &mut dyn FnMut(&mut Env<'i>) -> Result<bool, Stop>,
    ) -> Result<(), Stop> {
        let domains: Vec<Vec<&'i str>> = vars.iter().map(|var| self.objects_of(&var.ty)).collect();
        let slices: Vec<&[&'i str]> = domains.iter().map(Vec::as_slice).collect();
        let mut stopped = None;
        let end = each_combination(&slices, MAX_BINDINGS, &mut |binding| {
            env.truncate(first_slot as usize);
            env.extend_from_slice(binding);
            match visit(env) {
                Ok(go_on) => go_on,
                Err(stop) => {
                    stopped = Some(stop);
                    false
                }
            }
        });
        env.truncate(first_slot as usize);
        match (stopped, end) {
            (Some(stop), _) => Err(stop),
            (None, Enumerated::Overflow) => Err(Stop::overflow()),
            (None, Enumerated::Complete | Enumerated::Stopped) => Ok(()),
        }
    }

    /// Whether `cond` holds in `state` under `env`.
    fn holds(&self, state: &State, cond: &Cond, env: &mut Env<'i>, depth: usize) -> Result<bool, Stop> {
        if depth > MAX_DEPTH {
            return Err(Stop::unsupported("condition nested too deeply to evaluate"));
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
                crate::lower::eval::compare(left, *op, right)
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
            Cond::Quant { quant, vars, first_slot, filter, body, .. } => {
                let forall = matches!(quant, Quantifier::Forall);
                // Set when a binding decides the quantifier: a counterexample of `forall`, a
                // witness of `exists`.
                let mut decided = false;
                self.each_binding(vars, *first_slot, env, &mut |env| {
                    let selected = match filter {
                        Some(filter) => self.holds(state, filter, env, depth + 1)?,
                        None => true,
                    };
                    if selected && self.holds(state, body, env, depth + 1)? != forall {
                        decided = true;
                        return Ok(false);
                    }
                    Ok(true)
                })?;
                forall != decided
            }
        })
    }

    fn number(&self, state: &State, num: &Num, env: &mut Env<'i>, depth: usize) -> Result<f64, Stop> {
        match num {
            Num::Number(value, _) => Ok(*value),
            Num::Count { vars, first_slot, filter, .. } => {
                let mut count = 0.0;
                self.each_binding(vars, *first_slot, env, &mut |env| {
                    let selected = match filter {
                        Some(filter) => self.holds(state, filter, env, depth + 1)?,
                        None => true,
                    };
                    if selected {
                        count += 1.0;
                    }
                    Ok(true)
                })?;
                Ok(count)
            }
            Num::Distance { .. } => Err(Stop::unsupported("`distance` cannot be evaluated on a symbolic state")),
            Num::Misplaced(_) => Err(Stop::unsupported("`misplaced` cannot be evaluated on a symbolic state")),
        }
    }

    /// Collects the step's deletes and adds; every `forall` filter is evaluated on `state`, the
    /// state before the step.
    fn collect_effects(
        &self,
        state: &State,
        effects: &[Effect],
        env: &mut Env<'i>,
        deletes: &mut Vec<Pattern>,
        adds: &mut Vec<GroundAtom>,
        depth: usize,
    ) -> Result<(), Stop> {
        if depth > MAX_DEPTH {
            return Err(Stop::unsupported("effect nested too deeply to apply"));
        }
        for effect in effects {
            match effect {
                Effect::Add(atom) => {
                    let pred = self.domain.pred_name(atom.pred);
                    let mut args = Vec::new();
                    for arg in &atom.args {
                        match self.term(arg, env) {
                            Some(object) => args.push(object),
                            None => {
                                return Err(Stop {
                                    kind: FailureKind::Unsupported,
                                    detail: format!("`_` in the added fact `{pred}`"),
                                })
                            }
                        }
                    }
                    adds.push(GroundAtom { pred: pred.to_string(), args });
                }
                Effect::Delete(atom) => deletes.push(self.pattern(atom, env)),
                Effect::Forall { vars, first_slot, filter, body, .. } => {
                    self.each_binding(vars, *first_slot, env, &mut |env| {
                        let selected = match filter {
                            Some(filter) => self.holds(state, filter, env, depth + 1)?,
                            None => true,
                        };
                        if selected {
                            self.collect_effects(state, body, env, deletes, adds, depth + 1)?;
                        }
                        Ok(true)
                    })?;
                }
            }
        }
        Ok(())
    }

    /// The cost of one step: the action's constant cost plus the instance's value of every
    /// function its cost reads. A term without a value adds nothing: lowering makes the step
    /// inapplicable then (see docs/reference/pddl.md, "Action costs").
    fn step_cost(&self, action: &Action, env: &Env<'i>) -> f64 {
        let mut cost = action.cost.constant;
        for term in &action.cost.terms {
            let args: Option<Vec<String>> = term.args.iter().map(|arg| self.term(arg, env)).collect();
            let function = self.domain.pred_name(term.function);
            cost += args.and_then(|args| self.instance.values.get(function, &args)).unwrap_or(0.0);
        }
        cost
    }
}

/// The text of a condition with the slots bound in `env` replaced by their objects:
/// `not busy(pr2R)`. A quantifier's own variables keep their names.
fn ground_text(domain: &ir::Domain, cond: &Cond, env: &Env<'_>) -> String {
    cond_text(&Resugar { domain, env }.cond(cond, 0))
}

/// Turns an IR condition back into the syntax the one condition printer prints, with bound
/// slots replaced by their objects. Spans are kept from the IR.
struct Resugar<'a, 'e> {
    domain: &'a ir::Domain,
    env: &'a Env<'e>,
}

impl Resugar<'_, '_> {
    fn ident(name: &str, span: Span) -> ast::Ident {
        ast::Ident { name: name.to_string(), span }
    }

    fn term(&self, term: &Term) -> ast::Term {
        match term {
            Term::Var(var, span) => {
                let name = self.env.get(var.slot as usize).copied().unwrap_or(&*var.name);
                ast::Term::Name(Self::ident(name, *span))
            }
            Term::Object(name, span) => ast::Term::Name(Self::ident(name, *span)),
            Term::Wildcard(span) => ast::Term::Wildcard(*span),
        }
    }

    fn vars(vars: &[ir::Param]) -> Vec<ast::TypedVar> {
        vars.iter()
            .map(|var| ast::TypedVar {
                name: Self::ident(&var.name, var.span),
                ty: Self::ident(&var.ty, var.span),
                span: var.span,
            })
            .collect()
    }

    fn filter(&self, filter: &Option<Box<Cond>>, depth: usize) -> Option<Box<ast::Cond>> {
        filter.as_ref().map(|filter| Box::new(self.cond(filter, depth + 1)))
    }

    fn num(&self, num: &Num, depth: usize) -> ast::NumExpr {
        match num {
            Num::Number(value, span) => {
                ast::NumExpr::Number(ast::Number { value: *value, int: value.fract() == 0.0, span: *span })
            }
            Num::Count { vars, filter, span, .. } => {
                ast::NumExpr::Count { vars: Self::vars(vars), filter: self.filter(filter, depth), span: *span }
            }
            Num::Distance { from, to, span } => {
                ast::NumExpr::Distance { from: self.term(from), to: self.term(to), span: *span }
            }
            Num::Misplaced(span) => ast::NumExpr::Misplaced(*span),
        }
    }

    fn cond(&self, cond: &Cond, depth: usize) -> ast::Cond {
        // The printer shows `...` below its own depth bound; the same bound keeps this finite.
        if depth > MAX_DEPTH {
            return ast::Cond::True(cond.span());
        }
        match cond {
            Cond::True(span) => ast::Cond::True(*span),
            Cond::Atom(atom) => ast::Cond::Atom(ast::Atom {
                qualifier: atom.qualifier,
                pred: Self::ident(self.domain.pred_name(atom.pred), atom.span),
                args: atom.args.iter().map(|arg| self.term(arg)).collect(),
                span: atom.span,
            }),
            Cond::Equal { left, right, negated, span } => {
                ast::Cond::Equal { left: self.term(left), right: self.term(right), negated: *negated, span: *span }
            }
            Cond::Compare { left, op, right, span } => ast::Cond::Compare {
                left: self.num(left, depth + 1),
                op: *op,
                right: self.num(right, depth + 1),
                span: *span,
            },
            Cond::Not(inner, span) => ast::Cond::Not(Box::new(self.cond(inner, depth + 1)), *span),
            Cond::And(items, span) => ast::Cond::And(items.iter().map(|c| self.cond(c, depth + 1)).collect(), *span),
            Cond::Or(items, span) => ast::Cond::Or(items.iter().map(|c| self.cond(c, depth + 1)).collect(), *span),
            Cond::Quant { quant, vars, filter, body, span, .. } => ast::Cond::Quant {
                quant: *quant,
                vars: Self::vars(vars),
                filter: self.filter(filter, depth),
                body: Box::new(self.cond(body, depth + 1)),
                span: *span,
            },
        }
    }
}

/// The cost as the CLI prints it: `4`, `2.5`.
pub fn cost_text(cost: f64) -> String {
    float_text(cost)
}
