//! `irsc learn DATA… --learner rrl|carl|ors [--seed S] [--split TRAIN,VAL] (-o FILE | --out-dir DIR)
//! [--pool] [--force]`: learns a rule file per task of the dataset and writes it, verified.
//!
//! ```text
//!  DATA.jsonl… ─► rows by task ─► table ─► stratified split ─► rrl | carl | ors::train ─► emit (checked) ─► FILE(s)
//! ```

use std::collections::BTreeMap;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use serde_json::json;

use irs::cpg::row::Row;
use irs::cpg::store;
use irs::learn::codes;
use irs::learn::emit::{self, EmitError, Source, Target};
use irs::learn::model::Model;
use irs::learn::split::{self, Fractions, Split};
use irs::learn::table::Table;
use irs::output::{self, Existing, OutputError};
use irs::source::{FileKind, SourceFile};
use irs::syntax::ast;

use crate::cli::{fail, fail_with, findings, internal, json_document, out, output_failure, Ctx, ExitStatus, Format};

#[derive(Debug, clap::Args)]
pub struct Args {
    /// The dataset files (`irsc cpg` output); rows of several tasks are learnt task by task.
    #[arg(value_name = "DATA.jsonl", required = true)]
    pub inputs: Vec<PathBuf>,

    /// The learner: `rrl`, `carl`, or `ors` (the best combination of the pool's rules,
    /// docs/dev/learning.md).
    #[arg(long, value_parser = ["rrl", "carl", "ors"])]
    pub learner: String,

    /// The seed of the split and of the learner.
    #[arg(long, value_name = "S", default_value_t = 0)]
    pub seed: u64,

    /// The fractions of each label's rows used for training and validation; the rest is left
    /// for `irsc eval`.
    #[arg(long, value_name = "TRAIN,VAL", default_value = "0.8,0.2")]
    pub split: String,

    /// The rule file to write, for data of one task.
    #[arg(short = 'o', long = "output", value_name = "FILE", required_unless_present = "out_dir")]
    pub output: Option<PathBuf>,

    /// The folder that receives `<task>.irs` for each task of the data.
    #[arg(long = "out-dir", value_name = "DIR", conflicts_with = "output")]
    pub out_dir: Option<PathBuf>,

    /// Learn one model over all tasks' rows together (as the thesis did), emitted for each task.
    #[arg(long)]
    pub pool: bool,

    /// Replace existing output files.
    #[arg(long)]
    pub force: bool,
}

pub fn run(ctx: &Ctx, args: Args) -> ExitStatus {
    match learn(ctx, &args) {
        Ok(status) | Err(status) => status,
    }
}

/// A task's domain and problem files, parsed.
pub struct TaskFiles {
    pub domain: (Arc<SourceFile>, ast::DomainFile),
    pub problems: Vec<(Arc<SourceFile>, ast::ProblemFile)>,
}

/// Finds the files of task `task` for a dataset at `data`: `domain.irsd` in the dataset's folder
/// or an ancestor, or `domains/<task>/domain.irsd` below one, whose header names the task (its
/// folder's `.irsp` files for it are the problems); then the bundled task of that name.
pub fn task_files(data: &Path, task: &str) -> Result<TaskFiles, ExitStatus> {
    let absolute = std::fs::canonicalize(data).unwrap_or_else(|_| data.to_path_buf());
    let folder = absolute.parent().map(Path::to_path_buf).unwrap_or_default();
    for ancestor in folder.ancestors() {
        for candidate in [ancestor.join("domain.irsd"), ancestor.join("domains").join(task).join("domain.irsd")] {
            if let Some(files) = read_task(&candidate, task) {
                return Ok(files);
            }
        }
    }
    embedded(task).ok_or_else(|| {
        fail(
            &codes::TASK_NOT_FOUND,
            Some(&data.display().to_string()),
            &format!("no domain file for task `{task}` near `{}`", data.display()),
            Some("keep the dataset in its task's folder (domains/TASK/data/), beside domains/TASK/domain.irsd"),
        )
    })
}

fn parse_domain(file: &Arc<SourceFile>, task: &str) -> Option<ast::DomainFile> {
    let parsed = irs::syntax::parse_domain(file);
    parsed.ast.filter(|domain| domain.name.name == task && parsed.diags.is_empty())
}

fn parse_problem(file: &Arc<SourceFile>, task: &str) -> Option<ast::ProblemFile> {
    let parsed = irs::syntax::parse_problem(file);
    parsed.ast.filter(|problem| problem.domain.name == task && parsed.diags.is_empty())
}

