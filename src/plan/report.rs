//! The plan report: everything `irsc plan` prints about one member, as a library value.
//!
//! ```text
//!  Request ─► plan_member ─► effort::breakdown (found plans) ─► Planning ─┬─ .report: PlanReport ─► JSON
//!                                                                         └─ .human() ─────────────► text
//! ```
//!
//! `irsc plan --format json` prints [`PlanReport`] serialised, and nothing else (a failure before
//! a report exists prints [`FailureReport`]); docs/reference/plan-report.schema.json is the JSON
//! Schema of both. The keys scripts read (`outcome`,
//! `decision[].use`, `decision[].rule`, `psi`, `plan`, `cost`, `effort.reference`) are stable:
//! later versions add keys, never remove or rename one. Every field of every report type is
//! declared in alphabetical order, so the JSON's keys come out sorted, as the reference promises.

use serde::Serialize;

use crate::decide::{ObjectDecision, Strategy, SubGoalKind};
use crate::diag::{Code, Severity};
use crate::ir::{self, EffortRole};
use crate::lower::Domain;
use crate::model::Instance;
use crate::model::Step;
use crate::plan::chain::{End, Phase};
use crate::plan::effort::{self, Breakdown, EffortError};
use crate::plan::member::{self, PlanError, Planned};
use crate::plan::search::{Algorithm, Heuristic, Limit, Options};
use crate::plan::validate::{cost_text, plan_text};

/// What to plan, and the names the report gives it.
pub struct Request<'a> {
    pub domain: &'a Domain,
    pub ir: &'a ir::Domain,
    pub rules: &'a [ir::RuleSet],
    pub instance: &'a Instance,
    pub strategy: Strategy,
    pub options: &'a Options,
    /// The domain's, the problem's and the member's names as the input spells them.
    pub domain_name: &'a str,
    pub problem_name: Option<&'a str>,
    pub member_name: &'a str,
    /// A step in the input's own names: PDDL inputs print the files' spelling (the planner's
    /// names are lowercased and mapped), so that VAL and Fast Downward read the plans.
    pub rename: &'a dyn Fn(&Step) -> Step,
}

/// A planned member with everything its report is made of.
#[derive(Clone, Debug, PartialEq)]
pub struct Planning {
    pub planned: Planned,
    /// The reference effort of the plan found (`None` without a plan).
    pub effort: Option<Result<Breakdown, EffortError>>,
    /// The whole plan in the input's own names.
    pub steps: Vec<Step>,
    pub report: PlanReport,
}

/// The JSON `irsc plan --format json` prints (docs/reference/cli.md lists the keys).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PlanReport {
    /// The budget that ran out when `outcome` is `budget`: `nodes`, `time` or `memory`.
    pub budget: Option<Limit>,
    /// The plan's cost, `None` unless found.
    pub cost: Option<f64>,
    pub decision: Vec<DecisionReport>,
    /// What the human output says besides the plan, as diagnostics: for now, why the effort of
    /// a plan found is not defined.
    pub diagnostics: Vec<DiagnosticReport>,
    pub domain: String,
    pub effort: EffortReport,
    /// The sub-goal IRS could not reach and fell back from to the plain goal.
    pub fallback: Option<String>,
    /// The parameter values, or the problem's name for a problem without parameters.
    pub member: String,
    /// What `--motion` did: the plans LGP ran on and the ones it rejected (absent without it).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub motion: Option<MotionReport>,
    pub outcome: End,
    pub phases: Vec<PhaseReport>,
    /// The whole plan, one `(action arg ...)` a step; empty unless found.
    pub plan: Vec<String>,
    pub problem: Option<String>,
    /// The sub-goals Ψ as text, in order.
    pub psi: Vec<String>,
    pub search: SearchReport,
    pub strategy: Strategy,
    /// `--motion`: the seconds of each bound over every LGP run (run-dependent, like
    /// `search.seconds`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub timing: Option<TimingReport>,
    /// `--motion`: the accepted plan's path, one segment per plan step.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub trajectory: Option<TrajectoryReport>,
    /// `--motion`: the accepted path's largest constraint violations.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub violations: Option<ViolationsReport>,
}

