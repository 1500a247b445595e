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

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::diag::Diag;
use crate::driver::{embedded, load, Error, Input, Loaded};
use crate::lower::{self, Lowered, ProblemInfo, Unit};
use crate::model::Instance;
use crate::model::Step;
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
    /// The domain's syntax tree: planning and validation read `lowered.ir`; only the dataset
    /// features (`cpg::features`, through `cpg::run::Inputs`) still read this.
    pub domain_ast: ast::DomainFile,
    pub rules: Vec<(Arc<SourceFile>, ast::RuleFile)>,
    pub lowered: Lowered,
    /// Index of the chosen member in its family (`lowered.problems[0]`), built when it was picked
    /// (lowering builds none).
    pub member: usize,
    /// The display path of the problem file.
    pub problem_path: String,
    /// For PDDL inputs, the files' own spelling of each name the reader changed (see
    /// [`crate::pddl::original_names`]); `None` for our languages.
    pub pddl_names: Option<BTreeMap<String, String>>,
}

impl Task {
    /// A plan step in the input's own names: as is for our languages, with the PDDL files'
    /// spelling for PDDL inputs (what VAL and Fast Downward read).
    pub fn output_step(&self, step: &Step) -> Step {
        let Some(names) = &self.pddl_names else { return step.clone() };
        let name = |n: &String| names.get(n).cloned().unwrap_or_else(|| n.clone());
        Step { action: name(&step.action), args: step.args.iter().map(name).collect() }
    }

    /// A step read from a plan file in the input's own names, in the names planning uses (for
    /// PDDL inputs, lowercased and mapped as the reader maps them).
    pub fn input_step(&self, step: &Step) -> Step {
        if self.pddl_names.is_none() {
            return step.clone();
        }
        let name = |n: &String| crate::pddl::map_name(&n.to_ascii_lowercase());
        Step { action: name(&step.action), args: step.args.iter().map(name).collect() }
    }

    /// The chosen member.
    pub fn instance(&self) -> Option<&Instance> {
        self.lowered.problems.first().and_then(|problem| problem.instance(self.member))
    }

    /// The member's display name: its parameter values, or the problem's name for a plain problem.
    pub fn member_name(&self) -> String {
        match (self.instance(), self.lowered.problems.first()) {
            (Some(instance), _) if !instance.member.is_empty() => instance.member.clone(),
            (_, Some(problem)) => match &self.pddl_names {
                Some(names) => names.get(&problem.name).cloned().unwrap_or_else(|| problem.name.clone()),
                None => problem.name.clone(),
            },
            _ => String::new(),
        }
    }
}

/// Why a task could not be loaded.
#[derive(Debug)]
pub enum Failure {
    /// The files have errors: report them as `irsc check` does (exit 1).
    Findings(Vec<Diag>),
    /// A usage or IO problem (exit 2), with its code and help line.
    Usage(Error),
}

impl From<Error> for Failure {
    fn from(error: Error) -> Failure {
        Failure::Usage(error)
    }
}

