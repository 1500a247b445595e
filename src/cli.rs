//! The `irsc` command line: clap definitions, exit statuses and the output helpers shared by
//! the subcommands (one file each under `cli/`).

mod check;
mod cpg;
mod explain;
mod fmt;
mod kg;
mod learn;
mod pddl;
mod plan;
mod rules;
mod scene;
mod search;
mod validate;

use std::io::{IsTerminal, Write};

use clap::{Parser, Subcommand, ValueEnum};

use irs::diag::render::{self, HumanStyle};
use irs::diag::{Code, Diag};
use irs::driver::codes;

/// The exit status of `irsc`; docs/reference/cli.md documents every value.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ExitStatus {
    /// Nothing to report.
    Clean = 0,
    /// Diagnostics were found (errors, or warnings with `--deny-warnings`), or `fmt --check`
    /// would change files.
    Findings = 1,
    /// Usage error, IO error or internal error.
    Error = 2,
    /// `irsc plan` proved that no plan exists.
    NoPlan = 3,
    /// `irsc plan` ran out of budget without an answer.
    Budget = 4,
    /// `irsc plan --motion`: no trajectory passed, and the independent checker (not a bound)
    /// rejected at least one plan's path, refined and started tucked.
    CheckFailed = 5,
}

impl From<ExitStatus> for std::process::ExitCode {
    fn from(status: ExitStatus) -> Self {
        std::process::ExitCode::from(status as u8)
    }
}

/// irsc: the irs task-and-motion planner. Checks, formats and explains domain (.irsd), problem
/// (.irsp) and rule (.irs) files; plans problem members and validates plans; reads and exports
/// PDDL (.pddl); builds counterfactual datasets (cpg).
#[derive(Debug, Parser)]
#[command(
    name = "irsc",
    version,
    propagate_version = true,
    after_help = "Examples:\n  irsc check domains/serving/\n  irsc plan domains/serving/domain.irsd domains/serving/serving.irsp\n  irsc explain E0401\n\nExit status: 0 clean, 1 findings, 2 usage/IO/internal error, 3 no plan exists, 4 budget exhausted\n(docs/reference/cli.md)."
)]
pub struct Cli {
    /// Output format of diagnostics and reports.
    #[arg(long, global = true, value_enum, env = "IRSC_FORMAT", default_value_t = Format::Human)]
    pub format: Format,