/// What `irsc plan --motion` did.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MotionReport {
    /// `feasible` (a plan's path passed the checker), `infeasible` (every plan LGP ran on was
    /// rejected by a bound), `check-failed` (no plan accepted, and the independent checker
    /// rejected a path, refined and started tucked, after P_pose and P_seq were feasible), `no-plan` (the
    /// search found none: `outcome` says why).
    pub outcome: MotionOutcome,
    /// The symbolic plans LGP ran on.
    pub plans: usize,
    /// Every rejected plan, in the order tried.
    pub rejected: Vec<RejectedReport>,
    /// P_path's slices per plan step of the accepted path (twice `--steps` when refined or
    /// started tucked).
    pub steps: Option<usize>,
}

/// How `--motion` ended; serialised as `feasible`, `infeasible`, `check-failed` or `no-plan`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum MotionOutcome {
    Feasible,
    Infeasible,
    CheckFailed,
    NoPlan,
}

/// A plan a bound rejected and why: the bound, the term, its slice and amount, and the mode.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RejectedReport {
    /// The rejected switch's step, `(pick pr2R obj0)` (P_pose only).
    pub action: Option<String>,
    /// The term's violation (scaled, as the tolerance reads it).
    pub amount: Option<f64>,
    /// A clearance term's two frames closest to each other at its slice (the sweep's deepest
    /// pair for `check`).
    pub between: Option<[String; 2]>,
    /// `pose` or `seq`: the bound that rejected the plan; `check`: P_pose and P_seq were
    /// feasible and the independent checker rejected the path, refined and started tucked (P_path's
    /// feasibility is the checker's verdict, so a rejected P_path is reported as `check`).
    pub bound: String,
    /// The mode from the rejected switch on (P_pose only).
    pub mode: Option<String>,
    pub plan: Vec<String>,
    pub slice: Option<usize>,
    /// The rejected switch, 1-based like the plan's steps (P_pose only).
    pub switch: Option<usize>,
    pub term: Option<String>,
    /// `check` only: the seconds from the path's start (1 s a slice, as `--trajectory-out`) of
    /// the dense point where the term is violated most.
    pub time: Option<f64>,
}

/// The seconds each bound took, summed over every LGP run of the member.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TimingReport {
    pub path: f64,
    pub pose: f64,
    pub seq: f64,
}

/// A path: the variables' names and each plan step's configurations.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TrajectoryReport {
    /// `ROBOT.JOINT`, `ROBOT.base_x`, `ROBOT.base_y`, `ROBOT.base_theta`, in configuration order.
    pub joints: Vec<String>,
    pub segments: Vec<SegmentReport>,
}

/// One plan step's slices.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SegmentReport {
    pub action: String,
    /// 1-based, in plan order.
    pub step: usize,
    /// One row per slice, the whole configuration (radians and metres); the step's keyframe is
    /// the last row.
    pub values: Vec<Vec<f64>>,
}

/// The largest violations of the accepted path, as the second check found them.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ViolationsReport {
    /// Per feature kind, in its own unit (docs/reference/cli.md, "Motion").
    pub by_kind: std::collections::BTreeMap<String, f64>,
    /// The largest of `by_kind`.
    pub max: f64,
    /// The checker's tolerance on each term's scaled value.
    pub tolerance: f64,
}

/// The verdict on one auxiliary object and why.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DecisionReport {
    pub auxiliary: String,
    pub conditions: Vec<ConditionReport>,
    pub confidence: Option<f64>,
    pub file: Option<String>,
    pub object: String,
    /// The other rules about this object that matched and did not decide, in file order (the
    /// human output's `also matched:` lines).
    pub others: Vec<OtherRuleReport>,
    /// Under `decide by confidence`: the rules that would have decided otherwise and did not
    /// hold (the human output's `passed over:` lines); absent when empty.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub passed_over: Vec<crate::decide::PassedOver>,
    pub provenance: Option<ProvenanceReport>,
    pub reason: String,
    pub rule: Option<String>,
    pub support: Option<u64>,
    #[serde(rename = "use")]
    pub used: bool,
    /// How the vote came out, for rule files that `decide by vote` (absent otherwise).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub vote: Option<crate::decide::Vote>,
}

/// One top-level conjunct of the deciding rule's condition.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ConditionReport {
    pub held: bool,
    pub text: String,
}