fn read_task(domain_path: &Path, task: &str) -> Option<TaskFiles> {
    let text = std::fs::read_to_string(domain_path).ok()?;
    let file = SourceFile::new(domain_path.display().to_string(), text);
    let domain = parse_domain(&file, task)?;
    let folder = domain_path.parent()?;
    let mut paths: Vec<PathBuf> = std::fs::read_dir(folder)
        .ok()?
        .filter_map(|entry| entry.ok().map(|e| e.path()))
        .filter(|path| FileKind::from_path(&path.display().to_string()) == Some(FileKind::Problem))
        .collect();
    paths.sort();
    let problems = paths
        .iter()
        .filter_map(|path| {
            let file = SourceFile::new(path.display().to_string(), std::fs::read_to_string(path).ok()?);
            parse_problem(&file, task).map(|problem| (file, problem))
        })
        .collect();
    Some(TaskFiles { domain: (file, domain), problems })
}

fn embedded(task: &str) -> Option<TaskFiles> {
    let prefix = format!("domains/{task}/");
    let mut domain = None;
    let mut problems = Vec::new();
    for (path, text) in irs::driver::embedded::FILES.iter().filter(|(path, _)| path.starts_with(&prefix)) {
        let file = SourceFile::new(format!("{}/{path}", irs::driver::embedded::PREFIX), *text);
        match FileKind::from_path(path) {
            Some(FileKind::Domain) => domain = parse_domain(&file, task).map(|d| (file, d)),
            Some(FileKind::Problem) => problems.extend(parse_problem(&file, task).map(|p| (file, p))),
            _ => {}
        }
    }
    Some(TaskFiles { domain: domain?, problems })
}

/// Every dataset file's rows, in argument order, with the first file each task's rows came from.
pub fn read_rows(ctx: &Ctx, inputs: &[PathBuf]) -> Result<(Vec<Row>, BTreeMap<String, PathBuf>), ExitStatus> {
    let mut rows = Vec::new();
    let mut first: BTreeMap<String, PathBuf> = BTreeMap::new();
    for input in inputs {
        let (_, parsed) = store::read(input).map_err(|failure| crate::cli::cpg::store_failure(ctx, failure))?;
        for row in parsed.rows {
            first.entry(row.task.clone()).or_insert_with(|| input.clone());
            rows.push(row);
        }
    }
    Ok((rows, first))
}

/// What was learnt for one task, for the summary.
struct Learnt {
    task: String,
    path: PathBuf,
    text: String,
    rules: usize,
    conditions: usize,
    pruned: usize,
    train: irs::learn::model::Scores,
    validation: irs::learn::model::Scores,
    /// ORS's combination search, for the summary.
    search: Option<Search>,
}

/// ORS's combination search as the JSON summary reports it (cli.md, `irsc learn`).
#[derive(Clone, Debug, serde::Serialize)]
struct Search {
    /// The pool's rules, and the conjunctions its learners offered before the cap.
    pool: usize,
    offered: usize,
    runs: usize,
    /// Combinations whose decisions were computed, over all runs.
    examined: u64,
    /// runs · 2^pool: what enumerating every combination would examine.
    space: f64,
    /// Each run's chosen number of rules.
    rules_per_run: Vec<usize>,
}

