//! Grounding a domain and a problem member into a ground task.
//!
//! Facts are interned as `u32` ids. Predicates that no action adds or deletes are static: their
//! atoms are decided against the initial state while grounding, so groundings whose static
//! preconditions fail are dropped, most of them before all parameters are bound. A delete-relaxed
//! reachability fixpoint then removes every action that can never fire. `forall ... where`
//! effects stay conditional and are evaluated on the state at application, which keeps an action
//! like the tray carry at one grounding per parameter binding.

use std::collections::{BTreeMap, HashMap, HashSet};

use std::sync::Arc;

use crate::diag::{Code, Diag};
use crate::ir;
use crate::ir::enumerate::{each_combination, Enumerated};
use crate::model::{Formula, GroundAtom, Instance, ObjectId};
use crate::plan::codes;
use crate::source::{SourceFile, Span};
use crate::syntax::ast::Quantifier;

/// Conditions and effects nested deeper than this are rejected; the parser bounds nesting below it.
const MAX_DEPTH: usize = 128;

/// Grounding stops with an error beyond this many ground actions or quantifier bindings.
const MAX_GROUND: usize = 5_000_000;

/// A condition split the way actions and goals store it: the facts that must hold, the facts
/// that must not (both sorted, without duplicates) and the rest as one formula (`True` if none).
#[derive(Clone, Debug, PartialEq)]
pub struct Split {
    pub pos: Vec<u32>,
    pub neg: Vec<u32>,
    pub other: Formula<u32>,
}

impl Formula<u32> {
    /// Splits a conjunction over fact ids into its literals and the rest.
    pub fn split(self) -> Split {
        let parts = match self {
            Formula::And(items) => items,
            single => vec![single],
        };
        let (mut pos, mut neg, mut other) = (Vec::new(), Vec::new(), Vec::new());
        for part in parts {
            match part {
                Formula::Atom(f) => pos.push(f),
                Formula::Not(inner) => match *inner {
                    Formula::Atom(f) => neg.push(f),
                    complex => other.push(Formula::Not(Box::new(complex))),
                },
                Formula::True => {}
                complex => other.push(complex),
            }
        }
        pos.sort_unstable();
        pos.dedup();
        neg.sort_unstable();
        neg.dedup();
        Split { pos, neg, other: Formula::and(other) }
    }
}

/// A conditional effect: when `cond` holds in the state before the action, `del` then `add`.
#[derive(Clone, Debug, PartialEq)]
pub struct CondEffect {
    pub cond: Formula<u32>,
    pub add: Vec<u32>,
    pub del: Vec<u32>,
}

/// One ground action.
#[derive(Clone, Debug, PartialEq)]
pub struct Action {
    pub name: String,
    pub args: Vec<String>,
    /// The arguments as the member's objects, for leaving out actions on avoided objects.
    pub objects: Vec<ObjectId>,
    /// Facts that must hold, sorted.
    pub pre_pos: Vec<u32>,
    /// Facts that must not hold, sorted.
    pub pre_neg: Vec<u32>,
    /// The rest of the precondition (disjunctions, nested negations), `True` if none.
    pub pre_other: Formula<u32>,
    pub add: Vec<u32>,
    pub del: Vec<u32>,
    pub cond: Vec<CondEffect>,
    pub cost: f64,
}

/// A ground planning task.
#[derive(Clone, Debug, Default)]
pub struct Task {
    /// Fact id → the fact.
    pub facts: Vec<GroundAtom>,
    /// Ground actions in domain declaration order, then bindings in object order.
    pub actions: Vec<Action>,
    /// The initial state's fluent facts, sorted.
    pub init: Vec<u32>,
    pub goal_pos: Vec<u32>,
    pub goal_neg: Vec<u32>,
    /// The rest of the goal (a Ψ sub-goal with `or` or `exists`), `True` for problem goals.
    /// Heuristics ignore it, which keeps them admissible.
    pub goal_other: Formula<u32>,
    /// False when a static goal literal is false: no plan exists.
    pub goal_possible: bool,
}

/// Why a task could not be grounded: what went wrong, in which action, and where.
#[derive(Clone, Debug, PartialEq)]
pub struct GroundError {
    pub kind: GroundErrorKind,
    /// The action being grounded.
    pub action: String,
    /// The action's declaration in the domain file.
    pub action_span: Span,
    /// The offending node of the action (the IR keeps the spans of the text it was lowered from).
    pub span: Span,
}

/// What the grounder cannot handle.
#[derive(Clone, Debug, PartialEq)]
pub enum GroundErrorKind {
    /// A name that is neither a variable in scope nor an object of the member (lowering
    /// reports this first for checked input).
    UnknownName { name: String },
    /// A numeric comparison (`count`, `distance`, `misplaced`) in a precondition or effect filter.
    NumericComparison,
    /// `_` in an add effect (lowering reports this first for checked input).
    WildcardInAdd,
    /// A condition or effect nested deeper than `limit` levels.
    TooDeep { limit: usize },
    /// An action with more than `limit` parameters.
    TooManyParameters { limit: usize },
    /// More than `limit` ground actions, quantifier bindings or `_` matches.
    TooLarge { limit: usize },
}

