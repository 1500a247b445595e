//! Planning one problem member end to end: decide, ground, chain Ψ (with the IRS fallback) and
//! validate, as `irsc plan` does and as the tests and the dataset generator need it.
//!
//! ```text
//!  rules ─► decide ─► Ψ ─► chain ─┬─ found ─────────────► validate ─► Planned
//!                                 └─ unreachable (irs) ─► chain the plain goal (rest of the budget)
//! ```

use std::fmt;
use std::time::Instant;

use crate::decide::{self, Decision, Strategy};
use crate::diag::Code;
use crate::ir;
use crate::model::Instance;
use crate::plan::chain::{self, Chained, End, StepDoesNotApply};
use crate::plan::codes;
use crate::plan::ground::{self, GroundError};
use crate::plan::search::Options;
use crate::plan::validate;

/// A planned member: the decision, the chain that gave the answer and, when IRS fell back to the
/// plain goal, the sub-goal that could not be reached.
#[derive(Clone, Debug, PartialEq)]
pub struct Planned {
    pub decision: Decision,
    pub chained: Chained,
    pub fallback: Option<String>,
    /// Every ground action costs 1, so the plan's cost is its length (the IPC plan format says
    /// `unit cost` or `general cost`).
    pub unit_cost: bool,
}

/// Why a member could not be planned at all.
#[derive(Clone, Debug, PartialEq)]
pub enum PlanError {
    /// The domain uses something the grounder cannot plan with (a user-facing finding). Boxed:
    /// the error carries names and spans, and every planning result would otherwise carry its size.
    Ground(Box<GroundError>),
    /// A found plan does not replay or does not validate: a bug in irs.
    Internal(InternalError),
}

/// A plan the search found that irs cannot trust: always a bug in irs, never the input's fault.
#[derive(Clone, Debug, PartialEq)]
pub enum InternalError {
    /// A sub-goal's plan does not replay on the ground task (E0701).
    DoesNotReplay(StepDoesNotApply),
    /// The independent validator rejects the plan (E0702).
    DoesNotValidate(validate::Failure),
}

impl InternalError {
    /// The registered code of the error, which `irsc explain` documents.
    pub fn code(&self) -> &'static Code {
        match self {
            InternalError::DoesNotReplay(_) => &codes::PLAN_DOES_NOT_REPLAY,
            InternalError::DoesNotValidate(_) => &codes::PLAN_DOES_NOT_VALIDATE,
        }
    }
}

impl fmt::Display for InternalError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            InternalError::DoesNotReplay(failure) => failure.fmt(f),
            InternalError::DoesNotValidate(failure) => write!(f, "the plan found does not validate: {failure}"),
        }
    }
}

impl fmt::Display for PlanError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PlanError::Ground(failure) => failure.fmt(f),
            PlanError::Internal(failure) => failure.fmt(f),
        }
    }
}

impl From<StepDoesNotApply> for PlanError {
    fn from(failure: StepDoesNotApply) -> PlanError {
        PlanError::Internal(InternalError::DoesNotReplay(failure))
    }
}

/// Decides the member's auxiliary objects under `strategy`, solves Ψ and validates the plan.
///
/// With strategy `irs`, rules are advice: when a sub-goal they led to is unreachable, the plain
/// goal is planned instead with what is left of the budget, and `fallback` names the sub-goal.
/// `always` is the baseline that uses every auxiliary object, so it reports the unreachable
/// sub-goal instead. Every plan returned has passed the validator, which replays the lifted
/// domain semantics independently of the grounder and the search.
pub fn plan_member(
    ir: &ir::Domain,
    rules: &[ir::RuleSet],
    instance: &Instance,
    strategy: Strategy,
    options: &Options,
) -> Result<Planned, PlanError> {
    let start = Instant::now();
    let task = ground::ground(ir, instance).map_err(|failure| PlanError::Ground(Box::new(failure)))?;
    let decision = decide::decide(rules, ir, instance, strategy);
    let mut chained = chain::chain(&task, instance, &decision.psi, &decision.avoided(), options)?;
    let mut fallback = None;
    if strategy == Strategy::Irs && chained.end == End::Unsolvable && decision.used().next().is_some() {
        let plain = decide::decide(&[], ir, instance, Strategy::Never);
        let rest = Options {
            budget_nodes: options.budget_nodes.map(|n| n.saturating_sub(chained.stats.expanded)),
            budget_time: options.budget_time.map(|t| t.saturating_sub(start.elapsed())),
            ..options.clone()
        };
        let mut again = chain::chain(&task, instance, &plain.psi, &plain.avoided(), &rest)?;
        again.stats.expanded += chained.stats.expanded;
        again.stats.generated += chained.stats.generated;
        again.stats.seconds += chained.stats.seconds;
        again.stats.memory = again.stats.memory.max(chained.stats.memory);
        fallback = chained.phases.last().map(|phase| phase.goal.clone());
        chained = again;
    }
    if chained.end == End::Found {
        validate::validate(ir, instance, &chained.plan)
            .map_err(|failure| PlanError::Internal(InternalError::DoesNotValidate(failure)))?;
    }
    let unit_cost = task.actions.iter().all(|action| action.cost == 1.0);
    Ok(Planned { decision, chained, fallback, unit_cost })
}
