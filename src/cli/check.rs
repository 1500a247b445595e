//! `irsc check`: parse, lower and lint files, report diagnostics and the knowledge-graph summaries.

use std::path::PathBuf;

use irs::driver::{self, Options};

use crate::cli::{driver_error, err, finish, out, Ctx, ExitStatus, Format};

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Files or directories (walked recursively for *.irsd, *.irsp, *.irs). Without paths the
    /// bundled domains, problems and rules embedded in irsc are checked.
    #[arg(value_name = "PATH")]
    pub paths: Vec<PathBuf>,

    /// The domain file every problem and rule file is checked against.
    #[arg(long, value_name = "PATH")]
    pub domain: Option<PathBuf>,

    /// Exit with status 1 when there are warnings, not only errors.
    #[arg(long)]
    pub deny_warnings: bool,
}

pub fn run(ctx: &Ctx, args: Args) -> ExitStatus {
    finish(run_inner(ctx, args))
}

fn run_inner(ctx: &Ctx, args: Args) -> Result<ExitStatus, ExitStatus> {
    let options = Options { domain: args.domain, cwd: std::env::current_dir().ok() };
    let report = if args.paths.is_empty() {
        driver::check_embedded(&options)
    } else {
        driver::check_paths(&args.paths, &options)
    };
    let report = report.map_err(|failure| driver_error(&failure))?;
    let rendered = ctx.render_diags(&report.diags)?;
    match ctx.format {
        Format::Human => {
            err(&rendered);
            let mut summary = String::new();
            for unit in &report.units {
                summary.push_str(&unit_line(unit));
            }
            for note in report.notes() {
                summary.push_str(&note);
                summary.push('\n');
            }
            summary.push_str(&report.summary_line());
            summary.push('\n');
            out(&summary)?;
        }
        Format::Json => out(&rendered)?,
    }
    let failed = report.errors() > 0 || (args.deny_warnings && report.warnings() > 0);
    // The process ends right after this: the operating system takes the memory back at once,
    // while freeing the graphs piece by piece was a few percent of checking 10,000 rules.
    std::mem::forget(report);
    Ok(if failed { ExitStatus::Findings } else { ExitStatus::Clean })
}

/// The unit's knowledge-graph summary (one line per file, e.g. ``domain `serving`: 7 types, ...``),
/// or just the domain's name when lowering produced no summary.
fn unit_line(unit: &driver::UnitReport) -> String {
    let summary = unit.kg.summary();
    let lines: Vec<&str> = summary.lines().map(str::trim_end).filter(|line| !line.trim().is_empty()).collect();
    if lines.is_empty() {
        return format!("domain `{}`\n", unit.domain);
    }
    let mut text = lines.join("\n");
    text.push('\n');
    text
}
