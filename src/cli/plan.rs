//! `irsc plan DOMAIN PROBLEM`: decide the auxiliary objects, chain Ψ, print the validated plan.

use std::path::PathBuf;

use clap::ValueEnum;
use serde_json::{json, Value};

use irs::decide::Strategy;
use irs::driver::task::{Request, Task};
use irs::plan::chain::{self, End};
use irs::plan::effort::{self, Breakdown, EffortError};
use irs::plan::member::{self, PlanError, Planned};
use irs::plan::search::{Algorithm, Options};
use irs::plan::validate::{cost_text, plan_text};
use irs::plan::Step;

use crate::cli::search::SearchArgs;
use crate::cli::{error, finish, load_task, out, Ctx, ExitStatus, Format};

#[derive(Debug, clap::Args)]
pub struct Args {
    /// The domain file (`.irsd` or `.pddl`). Without DOMAIN and PROBLEM the bundled serving task
    /// embedded in irsc is planned, with the bundled serving rules.
    #[arg(value_name = "DOMAIN", requires = "problem")]
    pub domain: Option<PathBuf>,

    /// The problem file (`.irsp` or `.pddl`); a family's first member unless `--scenario` picks
    /// another.
    #[arg(value_name = "PROBLEM")]
    pub problem: Option<PathBuf>,

    /// Rule files deciding the auxiliary objects (default: `rules/<domain>.irs` of the nearest
    /// ancestor folder that has one).
    #[arg(long, value_name = "FILE")]
    pub rules: Vec<PathBuf>,

    /// `irs` follows the rules; `never` uses no auxiliary object (plain LGP); `always` uses every
    /// one (the thesis's Control baseline).
    #[arg(long, value_enum, default_value_t = StrategyArg::Irs)]
    pub strategy: StrategyArg,

    /// The family member, by parameter values: `n=3,goal_at=dining,tray_at=counter`.
    #[arg(long, value_name = "NAME=VALUE,...")]
    pub scenario: Option<String>,

    #[command(flatten)]
    pub search: SearchArgs,

    /// Also write the plan in the IPC format VAL reads (one `(action arg ...)` a line).
    #[arg(long, value_name = "FILE")]
    pub plan_out: Option<PathBuf>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum StrategyArg {
    Irs,
    Never,
    Always,
}

pub fn run(ctx: &Ctx, args: Args) -> ExitStatus {
    finish(run_inner(ctx, args))
}

fn run_inner(ctx: &Ctx, args: Args) -> Result<ExitStatus, ExitStatus> {
    let options = args.search.options()?;
    let request = Request {
        files: args.domain.clone().zip(args.problem.clone()),
        rules: args.rules.clone(),
        scenario: args.scenario.clone(),
        no_rules: false,
    };
    let task = load_task(ctx, &request)?;
    let Some(instance) = task.instance() else {
        error("the problem has no member to plan");
        return Err(ExitStatus::Error);
    };
    let strategy = match args.strategy {
        StrategyArg::Irs => Strategy::Irs,
        StrategyArg::Never => Strategy::Never,
        StrategyArg::Always => Strategy::Always,
    };
    let planned =
        member::plan_member(&task.domain_ast, &task.lowered.domain, &task.rules, instance, strategy, &options)
            .map_err(|failure| match failure {
                PlanError::Ground(failure) => {
                    error(&format!("cannot plan for `{}`: {failure}", task.member_name()));
                    ExitStatus::Findings
                }
                PlanError::Internal(failure) => {
                    let code = failure.code();
                    error(&format!(
                        "internal error[{} {}]: {failure} (member `{}`); please report this",
                        code.code,
                        code.name,
                        task.member_name()
                    ));
                    ExitStatus::Error
                }
            })?;
    let chained = &planned.chained;
    if chained.end == End::Found {
        if let Some(path) = &args.plan_out {
            // A results folder that does not exist yet is made, as `-o DIR` elsewhere does.
            if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
                std::fs::create_dir_all(parent).map_err(|failure| {
                    error(&format!("cannot create `{}`: {failure}", parent.display()));
                    ExitStatus::Error
                })?;
            }
            let steps: Vec<Step> = chained.plan.iter().map(|step| task.output_step(step)).collect();
            let text = plan_text(&steps, chained.cost, planned.unit_cost);
            irs::driver::write_atomically(path, text.as_bytes()).map_err(|failure| {
                error(&failure.to_string());
                ExitStatus::Error
            })?;
        }
    }
    let effort = (chained.end == End::Found).then(|| effort::breakdown(&task.lowered.domain, instance, &chained.plan));
    let report = Report { task: &task, options: &options, planned: &planned, effort: effort.as_ref() };
    match ctx.format {
        Format::Human => out(&report.human())?,
        Format::Json => out(&format!("{}\n", report.json()))?,
    }
    Ok(match chained.end {
        End::Found => ExitStatus::Clean,
        End::Unsolvable => ExitStatus::NoPlan,
        End::Budget => ExitStatus::Budget,
    })
}

/// Everything `irsc plan` reports, rendered for people or as JSON.
struct Report<'a> {
    task: &'a Task,
    options: &'a Options,
    planned: &'a Planned,
    effort: Option<&'a Result<Breakdown, effort::EffortError>>,
}