fn learn(ctx: &Ctx, args: &Args) -> Result<ExitStatus, ExitStatus> {
    let fractions = Fractions::parse(&args.split).map_err(|message| {
        fail(
            &irs::driver::codes::USAGE,
            None,
            &format!("invalid `--split`: {message}"),
            Some("write `--split 0.8,0.2`"),
        )
    })?;
    let existing = if args.force { Existing::Overwrite } else { Existing::Refuse };
    match (&args.output, &args.out_dir) {
        (Some(file), _) => output::check_file(file, existing, false),
        (None, Some(dir)) => output::check_dir(dir),
        (None, None) => Ok(()),
    }
    .map_err(|failure| output_failure(&failure))?;
    let (rows, first_file) = read_rows(ctx, &args.inputs)?;
    let mut by_task: BTreeMap<String, Vec<Row>> = BTreeMap::new();
    for row in &rows {
        by_task.entry(row.task.clone()).or_default().push(row.clone());
    }
    // No row at all (empty files) is no task to learn: refused like a task without labels,
    // not a silent success that writes nothing.
    if by_task.is_empty() {
        return Err(fail_with(
            &codes::NO_LABELLED_ROWS,
            None,
            "the data holds no row",
            Some("give the JSON-lines files `irsc cpg` writes; these are empty"),
            ExitStatus::Findings,
        ));
    }
    if let (Some(file), true) = (&args.output, by_task.len() > 1) {
        let tasks: Vec<String> = by_task.keys().map(|t| format!("`{t}`")).collect();
        return Err(output_failure(&OutputError::SeveralFiles {
            path: file.clone(),
            what: format!("the data holds the tasks {}, one rule file each", tasks.join(", ")),
        }));
    }
    // Each task's files and output path, all found before any training.
    let mut targets: Vec<(String, TaskFiles, PathBuf)> = Vec::new();
    for task in by_task.keys() {
        let data = first_file.get(task).cloned().unwrap_or_default();
        let files = task_files(&data, task)?;
        let path = match (&args.output, &args.out_dir) {
            (Some(file), _) => file.clone(),
            (None, dir) => dir.clone().unwrap_or_default().join(format!("{task}.irs")),
        };
        if args.out_dir.is_some() {
            output::check_file(&path, existing, false).map_err(|failure| output_failure(&failure))?;
        }
        targets.push((task.clone(), files, path));
    }
    let dataset: Vec<String> = args
        .inputs
        .iter()
        .map(|p| p.file_name().map_or_else(|| p.display().to_string(), |n| n.to_string_lossy().into_owned()))
        .collect();
    let dataset = dataset.join(", ");
    let show_progress = ctx.format == Format::Human && std::io::stderr().is_terminal();

    let mut learnt: Vec<Learnt> = Vec::new();
    // With `--pool` one table, split and model serve every task; otherwise each task has its own.
    let pooled = if args.pool { Some(train_on(&rows, fractions, args, show_progress, "all tasks")?) } else { None };
    for (task, files, path) in &targets {
        let task_rows = by_task.get(task).map(Vec::as_slice).unwrap_or_default();
        let own;
        let (table, split, model, search) = match &pooled {
            Some(pooled) => pooled,
            None => {
                own = train_on(task_rows, fractions, args, show_progress, task)?;
                &own
            }
        };
        let ids: std::collections::BTreeSet<&str> = task_rows.iter().map(|row| row.id.as_str()).collect();
        let mine: Vec<usize> =
            (0..table.len()).filter(|&r| table.ids.get(r).is_some_and(|id| ids.contains(id.as_str()))).collect();
        if mine.is_empty() {
            return Err(no_rows(task));
        }
        let lines: Vec<String> = task_rows.iter().filter_map(|row| row.to_line().ok()).collect();
        let hashed: Vec<String> =
            if args.pool { rows.iter().filter_map(|r| r.to_line().ok()).collect() } else { lines };
        let source = Source {
            dataset: dataset.clone(),
            hash: emit::content_hash(hashed.iter().map(String::as_bytes)),
            seed: args.seed,
            split: (fractions.train, fractions.validation),
        };
        let display = path.display().to_string();
        let target = Target { domain: &files.domain, problems: &files.problems, task, path: &display, rows: &mine };
        let emitted = emit::emit(model, table, &target, &source).map_err(|failure| emit_failure(ctx, task, failure))?;
        let in_task =
            |rows: &[usize]| -> Vec<usize> { rows.iter().copied().filter(|r| mine.binary_search(r).is_ok()).collect() };
        learnt.push(Learnt {
            task: task.clone(),
            path: path.clone(),
            text: emitted.text,
            rules: emitted.rules,
            conditions: emitted.conditions,
            pruned: emitted.pruned,
            train: model.scores(table, &in_task(&split.train)),
            validation: model.scores(table, &in_task(&split.validation)),
            search: search.clone(),
        });
    }
    // All files are computed and checked before the first is written.
    if let Some(dir) = &args.out_dir {
        output::prepare_dir(dir).map_err(|failure| output_failure(&failure))?;
    }
    for file in &learnt {
        output::create_parent(&file.path).map_err(|failure| output_failure(&failure))?;
        output::write_atomically(&file.path, file.text.as_bytes()).map_err(|failure| output_failure(&failure))?;
    }
    summary(ctx, args, fractions, &learnt)?;
    Ok(ExitStatus::Clean)
}

fn no_rows(task: &str) -> ExitStatus {
    fail_with(
        &codes::NO_LABELLED_ROWS,
        None,
        &format!("task `{task}` has no labelled row"),
        Some("a row is labelled when both of its plans were found"),
        ExitStatus::Findings,
    )
}

