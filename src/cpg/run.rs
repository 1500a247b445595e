//! Generating rows: both plans of a scenario, their efforts and the label, on a thread pool,
//! handed to the caller in enumeration order.
//!
//! ```text
//!  scenario ─┬─► plan_member(never)  ─► effort_without ─┐
//!            └─► plan_member(always) ─► effort_with ────┴─► ITE = with − without ─► label = ITE < 0
//! ```
//!
//! Workers take scenarios in order from a shared counter, so the rows finished at any moment
//! are close to a prefix of the enumeration; the caller receives them strictly in order. That
//! is what makes the output byte-identical for any `--jobs`, and a resumed run's file equal to
//! an uninterrupted one.

use std::collections::BTreeMap;
use std::fmt;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc;

use crate::cpg::features::features;
use crate::cpg::row::{EffortKind, Feature, Ordered, Row, RowSettings, VERSION};
use crate::decide::Strategy;
use crate::lgp::drive::{drive, DriveError, Verdict};
use crate::lgp::trajectory;
use crate::lower::problem::ProblemInfo;
use crate::model::Instance;
use crate::plan::chain::End;
use crate::plan::effort::{self, EffortError};
use crate::plan::member::{plan_member, PlanError, Planned};
use crate::plan::search::Options;

/// The domain every scenario of a run belongs to.
#[derive(Clone, Copy, Debug)]
pub struct Inputs<'a> {
    /// The lowered domain: planning, effort and features read it.
    pub ir: &'a crate::ir::Domain,
}

/// One member of a family, at its position in the run.
#[derive(Clone, Copy, Debug)]
pub struct Scenario<'a> {
    pub seq: u64,
    pub problem: &'a str,
    pub instance: &'a Instance,
}

impl Scenario<'_> {
    /// The row id: `<problem>/<member>`, or the problem's name for a problem without parameters.
    pub fn id(&self) -> String {
        if self.instance.member.is_empty() {
            self.problem.to_string()
        } else {
            format!("{}/{}", self.problem, self.instance.member)
        }
    }
}

/// How the rows are computed; all of it is recorded in every row (`search`, `heuristic`,
/// `budget_nodes`, `budget_seconds`, `budget_memory`, `seed`).
#[derive(Clone, Debug)]
pub struct Settings {
    /// The search both plans use; breadth-first search by default, as in the reference, whose
    /// effort formulas assume the plans it finds first.
    pub search: Options,
    /// Recorded in every row. Neither effort draws random numbers, so it changes nothing else.
    pub seed: u64,
    /// `Some`: trajectory effort (`--effort trajectory`), each plan driven through LGP with these
    /// settings (`lgp::drive`) and measured on its checked path; `None`: reference effort.
    pub motion: Option<crate::lgp::drive::Settings>,
}

impl Settings {
    /// The settings as rows record them.
    pub fn recorded(&self) -> RowSettings {
        RowSettings {
            effort_kind: if self.motion.is_some() { EffortKind::Trajectory } else { EffortKind::Reference },
            search: self.search.algorithm,
            heuristic: self.search.heuristic,
            budget_nodes: self.search.budget_nodes,
            budget_seconds: self.search.budget_time.map(|t| t.as_secs_f64()),
            budget_memory: self.search.budget_memory,
            seed: self.seed,
        }
    }
}

/// Every member of the families, in order, numbered across families.
pub fn scenarios<'a>(families: &[&'a ProblemInfo]) -> Vec<Scenario<'a>> {
    let mut out = Vec::new();
    for family in families {
        for instance in family.built.values() {
            out.push(Scenario { seq: out.len() as u64, problem: &family.name, instance });
        }
    }
    out
}

/// The scenarios of shard `index` of `count` (1-based): every `count`-th one, so that shards of a
/// family whose members grow in size get equal shares of the work.
pub fn shard<'a>(scenarios: &[Scenario<'a>], index: u64, count: u64) -> Vec<Scenario<'a>> {
    scenarios.iter().filter(|s| count > 0 && s.seq % count == index.saturating_sub(1)).copied().collect()
}

