//! Parsing the loaded files and grouping them by domain: the domain lookup of `irsc check`.

use std::collections::{BTreeMap, BTreeSet};
use std::fs;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::diag::{did_you_mean, Diag};
use crate::driver::load::{canonical, parse_file, read_source};
use crate::driver::{codes, Error, Input, Options};
use crate::lower::Unit;
use crate::pddl::is_pddl_path;
use crate::source::{FileKind, SourceFile};
use crate::syntax::{self, ast};

/// The loaded files grouped into units, plus what grouping found.
pub(crate) struct Grouped {
    /// One unit per domain file, sorted by domain name (then by the order the files were found).
    pub units: Vec<(String, Unit)>,
    /// Parse diagnostics and lookup diagnostics.
    pub diags: Vec<Diag>,
    /// Display paths of domain files that were not inputs: the `--domain` file, and files found
    /// by lookup that some problem or rule file uses.
    pub discovered: Vec<String>,
    /// Display paths of files read as context rather than asked for: the domains in
    /// `discovered` and the problems beside them. Their errors are reported, their warnings not.
    pub context: BTreeSet<String>,
}

/// Parses every input and groups problems and rule files with the domain they name.
pub(crate) fn group(inputs: Vec<Input>, options: &Options) -> Result<Grouped, Error> {
    let mut resolver = Resolver::new(options);
    let mut diags = Vec::new();
    let input_paths: BTreeSet<PathBuf> =
        inputs.iter().filter_map(|input| input.disk.as_deref()).map(canonical).collect();
    let mut dependents: Vec<(Input, Dependent)> = Vec::new();
    for input in inputs {
        let parsed = parse_file(&input.file, input.kind);
        diags.extend(parsed.diags);
        match parsed.ast {
            Some(ast::AnyFile::Domain(domain)) => {
                if let Some(diag) = resolver.add_input_domain(&input, domain) {
                    diags.push(diag);
                }
            }
            Some(ast::AnyFile::Problem(problem)) => dependents.push((input, Dependent::Problem(problem))),
            Some(ast::AnyFile::Rules(rules)) => dependents.push((input, Dependent::Rules(rules))),
            None => {}
        }
    }
    if let Some(path) = &options.domain {
        diags.extend(resolver.force(path)?);
    }

    // Every dependent is resolved first, so that each used domain's syntax tree can then move
    // into its unit instead of being copied (a copy was a third of the peak memory of checking a
    // 19 MB domain).
    let mut discovered = std::mem::take(&mut resolver.discovered);
    let mut resolved = Vec::new();
    for (input, dependent) in dependents {
        let Some(index) = resolver.resolve(&input, dependent.domain(), &mut diags) else {
            continue;
        };
        let Some(domain) = resolver.domains.get_mut(index) else {
            continue;
        };
        if !domain.used {
            domain.used = true;
            diags.append(&mut domain.diags);
            discovered.push(domain.file.path.clone());
        }
        resolved.push((index, input, dependent));
    }
    let mut units: BTreeMap<usize, (String, Unit)> = BTreeMap::new();
    for (index, domain) in resolver.domains.iter_mut().enumerate() {
        if domain.used {
            units.insert(index, (domain.ast.name.name.clone(), take_unit(domain)));
        }
    }
    for (index, input, dependent) in resolved {
        let Some((_, unit)) = units.get_mut(&index) else {
            continue;
        };
        match dependent {
            Dependent::Problem(problem) => unit.problems.push((input.file, problem)),
            Dependent::Rules(rules) => unit.rules.push((input.file, rules)),
        }
    }
    let mut units: BTreeMap<(String, usize), Unit> =
        units.into_iter().map(|(index, (name, unit))| ((name, index), unit)).collect();
    let mut context: BTreeSet<String> = discovered.iter().cloned().collect();
    for ((name, index), unit) in units.iter_mut() {
        let Some(folder) = resolver.domains.get(*index).and_then(|d| d.context_disk.as_deref()).and_then(Path::parent)
        else {
            continue;
        };
        for (file, problem) in context_problems(folder, name, &input_paths, &mut diags) {
            context.insert(file.path.clone());
            unit.problems.push((file, problem));
        }
    }
    let units = units
        .into_iter()
        .map(|((name, _), mut unit)| {
            unit.problems.sort_by(|a, b| a.0.path.cmp(&b.0.path));
            unit.rules.sort_by(|a, b| a.0.path.cmp(&b.0.path));
            (name, unit)
        })
        .collect();
    Ok(Grouped { units, diags, discovered, context })
}

