//! Reading files from disk: walking directories, decoding UTF-8, telling PDDL domains from
//! problems, parsing an input with the right reader, writing files atomically.

use std::collections::BTreeSet;
use std::fs;
use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::diag::Diag;
use crate::driver::{codes, Error, Input, Loaded};
use crate::source::{FileKind, SourceFile, Span};
use crate::syntax::{self, ast, Parsed};

/// Reads every file `paths` name: files as given, directories walked recursively in sorted order
/// picking `*.irsd`, `*.irsp` and `*.irs`. A file named twice is read once. A `.pddl` file is
/// read only when named explicitly (a folder of IPC benchmarks is not a unit to check); whether
/// it is a domain or a problem is read from its `(define (domain ...` / `(define (problem ...`.
pub fn load(paths: &[PathBuf]) -> Result<Loaded, Error> {
    // `None`: a PDDL file, whose kind is known once it is read.
    let mut found: Vec<(PathBuf, Option<FileKind>)> = Vec::new();
    let mut empty_dirs = Vec::new();
    for path in paths {
        let meta = fs::metadata(path).map_err(|err| read_error(path, &err))?;
        if meta.is_dir() {
            let mut in_dir = Vec::new();
            walk(path, &mut in_dir)?;
            if in_dir.is_empty() {
                empty_dirs.push(display(path));
            }
            // Paths compare component by component, so this is the order of a sorted tree listing.
            in_dir.sort();
            found.extend(in_dir.into_iter().map(|(path, kind)| (path, Some(kind))));
        } else if crate::pddl::is_pddl_path(&path.to_string_lossy()) {
            found.push((path.clone(), None));
        } else {
            let kind = kind_of(path).ok_or_else(|| Error::NotSource { path: display(path) })?;
            found.push((path.clone(), Some(kind)));
        }
    }
    let mut seen = BTreeSet::new();
    let mut loaded = Loaded { empty_dirs, ..Loaded::default() };
    for (path, kind) in found {
        if !seen.insert(canonical(&path)) {
            continue;
        }
        loaded.paths.push(display(&path));
        match read_source(&path)? {
            Ok(file) => {
                let kind = kind.unwrap_or_else(|| pddl_kind(&file.text));
                loaded.inputs.push(Input { file, kind, disk: Some(path) });
            }
            Err(diag) => loaded.diags.push(*diag),
        }
    }
    Ok(loaded)
}

/// Reads the files of one task: its DOMAIN and PROBLEM (each must be a file, not a
/// directory) and its rule files. A problem file given as DOMAIN with a domain file as PROBLEM
/// is a usage error that says so, rather than a task read the other way round.
pub fn load_task_files(domain: &Path, problem: &Path, rules: &[PathBuf]) -> Result<Loaded, Error> {
    for path in [domain, problem] {
        if fs::metadata(path).is_ok_and(|meta| meta.is_dir()) {
            return Err(Error::NotAFile { path: display(path) });
        }
    }
    let mut paths = vec![domain.to_path_buf(), problem.to_path_buf()];
    paths.extend(rules.iter().cloned());
    let loaded = load(&paths)?;
    let kinds: Vec<FileKind> = loaded.inputs.iter().take(2).map(|input| input.kind).collect();
    if kinds == [FileKind::Problem, FileKind::Domain] {
        return Err(Error::Swapped { domain: display(domain), problem: display(problem) });
    }
    Ok(loaded)
}

/// Parses an input with the reader its path calls for: the PDDL reader for `.pddl` files (as a
/// domain or a problem, by [`Input::kind`]), the parser of our languages otherwise. Every
/// command that takes files parses them through here.
pub fn parse(input: &Input) -> Parsed<ast::AnyFile> {
    parse_file(&input.file, input.kind)
}

/// [`parse`] for a file and kind that are not an [`Input`].
pub(crate) fn parse_file(file: &Arc<SourceFile>, kind: FileKind) -> Parsed<ast::AnyFile> {
    if !crate::pddl::is_pddl_path(&file.path) {
        return syntax::parse(file, kind);
    }
    match kind {
        FileKind::Problem => {
            let Parsed { ast, diags } = crate::pddl::parse_problem(file);
            Parsed { ast: ast.map(ast::AnyFile::Problem), diags }
        }
        // A PDDL file is a domain or a problem; anything else is read as a domain, so that the
        // reader reports what is wrong with its `define`.
        FileKind::Domain | FileKind::Rules => {
            let Parsed { ast, diags } = crate::pddl::parse_domain(file);
            Parsed { ast: ast.map(ast::AnyFile::Domain), diags }
        }
    }
}

