//! Output files: the one rule every command that writes files follows (docs/reference/cli.md,
//! "Outputs"), atomic whole-file writes, and the lock of a file a run appends to.
//!
//! ```text
//!  -o FILE       ─► check_file (a directory: E0901; exists: E0902 unless --force/--resume)
//!                   ─► write_atomically (temp file + rename in the same folder)
//!                   └─► lock::Locked (appended files: E0905 while another run holds it)
//!  --out-dir DIR ─► prepare_dir (a file there: E0903; created if missing) ─► write_atomically each
//! ```
//!
//! Commands check their outputs before they compute anything, so a usage error costs nothing
//! and leaves every file as it was; the CLI only maps [`OutputError`] to its message and status.

pub mod codes;
pub mod lock;

use std::fmt;
use std::fs;
use std::io::{self, Write};
use std::path::{Path, PathBuf};

use crate::diag::Code;

/// What a command does with an output file that already exists.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Existing {
    /// Refuse (the default): work already done is never thrown away by accident.
    Refuse,
    /// Keep what it holds and continue it (`--resume`, for files a run appends to).
    Resume,
    /// Replace it (`--force`).
    Overwrite,
}

/// Why an output cannot be written. Every variant but [`OutputError::Io`] is a usage error with
/// a registered code; all of them exit with status 2.
#[derive(Debug)]
pub enum OutputError {
    /// `-o FILE` names a directory (with or without `--force`).
    IsDirectory { path: PathBuf },
    /// The file exists; `resumable` says whether the command also takes `--resume`.
    Exists { path: PathBuf, resumable: bool },
    /// `--out-dir DIR` names something that is not a directory.
    NotADirectory { path: PathBuf },
    /// `-o FILE` given to a command that writes several files: `what` says which.
    SeveralFiles { path: PathBuf, what: String },
    /// Another run holds the file's lock; `holder` describes it when it could be read.
    InUse { path: PathBuf, holder: Option<lock::Holder> },
    /// Creating, reading or writing failed.
    Io { path: PathBuf, reason: String },
    /// The `--out-dir` folder cannot be created.
    CreateDir { path: PathBuf, reason: String },
}

impl OutputError {
    /// The registered code (none for a plain IO error).
    pub fn code(&self) -> Option<&'static Code> {
        match self {
            OutputError::IsDirectory { .. } => Some(&codes::IS_DIRECTORY),
            OutputError::Exists { .. } => Some(&codes::EXISTS),
            OutputError::NotADirectory { .. } => Some(&codes::NOT_A_DIRECTORY),
            OutputError::SeveralFiles { .. } => Some(&codes::SEVERAL_FILES),
            OutputError::InUse { .. } => Some(&codes::IN_USE),
            OutputError::Io { .. } | OutputError::CreateDir { .. } => None,
        }
    }

    /// The help line: what to do instead.
    pub fn help(&self) -> Option<String> {
        Some(match self {
            OutputError::IsDirectory { path } => format!(
                "`-o` names a file, such as `{}`; `--force` replaces files, never directories",
                path.join("out").display()
            ),
            OutputError::Exists { resumable: true, .. } => {
                "pass `--resume` to keep its rows and compute the missing ones, or `--force` to start it again".into()
            }
            OutputError::Exists { resumable: false, .. } => "pass `--force` to replace it".into(),
            OutputError::NotADirectory { .. } => "`--out-dir` names a folder (created if missing)".into(),
            OutputError::SeveralFiles { path, .. } => {
                format!("name the folder to write them into with `--out-dir {}`", path.display())
            }
            OutputError::InUse { .. } => {
                "wait for that run to finish (or stop it: `--resume` continues its file), or write to another file"
                    .into()
            }
            OutputError::Io { .. } | OutputError::CreateDir { .. } => return None,
        })
    }
}

