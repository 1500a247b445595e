//! Integration tests: textually stable PDDL re-export.
//!
//! `irsc pddl export` of a file it exported itself must give it back byte for byte: for a PDDL
//! input (the IPC set), export(import(export(x))) == export(x); for our own languages the first
//! export also records in its header comments what PDDL cannot say (auxiliaries, the scene), so the
//! first re-export equals it below that header, and every later one equals it whole.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use irs::diag::render::plain;
use irs::lower::{lower_unit, Unit};
use irs::model::Instance;
use irs::pddl::export::{export_domain, export_problem, member_stem};
use irs::source::SourceFile;

use crate::common::Built;

/// The exported domain and problem text of a member, named as `irsc pddl export` names it.
fn export(
    domain: &Arc<SourceFile>,
    dast: &irs::syntax::ast::DomainFile,
    lowered: &irs::lower::Lowered,
    member: &Instance,
) -> (String, String) {
    let exported = export_domain(domain, dast, &lowered.domain).unwrap_or_else(|d| panic!("{}", plain(&d)));
    let stem = member_stem(&member.member);
    let name = if stem.is_empty() { member.problem.clone() } else { format!("{}-{stem}", member.problem) };
    let problem = export_problem(&exported, member, &name);
    (exported.text, problem.text)
}

/// export(import(domain, problem)) for PDDL text whose problem has one member.
fn reexport(domain: &str, problem: &str) -> (String, String) {
    let dfile = SourceFile::new("domain.pddl", domain);
    let pfile = SourceFile::new("problem.pddl", problem);
    let d = irs::pddl::parse_domain(&dfile);
    let p = irs::pddl::parse_problem(&pfile);
    assert!(d.diags.is_empty() && p.diags.is_empty(), "{}{}\n{domain}\n{problem}", plain(&d.diags), plain(&p.diags));
    let dast = d.ast.unwrap();
    let unit =
        Unit { domain: Some((dfile.clone(), dast.clone())), problems: vec![(pfile, p.ast.unwrap())], rules: vec![] };
    let lowered = lower_unit(&unit);
    assert!(lowered.diags.iter().all(|d| !d.is_error()), "{}", plain(&lowered.diags));
    let member = lowered.problems[0].instances().remove(0);
    export(&dfile, &dast, &lowered, &member)
}

/// The text after the leading `;` comment lines.
fn body(text: &str) -> String {
    text.lines().skip_while(|line| line.starts_with(';')).map(|line| format!("{line}\n")).collect()
}

#[test]
fn re_exporting_a_bundled_export_gives_it_back() {
    for task in ["serving", "handover", "pouring"] {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("domains").join(task);
        let dfile = SourceFile::new("domain.irsd", std::fs::read_to_string(dir.join("domain.irsd")).unwrap());
        let pfile = SourceFile::new("p.irsp", std::fs::read_to_string(dir.join(format!("{task}.irsp"))).unwrap());
        let d = irs::syntax::parse_domain(&dfile);
        let p = irs::syntax::parse_problem(&pfile);
        let dast = d.ast.unwrap();
        let unit = Unit {
            domain: Some((dfile.clone(), dast.clone())),
            problems: vec![(pfile, p.ast.unwrap())],
            rules: vec![],
        };
        let lowered = lower_unit(&unit);
        let members = lowered.problems[0].instances();
        // The first and the last member: the smallest and the largest of each family.
        for member in [members.first().unwrap(), members.last().unwrap()] {
            let first = export(&dfile, &dast, &lowered, member);
            let second = reexport(&first.0, &first.1);
            assert_eq!(body(&second.0), body(&first.0), "{task} {}: the domain changed on re-export", member.member);
            assert_eq!(body(&second.1), body(&first.1), "{task} {}: the problem changed on re-export", member.member);
            let third = reexport(&second.0, &second.1);
            assert_eq!(third, second, "{task} {}: re-export is not a fixed point", member.member);
        }
    }
}

/// The benchmarks, found as tests/it/pddl.rs finds them.
fn ipc_root() -> Option<PathBuf> {
    ["../shared/benchmarks/ipc", "../../shared/benchmarks/ipc"].iter().map(PathBuf::from).find(|p| p.is_dir())
}

#[test]
fn re_exporting_an_exported_ipc_task_gives_it_back_byte_for_byte() {
    let Some(root) = ipc_root() else {
        eprintln!("skipping: the IPC benchmark folder is absent");
        return;
    };
    let mut dirs: Vec<PathBuf> =
        std::fs::read_dir(root).unwrap().map(|e| e.unwrap().path()).filter(|p| p.is_dir()).collect();
    dirs.sort();
    let mut checked = 0;
    for dir in &dirs {
        let mut problems: Vec<PathBuf> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|e| e == "pddl") && !p.to_string_lossy().contains("domain"))
            .collect();
        problems.sort();
        for problem in &problems {
            let stem = problem.file_stem().unwrap().to_str().unwrap();
            let domain = [
                dir.join(format!("domain_{stem}.pddl")),
                dir.join(format!("{stem}-domain.pddl")),
                dir.join("domain.pddl"),
            ]
            .into_iter()
            .find(|c| c.exists())
            .unwrap();
            let read = |path: &Path| std::fs::read_to_string(path).unwrap();
            let first = reexport(&read(&domain), &read(problem));
            let second = reexport(&first.0, &first.1);
            assert_eq!(second.0, first.0, "{}: the exported domain changed on re-export", domain.display());
            assert_eq!(second.1, first.1, "{}: the exported problem changed on re-export", problem.display());
            checked += 1;
        }
    }
    assert!(checked >= 420, "only {checked} IPC problems checked");
}

/// Two sibling `forall`s over `?o` keep their name: a variable is renamed only when another one
/// is in scope under the same name (which would shadow it).
#[test]
fn sibling_quantifiers_keep_their_variable_names() {
    let domain = "(define (domain d) (:requirements :strips :typing :conditional-effects)
  (:types item)
  (:predicates (p ?o - item) (q ?o - item) (r ?o - item ?w - item))
  (:action a :parameters (?w - item)
    :effect (and (forall (?o - item) (when (p ?o) (q ?o))) (forall (?o - item) (when (q ?o) (not (r ?o ?w)))))))";
    let problem = "(define (problem x) (:domain d) (:objects i - item) (:init (p i)) (:goal (and (q i))))";
    let (text, _) = reexport(domain, problem);
    assert!(
        text.contains("(forall (?o - item) (when (p ?o) (q ?o))) (forall (?o - item) (when (q ?o) (not (r ?o ?w))))"),
        "{text}"
    );
    assert!(!text.contains("?o_2"), "{text}");
}
