//! Integration tests: pddl.
//!
//! Every IPC benchmark under ../shared/benchmarks/ipc must read without diagnostics and lower
//! without errors; hand-written inputs check the rejected requirements and constructs, bad
//! syntax and the nesting bound.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use irs::diag::render::plain;
use irs::lower::{lower_unit, Unit};
use irs::pddl;
use irs::source::SourceFile;
use irs::syntax::ast::{DomainItem, Effect};

use crate::common::Built;
use crate::common::{lower_pddl, LAMP_DOMAIN, LAMP_PROBLEM};

/// The benchmarks sit beside the main checkout (`../shared`); from a worktree under /work/wt
/// they are one level further up.
const IPC: &[&str] = &["../shared/benchmarks/ipc", "../../shared/benchmarks/ipc"];

fn load(path: &Path) -> Arc<SourceFile> {
    SourceFile::new(path.display().to_string(), std::fs::read_to_string(path).unwrap())
}

/// Each benchmark folder: its domain file and its problems. A folder either has one
/// `domain.pddl` for all problems, or a domain per problem named `domain_P.pddl`/`P-domain.pddl`.
fn benchmark_pairs(dir: &Path) -> Vec<(PathBuf, PathBuf)> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "pddl"))
        .collect();
    files.sort();
    let is_domain = |p: &Path| p.file_name().unwrap().to_str().unwrap().contains("domain");
    let shared = dir.join("domain.pddl");
    let mut pairs = Vec::new();
    for problem in files.iter().filter(|p| !is_domain(p)) {
        let stem = problem.file_stem().unwrap().to_str().unwrap();
        let candidates =
            [dir.join(format!("domain_{stem}.pddl")), dir.join(format!("{stem}-domain.pddl")), shared.clone()];
        let domain = candidates.into_iter().find(|c| c.exists());
        let domain = domain.unwrap_or_else(|| panic!("no domain file for {}", problem.display()));
        pairs.push((domain, problem.clone()));
    }
    pairs
}

#[test]
fn every_ipc_benchmark_reads_and_lowers() {
    let Some(root) = IPC.iter().map(Path::new).find(|p| p.is_dir()) else {
        eprintln!("skipping: the IPC benchmark folder ({}) is absent", IPC.join(" or "));
        return;
    };
    let mut dirs: Vec<PathBuf> =
        std::fs::read_dir(root).unwrap().map(|e| e.unwrap().path()).filter(|p| p.is_dir()).collect();
    dirs.sort();
    assert!(dirs.len() >= 10, "expected the IPC folders, found {dirs:?}");
    let mut problems = 0;
    let mut failures = Vec::new();
    for dir in &dirs {
        let pairs = benchmark_pairs(dir);
        assert!(!pairs.is_empty(), "no problems in {}", dir.display());
        for (domain_path, problem_path) in pairs {
            let domain_file = load(&domain_path);
            let domain = pddl::parse_domain(&domain_file);
            let file = load(&problem_path);
            let problem = pddl::parse_problem(&file);
            for (path, diags) in [(&domain_path, &domain.diags), (&problem_path, &problem.diags)] {
                if !diags.is_empty() {
                    failures.push(format!("{}:\n{}", path.display(), plain(diags)));
                }
            }
            let (Some(domain), Some(problem)) = (domain.ast, problem.ast) else { continue };
            if problem.domain.name != domain.name.name {
                failures.push(format!(
                    "{}: domain name {} != {}",
                    problem_path.display(),
                    problem.domain.name,
                    domain.name.name
                ));
            }
            let unit = Unit { domain: Some((domain_file, domain)), problems: vec![(file, problem)], rules: Vec::new() };
            let lowered = lower_unit(&unit);
            let errors: Vec<_> = lowered.diags.iter().filter(|d| d.is_error()).cloned().collect();
            if !errors.is_empty() {
                failures.push(format!("{}:\n{}", problem_path.display(), plain(&errors)));
            } else if lowered.problems[0].instances().len() != 1 {
                failures.push(format!("{}: not exactly one instance", problem_path.display()));
            } else {
                problems += 1;
            }
        }
    }
    eprintln!("{problems} IPC problems read and lowered");
    assert!(failures.is_empty(), "{} failures:\n{}", failures.len(), failures.join("\n"));
    assert!(problems >= 420, "only {problems} problems found");
}