impl Report<'_> {
    fn human(&self) -> String {
        let mut text = self.planned.decision.text();
        if let Some(goal) = &self.planned.fallback {
            text.push_str(&format!(
                "fallback: the sub-goal `{goal}` cannot be reached, so the plain goal was planned instead\n"
            ));
        }
        let chained = &self.planned.chained;
        match chained.end {
            End::Found => {
                text.push_str(&format!(
                    "plan for {}: {} steps, cost {}\n",
                    self.task.member_name(),
                    chained.plan.len(),
                    cost_text(chained.cost)
                ));
                let mut number = 0;
                let several = chained.phases.len() > 1;
                for phase in &chained.phases {
                    if several {
                        text.push_str(&format!("  {}:\n", phase_title(phase)));
                    }
                    for step in &phase.plan {
                        number += 1;
                        let share = match self.effort {
                            Some(Ok(breakdown)) => breakdown
                                .steps
                                .get(number - 1)
                                .map(|c| format!("  effort +{}", effort_text(c.cost)))
                                .unwrap_or_default(),
                            _ => String::new(),
                        };
                        let line = format!("  {number:>4}. {:<40}{share}", self.task.output_step(step).text());
                        text.push_str(line.trim_end());
                        text.push('\n');
                    }
                }
            }
            End::Unsolvable => {
                let at = chained.phases.last().map(phase_title).unwrap_or_default();
                text.push_str(&format!("no plan for {}: {at} is unreachable\n", self.task.member_name()));
            }
            End::Budget => {
                let at = chained.phases.last().map(phase_title).unwrap_or_default();
                text.push_str(&format!(
                    "no plan for {} within the budget (stopped in {at})\n",
                    self.task.member_name()
                ));
            }
        }
        match self.effort {
            Some(Ok(breakdown)) => {
                text.push_str(&format!("effort (reference): {}\n", effort_text(breakdown.total)));
            }
            // A problem without a scene (any PDDL problem) has nothing to measure; saying so on
            // every run would only be noise.
            Some(Err(EffortError::NoScene)) => {}
            Some(Err(failure)) => text.push_str(&format!("effort (reference): not defined ({failure})\n")),
            None => {}
        }
        let stats = &chained.stats;
        text.push_str(&format!(
            "search: {}; {} expanded, {} generated, {:.3} s\n",
            self.search_name(),
            stats.expanded,
            stats.generated,
            stats.seconds
        ));
        text
    }

    fn search_name(&self) -> String {
        match self.options.algorithm {
            Algorithm::Bfs => "bfs".to_string(),
            other => format!("{} with {}", other.as_str(), self.options.heuristic.as_str()),
        }
    }

    fn json(&self) -> Value {
        let chained = &self.planned.chained;
        let decision: Vec<Value> = self
            .planned
            .decision
            .objects
            .iter()
            .map(|object| {
                json!({
                    "auxiliary": object.auxiliary,
                    "object": object.object,
                    "use": object.used,
                    "rule": object.rule,
                    "file": object.file,
                    "confidence": object.confidence,
                    "support": object.support,
                    "provenance": object.provenance,
                    "conditions": object.conditions.iter().map(|c| json!({"text": c.text, "held": c.held})).collect::<Vec<_>>(),
                    "reason": object.reason,
                })
            })
            .collect();
        let effort = match self.effort {
            Some(Ok(breakdown)) => json!(breakdown.total),
            _ => Value::Null,
        };
        json!({
            "outcome": chained.end.as_str(),
            "domain": self.task.domain_ast.name.name,
            "problem": self.task.lowered.problems.first().map(|p| p.name.clone()),
            "member": self.task.member_name(),
            "strategy": self.planned.decision.strategy.as_str(),
            "decision": decision,
            "psi": self.planned.decision.psi.iter().map(|g| g.text.clone()).collect::<Vec<_>>(),
            "fallback": self.planned.fallback,
            "phases": chained.phases.iter().map(|phase| phase_json(self.task, phase)).collect::<Vec<_>>(),
            "plan": chained.plan.iter().map(|step| self.task.output_step(step).text()).collect::<Vec<_>>(),
            "cost": (chained.end == End::Found).then_some(chained.cost),
            "effort": {"reference": effort},
            "search": {
                "algorithm": self.options.algorithm.as_str(),
                "heuristic": self.options.heuristic.as_str(),
                "expanded": chained.stats.expanded,
                "generated": chained.stats.generated,
                "seconds": chained.stats.seconds,
            },
        })
    }
}

fn phase_title(phase: &chain::Phase) -> String {
    match &phase.object {
        Some(object) => format!("{} `{object}`", phase.kind.as_str()),
        None => phase.kind.as_str().to_string(),
    }
}

fn phase_json(task: &Task, phase: &chain::Phase) -> Value {
    json!({
        "kind": phase.kind.as_str(),
        "object": phase.object,
        "goal": phase.goal,
        "actions": phase.actions,
        "outcome": phase.end.as_str(),
        "plan": phase.plan.iter().map(|step| task.output_step(step).text()).collect::<Vec<_>>(),
        "cost": (phase.end == End::Found).then_some(phase.cost),
        "expanded": phase.stats.expanded,
        "generated": phase.stats.generated,
    })
}

/// An effort with three decimals, the precision of the scene coordinates' derived distances.
fn effort_text(value: f64) -> String {
    format!("{value:.3}")
}