/// Whether PDDL text defines a problem (`(define (problem NAME) ...)`) or, failing that, a
/// domain. Only the first four tokens are looked at, skipping whitespace and `;` comments.
pub(crate) fn pddl_kind(text: &str) -> FileKind {
    let mut tokens: Vec<String> = Vec::new();
    let mut rest = text;
    while tokens.len() < 4 {
        rest = rest.trim_start();
        if rest.starts_with(';') {
            rest = rest.find('\n').and_then(|at| rest.get(at..)).unwrap_or_default();
            continue;
        }
        let mut chars = rest.chars();
        let Some(first) = chars.next() else { break };
        let len = if first == '(' || first == ')' {
            1
        } else {
            rest.find(|c: char| c.is_whitespace() || c == '(' || c == ')' || c == ';').unwrap_or(rest.len())
        };
        tokens.push(rest.get(..len).unwrap_or_default().to_ascii_lowercase());
        rest = rest.get(len..).unwrap_or_default();
    }
    match tokens.as_slice() {
        [open, define, inner, kind] if open == "(" && define == "define" && inner == "(" && kind == "problem" => {
            FileKind::Problem
        }
        _ => FileKind::Domain,
    }
}

/// The most bytes of one file irsc reads (20 MiB): a larger file gets `file-too-large` and is
/// skipped. The cost of every later stage is bounded in the input's size, so this bounds it.
pub const MAX_FILE_BYTES: usize = 20 * 1024 * 1024;

/// Reads one file: its text, or an `invalid-utf8` or `file-too-large` diagnostic. At most
/// [`MAX_FILE_BYTES`] + 1 bytes are read, so a link to `/dev/zero` or a huge log file costs
/// nothing beyond that; a directory is a usage error.
pub(crate) fn read_source(path: &Path) -> Result<Result<Arc<SourceFile>, Box<Diag>>, Error> {
    if fs::metadata(path).is_ok_and(|meta| meta.is_dir()) {
        return Err(Error::NotAFile { path: display(path) });
    }
    let file = fs::File::open(path).map_err(|err| read_error(path, &err))?;
    // Sized from the metadata (at most the limit): one allocation instead of doubling.
    let size = file.metadata().map_or(0, |meta| meta.len()).min(MAX_FILE_BYTES as u64 + 1);
    let mut bytes = Vec::with_capacity(usize::try_from(size).unwrap_or(0) + 1);
    file.take(MAX_FILE_BYTES as u64 + 1).read_to_end(&mut bytes).map_err(|err| read_error(path, &err))?;
    if bytes.len() > MAX_FILE_BYTES {
        let file = SourceFile::new(display(path), "");
        return Ok(Err(Box::new(
            Diag::new(
                &codes::FILE_TOO_LARGE,
                &file,
                Span::new(0, 0),
                format!("file is larger than the {} MiB irsc reads", MAX_FILE_BYTES / (1024 * 1024)),
                "the file starts here",
            )
            .with_help("split it into several files; the file is skipped"),
        )));
    }
    Ok(decode(display(path), bytes))
}