/// Why a scenario has no row.
#[derive(Debug)]
pub enum RowError {
    /// The member cannot be planned at all, or a plan failed validation.
    Plan { id: String, error: PlanError },
    /// A plan was found but its reference effort cannot be computed.
    Effort { id: String, error: EffortError },
    /// `--effort trajectory`: LGP cannot take the member's plans (a scene without a robot, a
    /// step without a skeleton).
    Motion { id: String, error: Box<DriveError> },
    /// An effort, ITE or distance is infinite or not a number (a scene coordinate out of
    /// range): JSON cannot hold it, and a label from it would be meaningless.
    NotFinite { id: String, what: String },
}

impl fmt::Display for RowError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RowError::Plan { id, error } => write!(f, "cannot plan `{id}`: {error}"),
            // The code is the diagnostic's own (`error[E0711 effort-no-scene]: …`), not the text's.
            RowError::Effort { id, error } => write!(f, "cannot compute the effort of `{id}`: {error}"),
            RowError::NotFinite { id, what } => write!(f, "{what} is not a finite number in scenario `{id}`"),
            RowError::Motion { id, error } => match error.as_ref() {
                DriveError::Plan(error) => write!(f, "cannot plan `{id}`: {error}"),
                DriveError::Lgp(error) => write!(f, "cannot plan the motion of `{id}`: {error}"),
                DriveError::NoRobot => write!(f, "cannot plan the motion of `{id}`: its scene has no robot"),
            },
        }
    }
}

/// Computes one scenario's row: the plan without the auxiliary objects (strategy `never`), the
/// plan with all of them (strategy `always`, Ψ chained), both efforts, ITE and label. With
/// trajectory effort each plan is the first of its search whose path LGP accepts, and a member
/// without one has the outcome `unsolvable` and no effort.
pub fn row(inputs: Inputs<'_>, scenario: &Scenario<'_>, settings: &Settings) -> Result<Row, RowError> {
    let id = scenario.id();
    let instance = scenario.instance;
    let plan = |strategy| -> Result<(Planned, Option<f64>), RowError> {
        let Some(motion) = &settings.motion else {
            let planned = plan_member(inputs.ir, &[], instance, strategy, &settings.search)
                .map_err(|error| RowError::Plan { id: id.clone(), error })?;
            let effort = match planned.chained.end {
                End::Found => Some(
                    effort::reference(inputs.ir, instance, &planned.chained.plan)
                        .map_err(|error| RowError::Effort { id: id.clone(), error })?,
                ),
                _ => None,
            };
            return Ok((planned, effort));
        };
        let driven = drive(inputs.ir, &[], instance, strategy, &settings.search, motion)
            .map_err(|error| RowError::Motion { id: id.clone(), error: Box::new(error) })?;
        let effort = match &driven.verdict {
            Verdict::Accepted(lgp, _) => lgp.path.as_ref().map(|path| trajectory::path_effort(instance, path)),
            Verdict::Infeasible { .. } | Verdict::CheckFailed | Verdict::NoPlan => None,
        };
        Ok((driven.planned, effort))
    };
    let (without, effort_without) = plan(Strategy::Never)?;
    let (with, effort_with) = plan(Strategy::Always)?;
    let ite = effort_with.zip(effort_without).map(|(w, wo)| w - wo);
    let not_finite = |what: &str| RowError::NotFinite { id: id.clone(), what: what.to_string() };
    for (what, value) in [
        ("the effort without the auxiliary objects", effort_without),
        ("the effort with the auxiliary objects", effort_with),
        ("the ITE", ite),
    ] {
        if value.is_some_and(|v| !v.is_finite()) {
            return Err(not_finite(what));
        }
    }
    let auxiliary: Vec<String> = with.decision.used().map(|d| d.object.clone()).collect();
    let features = features(inputs.ir, instance, &auxiliary);
    if let Some((name, _)) = features.iter().find(|(_, v)| matches!(v, Feature::Number(n) if !n.is_finite())) {
        return Err(not_finite(&format!("feature `{name}`")));
    }
    let steps = |planned: &Planned| planned.chained.plan.iter().map(|step| step.text()).collect();
    let recorded = settings.recorded();
    Ok(Row {
        id: id.clone(),
        seq: scenario.seq,
        task: inputs.ir.name.clone(),
        problem: scenario.problem.to_string(),
        params: Ordered(instance.params.clone()),
        features,
        auxiliary,
        init: instance.init.iter().map(|fact| fact.text()).collect(),
        goal: instance
            .goal
            .iter()
            .map(|literal| if literal.positive { literal.atom.text() } else { format!("not {}", literal.atom.text()) })
            .collect(),
        outcome_without: without.chained.end,
        outcome_with: with.chained.end,
        plan_without: steps(&without),
        plan_with: steps(&with),
        effort_without,
        effort_with,
        ite,
        label: ite.map(|ite| u8::from(ite < 0.0)),
        effort_kind: recorded.effort_kind,
        search: recorded.search,
        heuristic: recorded.heuristic,
        budget_nodes: recorded.budget_nodes,
        budget_seconds: recorded.budget_seconds,
        budget_memory: recorded.budget_memory,
        seed: recorded.seed,
        version: VERSION,
    })
}

