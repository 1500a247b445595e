//! `irsc cpg`: generate the counterfactual dataset, and `export` and `merge` dataset files.

use std::collections::BTreeMap;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Instant;

use clap::builder::PossibleValuesParser;
use clap::ValueEnum;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use serde_json::json;

use irs::cpg::export::{self, Format as ExportFormat};
use irs::cpg::run::{self, GenerateError, Inputs, RowError, Settings};
use irs::cpg::store::{self, Appender, Existing, StoreError};
use irs::driver::task::{self, Request};
use irs::plan::member::PlanError;

use crate::cli::search::SearchArgs;
use crate::cli::{err, error, findings, finish, load_task, out, usage, Ctx, ExitStatus, Format};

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
    Export(ExportArgs),
    /// Merge dataset files (the shards of one run, or the datasets of several tasks) into one,
    /// in the order of an unsharded run, task by task.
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
    /// symbolic plan) or `trajectory` (needs the motion planner).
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

    /// The folder to write to (created if missing).
    #[arg(short = 'o', long = "output", value_name = "DIR")]
    pub output: PathBuf,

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

/// Reports a dataset file problem: findings as diagnostics (1), the rest as an error line (2).
fn store_failure(ctx: &Ctx, failure: StoreError) -> ExitStatus {
    match failure {
        StoreError::Findings(diags) => findings(ctx, &diags),
        StoreError::Exists { path } => usage(
            &format!("`{}` already exists", path.display()),
            "pass `--resume` to keep its rows and compute the missing ones, or `--force` to start it again",
        ),
        other @ (StoreError::Io { .. } | StoreError::Write(_)) => {
            error(&other.to_string());
            ExitStatus::Error
        }
    }
}

/// `I/N` with 1 ≤ I ≤ N.
fn parse_shard(text: &str) -> Result<(u64, u64), String> {
    let bad = || format!("`--shard {text}` is not I/N with 1 <= I <= N");
    let (index, count) = text.split_once('/').ok_or_else(bad)?;
    let index: u64 = index.trim().parse().map_err(|_| bad())?;
    let count: u64 = count.trim().parse().map_err(|_| bad())?;
    if index == 0 || count == 0 || index > count {
        return Err(bad());
    }
    Ok((index, count))
}