fn domain_codes(text: &str) -> Vec<&'static str> {
    let file = SourceFile::new("t.pddl", text);
    pddl::parse_domain(&file).diags.iter().map(|d| d.code.code).collect()
}

fn problem_codes(text: &str) -> Vec<&'static str> {
    let file = SourceFile::new("t.pddl", text);
    pddl::parse_problem(&file).diags.iter().map(|d| d.code.code).collect()
}

#[test]
fn unsupported_requirements_are_named() {
    let file = SourceFile::new("t.pddl", "(define (domain d) (:requirements :strips :durative-actions :fluents))");
    let diags = pddl::parse_domain(&file).diags;
    let messages: Vec<_> = diags.iter().map(|d| (d.code.code, d.message.clone())).collect();
    assert_eq!(
        messages,
        vec![
            ("E0502", "unsupported PDDL requirement `:durative-actions`".to_string()),
            ("E0502", "unsupported PDDL requirement `:fluents`".to_string()),
        ]
    );
    assert!(diags[0].help.as_deref().unwrap().contains(":conditional-effects"));
    assert!(domain_codes("(define (domain d) (:requirements :adl :typing :action-costs))").is_empty());
    assert_eq!(problem_codes("(define (problem p) (:domain d) (:requirements :derived-predicates))"), ["E0502"]);
}

#[test]
fn bad_syntax_is_reported_with_spans() {
    let text = "(define (domain d) (:predicates (p ?x))";
    let file = SourceFile::new("t.pddl", text);
    let parsed = pddl::parse_domain(&file);
    assert_eq!(parsed.diags.len(), 1);
    assert_eq!(parsed.diags[0].code.code, "E0501");
    assert_eq!(parsed.diags[0].primary.span.start, 0);
    // The unclosed list is repaired, so the predicate is still read.
    assert_eq!(parsed.ast.unwrap().items.len(), 1);
    assert_eq!(domain_codes("(define (domain d)))"), ["E0501"]);
    assert_eq!(domain_codes("(define (problem d))"), ["E0501"]);
    assert_eq!(domain_codes(""), ["E0501"]);
    assert_eq!(domain_codes("(define (domain d) (:derived (p ?x) (q ?x)))"), ["E0503"]);
    assert_eq!(domain_codes("(define (domain d) (:predicates (p ?x - (either a b))))"), ["E0503"]);
    assert_eq!(domain_codes("(define (domain d) (:predicates (p x)))"), ["E0501"]);
    assert_eq!(problem_codes("(define (problem p) (:domain d) (:goal (or (p a) (q b))))"), ["E0503"]);
    assert_eq!(problem_codes("(define (problem p) (:goal (p a)))"), ["E0501"]);
}

#[test]
fn numeric_fluents_beyond_static_costs_are_rejected() {
    // Functions of objects are read as static cost tables (a member's numeric table).
    let base = "(define (domain d) (:requirements :action-costs) (:functions (total-cost) - number (fuel ?x)))";
    assert!(domain_codes(base).is_empty());
    let computed = "(define (domain d) (:action a :parameters (?x) :effect (increase (total-cost) (f ?x))))";
    assert!(domain_codes(computed).is_empty());
    let arithmetic = "(define (domain d) (:action a :parameters (?x) :effect (increase (total-cost) (+ (f ?x) 1))))";
    assert_eq!(domain_codes(arithmetic), ["E0505"]);
    let fluent = "(define (domain d) (:action a :parameters (?x) :effect (increase (fuel ?x) 1)))";
    assert_eq!(domain_codes(fluent), ["E0505"]);
    assert_eq!(domain_codes("(define (domain d) (:functions (level)))"), ["E0505"]);
    let compare = "(define (domain d) (:action a :parameters (?x) :precondition (> (f ?x) 1) :effect (p ?x)))";
    let file = SourceFile::new("t.pddl", compare);
    let parsed = pddl::parse_domain(&file);
    assert_eq!(parsed.diags.iter().map(|d| d.code.code).collect::<Vec<_>>(), ["E0505"]);
    // The action is dropped rather than kept without its precondition.
    assert!(parsed.ast.unwrap().items.is_empty());
    let init =
        "(define (problem p) (:domain d) (:init (= (total-cost) 0) (= (fuel a) 3)) (:metric minimize (total-cost)))";
    assert!(problem_codes(init).is_empty());
    assert_eq!(problem_codes("(define (problem p) (:domain d) (:init (= (total-cost) 4)))"), ["E0505"]);
    assert_eq!(problem_codes("(define (problem p) (:domain d) (:init (= (fuel a) -1)))"), ["E0505"]);
    assert_eq!(problem_codes("(define (problem p) (:domain d) (:metric maximize (total-cost)))"), ["E0503"]);
}

