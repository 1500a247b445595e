//! `irsc plan DOMAIN PROBLEM`: parse the arguments, plan with [`irs::plan::report::plan`], print
//! the report.

use std::path::PathBuf;

use clap::ValueEnum;

use irs::decide::Strategy;
use irs::driver::task::Request;
use irs::model::Step;
use irs::output::{self, Existing};
use irs::plan::chain::End;
use irs::plan::member::PlanError;
use irs::plan::report;

use crate::cli::search::SearchArgs;
use crate::cli::{error, findings, finish, load_task, out, output_failure, Ctx, ExitStatus, Format};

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

    /// Replace the `--plan-out` FILE if it exists.
    #[arg(long, requires = "plan_out")]
    pub force: bool,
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
    if let Some(path) = &args.plan_out {
        let existing = if args.force { Existing::Overwrite } else { Existing::Refuse };
        output::check_file(path, existing, false).map_err(|failure| output_failure(&failure))?;
    }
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
    let member_name = task.member_name();
    let rename = |step: &Step| task.output_step(step);
    let planning = report::plan(&report::Request {
        domain: &task.lowered.domain,
        ir: &task.lowered.ir,
        rules: &task.lowered.rules,
        instance,
        strategy,
        options: &options,
        domain_name: &task.lowered.ir.name,
        problem_name: task.lowered.problems.first().map(|p| p.name.as_str()),
        member_name: &member_name,
        rename: &rename,
    })
    .map_err(|failure| match failure {
        // The domain is what cannot be grounded: a diagnostic at the action's offending node.
        PlanError::Ground(failure) => findings(ctx, &[failure.to_diag(&task.domain_file)]),
        PlanError::Internal(failure) => {
            let code = failure.code();
            error(&format!(
                "internal error[{} {}]: {failure} (member `{member_name}`); please report this",
                code.code, code.name
            ));
            ExitStatus::Error
        }
    })?;
    if let (Some(path), Some(text)) = (&args.plan_out, planning.ipc_text()) {
        // A results folder that does not exist yet is made, as `--out-dir DIR` elsewhere does.
        output::create_parent(path)
            .and_then(|()| output::write_atomically(path, text.as_bytes()))
            .map_err(|failure| output_failure(&failure))?;
    }
    match ctx.format {
        Format::Human => out(&planning.human())?,
        Format::Json => {
            let json = planning.report.to_json().map_err(|failure| {
                error(&format!("internal error: cannot serialise the plan report: {failure}"));
                ExitStatus::Error
            })?;
            out(&format!("{json}\n"))?;
        }
    }
    Ok(match planning.report.outcome {
        End::Found => ExitStatus::Clean,
        End::Unsolvable => ExitStatus::NoPlan,
        End::Budget => ExitStatus::Budget,
    })
}