/// A matching rule that did not decide.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct OtherRuleReport {
    pub confidence: f64,
    pub file: String,
    pub rule: String,
    #[serde(rename = "use")]
    pub used: bool,
}

/// A finding about the run that has a registered code but no place in a file (runtime codes
/// carry no span): its keys are those of `irsc check --format json` that need none.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DiagnosticReport {
    pub code: &'static str,
    pub help: Option<String>,
    pub message: String,
    pub name: &'static str,
    pub severity: Severity,
}

impl DiagnosticReport {
    pub fn new(code: &'static Code, message: String, help: Option<String>) -> DiagnosticReport {
        DiagnosticReport { code: code.code, help, message, name: code.name, severity: code.severity }
    }
}

/// What `irsc plan --format json` prints when it fails before a report exists: files with
/// errors (`diagnostics` as `irsc check --format json` gives them), a usage or IO error, an
/// internal error. `outcome` is always `error`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FailureReport {
    /// The diagnostics (objects as `irsc check --format json` prints them); empty for a usage
    /// or IO error.
    pub diagnostics: Vec<serde_json::Value>,
    /// How to fix a usage error; `None` otherwise.
    pub help: Option<String>,
    /// A usage, IO or internal error as one sentence; `None` when `diagnostics` says it all.
    pub message: Option<String>,
    pub outcome: FailureOutcome,
}

/// The outcome of a [`FailureReport`]: serialised as `error`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum FailureOutcome {
    Error,
}

impl FailureReport {
    pub fn to_json(&self) -> Result<String, serde_json::Error> {
        serde_json::to_string(self)
    }
}

/// The deciding rule's `source` clause.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ProvenanceReport {
    pub dataset: Option<String>,
    /// The learnt rules' dataset hash and split, present when the `source` clause states them.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub hash: Option<String>,
    pub learner: String,
    pub seed: Option<u64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub split: Option<(f64, f64)>,
}

/// One sub-problem of the chain.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PhaseReport {
    /// The action subset, `None` for every action.
    pub actions: Option<Vec<String>>,
    /// The budget that ran out in this phase.
    pub budget: Option<Limit>,
    pub cost: Option<f64>,
    pub expanded: u64,
    pub generated: u64,
    pub goal: String,
    pub kind: SubGoalKind,
    pub object: Option<String>,
    pub outcome: End,
    pub plan: Vec<String>,
}

/// The plan's effort measures.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct EffortReport {
    /// The reference effort; `None` without a plan or without a scene (PDDL problems).
    pub reference: Option<f64>,
    /// Each step's share of the reference effort, in plan order (empty when `reference` is
    /// `None`); the shares are computed in reverse plan order (docs/reference/effort.md).
    pub steps: Vec<StepEffortReport>,
    /// `--motion`: the accepted path's total joint displacement (docs/reference/effort.md,
    /// "Trajectory effort").
    #[serde(skip_serializing_if = "Option::is_none")]
    pub trajectory: Option<f64>,
}

/// One step's share of the reference effort, as the human output's `effort +C` column.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StepEffortReport {
    pub cost: f64,
    /// True for a delivery by a helper robot (half the Euclidean distance from its start).
    pub helper: bool,
    /// The action's `effort` role; `None` for an action without one, which costs nothing.
    pub role: Option<EffortRole>,
    /// 1-based, in plan order.
    pub step: usize,
}

/// The search, its statistics summed over the phases.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SearchReport {
    pub algorithm: Algorithm,
    pub expanded: u64,
    pub generated: u64,
    pub heuristic: Heuristic,
    /// The largest counted memory of one search in bytes, what `--budget-memory` limits.
    pub memory: u64,
    /// Wall-clock time: with any `timing` key, the only thing that differs between two runs.
    pub seconds: f64,
}

/// Plans the member (see [`member::plan_member`]), measures the effort of a plan found and builds
/// its report.
pub fn plan(request: &Request<'_>) -> Result<Planning, PlanError> {
    let planned = member::plan_member(request.ir, request.rules, request.instance, request.strategy, request.options)?;
    Ok(from_planned(request, planned))
}