/// The problems of domain `name` in the folder of a domain file that was not an input: "the
/// folder's problems" that the lints (reachability, rules that never match, unused names) need
/// to judge the domain and its rules. Files that are inputs anyway, cannot be read or do not
/// parse far enough to name their domain are skipped; syntax errors are kept (they are errors).
fn context_problems(
    folder: &Path,
    name: &str,
    input_paths: &BTreeSet<PathBuf>,
    diags: &mut Vec<Diag>,
) -> Vec<(Arc<SourceFile>, ast::ProblemFile)> {
    let mut paths: Vec<PathBuf> = list(folder)
        .into_iter()
        .filter(|path| path.extension().is_some_and(|ext| ext == "irsp") && path.is_file())
        .filter(|path| !input_paths.contains(&canonical(path)))
        .collect();
    paths.sort();
    let mut problems = Vec::new();
    for path in paths {
        // Only a problem whose header names this domain is read whole.
        let other = |words: Vec<String>| match words.as_slice() {
            [problem, _, word_for, domain, ..] => problem == "problem" && word_for == "for" && domain != name,
            _ => false,
        };
        if header(&path).is_some_and(other) {
            continue;
        }
        let Ok(Ok(file)) = read_source(&path) else {
            continue;
        };
        let parsed = syntax::parse_problem(&file);
        if let Some(problem) = parsed.ast.filter(|problem| problem.domain.name == name) {
            diags.extend(parsed.diags.into_iter().filter(Diag::is_error));
            problems.push((file, problem));
        }
    }
    problems
}

/// A parsed file that needs a domain.
enum Dependent {
    Problem(ast::ProblemFile),
    Rules(ast::RuleFile),
}

impl Dependent {
    fn domain(&self) -> &ast::Ident {
        match self {
            Dependent::Problem(problem) => &problem.domain,
            Dependent::Rules(rules) => &rules.domain,
        }
    }
}

/// A parsed domain file, loaded or found by lookup.
struct Domain {
    file: Arc<SourceFile>,
    ast: ast::DomainFile,
    /// Parse diagnostics not reported yet (a domain found by lookup reports them once used).
    diags: Vec<Diag>,
    /// Whether the domain is checked: every loaded domain is, a found one once a file uses it.
    used: bool,
    /// Where a domain that was not an input lives (the `--domain` file or one found by lookup);
    /// its folder's problems are checked with it as context.
    context_disk: Option<PathBuf>,
}

/// What `--domain` resolved to.
enum Forced {
    /// No `--domain` given.
    No,
    /// The file given could not be used; its own diagnostics say why.
    Unusable,
    Domain(usize),
}

struct Resolver<'a> {
    options: &'a Options,
    domains: Vec<Domain>,
    /// Domain files already looked at, by canonical path (`None`: not a usable domain file).
    by_path: BTreeMap<PathBuf, Option<usize>>,
    /// Loaded domains by name (the first file in load order wins).
    loaded: BTreeMap<String, usize>,
    forced: Forced,
    /// Every domain name seen, for the did-you-mean of `unknown-domain`.
    names_seen: BTreeSet<String>,
    /// Display paths of domain files read that were not inputs (so far: the `--domain` file).
    discovered: Vec<String>,
}

impl<'a> Resolver<'a> {
    fn new(options: &'a Options) -> Self {
        Resolver {
            options,
            domains: Vec::new(),
            by_path: BTreeMap::new(),
            loaded: BTreeMap::new(),
            forced: Forced::No,
            names_seen: BTreeSet::new(),
            discovered: Vec::new(),
        }
    }

    /// Registers a loaded domain file; a second file declaring the same name gets a diagnostic.
    fn add_input_domain(&mut self, input: &Input, domain: ast::DomainFile) -> Option<Diag> {
        let name = domain.name.name.clone();
        self.names_seen.insert(name.clone());
        if let Some(first) = self.loaded.get(&name).and_then(|index| self.domains.get(*index)) {
            return Some(
                Diag::new(
                    &codes::DUPLICATE_DOMAIN,
                    &input.file,
                    domain.name.span,
                    format!("domain `{name}` is declared twice"),
                    "second declaration of this domain",
                )
                .with_help(format!(
                    "the domain in `{}` is used and this file is not checked; rename one of them",
                    first.file.path
                )),
            );
        }
        let index = self.push(Domain {
            file: Arc::clone(&input.file),
            ast: domain,
            diags: Vec::new(),
            used: true,
            context_disk: None,
        });
        self.loaded.insert(name, index);
        if let Some(disk) = &input.disk {
            self.by_path.insert(canonical(disk), Some(index));
        }
        None
    }

