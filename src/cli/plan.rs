//! `irsc plan DOMAIN PROBLEM`: parse the arguments, plan with [`irs::plan::report::plan`], print
//! the report. With `--format json` every outcome is one JSON object on stdout: the report, or a
//! [`report::FailureReport`] when the run fails before a report exists (files with errors, a
//! usage or IO error, an internal error), including a command line clap rejects.

use std::path::PathBuf;

use clap::ValueEnum;

use irs::decide::Strategy;
use irs::diag::Diag;
use irs::driver::task::{Failure, Request};
use irs::lgp::drive::{self, DriveError, Verdict};
use irs::lgp::trajectory;
use irs::model::Step;
use irs::output::{self, Existing};
use irs::plan::chain::End;
use irs::plan::member::PlanError;
use irs::plan::report::{self, DiagnosticReport, FailureOutcome, FailureReport};

use crate::cli::search::SearchArgs;
use crate::cli::{driver_error, err, error, findings, out, output_failure, Ctx, ExitStatus, Format};

/// The examples and exit statuses `irsc plan --help` ends with (docs/reference/cli.md).
const AFTER_HELP: &str = "\
Examples:
  irsc plan --scenario n=3,goal_at=dining,tray_at=counter
  irsc plan domains/pouring/domain.irsd domains/pouring/pouring.irsp --strategy always
  irsc plan ipc/gripper/domain.pddl ipc/gripper/prob01.pddl --search astar --format json

Exit status:
  0  a plan was found
  1  errors in the domain, problem or rule files, or a domain the planner cannot ground
  2  usage and IO errors, or an internal error
  3  the search proved that no plan exists; with --motion also: no plan LGP ran on was
     geometrically feasible (the output names the bound, term, slice, amount and mode)
  4  a budget ran out (--budget-nodes, --budget-time or --budget-memory; the output names it)
  5  --motion: no trajectory passed the independent checker, which rejected a path (refined
     once) that no bound had rejected (the output names the term, the time and the amount)

With --format json every outcome, errors included, is one JSON object on stdout
(docs/reference/plan-report.schema.json).";

#[derive(Debug, clap::Args)]
#[command(after_help = AFTER_HELP)]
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

    /// Replace the output files (`--plan-out`, `--svg`, `--trajectory-out`) if they exist.
    #[arg(long)]
    pub force: bool,

    /// Also plan the motion: LGP's bounds on each symbolic plan, the search going on to its next
    /// plan when a bound rejects one; the report adds the checked trajectory (docs/reference/cli.md,
    /// "Motion").
    #[arg(long)]
    pub motion: bool,

    /// P_path's slices per plan step [default: 20].
    #[arg(long, value_name = "T", requires = "motion", value_parser = clap::value_parser!(u32).range(1..=10_000))]
    pub steps: Option<u32>,

    /// The most symbolic plans LGP runs on before giving up [default: 10].
    #[arg(long, value_name = "N", requires = "motion", value_parser = clap::value_parser!(u32).range(1..))]
    pub motion_plans: Option<u32>,

    /// The independent checker's tolerance on each term's scaled value [default: 1e-3].
    #[arg(long, value_name = "TOL", requires = "motion", value_parser = check_tolerance)]
    pub check_tolerance: Option<f64>,

    /// Write a top-down SVG of the scene with the base path, the object moves and the keyframes.
    #[arg(long, value_name = "FILE", requires = "motion")]
    pub svg: Option<PathBuf>,

    /// Write the trajectory as JSON in the layout of ROS's JointTrajectory.
    #[arg(long, value_name = "FILE", requires = "motion")]
    pub trajectory_out: Option<PathBuf>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum StrategyArg {
    Irs,
    Never,
    Always,
}

