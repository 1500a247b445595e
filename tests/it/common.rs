//! Helpers shared by the test modules: the bundled tasks, domains given as text, and the small
//! rooms domain.

use std::path::PathBuf;

use irs::driver::task::{load_task, Request, Task};
use irs::lower::{lower_unit, Lowered, ProblemInfo, Unit};
use irs::model::Instance;
use irs::source::SourceFile;
use irs::syntax::ast::DomainFile;

use crate::cli::root;

/// Every `.rs` file under `dirs`, recursively, sorted.
pub fn rust_files(dirs: &[PathBuf]) -> Vec<PathBuf> {
    let mut files = Vec::new();
    let mut stack: Vec<PathBuf> = dirs.to_vec();
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|ext| ext == "rs") {
                files.push(path);
            }
        }
    }
    files.sort();
    files
}

/// A robot moving between rooms through doors: the smallest domain with a real search.
pub const ROOMS: &str = "domain rooms
type room
predicate at(r: room)
predicate door(a: room, b: room)
action move(a: room, b: room)
  pre at(a) and door(a, b)
  eff not at(a), at(b)
";

/// A bundled task (domains/<task>/) with its starter rules, loaded as `irsc plan` loads it.
pub fn bundled(task: &str) -> Task {
    let dir = root().join("domains").join(task);
    let request = Request {
        files: Some((dir.join("domain.irsd"), dir.join(format!("{task}.irsp")))),
        rules: vec![root().join("rules").join(format!("{task}.irs"))],
        scenario: None,
        no_rules: false,
    };
    load_task(&request).unwrap_or_else(|failure| panic!("{task}: {failure:?}"))
}

/// Parses and lowers one domain with one problem given as text; both must be clean.
pub fn lower_text(domain: &str, problem: &str) -> (DomainFile, Lowered) {
    let dfile = SourceFile::new("d.irsd", domain);
    let pfile = SourceFile::new("p.irsp", problem);
    let d = irs::syntax::parse_domain(&dfile);
    assert!(d.diags.is_empty(), "{:?}", d.diags);
    let p = irs::syntax::parse_problem(&pfile);
    assert!(p.diags.is_empty(), "{:?}", p.diags);
    let dast = d.ast.unwrap();
    let unit = Unit { domain: Some((dfile, dast.clone())), problems: vec![(pfile, p.ast.unwrap())], rules: vec![] };
    let lowered = lower_unit(&unit);
    assert!(lowered.diags.is_empty(), "{:?}", lowered.diags);
    (dast, lowered)
}

/// Reads a PDDL domain and problem from text and lowers them; the reader must report nothing and
/// lowering no error.
pub fn lower_pddl(domain: &str, problem: &str) -> (DomainFile, Lowered) {
    let domain_file = SourceFile::new("d.pddl", domain);
    let problem_file = SourceFile::new("p.pddl", problem);
    let domain = irs::pddl::parse_domain(&domain_file);
    let problem = irs::pddl::parse_problem(&problem_file);
    let plain = irs::diag::render::plain;
    assert!(domain.diags.is_empty() && problem.diags.is_empty(), "{}{}", plain(&domain.diags), plain(&problem.diags));
    let domain_ast = domain.ast.unwrap();
    let unit = Unit {
        domain: Some((domain_file, domain_ast.clone())),
        problems: vec![(problem_file, problem.ast.unwrap())],
        rules: Vec::new(),
    };
    let lowered = lower_unit(&unit);
    assert!(lowered.diags.iter().all(|d| !d.is_error()), "{}", plain(&lowered.diags));
    (domain_ast, lowered)
}

/// A PDDL lamp that a toggle turns on or off: a top-level conditional effect on each branch and
/// an action cost of 2.
pub const LAMP_DOMAIN: &str = "(define (domain lamp) (:requirements :strips :conditional-effects :action-costs)
  (:predicates (on ?l) (broken ?l) (lamp ?l))
  (:functions (total-cost))
  (:action toggle :parameters (?l)
    :precondition (and (lamp ?l) (not (broken ?l)))
    :effect (and (when (on ?l) (not (on ?l))) (when (not (on ?l)) (on ?l)) (increase (total-cost) 2))))";

/// Two lamps, `b` on: the goal turns `a` on and `b` off.
pub const LAMP_PROBLEM: &str = "(define (problem p) (:domain lamp) (:objects a b)
  (:init (lamp a) (lamp b) (on b) (= (total-cost) 0))
  (:goal (and (on a) (not (on b)))) (:metric minimize (total-cost)))";

/// Every member of a lazy family, built now, in order (with or without errors): lowering builds
/// none, the tests look at all of them.
pub trait Built {
    fn instances(&self) -> Vec<Instance>;
}

impl Built for ProblemInfo {
    fn instances(&self) -> Vec<Instance> {
        (0..self.members).filter_map(|index| self.build(index)).map(|(instance, _)| instance).collect()
    }
}