/// Loads, parses and lowers the task; picks the member.
pub fn load_task(request: &Request) -> Result<Task, Failure> {
    let find_rules = request.rules.is_empty() && !request.no_rules;
    let (loaded, near) = match &request.files {
        Some((domain, problem)) => {
            // A PDDL domain declares no auxiliary objects, so a rule file about them would only
            // fail to resolve (an exported `serving` domain beside the bundled rules, say).
            let pddl = crate::pddl::is_pddl_path(&domain.to_string_lossy());
            (load::load_task_files(domain, problem, &request.rules)?, (find_rules && !pddl).then_some(domain.as_path()))
        }
        None => {
            let mut loaded = Loaded::default();
            let wanted =
                |path: &str| path.starts_with("domains/serving/") || (find_rules && path == "rules/serving.irs");
            loaded.inputs = embedded::inputs()
                .into_iter()
                .filter(|input| {
                    let path = input.file.path.strip_prefix(embedded::PREFIX).and_then(|p| p.strip_prefix('/'));
                    path.is_some_and(wanted)
                })
                .collect();
            let rules = load(&request.rules)?;
            loaded.diags.extend(rules.diags);
            loaded.inputs.extend(rules.inputs);
            (loaded, None)
        }
    };
    let inputs = lower_inputs(loaded, near)?;
    let Some(problem_path) = inputs.problem_path else {
        return Err(Failure::Usage(Error::usage(
            "the second file is not a problem file",
            Some("the arguments are DOMAIN PROBLEM: a `.irsp` or PDDL problem file second"),
        )));
    };
    let mut lowered = inputs.lowered;
    let member = pick_member(&mut lowered, request.scenario.as_deref())?;
    Ok(Task {
        domain_file: inputs.domain_file,
        domain_ast: inputs.domain_ast,
        rules: inputs.rules,
        lowered,
        member,
        problem_path,
        pddl_names: inputs.pddl_names,
    })
}

/// Loaded files parsed and lowered: the first domain, the first problem if there is one, and
/// every rule file.
#[derive(Debug)]
pub struct Inputs {
    pub domain_file: Arc<SourceFile>,
    pub domain_ast: ast::DomainFile,
    /// The display path of the problem file, `None` without one.
    pub problem_path: Option<String>,
    pub rules: Vec<(Arc<SourceFile>, ast::RuleFile)>,
    pub lowered: Lowered,
    /// For PDDL inputs, the files' own spelling of the names the reader changed.
    pub pddl_names: Option<BTreeMap<String, String>>,
}

/// Parses and lowers loaded files (`.pddl` through the PDDL reader). With `find_rules_near`
/// (a domain file's path) and no rule file among the inputs, `rules/<domain>.irs` of the
/// nearest ancestor folder that has one is added. Errors, not warnings, stop it.
pub fn lower_inputs(loaded: Loaded, find_rules_near: Option<&Path>) -> Result<Inputs, Failure> {
    let mut diags = loaded.diags;
    let mut unit = Unit::default();
    let mut problem_path = None;
    let mut add = |input: Input, unit: &mut Unit, diags: &mut Vec<Diag>| {
        let parsed = crate::driver::parse(&input);
        diags.extend(parsed.diags);
        match (input.kind, parsed.ast) {
            (FileKind::Domain, Some(ast::AnyFile::Domain(domain))) if unit.domain.is_none() => {
                unit.domain = Some((input.file, domain));
            }
            // A problem or rule file for another domain would only fail to resolve, name by
            // name: say once that it names another domain.
            (
                FileKind::Problem | FileKind::Rules,
                Some(ast::AnyFile::Problem(ast::ProblemFile { domain: name, .. })),
            )
            | (FileKind::Problem | FileKind::Rules, Some(ast::AnyFile::Rules(ast::RuleFile { domain: name, .. })))
                if unit.domain.as_ref().is_some_and(|(_, domain)| domain.name.name != name.name) =>
            {
                let declared = unit.domain.as_ref().map(|(_, domain)| domain.name.name.clone()).unwrap_or_default();
                diags.push(crate::driver::resolve::domain_mismatch(
                    &input.file,
                    &name,
                    &declared,
                    "the domain file",
                    "as the domain",
                ));
            }
            (FileKind::Problem, Some(ast::AnyFile::Problem(problem))) if unit.problems.is_empty() => {
                problem_path = Some(input.file.path.clone());
                unit.problems.push((input.file, problem));
            }
            (FileKind::Rules, Some(ast::AnyFile::Rules(rules))) => unit.rules.push((input.file, rules)),
            _ => {}
        }
    };
    for input in loaded.inputs {
        add(input, &mut unit, &mut diags);
    }
    if let (Some(near), Some((_, domain)), true) = (find_rules_near, &unit.domain, unit.rules.is_empty()) {
        if let Some(path) = bundled_rules(near, &domain.name.name) {
            let rules = load(&[path])?;
            diags.extend(rules.diags);
            for input in rules.inputs {
                add(input, &mut unit, &mut diags);
            }
        }
    }
    if unit.domain.is_none() && !diags.iter().any(Diag::is_error) {
        return Err(Failure::Usage(Error::usage(
            "the first file is not a domain file",
            Some("the arguments are DOMAIN PROBLEM: a `.irsd` or PDDL domain file first"),
        )));
    }
    let lowered = lower::lower_unit(&unit);
    diags.extend(lowered.diags.iter().filter(|diag| diag.is_error()).cloned());
    crate::diag::sort_and_dedup(&mut diags);
    let Some((domain_file, domain_ast)) = unit.domain.take() else {
        return Err(Failure::Findings(diags));
    };
    if diags.iter().any(Diag::is_error) {
        return Err(Failure::Findings(diags));
    }
    let pddl_names = crate::pddl::is_pddl_path(&domain_file.path).then(|| {
        let mut names = crate::pddl::original_names(&domain_file);
        for (file, _) in &unit.problems {
            names.extend(crate::pddl::original_names(file));
        }
        names
    });
    Ok(Inputs { domain_file, domain_ast, problem_path, rules: unit.rules, lowered, pddl_names })
}

