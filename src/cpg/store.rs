//! Dataset files on disk: appending rows durably, resuming after a crash, reading and merging.
//!
//! A dataset file is JSON lines, one [`Row`] each, every line ending in `\n`. Rows are appended
//! with one `write` of the whole line, so a killed run leaves at most the row in progress cut
//! short, and only as the last line, without its newline. Readers refuse such a torn line
//! (E0602) rather than guess; [`Appender::open`] with `resume` cuts it off and reports it.

use std::collections::{BTreeMap, BTreeSet};
use std::fs::{self, File};
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::cpg::codes;
use crate::cpg::row::{Row, RowSettings, VERSION};
use crate::diag::Diag;
use crate::output::lock::Locked;
use crate::output::OutputError;
use crate::plan::chain::End;
use crate::source::{SourceFile, Span};

/// Why a dataset file could not be opened, read or written.
#[derive(Debug)]
pub enum StoreError {
    /// Reading or writing failed (exit 2).
    Io { path: PathBuf, error: io::Error },
    /// The file's contents are not rows (exit 1).
    Findings(Vec<Diag>),
    /// The output breaks the rule for outputs or is locked by another run (exit 2).
    Output(OutputError),
}

impl std::fmt::Display for StoreError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            StoreError::Io { path, error } => write!(f, "cannot access `{}`: {error}", path.display()),
            StoreError::Findings(diags) => write!(f, "{} invalid dataset lines", diags.len()),
            StoreError::Output(error) => error.fmt(f),
        }
    }
}

fn io_error(path: &Path) -> impl Fn(io::Error) -> StoreError + '_ {
    move |error| StoreError::Io { path: path.to_path_buf(), error }
}

pub use crate::output::Existing;

/// What a resumed run needs to know of a row already in the file: its id, what it was computed
/// with (a resumed run must use the same) and its outcome (for the run's summary).
#[derive(Clone, Debug, PartialEq)]
pub struct Kept {
    pub id: String,
    pub seq: u64,
    pub task: String,
    /// `effort_kind`, `search`, `heuristic`, budgets and `seed`.
    pub settings: RowSettings,
    pub label: Option<u8>,
    /// Without and with the auxiliary objects.
    pub outcomes: [End; 2],
    /// The line it is on (1-based), for messages.
    pub line: usize,
}

impl Kept {
    fn of(row: &Row, line: usize) -> Kept {
        Kept {
            id: row.id.clone(),
            seq: row.seq,
            task: row.task.clone(),
            settings: row.settings(),
            label: row.label,
            outcomes: [row.outcome_without, row.outcome_with],
            line,
        }
    }
}

/// An open dataset file rows are appended to, locked against other runs until it is dropped.
///
/// Nothing is changed before the first row: `--force` empties the file only when that row is
/// written (or when a run with no rows to write finishes), and a file the run created is removed
/// again if the run ends before writing anything, so a run that fails early leaves every file
/// as it was.
#[derive(Debug)]
pub struct Appender {
    /// `None` once [`Appender::finish`] or the drop has released it.
    lock: Option<Locked>,
    path: PathBuf,
    /// The ids of the rows already in the file.
    pub done: BTreeSet<String>,
    /// The rows already in the file when it was resumed, in file order.
    pub kept: Vec<Kept>,
    /// Bytes of a torn last line that resuming cuts off (0 when there is none); see
    /// [`Appender::repair`].
    pub repaired: usize,
    /// The length of the file's complete lines.
    keep: u64,
    /// `--force`: the old contents are still there, to be cut off before the first row.
    replace: bool,
    /// Whether a row was written (or the file cut): from then on the file is this run's.
    touched: bool,
}