impl GroundError {
    fn new(kind: GroundErrorKind, action: &ir::Action, span: Span) -> GroundError {
        GroundError { kind, action: action.name.clone(), action_span: action.span, span }
    }

    /// The registered code of the error, which `irsc explain` documents.
    pub fn code(&self) -> &'static Code {
        match self.kind {
            GroundErrorKind::UnknownName { .. } => &codes::GROUND_UNKNOWN_NAME,
            GroundErrorKind::NumericComparison => &codes::GROUND_NUMERIC_COMPARISON,
            GroundErrorKind::WildcardInAdd => &codes::GROUND_WILDCARD_ADD,
            GroundErrorKind::TooDeep { .. } => &codes::GROUND_TOO_DEEP,
            GroundErrorKind::TooManyParameters { .. } => &codes::GROUND_TOO_MANY_PARAMETERS,
            GroundErrorKind::TooLarge { .. } => &codes::GROUND_TOO_LARGE,
        }
    }

    /// The error as a diagnostic in `file`, the domain file the action was lowered from.
    pub fn to_diag(&self, file: &Arc<SourceFile>) -> Diag {
        let (label, help) = match &self.kind {
            GroundErrorKind::UnknownName { .. } => (
                "not a variable in scope or an object of the member",
                "declare it as a `constant` of the domain".to_string(),
            ),
            GroundErrorKind::NumericComparison => (
                "compares numbers",
                "the planner's states are sets of facts: state the condition with atoms, or move it into a rule"
                    .to_string(),
            ),
            GroundErrorKind::WildcardInAdd => {
                ("an add effect must name the fact it makes true", "name every argument".to_string())
            }
            GroundErrorKind::TooDeep { limit } => {
                ("nested too deeply", format!("flatten the condition to at most {limit} levels"))
            }
            GroundErrorKind::TooManyParameters { limit } => {
                ("too many parameters", format!("split the action into actions of at most {limit} parameters"))
            }
            GroundErrorKind::TooLarge { limit } => (
                "expands to too many groundings",
                format!(
                    "bind the variables by preconditions or use fewer objects: the grounder builds at most {limit}"
                ),
            ),
        };
        Diag::new(self.code(), file, self.span, self.message(), label)
            .with_label(self.action_span, format!("in action `{}`", self.action))
            .with_help(help)
    }

    /// The message without the action, which the diagnostic's label names.
    fn message(&self) -> String {
        match &self.kind {
            GroundErrorKind::UnknownName { name } => format!("unknown name `{name}` in grounding"),
            GroundErrorKind::NumericComparison => "a numeric comparison cannot be planned with".to_string(),
            GroundErrorKind::WildcardInAdd => "a wildcard in an add effect cannot be planned with".to_string(),
            GroundErrorKind::TooDeep { .. } => "a too deeply nested condition cannot be planned with".to_string(),
            GroundErrorKind::TooManyParameters { limit } => {
                format!("an action with more than {limit} parameters cannot be grounded")
            }
            GroundErrorKind::TooLarge { limit } => format!("the action has more than {limit} groundings"),
        }
    }
}

impl std::fmt::Display for GroundError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} (action `{}`)", self.message(), self.action)
    }
}

impl Task {
    /// The number of `u64` words of a state bitset.
    pub fn words(&self) -> usize {
        self.facts.len().div_ceil(64)
    }

    /// The initial state as a bitset.
    pub fn init_state(&self) -> Vec<u64> {
        let mut state = vec![0u64; self.words()];
        for fact in &self.init {
            set(&mut state, *fact, true);
        }
        state
    }

    /// True if the action's precondition holds in `state`.
    pub fn applicable(&self, action: &Action, state: &[u64]) -> bool {
        action.pre_pos.iter().all(|f| has(state, *f))
            && !action.pre_neg.iter().any(|f| has(state, *f))
            && action.pre_other.holds(&|f: &u32| has(state, *f))
    }

    /// The successor state: deletes (conditions read in `state`) before adds.
    pub fn apply(&self, action: &Action, state: &[u64]) -> Vec<u64> {
        let mut next = Vec::with_capacity(state.len());
        apply_into(action, state, &mut next);
        next
    }

    /// True if the goal holds in `state`.
    pub fn is_goal(&self, state: &[u64]) -> bool {
        self.goal_possible
            && self.goal_pos.iter().all(|f| has(state, *f))
            && !self.goal_neg.iter().any(|f| has(state, *f))
            && self.goal_other.holds(&|f: &u32| has(state, *f))
    }

    /// Replays a plan from the initial state; the cost if every step applies and the goal holds.
    pub fn replay(&self, plan: &[crate::model::Step]) -> Option<f64> {
        let (state, cost) = self.replay_from(&self.init_state(), plan)?;
        self.is_goal(&state).then_some(cost)
    }

    /// Applies a plan from `state`: the state reached and the cost, or `None` at the first step
    /// that names no applicable ground action.
    pub fn replay_from(&self, state: &[u64], plan: &[crate::model::Step]) -> Option<(Vec<u64>, f64)> {
        let mut state = state.to_vec();
        let mut cost = 0.0;
        for step in plan {
            let action = self
                .actions
                .iter()
                .find(|a| a.name == step.action && a.args == step.args && self.applicable(a, &state))?;
            state = self.apply(action, &state);
            cost += action.cost;
        }
        Some((state, cost))
    }
}

