//! `irsc kg`: print the knowledge graph of files, as a dump or as head/relation/tail triples.

use std::path::PathBuf;

use irs::driver::{self, Options};

use crate::cli::{err, error, finish, out, Ctx, ExitStatus};

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Files or directories (walked recursively for *.irsd, *.irsp, *.irs).
    #[arg(value_name = "PATH", required = true)]
    pub paths: Vec<PathBuf>,

    /// The domain file every problem and rule file is checked against.
    #[arg(long, value_name = "PATH")]
    pub domain: Option<PathBuf>,

    /// Print tab-separated `head relation tail` lines instead of the dump.
    #[arg(long)]
    pub triples: bool,

    /// Write to FILE (atomically) instead of stdout.
    #[arg(short = 'o', long = "output", value_name = "FILE")]
    pub output: Option<PathBuf>,
}

pub fn run(ctx: &Ctx, args: Args) -> ExitStatus {
    finish(run_inner(ctx, args))
}

fn run_inner(ctx: &Ctx, args: Args) -> Result<ExitStatus, ExitStatus> {
    let options = Options { domain: args.domain, cwd: std::env::current_dir().ok() };
    let report = driver::check_paths(&args.paths, &options).map_err(|failure| {
        error(&failure.to_string());
        ExitStatus::Error
    })?;
    // The graph goes to stdout, so diagnostics go to stderr in either format.
    if !report.diags.is_empty() {
        err(&ctx.render_diags(&report.diags)?);
    }
    if report.errors() > 0 {
        err("the knowledge graph was not written because of the errors above\n");
        return Ok(ExitStatus::Findings);
    }
    let mut text = String::new();
    let several = report.units.len() > 1;
    for unit in &report.units {
        if args.triples {
            for (head, relation, tail) in unit.kg.triples() {
                text.push_str(&format!("{head}\t{relation}\t{tail}\n"));
            }
        } else {
            if several {
                text.push_str(&format!("# domain {}\n", unit.domain));
            }
            text.push_str(&unit.kg.dump());
            if !text.ends_with('\n') && !text.is_empty() {
                text.push('\n');
            }
        }
    }
    match &args.output {
        Some(path) => driver::write_atomically(path, text.as_bytes()).map_err(|failure| {
            error(&failure.to_string());
            ExitStatus::Error
        })?,
        None => out(&text)?,
    }
    Ok(ExitStatus::Clean)
}
