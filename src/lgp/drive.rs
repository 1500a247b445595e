//! The symbolic search driven by geometry: each plan of one enumeration (`plan::search`'s
//! `search_plans`, through Ψ's phases) is validated and handed to [`crate::lgp::run`]; a plan a
//! bound rejects is recorded and the search goes on to its next plan, up to a number of plans
//! and the search's budgets, until a plan's path passes the independent checker.
//!
//! ```text
//!  decide ─► Ψ ─► phase 0's plans ─► phase 1's plans (from each) … ─► validate ─► lgp::run ─┬─ passed: accepted
//!                       ▲                    ▲                                            └─ rejected
//!                       └─ the rejected switch's phase takes its next plan ◄─────────────────┘
//! ```
//!
//! A path that passed `lgp`'s dense check is checked once more ([`trajectory::recheck`]) before
//! it is accepted, with each released object where the path's gripper lets go of it.
//!
//! With Ψ the plans are enumerated depth first over the phases: each plan of a phase starts the
//! next phase's own enumeration from the state it reached. A plan P_pose rejects at switch `i`
//! is fixed by changing the phase that holds step `i` (P_pose of a switch sees only the switches
//! before it), so that phase takes its next plan and the later phases are searched again from
//! where it ends; a plan P_seq or P_path rejects takes the last phase's next plan. The node
//! budget counts every search of the enumeration, the time budget runs from the first.

use std::collections::BTreeMap;
use std::time::Instant;

use crate::decide::{self, Decision, Strategy, SubGoal};
use crate::ir;
use crate::lgp::bounds::{self, Bound, BoundReport, Lgp, LgpError};
use crate::lgp::skeleton::{Holder, Mode};
use crate::lgp::trajectory::{self, Rechecked};
use crate::model::{GroundAtom, Instance, ObjectId, Step};
use crate::plan::chain::{self, Chained, End, Phase};
use crate::plan::ground::{self, Task};
use crate::plan::member::{InternalError, PlanError, Planned};
use crate::plan::search::{search_plans, Enumerated, Limit, Next, Options, Stats};
use crate::plan::validate;

/// How many symbolic plans `irsc plan --motion` hands to LGP unless `--motion-plans` says.
pub const DEFAULT_PLANS: usize = 10;

/// How the plans are driven.
#[derive(Clone, Debug, PartialEq)]
pub struct Settings {
    pub lgp: bounds::Settings,
    /// The most symbolic plans LGP is run on (`--motion-plans`, at least 1).
    pub plans: usize,
}

impl Default for Settings {
    fn default() -> Settings {
        Settings { lgp: bounds::Settings::default(), plans: DEFAULT_PLANS }
    }
}

/// A symbolic plan a bound rejected, and why.
#[derive(Clone, Debug, PartialEq)]
pub struct Rejected {
    pub plan: Vec<Step>,
    pub cost: f64,
    /// The first infeasible bound (its term, slice and amount).
    pub report: BoundReport,
    /// The rejected switch's step and the mode from it on (P_pose), as text.
    pub action: Option<String>,
    pub mode: Option<String>,
    /// P_pose and P_seq were feasible and the independent checker rejected the path, refined
    /// and started tucked (P_path's own check, or the second check): the time from the path's start of the
    /// dense point where `report.violation` is largest, in the seconds of `--trajectory-out`
    /// ([`trajectory::SLICE_SECONDS`] a slice).
    pub checked_at: Option<f64>,
}

/// How the drive ended.
#[derive(Clone, Debug, PartialEq)]
pub enum Verdict {
    /// A plan's path passed the checker and the second check (boxed: it holds the whole
    /// trajectory).
    Accepted(Box<Lgp>, Box<Rechecked>),
    /// No plan was geometrically feasible: every plan of the search was rejected by a bound
    /// (`exhausted`), or `Settings::plans` of them were.
    Infeasible { exhausted: bool },
    /// No plan was accepted, and the independent checker rejected at least one plan's path,
    /// refined and started tucked, after its P_pose and P_seq were feasible: no bound proved that plan
    /// infeasible, the optimiser's path failed the check.
    CheckFailed,
    /// The search found no symbolic plan at all (`planned.chained.end` says why).
    NoPlan,
}

/// What the drive did on one member.
#[derive(Clone, Debug, PartialEq)]
pub struct Driven {
    /// The decision and the accepted plan's chain; without one, the chain's end (`Unsolvable`
    /// for no symbolic or no feasible plan, `Budget`) with the last phases tried.
    pub planned: Planned,
    pub verdict: Verdict,
    /// Every rejected plan, in the order tried.
    pub rejected: Vec<Rejected>,
    /// Every LGP run's bound reports, in order (their seconds are the timing).
    pub reports: Vec<BoundReport>,
}