/// The report of a member planned already (`irsc plan --motion` plans through `lgp::drive`).
pub fn from_planned(request: &Request<'_>, mut planned: Planned) -> Planning {
    // A problem without parameters has an empty member; the report names it by the problem.
    if planned.decision.member.is_empty() {
        planned.decision.member = request.member_name.to_string();
    }
    let chained = &planned.chained;
    let found = chained.end == End::Found;
    let effort = found.then(|| effort::breakdown(request.ir, request.instance, &chained.plan));
    let rename = request.rename;
    let texts = |plan: &[Step]| plan.iter().map(|step| rename(step).text()).collect::<Vec<_>>();
    let steps: Vec<Step> = chained.plan.iter().map(rename).collect();
    let breakdown = effort.as_ref().and_then(|e| e.as_ref().ok());
    let diagnostics = match &effort {
        // A problem without a scene (any PDDL problem) has nothing to measure: not a finding.
        Some(Err(failure)) if *failure != EffortError::NoScene => vec![DiagnosticReport::new(
            failure.code(),
            format!("the reference effort is not defined: {failure}"),
            Some(format!("`irsc explain {}` says what the effort needs", failure.code().code)),
        )],
        _ => Vec::new(),
    };
    let report = PlanReport {
        budget: chained.limit,
        cost: found.then_some(chained.cost),
        decision: planned.decision.objects.iter().map(decision_report).collect(),
        diagnostics,
        domain: request.domain_name.to_string(),
        effort: EffortReport {
            reference: breakdown.map(|b| b.total),
            steps: breakdown
                .map(|b| {
                    b.steps
                        .iter()
                        .map(|c| StepEffortReport { cost: c.cost, helper: c.helper, role: c.role, step: c.step })
                        .collect()
                })
                .unwrap_or_default(),
            trajectory: None,
        },
        fallback: planned.fallback.clone(),
        member: request.member_name.to_string(),
        motion: None,
        outcome: chained.end,
        phases: chained
            .phases
            .iter()
            .map(|phase| PhaseReport {
                actions: phase.actions.clone(),
                budget: phase.limit,
                cost: (phase.end == End::Found).then_some(phase.cost),
                expanded: phase.stats.expanded,
                generated: phase.stats.generated,
                goal: phase.goal.clone(),
                kind: phase.kind,
                object: phase.object.clone(),
                outcome: phase.end,
                plan: texts(&phase.plan),
            })
            .collect(),
        plan: steps.iter().map(Step::text).collect(),
        problem: request.problem_name.map(str::to_string),
        psi: planned.decision.psi.iter().map(|goal| goal.text.clone()).collect(),
        search: SearchReport {
            algorithm: request.options.algorithm,
            expanded: chained.stats.expanded,
            generated: chained.stats.generated,
            heuristic: request.options.heuristic,
            memory: chained.stats.memory,
            seconds: chained.stats.seconds,
        },
        strategy: planned.decision.strategy,
        timing: None,
        trajectory: None,
        violations: None,
    };
    Planning { planned, effort, steps, report }
}

fn decision_report(object: &ObjectDecision) -> DecisionReport {
    DecisionReport {
        auxiliary: object.auxiliary.clone(),
        conditions: object.conditions.iter().map(|c| ConditionReport { held: c.held, text: c.text.clone() }).collect(),
        confidence: object.confidence,
        file: object.file.clone(),
        object: object.object.clone(),
        others: object
            .others
            .iter()
            .map(|other| OtherRuleReport {
                confidence: other.confidence,
                file: other.file.clone(),
                rule: other.rule.clone(),
                used: other.used,
            })
            .collect(),
        passed_over: object.passed_over.clone(),
        provenance: object.provenance.as_ref().map(|p| ProvenanceReport {
            dataset: p.dataset.clone(),
            hash: p.hash.clone(),
            learner: p.learner.clone(),
            seed: p.seed,
            split: p.split,
        }),
        reason: object.reason.clone(),
        rule: object.rule.clone(),
        support: object.support,
        used: object.used,
        vote: object.vote.clone(),
    }
}

impl PlanReport {
    /// The report as one line of JSON, what `irsc plan --format json` prints before its newline.
    pub fn to_json(&self) -> Result<String, serde_json::Error> {
        serde_json::to_string(self)
    }