/// A road network whose drive cost is a static function, plus a free action.
const ROADS: &str = "(define (domain roads) (:requirements :typing :action-costs)
  (:types place)
  (:predicates (at ?p - place) (road ?a ?b - place) (honked))
  (:functions (total-cost) - number (length ?a ?b - place) - number)
  (:action drive :parameters (?a ?b - place)
    :precondition (and (at ?a) (road ?a ?b))
    :effect (and (not (at ?a)) (at ?b) (increase (total-cost) (length ?a ?b))))
  (:action honk :parameters () :effect (honked)))";

const ROADS_PROBLEM: &str = "(define (problem trip) (:domain roads) (:objects a b c - place)
  (:init (at a) (road a b) (road b c) (road a c) (= (length a b) 2) (= (length b c) 3)
         (= (length a c) 7) (= (total-cost) 0))
  (:goal (and (at c) (honked))) (:metric minimize (total-cost)))";

#[test]
fn costs_read_from_static_functions_are_per_grounding() {
    let (_, lowered) = lower_pddl(ROADS, ROADS_PROBLEM);
    let instance = &lowered.problems[0].instances()[0];
    let task = irs::plan::ground::ground(&lowered.ir, instance).unwrap();
    let costs: Vec<(String, f64)> =
        task.actions.iter().map(|a| (format!("{} {}", a.name, a.args.join(" ")), a.cost)).collect();
    // No binding of `drive` without a road, and `honk` is free: it has no `increase`.
    assert_eq!(
        costs,
        [
            ("drive a b".to_string(), 2.0),
            ("drive a c".to_string(), 7.0),
            ("drive b c".to_string(), 3.0),
            ("honk ".to_string(), 0.0)
        ]
    );
    use irs::plan::search::{search, Algorithm, Heuristic, Options, Outcome};
    let options = Options {
        algorithm: Algorithm::Astar,
        heuristic: Heuristic::Hmax,
        budget_nodes: Some(100),
        budget_time: None,
        budget_memory: None,
    };
    let Outcome::Found { plan, cost, .. } = search(&task, &options) else { panic!("no plan") };
    assert_eq!(cost, 5.0);
    let text: Vec<String> = plan.iter().map(|s| s.text()).collect();
    assert_eq!(text, ["(drive a b)", "(drive b c)", "(honk)"]);
    assert_eq!(validate_pddl(ROADS, ROADS_PROBLEM, "(drive a b)\n(drive b c)\n(honk)\n"), Ok(5.0));
    assert_eq!(validate_pddl(ROADS, ROADS_PROBLEM, "(honk)\n(drive a c)\n"), Ok(7.0));
    assert!(validate_pddl(ROADS, ROADS_PROBLEM, "(drive b c)\n").is_err());
}

#[test]
fn function_values_are_in_the_members_numeric_table() {
    let (_, lowered) = lower_pddl(ROADS, ROADS_PROBLEM);
    let instance = &lowered.problems[0].instances()[0];
    let names = |args: &[&str]| args.iter().map(|a| a.to_string()).collect::<Vec<_>>();
    let table: Vec<(String, Vec<String>, f64)> =
        instance.values.iter().map(|(f, args, v)| (f.to_string(), args.to_vec(), v)).collect();
    assert_eq!(
        table,
        [
            ("length".to_string(), names(&["a", "b"]), 2.0),
            ("length".to_string(), names(&["a", "c"]), 7.0),
            ("length".to_string(), names(&["b", "c"]), 3.0),
        ]
    );
    assert_eq!(instance.values.get("length", &names(&["c", "a"])), None);
    // The grounder and the validator charge from the table, not from the `fn-value` object names:
    // a table that says otherwise changes both costs alike.
    let mut changed = instance.clone();
    changed.values.insert("length", names(&["a", "c"]), 1.5);
    let task = irs::plan::ground::ground(&lowered.ir, &changed).unwrap();
    let drive_ac = task.actions.iter().find(|a| a.name == "drive" && a.args == names(&["a", "c"])).unwrap();
    assert_eq!(drive_ac.cost, 1.5);
    let plan = irs::plan::validate::parse_plan("(honk)\n(drive a c)\n").unwrap();
    assert_eq!(irs::plan::validate::validate(&lowered.ir, &changed, &plan).map(|v| v.cost), Ok(1.5));
    // Our own languages have no function values.
    let (_, native) = crate::common::lower_text(
        crate::common::ROOMS,
        "problem p for rooms\nobject r1: room\ninit at(r1)\ngoal at(r1)\n",
    );
    assert!(native.problems[0].instances()[0].values.is_empty());
}