    #[command(subcommand)]
    pub command: Command,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Format {
    /// Graphical reports on stderr and summaries on stdout.
    Human,
    /// One JSON document on stdout.
    Json,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Check files (or the embedded bundled tasks when no path is given); `.pddl` domains and
    /// problems are read when named.
    #[command(
        after_help = "Example:\n  irsc check domains/serving/ rules/serving.irs\n  irsc check ipc/gripper/domain.pddl ipc/gripper/prob01.pddl\n\nExit status: 0 no errors, 1 errors (or warnings with --deny-warnings), 2 usage or IO error."
    )]
    Check(check::Args),
    /// Format files in the canonical style.
    #[command(
        after_help = "Example:\n  irsc fmt --check rules/\n\nExit status: 0 formatted (or printed/written), 1 syntax errors or files --check would change, 2 usage, IO or internal error."
    )]
    Fmt(fmt::Args),
    /// Explain a diagnostic code, by code or by name.
    #[command(
        after_help = "Example:\n  irsc explain E0711\n  irsc explain effort-no-scene\n\nExit status: 0 explained, 2 unknown code or usage error."
    )]
    Explain(explain::Args),
    /// Print the knowledge graph built from files.
    #[command(
        after_help = "Example:\n  irsc kg domains/serving/ --scenario n=2 --triples\n\nExit status: 0 printed, 1 errors in the files, 2 usage or IO error."
    )]
    Kg(kg::Args),
    /// Plan a problem member: decide the auxiliary objects, chain the sub-goals Ψ, print the
    /// validated plan (exit 0 found, 3 proved unsolvable, 4 budget exhausted).
    Plan(plan::Args),
    /// Replay a plan against a domain and a problem member (`.irsd`/`.irsp` or `.pddl` files).
    #[command(
        after_help = "Example:\n  irsc validate domains/serving/domain.irsd domains/serving/serving.irsp plan.txt --scenario n=2\n  irsc validate ipc/gripper/domain.pddl ipc/gripper/prob01.pddl prob01.plan\n\nExit status: 0 valid, 1 invalid (or errors in the files, a plan line that is not a step), 2 usage or IO error."
    )]
    Validate(validate::Args),
    /// PDDL interchange: `irsc pddl export DOMAIN [PROBLEM] --out-dir DIR` (DOMAIN and PROBLEM
    /// may be `.irsd`/`.irsp` or `.pddl` files).
    #[command(
        after_help = "Example:\n  irsc pddl export domains/serving/domain.irsd domains/serving/serving.irsp --out-dir out/\n\nExit status: 0 written, 1 errors in the input or a construct PDDL cannot express, 2 usage or IO error."
    )]
    Pddl(pddl::Args),
    /// Counterfactual Plan Generation: plan every scenario without and with the auxiliary
    /// objects, and write their efforts and labels as a dataset (`export`, `merge` convert it).
    #[command(
        after_help = "Example:\n  irsc cpg domains/pouring/domain.irsd domains/pouring/pouring.irsp -o pouring.jsonl\n  irsc cpg export pouring.jsonl --to csv -o pouring.csv\n\nExit status: 0 every row labelled, 1 errors in the inputs, 2 usage or IO error, 3 some plan does not exist, 4 some plan ran out of budget."
    )]
    Cpg(cpg::Args),
    /// A member's scene: every frame's pose, the configuration, the signed distance of every
    /// checked pair, a frame's Jacobian (`--jacobian`), a top-down picture (`--svg`).
    #[command(
        after_help = "Example:\n  irsc scene domains/serving/domain.irsd domains/serving/serving.irsp --scenario n=2 --q pr2.base_x=0.5 --jacobian pr2R --format json\n  irsc scene domains/handover/domain.irsd domains/handover/handover.irsp --svg handover.svg\n\nExit status: 0 shown, 1 errors in the files, 2 usage or IO error (an unknown or fixed joint in --q)."
    )]
    Scene(scene::Args),
    /// Learn a rule file per task from a dataset (`irsc cpg` output), checked before it is written.
    #[command(
        after_help = "Example:\n  irsc learn domains/serving/data/serving.jsonl --learner rrl -o serving.irs\n  irsc learn domains/*/data/*.jsonl --learner rrl --seed 3 --out-dir learnt/ --format json\n\nExit status: 0 written, 1 a dataset line that is not a row or a task without labelled rows, 2 usage, IO or internal error."
    )]
    Learn(learn::Args),
    /// Rule files: `irsc rules diff OLD.irs NEW.irs --data DATA.jsonl` lists the members whose
    /// decision flips.
    #[command(
        after_help = "Example:\n  irsc rules diff rules/serving.irs learnt/serving.irs --data domains/serving/data/serving.jsonl\n\nExit status: 0 no decision flips, 1 some decision flips (or errors in the files), 2 usage or IO error."
    )]
    Rules(rules::Args),
}