/// `rules/<name>.irs` in the nearest ancestor of the domain file's folder that has one.
fn bundled_rules(domain: &Path, name: &str) -> Option<PathBuf> {
    let folder = domain.parent().map(Path::to_path_buf).unwrap_or_default();
    folder.ancestors().map(|ancestor| ancestor.join("rules").join(format!("{name}.irs"))).find(|c| c.is_file())
}

/// The member `--scenario` names (the first that matches), built here (lowering builds none);
/// its errors, if it has any, are the task's findings.
fn pick_member(lowered: &mut Lowered, scenario: Option<&str>) -> Result<usize, Failure> {
    let Some(problem) = lowered.problems.first_mut() else {
        return Err(Failure::Usage(Error::usage("no problem to plan", None)));
    };
    let index = first_matching(problem, scenario).map_err(|message| Failure::Usage(Error::usage(message, None)))?;
    match problem.materialize(index) {
        Ok(true) => Ok(index),
        Ok(false) => Err(Failure::Usage(Error::usage(
            format!("problem `{}` has no members", problem.name),
            Some("a parameter range with no value leaves the family empty (warning W0301)"),
        ))),
        Err(diags) => Err(Failure::Findings(diags)),
    }
}

/// The most members a command enumerates (`irsc cpg`, `irsc pddl export --all-members`): more
/// matching members are an error that says how many, never a truncated list.
pub const MAX_ENUMERATED: usize = 10_000;

/// The first member whose parameters have the values `--scenario` names, decoded directly from
/// the parameters: it costs the same for a family of any size (no member is enumerated), and
/// errs as [`matching_members`] does.
pub fn first_matching(problem: &ProblemInfo, scenario: Option<&str>) -> Result<usize, String> {
    let allowed = allowed_positions(problem, scenario)?;
    let firsts: Option<Vec<usize>> = allowed.iter().map(|positions| positions.first().copied()).collect();
    match firsts {
        Some(positions) => Ok(member_index(problem, &positions)),
        None => Err(no_match(problem, scenario)),
    }
}

/// A member's index from one value position per parameter (mixed radix, the last fastest).
fn member_index(problem: &ProblemInfo, positions: &[usize]) -> usize {
    problem
        .params
        .iter()
        .zip(positions)
        .fold(0usize, |acc, (param, position)| acc.saturating_mul(param.values.len()).saturating_add(*position))
}

