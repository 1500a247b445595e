//! Integration tests: PDDL export. Every bundled task is exported, read back with the PDDL
//! reader and planned on both sides: the plans must be the same (modulo the name mapping) at the
//! same cost, and the native validator must accept the re-imported task's plan. IPC tasks make
//! the round trip import → export → import with the same ground task.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use irs::diag::render::plain;
use irs::lower::{lower_unit, Lowered, Unit};
use irs::model::Instance;
use irs::model::Step;
use irs::pddl::export::{export_domain, export_problem, member_stem, DomainExport, ProblemExport};
use irs::plan::ground::{ground, Task};
use irs::plan::search::{search, Algorithm, Heuristic, Options, Outcome};
use irs::source::SourceFile;
use irs::syntax::ast::DomainFile;

use crate::common::{Built, LAMP_DOMAIN, LAMP_PROBLEM};

/// A domain with one problem, parsed and lowered without errors.
struct Side {
    domain_file: Arc<SourceFile>,
    dast: DomainFile,
    lowered: Lowered,
}

fn lowered(
    domain_file: Arc<SourceFile>,
    dast: DomainFile,
    problem: Option<(Arc<SourceFile>, irs::syntax::ast::ProblemFile)>,
) -> Side {
    let unit = Unit {
        domain: Some((Arc::clone(&domain_file), dast.clone())),
        problems: problem.into_iter().collect(),
        rules: vec![],
    };
    let lowered = lower_unit(&unit);
    let errors: Vec<_> = lowered.diags.iter().filter(|d| d.is_error()).cloned().collect();
    assert!(errors.is_empty(), "{}", plain(&errors));
    Side { domain_file, dast, lowered }
}

fn native(task: &str) -> Side {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("domains").join(task);
    let dfile = SourceFile::new("domain.irsd", std::fs::read_to_string(dir.join("domain.irsd")).unwrap());
    let pfile =
        SourceFile::new(format!("{task}.irsp"), std::fs::read_to_string(dir.join(format!("{task}.irsp"))).unwrap());
    let d = irs::syntax::parse_domain(&dfile);
    let p = irs::syntax::parse_problem(&pfile);
    assert!(d.diags.is_empty() && p.diags.is_empty());
    lowered(dfile, d.ast.unwrap(), Some((pfile, p.ast.unwrap())))
}

/// Reads exported (or IPC) PDDL text back; the reader must report nothing.
fn import(domain: &str, problem: &str) -> Side {
    let dfile = SourceFile::new("domain.pddl", domain);
    let pfile = SourceFile::new("problem.pddl", problem);
    let d = irs::pddl::parse_domain(&dfile);
    assert!(d.diags.is_empty(), "{}\n{domain}", plain(&d.diags));
    let p = irs::pddl::parse_problem(&pfile);
    assert!(p.diags.is_empty(), "{}\n{problem}", plain(&p.diags));
    lowered(dfile, d.ast.unwrap(), Some((pfile, p.ast.unwrap())))
}

fn export(side: &Side) -> DomainExport {
    export_domain(&side.domain_file, &side.dast, &side.lowered.domain).unwrap_or_else(|d| panic!("{}", plain(&d)))
}

fn instance(side: &Side) -> Instance {
    side.lowered.problems[0].build(0).unwrap().0
}

fn task(side: &Side, instance: &Instance) -> Task {
    ground(&side.lowered.ir, instance).unwrap()
}

fn plan(task: &Task, algorithm: Algorithm, heuristic: Heuristic) -> (Vec<Step>, f64) {
    let outcome = search(
        task,
        &Options { algorithm, heuristic, budget_nodes: Some(200_000), budget_time: None, budget_memory: None },
    );
    let Outcome::Found { plan, cost, .. } = outcome else { panic!("no plan: {outcome:?}") };
    (plan, cost)
}

fn texts(plan: &[Step]) -> Vec<String> {
    plan.iter().map(Step::text).collect()
}