/// Runs `irsc` with the process's arguments.
pub fn main() -> ExitStatus {
    let args: Vec<std::ffi::OsString> = std::env::args_os().collect();
    let cli = match Cli::try_parse_from(&args) {
        Ok(cli) => cli,
        Err(failure) => {
            // `irsc plan --format json` answers with its own failure report (plan-report.schema.json).
            if let Some(status) = failure.use_stderr().then(|| plan::rejected_command_line(&failure, &args)).flatten() {
                return status;
            }
            return parse_failure(&failure);
        }
    };
    // The helpers below report failures in the format asked for, also where a subcommand
    // reports through them without a `Ctx` at hand.
    let _ = FORMAT.set(cli.format);
    let ctx = Ctx::new(cli.format);
    match cli.command {
        Command::Check(args) => check::run(&ctx, args),
        Command::Fmt(args) => fmt::run(&ctx, args),
        Command::Explain(args) => explain::run(&ctx, args),
        Command::Kg(args) => kg::run(&ctx, args),
        Command::Plan(args) => plan::run(&ctx, args),
        Command::Validate(args) => validate::run(&ctx, args),
        Command::Pddl(args) => pddl::run(&ctx, args),
        Command::Cpg(args) => cpg::run(&ctx, args),
        Command::Scene(args) => scene::run(&ctx, args),
        Command::Learn(args) => learn::run(&ctx, args),
        Command::Rules(args) => rules::run(&ctx, args),
    }
}

/// The format of the process's output, set once the command line is parsed.
static FORMAT: std::sync::OnceLock<Format> = std::sync::OnceLock::new();

fn json_output() -> bool {
    FORMAT.get() == Some(&Format::Json)
}

/// A command line clap rejects (or `--help`/`--version`, which clap reports the same way and
/// which go to stdout with status 0). Under `--format json` (or `IRSC_FORMAT=json`) a rejected
/// command line is a JSON failure document like any other usage error.
fn parse_failure(failure: &clap::Error) -> ExitStatus {
    if !failure.use_stderr() {
        let _ = failure.print();
        return ExitStatus::Clean;
    }
    if !format_requested_json() {
        let _ = failure.print();
        return ExitStatus::Error;
    }
    let _ = FORMAT.set(Format::Json);
    let rendered = failure.render().to_string();
    let message = rendered.lines().next().unwrap_or_default();
    let message = message.strip_prefix("error: ").unwrap_or(message);
    fail(&codes::USAGE, None, message, Some("`irsc --help` and `irsc COMMAND --help` show the accepted forms"))
}

/// Whether the command line or the environment asks for JSON, read from the raw arguments for a
/// command line clap could not parse.
fn format_requested_json() -> bool {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut from_args = None;
    for (index, arg) in args.iter().enumerate() {
        if let Some(value) = arg.strip_prefix("--format=") {
            from_args = Some(value.to_owned());
        } else if arg == "--format" {
            from_args = args.get(index + 1).cloned();
        }
    }
    match from_args {
        Some(value) => value == "json",
        None => std::env::var("IRSC_FORMAT").is_ok_and(|value| value == "json"),
    }
}

/// What every subcommand needs to print.
pub struct Ctx {
    pub format: Format,
    /// Colours and unicode on stderr: only for a terminal, and never with `NO_COLOR` set.
    pub fancy: bool,
}

impl Ctx {
    fn new(format: Format) -> Self {
        let no_color = std::env::var_os("NO_COLOR").is_some_and(|value| !value.is_empty());
        Ctx { format, fancy: std::io::stderr().is_terminal() && !no_color }
    }

    /// Diagnostics as graphical reports (human) or one JSON array (json).
    pub fn render_diags(&self, diags: &[Diag]) -> Result<String, ExitStatus> {
        match self.format {
            Format::Human => Ok(render::human(diags, HumanStyle { fancy: self.fancy, width: 80 })),
            Format::Json => render::json(diags)
                .map(|mut text| {
                    text.push('\n');
                    text
                })
                .map_err(|failure| internal(&format!("cannot serialise diagnostics: {failure}"))),
        }
    }
}