/// The indices of the members whose parameters have the values `--scenario` names
/// (`n=2,goal_at=dining`; parameters not named may be anything), in family order; never empty.
/// The error message says what is wrong: a pair that is not `NAME=VALUE`, a parameter the
/// problem does not have (with the ones it has), values no member has (with each named
/// parameter's values), or more matching members than [`MAX_ENUMERATED`].
pub fn matching_members(problem: &ProblemInfo, scenario: Option<&str>) -> Result<Vec<usize>, String> {
    let allowed = allowed_positions(problem, scenario)?;
    let count = allowed.iter().fold(1usize, |acc, positions| acc.saturating_mul(positions.len()));
    if count > MAX_ENUMERATED {
        return Err(format!(
            "{count} members of problem `{}` match{}, more than the {MAX_ENUMERATED} a command enumerates; \
             split the family into several problem files, or name more parameters in `--scenario`",
            problem.name,
            scenario.map(|s| format!(" `{s}`")).unwrap_or_default()
        ));
    }
    let domains: Vec<&[usize]> = allowed.iter().map(Vec::as_slice).collect();
    let mut matching: Vec<usize> = Vec::new();
    // The count was checked, so the limit is never reached.
    crate::ir::enumerate::each_combination(&domains, MAX_ENUMERATED, &mut |positions| {
        matching.push(member_index(problem, positions));
        true
    });
    if !matching.is_empty() {
        return Ok(matching);
    }
    Err(no_match(problem, scenario))
}

/// Per parameter, the positions of the values `--scenario` allows (all of them for a parameter
/// it does not name), or why `--scenario` is wrong.
fn allowed_positions(problem: &ProblemInfo, scenario: Option<&str>) -> Result<Vec<Vec<usize>>, String> {
    if problem.members == 0 {
        return Err(format!("problem `{}` has no members", problem.name));
    }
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
        if !problem.params.iter().any(|p| p.name == *name) {
            let known: Vec<String> = problem.params.iter().map(|p| format!("`{}`", p.name)).collect();
            let known = if known.is_empty() { "none".to_string() } else { known.join(", ") };
            return Err(format!(
                "problem `{}` has no parameter `{name}` (in `--scenario {name}={value}`); its parameters: {known}",
                problem.name
            ));
        }
    }
    // Decoded from the parameters, not by enumerating members, so a family of any size answers
    // at once: the allowed value positions of each parameter, then their mixed-radix indices.
    let allowed: Vec<Vec<usize>> = problem
        .params
        .iter()
        .map(|param| {
            (0..param.values.len())
                .filter(|position| {
                    let label = param.values.get(*position).map(|(label, _)| label.as_str());
                    wanted.iter().all(|(name, value)| *name != param.name || label == Some(*value))
                })
                .collect()
        })
        .collect();
    Ok(allowed)
}

/// The message for a `--scenario` no member matches: each named parameter's values.
fn no_match(problem: &ProblemInfo, scenario: Option<&str>) -> String {
    let wanted: Vec<&str> = scenario
        .unwrap_or_default()
        .split(',')
        .filter_map(|pair| pair.split_once('=').map(|(name, _)| name.trim()))
        .collect();
    // Name the values each asked-for parameter has, so a typo is easy to see.
    let values: Vec<String> = wanted
        .iter()
        .map(|name| {
            let mut seen: Vec<&str> = Vec::new();
            for param in problem.params.iter().filter(|p| p.name == *name) {
                for (label, _) in &param.values {
                    if !seen.contains(&label.as_str()) {
                        seen.push(label);
                    }
                }
            }
            let shown: Vec<String> = seen.iter().take(12).map(|v| format!("`{v}`")).collect();
            let more = if seen.len() > 12 { format!(", … ({} in all)", seen.len()) } else { String::new() };
            format!("`{name}` is one of {}{more}", shown.join(", "))
        })
        .collect();
    let detail = if values.is_empty() { String::new() } else { format!(" ({})", values.join("; ")) };
    format!("no member of problem `{}` matches `{}`{detail}", problem.name, scenario.unwrap_or_default())
}