#[test]
fn deep_nesting_is_rejected_without_crashing() {
    let depth = 100_000;
    let text = format!("(define (domain d) (:action a :precondition {}{}))", "(and ".repeat(depth), ")".repeat(depth));
    assert_eq!(domain_codes(&text), ["E0504"]);
    let fine = format!(
        "(define (domain d) (:predicates (p)) (:action a :precondition {}(p){}))",
        "(not (and ".repeat(47),
        "))".repeat(47)
    );
    let file = SourceFile::new("t.pddl", fine);
    let parsed = pddl::parse_domain(&file);
    assert!(parsed.diags.is_empty(), "{}", plain(&parsed.diags));
    // An AST as deep as the limit allows also lowers without exhausting the stack.
    let unit = Unit { domain: Some((Arc::clone(&file), parsed.ast.unwrap())), problems: Vec::new(), rules: Vec::new() };
    assert!(lower_unit(&unit).diags.iter().all(|d| !d.is_error()));
}

#[test]
fn actions_map_to_our_ast() {
    let text = "; a comment\n(DEFINE (DOMAIN Demo)
      (:requirements :strips :typing :equality :conditional-effects :action-costs)
      (:types ball room - object heavy - ball either-t - (either ball room))
      (:constants hall - room)
      (:predicates (at ?b - ball ?r - room) (in ?b - ball) (lit ?r - room))
      (:functions (total-cost) - number)
      (:action Move :parameters (?b - ball ?from ?to - room)
        :precondition (and (at ?b ?from) (not (= ?from ?to)) (imply (lit ?to) (in ?b)))
        :effect (and (at ?b ?to) (not (at ?b ?from)) (increase (total-cost) 3)
                     (when (lit ?to) (not (in ?b)))
                     (forall (?r - room) (when (lit ?r) (not (lit ?r)))))))";
    let file = SourceFile::new("t.pddl", text);
    let parsed = pddl::parse_domain(&file);
    assert!(parsed.diags.is_empty(), "{}", plain(&parsed.diags));
    let domain = parsed.ast.unwrap();
    assert_eq!(domain.name.name, "demo");
    let types: Vec<_> = domain
        .items
        .iter()
        .filter_map(|i| match i {
            DomainItem::Type(t) => {
                Some((t.name.name.clone(), t.supertypes.iter().map(|s| s.name.clone()).collect::<Vec<_>>()))
            }
            _ => None,
        })
        .collect();
    assert_eq!(
        types,
        vec![
            ("ball".to_string(), vec![]),
            ("room".to_string(), vec![]),
            ("heavy".to_string(), vec!["ball".to_string()]),
            ("either-t".to_string(), vec!["ball".to_string(), "room".to_string()]),
        ]
    );
    let preds: Vec<_> = domain
        .items
        .iter()
        .filter_map(|i| match i {
            DomainItem::Predicate(p) => Some(p.name.name.clone()),
            _ => None,
        })
        .collect();
    assert_eq!(preds, ["at", "in_", "lit"]);
    let action = domain
        .items
        .iter()
        .find_map(|i| match i {
            DomainItem::Action(a) => Some(a),
            _ => None,
        })
        .unwrap();
    assert_eq!(action.name.name, "move");
    assert_eq!(
        action.params.iter().map(|p| (p.name.name.as_str(), p.ty.name.as_str())).collect::<Vec<_>>(),
        [("b", "ball"), ("from", "room"), ("to", "room")]
    );
    assert_eq!(action.cost.as_ref().map(|c| (c.value, c.int)), Some((3.0, true)));
    assert_eq!(action.effects.len(), 4);
    assert!(matches!(&action.effects[2], Effect::Forall { vars, filter: Some(_), .. } if vars.is_empty()));
    assert!(matches!(&action.effects[3], Effect::Forall { vars, filter: Some(_), .. } if vars.len() == 1));
    // The whole thing lowers against a small problem.
    let problem_text = "(define (problem p1) (:domain demo) (:objects b1 - heavy kitchen - room)
      (:init (at b1 hall) (lit kitchen) (= (total-cost) 0))
      (:goal (and (at b1 kitchen) (not (in b1)))) (:metric minimize (total-cost)))";
    let problem_file = SourceFile::new("p.pddl", problem_text);
    let parsed = pddl::parse_problem(&problem_file);
    assert!(parsed.diags.is_empty(), "{}", plain(&parsed.diags));
    let unit = Unit {
        domain: Some((Arc::clone(&file), domain)),
        problems: vec![(problem_file, parsed.ast.unwrap())],
        rules: Vec::new(),
    };
    let lowered = lower_unit(&unit);
    assert!(lowered.diags.iter().all(|d| !d.is_error()), "{}", plain(&lowered.diags));
    let instance = &lowered.problems[0].instances()[0];
    assert_eq!(instance.init.len(), 2);
    assert_eq!(instance.goal.len(), 2);
}