impl Appender {
    /// Locks `path` and opens it for appending; with [`Existing::Resume`] the rows already there
    /// are read (and must all be valid). A torn last line is only measured here, so that the
    /// caller can still refuse the file untouched; [`Appender::repair`] cuts it off before
    /// anything is appended.
    pub fn open(path: &Path, existing: Existing) -> Result<Appender, StoreError> {
        crate::output::check_file(path, Existing::Overwrite, true).map_err(StoreError::Output)?;
        crate::output::create_parent(path).map_err(StoreError::Output)?;
        let lock = Locked::acquire(path).map_err(StoreError::Output)?;
        let mut appender = Appender {
            path: path.to_path_buf(),
            done: BTreeSet::new(),
            kept: Vec::new(),
            repaired: 0,
            keep: 0,
            replace: !lock.created && existing == Existing::Overwrite,
            touched: false,
            lock: Some(lock),
        };
        if appender.lock.as_ref().is_some_and(|lock| lock.created) {
            return Ok(appender);
        }
        match existing {
            // Checked under the lock: a file another run is writing is reported as in use.
            Existing::Refuse => {
                return Err(StoreError::Output(OutputError::Exists { path: path.to_path_buf(), resumable: true }))
            }
            Existing::Overwrite => {}
            Existing::Resume => {
                let text = fs::read_to_string(path).map_err(io_error(path))?;
                let complete = text.rfind('\n').map_or(0, |end| end + 1);
                let repaired = text.len() - complete;
                // Only the start of a row is a torn row; any other last line is not this
                // command's to delete.
                let tail = text.get(complete..).unwrap_or_default();
                if repaired > 0 && !(tail.starts_with(ROW_START) || ROW_START.starts_with(tail)) {
                    let file = SourceFile::new(path.display().to_string(), text.clone());
                    let span = head(&text, complete, text.len());
                    let diag = Diag::new(
                        &codes::INVALID_ROW,
                        &file,
                        span,
                        "this line is not a dataset row",
                        "not the start of a row",
                    )
                    .with_help("`--resume` cuts off only a row cut short; is this the right output file?");
                    return Err(StoreError::Findings(vec![diag]));
                }
                let file = SourceFile::new(path.display().to_string(), text.get(..complete).unwrap_or_default());
                let parsed = parse(&file)?;
                for (row, span) in parsed.rows.iter().zip(&parsed.spans) {
                    appender.kept.push(Kept::of(row, file.line_col(span.start).0));
                    appender.done.insert(row.id.clone());
                }
                appender.repaired = repaired;
                appender.keep = complete as u64;
            }
        }
        Ok(appender)
    }

    fn file(&mut self) -> Result<&mut File, StoreError> {
        let path = &self.path;
        self.lock.as_mut().map(|lock| &mut lock.file).ok_or_else(|| StoreError::Io {
            path: path.clone(),
            error: io::Error::other("the dataset file was already closed"),
        })
    }

    /// Cuts off the torn last line [`Appender::open`] found, if any.
    pub fn repair(&mut self) -> Result<(), StoreError> {
        if self.repaired > 0 {
            let keep = self.keep;
            self.file()?.set_len(keep).map_err(io_error(&self.path))?;
            self.repaired = 0;
            self.touched = true;
        }
        Ok(())
    }

    /// Empties a file `--force` replaces, once: before its first row.
    fn start(&mut self) -> Result<(), StoreError> {
        if self.replace {
            self.file()?.set_len(0).map_err(io_error(&self.path))?;
            self.replace = false;
        }
        self.touched = true;
        Ok(())
    }

    /// Appends one row as one line, in one write: after it returns, the row survives the process
    /// being killed (it is in the operating system's hands).
    pub fn append(&mut self, row: &Row) -> Result<(), StoreError> {
        self.repair()?;
        self.start()?;
        let mut line = row.to_line().map_err(|e| StoreError::Io { path: self.path.clone(), error: e.into() })?;
        line.push('\n');
        let path = self.path.clone();
        self.file()?.write_all(line.as_bytes()).map_err(io_error(&path))?;
        self.done.insert(row.id.clone());
        Ok(())
    }

    /// The end of a successful run: the file holds exactly this run's rows (a `--force` run with
    /// nothing to write still empties it), is flushed to the disk and unlocked.
    pub fn finish(mut self) -> Result<(), StoreError> {
        self.start()?;
        let path = self.path.clone();
        self.file()?.sync_all().map_err(io_error(&path))?;
        self.lock = None;
        Ok(())
    }

    /// The end of a failed run: what was written is flushed to the disk; a file this run
    /// created and wrote nothing to is removed, so no empty dataset is left behind.
    pub fn abandon(mut self) -> Result<(), StoreError> {
        let Some(lock) = self.lock.take() else { return Ok(()) };
        if lock.created && !self.touched {
            return lock.remove().map_err(StoreError::Output);
        }
        if self.touched {
            lock.file.sync_all().map_err(io_error(&self.path))?;
        }
        Ok(())
    }
}

impl Drop for Appender {
    /// An appender dropped without [`Appender::finish`] (a run refused after opening) ends as
    /// [`Appender::abandon`] does; there is nobody to tell about a failure here.
    fn drop(&mut self) {
        if let Some(lock) = self.lock.take() {
            if lock.created && !self.touched {
                let _ = lock.remove();
            }
        }
    }
}

/// The rows of a dataset file, in file order.
#[derive(Debug)]
pub struct Parsed {
    pub rows: Vec<Row>,
    /// Each row's line span, for diagnostics about it.
    pub spans: Vec<Span>,
}

