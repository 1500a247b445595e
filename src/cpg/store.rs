//! Dataset files on disk: appending rows durably, resuming after a crash, reading and merging.
//!
//! A dataset file is JSON lines, one [`Row`] each, every line ending in `\n`. Rows are appended
//! with one `write` of the whole line, so a killed run leaves at most the row in progress cut
//! short, and only as the last line, without its newline. Readers refuse such a torn line
//! (E0602) rather than guess; [`Appender::open`] with `resume` cuts it off and reports it.

use std::collections::{BTreeMap, BTreeSet};
use std::fs::{self, File, OpenOptions};
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::cpg::codes;
use crate::cpg::row::{Row, VERSION};
use crate::diag::Diag;
use crate::source::{SourceFile, Span};

/// Why a dataset file could not be opened, read or written.
#[derive(Debug)]
pub enum StoreError {
    /// Reading or writing failed (exit 2).
    Io { path: PathBuf, error: io::Error },
    /// The output exists and neither `--resume` nor `--force` was given (exit 2).
    Exists { path: PathBuf },
    /// The file's contents are not rows (exit 1).
    Findings(Vec<Diag>),
}

impl std::fmt::Display for StoreError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            StoreError::Io { path, error } => write!(f, "cannot access `{}`: {error}", path.display()),
            StoreError::Exists { path } => write!(f, "`{}` already exists", path.display()),
            StoreError::Findings(diags) => write!(f, "{} invalid dataset lines", diags.len()),
        }
    }
}

fn io_error(path: &Path) -> impl Fn(io::Error) -> StoreError + '_ {
    move |error| StoreError::Io { path: path.to_path_buf(), error }
}

/// How to treat an output file that already exists.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Existing {
    /// Refuse: rows already computed are never thrown away by accident.
    Refuse,
    /// Keep its rows and append the missing ones.
    Resume,
    /// Start it again from nothing.
    Overwrite,
}

/// An open dataset file rows are appended to.
#[derive(Debug)]
pub struct Appender {
    file: File,
    path: PathBuf,
    /// The ids of the rows already in the file.
    pub done: BTreeSet<String>,
    /// Bytes of a torn last line that resuming cut off (0 when there was none).
    pub repaired: usize,
}