/// Exports one member, re-imports it, searches both and compares; returns the plan length.
fn round_trip(side: &Side, exported: &DomainExport, member: &Instance) -> usize {
    let problem = export_problem(exported, member, &format!("{}-{}", member.problem, member_stem(&member.member)));
    let back = import(&exported.text, &problem.text);
    let back_instance = &instance(&back);
    let (native_task, back_task) = (task(side, member), task(&back, back_instance));
    assert_eq!(native_task.actions.len(), back_task.actions.len(), "{}: ground actions", member.member);
    let (native_plan, native_cost) = plan(&native_task, Algorithm::Bfs, Heuristic::Blind);
    let (back_plan, back_cost) = plan(&back_task, Algorithm::Bfs, Heuristic::Blind);
    let mapped: Vec<Step> = native_plan.iter().map(|step| problem.names.step(step)).collect();
    assert_eq!(texts(&mapped), texts(&back_plan), "{}", member.member);
    assert_eq!(native_cost, back_cost, "{}", member.member);
    // The re-imported plan, named back, is valid for the native task at the same cost, and
    // valid for the re-imported task too.
    let unmapped = unmap(&problem, &back_plan);
    let native_check = irs::plan::validate::validate(&side.lowered.ir, member, &unmapped);
    assert_eq!(native_check.map(|v| v.cost).map_err(|f| f.to_string()), Ok(native_cost), "{}", member.member);
    let back_check = irs::plan::validate::validate(&back.lowered.ir, back_instance, &back_plan);
    assert_eq!(back_check.map(|v| v.cost).map_err(|f| f.to_string()), Ok(back_cost), "{}", member.member);
    back_plan.len()
}

fn unmap(problem: &ProblemExport, plan: &[Step]) -> Vec<Step> {
    plan.iter()
        .map(|step| Step {
            action: problem.names.original(&step.action).unwrap().to_string(),
            args: step.args.iter().map(|arg| problem.names.original(arg).unwrap().to_string()).collect(),
        })
        .collect()
}

#[test]
fn bundled_tasks_plan_the_same_after_export() {
    // (task, stride): pouring has 165 members, every fourth is enough to cover its glass
    // positions. Members with more than three items (serving) or four glasses (pouring) take
    // seconds each in a debug build; the smaller ones already cover every goal region, tray,
    // glass and jug position.
    for (task_name, stride) in [("serving", 1), ("pouring", 4), ("handover", 1)] {
        let side = native(task_name);
        let exported = export(&side);
        let mut checked = 0;
        for member in side.lowered.problems[0].instances().iter().step_by(stride) {
            let n = member.params.iter().find(|(p, _)| p == "n").map(|(_, v)| v.parse::<usize>().unwrap());
            let glasses = member.params.iter().find(|(p, _)| p == "glasses_at").map(|(_, v)| v.len() - 1);
            if n.is_some_and(|n| n > 3) || glasses.is_some_and(|g| g > 4) {
                continue;
            }
            assert!(round_trip(&side, &exported, member) > 0, "{task_name} {}", member.member);
            checked += 1;
        }
        assert!(checked >= 15, "{task_name}: {checked} members");
    }
}

#[test]
fn serving_export_snapshots() {
    let side = native("serving");
    let exported = export(&side);
    let member = &side.lowered.problems[0]
        .instances()
        .into_iter()
        .find(|i| i.member == "n=2,goal_at=dining,tray_at=counter")
        .unwrap();
    let problem = export_problem(&exported, member, "serving-n2-goal_at-dining-tray_at-counter");
    insta::assert_snapshot!("serving_domain_pddl", exported.text);
    insta::assert_snapshot!("serving_problem_pddl", problem.text);
    assert_eq!(
        exported.requirements,
        [
            ":strips",
            ":typing",
            ":negative-preconditions",
            ":disjunctive-preconditions",
            ":equality",
            ":existential-preconditions",
            ":conditional-effects"
        ]
    );
}

#[test]
fn export_is_deterministic() {
    let side = native("pouring");
    let a = export(&side);
    let b = export(&native("pouring"));
    assert_eq!(a.text, b.text);
    let member = &instance(&side);
    assert_eq!(export_problem(&a, member, "p").text, export_problem(&b, member, "p").text);
}

const SMALL: &str = "domain small
type thing
type place
type spot: place, thing
constant home: place
predicate at(t: thing, p: place)
predicate marked(p: place)
predicate lit(t: thing)
action go(t: thing, a: place, b: place)
  pre at(t, a) and a != b and not marked(b)
  eff not at(t, _), at(t, b)
  cost 3
action mark(p: place)
  pre (exists t: thing: at(t, p)) or p = home
  eff marked(p), forall t: thing where at(t, p): lit(t)
action sweep(p: place)
  pre forall t: thing where at(t, p): lit(t)
  eff forall q: place: (not marked(q), forall t: thing where at(t, q): not lit(t))
";

const SMALL_PROBLEM: &str = "problem p for small
object x: thing
object s: spot
object a: place
init at(x, home), at(s, a)
goal lit(x), marked(a), not marked(home)
";

fn small(domain: &str, problem: &str) -> Side {
    let dfile = SourceFile::new("small.irsd", domain);
    let pfile = SourceFile::new("p.irsp", problem);
    let d = irs::syntax::parse_domain(&dfile);
    let p = irs::syntax::parse_problem(&pfile);
    assert!(d.diags.is_empty() && p.diags.is_empty(), "{}{}", plain(&d.diags), plain(&p.diags));
    lowered(dfile, d.ast.unwrap(), Some((pfile, p.ast.unwrap())))
}