impl fmt::Display for OutputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            OutputError::IsDirectory { path } => write!(f, "`{}` is a directory, not a file", path.display()),
            OutputError::Exists { path, .. } => write!(f, "`{}` already exists", path.display()),
            OutputError::NotADirectory { path } => write!(f, "`{}` exists and is not a directory", path.display()),
            OutputError::SeveralFiles { what, .. } => write!(f, "{what}, but `-o` names one file"),
            OutputError::InUse { path, holder: Some(holder) } => {
                write!(f, "`{}` is being written by another run: {holder}", path.display())
            }
            OutputError::InUse { path, holder: None } => {
                write!(f, "`{}` is being written by another process", path.display())
            }
            OutputError::Io { path, reason } => write!(f, "cannot write `{}`: {reason}", path.display()),
            OutputError::CreateDir { path, reason } => write!(f, "cannot create `{}`: {reason}", path.display()),
        }
    }
}

impl std::error::Error for OutputError {}

pub(crate) fn io_error(path: &Path) -> impl Fn(io::Error) -> OutputError + '_ {
    move |error| OutputError::Io { path: path.to_path_buf(), reason: describe(&error) }
}

/// An IO error as a lowercase reason without the OS error number.
pub fn describe(err: &io::Error) -> String {
    let text = err.to_string();
    let text = match text.find(" (os error") {
        Some(at) => text.get(..at).unwrap_or(&text).to_string(),
        None => text,
    };
    let mut chars = text.chars();
    match chars.next() {
        Some(first) => first.to_lowercase().chain(chars).collect(),
        None => text,
    }
}

/// Checks `-o FILE` before anything is computed: a directory is refused whatever `existing`
/// says, and an existing file unless `existing` allows it. `resumable` says whether the command
/// takes `--resume` (for the help line).
///
/// A file another run holds the lock of ([`lock`]) is refused whatever `existing` says: the
/// run would lose what it appends after the file is replaced.
pub fn check_file(path: &Path, existing: Existing, resumable: bool) -> Result<(), OutputError> {
    match fs::metadata(path) {
        Ok(meta) if meta.is_dir() => Err(OutputError::IsDirectory { path: path.to_path_buf() }),
        Ok(_) => match lock::in_use(path) {
            Some(in_use) => Err(in_use),
            None if existing == Existing::Refuse => Err(OutputError::Exists { path: path.to_path_buf(), resumable }),
            None => Ok(()),
        },
        Err(_) => Ok(()),
    }
}

/// Checks `--out-dir DIR` before anything is computed: something other than a folder there is
/// refused; a missing folder is fine ([`prepare_dir`] creates it).
pub fn check_dir(path: &Path) -> Result<(), OutputError> {
    match fs::metadata(path) {
        Ok(meta) if !meta.is_dir() => Err(OutputError::NotADirectory { path: path.to_path_buf() }),
        _ => Ok(()),
    }
}

/// Checks `--out-dir DIR` and creates it (and its parents) if missing, once there is something
/// to write into it.
pub fn prepare_dir(path: &Path) -> Result<(), OutputError> {
    check_dir(path)?;
    fs::create_dir_all(path)
        .map_err(|error| OutputError::CreateDir { path: path.to_path_buf(), reason: describe(&error) })
}

/// Creates the missing parent folders of an output file.
pub fn create_parent(path: &Path) -> Result<(), OutputError> {
    match path.parent().filter(|p| !p.as_os_str().is_empty()) {
        Some(parent) => fs::create_dir_all(parent).map_err(io_error(parent)),
        None => Ok(()),
    }
}

/// Writes `contents` to `path` atomically: a temporary file in the same directory is written,
/// flushed to disk and renamed over `path`, so readers see the old or the new file, never a
/// partial one. The original file's permissions are kept.
pub fn write_atomically(path: &Path, contents: &[u8]) -> Result<(), OutputError> {
    write_atomically_with(path, |out| out.write_all(contents))
}

