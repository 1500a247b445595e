//! A dataset job: what `irsc cpg DOMAIN FAMILY… -o FILE` does, as one library call.
//!
//! ```text
//!  Job ─► check the output ─► load each family ─► checks (problem names, member caps) ─► scenarios ─► --scenario ─► --shard
//!      ─► lock and open the output (refuse | resume | overwrite) ─► resume checks ─► repair ─► run
//!      ─► finish (or abandon: a file the run created and wrote nothing to is removed) ─► Summary
//! ```
//!
//! The command line only parses its arguments into a [`Job`], calls [`run`] and prints what it
//! returns; the [`Event`]s let it draw a progress bar and say when a torn line was cut off.

use std::collections::BTreeMap;
use std::fmt;
use std::path::{Path, PathBuf};
use std::str::FromStr;
use std::time::Instant;

use serde::Serialize;

use crate::cpg::row::Row;
use crate::cpg::run::{self, GenerateError, Inputs, RowError, Settings};
use crate::cpg::store::{Appender, Existing, StoreError};
use crate::diag::Diag;
use crate::driver::task::{self, Failure, Request};
use crate::plan::chain::End;

/// One run of the dataset generator.
#[derive(Clone, Debug)]
pub struct Job {
    /// The domain file.
    pub domain: PathBuf,
    /// The problem files, in command-line order; every member of each is a scenario.
    pub families: Vec<PathBuf>,
    /// The dataset file.
    pub output: PathBuf,
    /// Only the members whose parameters have these values: `n=3,goal_at=dining`.
    pub scenario: Option<String>,
    pub shard: Option<Shard>,
    /// What to do with an output file that exists.
    pub existing: Existing,
    pub settings: Settings,
    /// Worker threads (1 or more).
    pub jobs: usize,
}

/// Every `count`-th scenario, starting with the `index`-th (1-based): `--shard 2/8`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    pub index: u64,
    pub count: u64,
}

impl FromStr for Shard {
    type Err = String;

    /// `I/N` with 1 ≤ I ≤ N; the error is the message `irsc cpg` prints.
    fn from_str(text: &str) -> Result<Shard, String> {
        let bad = || format!("`--shard {text}` is not I/N with 1 <= I <= N");
        let (index, count) = text.split_once('/').ok_or_else(bad)?;
        let index: u64 = index.trim().parse().map_err(|_| bad())?;
        let count: u64 = count.trim().parse().map_err(|_| bad())?;
        if index == 0 || count == 0 || index > count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }
}

/// What happens during a run, in this order: at most one `Repaired`, one `Started`, then one
/// `Row` for each row written.
#[derive(Debug)]
pub enum Event<'a> {
    /// `--resume` cut off a torn last line of this many bytes; its row is computed again.
    Repaired { bytes: usize },
    /// The rows still to compute (those the file has are skipped).
    Started { todo: usize },
    /// A row was appended to the file.
    Row(&'a Row),
}

/// Why a job stopped.
#[derive(Debug)]
pub enum JobError {
    /// A family could not be loaded (errors in the files: exit 1, usage and IO problems: 2).
    Load(Failure),
    /// The request does not fit the files (exit 2), with a help line.
    Usage { message: String, help: String },
    /// A file is not what the job needs (exit 2).
    Input(String),
    /// The output file could not be opened, read or written.
    Store(StoreError),
    /// The worker threads could not be started (exit 2).
    Pool(String),
    /// A scenario has no row; the `before` rows ahead of it are in the file (with none, the
    /// file is as it was before the run: absent, or untouched).
    Row { error: Box<RowError>, before: usize },
}

impl fmt::Display for JobError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            JobError::Load(Failure::Findings(diags)) => {
                write!(f, "{} in the input files", crate::driver::plural(diags.len(), "error"))
            }
            JobError::Load(Failure::Usage(error)) => write!(f, "{error}"),
            JobError::Input(message) => f.write_str(message),
            JobError::Usage { message, .. } => f.write_str(message),
            JobError::Store(failure) => failure.fmt(f),
            JobError::Pool(message) => write!(f, "cannot start the worker threads: {message}"),
            JobError::Row { error, .. } => error.fmt(f),
        }
    }
}

fn usage(message: String, help: impl Into<String>) -> JobError {
    JobError::Usage { message, help: help.into() }
}