/// Why `irsc plan` stopped before it had a report to print.
enum Fail {
    /// Errors in the input files (status 1).
    Findings(Vec<Diag>),
    /// A usage, IO or internal error (status 2), with a help line when there is one. `diagnostic`
    /// is the registered code of an internal error.
    Message { message: String, help: Option<String>, diagnostic: Option<Box<DiagnosticReport>> },
    /// Already reported: writing to stdout failed.
    Reported(ExitStatus),
    /// `--plan-out` breaks the rule for outputs (docs/reference/cli.md, "Outputs").
    Output(irs::output::OutputError),
    /// A usage or IO error of loading the task (a directory given as a file, swapped arguments…).
    Driver(irs::driver::Error),
}

impl Fail {
    fn usage(message: impl Into<String>, help: Option<String>) -> Fail {
        Fail::Message { message: message.into(), help, diagnostic: None }
    }
}

pub fn run(ctx: &Ctx, args: Args) -> ExitStatus {
    match run_inner(ctx, args) {
        Ok(status) => status,
        Err(fail) => report_failure(ctx, fail),
    }
}

/// Prints a failure: diagnostics and `error:` lines on stderr (human), or one
/// [`FailureReport`] on stdout (json).
fn report_failure(ctx: &Ctx, fail: Fail) -> ExitStatus {
    match (ctx.format, fail) {
        (_, Fail::Reported(status)) => status,
        (Format::Human, Fail::Output(failure)) => output_failure(&failure),
        (Format::Human, Fail::Driver(failure)) => driver_error(&failure),
        // In JSON a usage or output failure is a message with its code, like any other.
        (Format::Json, Fail::Driver(failure)) => {
            let message = coded(Some(failure.code()), &failure.to_string());
            report_failure(ctx, Fail::Message { message, help: failure.help(), diagnostic: None })
        }
        (Format::Json, Fail::Output(failure)) => {
            let message = coded(failure.code(), &failure.to_string());
            report_failure(ctx, Fail::Message { message, help: failure.help(), diagnostic: None })
        }
        (Format::Human, Fail::Findings(diags)) => findings(ctx, &diags),
        (Format::Human, Fail::Message { message, help, .. }) => {
            error(&message);
            if let Some(help) = help {
                err(&format!("help: {help}\n"));
            }
            ExitStatus::Error
        }
        (Format::Json, Fail::Findings(diags)) => {
            let diagnostics = irs::diag::render::json(&diags)
                .ok()
                .and_then(|text| serde_json::from_str::<Vec<serde_json::Value>>(&text).ok());
            let Some(diagnostics) = diagnostics else {
                error("internal error: cannot serialise diagnostics");
                return ExitStatus::Error;
            };
            let report = FailureReport { diagnostics, help: None, message: None, outcome: FailureOutcome::Error };
            print_failure(&report).unwrap_or(ExitStatus::Findings)
        }
        (Format::Json, Fail::Message { message, help, diagnostic }) => {
            let diagnostics = diagnostic.and_then(|d| serde_json::to_value(*d).ok()).into_iter().collect();
            let report = FailureReport { diagnostics, help, message: Some(message), outcome: FailureOutcome::Error };
            print_failure(&report).unwrap_or(ExitStatus::Error)
        }
    }
}

/// A message led by its code and name (`E0902 output-exists: …`), as a JSON failure carries it.
fn coded(code: Option<&irs::diag::Code>, text: &str) -> String {
    match code {
        Some(code) => format!("{} {}: {text}", code.code, code.name),
        None => text.to_string(),
    }
}

/// Prints the failure's JSON; `Some(status)` when that failed.
fn print_failure(report: &FailureReport) -> Option<ExitStatus> {
    match report.to_json() {
        Ok(json) => out(&format!("{json}\n")).err(),
        Err(failure) => {
            error(&format!("internal error: cannot serialise the failure report: {failure}"));
            Some(ExitStatus::Error)
        }
    }
}

