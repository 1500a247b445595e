//! The lock of an output file a run appends to (`irsc cpg -o FILE`): an exclusive advisory lock
//! on the file itself, and a sidecar naming the run that holds it.
//!
//! The lock is `std::fs::File::try_lock` (`flock` on Unix, `LockFileEx` on Windows; stable since
//! Rust 1.89, so no crate is needed). It is taken on the output's own inode, not on a lock file
//! beside it, so two spellings of one path, a symbolic link or a hard link to it all meet at
//! the same lock. The operating system releases it when the process ends, however it ends, so a
//! killed run never blocks the next one; the sidecar it leaves behind (`.NAME.irsc-lock`) is
//! only read to name a holder while the lock is actually held, and is overwritten by the next
//! holder.

use std::fmt;
use std::fs::{self, File, OpenOptions};
use std::io;
use std::path::{Path, PathBuf};
use std::time::{SystemTime, UNIX_EPOCH};

use serde::{Deserialize, Serialize};

use crate::output::{io_error, write_atomically, OutputError};

/// The run that holds a lock, as its sidecar records it.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Holder {
    pub pid: u32,
    /// The holder's command line, arguments joined by spaces.
    pub command: String,
    /// When it took the lock, in seconds since 1970-01-01 UTC.
    pub started: u64,
}

impl Holder {
    /// This process.
    fn this_process() -> Holder {
        let command: Vec<String> = std::env::args().collect();
        let started = SystemTime::now().duration_since(UNIX_EPOCH).map_or(0, |d| d.as_secs());
        Holder { pid: std::process::id(), command: command.join(" "), started }
    }
}

impl fmt::Display for Holder {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "process {} (`{}`), started {}", self.pid, self.command, utc(self.started))
    }
}

/// `2026-12-16 17:40:03 UTC` for seconds since the epoch (the civil calendar from days, after
/// Howard Hinnant's `civil_from_days`; a date library for one line of a message is not worth it).
fn utc(seconds: u64) -> String {
    let days = seconds / 86_400;
    let rest = seconds % 86_400;
    let z = days as i64 + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1_460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!("{year:04}-{month:02}-{day:02} {:02}:{:02}:{:02} UTC", rest / 3_600, rest % 3_600 / 60, rest % 60)
}

/// An output file opened for appending and locked by this process until it is dropped.
#[derive(Debug)]
pub struct Locked {
    /// Opened for reading and appending.
    pub file: File,
    /// Whether opening it created it (it did not exist before).
    pub created: bool,
    path: PathBuf,
    sidecar: PathBuf,
}

/// How often opening and locking is tried when the file is replaced or removed in between.
const ATTEMPTS: usize = 3;

impl Locked {
    /// Opens `path` (creating it if missing) and locks it; another holder is refused at once
    /// with [`OutputError::InUse`], never waited for.
    pub fn acquire(path: &Path) -> Result<Locked, OutputError> {
        for _ in 0..ATTEMPTS {
            let (file, created) = match OpenOptions::new().read(true).append(true).create_new(true).open(path) {
                Ok(file) => (file, true),
                Err(error) if error.kind() == io::ErrorKind::AlreadyExists => {
                    (OpenOptions::new().read(true).append(true).open(path).map_err(io_error(path))?, false)
                }
                Err(error) => return Err(io_error(path)(error)),
            };
            let sidecar = sidecar(path);
            match file.try_lock() {
                Ok(()) => {}
                Err(fs::TryLockError::WouldBlock) => {
                    return Err(OutputError::InUse { path: path.to_path_buf(), holder: holder(path) })
                }
                Err(fs::TryLockError::Error(error)) => return Err(io_error(path)(error)),
            }
            // A holder that removed the file (a run that wrote nothing) released its lock after
            // we opened it: this lock is on a file nobody will find, so open the path again.
            if !same_file(&file, path) {
                continue;
            }
            let record = serde_json::to_vec(&Holder::this_process())
                .map_err(|error| OutputError::Io { path: sidecar.clone(), reason: error.to_string() })?;
            write_atomically(&sidecar, &record)?;
            return Ok(Locked { file, created, path: path.to_path_buf(), sidecar });
        }
        Err(OutputError::Io { path: path.to_path_buf(), reason: "it was replaced while it was being locked".into() })
    }