#[test]
fn split_types_costs_quantifiers_and_nested_foralls_survive_export() {
    let side = small(SMALL, SMALL_PROBLEM);
    let exported = export(&side);
    let text = &exported.text;
    // `spot` keeps `place` as its PDDL parent; `thing` becomes a type predicate.
    assert!(text.contains("spot - place"), "{text}");
    assert!(text.contains("(is-thing ?x - object)"), "{text}");
    assert!(text.contains("(increase (total-cost) 3)") && text.contains("(increase (total-cost) 1)"), "{text}");
    assert!(text.contains(":action-costs") && text.contains(":universal-preconditions"), "{text}");
    let member = &instance(&side);
    let problem = export_problem(&exported, member, "p");
    assert!(problem.text.contains("(is-thing s)") && problem.text.contains("(is-thing x)"), "{}", problem.text);
    assert!(problem.text.contains("(:metric minimize (total-cost))"), "{}", problem.text);
    assert!(!problem.text.contains("(is-thing a)"), "{}", problem.text);
    let back = import(text, &problem.text);
    let (native_task, back_task) = (task(&side, member), task(&back, &instance(&back)));
    assert_eq!(native_task.actions.len(), back_task.actions.len());
    for algorithm in [Algorithm::Bfs, Algorithm::Astar] {
        let (native_plan, native_cost) = plan(&native_task, algorithm, Heuristic::Blind);
        let (back_plan, back_cost) = plan(&back_task, algorithm, Heuristic::Blind);
        let mapped: Vec<Step> = native_plan.iter().map(|step| problem.names.step(step)).collect();
        assert_eq!(texts(&mapped), texts(&back_plan), "{algorithm:?}");
        assert_eq!(native_cost, back_cost, "{algorithm:?}");
    }
}

#[test]
fn names_are_lowercased_and_clashes_renamed() {
    let domain = "domain Caps\ntype Box\npredicate Full(b: Box)\npredicate full(b: Box)\naction Fill(b: Box)\n  eff Full(b), full(b)\n";
    let problem = "problem P for Caps\nobject B1: Box\nobject when: Box\ngoal Full(B1), full(when)\n";
    let side = small(domain, problem);
    let exported = export(&side);
    assert!(exported.text.contains("(define (domain caps)"), "{}", exported.text);
    assert!(
        exported.text.contains("(full ?b - box)") && exported.text.contains("(full_2 ?b - box)"),
        "{}",
        exported.text
    );
    let member = &instance(&side);
    let problem = export_problem(&exported, member, "P");
    assert!(problem.text.contains("(define (problem p)"), "{}", problem.text);
    assert!(problem.text.contains("when_ - box"), "{}", problem.text);
    let back = import(&exported.text, &problem.text);
    let (native_plan, _) = plan(&task(&side, member), Algorithm::Bfs, Heuristic::Blind);
    let (back_plan, _) = plan(&task(&back, &instance(&back)), Algorithm::Bfs, Heuristic::Blind);
    let mapped: Vec<Step> = native_plan.iter().map(|step| problem.names.step(step)).collect();
    assert_eq!(texts(&mapped), texts(&back_plan));
    assert_eq!(texts(&back_plan), ["(fill b1)", "(fill when_)"]);
    // A negative goal literal needs a requirement this domain does not declare: the problem does.
    let side = small(domain, "problem Q for Caps\nobject B1: Box\ngoal not Full(B1)\n");
    let problem = export_problem(&export(&side), &instance(&side), "Q");
    assert!(problem.text.contains("(:requirements :negative-preconditions)"), "{}", problem.text);
    assert!(problem.text.contains("(not (full b1))"), "{}", problem.text);
    import(&exported.text, &problem.text);
}