/// What the output file holds at the end of a run; serialised, it is what `irsc cpg --format
/// json` prints (fields in alphabetical order, so the keys come out sorted).
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Summary {
    /// The output file.
    pub output: String,
    /// Rows this run wrote.
    pub rows: usize,
    pub seconds: f64,
    /// Rows the file already had (`--resume`).
    pub skipped: usize,
    /// Per task, over the whole file.
    pub tasks: BTreeMap<String, TaskCount>,
    /// Rows without a label, over the whole file.
    pub unlabelled: usize,
    /// Of the rows without a label: those where a search ran out of budget, and those (with no
    /// budget outcome) where a plan was proved not to exist.
    #[serde(skip)]
    pub budget: usize,
    #[serde(skip)]
    pub unsolvable: usize,
}

/// The rows of one task.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct TaskCount {
    /// Rows with label 1: the auxiliary objects lower the effort.
    pub positives: usize,
    pub rows: usize,
}

impl Summary {
    fn count(&mut self, task: &str, label: Option<u8>, outcomes: [End; 2]) {
        self.rows += 1;
        let entry = self.tasks.entry(task.to_string()).or_default();
        entry.rows += 1;
        entry.positives += usize::from(label == Some(1));
        if label.is_none() {
            self.unlabelled += 1;
        }
        if outcomes.contains(&End::Budget) {
            self.budget += 1;
        } else if outcomes.contains(&End::Unsolvable) {
            self.unsolvable += 1;
        }
    }
}

/// The most members one family of a dataset job may have: `irsc cpg` refuses a larger family
/// (a stated error, never a truncated dataset), since it builds every member before it plans.
pub const MAX_MEMBERS: usize = task::MAX_ENUMERATED;