/// Why a member could not be driven.
#[derive(Clone, Debug, PartialEq)]
pub enum DriveError {
    Plan(PlanError),
    /// A plan LGP cannot take (a step without a skeleton, a scene without frames).
    Lgp(LgpError),
    /// The member's scene has no robot (every PDDL problem).
    NoRobot,
}

/// Decides the member under `strategy` and drives its plans through LGP (see the module
/// documentation). Like `plan::member::plan_member`, `irs` falls back to the plain goal when a
/// sub-goal the rules led to has no symbolic plan.
pub fn drive(
    ir: &ir::Domain,
    rules: &[ir::RuleSet],
    instance: &Instance,
    strategy: Strategy,
    options: &Options,
    settings: &Settings,
) -> Result<Driven, DriveError> {
    // Without a robot there is nothing to move (and no variable to optimise): a PDDL task, or a
    // scene of bodies only.
    if instance.robots.is_empty() {
        return Err(DriveError::NoRobot);
    }
    let start = Instant::now();
    let task =
        ground::ground(ir, instance).map_err(|failure| DriveError::Plan(PlanError::Ground(Box::new(failure))))?;
    let decision = decide::decide(rules, ir, instance, strategy);
    let mut walk = Walk::new(ir, instance, &task, options, settings, start);
    walk.run(&decision.psi, &decision.avoided(), 0);
    let mut fallback = None;
    if strategy == Strategy::Irs && walk.tried == 0 && walk.limit.is_none() && decision.used().next().is_some() {
        fallback = walk.phases.last().map(|phase| phase.goal.clone());
        let plain = decide::decide(&[], ir, instance, Strategy::Never);
        let used = walk.total.expanded;
        walk.phases.clear();
        walk.run(&plain.psi, &plain.avoided(), used);
    }
    walk.finish(decision, fallback, &task)
}

/// The state of one drive: the phases of the plan being tried, what was tried, how it ended.
struct Walk<'a> {
    ir: &'a ir::Domain,
    instance: &'a Instance,
    task: &'a Task,
    index: BTreeMap<&'a GroundAtom, u32>,
    options: &'a Options,
    settings: &'a Settings,
    start: Instant,
    /// The sub-goals and avoided objects of the current run.
    psi: Vec<SubGoal>,
    avoid: Vec<ObjectId>,
    /// The current plan's phases (the last one failed when the walk ends without a plan).
    phases: Vec<Phase>,
    /// The phases of the last plan LGP was run on.
    tried_phases: Vec<Phase>,
    tried: usize,
    rejected: Vec<Rejected>,
    reports: Vec<BoundReport>,
    accepted: Option<(Vec<Phase>, Lgp, Rechecked)>,
    /// The phase that takes its next plan after a rejection in an earlier phase than the last.
    backjump: Option<usize>,
    /// The budget that ran out.
    limit: Option<Limit>,
    failure: Option<DriveError>,
    /// The outermost searches' statistics, the later phases' work counted in.
    total: Stats,
}