    /// Reads the `--domain` file; returns its diagnostics (it is always checked).
    fn force(&mut self, path: &Path) -> Result<Vec<Diag>, Error> {
        let key = canonical(path);
        if let Some(Some(index)) = self.by_path.get(&key) {
            self.forced = Forced::Domain(*index);
            return Ok(Vec::new());
        }
        let file = read_source(path)?;
        self.discovered.push(super::load::display(path));
        let file = match file {
            Ok(file) => file,
            Err(diag) => {
                self.forced = Forced::Unusable;
                return Ok(vec![*diag]);
            }
        };
        let parsed = parse_file(&file, FileKind::Domain);
        match parsed.ast {
            Some(ast::AnyFile::Domain(domain)) => {
                self.names_seen.insert(domain.name.name.clone());
                let index = self.push(Domain {
                    file,
                    ast: domain,
                    diags: Vec::new(),
                    used: true,
                    context_disk: Some(path.to_path_buf()),
                });
                self.by_path.insert(key, Some(index));
                self.forced = Forced::Domain(index);
            }
            _ => self.forced = Forced::Unusable,
        }
        Ok(parsed.diags)
    }

    /// Finds the domain a problem or rule file names, or reports why it cannot.
    fn resolve(&mut self, input: &Input, name: &ast::Ident, diags: &mut Vec<Diag>) -> Option<usize> {
        match self.forced {
            Forced::Unusable => return None,
            Forced::Domain(index) => {
                let forced_name = self.domains.get(index).map(|domain| domain.ast.name.name.clone())?;
                if forced_name == name.name {
                    return Some(index);
                }
                diags.push(domain_mismatch(&input.file, name, &forced_name, "`--domain`", "with `--domain`"));
                return None;
            }
            Forced::No => {}
        }
        if let Some(index) = self.loaded.get(&name.name) {
            return Some(*index);
        }
        if let Some(disk) = &input.disk {
            let folder = disk.parent().unwrap_or(Path::new(""));
            for candidate in irsd_files(folder).into_iter().chain(pddl_domain_file(folder)) {
                if let Some(index) = self.candidate(&candidate, &name.name) {
                    return Some(index);
                }
            }
            for ancestor in folder.ancestors() {
                for candidate in bundled_layout(ancestor) {
                    if let Some(index) = self.candidate(&candidate, &name.name) {
                        return Some(index);
                    }
                }
            }
        }
        if let Some(cwd) = &self.options.cwd {
            for candidate in bundled_layout(cwd) {
                if let Some(index) = self.candidate(&candidate, &name.name) {
                    return Some(index);
                }
            }
        }
        let mut diag = Diag::new(
            &codes::UNKNOWN_DOMAIN,
            &input.file,
            name.span,
            format!("unknown domain `{}`", name.name),
            "no domain file found for this name",
        );
        diag = match did_you_mean(&name.name, self.names_seen.iter().map(String::as_str)) {
            Some(suggestion) => diag.with_help(format!("did you mean `{suggestion}`?")),
            None if is_pddl_path(&input.file.path) => diag.with_help(format!(
                "pass the PDDL file of domain `{}` as well, or put it beside the problem as `domain.pddl`",
                name.name
            )),
            None => diag.with_help(format!(
                "pass the domain file with `--domain PATH`, or put it in `domains/{}/domain.irsd`",
                name.name
            )),
        };
        diags.push(diag);
        None
    }

    /// Parses a domain file found by lookup (once per file) and returns it if it declares `name`.
    fn candidate(&mut self, path: &Path, name: &str) -> Option<usize> {
        let key = canonical(path);
        let index = match self.by_path.get(&key) {
            Some(known) => *known,
            // A domain file whose header names another domain is not read whole (a large
            // unrelated sibling would cost as much as checking it); its name still counts for
            // the did-you-mean of `unknown-domain`.
            None if path.extension().is_some_and(|ext| ext == "irsd")
                && header(path).is_some_and(|words| {
                    words.first().is_some_and(|w| w == "domain") && words.get(1).is_some_and(|n| n != name)
                }) =>
            {
                if let Some(other) = header(path).and_then(|words| words.get(1).cloned()) {
                    self.names_seen.insert(other);
                }
                return None;
            }
            None => {
                let index = self.read_candidate(path);
                self.by_path.insert(key, index);
                index
            }
        };
        index.filter(|index| self.domains.get(*index).is_some_and(|domain| domain.ast.name.name == name))
    }