fn generate_inner(ctx: &Ctx, args: GenerateArgs) -> Result<ExitStatus, ExitStatus> {
    let plain = |message: &str| {
        error(message);
        ExitStatus::Error
    };
    let (Some(domain), Some(output)) = (args.domain.clone(), args.output.clone()) else {
        return Err(plain("`irsc cpg` needs DOMAIN, at least one FAMILY and `-o FILE.jsonl`"));
    };
    if args.effort == EffortArg::Trajectory {
        return Err(usage(
            "`--effort trajectory` needs the motion planner, which this irsc does not have yet",
            "use `--effort reference`, the reference implementation's effort formulas on the symbolic plans",
        ));
    }
    let shard = args.shard.as_deref().map(parse_shard).transpose().map_err(|m| {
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

    // Each family is loaded on its own, with no rules: `never` and `always` do not consult them.
    let mut tasks = Vec::new();
    for family in &args.families {
        let request = Request {
            files: Some((domain.clone(), family.clone())),
            rules: Vec::new(),
            scenario: None,
            no_rules: true,
        };
        tasks.push(load_task(ctx, &request)?);
    }
    let mut names: BTreeMap<&str, &Path> = BTreeMap::new();
    let mut families = Vec::new();
    let mut selected = Vec::new();
    for (task, path) in tasks.iter().zip(&args.families) {
        let Some(problem) = task.lowered.problems.first() else {
            return Err(plain(&format!("`{}` is not a problem file", path.display())));
        };
        if problem.members > problem.instances.len() {
            return Err(usage(
                &format!(
                    "family `{}` has {} members, more than the {} `irsc cpg` takes",
                    problem.name,
                    problem.members,
                    problem.instances.len()
                ),
                "split its parameter space into several problem files and pass them all",
            ));
        }
        if let Some(first) = names.insert(&problem.name, path) {
            return Err(usage(
                &format!("`{}` and `{}` both define problem `{}`", first.display(), path.display(), problem.name),
                "row ids are `<problem>/<member>`, so every family needs its own problem name",
            ));
        }
        let matching = task::matching_members(problem, args.scenario.as_deref()).unwrap_or_default();
        families.push(problem);
        selected.push(matching);
    }
    if args.scenario.is_some() && selected.iter().all(Vec::is_empty) {
        let message = tasks
            .first()
            .and_then(|t| t.lowered.problems.first())
            .and_then(|p| task::matching_members(p, args.scenario.as_deref()).err())
            .unwrap_or_else(|| "no member matches `--scenario`".into());
        return Err(usage(&message, "`--scenario` names parameter values: `n=3,goal_at=dining`"));
    }
    let Some(first) = tasks.first() else {
        return Err(plain("`irsc cpg` needs at least one FAMILY"));
    };
    let inputs = Inputs { domain_ast: &first.domain_ast, domain: &first.lowered.domain, ir: &first.lowered.ir };

    let mut scenarios = run::scenarios(&families);
    let mut offset = 0;
    let mut keep = Vec::new();
    for (family, wanted) in families.iter().zip(&selected) {
        keep.extend(wanted.iter().map(|i| offset + i));
        offset += family.instances.len();
    }
    scenarios.retain(|s| usize::try_from(s.seq).is_ok_and(|seq| keep.binary_search(&seq).is_ok()));
    if let Some((index, count)) = shard {
        scenarios = run::shard(&scenarios, index, count);
    }

    let existing = match (args.resume, args.force) {
        (true, _) => Existing::Resume,
        (false, true) => Existing::Overwrite,
        (false, false) => Existing::Refuse,
    };
    let mut appender = Appender::open(&output, existing).map_err(|f| store_failure(ctx, f))?;
    let settings = Settings { search, seed: args.seed };
    // A resumed file must be this run's: the same settings, and a prefix of its scenarios in its
    // order (rows are written strictly in order), which other families, another family order,
    // `--shard` or `--scenario`, or a repeated row would all break. Anything else would mix two
    // datasets in one file.
    let current = settings.text();
    for (index, kept) in appender.kept.iter().enumerate() {
        if kept.settings != current {
            return Err(usage(
                &format!(
                    "line {} of `{}` was computed with other settings: {}",
                    kept.line,
                    output.display(),
                    kept.settings
                ),
                &format!(
                    "this run uses {current}; resume with the options of the run that wrote the file, or use `--force`"
                ),
            ));
        }
        let expected = scenarios.get(index);
        if expected.map_or(true, |s| s.id() != kept.id || s.seq != kept.seq) {
            let wanted =
                expected.map_or_else(|| "no further row".to_string(), |s| format!("row `{}` ({})", s.id(), s.seq));
            return Err(usage(
                &format!(
                    "row `{}` ({}) on line {} of `{}` is not where this run puts its rows: it expects {wanted}",
                    kept.id,
                    kept.seq,
                    kept.line,
                    output.display()
                ),
                "resume with the DOMAIN, FAMILY files in the same order, `--shard` and `--scenario` of the run that wrote the file",
            ));
        }
    }
    if appender.repaired > 0 {
        let bytes = appender.repaired;
        appender.repair().map_err(|f| store_failure(ctx, f))?;
        err(&format!(
            "note: cut off a torn last line ({bytes} bytes) from `{}`; its row is computed again\n",
            output.display()
        ));
    }
    let todo: Vec<_> = scenarios.iter().filter(|s| !appender.done.contains(&s.id())).copied().collect();
    let skipped = scenarios.len() - todo.len();

    let progress = if std::io::stderr().is_terminal() {
        let bar = ProgressBar::with_draw_target(Some(todo.len() as u64), ProgressDrawTarget::stderr());
        if let Ok(style) = ProgressStyle::with_template("{bar:30} {pos}/{len} rows {elapsed}, eta {eta} {wide_msg}") {
            bar.set_style(style);
        }
        bar
    } else {
        ProgressBar::hidden()
    };
    let start = Instant::now();
    // The summary and the exit status describe the whole file, rows kept by `--resume` included.
    let mut summary = Summary::default();
    for kept in &appender.kept {
        summary.count(&kept.task, kept.label, [kept.outcomes[0].as_str(), kept.outcomes[1].as_str()]);
    }
    summary.written = 0;
    let result = run::generate(inputs, &todo, &settings, jobs, |row| {
        appender.append(&row)?;
        summary.add(&row);
        progress.set_message(row.id);
        progress.inc(1);
        Ok::<(), StoreError>(())
    });
    progress.finish_and_clear();
    let seconds = start.elapsed().as_secs_f64();
    if let Err(failure) = appender.sync() {
        return Err(store_failure(ctx, failure));
    }
    match result {
        Ok(()) => {}
        Err(GenerateError::Sink(failure)) => return Err(store_failure(ctx, failure)),
        Err(GenerateError::Pool(message)) => return Err(plain(&format!("cannot start the worker threads: {message}"))),
        Err(GenerateError::Row(failure)) => {
            error(&failure.to_string());
            if let RowError::NotFinite { .. } = failure {
                err("help: a scene coordinate or size is too large for its distances to be computed; check the problem file's bodies\n");
            }
            err(&format!(
                "note: the {} rows before it are in `{}`; `--resume` continues from there\n",
                appender.kept.len() + summary.written,
                output.display()
            ));
            return Err(match failure {
                RowError::Plan { error: PlanError::Internal(_), .. } => ExitStatus::Error,
                RowError::Plan { .. } | RowError::Effort { .. } | RowError::NotFinite { .. } => ExitStatus::Findings,
            });
        }
    }
    summary.print(ctx, &output, skipped, seconds)?;
    Ok(if summary.budget > 0 {
        ExitStatus::Budget
    } else if summary.unsolvable > 0 {
        ExitStatus::NoPlan
    } else {
        ExitStatus::Clean
    })
}

/// What the output file holds at the end of a run.
#[derive(Debug, Default)]
struct Summary {
    /// Rows this run wrote.
    written: usize,
    /// Task → (rows, positives), over the whole file.
    tasks: BTreeMap<String, (usize, usize)>,
    unlabelled: usize,
    unsolvable: usize,
    budget: usize,
}

impl Summary {
    fn add(&mut self, row: &irs::cpg::row::Row) {
        self.count(&row.task, row.label, [row.outcome_without.as_str(), row.outcome_with.as_str()]);
    }

    fn count(&mut self, task: &str, label: Option<u8>, outcomes: [&str; 2]) {
        self.written += 1;
        let entry = self.tasks.entry(task.to_string()).or_default();
        entry.0 += 1;
        entry.1 += usize::from(label == Some(1));
        if label.is_none() {
            self.unlabelled += 1;
        }
        if outcomes.contains(&"budget") {
            self.budget += 1;
        } else if outcomes.contains(&"unsolvable") {
            self.unsolvable += 1;
        }
    }

    fn print(&self, ctx: &Ctx, output: &Path, skipped: usize, seconds: f64) -> Result<(), ExitStatus> {
        match ctx.format {
            Format::Json => {
                let tasks: serde_json::Map<String, serde_json::Value> = self
                    .tasks
                    .iter()
                    .map(|(task, (rows, positives))| (task.clone(), json!({"rows": rows, "positives": positives})))
                    .collect();
                let value = json!({
                    "output": output.display().to_string(),
                    "rows": self.written,
                    "skipped": skipped,
                    "tasks": tasks,
                    "unlabelled": self.unlabelled,
                    "seconds": seconds,
                });
                out(&format!("{value}\n"))
            }
            Format::Human => {
                let mut text = format!("wrote {} rows to `{}` in {seconds:.2} s", self.written, output.display());
                if skipped > 0 {
                    text.push_str(&format!(" ({skipped} already there)"));
                }
                text.push('\n');
                for (task, (rows, positives)) in &self.tasks {
                    text.push_str(&format!("  {task}: {rows} rows, {positives} use the auxiliary objects (label 1)\n"));
                }
                if self.unlabelled > 0 {
                    text.push_str(&format!(
                        "  {} rows have no label: a plan was not found ({} out of budget, {} unsolvable)\n",
                        self.unlabelled, self.budget, self.unsolvable
                    ));
                }
                out(&text)
            }
        }
    }
}

fn export_inner(ctx: &Ctx, args: ExportArgs) -> Result<ExitStatus, ExitStatus> {
    let (_, parsed) = store::read(&args.input).map_err(|f| store_failure(ctx, f))?;
    let format: ExportFormat = args.to.parse().map_err(|message: String| {
        error(&message);
        ExitStatus::Error
    })?;
    let stem = args.input.file_stem().map_or_else(|| "dataset".into(), |s| s.to_string_lossy().into_owned());
    let exported = export::export(&parsed.rows, format, &stem, args.seed).map_err(|failure| {
        error(&failure.to_string());
        ExitStatus::Findings
    })?;
    std::fs::create_dir_all(&args.output).map_err(|failure| {
        error(&format!("cannot create `{}`: {failure}", args.output.display()));
        ExitStatus::Error
    })?;
    let mut names = Vec::new();
    for file in &exported.files {
        let path = args.output.join(&file.name);
        irs::driver::write_atomically(&path, file.text.as_bytes()).map_err(|failure| {
            error(&failure.to_string());
            ExitStatus::Error
        })?;
        names.push(path.display().to_string());
    }
    match ctx.format {
        Format::Json => out(&format!(
            "{}\n",
            json!({"files": names, "rows": exported.rows, "skipped": exported.skipped, "left_out": exported.left_out})
        ))?,
        Format::Human => {
            let mut text = format!("exported {} rows", exported.rows);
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
        Format::Human => out(&format!("merged {} rows into `{}`\n", rows.len(), args.output.display()))?,
    }
    Ok(ExitStatus::Clean)
}