/// Decodes bytes as UTF-8. On failure the diagnostic points at the first invalid sequence in a
/// lossy copy of the text: the bytes before it are unchanged, so the offset is the file's.
///
/// A lone carriage return (old Mac line endings) is read as a line break, as editors read it:
/// every stage after this one breaks lines at `\n` only, and a file of lone-CR lines would
/// otherwise be one comment line, read as an empty file. It is replaced by `\n` in place (one
/// byte for one), so every offset stays the file's; `\r\n` is left alone.
pub(crate) fn decode(path: String, mut bytes: Vec<u8>) -> Result<Arc<SourceFile>, Box<Diag>> {
    let mut at = if bytes.contains(&b'\r') { 0 } else { bytes.len() };
    while let Some(offset) = bytes.get(at..).and_then(|rest| rest.iter().position(|b| *b == b'\r')) {
        let index = at + offset;
        if bytes.get(index + 1) != Some(&b'\n') {
            if let Some(byte) = bytes.get_mut(index) {
                *byte = b'\n';
            }
        }
        at = index + 1;
    }
    match String::from_utf8(bytes) {
        Ok(text) => Ok(SourceFile::new(path, text)),
        Err(err) => {
            let offset = err.utf8_error().valid_up_to();
            let text = String::from_utf8_lossy(err.as_bytes()).into_owned();
            let file = SourceFile::new(path, text);
            // The replacement character U+FFFD is three bytes long in the lossy copy.
            let span = Span::new(offset, offset + '\u{fffd}'.len_utf8());
            Err(Box::new(
                Diag::new(
                    &codes::INVALID_UTF8,
                    &file,
                    span,
                    format!("file is not valid UTF-8 (first invalid byte at offset {offset})"),
                    "invalid byte sequence",
                )
                .with_help("save the file as UTF-8 text; the file is skipped"),
            ))
        }
    }
}

/// Writes `contents` to `path` atomically (see [`crate::output::write_atomically`]).
pub fn write_atomically(path: &Path, contents: &[u8]) -> Result<(), Error> {
    write_atomically_with(path, |out| out.write_all(contents))
}

/// [`write_atomically`] for contents too large to hold in memory at once (see
/// [`crate::output::write_atomically_with`]).
pub fn write_atomically_with(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<(), Error> {
    crate::output::write_atomically_with(path, write).map_err(|error| match error {
        crate::output::OutputError::Io { reason, .. } => Error::Write { path: display(path), reason },
        other => Error::Write { path: display(path), reason: other.to_string() },
    })
}

/// The kind of a file from its extension.
pub(crate) fn kind_of(path: &Path) -> Option<FileKind> {
    FileKind::from_path(&path.to_string_lossy())
}

/// The path as shown to the user.
pub(crate) fn display(path: &Path) -> String {
    path.display().to_string()
}

/// The path that identifies a file, so that one file reached by two paths is read once.
pub(crate) fn canonical(path: &Path) -> PathBuf {
    fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf())
}

/// An IO error as a lowercase reason without the OS error number.
pub(crate) fn describe(err: &std::io::Error) -> String {
    crate::output::describe(err)
}

fn read_error(path: &Path, err: &std::io::Error) -> Error {
    Error::Read { path: display(path), reason: describe(err) }
}