/// Reads a dataset file; every line must be a row of a version this irsc knows, and the last
/// line must end in a newline.
pub fn read(path: &Path) -> Result<(Arc<SourceFile>, Parsed), StoreError> {
    let text = fs::read_to_string(path).map_err(io_error(path))?;
    let file = SourceFile::new(path.display().to_string(), text);
    let parsed = parse(&file)?;
    Ok((file, parsed))
}

/// How every row's line starts.
const ROW_START: &str = "{\"id\":\"";

/// At most this many invalid lines are reported per file: a file that is not a dataset at all
/// (a CSV passed by mistake) would otherwise print one report per line.
const MAX_REPORTED: usize = 10;

/// The schema version of a line that is no row of this version but names an older one.
fn older_version(line: &str) -> Option<u32> {
    #[derive(serde::Deserialize)]
    struct Versioned {
        version: u32,
    }
    serde_json::from_str::<Versioned>(line).ok().map(|v| v.version).filter(|&v| v < VERSION)
}

/// Parses dataset text (see [`read`]): a line that is not a row, a row of a newer version, a
/// second row with one id (identical or not) and a torn last line are refused.
pub fn parse(file: &Arc<SourceFile>) -> Result<Parsed, StoreError> {
    let text: &str = &file.text;
    let mut diags = Vec::new();
    let mut invalid = 0usize;
    let mut parsed = Parsed { rows: Vec::new(), spans: Vec::new() };
    // The line of each id's first row: a second row with the id is refused (E0605).
    let mut seen: BTreeMap<String, Span> = BTreeMap::new();
    let mut start = 0;
    while start < text.len() {
        let rest = text.get(start..).unwrap_or_default();
        let (line, next) = match rest.find('\n') {
            Some(end) => (rest.get(..end).unwrap_or_default(), start + end + 1),
            None => {
                let span = head(text, start, text.len());
                diags.push(
                    Diag::new(&codes::TORN_ROW, file, span, "the last line has no newline", "cut short here?")
                        .with_help("a run was killed while writing this row; `irsc cpg ... --resume` repairs the file"),
                );
                break;
            }
        };
        let span = Span::new(start, start + line.len());
        let line_start = start;
        start = next;
        if line.trim().is_empty() {
            continue;
        }
        let diag = match Row::from_line(line) {
            Ok(row) if row.version > VERSION => Diag::new(
                &codes::UNSUPPORTED_VERSION,
                file,
                head(text, line_start, span.end),
                format!("row `{}` has schema version {}", row.id, row.version),
                format!("this irsc reads version {VERSION}"),
            )
            .with_help("read the file with the irsc that wrote it, or regenerate it"),
            Ok(row) => match seen.get(row.id.as_str()) {
                Some(&first) => duplicate(file, first, span, &row.id),
                None => {
                    seen.insert(row.id.clone(), span);
                    parsed.rows.push(row);
                    parsed.spans.push(span);
                    continue;
                }
            },
            Err(error) => match older_version(line) {
                Some(version) => Diag::new(
                    &codes::UNSUPPORTED_VERSION,
                    file,
                    head(text, line_start, span.end),
                    format!("row has schema version {version}, older than this irsc's"),
                    format!("this irsc reads version {VERSION}"),
                )
                .with_help("regenerate the file with `irsc cpg` (docs/reference/dataset.md lists what changed)"),
                None => {
                    // serde_json counts lines and columns within the one line it was given.
                    let at = line_start + error.column().saturating_sub(1).min(line.len());
                    let message = error.to_string();
                    let label = message.split(" at line ").next().unwrap_or(&message).to_string();
                    Diag::new(
                        &codes::INVALID_ROW,
                        file,
                        head(text, at, span.end),
                        "this line is not a dataset row",
                        label,
                    )
                    .with_help("every line is one row as `irsc cpg` writes it (docs/reference/dataset.md)")
                }
            },
        };
        invalid += 1;
        if invalid <= MAX_REPORTED {
            diags.push(diag);
        }
    }
    if invalid > MAX_REPORTED {
        if let Some(last) = diags.iter_mut().rev().find(|d| d.code.code != codes::TORN_ROW.code) {
            let help = last.help.take().unwrap_or_default();
            last.help = Some(format!("{help}; {} more invalid lines are not reported", invalid - MAX_REPORTED).into());
        }
    }
    if diags.is_empty() {
        Ok(parsed)
    } else {
        Err(StoreError::Findings(diags))
    }
}