#[test]
fn truncated_benchmarks_never_crash_and_report_errors() {
    let Some(root) = IPC.iter().map(Path::new).find(|p| p.is_dir()) else {
        eprintln!("skipping: the IPC benchmark folder ({}) is absent", IPC.join(" or "));
        return;
    };
    let mut checked = 0;
    for entry in std::fs::read_dir(root).unwrap() {
        let domain = entry.unwrap().path().join("domain.pddl");
        if !domain.exists() {
            continue;
        }
        let text = std::fs::read_to_string(&domain).unwrap();
        // Cutting inside the `define` form always leaves an unclosed list, so every cut must
        // report at least one diagnostic, and none may panic.
        let body_start = text.find("(define").unwrap() + 1;
        for cut in (body_start..text.trim_end().len() - 1).step_by(97) {
            let Some(prefix) = text.get(..cut) else { continue };
            let file = SourceFile::new("cut.pddl", prefix);
            assert!(!pddl::parse_domain(&file).diags.is_empty(), "{} cut at {cut}", domain.display());
            let _ = pddl::parse_problem(&file);
            checked += 1;
        }
    }
    assert!(checked > 50, "only {checked} cuts checked");
}

#[test]
fn pddl_paths_are_recognised() {
    assert!(pddl::is_pddl_path("ipc/blocks/domain.pddl"));
    assert!(pddl::is_pddl_path("P01.PDDL"));
    assert!(!pddl::is_pddl_path("domains/serving/serving.irsd"));
    assert!(!pddl::is_pddl_path("pddl"));
}

/// Reads a PDDL domain and problem from text, lowers them and validates `plan` (IPC plan format).
fn validate_pddl(domain: &str, problem: &str, plan: &str) -> Result<f64, String> {
    let (_, lowered) = lower_pddl(domain, problem);
    let steps = irs::plan::validate::parse_plan(plan).unwrap();
    irs::plan::validate::validate(&lowered.ir, &lowered.problems[0].instances()[0], &steps)
        .map(|ok| ok.cost)
        .map_err(|failure| failure.to_string())
}

#[test]
fn an_imported_ipc_task_validates_its_optimal_plan() {
    let Some(root) = IPC.iter().map(Path::new).find(|p| p.is_dir()) else {
        eprintln!("skipping: the IPC benchmark folder ({}) is absent", IPC.join(" or "));
        return;
    };
    let domain = std::fs::read_to_string(root.join("gripper/domain.pddl")).unwrap();
    let problem = std::fs::read_to_string(root.join("gripper/prob01.pddl")).unwrap();
    // An 11-step plan: REFERENCE.tsv's optimal cost for gripper prob01.
    let mut plan = String::new();
    for pair in [["ball1", "ball2"], ["ball3", "ball4"]] {
        plan.push_str(&format!("(pick {} rooma left)\n(pick {} rooma right)\n", pair[0], pair[1]));
        plan.push_str("(move rooma roomb)\n");
        plan.push_str(&format!("(drop {} roomb left)\n(drop {} roomb right)\n", pair[0], pair[1]));
        if pair[0] == "ball1" {
            plan.push_str("(move roomb rooma)\n");
        }
    }
    assert_eq!(validate_pddl(&domain, &problem, &plan), Ok(11.0));
    let wrong = plan.replacen("(pick ball1 rooma left)\n", "", 1);
    let failure = validate_pddl(&domain, &problem, &wrong).unwrap_err();
    assert!(failure.starts_with("step 3 `(drop ball1 roomb left)`"), "{failure}");
}