/// The number of worker threads for `jobs` asked for and `scenarios` to compute: a thread
/// without a scenario would only be started and stopped.
pub fn workers(jobs: usize, scenarios: usize) -> usize {
    jobs.min(scenarios).max(1)
}

/// Why a run stopped early.
#[derive(Debug)]
pub enum GenerateError<E> {
    /// A scenario has no row; rows before it in the enumeration have been handed over.
    Row(RowError),
    /// The caller's sink refused a row.
    Sink(E),
    /// The thread pool could not be built.
    Pool(String),
}

/// Computes the rows of `todo` on `jobs` threads (never more than there are scenarios) and hands
/// each to `sink` in the order of `todo`. The first error stops the run: workers finish the
/// scenario they are on and take no new one.
pub fn generate<E: Send>(
    inputs: Inputs<'_>,
    todo: &[Scenario<'_>],
    settings: &Settings,
    jobs: usize,
    mut sink: impl FnMut(Row) -> Result<(), E>,
) -> Result<(), GenerateError<E>> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(workers(jobs, todo.len()))
        .thread_name(|i| format!("irsc-cpg-{i}"))
        .build()
        .map_err(|error| GenerateError::Pool(error.to_string()))?;
    let next = AtomicUsize::new(0);
    let stop = AtomicBool::new(false);
    let (sender, receiver) = mpsc::channel::<(usize, Result<Row, RowError>)>();
    std::thread::scope(|scope| {
        let (next, stop) = (&next, &stop);
        scope.spawn(move || {
            let sender = sender;
            pool.broadcast(|_| {
                while !stop.load(Ordering::Relaxed) {
                    let index = next.fetch_add(1, Ordering::Relaxed);
                    let Some(scenario) = todo.get(index) else { break };
                    if sender.send((index, row(inputs, scenario, settings))).is_err() {
                        break;
                    }
                }
            });
        });
        // Rows arrive in any order; they leave in enumeration order.
        let mut pending = BTreeMap::new();
        let mut wanted = 0;
        let result = (|| {
            for (index, result) in &receiver {
                pending.insert(index, result);
                while let Some(result) = pending.remove(&wanted) {
                    wanted += 1;
                    sink(result.map_err(GenerateError::Row)?).map_err(GenerateError::Sink)?;
                }
            }
            Ok(())
        })();
        if result.is_err() {
            stop.store(true, Ordering::Relaxed);
        }
        drop(receiver);
        result
    })
}

#[cfg(test)]
mod tests {
    use super::workers;

    #[test]
    fn never_more_workers_than_scenarios_and_always_one() {
        assert_eq!(workers(1024, 15), 15);
        assert_eq!(workers(2, 15), 2);
        assert_eq!(workers(8, 0), 1);
        assert_eq!(workers(0, 5), 1);
    }
}