/// [`write_atomically`] for contents too large to hold in memory at once: `write` streams them
/// into the temporary file (buffered), which replaces `path` only when all of it is written.
pub fn write_atomically_with(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> io::Result<()>,
) -> Result<(), OutputError> {
    let dir = match path.parent() {
        Some(parent) if !parent.as_os_str().is_empty() => parent.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = path.file_name().map_or_else(|| "out".into(), |name| name.to_string_lossy().into_owned());
    let tmp = dir.join(format!(".{name}.irsc-tmp-{}", std::process::id()));
    let result = (|| {
        let mut out = io::BufWriter::new(fs::File::create(&tmp)?);
        write(&mut out)?;
        let out = out.into_inner().map_err(io::IntoInnerError::into_error)?;
        if let Ok(meta) = fs::metadata(path) {
            out.set_permissions(meta.permissions())?;
        }
        out.sync_all()?;
        drop(out);
        fs::rename(&tmp, path)?;
        // Persisting the rename needs the directory flushed too; not every platform can open a
        // directory for that, and the file itself is already safe, so failure is ignored.
        if let Ok(dir_handle) = fs::File::open(&dir) {
            let _ = dir_handle.sync_all();
        }
        Ok(())
    })();
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    result.map_err(io_error(path))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("irs-output-{name}-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn a_file_output_is_never_a_directory_and_replaced_only_when_allowed() {
        let dir = scratch("file");
        for existing in [Existing::Refuse, Existing::Resume, Existing::Overwrite] {
            let error = check_file(&dir, existing, true).unwrap_err();
            assert!(matches!(error, OutputError::IsDirectory { .. }), "{existing:?}: {error}");
            assert_eq!(error.code().unwrap().code, "E0901");
            assert!(error.help().unwrap().contains("never directories"));
        }
        let file = dir.join("a.txt");
        for existing in [Existing::Refuse, Existing::Resume, Existing::Overwrite] {
            check_file(&file, existing, false).unwrap();
        }
        fs::write(&file, "x").unwrap();
        let error = check_file(&file, Existing::Refuse, false).unwrap_err();
        assert_eq!(error.code().unwrap().code, "E0902");
        assert_eq!(error.help().unwrap(), "pass `--force` to replace it");
        assert!(check_file(&file, Existing::Refuse, true).unwrap_err().help().unwrap().contains("--resume"));
        check_file(&file, Existing::Overwrite, false).unwrap();
        check_file(&file, Existing::Resume, true).unwrap();
        assert_eq!(fs::read_to_string(&file).unwrap(), "x", "checking touches nothing");
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn an_output_folder_is_created_and_never_a_file() {
        let dir = scratch("dir");
        prepare_dir(&dir.join("a/b")).unwrap();
        assert!(dir.join("a/b").is_dir());
        prepare_dir(&dir.join("a/b")).unwrap();
        fs::write(dir.join("f"), "keep").unwrap();
        check_dir(&dir.join("new")).unwrap();
        assert!(!dir.join("new").exists(), "checking creates nothing");
        assert_eq!(check_dir(&dir.join("f")).unwrap_err().code().unwrap().code, "E0903");
        let error = prepare_dir(&dir.join("f")).unwrap_err();
        assert_eq!(error.code().unwrap().code, "E0903");
        assert_eq!(fs::read_to_string(dir.join("f")).unwrap(), "keep");
        let error = prepare_dir(&dir.join("f/sub")).unwrap_err();
        assert!(matches!(error, OutputError::CreateDir { .. }), "{error}");
        assert!(error.to_string().starts_with(&format!("cannot create `{}`", dir.join("f/sub").display())));
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn atomic_writes_replace_the_file_and_leave_nothing_else() {
        let dir = scratch("atomic");
        let path = dir.join("a.txt");
        fs::write(&path, "old").unwrap();
        write_atomically(&path, b"new").unwrap();
        assert_eq!(fs::read_to_string(&path).unwrap(), "new");
        // A writer that fails leaves the old file and no temporary file.
        let failed = write_atomically_with(&path, |out| {
            out.write_all(b"half")?;
            Err(io::Error::other("disk full"))
        });
        assert!(matches!(failed, Err(OutputError::Io { .. })));
        assert_eq!(fs::read_to_string(&path).unwrap(), "new");
        let entries: Vec<_> = fs::read_dir(&dir).unwrap().map(|entry| entry.unwrap().file_name()).collect();
        assert_eq!(entries, ["a.txt"]);
        fs::remove_dir_all(&dir).unwrap();
    }
}