/// The table, split and model of some rows, and for ORS its search in the summary's form.
fn train_on(
    rows: &[Row],
    fractions: Fractions,
    args: &Args,
    show_progress: bool,
    what: &str,
) -> Result<(Table, Split, Model, Option<Search>), ExitStatus> {
    let table = Table::from_rows(rows);
    if table.is_empty() {
        return Err(no_rows(what));
    }
    let all: Vec<usize> = (0..table.len()).collect();
    let split = split::stratified(&table.labels, &all, fractions, args.seed);
    let bar = |len: usize, unit: &str| {
        if !show_progress {
            return ProgressBar::hidden();
        }
        let bar = ProgressBar::with_draw_target(Some(len as u64), ProgressDrawTarget::stderr());
        if let Ok(style) = ProgressStyle::with_template(&format!("{{msg}} [{{bar:30}}] {unit} {{pos}}/{{len}}")) {
            bar.set_style(style);
        }
        bar.set_message(format!("{} on {what}", args.learner));
        bar
    };
    if args.learner == "ors" {
        let params = irs::learn::ors::Params::default();
        let bar = bar(params.beta, "split");
        let trained = irs::learn::ors::train(
            &table,
            &split.train,
            &split.validation,
            &params,
            args.seed,
            irs::learn::pool::LEARNERS,
            &mut |done, _| bar.set_position(done as u64),
        );
        bar.finish_and_clear();
        let search = Search {
            pool: trained.pool.len(),
            offered: trained.offered,
            runs: trained.runs.len(),
            examined: trained.examined,
            space: trained.space() * trained.runs.len() as f64,
            rules_per_run: trained
                .runs
                .iter()
                .filter_map(|r| r.chosen.and_then(|c| r.levels.get(c)).map(|l| l.rules.len()))
                .collect(),
        };
        return Ok((table, split, trained.model, Some(search)));
    }
    if args.learner == "carl" {
        let params = irs::learn::carl::Params::default();
        let bar = bar(params.steps, "epoch");
        let trained =
            irs::learn::carl::train(&table, &split.train, &split.validation, &params, args.seed, &mut |epoch| {
                bar.set_position(epoch.epoch as u64);
            });
        bar.finish_and_clear();
        return Ok((table, split, trained.model, None));
    }
    let params = irs::learn::rrl::Params::default();
    let bar = bar(params.epochs, "epoch");
    let trained = irs::learn::rrl::train(&table, &split.train, &split.validation, &params, args.seed, &mut |epoch| {
        bar.set_position(epoch.epoch as u64);
    });
    bar.finish_and_clear();
    Ok((table, split, trained.model, None))
}

fn emit_failure(ctx: &Ctx, task: &str, failure: EmitError) -> ExitStatus {
    match failure {
        EmitError::Auxiliary { .. } => fail_with(
            &codes::AUXILIARY_COUNT,
            None,
            &format!("task `{task}`: {failure}"),
            Some("learn from a domain with one `auxiliary` declaration"),
            ExitStatus::Findings,
        ),
        EmitError::Invalid { ref diags, .. } if !diags.is_empty() => {
            let _ = findings(ctx, diags);
            internal(&format!("task `{task}`: {failure}"))
        }
        EmitError::Confidence { .. } | EmitError::Invalid { .. } => internal(&format!("task `{task}`: {failure}")),
    }
}

fn summary(ctx: &Ctx, args: &Args, fractions: Fractions, learnt: &[Learnt]) -> Result<(), ExitStatus> {
    match ctx.format {
        Format::Json => {
            let tasks: Vec<serde_json::Value> = learnt
                .iter()
                .map(|l| {
                    let mut entry = json!({
                        "task": l.task,
                        "file": l.path.display().to_string(),
                        "rules": l.rules,
                        "conditions": l.conditions,
                        "pruned": l.pruned,
                        "train": l.train,
                        "validation": l.validation,
                    });
                    if let (Some(search), Some(entry)) = (&l.search, entry.as_object_mut()) {
                        entry.insert("search".to_string(), json!(search));
                    }
                    entry
                })
                .collect();
            json_document(&json!({
                "learner": args.learner,
                "seed": args.seed,
                "split": { "train": fractions.train, "validation": fractions.validation },
                "pool": args.pool,
                "tasks": tasks,
            }))
        }
        Format::Human => {
            let score = |s: &irs::learn::model::Scores| {
                s.accuracy.map_or_else(|| "-".to_string(), |a| format!("{a:.3}")) + &format!(" ({} rows)", s.rows)
            };
            let mut text = String::new();
            for l in learnt {
                text.push_str(&format!(
                    "{}: {}, {} -> {}; accuracy train {}, validation {}\n",
                    l.task,
                    irs::diag::counted(l.rules as u64, "rule"),
                    irs::diag::counted(l.conditions as u64, "condition"),
                    l.path.display(),
                    score(&l.train),
                    score(&l.validation)
                ));
            }
            out(&text)
        }
    }
}