impl Appender {
    /// Opens `path` for appending; with [`Existing::Resume`] the rows already there are read
    /// (and must all be valid) and a torn last line is cut off.
    pub fn open(path: &Path, existing: Existing) -> Result<Appender, StoreError> {
        let exists = path.exists();
        let mut done = BTreeSet::new();
        let mut repaired = 0;
        match (exists, existing) {
            (true, Existing::Refuse) => return Err(StoreError::Exists { path: path.to_path_buf() }),
            (true, Existing::Resume) => {
                let text = fs::read_to_string(path).map_err(io_error(path))?;
                let keep = text.rfind('\n').map_or(0, |end| end + 1);
                repaired = text.len() - keep;
                let file = SourceFile::new(path.display().to_string(), text.get(..keep).unwrap_or_default());
                for row in parse(&file)?.rows {
                    done.insert(row.id);
                }
                if repaired > 0 {
                    let file = OpenOptions::new().write(true).open(path).map_err(io_error(path))?;
                    file.set_len(keep as u64).map_err(io_error(path))?;
                }
            }
            _ => {}
        }
        if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
            fs::create_dir_all(parent).map_err(io_error(parent))?;
        }
        let mut options = OpenOptions::new();
        if existing == Existing::Overwrite {
            options.write(true).create(true).truncate(true);
        } else {
            options.append(true).create(true);
        }
        let file = options.open(path).map_err(io_error(path))?;
        Ok(Appender { file, path: path.to_path_buf(), done, repaired })
    }

    /// Appends one row as one line, in one write: after it returns, the row survives the process
    /// being killed (it is in the operating system's hands).
    pub fn append(&mut self, row: &Row) -> Result<(), StoreError> {
        let mut line = row.to_line().map_err(|e| StoreError::Io { path: self.path.clone(), error: e.into() })?;
        line.push('\n');
        self.file.write_all(line.as_bytes()).map_err(io_error(&self.path))?;
        self.done.insert(row.id.clone());
        Ok(())
    }

    /// Flushes the file to the disk (the end of a run).
    pub fn sync(&self) -> Result<(), StoreError> {
        self.file.sync_all().map_err(io_error(&self.path))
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

/// Parses dataset text (see [`read`]).
pub fn parse(file: &Arc<SourceFile>) -> Result<Parsed, StoreError> {
    let text: &str = &file.text;
    let mut diags = Vec::new();
    let mut parsed = Parsed { rows: Vec::new(), spans: Vec::new() };
    let mut start = 0;
    while start < text.len() {
        let rest = text.get(start..).unwrap_or_default();
        let (line, next) = match rest.find('\n') {
            Some(end) => (rest.get(..end).unwrap_or_default(), start + end + 1),
            None => {
                let span = Span::new(start, text.len());
                diags.push(
                    Diag::new(&codes::TORN_ROW, file, span, "the last line has no newline", "cut short here?")
                        .with_help("a run was killed while writing this row; `irsc cpg ... --resume` repairs the file"),
                );
                break;
            }
        };
        let span = Span::new(start, start + line.len());
        start = next;
        if line.trim().is_empty() {
            continue;
        }
        match Row::from_line(line) {
            Ok(row) if row.version > VERSION => diags.push(
                Diag::new(
                    &codes::UNSUPPORTED_VERSION,
                    file,
                    span,
                    format!("row `{}` has schema version {}", row.id, row.version),
                    format!("this irsc reads versions up to {VERSION}"),
                )
                .with_help("read the file with the irsc that wrote it, or regenerate it"),
            ),
            Ok(row) => {
                parsed.rows.push(row);
                parsed.spans.push(span);
            }
            Err(error) => diags.push(
                Diag::new(&codes::INVALID_ROW, file, span, "this line is not a dataset row", error.to_string())
                    .with_help("every line is one row as `irsc cpg` writes it (docs/reference/dataset.md)"),
            ),
        }
    }
    if diags.is_empty() {
        Ok(parsed)
    } else {
        Err(StoreError::Findings(diags))
    }
}

/// Merges the rows of several files into one order: by task, then by `seq`. Shards of one run
/// (one task) come out in the order of the unsharded run; the datasets of several tasks come out
/// one task after the other. Copies of a row are kept once; two different rows with one id, or
/// two ids at one position of one task, are an error (E0603).
pub fn merge(files: &[(Arc<SourceFile>, Parsed)]) -> Result<Vec<Row>, StoreError> {
    let mut by_id: BTreeMap<&str, (&Row, &Arc<SourceFile>, Span)> = BTreeMap::new();
    let mut by_seq: BTreeMap<(&str, u64), &str> = BTreeMap::new();
    let mut diags = Vec::new();
    for (file, parsed) in files {
        for (row, span) in parsed.rows.iter().zip(&parsed.spans) {
            if let Some((first, first_file, _)) = by_id.get(row.id.as_str()) {
                if *first != row {
                    diags.push(conflict(file, *span, &row.id, &format!("the row in `{}` differs", first_file.path)));
                }
                continue;
            }
            if let Some(other) = by_seq.get(&(row.task.as_str(), row.seq)) {
                diags.push(conflict(file, *span, &row.id, &format!("row `{other}` has the same position {}", row.seq)));
                continue;
            }
            by_id.insert(&row.id, (row, file, *span));
            by_seq.insert((&row.task, row.seq), &row.id);
        }
    }
    if !diags.is_empty() {
        return Err(StoreError::Findings(diags));
    }
    Ok(by_seq.values().filter_map(|id| by_id.get(id).map(|(row, _, _)| (*row).clone())).collect())
}

fn conflict(file: &Arc<SourceFile>, span: Span, id: &str, label: &str) -> Diag {
    Diag::new(&codes::CONFLICTING_ROWS, file, span, format!("row `{id}` conflicts with a row read before"), label)
        .with_help("merge the shards of one run: the same domain, families and options in every shard")
}