#[test]
fn conditional_effects_and_costs_keep_their_pddl_meaning() {
    let (domain, problem) = (LAMP_DOMAIN, LAMP_PROBLEM);
    // Both `when` conditions are read in the state before the action, so each toggle flips.
    assert_eq!(validate_pddl(domain, problem, "(toggle a)\n(toggle b)\n"), Ok(4.0));
    assert!(validate_pddl(domain, problem, "(toggle a)\n(toggle a)\n(toggle b)\n").is_err());
}

/// `REFERENCE.tsv`: (domain folder, problem file) → the optimal cost, where LM-cut proved one.
fn optimal_costs(root: &Path) -> std::collections::BTreeMap<(String, String), f64> {
    let text = std::fs::read_to_string(root.join("REFERENCE.tsv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split('\t').collect();
    let column = header.iter().position(|h| *h == "opt_cost_lmcut_8s").unwrap();
    lines
        .filter_map(|line| {
            let cols: Vec<&str> = line.split('\t').collect();
            Some(((cols[0].to_string(), cols[1].to_string()), cols.get(column)?.parse().ok()?))
        })
        .collect()
}

/// Limits of the IPC check, small enough for a debug build of the whole suite on two cores:
/// problem files up to this size are grounded (larger ones, the big satellite and rovers
/// problems, take seconds each unoptimised; they still read and lower above)...
const MAX_PROBLEM_BYTES: u64 = 6_000;
/// ...A* runs on tasks up to this many ground actions (its cost is the children's evaluations)...
const ASTAR_MAX_ACTIONS: usize = 500;
const ASTAR_NODES: u64 = 500;
/// ...and lazy greedy search, one evaluation per expansion, on every grounded task.
const GBFS_NODES: u64 = 500;

/// Every IPC problem up to [`MAX_PROBLEM_BYTES`] grounds; A* with h_max and with LM-cut and lazy
/// greedy search with h_FF, within their node budgets, find plans that the validator (which does
/// not use the grounder) accepts at the cost the search reports, and A*'s cost is REFERENCE.tsv's
/// optimum. Returns (problems grounded, A* plans with h_max, GBFS plans, A* costs compared with
/// the optimum, A* plans with LM-cut), or `None` when the benchmarks are absent.
fn ipc_check(domains: &[&str]) -> Option<(usize, usize, usize, usize, usize)> {
    use irs::plan::search::{search, Algorithm, Heuristic, Options, Outcome};
    let Some(root) = IPC.iter().map(Path::new).find(|p| p.is_dir()) else {
        eprintln!("skipping: the IPC benchmark folder ({}) is absent", IPC.join(" or "));
        return None;
    };
    let optimal = optimal_costs(root);
    let dirs: Vec<PathBuf> = domains.iter().map(|d| root.join(d)).collect();
    let mut report = Vec::new();
    let (mut total, mut astar_total, mut gbfs_total, mut optimal_checked, mut lmcut_total) = (0, 0, 0, 0, 0);
    for dir in &dirs {
        let name = dir.file_name().unwrap().to_str().unwrap().to_string();
        let (mut problems, mut astar_solved, mut gbfs_solved, mut lmcut_solved) = (0, 0, 0, 0);
        let started = std::time::Instant::now();
        for (domain_path, problem_path) in benchmark_pairs(dir) {
            if std::fs::metadata(&problem_path).unwrap().len() > MAX_PROBLEM_BYTES {
                continue;
            }
            let file_name = problem_path.file_name().unwrap().to_str().unwrap().to_string();
            let domain_file = load(&domain_path);
            let problem_file = load(&problem_path);
            let domain_ast = pddl::parse_domain(&domain_file).ast.unwrap();
            let problem_ast = pddl::parse_problem(&problem_file).ast.unwrap();
            let unit = Unit {
                domain: Some((domain_file, domain_ast.clone())),
                problems: vec![(problem_file, problem_ast)],
                rules: Vec::new(),
            };
            let lowered = lower_unit(&unit);
            let instance = &lowered.problems[0].instances()[0];
            let task =
                irs::plan::ground::ground(&lowered.ir, instance).unwrap_or_else(|e| panic!("{name}/{file_name}: {e}"));
            if problems == 0 {
                // Grounding is deterministic: fact ids decide the heuristics' tie-breaking.
                let again = irs::plan::ground::ground(&lowered.ir, instance).unwrap();
                assert_eq!(again.facts, task.facts, "{name}/{file_name}: fact order differs");
            }
            problems += 1;
            let runs = [
                (Algorithm::Astar, Heuristic::Hmax, ASTAR_NODES),
                (Algorithm::Astar, Heuristic::Lmcut, ASTAR_NODES),
                (Algorithm::Gbfs, Heuristic::Hff, GBFS_NODES),
            ];
            for (algorithm, heuristic, nodes) in runs {
                if algorithm == Algorithm::Astar && task.actions.len() > ASTAR_MAX_ACTIONS {
                    continue;
                }
                let options =
                    Options { algorithm, heuristic, budget_nodes: Some(nodes), budget_time: None, budget_memory: None };
                let outcome = search(&task, &options);
                let Outcome::Found { plan, cost, .. } = outcome else {
                    assert!(matches!(outcome, Outcome::Budget { .. }), "{name}/{file_name}: {outcome:?}");
                    continue;
                };
                let checked = irs::plan::validate::validate(&lowered.ir, instance, &plan)
                    .map(|valid| valid.cost)
                    .map_err(|failure| failure.to_string());
                assert_eq!(checked, Ok(cost), "{name}/{file_name} {algorithm:?}: the validator disagrees");
                let best = optimal.get(&(name.clone(), file_name.clone()));
                if algorithm == Algorithm::Astar {
                    match heuristic {
                        Heuristic::Lmcut => lmcut_solved += 1,
                        _ => astar_solved += 1,
                    }
                    if let Some(best) = best {
                        assert_eq!(cost, *best, "{name}/{file_name}: A* with {heuristic:?} is not optimal");
                        optimal_checked += 1;
                    }
                } else {
                    gbfs_solved += 1;
                    assert!(best.is_none_or(|b| cost >= *b), "{name}/{file_name}: cheaper than optimal");
                }
            }
        }
        let seconds = started.elapsed().as_secs_f64();
        report.push(format!(
            "{name}: {problems} problems, A* {astar_solved}, A* LM-cut {lmcut_solved}, GBFS {gbfs_solved} ({seconds:.1} s, {optimal_checked} optimal so far)"
        ));
        total += problems;
        astar_total += astar_solved;
        gbfs_total += gbfs_solved;
        lmcut_total += lmcut_solved;
    }
    eprintln!("{}", report.join("\n"));
    Some((total, astar_total, gbfs_total, optimal_checked, lmcut_total))
}

/// Each group checks its counts against what the budgets solve today (node budgets make them
/// deterministic), so a regression in search or heuristic quality fails here.
fn ipc_group(domains: &[&str], floor: (usize, usize, usize, usize, usize)) {
    let Some((total, astar, gbfs, optimal, lmcut)) = ipc_check(domains) else { return };
    assert_eq!(total, floor.0, "problems grounded");
    assert!(astar >= floor.1, "A* solved {astar}, expected at least {}", floor.1);
    assert!(gbfs >= floor.2, "GBFS solved {gbfs}, expected at least {}", floor.2);
    assert!(optimal >= floor.3, "{optimal} optimal costs checked, expected at least {}", floor.3);
    assert!(lmcut >= floor.4, "A* with LM-cut solved {lmcut}, expected at least {}", floor.4);
}

#[test]
fn ipc_plans_validate_strips_group() {
    ipc_group(&["blocks", "gripper", "logistics00", "miconic", "visitall-opt11-strips"], (153, 28, 138, 28, 79));
}

#[test]
fn ipc_plans_validate_transport_group() {
    ipc_group(&["depot", "rovers", "satellite"], (49, 3, 35, 3, 10));
}

#[test]
fn ipc_plans_validate_cost_group() {
    ipc_group(&["barman-opt11-strips", "childsnack-opt14-strips", "elevators-opt08-strips"], (70, 0, 21, 0, 1));
}
