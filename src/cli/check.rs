//! `irsc check`: parse, lower and lint files, report diagnostics and the knowledge-graph summaries.

use std::path::PathBuf;

use irs::driver::{self, Options};

use crate::cli::{err, error, finish, out, Ctx, ExitStatus, Format};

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
    let report = report.map_err(|failure| {
        error(&failure.to_string());
        ExitStatus::Error
    })?;
    let rendered = ctx.render_diags(&report.diags)?;
    match ctx.format {
        Format::Human => {
            err(&rendered);
            let mut summary = String::new();
            for unit in &report.units {
                summary.push_str(&unit_line(unit));
            }
            summary.push_str(&report.summary_line());
            summary.push('\n');
            out(&summary)?;
        }
        Format::Json => out(&rendered)?,
    }
    let failed = report.errors() > 0 || (args.deny_warnings && report.warnings() > 0);
    Ok(if failed { ExitStatus::Findings } else { ExitStatus::Clean })
}

/// `domain serving (3 files): <summary>`, the summary's lines indented below it.
fn unit_line(unit: &driver::UnitReport) -> String {
    let summary = unit.kg.summary();
    let mut line = format!("domain {} ({})", unit.domain, driver::plural(unit.files.len(), "file"));
    let mut lines = summary.lines().filter(|text| !text.trim().is_empty());
    if let Some(first) = lines.next() {
        line.push_str(": ");
        line.push_str(first.trim());
    }
    line.push('\n');
    for rest in lines {
        line.push_str("  ");
        line.push_str(rest.trim());
        line.push('\n');
    }
    line
}