/// Runs the job: every selected scenario without a row in the output gets one, appended in
/// enumeration order. The summary describes the whole file, rows kept by `--resume` included.
pub fn run(job: &Job, mut event: impl FnMut(Event<'_>)) -> Result<Summary, JobError> {
    // The rule for outputs first: a usage error costs nothing and touches nothing.
    crate::output::check_file(&job.output, job.existing, true).map_err(|e| JobError::Store(StoreError::Output(e)))?;
    // Each family is loaded on its own, with no rules: `never` and `always` do not consult them.
    let mut tasks = Vec::new();
    for family in &job.families {
        let request = Request {
            files: Some((job.domain.clone(), family.clone())),
            rules: Vec::new(),
            scenario: None,
            no_rules: true,
        };
        tasks.push(task::load_task(&request).map_err(JobError::Load)?);
    }
    // Lowering builds no member; the job needs all of them, and an error in any is the job's.
    for task in &mut tasks {
        let Some(problem) = task.lowered.problems.first_mut() else { continue };
        if problem.members > MAX_MEMBERS {
            continue;
        }
        let mut errors: Vec<Diag> = problem.build_first(MAX_MEMBERS).into_iter().filter(Diag::is_error).collect();
        if !errors.is_empty() {
            crate::diag::sort_and_dedup(&mut errors);
            return Err(JobError::Load(Failure::Findings(errors)));
        }
    }
    let mut names: BTreeMap<&str, &Path> = BTreeMap::new();
    let mut families = Vec::new();
    let mut selected = Vec::new();
    for (task, path) in tasks.iter().zip(&job.families) {
        let Some(problem) = task.lowered.problems.first() else {
            return Err(JobError::Input(format!("`{}` is not a problem file", path.display())));
        };
        if problem.members > MAX_MEMBERS {
            return Err(usage(
                format!(
                    "family `{}` has {} members, more than the {MAX_MEMBERS} `irsc cpg` takes",
                    problem.name, problem.members
                ),
                "split its parameter space into several problem files and pass them all",
            ));
        }
        if let Some(first) = names.insert(&problem.name, path) {
            return Err(usage(
                format!("`{}` and `{}` both define problem `{}`", first.display(), path.display(), problem.name),
                "row ids are `<problem>/<member>`, so every family needs its own problem name",
            ));
        }
        let matching = task::matching_members(problem, job.scenario.as_deref()).unwrap_or_default();
        families.push(problem);
        selected.push(matching);
    }
    if job.scenario.is_some() && selected.iter().all(Vec::is_empty) {
        let message = tasks
            .first()
            .and_then(|t| t.lowered.problems.first())
            .and_then(|p| task::matching_members(p, job.scenario.as_deref()).err())
            .unwrap_or_else(|| "no member matches `--scenario`".into());
        return Err(usage(message, "`--scenario` names parameter values: `n=3,goal_at=dining`"));
    }
    let Some(first) = tasks.first() else {
        return Err(JobError::Input("`irsc cpg` needs at least one FAMILY".into()));
    };
    let inputs = Inputs { ir: &first.lowered.ir };

    let mut scenarios = run::scenarios(&families);
    let mut offset = 0;
    let mut keep = Vec::new();
    for (family, wanted) in families.iter().zip(&selected) {
        keep.extend(wanted.iter().map(|i| offset + i));
        offset += family.members;
    }
    scenarios.retain(|s| usize::try_from(s.seq).is_ok_and(|seq| keep.binary_search(&seq).is_ok()));
    if let Some(shard) = job.shard {
        scenarios = run::shard(&scenarios, shard.index, shard.count);
    }

    let output = &job.output;
    let mut appender = Appender::open(output, job.existing).map_err(JobError::Store)?;
    // A resumed file must be this run's: the same settings, and a prefix of its scenarios in its
    // order (rows are written strictly in order), which other families, another family order,
    // `--shard` or `--scenario`, or a repeated row would all break. Anything else would mix two
    // datasets in one file.
    let current = job.settings.recorded();
    for (index, kept) in appender.kept.iter().enumerate() {
        if kept.settings != current {
            return Err(usage(
                format!(
                    "line {} of `{}` was computed with other settings: {}",
                    kept.line,
                    output.display(),
                    kept.settings
                ),
                format!(
                    "this run uses {current}; resume with the options of the run that wrote the file, or use `--force`"
                ),
            ));
        }
        let expected = scenarios.get(index);
        if expected.is_none_or(|s| s.id() != kept.id || s.seq != kept.seq) {
            let wanted =
                expected.map_or_else(|| "no further row".to_string(), |s| format!("row `{}` ({})", s.id(), s.seq));
            return Err(usage(
                format!(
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
        appender.repair().map_err(JobError::Store)?;
        event(Event::Repaired { bytes });
    }
    let todo: Vec<_> = scenarios.iter().filter(|s| !appender.done.contains(&s.id())).copied().collect();
    let mut summary =
        Summary { output: output.display().to_string(), skipped: scenarios.len() - todo.len(), ..Summary::default() };
    for kept in &appender.kept {
        summary.count(&kept.task, kept.label, kept.outcomes);
    }
    // `rows` counts this run's rows; the kept ones are in the totals only.
    summary.rows = 0;
    event(Event::Started { todo: todo.len() });
    let start = Instant::now();
    let result = run::generate(inputs, &todo, &job.settings, job.jobs, |row| {
        appender.append(&row)?;
        summary.count(&row.task, row.label, [row.outcome_without, row.outcome_with]);
        event(Event::Row(&row));
        Ok::<(), StoreError>(())
    });
    summary.seconds = start.elapsed().as_secs_f64();
    let before = appender.kept.len() + summary.rows;
    if result.is_ok() {
        appender.finish().map_err(JobError::Store)?;
    } else {
        appender.abandon().map_err(JobError::Store)?;
    }
    match result {
        Ok(()) => Ok(summary),
        Err(GenerateError::Sink(failure)) => Err(JobError::Store(failure)),
        Err(GenerateError::Pool(message)) => Err(JobError::Pool(message)),
        Err(GenerateError::Row(error)) => Err(JobError::Row { error: Box::new(error), before }),
    }
}

#[cfg(test)]
mod tests {
    use super::Shard;

    #[test]
    fn shards_are_i_of_n() {
        assert_eq!("2/8".parse(), Ok(Shard { index: 2, count: 8 }));
        assert_eq!(" 1 / 1 ".parse(), Ok(Shard { index: 1, count: 1 }));
        for bad in ["0/3", "4/3", "1/0", "2", "a/b", "-1/3"] {
            let message = bad.parse::<Shard>().unwrap_err();
            assert_eq!(message, format!("`--shard {bad}` is not I/N with 1 <= I <= N"));
        }
    }
}