/// Walks `root` with an explicit stack (no recursion, so deep trees cannot overflow the stack).
/// Symbolic links to directories are not followed, which also rules out cycles; hidden entries
/// (`.git`, editor files) are skipped.
fn walk(root: &Path, found: &mut Vec<(PathBuf, FileKind)>) -> Result<(), Error> {
    let mut stack = vec![root.to_path_buf()];
    while let Some(dir) = stack.pop() {
        let mut entries = Vec::new();
        for entry in fs::read_dir(&dir).map_err(|err| read_error(&dir, &err))? {
            let entry = entry.map_err(|err| read_error(&dir, &err))?;
            let name = entry.file_name();
            if name.to_string_lossy().starts_with('.') {
                continue;
            }
            let file_type = entry.file_type().map_err(|err| read_error(&entry.path(), &err))?;
            entries.push((name, file_type));
        }
        for (name, file_type) in entries {
            let path = dir.join(&name);
            if file_type.is_dir() {
                stack.push(path);
            } else if let Some(kind) = kind_of(&path) {
                let is_file = file_type.is_file() || fs::metadata(&path).is_ok_and(|meta| meta.is_file());
                if is_file {
                    found.push((path, kind));
                }
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A fresh folder under the temp dir for one test.
    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("irs-load-{name}-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn pddl_files_are_told_apart_by_their_define() {
        assert_eq!(pddl_kind("; a comment\n(DEFINE (Problem p1) (:domain d))"), FileKind::Problem);
        assert_eq!(pddl_kind("(define\n  ;; x\n  (problem p1)"), FileKind::Problem);
        assert_eq!(pddl_kind("(define (domain d))"), FileKind::Domain);
        assert_eq!(pddl_kind("(define (problemx p))"), FileKind::Domain);
        assert_eq!(pddl_kind(""), FileKind::Domain);
    }

    #[test]
    fn explicit_pddl_files_are_loaded_but_folders_skip_them() {
        let dir = scratch("pddl");
        fs::write(dir.join("domain.pddl"), "(define (domain d))").unwrap();
        fs::write(dir.join("p1.PDDL"), "(define (problem p1) (:domain d))").unwrap();
        let loaded = load(&[dir.join("domain.pddl"), dir.join("p1.PDDL")]).unwrap();
        let kinds: Vec<FileKind> = loaded.inputs.iter().map(|input| input.kind).collect();
        assert_eq!(kinds, [FileKind::Domain, FileKind::Problem]);
        for input in &loaded.inputs {
            assert!(parse(input).diags.is_empty(), "{:?}", parse(input).diags);
        }
        assert!(matches!(parse(&loaded.inputs[1]).ast, Some(ast::AnyFile::Problem(_))));
        assert!(load(std::slice::from_ref(&dir)).unwrap().inputs.is_empty());
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn decode_points_at_the_first_invalid_byte() {
        let diag = decode("x.irs".into(), b"rules a\n  b\xffc\xfe".to_vec()).unwrap_err();
        assert_eq!(diag.code.code, "E0402");
        assert_eq!(diag.primary.span.start, 11);
        assert_eq!(diag.line_col(), (2, 4));
        assert_eq!(diag.file.slice(diag.primary.span), "\u{fffd}");
        assert!(decode("x.irs".into(), "domain café".as_bytes().to_vec()).is_ok());
    }

    #[test]
    fn directories_are_walked_in_sorted_order_picking_source_files() {
        let dir = scratch("walk");
        for rel in ["b/z.irs", "b/a.irsp", "a.irsd", "c.irs", "notes.txt", ".hidden/x.irs", "b/c/d.irs"] {
            let path = dir.join(rel);
            fs::create_dir_all(path.parent().unwrap()).unwrap();
            fs::write(path, "").unwrap();
        }
        let loaded = load(&[dir.clone(), dir.join("c.irs")]).unwrap();
        let names: Vec<String> =
            loaded.paths.iter().map(|path| Path::new(path).strip_prefix(&dir).unwrap().display().to_string()).collect();
        assert_eq!(names, ["a.irsd", "b/a.irsp", "b/c/d.irs", "b/z.irs", "c.irs"]);
        let kinds: Vec<FileKind> = loaded.inputs.iter().map(|input| input.kind).collect();
        assert_eq!(kinds, [FileKind::Domain, FileKind::Problem, FileKind::Rules, FileKind::Rules, FileKind::Rules]);
        assert!(matches!(load(&[dir.join("notes.txt")]), Err(Error::NotSource { .. })));
        assert!(matches!(load(&[dir.join("missing.irs")]), Err(Error::Read { .. })));
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn atomic_write_replaces_the_file_and_leaves_nothing_else() {
        let dir = scratch("write");
        let path = dir.join("a.irs");
        fs::write(&path, "old").unwrap();
        write_atomically(&path, b"new").unwrap();
        assert_eq!(fs::read_to_string(&path).unwrap(), "new");
        let entries: Vec<_> = fs::read_dir(&dir).unwrap().map(|entry| entry.unwrap().file_name()).collect();
        assert_eq!(entries, ["a.irs"]);
        assert!(matches!(write_atomically(&dir.join("no/such/dir.irs"), b"x"), Err(Error::Write { .. })));
        fs::remove_dir_all(&dir).unwrap();
    }

    #[cfg(unix)]
    #[test]
    fn atomic_write_keeps_the_permissions() {
        use std::os::unix::fs::PermissionsExt;
        let dir = scratch("mode");
        let path = dir.join("a.irs");
        fs::write(&path, "old").unwrap();
        fs::set_permissions(&path, fs::Permissions::from_mode(0o640)).unwrap();
        write_atomically(&path, b"new").unwrap();
        assert_eq!(fs::metadata(&path).unwrap().permissions().mode() & 0o777, 0o640);
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn io_reasons_are_lowercase_without_the_os_error_number() {
        let err = std::io::Error::from_raw_os_error(2);
        let reason = describe(&err);
        assert!(!reason.contains("os error"), "{reason}");
        assert!(reason.chars().next().is_some_and(char::is_lowercase), "{reason}");
    }
}