/// Writes to stdout. A closed pipe (`irsc kg | head`) is not an error; any other failure is.
pub fn out(text: &str) -> Result<(), ExitStatus> {
    let mut stdout = std::io::stdout().lock();
    match stdout.write_all(text.as_bytes()).and_then(|()| stdout.flush()) {
        Ok(()) => Ok(()),
        Err(failure) if failure.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        Err(failure) => {
            // stdout is what failed, so the report goes to stderr whatever the format.
            let reason = irs::output::describe(&failure);
            err(&format!(
                "error[{} {}]: cannot write `<stdout>`: {reason}\n",
                codes::CANNOT_WRITE.code,
                codes::CANNOT_WRITE.name
            ));
            Err(ExitStatus::Error)
        }
    }
}

/// Prints a command's JSON document on stdout, pretty and with a final newline.
pub fn json_document(value: &serde_json::Value) -> Result<(), ExitStatus> {
    let text = serde_json::to_string_pretty(value)
        .map_err(|failure| internal(&format!("cannot serialise the output: {failure}")))?;
    out(&(text + "\n"))
}

/// Writes to stderr; if even that fails there is nobody left to tell.
pub fn err(text: &str) {
    let mut stderr = std::io::stderr().lock();
    let _ = stderr.write_all(text.as_bytes());
    let _ = stderr.flush();
}

/// Reports a failure that has no place in a source file (status 2): in human format
/// `error[CODE NAME]: MESSAGE` and a `help:` line on stderr; in json format the failure document
/// (see [`json_failure`]) on stdout.
pub fn fail(code: &'static Code, file: Option<&str>, message: &str, help: Option<&str>) -> ExitStatus {
    fail_with(code, file, message, help, ExitStatus::Error)
}

/// [`fail`] with another exit status (a failure at run time that is the input's fault: 1).
pub fn fail_with(
    code: &'static Code,
    file: Option<&str>,
    message: &str,
    help: Option<&str>,
    status: ExitStatus,
) -> ExitStatus {
    if json_output() {
        let entry = render::json_unplaced(code, file, message, help);
        return match entry {
            Ok(entry) => json_failure(vec![entry], status),
            Err(failure) => internal(&format!("cannot serialise a diagnostic: {failure}")),
        };
    }
    let mut text = format!("error[{} {}]: {message}\n", code.code, code.name);
    if let Some(help) = help {
        text.push_str(&format!("help: {help}\n"));
    }
    err(&text);
    status
}

/// Prints the failure document of `--format json` on stdout and returns `status`:
/// `{"exit": STATUS, "diagnostics": [...]}`, the diagnostics in the shape `check` prints.
pub fn json_failure(diagnostics: Vec<serde_json::Value>, status: ExitStatus) -> ExitStatus {
    let document = serde_json::json!({ "exit": status as u8, "diagnostics": diagnostics });
    match serde_json::to_string_pretty(&document) {
        Ok(text) => match out(&(text + "\n")) {
            Ok(()) => status,
            Err(failed) => failed,
        },
        // Nothing more structured is left to print.
        Err(failure) => {
            err(&format!("internal error: cannot serialise the failure document: {failure}\n"));
            ExitStatus::Error
        }
    }
}

/// An internal error (a bug in irsc): `internal error: MESSAGE` on stderr, or `E0415` in the
/// JSON failure document; status 2.
pub fn internal(message: &str) -> ExitStatus {
    if json_output() {
        return fail(&codes::INTERNAL, None, &format!("internal error: {message}"), None);
    }
    err(&format!("internal error: {message}\n"));
    ExitStatus::Error
}

/// Reports a usage error without a help line (status 2). A message starting `internal error: `
/// is an internal error ([`internal`]).
pub fn error(message: &str) {
    match message.strip_prefix("internal error: ") {
        Some(rest) => internal(rest),
        None => fail(&codes::USAGE, None, message, None),
    };
}

/// Reports a failure of the driver (reading files, arguments naming the wrong kind of file) with
/// its code and help line: status 2.
pub fn driver_error(failure: &irs::driver::Error) -> ExitStatus {
    let path = match failure {
        irs::driver::Error::Read { path, .. }
        | irs::driver::Error::Write { path, .. }
        | irs::driver::Error::NotSource { path }
        | irs::driver::Error::NotAFile { path } => Some(path.as_str()),
        irs::driver::Error::Swapped { .. } | irs::driver::Error::Usage { .. } => None,
    };
    fail(failure.code(), path, &failure.to_string(), failure.help().as_deref())
}