/// The diagnostic of a second row with the id of the row at `first` (both line spans).
fn duplicate(file: &Arc<SourceFile>, first: Span, second: Span, id: &str) -> Diag {
    let (first_line, second_line) = (file.line_col(first.start).0, file.line_col(second.start).0);
    let same = file.slice(first) == file.slice(second);
    let how = if same { "an identical copy of" } else { "a different row with the id of" };
    Diag::new(
        &codes::DUPLICATE_ROW,
        file,
        head(&file.text, second.start, second.end),
        format!("row `{id}` is in the file twice, at {path}:{first_line} and {path}:{second_line}", path = file.path),
        format!("{how} the row on line {first_line}"),
    )
    .with_label(head(&file.text, first.start, first.end), "the first row with this id")
    .with_help(
        "a dataset file has one row per scenario, so two runs wrote into it; regenerate it with one run (`--force`)",
    )
}

/// A span from `start` of at most 60 bytes, ending on a character boundary before `end`: rows
/// are kilobytes long, and a report that underlines all of one prints it twice.
fn head(text: &str, start: usize, end: usize) -> Span {
    let mut stop = end.min(start + 60);
    while stop > start && !text.is_char_boundary(stop) {
        stop -= 1;
    }
    Span::new(start, stop.max(start))
}

/// Merges the rows of several files into one order: by task, then by `seq`, then by problem.
/// Shards of one run (one task) come out in the order of the unsharded run; runs of one task with
/// other families interleave by position; the datasets of several tasks come out one task after
/// the other. Copies of a row in two files (a shard given twice) are kept once, while within
/// one file [`parse`] already refused them (E0605); two different rows with one id, or two ids
/// at one position of one problem, are an error (E0603).
pub fn merge(files: Vec<(Arc<SourceFile>, Parsed)>) -> Result<Vec<Row>, StoreError> {
    type Key = (String, u64, String);
    let mut by_key: BTreeMap<Key, (Row, Arc<SourceFile>)> = BTreeMap::new();
    let mut by_id: BTreeMap<String, Key> = BTreeMap::new();
    let mut diags = Vec::new();
    for (file, parsed) in files {
        let reported = diags.len();
        let mut conflicts = 0usize;
        let mut report = |diags: &mut Vec<Diag>, diag: Diag| {
            conflicts += 1;
            if conflicts <= MAX_REPORTED {
                diags.push(diag);
            }
        };
        for (row, span) in parsed.rows.into_iter().zip(parsed.spans) {
            let span = head(&file.text, span.start, span.end);
            if let Some(key) = by_id.get(&row.id) {
                if let Some((first, first_file)) = by_key.get(key) {
                    if *first != row {
                        let label = format!("the row with this id in `{}` differs", first_file.path);
                        let message = format!("row `{}` has the id of another row", row.id);
                        report(&mut diags, conflict(&file, span, &message, label));
                    }
                }
                continue;
            }
            let key = (row.task.clone(), row.seq, row.problem.clone());
            if let Some((other, _)) = by_key.get(&key) {
                let message = format!(
                    "rows `{}` and `{}` have the same position {} of problem `{}`",
                    other.id, row.id, row.seq, row.problem
                );
                report(&mut diags, conflict(&file, span, &message, "the second of the two"));
                continue;
            }
            by_id.insert(row.id.clone(), key.clone());
            by_key.insert(key, (row, file.clone()));
        }
        if conflicts > MAX_REPORTED {
            if let Some(last) = diags.get_mut(reported..).and_then(|d| d.last_mut()) {
                let help = last.help.take().unwrap_or_default();
                last.help =
                    Some(format!("{help}; {} more conflicting rows are not reported", conflicts - MAX_REPORTED).into());
            }
        }
    }
    if !diags.is_empty() {
        return Err(StoreError::Findings(diags));
    }
    Ok(by_key.into_values().map(|(row, _)| row).collect())
}

fn conflict(
    file: &Arc<SourceFile>,
    span: Span,
    message: &str,
    label: impl Into<std::borrow::Cow<'static, str>>,
) -> Diag {
    Diag::new(&codes::CONFLICTING_ROWS, file, span, message, label)
        .with_help("merge the shards of one run: the same domain, families and options in every shard")
}

/// Writes rows as a dataset file, atomically and without building the whole text in memory.
pub fn write(path: &Path, rows: &[Row]) -> Result<(), StoreError> {
    crate::output::create_parent(path).map_err(StoreError::Output)?;
    crate::output::write_atomically_with(path, |out| {
        for row in rows {
            serde_json::to_writer(&mut *out, row)?;
            out.write_all(b"\n")?;
        }
        Ok(())
    })
    .map_err(StoreError::Output)
}
