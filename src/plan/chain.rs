//! Ψ chaining, the task-level Mini-LGP: solve the sub-goals in order, each sub-plan a fixed
//! prefix of the next search.
//!
//! ```text
//!  Ψ = prepare(tray) ─► share(tray) (the final goal)
//!      search from init      search from the state prepare reached
//!      with A_ψ = {pick, place}   with every action
//! ```
//!
//! Each phase is its own search on the ground task with the initial state replaced by the state
//! the previous phase reached, the goal replaced by the sub-goal, and the actions restricted to
//! the sub-goal's `using` subset. The node and time budgets are shared by all phases: a phase
//! gets what the phases before it left. The memory budget bounds each phase on its own, since a
//! phase's states are freed before the next phase starts.

use std::collections::BTreeMap;
use std::time::Instant;

use serde::{Deserialize, Serialize};

use crate::decide::{SubGoal, SubGoalKind};
use crate::model::{Formula, GroundAtom, Instance, Literal, ObjectId, Step};
use crate::plan::ground::{self, Task};
use crate::plan::search::{self, Limit, Options, Outcome, Stats};

/// How a phase, or the whole chain, ended; serialised as `found`, `unsolvable` or `budget`
/// (plan reports and dataset rows).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum End {
    Found,
    /// The phase's sub-goal is unreachable from the state it starts in with its actions.
    Unsolvable,
    /// The shared budget ran out during this phase.
    Budget,
}

impl End {
    pub fn as_str(self) -> &'static str {
        match self {
            End::Found => "found",
            End::Unsolvable => "unsolvable",
            End::Budget => "budget",
        }
    }
}

/// One solved (or failed) sub-problem.
#[derive(Clone, Debug, PartialEq)]
pub struct Phase {
    pub kind: SubGoalKind,
    /// The auxiliary object the phase belongs to (`None` for the plain goal).
    pub object: Option<String>,
    /// The sub-goal as text.
    pub goal: String,
    /// The action subset, `None` for every action.
    pub actions: Option<Vec<String>>,
    pub end: End,
    /// The budget that ran out, when `end` is `Budget`.
    pub limit: Option<Limit>,
    /// The phase's own steps (empty unless found).
    pub plan: Vec<Step>,
    pub cost: f64,
    pub stats: Stats,
}

/// The chained result: every phase run, and the whole plan when all of them were found.
#[derive(Clone, Debug, PartialEq)]
pub struct Chained {
    pub end: End,
    /// The budget that ran out, when `end` is `Budget`.
    pub limit: Option<Limit>,
    pub phases: Vec<Phase>,
    /// The concatenated plan (empty unless every phase was found).
    pub plan: Vec<Step>,
    pub cost: f64,
    /// The phases' statistics summed (`memory`: the largest phase's).
    pub stats: Stats,
}