/// The successor state of `action` in `state`, written into `next` (whose allocation is reused):
/// deletes, with conditions read in `state`, before adds.
pub fn apply_into(action: &Action, state: &[u64], next: &mut Vec<u64>) {
    next.clear();
    next.extend_from_slice(state);
    let holds = |f: &u32| has(state, *f);
    for fact in &action.del {
        set(next, *fact, false);
    }
    for effect in &action.cond {
        if effect.cond.holds(&holds) {
            for fact in &effect.del {
                set(next, *fact, false);
            }
        }
    }
    for fact in &action.add {
        set(next, *fact, true);
    }
    for effect in &action.cond {
        if effect.cond.holds(&holds) {
            for fact in &effect.add {
                set(next, *fact, true);
            }
        }
    }
}

/// True if `fact` is set in the bitset.
pub fn has(state: &[u64], fact: u32) -> bool {
    state.get((fact / 64) as usize).is_some_and(|word| word & (1u64 << (fact % 64)) != 0)
}

fn set(state: &mut [u64], fact: u32, on: bool) {
    if let Some(word) = state.get_mut((fact / 64) as usize) {
        if on {
            *word |= 1u64 << (fact % 64);
        } else {
            *word &= !(1u64 << (fact % 64));
        }
    }
}

/// Grounds every action of the domain over the member's objects.
pub fn ground(domain: &ir::Domain, instance: &Instance) -> Result<Task, GroundError> {
    let mut g = Grounder::new(domain, instance);
    let actions = g.actions()?;
    let mut goal_pos = Vec::new();
    let mut goal_neg = Vec::new();
    let mut goal_possible = true;
    for literal in &instance.goal {
        let atom = &literal.atom;
        if g.is_static(&atom.pred) {
            let holds = atom
                .args
                .iter()
                .map(|a| g.object_id(a))
                .collect::<Option<Vec<u32>>>()
                .is_some_and(|args| g.static_holds(&atom.pred, &args));
            goal_possible &= holds == literal.positive;
            continue;
        }
        let Some(args) = atom.args.iter().map(|a| g.object_id(a)).collect::<Option<Vec<u32>>>() else {
            goal_possible &= !literal.positive;
            continue;
        };
        let fact = g.intern(&atom.pred, &args);
        if literal.positive {
            goal_pos.push(fact);
        } else {
            goal_neg.push(fact);
        }
    }
    let mut init = Vec::new();
    for atom in &instance.init {
        if g.is_static(&atom.pred) {
            continue;
        }
        if let Some(args) = atom.args.iter().map(|a| g.object_id(a)).collect::<Option<Vec<u32>>>() {
            init.push(g.intern(&atom.pred, &args));
        }
    }
    init.sort_unstable();
    init.dedup();
    goal_pos.sort_unstable();
    goal_pos.dedup();
    goal_neg.sort_unstable();
    goal_neg.dedup();
    let facts = g
        .fact_list
        .iter()
        .map(|(pred, args)| GroundAtom {
            pred: pred.clone(),
            args: args.iter().map(|a| g.objects.get(*a as usize).map(|(n, _)| n.clone()).unwrap_or_default()).collect(),
        })
        .collect();
    let mut task = Task { facts, actions, init, goal_pos, goal_neg, goal_other: Formula::True, goal_possible };
    prune_unreachable(&mut task);
    Ok(task)
}

/// Drops the actions a delete-relaxed fixpoint from the initial state never makes applicable.
/// Negative literals count as satisfiable in the relaxation, so no reachable action is lost.
fn prune_unreachable(task: &mut Task) {
    let mut reached = vec![false; task.facts.len()];
    for fact in &task.init {
        if let Some(r) = reached.get_mut(*fact as usize) {
            *r = true;
        }
    }
    let mut usable = vec![false; task.actions.len()];
    loop {
        let mut changed = false;
        for (action, used) in task.actions.iter().zip(usable.iter_mut()) {
            let is = |f: u32| reached.get(f as usize).copied().unwrap_or(false);
            if !(action.pre_pos.iter().all(|f| is(*f)) && relaxed(&action.pre_other, &is, 0)) {
                continue;
            }
            let mut new: Vec<u32> = Vec::new();
            if !*used {
                *used = true;
                changed = true;
            }
            new.extend(action.add.iter().filter(|f| !is(**f)));
            for effect in &action.cond {
                if relaxed(&effect.cond, &is, 0) {
                    new.extend(effect.add.iter().filter(|f| !is(**f)));
                }
            }
            for fact in new {
                if let Some(r) = reached.get_mut(fact as usize) {
                    *r = true;
                    changed = true;
                }
            }
        }
        if !changed {
            break;
        }
    }
    let mut keep = usable.into_iter();
    task.actions.retain(|_| keep.next().unwrap_or(false));
}

/// Delete-relaxed satisfaction: negated parts are assumed achievable.
pub fn relaxed(formula: &Formula<u32>, is: &dyn Fn(u32) -> bool, depth: usize) -> bool {
    if depth > MAX_DEPTH {
        return true;
    }
    match formula {
        Formula::True | Formula::Not(_) => true,
        Formula::False => false,
        Formula::Atom(fact) => is(*fact),
        Formula::And(items) => items.iter().all(|item| relaxed(item, is, depth + 1)),
        Formula::Or(items) => items.iter().any(|item| relaxed(item, is, depth + 1)),
    }
}