impl<'a> Walk<'a> {
    fn new(
        ir: &'a ir::Domain,
        instance: &'a Instance,
        task: &'a Task,
        options: &'a Options,
        settings: &'a Settings,
        start: Instant,
    ) -> Walk<'a> {
        Walk {
            ir,
            instance,
            task,
            index: task.facts.iter().zip(0u32..).collect(),
            options,
            settings,
            start,
            psi: Vec::new(),
            avoid: Vec::new(),
            phases: Vec::new(),
            tried_phases: Vec::new(),
            tried: 0,
            rejected: Vec::new(),
            reports: Vec::new(),
            accepted: None,
            backjump: None,
            limit: None,
            failure: None,
            total: Stats::default(),
        }
    }

    /// Enumerates Ψ's plans from the initial state, `used` nodes already spent.
    fn run(&mut self, psi: &[SubGoal], avoid: &[ObjectId], used: u64) {
        self.psi = psi.to_vec();
        self.avoid = avoid.to_vec();
        let state = self.task.init_state();
        let stats = self.phase(0, &state, used);
        self.total.expanded += stats.expanded;
        self.total.generated += stats.generated;
        self.total.memory = self.total.memory.max(stats.memory);
    }

    /// Whether the walk is over: a plan accepted, the plan limit reached, a budget out, an error.
    fn done(&self) -> bool {
        self.accepted.is_some()
            || self.limit.is_some()
            || self.failure.is_some()
            || self.tried >= self.settings.plans.max(1)
    }

    /// Enumerates phase `k`'s plans from `state` (`used` nodes spent by the searches it runs
    /// inside), each continued by the later phases; returns its search's statistics with theirs.
    fn phase(&mut self, k: usize, state: &[u64], used: u64) -> Stats {
        let Some(sub_goal) = self.psi.get(k).cloned() else { return Stats::default() };
        let options = Options {
            budget_nodes: self.options.budget_nodes.map(|n| n.saturating_sub(used)),
            budget_time: self.options.budget_time.map(|t| t.saturating_sub(self.start.elapsed())),
            ..self.options.clone()
        };
        let sub = chain::sub_task(self.task, self.instance, &self.index, state, &sub_goal, &self.avoid);
        let last = k + 1 == self.psi.len();
        let mut offered = false;
        let enumerated = search_plans(&sub, &options, &mut |plan: Vec<Step>, cost: f64, stats: &mut Stats| {
            offered = true;
            let Some((next, _)) = self.task.replay_from(state, &plan) else {
                let failure = chain::StepDoesNotApply { goal: sub_goal.text.clone(), plan };
                self.failure = Some(DriveError::Plan(PlanError::Internal(InternalError::DoesNotReplay(failure))));
                return Next::Stop;
            };
            self.phases.truncate(k);
            self.phases.push(phase_of(&sub_goal, End::Found, None, plan, cost, stats.clone()));
            if last {
                self.try_plan(k);
            } else {
                let inner = self.phase(k + 1, &next, used + stats.expanded);
                stats.expanded += inner.expanded;
                stats.generated += inner.generated;
                stats.memory = stats.memory.max(inner.memory);
            }
            if self.done() {
                return Next::Stop;
            }
            match self.backjump {
                Some(to) if to == k => {
                    self.backjump = None;
                    Next::Continue
                }
                Some(_) => Next::Stop,
                None => Next::Continue,
            }
        });
        let stats = enumerated.stats().clone();
        match &enumerated {
            Enumerated::Budget { limit, .. } => {
                self.limit = Some(*limit);
                self.phases.truncate(k);
                self.phases.push(phase_of(&sub_goal, End::Budget, Some(*limit), Vec::new(), 0.0, stats.clone()));
            }
            // A phase with no plan at all is where a symbolic search ends unsolvable.
            Enumerated::Exhausted { .. } if !offered => {
                self.phases.truncate(k);
                self.phases.push(phase_of(&sub_goal, End::Unsolvable, None, Vec::new(), 0.0, stats.clone()));
            }
            Enumerated::Exhausted { .. } | Enumerated::Stopped { .. } => {}
        }
        stats
    }

    /// Validates the current phases' plan and runs LGP on it; `k` is the last phase.
    fn try_plan(&mut self, k: usize) {
        let plan: Vec<Step> = self.phases.iter().flat_map(|phase| phase.plan.iter().cloned()).collect();
        let cost = self.phases.iter().map(|phase| phase.cost).sum();
        self.tried += 1;
        self.tried_phases = self.phases.clone();
        if let Err(failure) = validate::validate(self.ir, self.instance, &plan) {
            self.failure = Some(DriveError::Plan(PlanError::Internal(InternalError::DoesNotValidate(failure))));
            return;
        }
        let lgp = match bounds::run(self.ir, self.instance, &plan, &self.settings.lgp) {
            Ok(lgp) => lgp,
            Err(failure) => {
                self.failure = Some(DriveError::Lgp(failure));
                return;
            }
        };
        self.reports.extend(lgp.reports.iter().cloned());
        let mut checked_at = None;
        let density = self.settings.lgp.density.max(1);
        // A dense point `i` of a check (`density` per P_path slice) ends `(i + 1) / density`
        // slices from the path's start.
        let time_of = |point: usize| (point + 1) as f64 / density as f64 * trajectory::SLICE_SECONDS;
        let report = match (lgp.rejected(), &lgp.path) {
            // P_path's feasibility is the checker's verdict on the densely interpolated path,
            // refined and started tucked: a rejected P_path is a path the independent checker rejected.
            (Some(report), Some(_)) if report.bound == Bound::Path => {
                checked_at = Some(report.violation.as_ref().map_or(0.0, |worst| time_of(worst.slice)));
                report.clone()
            }
            (Some(report), _) => report.clone(),
            (None, Some(path)) => {
                // The path passed `lgp`'s check; it is printed only if it passes the second one
                // too, with the placements where it really lets go of the objects.
                let rechecked = match trajectory::recheck(self.instance, &lgp.skeleton, &lgp.fixed, path, density) {
                    Ok(rechecked) => rechecked,
                    Err(failure) => {
                        self.failure = Some(DriveError::Lgp(failure));
                        return;
                    }
                };
                if rechecked.max <= self.settings.lgp.check_tolerance {
                    self.accepted = Some((self.phases.clone(), lgp, rechecked));
                    return;
                }
                let mut report = lgp.reports.last().cloned().unwrap_or_else(|| missing_path(path));
                report.feasible = false;
                // The recheck's slices are its dense points too.
                checked_at = Some(rechecked.worst.as_ref().map_or(0.0, |worst| time_of(worst.slice)));
                report.violation = rechecked.worst;
                report
            }
            // `run` returns without a path only after an infeasible bound.
            (None, None) => return,
        };
        let switch = report.switch.and_then(|i| lgp.skeleton.switches.get(i));
        // P_pose of a switch sees the switches before it only: the phase holding its step is
        // the earliest whose next plan can change it.
        if let Some(step) = switch.map(|s| s.step) {
            let phase = phase_of_step(&self.phases, step);
            if phase < k {
                self.backjump = Some(phase);
            }
        }
        self.rejected.push(Rejected {
            plan,
            cost,
            action: switch.map(|s| s.action.clone()),
            mode: switch.map(|s| mode_text(&s.mode)),
            report,
            checked_at,
        });
    }

    /// The drive's result.
    fn finish(mut self, decision: Decision, fallback: Option<String>, task: &Task) -> Result<Driven, DriveError> {
        if let Some(failure) = self.failure.take() {
            return Err(failure);
        }
        let unit_cost = task.actions.iter().all(|action| action.cost == 1.0);
        let mut stats = self.total.clone();
        stats.seconds = self.start.elapsed().as_secs_f64();
        let (chained, verdict) = match self.accepted.take() {
            Some((phases, lgp, rechecked)) => {
                let plan: Vec<Step> = phases.iter().flat_map(|p| p.plan.iter().cloned()).collect();
                let cost = phases.iter().map(|p| p.cost).sum();
                let chained = Chained { end: End::Found, limit: None, phases, plan, cost, stats };
                (chained, Verdict::Accepted(Box::new(lgp), Box::new(rechecked)))
            }
            None => {
                let end = if self.limit.is_some() { End::Budget } else { End::Unsolvable };
                let verdict = match (self.tried, self.limit) {
                    (0, _) | (_, Some(_)) => Verdict::NoPlan,
                    (_, None) if self.rejected.iter().any(|r| r.checked_at.is_some()) => Verdict::CheckFailed,
                    (tried, None) => Verdict::Infeasible { exhausted: tried < self.settings.plans.max(1) },
                };
                // Without a budget out, the phases of the last plan rejected say what was tried.
                let phases = match verdict {
                    Verdict::Infeasible { .. } | Verdict::CheckFailed => self.tried_phases,
                    _ => self.phases,
                };
                let chained = Chained { end, limit: self.limit, phases, plan: Vec::new(), cost: 0.0, stats };
                (chained, verdict)
            }
        };
        let planned = Planned { decision, chained, fallback, unit_cost };
        Ok(Driven { planned, verdict, rejected: self.rejected, reports: self.reports })
    }
}

