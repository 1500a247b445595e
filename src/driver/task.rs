//! Loading one planning task: a domain, a problem (one family member) and optional rule files,
//! parsed, lowered and checked for errors, as `irsc plan` and `irsc validate` need them.
//!
//! ```text
//!  DOMAIN PROBLEM [--rules FILE…] [--scenario n=3,goal_at=dining]
//!    ─► load ─► parse ─► lower::Unit ─► errors? ─► Findings
//!                                   └─► the member `--scenario` names (first member without it)
//! ```
//!
//! Only errors stop a task from loading: warnings are `irsc check`'s business, and a plan for a
//! domain with an unused predicate is still a plan.

use std::path::PathBuf;
use std::sync::Arc;

use crate::diag::Diag;
use crate::driver::{embedded, load, Error, Input, Loaded};
use crate::lower::{self, Instance, Lowered, ProblemInfo, Unit};
use crate::source::{FileKind, SourceFile};
use crate::syntax::ast;

/// What to load.
#[derive(Clone, Debug, Default)]
pub struct Request {
    /// The domain and problem files; `None` for the embedded serving task.
    pub files: Option<(PathBuf, PathBuf)>,
    /// Rule files. Without any, the bundled `rules/<domain>.irs` is used when it can be found
    /// (embedded task: always; files on disk: below an ancestor of the domain's folder).
    pub rules: Vec<PathBuf>,
    /// The family member, by parameter values: `n=2,goal_at=dining`.
    pub scenario: Option<String>,
    /// Skip looking for bundled rules when `rules` is empty (`irsc validate` needs none).
    pub no_rules: bool,
}

/// A loaded task: everything planning needs, with the chosen member.
#[derive(Debug)]
pub struct Task {
    pub domain_file: Arc<SourceFile>,
    pub domain_ast: ast::DomainFile,
    pub rules: Vec<(Arc<SourceFile>, ast::RuleFile)>,
    pub lowered: Lowered,
    /// Index of the chosen member in the problem's instances (`lowered.problems[0]`).
    pub member: usize,
    /// The display path of the problem file.
    pub problem_path: String,
}

impl Task {
    /// The chosen member.
    pub fn instance(&self) -> Option<&Instance> {
        self.lowered.problems.first().and_then(|problem| problem.instances.get(self.member))
    }

    /// The member's display name: its parameter values, or the problem's name for a plain problem.
    pub fn member_name(&self) -> String {
        match (self.instance(), self.lowered.problems.first()) {
            (Some(instance), _) if !instance.member.is_empty() => instance.member.clone(),
            (_, Some(problem)) => problem.name.clone(),
            _ => String::new(),
        }
    }
}

/// Why a task could not be loaded.
#[derive(Debug)]
pub enum Failure {
    /// The files have errors: report them as `irsc check` does (exit 1).
    Findings(Vec<Diag>),
    /// A usage or IO problem (exit 2), as a message in the style of diagnostics.
    Usage(String),
}

impl From<Error> for Failure {
    fn from(error: Error) -> Failure {
        Failure::Usage(error.to_string())
    }
}

/// Loads, parses and lowers the task; picks the member.
pub fn load_task(request: &Request) -> Result<Task, Failure> {
    let loaded = match &request.files {
        Some((domain, problem)) => {
            let mut paths = vec![domain.clone(), problem.clone()];
            paths.extend(request.rules.iter().cloned());
            let mut loaded = load(&paths)?;
            if request.rules.is_empty() && !request.no_rules {
                add_bundled_rules(&mut loaded, domain)?;
            }
            loaded
        }
        None => {
            let mut loaded = Loaded::default();
            let wanted = |path: &str| {
                path.starts_with("domains/serving/")
                    || (request.rules.is_empty() && !request.no_rules && path == "rules/serving.irs")
            };
            let inputs: Vec<Input> = embedded::inputs()
                .into_iter()
                .filter(|input| input.file.path.strip_prefix(embedded::PREFIX).is_some_and(|p| wanted(&p[1..])))
                .collect();
            if !request.rules.is_empty() {
                let rules = load(&request.rules)?;
                loaded.diags.extend(rules.diags);
                loaded.inputs.extend(rules.inputs);
            }
            loaded.inputs.splice(0..0, inputs);
            loaded
        }
    };
    let mut diags = loaded.diags;
    let mut unit = Unit::default();
    let mut problem_path = None;
    for input in loaded.inputs {
        let parsed = crate::driver::parse(&input);
        diags.extend(parsed.diags);
        match (input.kind, parsed.ast) {
            (FileKind::Domain, Some(ast::AnyFile::Domain(domain))) if unit.domain.is_none() => {
                unit.domain = Some((input.file, domain));
            }
            (FileKind::Problem, Some(ast::AnyFile::Problem(problem))) if unit.problems.is_empty() => {
                problem_path = Some(input.file.path.clone());
                unit.problems.push((input.file, problem));
            }
            (FileKind::Rules, Some(ast::AnyFile::Rules(rules))) => unit.rules.push((input.file, rules)),
            _ => {}
        }
    }
    let (domain_file, domain_ast) = match unit.domain.take() {
        Some(domain) => domain,
        None if diags.iter().any(Diag::is_error) => return Err(Failure::Findings(diags)),
        None => return Err(Failure::Usage("the first file is not a domain file".into())),
    };
    if unit.problems.is_empty() && !diags.iter().any(Diag::is_error) {
        return Err(Failure::Usage("the second file is not a problem file".into()));
    }
    // Lowering needs the domain in the unit; it goes back in and comes out again after.
    unit.domain = Some((domain_file, domain_ast));
    let lowered = lower::lower_unit(&unit);
    diags.extend(lowered.diags.iter().filter(|diag| diag.is_error()).cloned());
    crate::diag::sort_and_dedup(&mut diags);
    if diags.iter().any(Diag::is_error) {
        return Err(Failure::Findings(diags));
    }
    let Some((domain_file, domain_ast)) = unit.domain.take() else {
        return Err(Failure::Usage("the first file is not a domain file".into()));
    };
    let member = pick_member(&lowered, request.scenario.as_deref())?;
    Ok(Task {
        domain_file,
        domain_ast,
        rules: unit.rules,
        lowered,
        member,
        problem_path: problem_path.unwrap_or_default(),
    })
}