    /// `bfs`, or the algorithm with its heuristic: `astar with hmax`.
    fn search_name(&self) -> String {
        match self.search.algorithm {
            Algorithm::Bfs => "bfs".to_string(),
            other => format!("{} with {}", other.as_str(), self.search.heuristic.as_str()),
        }
    }
}

impl Planning {
    /// The plan in the IPC format VAL reads, for `--plan-out` (`None` without a plan).
    pub fn ipc_text(&self) -> Option<String> {
        let chained = &self.planned.chained;
        (chained.end == End::Found).then(|| plan_text(&self.steps, chained.cost, self.planned.unit_cost))
    }

    /// The report for people: the decision with its explanation, the plan with each step's share
    /// of the effort (grouped by phase when there are several), the effort and the search.
    pub fn human(&self) -> String {
        let report = &self.report;
        let mut text = self.planned.decision.text();
        if let Some(goal) = &report.fallback {
            text.push_str(&format!(
                "fallback: the sub-goal `{goal}` cannot be reached, so the plain goal was planned instead\n"
            ));
        }
        let chained = &self.planned.chained;
        match chained.end {
            End::Found => {
                text.push_str(&format!(
                    "plan for {}: {}, cost {}\n",
                    report.member,
                    crate::diag::plural(report.plan.len(), "step"),
                    cost_text(chained.cost)
                ));
                let mut number = 0;
                let several = report.phases.len() > 1;
                for (phase, phase_report) in chained.phases.iter().zip(&report.phases) {
                    if several {
                        text.push_str(&format!("  {}:\n", phase_title(phase)));
                    }
                    for step in &phase_report.plan {
                        number += 1;
                        let share = match &self.effort {
                            Some(Ok(breakdown)) => breakdown
                                .steps
                                .get(number - 1)
                                .map(|c| format!("  effort +{}", effort_text(c.cost)))
                                .unwrap_or_default(),
                            _ => String::new(),
                        };
                        let line = format!("  {number:>4}. {step:<40}{share}");
                        text.push_str(line.trim_end());
                        text.push('\n');
                    }
                }
            }
            End::Unsolvable if report.motion.as_ref().is_some_and(|m| m.outcome == MotionOutcome::Infeasible) => {
                let tried = report.motion.as_ref().map_or(0, |m| m.plans);
                text.push_str(&format!(
                    "no geometrically feasible plan for {}: {} tried, each rejected by a bound\n",
                    report.member,
                    crate::diag::plural(tried, "plan")
                ));
            }
            End::Unsolvable if report.motion.as_ref().is_some_and(|m| m.outcome == MotionOutcome::CheckFailed) => {
                let tried = report.motion.as_ref().map_or(0, |m| m.plans);
                text.push_str(&format!(
                    "no checked trajectory for {}: {} tried; the independent checker rejected a path, refined \
                     and started tucked, that no bound had rejected\n",
                    report.member,
                    crate::diag::plural(tried, "plan")
                ));
            }
            End::Unsolvable => {
                let at = chained.phases.last().map(phase_title).unwrap_or_default();
                text.push_str(&format!("no plan for {}: {at} is unreachable\n", report.member));
            }
            End::Budget => {
                let at = chained.phases.last().map(phase_title).unwrap_or_default();
                match chained.limit {
                    Some(limit) => {
                        text.push_str(&format!(
                            "no plan for {} within the {} budget (stopped in {at})\n",
                            report.member,
                            limit.as_str()
                        ));
                        text.push_str(&budget_help(limit, &chained.stats));
                    }
                    None => {
                        text.push_str(&format!("no plan for {} within the budget (stopped in {at})\n", report.member));
                    }
                }
            }
        }
        match &self.effort {
            Some(Ok(breakdown)) => {
                text.push_str(&format!("effort (reference): {}\n", effort_text(breakdown.total)));
                // The shares are computed from the last step back; across chained sub-plans
                // that makes an earlier sub-plan's shares depend on the later ones, which the
                // grouped listing does not show.
                if report.phases.len() > 1 && !breakdown.steps.is_empty() {
                    text.push_str(
                        "  note: effort is charged from the last step back, as the reference does: a pick pays \
                         the travel from the pick after it (the last from the robot's start), so a sub-plan's \
                         shares depend on the later ones\n",
                    );
                }
            }
            // A problem without a scene (any PDDL problem) has nothing to measure; saying so on
            // every run would only be noise.
            Some(Err(EffortError::NoScene)) | None => {}
            Some(Err(failure)) => text.push_str(&format!("effort (reference): not defined ({failure})\n")),
        }
        if let Some(motion) = &report.motion {
            text.push_str(&motion_text(report, motion));
        }
        let search = &report.search;
        text.push_str(&format!(
            "search: {}; {} expanded, {} generated, {:.3} s\n",
            report.search_name(),
            search.expanded,
            search.generated,
            search.seconds
        ));
        text
    }
}