/// For a command line clap rejects: when it is `irsc plan` with `--format json` (or
/// `IRSC_FORMAT=json`), prints the usage error as a [`FailureReport`] and returns its status;
/// `None` for anything else, which clap reports itself.
pub fn rejected_command_line(failure: &clap::Error, args: &[std::ffi::OsString]) -> Option<ExitStatus> {
    let mut format = std::env::var("IRSC_FORMAT").ok();
    let mut command = None;
    let mut words = args.iter().skip(1).map(|arg| arg.to_string_lossy());
    while let Some(word) = words.next() {
        if word == "--format" {
            format = words.next().map(|value| value.into_owned());
        } else if let Some(value) = word.strip_prefix("--format=") {
            format = Some(value.to_string());
        } else if command.is_none() && !word.starts_with('-') {
            command = Some(word.into_owned());
        }
    }
    if command.as_deref() != Some("plan") || format.as_deref() != Some("json") {
        return None;
    }
    let text = failure.render().to_string();
    let mut lines = text.lines().map(str::trim).filter(|line| !line.is_empty());
    let message = lines.next().map(|line| line.strip_prefix("error: ").unwrap_or(line).to_string());
    let usage = lines.find(|line| line.starts_with("Usage: "));
    let help = Some(match usage {
        Some(usage) => format!("{}; `irsc plan --help` lists the options", usage.replacen("Usage: ", "usage: ", 1)),
        None => "`irsc plan --help` lists the options".to_string(),
    });
    let report = FailureReport {
        diagnostics: Vec::new(),
        help,
        message: Some(message.unwrap_or_else(|| "the command line is not valid".to_string())),
        outcome: FailureOutcome::Error,
    };
    Some(print_failure(&report).unwrap_or(ExitStatus::Error))
}

fn run_inner(ctx: &Ctx, args: Args) -> Result<ExitStatus, Fail> {
    let options = args.search.try_options().map_err(|failure| Fail::usage(failure.message, Some(failure.help)))?;
    for path in [&args.plan_out, &args.svg, &args.trajectory_out].into_iter().flatten() {
        let existing = if args.force { Existing::Overwrite } else { Existing::Refuse };
        output::check_file(path, existing, false).map_err(Fail::Output)?;
    }
    let request = Request {
        files: args.domain.clone().zip(args.problem.clone()),
        rules: args.rules.clone(),
        scenario: args.scenario.clone(),
        no_rules: false,
    };
    let task = irs::driver::task::load_task(&request).map_err(|failure| match failure {
        Failure::Findings(diags) => Fail::Findings(diags),
        Failure::Usage(failure) => Fail::Driver(failure),
    })?;
    let Some(instance) = task.instance() else {
        return Err(Fail::usage("the problem has no member to plan", None));
    };
    let strategy = match args.strategy {
        StrategyArg::Irs => Strategy::Irs,
        StrategyArg::Never => Strategy::Never,
        StrategyArg::Always => Strategy::Always,
    };
    let member_name = task.member_name();
    let rename = |step: &Step| task.output_step(step);
    let request = report::Request {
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
    };
    let internal = |failure: PlanError| match failure {
        // The domain is what cannot be grounded: a diagnostic at the action's offending node.
        PlanError::Ground(failure) => Fail::Findings(vec![failure.to_diag(&task.domain_file)]),
        PlanError::Internal(failure) => {
            let code = failure.code();
            let message = format!(
                "internal error[{} {}]: {failure} (member `{member_name}`); please report this",
                code.code, code.name
            );
            let diagnostic = DiagnosticReport::new(code, failure.to_string(), None);
            Fail::Message { message, help: None, diagnostic: Some(Box::new(diagnostic)) }
        }
    };
    let (planning, motion) = if args.motion {
        let settings = motion_settings(&args);
        let driven = drive::drive(&task.lowered.ir, &task.lowered.rules, instance, strategy, &options, &settings)
            .map_err(|failure| match failure {
                DriveError::Plan(failure) => internal(failure),
                DriveError::NoRobot => Fail::usage(
                    "`--motion` needs a robot to move, and the member's scene has none",
                    Some(
                        "PDDL problems have no scene: plan a problem written in the problem language with a `robot`"
                            .into(),
                    ),
                ),
                DriveError::Lgp(failure) => {
                    let code = failure.code();
                    Fail::usage(
                        format!("{} {}: motion cannot be planned: {failure}", code.code, code.name),
                        Some(format!(
                            "{}; `irsc explain {}` shows why, an example and its fix",
                            code.summary, code.code
                        )),
                    )
                }
            })?;
        let mut planning = report::from_planned(&request, driven.planned.clone());
        trajectory::fill(&mut planning.report, instance, &driven, settings.lgp.check_tolerance);
        (planning, Some(driven))
    } else {
        (report::plan(&request).map_err(internal)?, None)
    };
    if let Some(Verdict::Accepted(lgp, _)) = motion.as_ref().map(|d| &d.verdict) {
        write_motion_files(&args, instance, lgp)?;
    }
    if let (Some(path), Some(text)) = (&args.plan_out, planning.ipc_text()) {
        // A results folder that does not exist yet is made, as `--out-dir DIR` elsewhere does.
        output::create_parent(path)
            .and_then(|()| output::write_atomically(path, text.as_bytes()))
            .map_err(Fail::Output)?;
    }
    match ctx.format {
        Format::Human => out(&planning.human()).map_err(Fail::Reported)?,
        Format::Json => {
            let json = planning.report.to_json().map_err(|failure| {
                Fail::usage(format!("internal error: cannot serialise the plan report: {failure}"), None)
            })?;
            out(&format!("{json}\n")).map_err(Fail::Reported)?;
        }
    }
    if let Some(Verdict::CheckFailed) = motion.as_ref().map(|d| &d.verdict) {
        return Ok(ExitStatus::CheckFailed);
    }
    Ok(match planning.report.outcome {
        End::Found => ExitStatus::Clean,
        End::Unsolvable => ExitStatus::NoPlan,
        End::Budget => ExitStatus::Budget,
    })
}