/// A phase record of the walk.
fn phase_of(sub_goal: &SubGoal, end: End, limit: Option<Limit>, plan: Vec<Step>, cost: f64, stats: Stats) -> Phase {
    Phase {
        kind: sub_goal.kind,
        object: sub_goal.object.clone(),
        goal: sub_goal.text.clone(),
        actions: sub_goal.actions.clone(),
        end,
        limit,
        plan,
        cost,
        stats,
    }
}

/// The phase whose plan holds step `step` (0-based) of the concatenated plan.
fn phase_of_step(phases: &[Phase], step: usize) -> usize {
    let mut end = 0;
    for (index, phase) in phases.iter().enumerate() {
        end += phase.plan.len();
        if step < end {
            return index;
        }
    }
    phases.len().saturating_sub(1)
}

/// A mode as text: `obj0 on gripper pr2R, tray on kitchen_counter`, or that nothing moved.
pub fn mode_text(mode: &Mode) -> String {
    let moved: Vec<String> = mode
        .holders
        .iter()
        .filter_map(|(object, holder)| match holder {
            Holder::Scene => None,
            Holder::Gripper(gripper) => Some(format!("{object} held by {gripper}")),
            Holder::Support(support) => Some(format!("{object} on {support}")),
        })
        .collect();
    if moved.is_empty() {
        "every object where the scene puts it".to_string()
    } else {
        moved.join(", ")
    }
}

/// A P_path report for a path whose bound report is missing (never: `run` reports P_path
/// before it returns a path).
fn missing_path(path: &crate::lgp::bounds::Path) -> BoundReport {
    BoundReport {
        bound: crate::lgp::Bound::Path,
        switch: None,
        slices: path.configurations.len(),
        feasible: false,
        violation: None,
        contact: None,
        outer: 0,
        inner: 0,
        seconds: 0.0,
    }
}