struct Grounder<'a> {
    domain: &'a ir::Domain,
    /// Object id → (name, type), in the member's object order.
    objects: Vec<(String, String)>,
    /// Object id → the member's id of the object.
    member_ids: Vec<ObjectId>,
    ids: BTreeMap<String, u32>,
    by_type: BTreeMap<String, Vec<u32>>,
    fluent: HashSet<String>,
    /// The initial state's facts, by predicate.
    init: HashMap<String, HashSet<Vec<u32>>>,
    fact_ids: HashMap<String, HashMap<Vec<u32>, u32>>,
    fact_list: Vec<(String, Vec<u32>)>,
    /// Static numeric function values imported from PDDL: function → arguments → value.
    values: HashMap<String, HashMap<Vec<u32>, f64>>,
}

/// The member's id of each object, by the grounder's object id (`ids`, a renumbering of the
/// member's objects in the order bindings are tried).
fn member_ids(ids: &BTreeMap<String, u32>, instance: &Instance) -> Vec<ObjectId> {
    let mut out: Vec<(u32, ObjectId)> =
        instance.object_ids().filter_map(|(name, member)| ids.get(name).map(|own| (*own, member))).collect();
    out.sort_unstable();
    out.into_iter().map(|(_, member)| member).collect()
}

/// The objects bound to an item's slots (action parameters, then quantified variables).
type Env = Vec<u32>;

