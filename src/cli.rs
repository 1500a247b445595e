//! The `irsc` command line: clap definitions, exit statuses and the output helpers shared by
//! the subcommands (one file each under `cli/`).

mod check;
mod cpg;
mod explain;
mod fmt;
mod kg;
mod pddl;
mod plan;
mod search;
mod validate;

use std::io::{IsTerminal, Write};

use clap::{Parser, Subcommand, ValueEnum};

use irs::diag::render::{self, HumanStyle};
use irs::diag::Diag;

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
}

impl From<ExitStatus> for std::process::ExitCode {
    fn from(status: ExitStatus) -> Self {
        std::process::ExitCode::from(status as u8)
    }
}

/// irsc: check, format and explain irs domain (.irsd), problem (.irsp) and rule (.irs) files.
#[derive(Debug, Parser)]
#[command(name = "irsc", version, propagate_version = true, disable_help_subcommand = true)]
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
    /// Check files (or the embedded bundled tasks when no path is given).
    Check(check::Args),
    /// Format files in the canonical style.
    Fmt(fmt::Args),
    /// Explain a diagnostic code.
    Explain(explain::Args),
    /// Print the knowledge graph built from files.
    Kg(kg::Args),
    /// Plan a problem member: decide the auxiliary objects, chain the sub-goals Ψ, print the
    /// validated plan (exit 0 found, 3 proved unsolvable, 4 budget exhausted).
    Plan(plan::Args),
    /// Replay a plan against a domain and a problem member (exit 0 valid, 1 invalid).
    Validate(validate::Args),
    /// PDDL interchange: `irsc pddl export DOMAIN [PROBLEM] --out-dir DIR`.
    Pddl(pddl::Args),
    /// Counterfactual Plan Generation: plan every scenario without and with the auxiliary
    /// objects, and write their efforts and labels as a dataset (`export`, `merge` convert it).
    Cpg(cpg::Args),
}

/// Runs `irsc` with the process's arguments.
pub fn main() -> ExitStatus {
    let args: Vec<std::ffi::OsString> = std::env::args_os().collect();
    let cli = match Cli::try_parse_from(&args) {
        Ok(cli) => cli,
        Err(err) => {
            // `irsc plan --format json` answers in JSON even when the command line is wrong.
            if let Some(status) = err.use_stderr().then(|| plan::rejected_command_line(&err, &args)).flatten() {
                return status;
            }
            // `--help` and `--version` are "errors" too; they go to stdout and exit 0.
            let _ = err.print();
            return if err.use_stderr() { ExitStatus::Error } else { ExitStatus::Clean };
        }
    };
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
                .map_err(|failure| {
                    err(&format!("internal error: cannot serialise diagnostics: {failure}\n"));
                    ExitStatus::Error
                }),
        }
    }
}

/// Writes to stdout. A closed pipe (`irsc kg | head`) is not an error; any other failure is.
pub fn out(text: &str) -> Result<(), ExitStatus> {
    let mut stdout = std::io::stdout().lock();
    match stdout.write_all(text.as_bytes()).and_then(|()| stdout.flush()) {
        Ok(()) => Ok(()),
        Err(err) if err.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        Err(err) => {
            error(&format!("cannot write to standard output: {err}"));
            Err(ExitStatus::Error)
        }
    }
}

/// Writes to stderr; if even that fails there is nobody left to tell.
pub fn err(text: &str) {
    let mut stderr = std::io::stderr().lock();
    let _ = stderr.write_all(text.as_bytes());
    let _ = stderr.flush();
}

/// Prints `error: MESSAGE` to stderr.
pub fn error(message: &str) {
    err(&format!("error: {message}\n"));
}

/// Loads a planning task for `plan` and `validate`; see [`load_failure`] for what a failure prints.
pub fn load_task(ctx: &Ctx, request: &irs::driver::task::Request) -> Result<irs::driver::task::Task, ExitStatus> {
    irs::driver::task::load_task(request).map_err(|failure| load_failure(ctx, failure))
}

/// Reports why files could not be loaded: errors in them as by `check` (status 1), usage and IO
/// problems as an `error:` line (status 2).
pub fn load_failure(ctx: &Ctx, failure: irs::driver::task::Failure) -> ExitStatus {
    match failure {
        irs::driver::task::Failure::Findings(diags) => findings(ctx, &diags),
        irs::driver::task::Failure::Usage(message) => {
            error(&message);
            ExitStatus::Error
        }
    }
}

/// Prints diagnostics on stderr (as `check` does): status 1.
pub fn findings(ctx: &Ctx, diags: &[Diag]) -> ExitStatus {
    match ctx.render_diags(diags) {
        Ok(text) => {
            err(&text);
            ExitStatus::Findings
        }
        Err(status) => status,
    }
}

/// Prints `error: MESSAGE` and `help: HELP` to stderr: a usage error (status 2).
pub fn usage(message: &str, help: &str) -> ExitStatus {
    err(&format!("error: {message}\nhelp: {help}\n"));
    ExitStatus::Error
}

/// Reports an output that breaks the rule for outputs (docs/reference/cli.md, "Outputs") or
/// cannot be written: `error[CODE NAME]: MESSAGE` and the help line (status 2).
pub fn output_failure(failure: &irs::output::OutputError) -> ExitStatus {
    match (failure.code(), failure.help()) {
        (Some(code), Some(help)) => err(&format!("error[{} {}]: {failure}\nhelp: {help}\n", code.code, code.name)),
        _ => error(&failure.to_string()),
    }
    ExitStatus::Error
}

/// Collapses a `Result<ExitStatus, ExitStatus>` from the `?`-style helpers above.
pub fn finish(result: Result<ExitStatus, ExitStatus>) -> ExitStatus {
    result.unwrap_or_else(|status| status)
}
