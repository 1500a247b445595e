//! `irsc cpg`: generate the counterfactual dataset (arguments parsed into an
//! [`irs::cpg::job::Job`], run by the library), and `export` and `merge` dataset files.

use std::io::IsTerminal;
use std::path::PathBuf;

use clap::builder::PossibleValuesParser;
use clap::ValueEnum;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use serde_json::json;

use irs::cpg::excerpt;
use irs::cpg::export::{self, Format as ExportFormat};
use irs::cpg::job::{self, Event, Job, JobError, Shard, Summary};
use irs::cpg::run::{RowError, Settings};
use irs::cpg::store::{self, Existing, StoreError};
use irs::driver::plural;
use irs::lgp::drive::DriveError;
use irs::output::{self, OutputError};
use irs::plan::member::PlanError;

use crate::cli::search::SearchArgs;
use crate::cli::{
    err, error, fail, fail_with, findings, finish, load_failure, out, output_failure, usage, Ctx, ExitStatus, Format,
};

#[derive(Debug, clap::Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct Args {
    #[command(subcommand)]
    pub command: Option<Command>,

    #[command(flatten)]
    pub generate: GenerateArgs,
}

#[derive(Debug, clap::Subcommand)]
pub enum Command {
    /// Convert a dataset file for a learner: CSV (pandas, scikit-learn), RRL's .data/.info, or
    /// knowledge-graph triples (CARL).
    #[command(
        after_help = "Example:\n  irsc cpg export pouring.jsonl --to rrl --out-dir rrl/\n\nExit status: 0 written, 1 a dataset line that is not a row, 2 usage or IO error."
    )]
    Export(ExportArgs),
    /// Merge dataset files (the shards of one run, or the datasets of several tasks) into one,
    /// in the order of an unsharded run, task by task.
    #[command(
        after_help = "Example:\n  irsc cpg merge shard-1.jsonl shard-2.jsonl -o all.jsonl\n\nExit status: 0 written, 1 a dataset line that is not a row or rows in conflict, 2 usage or IO error."
    )]
    Merge(MergeArgs),
}

#[derive(Debug, clap::Args)]
pub struct GenerateArgs {
    /// The domain file (`.irsd`).
    #[arg(value_name = "DOMAIN", required = true)]
    pub domain: Option<PathBuf>,

    /// One or more problem files; every member of each family is a scenario.
    #[arg(value_name = "FAMILY", required = true)]
    pub families: Vec<PathBuf>,

    /// The dataset file to write (JSON lines, one row per scenario).
    #[arg(short = 'o', long = "output", value_name = "FILE.jsonl", required = true)]
    pub output: Option<PathBuf>,

    /// How effort is measured: `reference` (the reference implementation's formulas on the
    /// symbolic plan) or `trajectory` (the joint displacement of the path LGP accepts, each plan
    /// driven as `irsc plan --motion` drives it).
    #[arg(long, value_enum, default_value_t = EffortArg::Reference)]
    pub effort: EffortArg,

    /// Worker threads, 1 to 1024 (default: the number of cores).
    #[arg(long, value_name = "N")]
    pub jobs: Option<usize>,

    /// Compute only every N-th scenario, starting with the I-th (1-based): `--shard 2/8`.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<String>,

    /// Keep the rows FILE already has and compute the missing ones (after a crash or a kill).
    #[arg(long, conflicts_with = "force")]
    pub resume: bool,

    /// Overwrite FILE if it exists.
    #[arg(long)]
    pub force: bool,

    /// Recorded in every row (reference effort uses no randomness).
    #[arg(long, value_name = "S", default_value_t = 0)]
    pub seed: u64,

    /// Only the members whose parameters have these values: `n=3,goal_at=dining`.
    #[arg(long, value_name = "NAME=VALUE,...")]
    pub scenario: Option<String>,

    #[command(flatten)]
    pub search: SearchArgs,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum EffortArg {
    Reference,
    Trajectory,
}

#[derive(Debug, clap::Args)]
pub struct ExportArgs {
    /// The dataset file.
    #[arg(value_name = "FILE.jsonl")]
    pub input: PathBuf,

    /// The format to write: `csv`, `rrl` or `kg`.
    #[arg(long, value_parser = PossibleValuesParser::new(ExportFormat::NAMES))]
    pub to: String,