    /// Removes the file (still locked, so no other run can have started on it) and releases the
    /// lock: for a run that created the file and fails before writing anything to it.
    pub fn remove(self) -> Result<(), OutputError> {
        fs::remove_file(&self.path).map_err(io_error(&self.path))
    }
}

impl Drop for Locked {
    /// The sidecar goes first, while the lock is still held: a run that takes the lock next
    /// writes its own only after this.
    fn drop(&mut self) {
        let _ = fs::remove_file(&self.sidecar);
    }
}

/// [`OutputError::InUse`] if another run holds the lock of the file at `path`: whole-file
/// writers check this too, since replacing a file a run is appending to would lose its rows.
pub fn in_use(path: &Path) -> Option<OutputError> {
    let file = File::open(path).ok()?;
    match file.try_lock_shared() {
        Err(fs::TryLockError::WouldBlock) => {
            Some(OutputError::InUse { path: path.to_path_buf(), holder: holder(path) })
        }
        _ => None,
    }
}

/// The holder its sidecar names, if it can be read.
fn holder(path: &Path) -> Option<Holder> {
    fs::read(sidecar(path)).ok().and_then(|bytes| serde_json::from_slice(&bytes).ok())
}

/// `.NAME.irsc-lock` beside the file the path leads to (through symbolic links).
fn sidecar(path: &Path) -> PathBuf {
    let real = fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf());
    let name = real.file_name().map_or_else(|| "out".into(), |name| name.to_string_lossy().into_owned());
    real.with_file_name(format!(".{name}.irsc-lock"))
}

/// Whether `path` still leads to the open `file`.
#[cfg(unix)]
fn same_file(file: &File, path: &Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    match (file.metadata(), fs::metadata(path)) {
        (Ok(open), Ok(named)) => open.dev() == named.dev() && open.ino() == named.ino(),
        _ => false,
    }
}

/// Elsewhere a file that is open cannot be removed or replaced, so the path still leads to it.
#[cfg(not(unix))]
fn same_file(_file: &File, path: &Path) -> bool {
    path.exists()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_second_holder_is_refused_with_the_first_named_until_it_lets_go() {
        let dir = std::env::temp_dir().join(format!("irs-lock-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        let path = dir.join("d.jsonl");
        let first = Locked::acquire(&path).unwrap();
        assert!(first.created);
        // Locks are per open file, so a second open in this process conflicts as another
        // process's would.
        let error = Locked::acquire(&path).unwrap_err();
        let OutputError::InUse { holder: Some(holder), .. } = &error else { panic!("a second lock: {error:?}") };
        assert_eq!(holder.pid, std::process::id());
        assert_eq!(error.code().unwrap().code, "E0905");
        assert!(error.to_string().contains(&format!("process {} (`", std::process::id())), "{error}");
        assert!(dir.join(".d.jsonl.irsc-lock").exists());
        assert!(matches!(in_use(&path), Some(OutputError::InUse { holder: Some(_), .. })));
        drop(first);
        assert!(in_use(&path).is_none());
        assert!(!dir.join(".d.jsonl.irsc-lock").exists(), "the sidecar goes with the lock");
        let second = Locked::acquire(&path).unwrap();
        assert!(!second.created);
        second.remove().unwrap();
        assert!(!path.exists());
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn times_are_shown_as_utc_dates() {
        assert_eq!(utc(0), "1970-01-01 00:00:00 UTC");
        assert_eq!(utc(951_782_400), "2000-02-29 00:00:00 UTC");
        assert_eq!(utc(1_797_442_803), "2026-12-16 17:40:03 UTC");
    }
}