/// The `--motion` lines: the accepted path (its slices, the largest violation, the trajectory
/// effort) and every rejected plan with the bound, term, slice, amount and mode that rejected it.
fn motion_text(report: &PlanReport, motion: &MotionReport) -> String {
    let mut text = String::new();
    if let (Some(violations), Some(trajectory)) = (&report.violations, &report.trajectory) {
        let slices: usize = trajectory.segments.iter().map(|s| s.values.len()).sum();
        text.push_str(&format!(
            "motion: a path of {} ({} per step) passed the checker, largest violation {:.1e} (tolerance {:.0e} scaled)\n",
            crate::diag::plural(slices, "slice"),
            motion.steps.unwrap_or(0),
            violations.max,
            violations.tolerance
        ));
    }
    if let Some(effort) = report.effort.trajectory {
        text.push_str(&format!("effort (trajectory): {}\n", effort_text(effort)));
    }
    for (index, rejected) in motion.rejected.iter().enumerate() {
        text.push_str(&format!("  rejected plan {}: {}\n", index + 1, rejected.plan.join(" ")));
        text.push_str(&format!("    {}\n", rejection_text(rejected)));
    }
    text
}

/// Why a plan was rejected, in one line: `P_pose of switch 1 (pick pr2R obj0): term … violated
/// by 3.1e0 at slice 1, in mode obj0 held by pr2R`.
pub fn rejection_text(rejected: &RejectedReport) -> String {
    if let Some(time) = rejected.time {
        let mut text = "P_pose and P_seq feasible, the independent checker rejected the path".to_string();
        if let (Some(term), Some(amount)) = (&rejected.term, rejected.amount) {
            text.push_str(&format!(": term `{term}` violated by {amount:.3e} at t = {time:.3} s"));
            text.push_str(&between_text(rejected));
        }
        return text;
    }
    let mut text = format!("P_{}", rejected.bound);
    if let (Some(switch), Some(action)) = (rejected.switch, &rejected.action) {
        text.push_str(&format!(" of switch {switch} {action}"));
    }
    match (&rejected.term, rejected.amount, rejected.slice) {
        (Some(term), Some(amount), Some(slice)) => {
            text.push_str(&format!(": term `{term}` violated by {amount:.3e} at slice {slice}"));
            text.push_str(&between_text(rejected));
        }
        _ => text.push_str(": infeasible"),
    }
    if let Some(mode) = &rejected.mode {
        text.push_str(&format!(", in mode {mode}"));
    }
    text
}

/// ` between `a` and `b`` for a clearance rejection that names its pair, else nothing.
fn between_text(rejected: &RejectedReport) -> String {
    rejected.between.as_ref().map_or_else(String::new, |[a, b]| format!(" between `{a}` and `{b}`"))
}

/// The help line under a run out of budget: what ran out and the flag that gives more.
fn budget_help(limit: Limit, stats: &crate::plan::search::Stats) -> String {
    let spent = match limit {
        Limit::Nodes => format!("{} nodes expanded", stats.expanded),
        Limit::Time => format!("{:.3} s of search", stats.seconds),
        Limit::Memory => format!("{} MiB of counted search memory", mib_text(stats.memory)),
    };
    format!("  help: the search stopped after {spent}; give it more with `{} …`\n", limit.flag())
}

/// Bytes as MiB with one decimal.
fn mib_text(bytes: u64) -> String {
    format!("{:.1}", bytes as f64 / f64::from(1u32 << 20))
}

fn phase_title(phase: &Phase) -> String {
    match &phase.object {
        Some(object) => format!("{} `{object}`", phase.kind.as_str()),
        None => phase.kind.as_str().to_string(),
    }
}