impl<'a> Grounder<'a> {
    fn new(domain: &'a ir::Domain, instance: &Instance) -> Grounder<'a> {
        // Domain constants in declaration order, then the problem's objects in declaration order,
        // then (for instances built without an order) the rest by name.
        let mut names: Vec<&str> = Vec::new();
        let mut listed: HashSet<&str> = HashSet::new();
        for name in domain
            .constants
            .iter()
            .map(|(n, _)| n.as_str())
            .chain(instance.order.iter().map(String::as_str))
            .chain(instance.objects.keys().map(String::as_str))
        {
            if instance.objects.contains_key(name) && listed.insert(name) {
                names.push(name);
            }
        }
        let objects: Vec<(String, String)> =
            names.iter().filter_map(|n| instance.objects.get(*n).map(|t| (n.to_string(), t.clone()))).collect();
        let ids: BTreeMap<String, u32> = objects.iter().enumerate().map(|(i, (n, _))| (n.clone(), i as u32)).collect();
        let fluent: HashSet<String> = domain
            .fluents()
            .iter()
            .enumerate()
            .filter(|(_, fluent)| **fluent)
            .map(|(id, _)| domain.pred_name(ir::PredId(id as u32)).to_string())
            .collect();
        let mut init: HashMap<String, HashSet<Vec<u32>>> = HashMap::new();
        let mut values: HashMap<String, HashMap<Vec<u32>, f64>> = HashMap::new();
        for (function, args, value) in instance.values.iter() {
            if let Some(args) = args.iter().map(|a| ids.get(a).copied()).collect::<Option<Vec<u32>>>() {
                values.entry(function.to_string()).or_default().insert(args, value);
            }
        }
        for atom in &instance.init {
            if let Some(args) = atom.args.iter().map(|a| ids.get(a).copied()).collect::<Option<Vec<u32>>>() {
                init.entry(atom.pred.clone()).or_default().insert(args);
            }
        }
        let member_ids = member_ids(&ids, instance);
        Grounder {
            domain,
            objects,
            member_ids,
            ids,
            by_type: BTreeMap::new(),
            fluent,
            init,
            fact_ids: HashMap::new(),
            fact_list: Vec::new(),
            values,
        }
    }

    fn is_static(&self, pred: &str) -> bool {
        !self.fluent.contains(pred)
    }

    fn object_id(&self, name: &str) -> Option<u32> {
        self.ids.get(name).copied()
    }

    fn of_type(&mut self, ty: &str) -> Vec<u32> {
        if let Some(list) = self.by_type.get(ty) {
            return list.clone();
        }
        let list: Vec<u32> = self
            .objects
            .iter()
            .enumerate()
            // Objects standing for numeric values are only of their own type (see
            // `numeric::VALUE_TYPE`), never parameters or quantified variables of `object`.
            .filter(|(_, (_, t))| {
                self.domain.types.is_subtype(t, ty)
                    && (t != crate::numeric::VALUE_TYPE || ty == crate::numeric::VALUE_TYPE)
            })
            .map(|(i, _)| i as u32)
            .collect();
        self.by_type.insert(ty.to_string(), list.clone());
        list
    }

    fn intern(&mut self, pred: &str, args: &[u32]) -> u32 {
        if let Some(id) = self.fact_ids.get(pred).and_then(|ids| ids.get(args)) {
            return *id;
        }
        let id = self.fact_list.len() as u32;
        self.fact_list.push((pred.to_string(), args.to_vec()));
        self.fact_ids.entry(pred.to_string()).or_default().insert(args.to_vec(), id);
        id
    }

    fn static_holds(&self, pred: &str, args: &[u32]) -> bool {
        self.init.get(pred).is_some_and(|facts| facts.contains(args))
    }

    /// The object a term denotes under `env`; `Ok(None)` for `_`.
    fn term(&self, term: &ir::Term, env: &Env, action: &ir::Action) -> Result<Option<u32>, GroundError> {
        match term {
            ir::Term::Wildcard(_) => Ok(None),
            ir::Term::Var(var, span) => env.get(var.slot as usize).copied().map(Some).ok_or_else(|| {
                GroundError::new(GroundErrorKind::UnknownName { name: var.name.to_string() }, action, *span)
            }),
            ir::Term::Object(name, span) => self.object_id(name).map(Some).ok_or_else(|| {
                GroundError::new(GroundErrorKind::UnknownName { name: name.to_string() }, action, *span)
            }),
        }
    }

    /// Every argument tuple an atom matches: `_` ranges over the predicate parameter's type.
    fn atom_args(&mut self, atom: &ir::Atom, env: &Env, action: &ir::Action) -> Result<Vec<Vec<u32>>, GroundError> {
        let param_types: Vec<String> = self
            .domain
            .predicate(atom.pred)
            .map(|p| p.params.iter().map(|param| param.ty.to_string()).collect())
            .unwrap_or_default();
        let mut choices = Vec::with_capacity(atom.args.len());
        for (index, arg) in atom.args.iter().enumerate() {
            choices.push(match self.term(arg, env, action)? {
                Some(id) => vec![id],
                None => {
                    let ty = param_types.get(index).map_or(ir::ROOT_TYPE, String::as_str).to_string();
                    self.of_type(&ty)
                }
            });
        }
        combinations(&choices, action, atom.span)
    }

    fn atom(&mut self, atom: &ir::Atom, env: &Env, action: &ir::Action) -> Result<Formula<u32>, GroundError> {
        let tuples = self.atom_args(atom, env, action)?;
        let pred = self.domain.pred_name(atom.pred).to_string();
        let mut out = Vec::new();
        for args in tuples {
            if self.is_static(&pred) {
                out.push(if self.static_holds(&pred, &args) { Formula::True } else { Formula::False });
            } else {
                out.push(Formula::Atom(self.intern(&pred, &args)));
            }
        }
        Ok(Formula::or(out))
    }

    /// Grounds a condition; quantifiers expand over the typed objects.
    fn cond(
        &mut self,
        cond: &ir::Cond,
        env: &mut Env,
        action: &ir::Action,
        depth: usize,
    ) -> Result<Formula<u32>, GroundError> {
        if depth > MAX_DEPTH {
            return Err(GroundError::new(GroundErrorKind::TooDeep { limit: MAX_DEPTH }, action, cond.span()));
        }
        Ok(match cond {
            ir::Cond::True(_) => Formula::True,
            ir::Cond::Atom(atom) => self.atom(atom, env, action)?,
            ir::Cond::Equal { left, right, negated, .. } => {
                let same = self.term(left, env, action)? == self.term(right, env, action)?;
                if same != *negated {
                    Formula::True
                } else {
                    Formula::False
                }
            }
            ir::Cond::Compare { span, .. } => {
                return Err(GroundError::new(GroundErrorKind::NumericComparison, action, *span))
            }
            ir::Cond::Not(inner, _) => !self.cond(inner, env, action, depth + 1)?,
            ir::Cond::And(items, _) => {
                let mut out = Vec::new();
                for item in items {
                    let f = self.cond(item, env, action, depth + 1)?;
                    if f == Formula::False {
                        return Ok(Formula::False);
                    }
                    out.push(f);
                }
                Formula::and(out)
            }
            ir::Cond::Or(items, _) => {
                let mut out = Vec::new();
                for item in items {
                    out.push(self.cond(item, env, action, depth + 1)?);
                }
                Formula::or(out)
            }
            ir::Cond::Quant { quant, vars, first_slot, filter, body, span } => {
                let mut parts = Vec::new();
                for binding in self.bindings_of(vars, action, *span)? {
                    env.truncate(*first_slot as usize);
                    env.extend(binding);
                    let pass = match filter {
                        Some(f) => self.cond(f, env, action, depth + 1)?,
                        None => Formula::True,
                    };
                    let inner = self.cond(body, env, action, depth + 1)?;
                    parts.push(match quant {
                        Quantifier::Forall => Formula::or(vec![!pass, inner]),
                        Quantifier::Exists => Formula::and(vec![pass, inner]),
                    });
                }
                env.truncate(*first_slot as usize);
                match quant {
                    Quantifier::Forall => Formula::and(parts),
                    Quantifier::Exists => Formula::or(parts),
                }
            }
        })
    }

    /// Every binding of typed variables, last variable fastest.
    fn bindings_of(&mut self, vars: &[ir::Param], action: &ir::Action, span: Span) -> Result<Vec<Env>, GroundError> {
        let choices: Vec<Vec<u32>> = vars.iter().map(|var| self.of_type(&var.ty)).collect();
        combinations(&choices, action, span)
    }

    /// Grounds effects under `guard` into unconditional and conditional parts.
    #[allow(clippy::too_many_arguments, reason = "the recursion threads the grounding state through")]
    fn effects(
        &mut self,
        effects: &[ir::Effect],
        env: &mut Env,
        guard: &Formula<u32>,
        out: &mut Vec<CondEffect>,
        action: &ir::Action,
        depth: usize,
    ) -> Result<(), GroundError> {
        if depth > MAX_DEPTH {
            let span = effects.first().map_or(action.span, effect_span);
            return Err(GroundError::new(GroundErrorKind::TooDeep { limit: MAX_DEPTH }, action, span));
        }
        let mut here = CondEffect { cond: guard.clone(), add: Vec::new(), del: Vec::new() };
        for effect in effects {
            match effect {
                ir::Effect::Add(atom) | ir::Effect::Delete(atom) => {
                    let adding = matches!(effect, ir::Effect::Add(_));
                    if adding && atom.args.iter().any(|a| matches!(a, ir::Term::Wildcard(_))) {
                        return Err(GroundError::new(GroundErrorKind::WildcardInAdd, action, atom.span));
                    }
                    let pred = self.domain.pred_name(atom.pred).to_string();
                    for args in self.atom_args(atom, env, action)? {
                        let fact = self.intern(&pred, &args);
                        if adding {
                            here.add.push(fact);
                        } else {
                            here.del.push(fact);
                        }
                    }
                }
                ir::Effect::Forall { vars, first_slot, filter, body, span } => {
                    for binding in self.bindings_of(vars, action, *span)? {
                        env.truncate(*first_slot as usize);
                        env.extend(binding);
                        let pass = match filter {
                            Some(f) => self.cond(f, env, action, depth + 1)?,
                            None => Formula::True,
                        };
                        if pass != Formula::False {
                            let nested = Formula::and(vec![guard.clone(), pass]);
                            self.effects(body, env, &nested, out, action, depth + 1)?;
                        }
                    }
                    env.truncate(*first_slot as usize);
                }
            }
        }
        if !here.add.is_empty() || !here.del.is_empty() {
            out.push(here);
        }
        Ok(())
    }

    /// Grounds every action of the domain, in declaration order and then bindings in object
    /// order. Bindings are enumerated by joining the top-level positive atoms of each precondition
    /// against the facts reachable so far (the initial state, static facts included, plus the adds
    /// of every action grounded so far, conditional ones included), repeated until no new fact
    /// appears. This over-approximates delete-relaxed reachability, so every action the old
    /// enumeration over all bindings kept after [`prune_unreachable`] is still produced.
    fn actions(&mut self) -> Result<Vec<Action>, GroundError> {
        let decls: &'a [ir::Action] = &self.domain.actions;
        // Sorted, because the order facts enter the index is the order bindings are found, which
        // decides fact ids and so the heuristics' tie-breaking.
        let mut initial: Vec<(&String, &Vec<u32>)> =
            self.init.iter().flat_map(|(pred, facts)| facts.iter().map(move |args| (pred, args))).collect();
        initial.sort();
        let mut reach = Reach::default();
        for (pred, args) in initial {
            reach.add(pred, args);
        }
        let mut done: Vec<HashSet<Vec<u32>>> = vec![HashSet::new(); decls.len()];
        let mut emitted: Vec<(usize, Vec<u32>, Action)> = Vec::new();
        loop {
            let mut grew = false;
            for (index, decl) in decls.iter().enumerate() {
                let bindings = self.join(decl, &reach)?;
                let Some(seen) = done.get_mut(index) else { continue };
                let fresh: Vec<Vec<u32>> = bindings.into_iter().filter(|b| seen.insert(b.clone())).collect();
                for binding in fresh {
                    let cost = self.cost(decl, &binding);
                    let Some(action) = self.emit(decl, &binding, cost)? else { continue };
                    for fact in action.add.iter().chain(action.cond.iter().flat_map(|c| c.add.iter())) {
                        if let Some((pred, args)) = self.fact_list.get(*fact as usize) {
                            grew |= reach.add(pred, args);
                        }
                    }
                    emitted.push((index, binding, action));
                    if emitted.len() > MAX_GROUND {
                        return Err(GroundError::new(GroundErrorKind::TooLarge { limit: MAX_GROUND }, decl, decl.span));
                    }
                }
            }
            if !grew {
                break;
            }
        }
        emitted.sort_by(|a, b| (a.0, &a.1).cmp(&(b.0, &b.1)));
        Ok(emitted.into_iter().map(|(_, _, action)| action).collect())
    }

    /// Every parameter binding of `decl` whose top-level positive atoms are all in `reach` and
    /// whose top-level (in)equalities hold, in no particular order.
    fn join(&mut self, decl: &ir::Action, reach: &Reach) -> Result<Vec<Vec<u32>>, GroundError> {
        if decl.params.len() > MAX_DEPTH {
            // The join recurses once per parameter: the bound keeps the stack finite.
            let span = decl.params.get(MAX_DEPTH).map_or(decl.span, |param| param.span);
            return Err(GroundError::new(GroundErrorKind::TooManyParameters { limit: MAX_DEPTH }, decl, span));
        }
        let params: Vec<Vec<u32>> = decl.params.iter().map(|p| self.of_type(&p.ty)).collect();
        let slot = |term: &ir::Term| -> Option<Arg> {
            match term {
                ir::Term::Var(var, _) => Some(Arg::Param(var.slot as usize)),
                ir::Term::Object(name, _) => self.object_id(name).map(Arg::Object),
                ir::Term::Wildcard(_) => None,
            }
        };
        let mut atoms: Vec<JoinAtom> = Vec::new();
        let mut equals: Vec<(Arg, Arg, bool)> = Vec::new();
        for conjunct in decl.pre.conjuncts() {
            match conjunct {
                ir::Cond::Atom(atom) if atom.qualifier.is_none() => {
                    let args: Option<Vec<Arg>> = atom.args.iter().map(slot).collect();
                    if let Some(args) = args {
                        atoms.push(JoinAtom { pred: self.domain.pred_name(atom.pred).to_string(), args });
                    }
                }
                // A wildcard has no slot, so `slot` drops an equality that mentions one.
                ir::Cond::Equal { left, right, negated, .. } => {
                    if let (Some(l), Some(r)) = (slot(left), slot(right)) {
                        equals.push((l, r, *negated));
                    }
                }
                _ => {}
            }
        }
        let last = |args: &[Arg]| args.iter().filter_map(|a| a.param()).max();
        // Atoms and (in)equalities without parameters decide the whole action at once.
        let bound: Vec<u32> = Vec::new();
        if atoms.iter().any(|a| last(&a.args).is_none() && !reach.holds(&a.pred, &a.resolve(&bound)))
            || equals.iter().any(|(l, r, neg)| last(&[*l, *r]).is_none() && (l.get(&bound) == r.get(&bound)) == *neg)
        {
            return Ok(Vec::new());
        }
        let depth_of = |pos: usize| -> Plan {
            let here: Vec<usize> =
                (0..atoms.len()).filter(|i| atoms.get(*i).is_some_and(|a| last(&a.args) == Some(pos))).collect();
            let generator = here.iter().copied().find_map(|i| {
                let atom = atoms.get(i)?;
                let at: Vec<usize> =
                    atom.args.iter().enumerate().filter(|(_, a)| a.param() == Some(pos)).map(|(k, _)| k).collect();
                match at.as_slice() {
                    [k] => Some((i, *k)),
                    _ => None,
                }
            });
            let checks = here.into_iter().filter(|i| generator.is_none_or(|(g, _)| g != *i)).collect();
            let eqs = equals.iter().filter(|(l, r, _)| last(&[*l, *r]) == Some(pos)).copied().collect();
            Plan { generator, checks, eqs }
        };
        let plans: Vec<Plan> = (0..params.len()).map(depth_of).collect();
        let members: Vec<HashSet<u32>> = params.iter().map(|objects| objects.iter().copied().collect()).collect();
        let mut out = Vec::new();
        let mut binding = Vec::with_capacity(params.len());
        let cx = JoinCx { atoms: &atoms, plans: &plans, params: &params, members: &members, reach };
        cx.extend(&mut binding, &mut out);
        if out.len() > MAX_GROUND {
            return Err(GroundError::new(GroundErrorKind::TooLarge { limit: MAX_GROUND }, decl, decl.span));
        }
        Ok(out)
    }

    /// The cost of one grounding: the constant cost (default 1) plus every static function value
    /// the cost reads.
    fn cost(&self, decl: &ir::Action, binding: &[u32]) -> f64 {
        let mut cost = decl.cost.constant;
        for term in &decl.cost.terms {
            let ids: Option<Vec<u32>> = term
                .args
                .iter()
                .map(|t| match t {
                    ir::Term::Var(var, _) => binding.get(var.slot as usize).copied(),
                    ir::Term::Object(name, _) => self.object_id(name),
                    ir::Term::Wildcard(_) => None,
                })
                .collect();
            let function = self.domain.pred_name(term.function);
            cost += ids.and_then(|ids| self.values.get(function).and_then(|v| v.get(&ids)).copied()).unwrap_or(0.0);
        }
        cost
    }

    /// The ground action for one binding; `None` when its precondition is statically false.
    fn emit(&mut self, decl: &ir::Action, binding: &[u32], cost: f64) -> Result<Option<Action>, GroundError> {
        let name = decl.name.clone();
        let mut env: Env = binding.to_vec();
        let pre = self.cond(&decl.pre, &mut env, decl, 0)?;
        if pre == Formula::False {
            return Ok(None);
        }
        let Split { pos: pre_pos, neg: pre_neg, other } = pre.split();
        if pre_pos.iter().any(|f| pre_neg.binary_search(f).is_ok()) {
            return Ok(None);
        }
        let mut effects = Vec::new();
        env.truncate(binding.len());
        self.effects(&decl.effects, &mut env, &Formula::True, &mut effects, decl, 0)?;
        let mut add = Vec::new();
        let mut del = Vec::new();
        let mut cond = Vec::new();
        for effect in effects {
            if effect.cond == Formula::True {
                add.extend(effect.add);
                del.extend(effect.del);
            } else {
                cond.push(effect);
            }
        }
        add.sort_unstable();
        add.dedup();
        del.sort_unstable();
        del.dedup();
        let args =
            binding.iter().map(|o| self.objects.get(*o as usize).map(|(n, _)| n.clone()).unwrap_or_default()).collect();
        let objects = binding.iter().filter_map(|o| self.member_ids.get(*o as usize).copied()).collect();
        Ok(Some(Action { name, args, objects, pre_pos, pre_neg, pre_other: other, add, del, cond, cost }))
    }
}

/// The span of an effect: its atom's, or the `forall`'s.
fn effect_span(effect: &ir::Effect) -> Span {
    match effect {
        ir::Effect::Add(atom) | ir::Effect::Delete(atom) => atom.span,
        ir::Effect::Forall { span, .. } => *span,
    }
}

/// Every combination of one object per position, the last position fastest, through the one
/// binding enumerator; more than [`MAX_GROUND`] of them is an error at `span`.
fn combinations(choices: &[Vec<u32>], action: &ir::Action, span: Span) -> Result<Vec<Vec<u32>>, GroundError> {
    let domains: Vec<&[u32]> = choices.iter().map(Vec::as_slice).collect();
    let mut out = Vec::new();
    match each_combination(&domains, MAX_GROUND, &mut |combination| {
        out.push(combination.to_vec());
        true
    }) {
        Enumerated::Overflow => Err(GroundError::new(GroundErrorKind::TooLarge { limit: MAX_GROUND }, action, span)),
        Enumerated::Complete | Enumerated::Stopped => Ok(out),
    }
}

/// An argument of a join atom: a parameter position or a fixed object.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Arg {
    Param(usize),
    Object(u32),
}

