//! The pipeline driver shared by the CLI and the tests: load files, group them by domain, parse,
//! lower and check. No terminal IO here; the CLI prints.
//!
//! ```text
//!  paths ─► load (walk, read, UTF-8) ─► parse ─► resolve domains ─► lower::Unit per domain
//!                                                                   └─► check::check_unit ─► Report
//! ```
//!
//! A problem or rule file names its domain in its header (`rules starter for serving`). The
//! domain is looked up in this order: the file given with `--domain`; a loaded `.irsd` file
//! declaring that name; a `.irsd` file in the same folder; `domains/*/*.irsd` below each
//! ancestor of the file's folder and below the current directory. A domain that was not an input is
//! checked with the problems in its folder as context: their errors are reported, their warnings
//! are not (see docs/reference/cli.md). Problems that stop a file from
//! being checked (unknown domain, invalid UTF-8) are diagnostics; only IO failures are errors.

pub mod codes;
pub mod embedded;
mod load;
mod resolve;
pub mod task;

use std::path::PathBuf;
use std::sync::Arc;

use crate::diag::Diag;
use crate::kg::KnowledgeGraph;
use crate::source::{FileKind, SourceFile};

pub use load::{load, parse, write_atomically, write_atomically_with, MAX_FILE_BYTES};

/// A failure that stops the driver: the CLI reports it with its code and help line and exits
/// with status 2. The message is one line; [`Error::code`] and [`Error::help`] give the rest.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A path could not be read (missing file, permission denied, ...).
    #[error("cannot read `{path}`: {reason}")]
    Read { path: String, reason: String },
    /// A file could not be written.
    #[error("cannot write `{path}`: {reason}")]
    Write { path: String, reason: String },
    /// A file given explicitly has an extension irs does not know.
    #[error("`{path}` is not a domain, problem or rule file (expected `.irsd`, `.irsp`, `.irs` or `.pddl`)")]
    NotSource { path: String },
    /// A directory where a file is expected (a command's DOMAIN or PROBLEM, `--domain`).
    #[error("`{path}` is a directory, not a file")]
    NotAFile { path: String },
    /// The domain and problem arguments in the wrong order.
    #[error("`{domain}` is a problem file and `{problem}` a domain file")]
    Swapped { domain: String, problem: String },
    /// Arguments that are not a valid call (a problem without members, a second file that is
    /// not a problem, ...).
    #[error("{message}")]
    Usage { message: String, help: Option<String> },
}

impl Error {
    /// A usage error with an optional help line.
    pub fn usage(message: impl Into<String>, help: Option<&str>) -> Error {
        Error::Usage { message: message.into(), help: help.map(str::to_owned) }
    }

    /// The registered code of the failure.
    pub fn code(&self) -> &'static crate::diag::Code {
        match self {
            Error::Read { .. } => &codes::CANNOT_READ,
            Error::Write { .. } => &codes::CANNOT_WRITE,
            Error::NotSource { .. } => &codes::NOT_A_SOURCE,
            Error::NotAFile { .. } => &codes::NOT_A_FILE,
            Error::Swapped { .. } => &codes::ARGUMENTS_SWAPPED,
            Error::Usage { .. } => &codes::USAGE,
        }
    }

    /// What to do about it, when there is something to say.
    pub fn help(&self) -> Option<String> {
        match self {
            Error::Read { .. } | Error::Write { .. } => None,
            Error::NotSource { .. } => {
                Some("PDDL files are read by their `.pddl` extension; other files cannot be checked".into())
            }
            Error::NotAFile { path } => Some(format!("name the file itself, for example `{path}/domain.irsd`")),
            Error::Swapped { domain, problem } => {
                Some(format!("the domain comes first, then the problem: `{problem} {domain}`"))
            }
            Error::Usage { help, .. } => help.clone(),
        }
    }
}

/// One source file to work on.
#[derive(Clone, Debug)]
pub struct Input {
    pub file: Arc<SourceFile>,
    pub kind: FileKind,
    /// Where the file lives on disk; `None` for embedded files.
    pub disk: Option<PathBuf>,
}

/// The files read from the given paths, plus the diagnostics of files that were skipped.
#[derive(Debug, Default)]
pub struct Loaded {
    pub inputs: Vec<Input>,
    /// Diagnostics of files that could not be used (for example invalid UTF-8).
    pub diags: Vec<Diag>,
    /// Display paths of every file read, including skipped ones, in load order.
    pub paths: Vec<String>,
    /// Display paths of the folders given that hold no source file.
    pub empty_dirs: Vec<String>,
}

/// How `check` finds domains.
#[derive(Clone, Debug, Default)]
pub struct Options {
    /// `--domain PATH`: the domain every problem and rule file is checked against.
    pub domain: Option<PathBuf>,
    /// The directory whose `domains/*/*.irsd` files are searched last (normally the current
    /// directory); `None` skips that step.
    pub cwd: Option<PathBuf>,
}