    /// The file to write: `--to csv` only, the other formats write several files.
    #[arg(short = 'o', long = "output", value_name = "FILE", required_unless_present = "out_dir")]
    pub output: Option<PathBuf>,

    /// The folder to write the files into (created if missing; files of the same names in it
    /// are replaced).
    #[arg(long = "out-dir", value_name = "DIR", conflicts_with = "output")]
    pub out_dir: Option<PathBuf>,

    /// Replace `-o FILE` if it exists.
    #[arg(long)]
    pub force: bool,

    /// The seed of the knowledge graph's train/valid/test split.
    #[arg(long, value_name = "S", default_value_t = 0)]
    pub seed: u64,
}

#[derive(Debug, clap::Args)]
pub struct MergeArgs {
    /// The dataset files to merge.
    #[arg(value_name = "FILE.jsonl", required = true)]
    pub inputs: Vec<PathBuf>,

    /// The merged file (written atomically).
    #[arg(short = 'o', long = "output", value_name = "FILE.jsonl")]
    pub output: PathBuf,

    /// Replace FILE if it exists (it may be one of the inputs).
    #[arg(long)]
    pub force: bool,
}

/// More worker threads than this are refused: the work is CPU-bound, and thousands of threads
/// only spend their time starting.
const MAX_JOBS: usize = 1024;

pub fn run(ctx: &Ctx, args: Args) -> ExitStatus {
    match args.command {
        Some(Command::Export(args)) => finish(export_inner(ctx, args)),
        Some(Command::Merge(args)) => finish(merge_inner(ctx, args)),
        None => finish(generate_inner(ctx, args.generate)),
    }
}

/// Reports a dataset file problem: findings as diagnostics (1; in human form with long lines
/// shown in part), the rest as an error line (2).
pub fn store_failure(ctx: &Ctx, failure: StoreError) -> ExitStatus {
    match failure {
        StoreError::Findings(diags) => match ctx.format {
            Format::Human => findings(ctx, &excerpt::shortened(&diags)),
            Format::Json => findings(ctx, &diags),
        },
        StoreError::Output(failure) => output_failure(&failure),
        StoreError::Io { path, error } => {
            // Reading and appending both come here: the code of a file that cannot be used.
            let path = path.display().to_string();
            let message = format!("cannot access `{path}`: {}", irs::output::describe(&error));
            fail(&irs::driver::codes::CANNOT_READ, Some(&path), &message, None)
        }
    }
}

fn generate_inner(ctx: &Ctx, args: GenerateArgs) -> Result<ExitStatus, ExitStatus> {
    let plain = |message: &str| {
        error(message);
        ExitStatus::Error
    };
    let (Some(domain), Some(output)) = (args.domain.clone(), args.output.clone()) else {
        return Err(plain("`irsc cpg` needs DOMAIN, at least one FAMILY and `-o FILE.jsonl`"));
    };
    let shard = args.shard.as_deref().map(str::parse::<Shard>).transpose().map_err(|m| {
        usage(&m, "`--shard 2/8` is the second of eight shards: every eighth scenario from the second on")
    })?;
    let search = args.search.options()?;
    let cores = || std::thread::available_parallelism().map_or(1, usize::from).min(MAX_JOBS);
    let jobs = match args.jobs {
        None => cores(),
        Some(jobs) if (1..=MAX_JOBS).contains(&jobs) => jobs,
        Some(jobs) => {
            return Err(usage(
                &format!("`--jobs {jobs}` is not a number of workers from 1 to {MAX_JOBS}"),
                "leave `--jobs` out for one worker per core; the work is CPU-bound, so more do not help",
            ))
        }
    };
    let existing = match (args.resume, args.force) {
        (true, _) => Existing::Resume,
        (false, true) => Existing::Overwrite,
        (false, false) => Existing::Refuse,
    };
    let job = Job {
        domain,
        families: args.families,
        output,
        scenario: args.scenario,
        shard,
        existing,
        settings: Settings {
            search,
            seed: args.seed,
            motion: (args.effort == EffortArg::Trajectory).then(irs::lgp::drive::Settings::default),
        },
        jobs,
    };

    let mut progress = ProgressBar::hidden();
    let result = job::run(&job, |event| match event {
        Event::Repaired { bytes } => err(&format!(
            "note: cut off a torn last line ({bytes} bytes) from `{}`; its row is computed again\n",
            job.output.display()
        )),
        Event::Started { todo } => {
            if std::io::stderr().is_terminal() {
                progress = ProgressBar::with_draw_target(Some(todo as u64), ProgressDrawTarget::stderr());
                if let Ok(style) =
                    ProgressStyle::with_template("{bar:30} {pos}/{len} rows {elapsed}, eta {eta} {wide_msg}")
                {
                    progress.set_style(style);
                }
            }
        }
        Event::Row(row) => {
            progress.set_message(row.id.clone());
            progress.inc(1);
        }
    });
    progress.finish_and_clear();
    let summary = match result {
        Ok(summary) => summary,
        Err(JobError::Load(failure)) => return Err(load_failure(ctx, failure)),
        Err(JobError::Usage { message, help }) => return Err(usage(&message, &help)),
        Err(failure @ (JobError::Input(_) | JobError::Pool(_))) => return Err(plain(&failure.to_string())),
        Err(JobError::Store(failure)) => return Err(store_failure(ctx, failure)),
        Err(JobError::Row { error: failure, before }) => return Err(row_failure(&failure, before, &job.output)),
    };
    print_summary(ctx, &summary)?;
    Ok(if summary.budget > 0 {
        ExitStatus::Budget
    } else if summary.unsolvable > 0 {
        ExitStatus::NoPlan
    } else {
        ExitStatus::Clean
    })
}

/// The summary of a run: `irsc cpg --format json` prints it serialised.
fn print_summary(ctx: &Ctx, summary: &Summary) -> Result<(), ExitStatus> {
    match ctx.format {
        Format::Json => {
            let json = serde_json::to_string(summary).map_err(|failure| {
                error(&format!("internal error: cannot serialise the summary: {failure}"));
                ExitStatus::Error
            })?;
            out(&format!("{json}\n"))
        }
        Format::Human => {
            let mut text =
                format!("wrote {} to `{}` in {:.2} s", plural(summary.rows, "row"), summary.output, summary.seconds);
            if summary.skipped > 0 {
                text.push_str(&format!(" ({} already there)", summary.skipped));
            }
            text.push('\n');
            for (task, count) in &summary.tasks {
                text.push_str(&format!(
                    "  {task}: {}, {} use the auxiliary objects (label 1)\n",
                    plural(count.rows, "row"),
                    count.positives
                ));
            }
            if summary.unlabelled > 0 {
                text.push_str(&format!(
                    "  {} no label: a plan was not found ({} out of budget, {} unsolvable)\n",
                    if summary.unlabelled == 1 {
                        "1 row has".to_owned()
                    } else {
                        format!("{} rows have", summary.unlabelled)
                    },
                    summary.budget,
                    summary.unsolvable
                ));
            }
            out(&text)
        }
    }
}

fn export_inner(ctx: &Ctx, args: ExportArgs) -> Result<ExitStatus, ExitStatus> {
    let format: ExportFormat = args.to.parse().map_err(|message: String| {
        error(&message);
        ExitStatus::Error
    })?;
    // The rule for outputs is checked before the dataset is read.
    let existing = if args.force { Existing::Overwrite } else { Existing::Refuse };
    match (&args.output, &args.out_dir) {
        (Some(file), _) if format != ExportFormat::Csv => {
            return Err(output_failure(&OutputError::SeveralFiles {
                path: file.clone(),
                what: format!("`--to {}` writes several files", args.to),
            }))
        }
        (Some(file), _) => output::check_file(file, existing, false),
        (None, Some(dir)) => output::check_dir(dir),
        (None, None) => Ok(()),
    }
    .map_err(|failure| output_failure(&failure))?;
    let (_, parsed) = store::read(&args.input).map_err(|f| store_failure(ctx, f))?;
    let stem = args.input.file_stem().map_or_else(|| "dataset".into(), |s| s.to_string_lossy().into_owned());
    let exported = export::export(&parsed.rows, format, &stem, args.seed).map_err(|failure| {
        error(&failure.to_string());
        ExitStatus::Findings
    })?;
    let mut names = Vec::new();
    for file in &exported.files {
        let path = match (&args.output, &args.out_dir) {
            (Some(path), _) => {
                output::create_parent(path).map_err(|failure| output_failure(&failure))?;
                path.clone()
            }
            (None, dir) => {
                let dir = dir.clone().unwrap_or_default();
                output::prepare_dir(&dir).map_err(|failure| output_failure(&failure))?;
                dir.join(&file.name)
            }
        };
        output::write_atomically(&path, file.text.as_bytes()).map_err(|failure| output_failure(&failure))?;
        names.push(path.display().to_string());
    }
    match ctx.format {
        Format::Json => out(&format!(
            "{}\n",
            json!({"files": names, "rows": exported.rows, "skipped": exported.skipped, "left_out": exported.left_out})
        ))?,
        Format::Human => {
            let mut text = format!("exported {}", plural(exported.rows, "row"));
            if exported.skipped > 0 {
                text.push_str(&format!(" ({} without a label left out)", exported.skipped));
            }
            text.push_str(":\n");
            for name in &names {
                text.push_str(&format!("  {name}\n"));
            }
            if !exported.left_out.is_empty() {
                // The list can run to hundreds of distances; `--format json` has all of it.
                let shown: Vec<String> = exported.left_out.iter().take(3).map(|f| format!("`{f}`")).collect();
                let more = exported.left_out.len().saturating_sub(shown.len());
                text.push_str(&format!(
                    "left out {} features the format cannot hold: {}{} (docs/reference/dataset.md#exports)\n",
                    exported.left_out.len(),
                    shown.join(", "),
                    if more > 0 { format!(" and {more} more") } else { String::new() }
                ));
            }
            out(&text)?;
        }
    }
    Ok(ExitStatus::Clean)
}

fn merge_inner(ctx: &Ctx, args: MergeArgs) -> Result<ExitStatus, ExitStatus> {
    let existing = if args.force { Existing::Overwrite } else { Existing::Refuse };
    output::check_file(&args.output, existing, false).map_err(|failure| output_failure(&failure))?;
    let mut files = Vec::new();
    for input in &args.inputs {
        files.push(store::read(input).map_err(|f| store_failure(ctx, f))?);
    }
    let rows = store::merge(files).map_err(|f| store_failure(ctx, f))?;
    store::write(&args.output, &rows).map_err(|f| store_failure(ctx, f))?;
    match ctx.format {
        Format::Json => {
            out(&format!("{}\n", json!({"output": args.output.display().to_string(), "rows": rows.len()})))?
        }
        Format::Human => out(&format!("merged {} into `{}`\n", plural(rows.len(), "row"), args.output.display()))?,
    }
    Ok(ExitStatus::Clean)
}

/// Reports a scenario whose row cannot be computed, with the failure's code: status 1 for the
/// input's fault, 2 for a bug in irsc (a plan the validator rejects).
fn row_failure(failure: &RowError, before: usize, output: &std::path::Path) -> ExitStatus {
    let (code, status) = match failure {
        RowError::Plan { error: PlanError::Internal(internal), .. } => (internal.code(), ExitStatus::Error),
        RowError::Plan { error: PlanError::Ground(ground), .. } => (ground.code(), ExitStatus::Findings),
        RowError::Effort { error, .. } => (error.code(), ExitStatus::Findings),
        RowError::NotFinite { .. } => (&irs::cpg::codes::NOT_FINITE, ExitStatus::Findings),
        RowError::Motion { error, .. } => match error.as_ref() {
            DriveError::Plan(PlanError::Internal(internal)) => (internal.code(), ExitStatus::Error),
            DriveError::Plan(PlanError::Ground(ground)) => (ground.code(), ExitStatus::Findings),
            DriveError::Lgp(error) => (error.code(), ExitStatus::Findings),
            DriveError::NoRobot => (&irs::lgp::codes::NO_FRAME, ExitStatus::Findings),
        },
    };
    let mut help = match failure {
        RowError::NotFinite { .. } => {
            "a scene coordinate or size is too large for its distances to be computed; check the problem file's bodies; "
                .to_owned()
        }
        _ => String::new(),
    };
    if before == 0 {
        help.push_str(&format!("no row was written; `{}` is as it was before the run", output.display()));
    } else {
        help.push_str(&format!(
            "the {} before it in `{}`; `--resume` continues from there",
            if before == 1 { "1 row is".to_owned() } else { format!("{before} rows are") },
            output.display()
        ));
    }
    fail_with(code, None, &failure.to_string(), Some(&help), status)
}