impl Arg {
    fn param(&self) -> Option<usize> {
        match self {
            Arg::Param(pos) => Some(*pos),
            Arg::Object(_) => None,
        }
    }

    fn get(&self, binding: &[u32]) -> Option<u32> {
        match self {
            Arg::Param(pos) => binding.get(*pos).copied(),
            Arg::Object(id) => Some(*id),
        }
    }
}

/// A top-level positive precondition atom, as join input.
struct JoinAtom {
    pred: String,
    args: Vec<Arg>,
}

impl JoinAtom {
    /// The arguments under a binding (parameters not yet bound read as `u32::MAX`).
    fn resolve(&self, binding: &[u32]) -> Vec<u32> {
        self.args.iter().map(|a| a.get(binding).unwrap_or(u32::MAX)).collect()
    }
}

/// What to do when parameter `pos` is bound: take candidates from the reach index of atom
/// `generator.0` at argument `generator.1` (else every object of the type), then check `checks`
/// (atoms whose last parameter is `pos`) and `eqs`.
struct Plan {
    generator: Option<(usize, usize)>,
    checks: Vec<usize>,
    eqs: Vec<(Arg, Arg, bool)>,
}

struct JoinCx<'a> {
    atoms: &'a [JoinAtom],
    plans: &'a [Plan],
    params: &'a [Vec<u32>],
    members: &'a [HashSet<u32>],
    reach: &'a Reach,
}