/// `--steps` and `--motion-plans` over the defaults.
fn motion_settings(args: &Args) -> drive::Settings {
    let mut settings = drive::Settings::default();
    if let Some(steps) = args.steps {
        settings.lgp.steps = steps as usize;
    }
    if let Some(tolerance) = args.check_tolerance {
        settings.lgp.check_tolerance = tolerance;
    }
    if let Some(plans) = args.motion_plans {
        settings.plans = plans as usize;
    }
    settings
}

/// Writes `--trajectory-out` and `--svg` for an accepted path, each atomically.
fn write_motion_files(args: &Args, instance: &irs::model::Instance, lgp: &irs::lgp::Lgp) -> Result<(), Fail> {
    let Some(path) = &lgp.path else { return Ok(()) };
    let write = |file: &std::path::Path, bytes: &[u8]| {
        output::create_parent(file).and_then(|()| output::write_atomically(file, bytes)).map_err(Fail::Output)
    };
    if let Some(file) = &args.trajectory_out {
        let frames = irs::geom::frames::Frames::new(instance)
            .map_err(|failure| Fail::usage(format!("internal error: {failure}"), None))?;
        let ros = trajectory::joint_trajectory(&path.joints, &frames.start(), &path.configurations);
        let json = serde_json::to_string_pretty(&ros).map_err(|failure| {
            Fail::usage(format!("internal error: cannot serialise the trajectory: {failure}"), None)
        })?;
        write(file, format!("{json}\n").as_bytes())?;
    }
    if let Some(file) = &args.svg {
        let picture = crate::cli::scene::motion_picture(instance, lgp)
            .map_err(|failure| Fail::usage(format!("internal error: {failure}"), None))?;
        write(file, picture.as_bytes())?;
    }
    Ok(())
}

/// `--check-tolerance`: a finite number, at least 0.
fn check_tolerance(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(value) if value.is_finite() && value >= 0.0 => Ok(value),
        _ => Err(format!("`{text}` is not a tolerance: give a finite number at least 0, such as 1e-3")),
    }
}