/// Loads a planning task for `plan` and `validate`; see [`load_failure`] for what a failure prints.
pub fn load_task(ctx: &Ctx, request: &irs::driver::task::Request) -> Result<irs::driver::task::Task, ExitStatus> {
    irs::driver::task::load_task(request).map_err(|failure| load_failure(ctx, failure))
}

/// The member a command works on: `DOMAIN PROBLEM [--scenario ...]` (`validate`, `scene`).
#[derive(Debug, clap::Args)]
pub struct MemberArgs {
    /// The domain file (`.irsd` or `.pddl`).
    #[arg(value_name = "DOMAIN")]
    pub domain: std::path::PathBuf,

    /// The problem file (`.irsp` or `.pddl`); a family's first member unless `--scenario` picks another.
    #[arg(value_name = "PROBLEM")]
    pub problem: std::path::PathBuf,

    /// The family member, by parameter values: `n=2,goal_at=dining` (unnamed parameters may be
    /// anything; the first matching member is used).
    #[arg(long, value_name = "NAME=VALUE,...")]
    pub scenario: Option<String>,
}

/// Loads one member of a problem without rules; a problem without members is a usage error
/// saying there is no member to `what` (e.g. "validate against").
pub fn load_member(ctx: &Ctx, member: &MemberArgs, what: &str) -> Result<irs::driver::task::Task, ExitStatus> {
    let request = irs::driver::task::Request {
        files: Some((member.domain.clone(), member.problem.clone())),
        rules: Vec::new(),
        scenario: member.scenario.clone(),
        no_rules: true,
    };
    let task = load_task(ctx, &request)?;
    if task.instance().is_none() {
        error(&format!("the problem has no member to {what}"));
        return Err(ExitStatus::Error);
    }
    Ok(task)
}

/// Reports why files could not be loaded: errors in them as by `check` (status 1), usage and IO
/// problems with their code (status 2).
pub fn load_failure(ctx: &Ctx, failure: irs::driver::task::Failure) -> ExitStatus {
    match failure {
        irs::driver::task::Failure::Findings(diags) => findings(ctx, &diags),
        irs::driver::task::Failure::Usage(failure) => driver_error(&failure),
    }
}

/// Reports diagnostics that stop a command (status 1): as `check` draws them on stderr, or in
/// json format the failure document on stdout.
pub fn findings(ctx: &Ctx, diags: &[Diag]) -> ExitStatus {
    match ctx.format {
        Format::Human => {
            err(&render::human(diags, HumanStyle { fancy: ctx.fancy, width: 80 }));
            ExitStatus::Findings
        }
        Format::Json => match render::json_values(diags) {
            Ok(entries) => json_failure(entries, ExitStatus::Findings),
            Err(failure) => internal(&format!("cannot serialise diagnostics: {failure}")),
        },
    }
}

/// Reports a usage error with a help line (status 2).
pub fn usage(message: &str, help: &str) -> ExitStatus {
    fail(&codes::USAGE, None, message, Some(help))
}

/// Reports an output that breaks the rule for outputs (docs/reference/cli.md, "Outputs") or
/// cannot be written, with its code and help line (status 2).
pub fn output_failure(failure: &irs::output::OutputError) -> ExitStatus {
    let code = failure.code().unwrap_or(&codes::CANNOT_WRITE);
    fail(code, None, &failure.to_string(), failure.help().as_deref())
}

/// Collapses a `Result<ExitStatus, ExitStatus>` from the `?`-style helpers above.
pub fn finish(result: Result<ExitStatus, ExitStatus>) -> ExitStatus {
    result.unwrap_or_else(|status| status)
}