/// An effort with three decimals, the precision of the scene coordinates' derived distances.
fn effort_text(value: f64) -> String {
    format!("{value:.3}")
}

#[cfg(test)]
mod tests {
    use serde_json::Value;

    use super::*;

    #[test]
    fn report_keys_are_sorted_at_every_depth() {
        let report = PlanReport {
            budget: None,
            cost: Some(2.0),
            decision: vec![DecisionReport {
                auxiliary: "tray".into(),
                conditions: vec![ConditionReport { held: true, text: "goal on(g, _)".into() }],
                confidence: Some(0.5),
                file: Some("rules/serving.irs".into()),
                object: "tray".into(),
                others: vec![OtherRuleReport { confidence: 0.5, file: "f".into(), rule: "near".into(), used: false }],
                passed_over: vec![crate::decide::PassedOver {
                    confidence: 1.0,
                    failed: vec!["count(o: item) = 1".into()],
                    file: "f".into(),
                    rule: "one".into(),
                    used: false,
                }],
                provenance: Some(ProvenanceReport {
                    dataset: Some("d".into()),
                    hash: Some("fnv1a64:0".into()),
                    learner: "hand".into(),
                    seed: Some(0),
                    split: Some((0.8, 0.2)),
                }),
                reason: "r".into(),
                rule: Some("far".into()),
                support: Some(3),
                used: true,
                vote: Some(crate::decide::Vote {
                    bias: -0.5,
                    rules: vec![crate::decide::RuleVote { file: "f".into(), rule: "far".into(), weight: 1.0 }],
                    score: 0.5,
                }),
            }],
            diagnostics: vec![DiagnosticReport::new(&crate::plan::codes::EFFORT_NO_ROBOT, "m".into(), None)],
            domain: "serving".into(),
            effort: EffortReport {
                reference: Some(1.5),
                steps: vec![StepEffortReport { cost: 1.5, helper: false, role: Some(EffortRole::Pick), step: 1 }],
                trajectory: Some(2.5),
            },
            fallback: None,
            member: "n=1".into(),
            motion: Some(MotionReport {
                outcome: MotionOutcome::Feasible,
                plans: 2,
                rejected: vec![RejectedReport {
                    action: Some("(pick r obj0)".into()),
                    amount: Some(0.5),
                    between: Some(["r".into(), "table".into()]),
                    bound: "pose".into(),
                    mode: Some("obj0 held by r".into()),
                    plan: vec!["(pick r obj0)".into()],
                    slice: Some(1),
                    switch: Some(1),
                    term: Some("t".into()),
                    time: None,
                }],
                steps: Some(4),
            }),
            outcome: End::Found,
            phases: vec![PhaseReport {
                actions: None,
                budget: None,
                cost: Some(2.0),
                expanded: 1,
                generated: 2,
                goal: "on(g, obj0)".into(),
                kind: SubGoalKind::Goal,
                object: None,
                outcome: End::Found,
                plan: vec!["(pick r obj0)".into()],
            }],
            plan: vec!["(pick r obj0)".into()],
            problem: Some("serving".into()),
            psi: vec!["on(g, obj0)".into()],
            search: SearchReport {
                algorithm: Algorithm::Bfs,
                expanded: 1,
                generated: 2,
                heuristic: Heuristic::Blind,
                memory: 0,
                seconds: 0.0,
            },
            strategy: Strategy::Irs,
            timing: Some(TimingReport { path: 1.0, pose: 0.5, seq: 0.2 }),
            trajectory: Some(TrajectoryReport {
                joints: vec!["r.j".into()],
                segments: vec![SegmentReport { action: "(pick r obj0)".into(), step: 1, values: vec![vec![0.5]] }],
            }),
            violations: Some(ViolationsReport {
                by_kind: [("above".to_string(), 1e-5), ("position".to_string(), 2e-5)].into_iter().collect(),
                max: 2e-5,
                tolerance: 1e-3,
            }),
        };
        // The serialiser keeps declaration order and serde_json's own map sorts its keys, so
        // the text equals its re-print through a map exactly when every object's keys are sorted.
        let text = report.to_json().unwrap();
        let sorted = serde_json::to_string(&serde_json::from_str::<Value>(&text).unwrap()).unwrap();
        assert_eq!(text, sorted);
    }
}