impl JoinCx<'_> {
    /// Extends a partial binding by its next parameter; the recursion depth is the number of
    /// parameters, which the caller bounds by [`MAX_DEPTH`].
    fn extend(&self, binding: &mut Vec<u32>, out: &mut Vec<Vec<u32>>) {
        let pos = binding.len();
        let (Some(plan), Some(objects), Some(members)) =
            (self.plans.get(pos), self.params.get(pos), self.members.get(pos))
        else {
            out.push(binding.clone());
            return;
        };
        if out.len() > MAX_GROUND {
            return;
        }
        let indexed;
        let candidates: &[u32] = match plan.generator.and_then(|(i, k)| self.atoms.get(i).map(|a| (a, k))) {
            Some((atom, k)) => {
                let mut key = atom.resolve(binding);
                if let Some(slot) = key.get_mut(k) {
                    *slot = u32::MAX;
                }
                indexed = self.reach.values(&atom.pred, k, &key);
                indexed
            }
            None => objects,
        };
        for object in candidates {
            if plan.generator.is_some() && !members.contains(object) {
                continue;
            }
            binding.push(*object);
            let ok =
                plan.checks.iter().all(|i| {
                    self.atoms.get(*i).is_some_and(|atom| self.reach.holds(&atom.pred, &atom.resolve(binding)))
                }) && plan.eqs.iter().all(|(l, r, negated)| (l.get(binding) == r.get(binding)) != *negated);
            if ok {
                self.extend(binding, out);
            }
            binding.pop();
        }
    }
}

/// The facts reached so far, with an index from (predicate, argument position, the other
/// arguments) to the values at that position.
#[derive(Default)]
struct Reach {
    facts: HashMap<String, HashSet<Vec<u32>>>,
    index: HashMap<(String, usize, Vec<u32>), Vec<u32>>,
}

impl Reach {
    /// Adds a fact; true if it is new.
    fn add(&mut self, pred: &str, args: &[u32]) -> bool {
        if !self.facts.entry(pred.to_string()).or_default().insert(args.to_vec()) {
            return false;
        }
        for (k, value) in args.iter().enumerate() {
            let mut key = args.to_vec();
            if let Some(slot) = key.get_mut(k) {
                *slot = u32::MAX;
            }
            self.index.entry((pred.to_string(), k, key)).or_default().push(*value);
        }
        true
    }

    fn holds(&self, pred: &str, args: &[u32]) -> bool {
        self.facts.get(pred).is_some_and(|facts| facts.contains(args))
    }

    fn values(&self, pred: &str, k: usize, key: &[u32]) -> &[u32] {
        self.index.get(&(pred.to_string(), k, key.to_vec())).map_or(&[], Vec::as_slice)
    }
}