    /// Unreadable and unparsable candidates are skipped: they were not asked for, and if one was
    /// meant the `unknown-domain` diagnostic says where the lookup went.
    fn read_candidate(&mut self, path: &Path) -> Option<usize> {
        let file = read_source(path).ok()?.ok()?;
        let parsed = parse_file(&file, FileKind::Domain);
        let Some(ast::AnyFile::Domain(domain)) = parsed.ast else {
            return None;
        };
        self.names_seen.insert(domain.name.name.clone());
        Some(self.push(Domain {
            file,
            ast: domain,
            diags: parsed.diags,
            used: false,
            context_disk: Some(path.to_path_buf()),
        }))
    }

    fn push(&mut self, domain: Domain) -> usize {
        self.domains.push(domain);
        self.domains.len() - 1
    }
}

/// `domain-mismatch`: the file's header names domain `name`, but `given` (``"`--domain`"``,
/// "the domain file") declares `declared`; `how` completes "pass the file of domain `name` …".
pub(crate) fn domain_mismatch(
    file: &Arc<SourceFile>,
    name: &ast::Ident,
    declared: &str,
    given: &str,
    how: &str,
) -> Diag {
    Diag::new(
        &codes::DOMAIN_MISMATCH,
        file,
        name.span,
        format!("file is for domain `{}` but {given} declares `{declared}`", name.name),
        "the domain this file is for",
    )
    .with_help(format!("pass the file of domain `{}` {how}, or check this file on its own", name.name))
}

/// How much of a file [`header`] reads.
const HEADER_BYTES: u64 = 64 * 1024;

/// The words of a file's first line that is not blank or a comment (`domain serving`,
/// `problem p for serving`), read from at most [`HEADER_BYTES`] bytes; `None` if there is no
/// such line there or the file cannot be read. Lookup uses it to skip files for other domains
/// without reading them whole; anything it cannot tell is read and parsed as before.
fn header(path: &Path) -> Option<Vec<String>> {
    use std::io::Read;
    let mut bytes = Vec::new();
    fs::File::open(path).ok()?.take(HEADER_BYTES).read_to_end(&mut bytes).ok()?;
    let text = String::from_utf8_lossy(&bytes);
    // The last line may be cut off by the byte limit, so it is not trusted.
    let complete = text.rfind(['\n', '\r']).map_or("", |end| text.get(..end).unwrap_or(""));
    let line = complete.split(['\n', '\r']).map(str::trim).find(|line| !line.is_empty() && !line.starts_with('#'))?;
    let code = line.split('#').next().unwrap_or_default();
    Some(code.split_whitespace().map(str::to_string).collect())
}

/// The unit of a used domain, its syntax tree moved out of the resolver (which keeps the name
/// and span only: nothing reads the rest after resolution).
fn take_unit(domain: &mut Domain) -> Unit {
    let emptied = ast::DomainFile { name: domain.ast.name.clone(), items: Vec::new(), span: domain.ast.span };
    let ast = std::mem::replace(&mut domain.ast, emptied);
    Unit { domain: Some((Arc::clone(&domain.file), ast)), problems: Vec::new(), rules: Vec::new() }
}

/// The `.irsd` files directly in `folder`, sorted.
fn irsd_files(folder: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = list(folder)
        .into_iter()
        .filter(|path| path.extension().is_some_and(|ext| ext == "irsd") && path.is_file())
        .collect();
    files.sort();
    files
}

/// `folder/domain.pddl`, if it exists: the IPC layout keeps a domain beside its problems.
fn pddl_domain_file(folder: &Path) -> Option<PathBuf> {
    let path = folder.join("domain.pddl");
    path.is_file().then_some(path)
}

/// `folder/domains/*/*.irsd`, sorted.
fn bundled_layout(folder: &Path) -> Vec<PathBuf> {
    let mut files = Vec::new();
    let mut dirs: Vec<PathBuf> = list(&folder.join("domains")).into_iter().filter(|path| path.is_dir()).collect();
    dirs.sort();
    for dir in dirs {
        files.extend(irsd_files(&dir));
    }
    files
}

/// The entries of a directory (empty if it cannot be read), with paths shown relative to the
/// way the directory was named (`Path::new("")` is the current directory).
fn list(folder: &Path) -> Vec<PathBuf> {
    let on_disk = if folder.as_os_str().is_empty() { Path::new(".") } else { folder };
    let Ok(entries) = fs::read_dir(on_disk) else {
        return Vec::new();
    };
    entries.filter_map(Result::ok).map(|entry| folder.join(entry.file_name())).collect()
}