/// Adds `rules/<domain>.irs` from the nearest ancestor of the domain file's folder, if any.
fn add_bundled_rules(loaded: &mut Loaded, domain: &std::path::Path) -> Result<(), Error> {
    let domain_name = |input: &Input| match crate::driver::parse(input).ast {
        Some(ast::AnyFile::Domain(domain)) => Some(domain.name.name),
        _ => None,
    };
    let Some(name) = loaded.inputs.iter().find(|input| input.kind == FileKind::Domain).and_then(domain_name) else {
        return Ok(());
    };
    let folder = domain.parent().map(std::path::Path::to_path_buf).unwrap_or_default();
    for ancestor in folder.ancestors() {
        let candidate = ancestor.join("rules").join(format!("{name}.irs"));
        if candidate.is_file() {
            let rules = load(&[candidate])?;
            loaded.diags.extend(rules.diags);
            loaded.inputs.extend(rules.inputs);
            return Ok(());
        }
    }
    Ok(())
}

/// The member `--scenario` names (the first that matches).
fn pick_member(lowered: &Lowered, scenario: Option<&str>) -> Result<usize, Failure> {
    let Some(problem) = lowered.problems.first() else {
        return Err(Failure::Usage("no problem to plan".into()));
    };
    let matching = matching_members(problem, scenario).map_err(Failure::Usage)?;
    matching.first().copied().ok_or_else(|| Failure::Usage("the problem has no member".into()))
}

/// The indices of the members whose parameters have the values `--scenario` names
/// (`n=2,goal_at=dining`; parameters not named may be anything), in family order; never empty.
/// The error message says what is wrong: a pair that is not `NAME=VALUE`, a parameter the
/// problem does not have (with the ones it has), or values no member has (with each named
/// parameter's values).
pub fn matching_members(problem: &ProblemInfo, scenario: Option<&str>) -> Result<Vec<usize>, String> {
    let wanted: Vec<(&str, &str)> = match scenario {
        None => Vec::new(),
        Some(text) => text
            .split(',')
            .filter(|pair| !pair.trim().is_empty())
            .map(|pair| pair.split_once('=').map(|(k, v)| (k.trim(), v.trim())).ok_or(pair))
            .collect::<Result<_, _>>()
            .map_err(|pair| format!("`{pair}` is not of the form NAME=VALUE in `--scenario`"))?,
    };
    for (name, value) in &wanted {
        let Some(space) = problem.instances.first().map(|i| &i.params) else { break };
        if !space.iter().any(|(p, _)| p == name) {
            let known: Vec<String> = space.iter().map(|(p, _)| format!("`{p}`")).collect();
            let known = if known.is_empty() { "none".to_string() } else { known.join(", ") };
            return Err(format!(
                "problem `{}` has no parameter `{name}` (in `--scenario {name}={value}`); its parameters: {known}",
                problem.name
            ));
        }
    }
    let matching: Vec<usize> = problem
        .instances
        .iter()
        .enumerate()
        .filter(|(_, instance)| {
            wanted.iter().all(|(name, value)| instance.params.iter().any(|(p, label)| p == name && label == value))
        })
        .map(|(index, _)| index)
        .collect();
    if !matching.is_empty() {
        return Ok(matching);
    }
    // Name the values each asked-for parameter has, so a typo is easy to see.
    let values: Vec<String> = wanted
        .iter()
        .map(|(name, _)| {
            let mut seen: Vec<&str> = Vec::new();
            for (p, label) in problem.instances.iter().flat_map(|i| i.params.iter()) {
                if p == name && !seen.contains(&label.as_str()) {
                    seen.push(label);
                }
            }
            let shown: Vec<String> = seen.iter().take(12).map(|v| format!("`{v}`")).collect();
            let more = if seen.len() > 12 { format!(", … ({} in all)", seen.len()) } else { String::new() };
            format!("`{name}` is one of {}{more}", shown.join(", "))
        })
        .collect();
    let detail = if values.is_empty() { String::new() } else { format!(" ({})", values.join("; ")) };
    Err(format!("no member of problem `{}` matches `{}`{detail}", problem.name, scenario.unwrap_or_default()))
}