/// Solves Ψ in order on `task`, the member's ground task. Ground actions binding an object of
/// `avoid` (the auxiliary objects decided against) are left out of every phase: an avoided tray
/// is not picked up on the way either.
pub fn chain(
    task: &Task,
    instance: &Instance,
    psi: &[SubGoal],
    avoid: &[ObjectId],
    options: &Options,
) -> Result<Chained, StepDoesNotApply> {
    let start = Instant::now();
    let index: BTreeMap<&GroundAtom, u32> = task.facts.iter().zip(0u32..).collect();
    let mut state = task.init_state();
    let mut phases = Vec::new();
    let mut plan = Vec::new();
    let mut cost = 0.0;
    let mut total = Stats::default();
    let mut end = End::Found;
    for sub_goal in psi {
        let used = total.expanded;
        let phase_options = Options {
            budget_nodes: options.budget_nodes.map(|n| n.saturating_sub(used)),
            budget_time: options.budget_time.map(|t| t.saturating_sub(start.elapsed())),
            ..options.clone()
        };
        let sub_task = sub_task(task, instance, &index, &state, sub_goal, avoid);
        let outcome = search::search(&sub_task, &phase_options);
        let stats = outcome.stats().clone();
        total.expanded += stats.expanded;
        total.generated += stats.generated;
        total.memory = total.memory.max(stats.memory);
        let mut phase = Phase {
            kind: sub_goal.kind,
            object: sub_goal.object.clone(),
            goal: sub_goal.text.clone(),
            actions: sub_goal.actions.clone(),
            end: End::Found,
            limit: None,
            plan: Vec::new(),
            cost: 0.0,
            stats,
        };
        match outcome {
            Outcome::Found { plan: steps, cost: step_cost, .. } => {
                // The sub-task's actions are the task's, so the steps apply; if they did not, the
                // grounder or the search has a bug, and going on from a wrong state would hide it.
                let Some((next, _)) = task.replay_from(&state, &steps) else {
                    return Err(StepDoesNotApply { goal: sub_goal.text.clone(), plan: steps });
                };
                state = next;
                phase.plan = steps;
                phase.cost = step_cost;
            }
            Outcome::Unsolvable { .. } => phase.end = End::Unsolvable,
            Outcome::Budget { limit, .. } => {
                phase.end = End::Budget;
                phase.limit = Some(limit);
            }
        }
        end = phase.end;
        if end == End::Found {
            plan.extend(phase.plan.iter().cloned());
            cost += phase.cost;
        }
        phases.push(phase);
        if end != End::Found {
            break;
        }
    }
    total.seconds = start.elapsed().as_secs_f64();
    if end != End::Found {
        plan.clear();
        cost = 0.0;
    }
    let limit = phases.last().and_then(|phase| phase.limit);
    Ok(Chained { end, limit, phases, plan, cost, stats: total })
}

/// A phase's plan that does not replay on the ground task: a bug in the grounder or the search.
#[derive(Clone, Debug, PartialEq)]
pub struct StepDoesNotApply {
    pub goal: String,
    pub plan: Vec<Step>,
}

impl std::fmt::Display for StepDoesNotApply {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let steps: Vec<String> = self.plan.iter().map(Step::text).collect();
        write!(f, "the plan found for the sub-goal `{}` does not replay: {}", self.goal, steps.join(" "))
    }
}

/// The task with `state` as its initial state, the sub-goal as its goal and only the sub-goal's
/// actions, none of them binding an avoided object.
pub fn sub_task(
    task: &Task,
    instance: &Instance,
    index: &BTreeMap<&GroundAtom, u32>,
    state: &[u64],
    goal: &SubGoal,
    avoid: &[ObjectId],
) -> Task {
    let init = (0..task.facts.len() as u32).filter(|fact| ground::has(state, *fact)).collect();
    let actions = task
        .actions
        .iter()
        .filter(|a| goal.actions.as_ref().is_none_or(|names| names.contains(&a.name)))
        .filter(|a| !a.objects.iter().any(|object| avoid.contains(object)))
        .cloned()
        .collect();
    // A plain conjunction becomes goal facts, which the heuristics see; anything else stays a
    // formula that only the goal test reads.
    let split = goal.cond.map(&mut |literal| fact_formula(literal, instance, index)).split();
    let goal_possible = split.other != Formula::False;
    Task {
        facts: task.facts.clone(),
        actions,
        init,
        goal_pos: split.pos,
        goal_neg: split.neg,
        goal_other: split.other,
        goal_possible,
    }
}

/// The sub-goal's literal as a formula over the task's facts. An atom the task has no fact for
/// never changes: no action adds or deletes it, so it is true exactly when the member starts with it.
fn fact_formula(literal: &Literal, instance: &Instance, index: &BTreeMap<&GroundAtom, u32>) -> Formula<u32> {
    let atom = match index.get(&literal.atom) {
        Some(fact) => Formula::Atom(*fact),
        None if instance.init.contains(&literal.atom) => Formula::True,
        None => Formula::False,
    };
    if literal.positive {
        atom
    } else {
        !atom
    }
}