#[test]
fn imported_top_level_when_and_costs_round_trip() {
    let (domain, problem) = (LAMP_DOMAIN, LAMP_PROBLEM);
    let first = import(domain, problem);
    let exported = export(&first);
    assert!(exported.text.contains("(when (on ?l) (not (on ?l)))"), "{}", exported.text);
    assert!(exported.text.contains("(increase (total-cost) 2)"), "{}", exported.text);
    // The domain's name may equal a predicate's, the problem's an object's.
    assert!(
        exported.text.contains("(define (domain lamp)") && exported.text.contains("(lamp ?l)"),
        "{}",
        exported.text
    );
    assert!(exported.requirements.contains(&":negative-preconditions"));
    let written = export_problem(&exported, &instance(&first), "a");
    assert!(written.text.contains("(define (problem a)") && written.text.contains("(lamp a)"), "{}", written.text);
    assert!(!written.text.contains(":requirements"), "{}", written.text);
    let second = import(&exported.text, &written.text);
    let (task1, task2) = (task(&first, &instance(&first)), task(&second, &instance(&second)));
    let (plan1, cost1) = plan(&task1, Algorithm::Astar, Heuristic::Blind);
    let (plan2, cost2) = plan(&task2, Algorithm::Astar, Heuristic::Blind);
    assert_eq!(texts(&plan1), texts(&plan2));
    assert_eq!((cost1, cost2), (4.0, 4.0));
}

#[test]
fn numeric_preconditions_are_a_coded_error() {
    let domain = "domain d\ntype item\npredicate held(o: item)\naction drop(o: item)\n  pre count(x: item where held(x)) >= 2\n  eff not held(o)\n";
    let side = small(domain, "problem p for d\nobject a: item\ninit held(a)\ngoal not held(a)\n");
    let diags = export_domain(&side.domain_file, &side.dast, &side.lowered.domain).unwrap_err();
    assert_eq!(diags.len(), 1);
    assert_eq!(diags[0].code.code, "E0520");
    assert_eq!(diags[0].file.slice(diags[0].primary.span), "count(x: item where held(x)) >= 2");
    assert!(diags[0].help.as_deref().unwrap_or("").contains("count"));
}

// ---------------------------------------------------------------------------------------------
// IPC round trip
// ---------------------------------------------------------------------------------------------

const IPC: &[&str] = &["../shared/benchmarks/ipc", "../../shared/benchmarks/ipc"];

fn ipc_root() -> Option<PathBuf> {
    IPC.iter().map(PathBuf::from).find(|p| p.is_dir())
}

#[test]
fn ipc_tasks_survive_import_export_import() {
    let Some(root) = ipc_root() else {
        eprintln!("skipping: the IPC benchmark folder ({}) is absent", IPC.join(" or "));
        return;
    };
    // (folder, problem, whether to search it: barman's first problem is too big for a debug
    // build's A*, so only its ground task is compared).
    let cases = [
        ("gripper", "prob01.pddl", true),
        ("blocks", "probBLOCKS-4-0.pddl", true),
        ("miconic", "s1-0.pddl", true),
        ("logistics00", "probLOGISTICS-4-0.pddl", false),
        ("barman-opt11-strips", "pfile01-001.pddl", false),
    ];
    let mut solved = 0;
    for (folder, problem_name, solve) in cases {
        let dir = root.join(folder);
        let problem_path = dir.join(problem_name);
        if !problem_path.exists() {
            panic!("missing IPC problem {}", problem_path.display());
        }
        let first = import(
            &std::fs::read_to_string(dir.join("domain.pddl")).unwrap(),
            &std::fs::read_to_string(&problem_path).unwrap(),
        );
        let exported = export(&first);
        let member = &instance(&first);
        let problem = export_problem(&exported, member, &member.problem);
        let second = import(&exported.text, &problem.text);
        // Exporting the re-imported task gives the same bytes: the mapping is a fixpoint on PDDL.
        let again = export(&second);
        assert_eq!(again.text, exported.text, "{folder}");
        assert_eq!(export_problem(&again, &instance(&second), &member.problem).text, problem.text, "{folder}");
        let (task1, task2) = (task(&first, member), task(&second, &instance(&second)));
        assert_eq!(task1.actions.len(), task2.actions.len(), "{folder}: ground actions");
        assert_eq!(task1.facts.len(), task2.facts.len(), "{folder}: facts");
        let names = |task: &Task| {
            task.actions.iter().map(|a| format!("{} {:?} {}", a.name, a.args, a.cost)).collect::<Vec<_>>()
        };
        assert_eq!(names(&task1), names(&task2), "{folder}: ground actions");
        if !solve {
            continue;
        }
        let (plan1, cost1) = plan(&task1, Algorithm::Astar, Heuristic::Hmax);
        let (plan2, cost2) = plan(&task2, Algorithm::Astar, Heuristic::Hmax);
        let mapped: Vec<Step> = plan1.iter().map(|step| problem.names.step(step)).collect();
        assert_eq!(texts(&mapped), texts(&plan2), "{folder}");
        assert_eq!(cost1, cost2, "{folder}");
        // IPC names are already lowercase PDDL names: the export keeps them.
        assert_eq!(texts(&plan1), texts(&plan2), "{folder}");
        solved += 1;
    }
    assert_eq!(solved, 3);
}