/// The result of checking: every diagnostic and one knowledge graph per domain.
#[derive(Debug, Default)]
pub struct Report {
    /// Display paths of every file read (inputs, then domains found by lookup).
    pub files: Vec<String>,
    /// Every diagnostic, sorted and deduplicated.
    pub diags: Vec<Diag>,
    /// One entry per checked domain, sorted by domain name.
    pub units: Vec<UnitReport>,
}

/// One checked domain with its problems and rule files.
#[derive(Debug)]
pub struct UnitReport {
    /// The domain's name.
    pub domain: String,
    /// Display paths of the unit's files: the domain first, then problems, then rule files.
    pub files: Vec<String>,
    /// The unit's graph, without members ([`crate::kg::build::member`] adds one).
    pub kg: KnowledgeGraph,
    /// The unit's problems, with the members the check built.
    pub problems: Vec<crate::lower::ProblemInfo>,
    /// How much of each family the check covered (see [`crate::check::MEMBER_LIMIT`]).
    pub families: Vec<crate::check::FamilyCheck>,
}

impl Report {
    /// The number of error diagnostics.
    pub fn errors(&self) -> usize {
        self.diags.iter().filter(|diag| diag.is_error()).count()
    }

    /// The number of warning diagnostics.
    pub fn warnings(&self) -> usize {
        self.diags.len() - self.errors()
    }

    /// One note per family larger than [`crate::check::MEMBER_LIMIT`], saying how many of its
    /// members were checked: ``note: checked the first 10000 of the 1000000 members of problem `big` ``.
    pub fn notes(&self) -> Vec<String> {
        self.units
            .iter()
            .flat_map(|unit| &unit.families)
            .filter(|family| family.is_partial())
            .map(|family| {
                format!(
                    "note: checked the first {} of the {} members of problem `{}`",
                    family.checked, family.members, family.problem
                )
            })
            .collect()
    }

    /// The final line of `irsc check`, e.g. `checked 9 files: 0 errors, 0 warnings`.
    pub fn summary_line(&self) -> String {
        format!(
            "checked {}: {}, {}",
            plural(self.files.len(), "file"),
            plural(self.errors(), "error"),
            plural(self.warnings(), "warning")
        )
    }
}

pub use crate::diag::plural;

/// Loads `paths` and checks them.
pub fn check_paths(paths: &[PathBuf], options: &Options) -> Result<Report, Error> {
    let loaded = load(paths)?;
    check(loaded, options)
}

/// Checks the bundled domains, problems and rule files embedded in the binary.
pub fn check_embedded(options: &Options) -> Result<Report, Error> {
    check(embedded::loaded(), options)
}

/// Parses the loaded files, groups them by domain, lowers and checks every unit.
pub fn check(loaded: Loaded, options: &Options) -> Result<Report, Error> {
    let Loaded { inputs, mut diags, mut paths, empty_dirs } = loaded;
    // A folder with nothing to check would otherwise pass as checked.
    for dir in empty_dirs {
        let file = SourceFile::new(dir.clone(), "");
        diags.push(
            Diag::new(
                &codes::NO_FILES,
                &file,
                crate::source::Span::new(0, 0),
                format!("no files to check in `{dir}`"),
                "this folder",
            )
            .with_help("a folder is searched for `.irsd`, `.irsp` and `.irs` files; name `.pddl` files one by one"),
        );
    }
    let grouped = resolve::group(inputs, options)?;
    let grouped_context = grouped.context;
    diags.extend(grouped.diags);
    for path in grouped.discovered {
        if !paths.contains(&path) {
            paths.push(path);
        }
    }
    // A rule file whose rules all failed to parse has no rule left, but `empty-rule-file` would
    // only restate its syntax errors: files with errors so far get no such warning.
    let broken: std::collections::BTreeSet<String> =
        diags.iter().filter(|d| d.is_error()).map(|d| d.file.path.clone()).collect();
    let mut units = Vec::new();
    for (name, unit) in grouped.units {
        let mut files: Vec<String> = Vec::new();
        files.extend(unit.domain.iter().map(|(file, _)| file.path.clone()));
        files.extend(unit.problems.iter().map(|(file, _)| file.path.clone()));
        files.extend(unit.rules.iter().map(|(file, _)| file.path.clone()));
        let crate::check::Checked { lowered, kg, diags: unit_diags, families } = crate::check::check(&unit);
        // Files read as context were not asked about: their errors matter (the check of the
        // asked-for files depends on them), their warnings would only be noise.
        let mut unit_diags = unit_diags;
        unit_diags.retain(|diag| {
            diag.is_error()
                || !(grouped_context.contains(&diag.file.path)
                    || (std::ptr::eq(diag.code, &crate::lower::codes::EMPTY_RULE_FILE)
                        && broken.contains(&diag.file.path)))
        });
        // The smaller list moves into the larger one (they are sorted below): a unit of a
        // million diagnostics is not copied into a second, growing vector.
        if unit_diags.len() > diags.len() {
            std::mem::swap(&mut diags, &mut unit_diags);
        }
        diags.append(&mut unit_diags);
        units.push(UnitReport { domain: name, files, kg, problems: lowered.problems, families });
    }
    crate::diag::sort_and_dedup(&mut diags);
    Ok(Report { files: paths, diags, units })
}
