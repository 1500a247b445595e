//! Integration tests: `irsc cpg` and the bundled dataset (regeneration, labels against the
//! reference formulas, durability, sharding, merging, exit codes).

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use irs::cpg::features;
use irs::cpg::row::{Feature, Row};
use irs::cpg::run::{self, Inputs, Settings};
use irs::decide::{decide, Strategy};
use irs::fmt::print_rules;
use irs::ir::RuleSet;
use irs::lower::eval::World;
use irs::lower::{lower_unit, Lowered, Unit};
use irs::plan::effort;
use irs::plan::search::Options;
use irs::plan::validate::{parse_plan, validate};
use irs::source::SourceFile;
use irs::syntax::{parse_domain, parse_problem, parse_rules};

use crate::cli::{root, Sandbox};
use crate::common::bundled;
use crate::common::Built;
use crate::effort::{HANDOVER_USE, SERVING_USE};

const TASKS: &[&str] = &["serving", "pouring", "handover"];

/// The committed dataset of a bundled task.
fn data_path(task: &str) -> PathBuf {
    root().join(format!("domains/{task}/data/{task}.jsonl"))
}

fn committed(task: &str) -> Vec<Row> {
    let text = std::fs::read_to_string(data_path(task)).unwrap();
    text.lines().map(|line| Row::from_line(line).unwrap()).collect()
}

/// The dataset of a bundled task as `irsc cpg DOMAIN FAMILY -o FILE` computes it (reference
/// effort, breadth-first search, seed 0, two workers), as file text.
fn generate(task: &str) -> String {
    generate_with(task, Options::default())
}

fn generate_with(task: &str, search: Options) -> String {
    let mut loaded = bundled(task);
    // Lowering builds no member; the job builds every one before it plans, and so does this.
    assert!(loaded.lowered.problems[0].build_first(irs::cpg::job::MAX_MEMBERS).is_empty());
    let inputs = Inputs { ir: &loaded.lowered.ir };
    let families = [&loaded.lowered.problems[0]];
    let scenarios = run::scenarios(&families);
    let settings = Settings { search, seed: 0, motion: None };
    let mut text = String::new();
    run::generate(inputs, &scenarios, &settings, 2, |row| {
        text.push_str(&row.to_line().unwrap());
        text.push('\n');
        Ok::<(), ()>(())
    })
    .unwrap();
    text
}

/// A* with LM-cut finds, on every bundled member, the plans breadth-first search found (both
/// optimal in unit cost; A* breaks ties by lower h, then first generated), so the efforts and
/// labels are the committed ones too: only the search fields of the rows differ.
/// docs/reference/dataset.md records the comparison and its timing.
#[test]
fn astar_with_lmcut_reproduces_the_bundled_plans_and_labels() {
    use irs::plan::search::{Algorithm, Heuristic};
    let options = Options { algorithm: Algorithm::Astar, heuristic: Heuristic::Lmcut, ..Options::default() };
    for task in TASKS {
        let text = generate_with(task, options.clone());
        let rows: Vec<Row> = text.lines().map(|line| Row::from_line(line).unwrap()).collect();
        let committed = committed(task);
        assert_eq!(rows.len(), committed.len(), "{task}");
        for (row, old) in rows.iter().zip(&committed) {
            assert_eq!(row.id, old.id);
            assert_eq!((&row.plan_without, &row.plan_with), (&old.plan_without, &old.plan_with), "{}", row.id);
            assert_eq!(
                (row.effort_without, row.effort_with, row.label),
                (old.effort_without, old.effort_with, old.label)
            );
            assert_eq!((row.search, row.heuristic), (Algorithm::Astar, Heuristic::Lmcut));
        }
    }
}

/// Regenerates every bundled dataset and compares it byte for byte with the committed file
/// (`IRS_UPDATE_DATA=1 cargo test bundled_dataset` rewrites them instead). In a debug build the
/// 63 five-glass pouring members take most of this test's half a minute.
#[test]
fn bundled_dataset_regenerates_byte_identically() {
    for task in TASKS {
        let text = generate(task);
        let path = data_path(task);
        if std::env::var_os("IRS_UPDATE_DATA").is_some() {
            std::fs::create_dir_all(path.parent().unwrap()).unwrap();
            std::fs::write(&path, &text).unwrap();
            continue;
        }
        let old = std::fs::read_to_string(&path).unwrap_or_default();
        let what = format!("{} (regenerate with `IRS_UPDATE_DATA=1 cargo test bundled_dataset`)", path.display());
        assert_same(&text, &old, &what);
    }
}

/// Compares two dataset texts, naming the first differing line instead of printing both.
fn assert_same(found: &str, expected: &str, what: &str) {
    if found != expected {
        let line = found.lines().zip(expected.lines()).position(|(a, b)| a != b);
        panic!(
            "{what}: the texts differ (first differing line: {line:?}; {} vs {} lines)",
            found.lines().count(),
            expected.lines().count()
        );
    }
}

fn used(rows: &[Row]) -> Vec<&str> {
    let mut used: Vec<&str> =
        rows.iter().filter(|row| row.label == Some(1)).map(|row| row.id.split_once('/').unwrap().1).collect();
    used.sort_unstable();
    used
}

/// The committed labels are the reference formulas' (benches/reference_labels.py evaluates the
/// closed forms of reference-implementation.md §3.4 on the reference coordinates): the same
/// member sets as tests/it/effort.rs, and the pouring counts on our 165 members.
#[test]
fn bundled_labels_are_the_reference_formulas() {
    let serving = committed("serving");
    assert_eq!(serving.len(), 45);
    assert_eq!(used(&serving), SERVING_USE);
    let pouring = committed("pouring");
    assert_eq!(pouring.len(), 165);
    assert_eq!(used(&pouring).len(), 139);
    let handover = committed("handover");
    assert_eq!(handover.len(), 15);
    assert_eq!(used(&handover), HANDOVER_USE);
    let ett: BTreeMap<&str, f64> = serving.iter().map(|row| (row.id.as_str(), row.ite.unwrap())).collect();
    for (n, expected) in [(1, 2.793), (2, -0.198), (3, -3.045), (4, -5.756), (5, -8.337)] {
        let found = ett[format!("serving/n={n},goal_at=dining,tray_at=counter").as_str()];
        assert!((found - expected).abs() < 0.001, "n={n}: ITE {found}, the closed form gives {expected}");
    }
}

/// Every committed row is consistent on its own terms, checked with the independent validator
/// and a fresh effort computation: both plans are valid for the member, the one without the
/// auxiliary objects never names them and the other does, the efforts are those of the plans,
/// ITE is their difference and the label its sign.
#[test]
fn bundled_rows_are_consistent_with_their_plans() {
    for task in TASKS {
        let loaded = bundled(task);
        let instances = &loaded.lowered.problems[0].instances();
        for row in committed(task) {
            let instance = instances.iter().find(|i| row.id == format!("{}/{}", row.problem, i.member)).unwrap();
            assert_eq!(row.params.0, instance.params, "{}", row.id);
            assert!(!row.auxiliary.is_empty(), "{}", row.id);
            let mut efforts = Vec::new();
            for (plan, with) in [(&row.plan_without, false), (&row.plan_with, true)] {
                let steps = parse_plan(&plan.join("\n")).unwrap();
                validate(&loaded.lowered.ir, instance, &steps)
                    .unwrap_or_else(|failure| panic!("{} (with: {with}): {failure}", row.id));
                let names = steps.iter().any(|s| s.args.iter().any(|a| row.auxiliary.contains(a)));
                assert_eq!(names, with, "{}: the plan with: {with} names the auxiliary objects: {names}", row.id);
                efforts.push(effort::reference(&loaded.lowered.ir, instance, &steps).unwrap());
            }
            assert_eq!((row.effort_without, row.effort_with), (Some(efforts[0]), Some(efforts[1])), "{}", row.id);
            let ite = efforts[1] - efforts[0];
            assert_eq!(row.ite, Some(ite), "{}", row.id);
            assert_eq!(row.label, Some(u8::from(ite < 0.0)), "{}", row.id);
            assert_eq!((row.outcome_without.as_str(), row.outcome_with.as_str()), ("found", "found"));
            assert_eq!((row.effort_kind.as_str(), row.search.as_str(), row.seed), ("reference", "bfs", 0));
        }
    }
}

#[test]
fn committed_rows_round_trip_byte_identically() {
    for task in TASKS {
        let text = std::fs::read_to_string(data_path(task)).unwrap();
        for line in text.lines() {
            let again = Row::from_line(line).unwrap().to_line().unwrap();
            assert!(again == line, "{task}: a row does not round trip: {}", &line[..80]);
        }
    }
}

fn feature(row: &Row, name: &str) -> Feature {
    *row.features.get(name).unwrap_or_else(|| panic!("{}: no feature `{name}`", row.id))
}

/// Checks the binary features of a row.
fn assert_binary(row: &Row, expected: &[(&str, bool)]) {
    for (name, value) in expected {
        assert_eq!(feature(row, name), Feature::Binary(*value), "{}: `{name}`", row.id);
    }
}

fn row_of<'a>(rows: &'a [Row], id: &str) -> &'a Row {
    rows.iter().find(|row| row.id == id).unwrap_or_else(|| panic!("no row `{id}`"))
}

/// The reference schema's features, in its vocabulary through the scenes' `alias` items, and
/// the features read off the knowledge graph.
#[test]
fn features_follow_the_reference_schema() {
    let serving = committed("serving");
    let row = row_of(&serving, "serving/n=3,goal_at=dining,tray_at=kitchen");
    assert_binary(
        row,
        &[
            ("obj0 on table_south", true),
            ("obj2 on table_south", true),
            ("obj2 on table_north", false),
            ("tray on table_east", true),
            ("tray on table_south", false),
            ("goal at table_north", true),
            ("goal at table_south", false),
            ("is_helper_exist", false),
            ("action_carry", true),
            ("init on(kitchen_table, tray)", true),
            ("goal on(dining_goal, obj1)", true),
        ],
    );
    assert_eq!(feature(row, "count(o: item)"), Feature::Number(3.0));
    assert!(row.features.get("obj3 on table_south").is_none(), "only the member's own objects have features");
    // The tray at (1.9, 1.9, 0.75) and the dining goal at (-1.7, 0, 0.67) in serving.irsp.
    let Feature::Number(distance) = feature(row, "distance(tray, dining_goal)") else { panic!() };
    assert!((distance - (3.6f64 * 3.6 + 1.9 * 1.9 + 0.08 * 0.08).sqrt()).abs() < 1e-6, "{distance}");

    let pouring = committed("pouring");
    let row = row_of(&pouring, "pouring/glasses_at=t13,jug_at=t2");
    assert_binary(
        row,
        &[
            ("obj0 on table_south", true),
            ("obj1 on table_west", true),
            ("obj1 on table_south", false),
            ("jug on table_north", true),
            ("action_fill", true),
        ],
    );
    assert!(row.features.get("action_carry").is_none(), "pouring has no carry action");

    let handover = committed("handover");
    let row = row_of(&handover, "handover/objects_at=se");
    assert_binary(
        row,
        &[
            ("is_helper_exist", true),
            ("obj0 on table_south", true),
            ("obj1 on table_east", true),
            ("obj0 on table_handover", false),
            ("goal at goal_area", true),
        ],
    );
    assert_eq!(feature(row, "count(o: item)"), Feature::Number(2.0));
}

/// A bundled task's domain and family lowered with `rules` as its only rule file; clean.
fn lower_with_rules(task: &str, rules: &str) -> Lowered {
    let read = |path: PathBuf| (path.display().to_string(), std::fs::read_to_string(&path).unwrap());
    let (domain_path, domain_text) = read(root().join(format!("domains/{task}/domain.irsd")));
    let (problem_path, problem_text) = read(root().join(format!("domains/{task}/{task}.irsp")));
    let domain_file = SourceFile::new(domain_path, domain_text);
    let problem_file = SourceFile::new(problem_path, problem_text);
    let rules_file = SourceFile::new("features.irs", rules);
    let unit = Unit {
        domain: Some((domain_file.clone(), parse_domain(&domain_file).ast.unwrap())),
        problems: vec![(problem_file.clone(), parse_problem(&problem_file).ast.unwrap())],
        rules: vec![(rules_file.clone(), parse_rules(&rules_file).ast.unwrap())],
    };
    let lowered = lower_unit(&unit);
    assert!(lowered.diags.is_empty(), "{task}: {}", irs::diag::render::plain(&lowered.diags));
    lowered
}

/// A number as a rule writes a threshold: integers without a fraction, others in the shortest
/// text that reads back as the same `f64`.
fn threshold(value: f64) -> String {
    if value.fract() == 0.0 {
        format!("{value:.0}")
    } else {
        format!("{value:?}")
    }
}

/// What a rule about a row's feature must do on the row's member.
struct Expect {
    rule: String,
    fires: bool,
    why: String,
}

/// Features are conditions: every feature of every bundled row is checked against the rule a
/// learner would write from it. The member's keys are recomputed (names and order equal the
/// row's, and each name reads back as its key; each value is the key's IR condition evaluated as the decision evaluates, equal to the
/// row's to the bit); exactly the reference schema has no condition. Then every rule-condition
/// feature becomes rules, printed by the formatter, parsed and lowered back, each run alone
/// through `decide` on the member: `use AUX when F` fires exactly when a binary F is true, and
/// for a number v both `F <= v` fires and `F < v` does not, so the decision compares the very
/// `f64` the row holds. A feature other rows of the task have and this row lacks evaluates as
/// the exports read it: a binary one is false, a number has no value (`F >= 0` does not fire).
#[test]
fn every_feature_is_its_rule_condition_as_the_decision_evaluates_it() {
    for task in TASKS {
        let loaded = bundled(task);
        let domain = &loaded.lowered.ir;
        let instances = &loaded.lowered.problems[0].instances();
        let rows = committed(task);
        let [auxiliary] = domain.auxiliaries.as_slice() else { panic!("{task}: one auxiliary declaration") };
        let mut binary: Vec<String> = Vec::new();
        let mut numeric: Vec<String> = Vec::new();
        let mut per_row: Vec<Vec<Expect>> = Vec::new();
        for row in &rows {
            let instance = instances.iter().find(|i| row.id == format!("{}/{}", row.problem, i.member)).unwrap();
            let keyed = features::keyed(domain, instance, &row.auxiliary);
            let names: Vec<String> = keyed.iter().map(|(key, _)| key.to_string()).collect();
            let row_names: Vec<&str> = row.features.iter().map(|(name, _)| name).collect();
            assert_eq!(names, row_names, "{}", row.id);
            let world = World::new(instance, &domain.types);
            let mut expect = Vec::new();
            for ((key, _), (name, value)) in keyed.iter().zip(row.features.iter()) {
                assert_eq!(features::FeatureKey::from_name(name).as_ref(), Some(key), "{}: `{name}`", row.id);
                assert_eq!(key.is_rule_condition(), !key.is_reference_schema(), "{}: `{name}`", row.id);
                let Some(condition) = key.condition(domain) else {
                    assert!(key.is_reference_schema(), "{}: `{name}` is no rule condition", row.id);
                    continue;
                };
                let evaluated = condition.value(domain, &world, &row.auxiliary[0]).unwrap();
                let bits = |f: Feature| (matches!(f, Feature::Binary(_)), f.as_f64().to_bits());
                assert_eq!(bits(evaluated), bits(*value), "{}: `{name}`", row.id);
                let why = |what: &str| format!("{}: `{name}` = {value:?}, rule `{what}`", row.id);
                match *value {
                    Feature::Binary(holds) => {
                        if !binary.contains(&name.to_string()) {
                            binary.push(name.to_string());
                        }
                        expect.push(Expect { rule: name.to_string(), fires: holds, why: why(name) });
                    }
                    Feature::Number(v) => {
                        if !numeric.contains(&name.to_string()) {
                            numeric.push(name.to_string());
                        }
                        for (op, fires) in [("<=", true), ("<", false)] {
                            let rule = format!("{name} {op} {}", threshold(v));
                            expect.push(Expect { why: why(&rule), rule, fires });
                        }
                    }
                }
            }
            per_row.push(expect);
        }
        for (row, expect) in rows.iter().zip(&mut per_row) {
            let has = |name: &str| row.features.get(name).is_some();
            for name in binary.iter().filter(|name| !has(name)) {
                expect.push(Expect { rule: name.clone(), fires: false, why: format!("{}: `{name}` absent", row.id) });
            }
            for name in &numeric {
                let rule = format!("{name} >= 0");
                expect.push(Expect { fires: has(name), why: format!("{}: `{rule}`", row.id), rule });
            }
        }

        // One file holds every rule; the formatter prints it as a learner's file would be
        // written, and the printed text is what is parsed and lowered.
        let mut text = format!("rules features_{task} for {task}\n");
        let mut conditions: Vec<&str> = Vec::new();
        for expect in per_row.iter().flatten() {
            if !conditions.contains(&expect.rule.as_str()) {
                conditions.push(&expect.rule);
            }
        }
        for (index, condition) in conditions.iter().enumerate() {
            text.push_str(&format!("\nrule f{index}: use {} when {condition}\n", auxiliary.name));
        }
        let printed = print_rules(&parse_rules(&SourceFile::new("features.irs", text.as_str())).ast.unwrap());
        for condition in &conditions {
            assert!(printed.contains(&format!(" when {condition}\n")), "{task}: the formatter respells `{condition}`");
        }
        let lowered = lower_with_rules(task, &printed);
        let [set] = lowered.rules.as_slice() else { panic!("{task}: one rule file") };
        assert_eq!(set.rules.len(), conditions.len());
        let instances = &lowered.problems[0].instances();
        for (row, expect) in rows.iter().zip(&per_row) {
            let instance = instances.iter().find(|i| row.id == format!("{}/{}", row.problem, i.member)).unwrap();
            for expect in expect {
                let index = conditions.iter().position(|c| *c == expect.rule).unwrap();
                let rule = set.rules[index].clone();
                let one = RuleSet { file: set.file.clone(), name: set.name.clone(), mode: set.mode, rules: vec![rule] };
                let decision = decide(&[one], &lowered.ir, instance, Strategy::Irs);
                let used = decision.used().any(|object| row.auxiliary.contains(&object.object));
                assert_eq!(used, expect.fires, "{}", expect.why);
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// The command line
// ---------------------------------------------------------------------------------------------

fn cpg_args<'a>(task: &'a str, extra: &[&'a str]) -> Vec<String> {
    let mut args = vec![
        "cpg".to_string(),
        root().join(format!("domains/{task}/domain.irsd")).display().to_string(),
        root().join(format!("domains/{task}/{task}.irsp")).display().to_string(),
    ];
    args.extend(extra.iter().map(|s| s.to_string()));
    args
}

fn run(sandbox: &Sandbox, args: &[String]) -> crate::cli::Run {
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    sandbox.run(&args)
}

#[test]
fn cpg_writes_the_bundled_dataset_with_any_number_of_jobs() {
    let sandbox = Sandbox::new("cpg-jobs");
    for jobs in ["1", "3"] {
        let out = run(&sandbox, &cpg_args("handover", &["-o", &format!("h{jobs}.jsonl"), "--jobs", jobs]));
        assert_eq!(out.code, 0, "{}", out.stderr);
        assert!(out.stdout.contains("wrote 15 rows"), "{}", out.stdout);
        assert!(out.stdout.contains("handover: 15 rows, 6 use the auxiliary objects"), "{}", out.stdout);
        assert_same(
            &sandbox.read(&format!("h{jobs}.jsonl")),
            &std::fs::read_to_string(data_path("handover")).unwrap(),
            jobs,
        );
    }
    // Nothing but the summary on a pipe: no progress bar.
    let out = run(&sandbox, &cpg_args("handover", &["-o", "h1.jsonl", "--force", "--format", "json"]));
    let summary: serde_json::Value = serde_json::from_str(&out.stdout).unwrap();
    assert_eq!(summary["rows"], 15);
    assert_eq!(summary["tasks"]["handover"]["positives"], 6);
    assert_eq!(out.stderr, "");
}

#[test]
fn cpg_refuses_to_overwrite_without_resume_or_force() {
    let sandbox = Sandbox::new("cpg-refuse");
    sandbox.write("h.jsonl", "keep me\n");
    let out = run(&sandbox, &cpg_args("handover", &["-o", "h.jsonl"]));
    assert_eq!(out.code, 2, "{}", out.stderr);
    assert!(out.stderr.contains("`h.jsonl` already exists") && out.stderr.contains("--resume"), "{}", out.stderr);
    assert_eq!(sandbox.read("h.jsonl"), "keep me\n");
    // Resuming a file that is not a dataset is refused too, with the line's diagnostic.
    let out = run(&sandbox, &cpg_args("handover", &["-o", "h.jsonl", "--resume"]));
    assert_eq!(out.code, 1, "{}", out.stderr);
    assert!(out.stderr.contains("E0601"), "{}", out.stderr);
    assert_eq!(sandbox.read("h.jsonl"), "keep me\n");
    let out = run(&sandbox, &cpg_args("handover", &["-o", "h.jsonl", "--force"]));
    assert_eq!(out.code, 0, "{}", out.stderr);
    assert_eq!(sandbox.read("h.jsonl").lines().count(), 15);
}

/// A file cut in the middle of a row, as a killed run leaves it, is repaired by `--resume`: the
/// torn line is cut off and the missing rows computed, giving the uninterrupted run's bytes.
#[test]
fn resume_repairs_a_torn_line_and_completes_the_file() {
    let sandbox = Sandbox::new("cpg-resume");
    let full = std::fs::read_to_string(data_path("serving")).unwrap();
    let lines: Vec<&str> = full.lines().collect();
    let mut partial: String = lines[..20].iter().map(|line| format!("{line}\n")).collect();
    partial.push_str(&lines[20][..lines[20].len() / 2]);
    sandbox.write("s.jsonl", &partial);
    // Readers refuse the torn line rather than guess.
    let out = sandbox.run(&["cpg", "export", "s.jsonl", "--to", "csv", "-o", "s.csv"]);
    assert_eq!(out.code, 1, "{}", out.stderr);
    assert!(out.stderr.contains("E0602"), "{}", out.stderr);
    let out = run(&sandbox, &cpg_args("serving", &["-o", "s.jsonl", "--resume"]));
    assert_eq!(out.code, 0, "{}", out.stderr);
    assert!(out.stderr.contains("cut off a torn last line"), "{}", out.stderr);
    assert!(out.stdout.contains("wrote 25 rows") && out.stdout.contains("(20 already there)"), "{}", out.stdout);
    assert_same(&sandbox.read("s.jsonl"), &full, "resumed");
    // Resuming a complete file computes nothing.
    let out = run(&sandbox, &cpg_args("serving", &["-o", "s.jsonl", "--resume"]));
    assert!(out.stdout.contains("wrote 0 rows"), "{}", out.stdout);
    assert_same(&sandbox.read("s.jsonl"), &full, "resumed");
}

/// Killed for real while it works, a run leaves only whole rows, and `--resume` finishes the
/// file as if nothing had happened.
#[test]
fn a_killed_run_leaves_whole_rows_and_resumes() {
    let sandbox = Sandbox::new("cpg-kill");
    // Three five-glass members: slow enough in any build to be killed after the first row.
    let args = cpg_args("pouring", &["-o", "p.jsonl", "--scenario", "glasses_at=t11111", "--jobs", "1"]);
    let path = sandbox.path("p.jsonl");
    let mut child = Command::new(env!("CARGO_BIN_EXE_irsc"))
        .args(&args)
        .current_dir(path.parent().unwrap())
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let start = Instant::now();
    // Whole lines only: a reader can see a row's write half done, and `lines()` would count it.
    while std::fs::read_to_string(&path).map_or(0, |text| text.matches('\n').count()) < 1 {
        assert!(start.elapsed() < Duration::from_secs(120), "no row after two minutes");
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    // The killed run's lock record stays behind, but its lock died with it: the resume below
    // is not blocked, and takes the record over.
    assert!(sandbox.path(".p.jsonl.irsc-lock").exists(), "the killed run recorded its lock");
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.lines().count() < 3, "the run finished before it was killed; the test proves nothing");
    assert!(text.ends_with('\n'), "a torn line was left behind");
    for line in text.lines() {
        Row::from_line(line).unwrap();
    }
    let out = run(&sandbox, &args.iter().cloned().chain(["--resume".to_string()]).collect::<Vec<_>>());
    assert_eq!(out.code, 0, "{}", out.stderr);
    assert!(!out.stdout.starts_with("wrote 0 rows"), "{}", out.stdout);
    let expected: String = std::fs::read_to_string(data_path("pouring"))
        .unwrap()
        .lines()
        .filter(|line| line.contains("\"glasses_at\":\"t11111\""))
        .map(|line| format!("{line}\n"))
        .collect();
    assert_eq!(expected.lines().count(), 3);
    assert_same(&std::fs::read_to_string(&path).unwrap(), &expected, "resumed after the kill");
    assert!(!sandbox.path(".p.jsonl.irsc-lock").exists(), "a finished run removes its lock record");
}

/// The rows of the committed pouring dataset of the five-glass members.
fn five_glasses() -> String {
    std::fs::read_to_string(data_path("pouring"))
        .unwrap()
        .lines()
        .filter(|line| line.contains("\"glasses_at\":\"t11111\""))
        .map(|line| format!("{line}\n"))
        .collect()
}

/// Two real runs on one output file: while the first holds the file, a second one is refused
/// (exit 2, `E0905`, naming the first run's process), whether it would resume, replace or just
/// start the file; the first finishes undisturbed with exactly one row per member.
#[test]
fn a_second_run_on_one_output_is_refused_and_no_row_is_doubled() {
    let sandbox = Sandbox::new("cpg-lock");
    let args = cpg_args("pouring", &["-o", "p.jsonl", "--scenario", "glasses_at=t11111", "--jobs", "1"]);
    let mut first = Command::new(env!("CARGO_BIN_EXE_irsc"))
        .args(&args)
        .current_dir(sandbox.path("."))
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while !sandbox.path(".p.jsonl.irsc-lock").exists() {
        assert!(first.try_wait().unwrap().is_none(), "the first run ended before it took its lock");
        assert!(start.elapsed() < Duration::from_secs(120), "no lock after two minutes");
        std::thread::sleep(Duration::from_millis(5));
    }
    for extra in [&["--resume"][..], &["--force"], &[]] {
        let second = run(&sandbox, &[&args[..], &extra.iter().map(|s| s.to_string()).collect::<Vec<_>>()].concat());
        assert!(first.try_wait().unwrap().is_none(), "the first run finished too soon; the test proves nothing");
        assert_eq!(second.code, 2, "{extra:?}: {}", second.stderr);
        assert!(
            second.stderr.starts_with("error[E0905 output-in-use]: `p.jsonl` is being written by another run: process"),
            "{extra:?}: {}",
            second.stderr
        );
        assert!(second.stderr.contains(&format!("process {} (`", first.id())), "{extra:?}: {}", second.stderr);
        assert!(second.stderr.contains(" UTC") && second.stderr.contains("\nhelp: "), "{}", second.stderr);
    }
    // A whole-file write over it would lose the rows the run appends after it: refused too.
    sandbox.write("h.jsonl", std::fs::read_to_string(data_path("handover")).unwrap());
    let merge = sandbox.run(&["cpg", "merge", "h.jsonl", "-o", "p.jsonl", "--force"]);
    assert!(first.try_wait().unwrap().is_none(), "the first run finished too soon; the test proves nothing");
    assert_eq!(merge.code, 2, "{}", merge.stderr);
    assert!(merge.stderr.starts_with("error[E0905 output-in-use]"), "{}", merge.stderr);
    let status = first.wait().unwrap();
    assert!(status.success(), "the first run failed");
    assert_same(&sandbox.read("p.jsonl"), &five_glasses(), "the locked run's file");
    assert!(!sandbox.path(".p.jsonl.irsc-lock").exists());
}

/// Readers refuse a file with a row twice, identical or not (what two runs appending to one
/// file leave), naming both lines; `--resume` too, leaving the file untouched.
#[test]
fn readers_refuse_duplicated_rows_identical_or_not() {
    let sandbox = Sandbox::new("cpg-duplicates");
    let lines: Vec<String> = std::fs::read_to_string(data_path("serving")).unwrap().lines().map(String::from).collect();
    let other = lines[0].replace("\"seed\":0", "\"seed\":1");
    for (second, how) in [
        (lines[0].clone(), "an identical copy of the row on line 1"),
        (other, "a different row with the id of the row on line 1"),
    ] {
        let text = format!("{}\n{}\n{}\n{}\n", lines[0], lines[1], lines[2], second);
        sandbox.write("d.jsonl", &text);
        for args in [
            vec!["cpg", "export", "d.jsonl", "--to", "csv", "-o", "d.csv"],
            vec!["cpg", "merge", "d.jsonl", "-o", "m.jsonl"],
        ] {
            let out = sandbox.run(&args);
            assert_eq!(out.code, 1, "{args:?}: {}", out.stderr);
            assert!(out.stderr.contains("E0605 dataset-duplicate-row"), "{args:?}: {}", out.stderr);
            assert!(out.stderr.contains("d.jsonl:1 and d.jsonl:4") && out.stderr.contains(how), "{}", out.stderr);
            assert!(out.stderr.contains("help: a dataset file has one row per scenario"), "{}", out.stderr);
            let json = sandbox.run(&[&["--format", "json"][..], &args].concat());
            // The failure document on stdout: `{"exit": 1, "diagnostics": [...]}`.
            let document: serde_json::Value = serde_json::from_str(&json.stdout).unwrap();
            let diags = &document["diagnostics"];
            assert_eq!(
                (diags[0]["code"].as_str(), diags[0]["line"].as_u64()),
                (Some("E0605"), Some(4)),
                "{}",
                json.stdout
            );
            assert_eq!(diags[0]["labels"][1]["line"], 1);
        }
        let out = run(&sandbox, &cpg_args("serving", &["-o", "d.jsonl", "--resume"]));
        assert_eq!(out.code, 1, "{}", out.stderr);
        assert!(out.stderr.contains("E0605"), "{}", out.stderr);
        assert_eq!(sandbox.read("d.jsonl"), text, "a refused resume leaves the file");
    }
    assert!(!sandbox.path("d.csv").exists() && !sandbox.path("m.jsonl").exists());
}

/// A rejected line is quoted around the error, not whole: a 10 MB line gives a report of a few
/// lines that says how long the line is.
#[test]
fn a_rejected_line_is_quoted_in_part() {
    let sandbox = Sandbox::new("cpg-long-line");
    let first = std::fs::read_to_string(data_path("handover")).unwrap().lines().next().unwrap().to_string();
    let long = format!("{{\"id\":\"x\",\"seq\":{}}}", "9".repeat(10_000_000));
    sandbox.write("l.jsonl", format!("{first}\n{long}\n"));
    let out = sandbox.run(&["cpg", "export", "l.jsonl", "--to", "csv", "-o", "l.csv"]);
    assert_eq!(out.code, 1, "{}", &out.stderr[..out.stderr.len().min(2000)]);
    assert!(out.stderr.len() < 4_000, "{} bytes of report", out.stderr.len());
    assert!(out.stderr.contains("E0601") && out.stderr.contains("l.jsonl:2:"), "{}", out.stderr);
    assert!(out.stderr.contains(&format!("line 2 is {} bytes long; shown in part", long.len())), "{}", out.stderr);
    assert!(out.stderr.contains("…"), "{}", out.stderr);
}

/// Shards computed apart and merged give the unsharded file; the three tasks' files merge into
/// one pooled dataset, task by task.
#[test]
fn shards_merge_into_the_unsharded_file() {
    let sandbox = Sandbox::new("cpg-shards");
    for shard in ["1/3", "2/3", "3/3"] {
        let name = format!("s{}.jsonl", &shard[..1]);
        let out = run(&sandbox, &cpg_args("serving", &["-o", &name, "--shard", shard]));
        assert_eq!(out.code, 0, "{}", out.stderr);
        assert!(out.stdout.contains("wrote 15 rows"), "{}", out.stdout);
    }
    let out = sandbox.run(&["cpg", "merge", "s3.jsonl", "s1.jsonl", "s2.jsonl", "s1.jsonl", "-o", "all.jsonl"]);
    assert_eq!(out.code, 0, "{}", out.stderr);
    assert!(out.stdout.contains("merged 45 rows"), "{}", out.stdout);
    assert_same(&sandbox.read("all.jsonl"), &std::fs::read_to_string(data_path("serving")).unwrap(), "merged");

    let paths: Vec<String> = TASKS.iter().map(|task| data_path(task).display().to_string()).collect();
    let mut args = vec!["cpg", "merge"];
    args.extend(paths.iter().map(String::as_str));
    args.extend(["-o", "pooled.jsonl"]);
    let out = sandbox.run(&args);
    assert_eq!(out.code, 0, "{}", out.stderr);
    let tasks: Vec<String> =
        sandbox.read("pooled.jsonl").lines().map(|line| Row::from_line(line).unwrap().task).collect();
    assert_eq!(tasks.len(), 225);
    assert!(tasks.windows(2).all(|pair| pair[0] <= pair[1]), "task by task");

    for bad in ["0/3", "4/3", "1/0", "two"] {
        let out = run(&sandbox, &cpg_args("serving", &["-o", "x.jsonl", "--shard", bad]));
        assert_eq!(out.code, 2, "--shard {bad}: {}", out.stderr);
        assert!(out.stderr.contains("is not I/N"), "{}", out.stderr);
    }
}

#[test]
fn merge_refuses_conflicting_rows() {
    let sandbox = Sandbox::new("cpg-conflict");
    let line = std::fs::read_to_string(data_path("handover")).unwrap().lines().next().unwrap().to_string();
    sandbox.write("a.jsonl", format!("{line}\n"));
    sandbox.write("b.jsonl", format!("{}\n", line.replace("\"seed\":0", "\"seed\":1")));
    let out = sandbox.run(&["cpg", "merge", "a.jsonl", "b.jsonl", "-o", "m.jsonl"]);
    assert_eq!(out.code, 1, "{}", out.stderr);
    assert!(out.stderr.contains("E0603") && out.stderr.contains("has the id of another row"), "{}", out.stderr);
    // Conflicts are reported for ten rows of a file at most.
    let serving = std::fs::read_to_string(data_path("serving")).unwrap();
    sandbox.write("s0.jsonl", &serving);
    sandbox.write("s1.jsonl", serving.replace("\"seed\":0", "\"seed\":1"));
    let out = sandbox.run(&["cpg", "merge", "s0.jsonl", "s1.jsonl", "-o", "m.jsonl"]);
    assert_eq!(out.code, 1, "{}", out.stderr);
    assert_eq!(out.stderr.matches("E0603").count(), 10, "{}", out.stderr);
    assert!(out.stderr.contains("35 more conflicting rows are not reported"), "{}", out.stderr);
    sandbox.write("c.jsonl", "{\"id\": \"x\"}\n");
    let out = sandbox.run(&["cpg", "merge", "a.jsonl", "c.jsonl", "-o", "m.jsonl"]);
    assert_eq!(out.code, 1, "{}", out.stderr);
    assert!(out.stderr.contains("E0601"), "{}", out.stderr);
    // A row that lacks a field, even one that may be null, is not a row.
    sandbox.write("e.jsonl", format!("{}\n", line.replace(",\"ite\":1.6402027182531551", "")));
    let out = sandbox.run(&["cpg", "merge", "e.jsonl", "-o", "m.jsonl"]);
    assert_eq!(out.code, 1, "{}", out.stderr);
    assert!(out.stderr.contains("E0601") && out.stderr.contains("missing field `ite`"), "{}", out.stderr);
    // A file that is not a dataset at all gets a bounded report.
    sandbox.write("f.jsonl", "a,b,c\n".repeat(500));
    let out = sandbox.run(&["cpg", "merge", "f.jsonl", "-o", "m.jsonl"]);
    assert_eq!(out.code, 1, "{}", out.stderr);
    assert_eq!(out.stderr.matches("E0601").count(), 10, "{}", out.stderr);
    assert!(out.stderr.contains("490 more invalid lines"), "{}", out.stderr);
    sandbox.write("d.jsonl", format!("{}\n", line.replace("\"version\":2", "\"version\":7")));
    let out = sandbox.run(&["cpg", "merge", "d.jsonl", "-o", "m.jsonl"]);
    assert_eq!(out.code, 1, "{}", out.stderr);
    assert!(out.stderr.contains("E0604"), "{}", out.stderr);
    // A version-1 row (before `budget_memory`) is an older version, not a malformed line.
    let v1 = line.replace(",\"budget_memory\":2147483648", "").replace("\"version\":2", "\"version\":1");
    sandbox.write("v1.jsonl", format!("{v1}\n"));
    let out = sandbox.run(&["cpg", "merge", "v1.jsonl", "-o", "m.jsonl"]);
    assert_eq!(out.code, 1, "{}", out.stderr);
    assert!(out.stderr.contains("E0604") && out.stderr.contains("schema version 1, older"), "{}", out.stderr);
    assert!(!out.stderr.contains("E0601"), "{}", out.stderr);
    assert!(!sandbox.path("m.jsonl").exists(), "nothing written on failure");
}

/// `--effort trajectory` labels by the joint displacement of the paths LGP accepts: each row's
/// efforts are those `irsc plan --motion` reports for the same member and strategy, and its
/// label says which is smaller.
#[test]
fn trajectory_effort_labels_by_the_paths_irsc_plan_motion_prints() {
    let sandbox = Sandbox::new("cpg-trajectory");
    let scenario = ["--scenario", "n=1,goal_at=counter,tray_at=counter"];
    let out = run(
        &sandbox,
        &cpg_args("serving", &[&["-o", "t.jsonl", "--effort", "trajectory"][..], &scenario[..]].concat()),
    );
    assert_eq!(out.code, 0, "{}", out.stderr);
    let text = sandbox.read("t.jsonl");
    let rows: Vec<serde_json::Value> = text.lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    assert_eq!(rows.len(), 1);
    let row = &rows[0];
    assert_eq!(row["effort_kind"], "trajectory");
    let effort = |strategy: &str| {
        let args = [&["plan", "--motion", "--format", "json", "--strategy", strategy][..], &scenario[..]].concat();
        let plan = sandbox.run(&args);
        assert_eq!(plan.code, 0, "{}", plan.stderr);
        serde_json::from_str::<serde_json::Value>(&plan.stdout).unwrap()["effort"]["trajectory"].as_f64().unwrap()
    };
    let (without, with) = (effort("never"), effort("always"));
    assert_eq!(row["effort_without"].as_f64(), Some(without));
    assert_eq!(row["effort_with"].as_f64(), Some(with));
    assert_eq!(row["label"].as_u64(), Some(u64::from(with - without < 0.0)));
}

/// Out of budget, a scenario still gets a row, without a label, and the run says so and exits 4.
#[test]
fn budget_exhausted_rows_have_no_label_and_exit_4() {
    let sandbox = Sandbox::new("cpg-budget");
    let out = run(&sandbox, &cpg_args("serving", &["-o", "b.jsonl", "--budget-nodes", "3", "--scenario", "n=5"]));
    assert_eq!(out.code, 4, "{}", out.stderr);
    assert!(out.stdout.contains("have no label"), "{}", out.stdout);
    let rows: Vec<Row> = sandbox.read("b.jsonl").lines().map(|line| Row::from_line(line).unwrap()).collect();
    assert_eq!(rows.len(), 9);
    assert!(rows
        .iter()
        .all(|row| row.label.is_none() && row.outcome_without.as_str() == "budget" && row.plan_without.is_empty()));
}

/// A scenario whose goal cannot be reached gets a row without a label, and the run exits 3; a
/// scenario without a scene has no reference effort, which stops the run with exit 1.
#[test]
fn unsolvable_scenarios_exit_3_and_sceneless_ones_exit_1() {
    let sandbox = Sandbox::new("cpg-rooms");
    sandbox.write("rooms.irsd", crate::common::ROOMS);
    let problem = |goal: &str| {
        format!(
            "problem walk for rooms\nobject hall: room\nobject den: room\nobject attic: room\ninit at(hall), door(hall, den), door(den, hall)\ngoal at({goal})\n"
        )
    };
    sandbox.write("stuck.irsp", problem("attic"));
    let out = sandbox.run(&["cpg", "rooms.irsd", "stuck.irsp", "-o", "stuck.jsonl"]);
    assert_eq!(out.code, 3, "{}{}", out.stdout, out.stderr);
    assert!(out.stdout.contains("1 row has no label") && out.stdout.contains("1 unsolvable"), "{}", out.stdout);
    let row = Row::from_line(sandbox.read("stuck.jsonl").trim_end()).unwrap();
    assert_eq!((row.id.as_str(), row.outcome_without.as_str(), row.label), ("walk", "unsolvable", None));

    sandbox.write("walk.irsp", problem("den"));
    let out = sandbox.run(&["cpg", "rooms.irsd", "walk.irsp", "-o", "walk.jsonl"]);
    assert_eq!(out.code, 1, "{}{}", out.stdout, out.stderr);
    assert!(out.stderr.contains("effort-no-robot") || out.stderr.contains("effort-no-scene"), "{}", out.stderr);
    // The code is in the diagnostic's header, once, not repeated in its message.
    assert_eq!(out.stderr.matches("effort-no-").count(), 1, "{}", out.stderr);
    assert!(out.stderr.contains("`walk`"), "{}", out.stderr);
    assert!(out.stderr.contains("no row was written"), "{}", out.stderr);
    assert!(!sandbox.path("walk.jsonl").exists(), "a run that fails before its first row leaves no file");
}

/// Several families in one run are numbered across families; two runs of one task with
/// different families merge without clashing; two families with one problem name are refused.
#[test]
fn several_families_number_and_merge() {
    let sandbox = Sandbox::new("cpg-families");
    let serving = std::fs::read_to_string(root().join("domains/serving/serving.irsp")).unwrap();
    sandbox.write(
        "near.irsp",
        serving
            .replacen("problem serving for serving", "problem near for serving", 1)
            .replace("param n in 1..5", "param n in 1..2"),
    );
    sandbox.write(
        "far.irsp",
        serving
            .replacen("problem serving for serving", "problem far for serving", 1)
            .replace("param n in 1..5", "param n in 4..5"),
    );
    let domain = root().join("domains/serving/domain.irsd").display().to_string();
    let out = sandbox.run(&["cpg", &domain, "near.irsp", "far.irsp", "-o", "both.jsonl"]);
    assert_eq!(out.code, 0, "{}", out.stderr);
    let rows: Vec<Row> = sandbox.read("both.jsonl").lines().map(|line| Row::from_line(line).unwrap()).collect();
    assert_eq!(rows.len(), 36);
    assert_eq!((rows[17].id.as_str(), rows[17].seq), ("near/n=2,goal_at=dining,tray_at=dining", 17));
    assert_eq!((rows[18].id.as_str(), rows[18].seq), ("far/n=4,goal_at=counter,tray_at=counter", 18));
    // The same rows as the bundled family's, apart from the problem name and the position.
    let bundled = committed("serving");
    let same = bundled.iter().find(|row| row.id == "serving/n=4,goal_at=counter,tray_at=counter").unwrap();
    assert_eq!((&rows[18].plan_with, rows[18].ite), (&same.plan_with, same.ite));

    for family in ["near", "far"] {
        let out = sandbox.run(&["cpg", &domain, &format!("{family}.irsp"), "-o", &format!("{family}.jsonl")]);
        assert_eq!(out.code, 0, "{}", out.stderr);
    }
    let out = sandbox.run(&["cpg", "merge", "far.jsonl", "near.jsonl", "-o", "merged.jsonl"]);
    assert_eq!(out.code, 0, "{}", out.stderr);
    assert!(out.stdout.contains("merged 36 rows"), "{}", out.stdout);

    // Resuming a prefix of `near far` as `far near` would mix two orders in one file.
    let prefix: String = sandbox.read("both.jsonl").lines().take(20).map(|line| format!("{line}\n")).collect();
    sandbox.write("prefix.jsonl", &prefix);
    let out = sandbox.run(&["cpg", &domain, "far.irsp", "near.irsp", "-o", "prefix.jsonl", "--resume"]);
    assert_eq!(out.code, 2, "{}", out.stderr);
    assert!(out.stderr.contains("is not where this run puts its rows"), "{}", out.stderr);
    assert_eq!(sandbox.read("prefix.jsonl"), prefix);
    let out = sandbox.run(&["cpg", &domain, "near.irsp", "far.irsp", "-o", "prefix.jsonl", "--resume"]);
    assert_eq!(out.code, 0, "{}", out.stderr);
    assert_same(&sandbox.read("prefix.jsonl"), &sandbox.read("both.jsonl"), "resumed in the right order");

    sandbox.write("twin.irsp", sandbox.read("near.irsp"));
    let out = sandbox.run(&["cpg", &domain, "near.irsp", "twin.irsp", "-o", "twins.jsonl"]);
    assert_eq!(out.code, 2, "{}", out.stderr);
    assert!(out.stderr.contains("both define problem `near`") && out.stderr.contains("help:"), "{}", out.stderr);
}

/// `--resume` refuses a file computed with other settings or for other scenarios, and the
/// summary and exit status after a resume describe the whole file.
#[test]
fn resume_keeps_to_the_run_that_wrote_the_file() {
    let sandbox = Sandbox::new("cpg-resume-settings");
    let out = run(&sandbox, &cpg_args("serving", &["-o", "s.jsonl", "--scenario", "n=1"]));
    assert_eq!(out.code, 0, "{}", out.stderr);
    // A torn last line stays too while the file is refused: nothing is changed before the checks.
    let before = format!("{}{{\"id\":\"serving/n=1,go", sandbox.read("s.jsonl"));
    sandbox.write("s.jsonl", &before);
    for (extra, says) in [
        (vec!["--seed", "7"], "seed 0"),
        (vec!["--search", "astar"], "search bfs with blind"),
        (vec!["--budget-nodes", "100000"], "node budget none"),
        // The memory budget decides outcomes as the node budget does (counted, not measured).
        (vec!["--budget-memory", "512M"], "memory budget 2147483648 bytes"),
        (vec!["--shard", "1/2"], "is not where this run puts its rows"),
    ] {
        let mut args = vec!["-o", "s.jsonl", "--scenario", "n=1", "--resume"];
        args.extend(extra.iter().copied());
        let out = run(&sandbox, &cpg_args("serving", &args));
        assert_eq!(out.code, 2, "{extra:?}: {}", out.stderr);
        assert!(out.stderr.contains(says) && out.stderr.contains("help:"), "{extra:?}: {}", out.stderr);
        assert_eq!(sandbox.read("s.jsonl"), before, "{extra:?}: the file is untouched");
    }

    // A last line that is not the start of a row is not this command's to cut off.
    sandbox.write("notes.jsonl", "my notes, no newline");
    let out = run(&sandbox, &cpg_args("serving", &["-o", "notes.jsonl", "--resume"]));
    assert_eq!(out.code, 1, "{}", out.stderr);
    assert!(out.stderr.contains("E0601") && out.stderr.contains("not the start of a row"), "{}", out.stderr);
    assert_eq!(sandbox.read("notes.jsonl"), "my notes, no newline");

    // Out of budget, then resumed: still exit 4, and the summary counts the kept rows.
    let args = ["-o", "b.jsonl", "--budget-nodes", "3", "--scenario", "n=5,goal_at=dining"];
    let out = run(&sandbox, &cpg_args("serving", &args));
    assert_eq!(out.code, 4, "{}", out.stderr);
    let out = run(&sandbox, &cpg_args("serving", &[&args[..], &["--resume"]].concat()));
    assert_eq!(out.code, 4, "{}", out.stderr);
    assert!(out.stdout.contains("wrote 0 rows") && out.stdout.contains("serving: 3 rows"), "{}", out.stdout);
    assert!(out.stdout.contains("3 rows have no label"), "{}", out.stdout);
}

#[test]
fn jobs_must_be_a_sensible_number_of_workers() {
    let sandbox = Sandbox::new("cpg-jobs-range");
    for jobs in ["0", "5000"] {
        let out = run(&sandbox, &cpg_args("handover", &["-o", "h.jsonl", "--jobs", jobs]));
        assert_eq!(out.code, 2, "--jobs {jobs}: {}", out.stderr);
        assert!(out.stderr.contains("is not a number of workers from 1 to 1024"), "{}", out.stderr);
    }
    // The largest number accepted (the pool is capped at the number of scenarios: see the unit
    // test of `cpg::run::workers`).
    let out = run(&sandbox, &cpg_args("handover", &["-o", "h.jsonl", "--jobs", "1024", "--scenario", "objects_at=n"]));
    assert_eq!(out.code, 0, "{}", out.stderr);
}

/// A scene coordinate so large that a distance overflows gives no row with `null` numbers and a
/// label made up from them, but an error naming the scenario and the number.
#[test]
fn non_finite_numbers_stop_the_run() {
    let sandbox = Sandbox::new("cpg-finite");
    let serving = std::fs::read_to_string(root().join("domains/serving/serving.irsp")).unwrap();
    let far = serving.replace("dining = (dining_table, -1.6, 0.6)", "dining = (dining_table, -1.6e200, 0.6)");
    assert_ne!(far, serving);
    sandbox.write("far.irsp", far);
    let domain = root().join("domains/serving/domain.irsd").display().to_string();
    let out = sandbox.run(&["cpg", &domain, "far.irsp", "-o", "far.jsonl", "--scenario", "n=1,tray_at=dining"]);
    assert_eq!(out.code, 1, "{}{}", out.stdout, out.stderr);
    assert!(
        out.stderr.contains("is not a finite number") && out.stderr.contains("n=1,goal_at=counter,tray_at=dining"),
        "{}",
        out.stderr
    );
}

/// Shards of a `--scenario` selection merge into the selection's file; a family larger than
/// `irsc cpg` takes is refused with a help line.
#[test]
fn shards_of_a_selection_and_family_size() {
    let sandbox = Sandbox::new("cpg-selection");
    let select = ["--scenario", "goal_at=dining"];
    let out = run(&sandbox, &cpg_args("serving", &[&["-o", "all.jsonl"][..], &select].concat()));
    assert_eq!(out.code, 0, "{}", out.stderr);
    for shard in ["1/2", "2/2"] {
        let name = format!("part{}.jsonl", &shard[..1]);
        let out = run(&sandbox, &cpg_args("serving", &[&["-o", &name, "--shard", shard][..], &select].concat()));
        assert_eq!(out.code, 0, "{}", out.stderr);
    }
    let out = sandbox.run(&["cpg", "merge", "part2.jsonl", "part1.jsonl", "-o", "merged.jsonl"]);
    assert_eq!(out.code, 0, "{}", out.stderr);
    assert_same(&sandbox.read("merged.jsonl"), &sandbox.read("all.jsonl"), "merged selection");
    assert_eq!(sandbox.read("all.jsonl").lines().count(), 15);

    sandbox.write("rooms.irsd", crate::common::ROOMS);
    sandbox.write(
        "big.irsp",
        "problem big for rooms\nparam a in 1..101\nparam b in 1..100\nobject hall: room\ninit at(hall)\ngoal at(hall)\n",
    );
    let out = sandbox.run(&["cpg", "rooms.irsd", "big.irsp", "-o", "big.jsonl"]);
    assert_eq!(out.code, 2, "{}", out.stderr);
    assert!(
        out.stderr.contains("has 10100 members, more than the 10000") && out.stderr.contains("help:"),
        "{}",
        out.stderr
    );
}

/// The library's dataset job (what `irsc cpg` calls): its events in order, the committed rows'
/// bytes, a resumed run that only counts, and settings compared as values — an equal time
/// budget resumes, another one is refused with both settings in the message.
#[test]
fn the_dataset_job_runs_resumes_and_compares_settings_as_values() {
    use irs::cpg::job::{self, Event, Job, JobError};
    use irs::cpg::store::Existing;

    let sandbox = Sandbox::new("cpg-job");
    let dir = root().join("domains/serving");
    let job = Job {
        domain: dir.join("domain.irsd"),
        families: vec![dir.join("serving.irsp")],
        output: sandbox.path("j.jsonl"),
        scenario: Some("n=1,goal_at=counter".into()),
        shard: None,
        existing: Existing::Refuse,
        settings: Settings { search: Options::default(), seed: 0, motion: None },
        jobs: 2,
    };
    let run_job = |job: &Job| {
        let mut events = Vec::new();
        let result = job::run(job, |event| {
            events.push(match event {
                Event::Repaired { bytes } => format!("repaired {bytes}"),
                Event::Started { todo } => format!("started {todo}"),
                Event::Row(row) => row.id.clone(),
            })
        });
        (result, events)
    };
    let (summary, events) = run_job(&job);
    let summary = summary.unwrap();
    let wanted: Vec<Row> =
        committed("serving").into_iter().filter(|r| r.id.starts_with("serving/n=1,goal_at=counter,")).collect();
    assert_eq!(wanted.len(), 3);
    let mut expected = vec!["started 3".to_string()];
    expected.extend(wanted.iter().map(|r| r.id.clone()));
    assert_eq!(events, expected);
    let lines: String = wanted.iter().map(|r| format!("{}\n", r.to_line().unwrap())).collect();
    assert_eq!(sandbox.read("j.jsonl"), lines);
    assert_eq!((summary.rows, summary.skipped, summary.unlabelled), (3, 0, 0));
    assert_eq!(summary.tasks["serving"].rows, 3);

    let resumed = Job { existing: Existing::Resume, ..job.clone() };
    let (summary, events) = run_job(&resumed);
    let summary = summary.unwrap();
    assert_eq!(events, ["started 0"]);
    assert_eq!((summary.rows, summary.skipped, summary.tasks["serving"].rows), (0, 3, 3));

    let timed = |seconds: f64, existing| {
        let search = Options { budget_time: Some(Duration::from_secs_f64(seconds)), ..Options::default() };
        Job {
            output: sandbox.path("t.jsonl"),
            scenario: Some("n=1,goal_at=counter,tray_at=counter".into()),
            existing,
            settings: Settings { search, seed: 0, motion: None },
            ..job.clone()
        }
    };
    run_job(&timed(2.5, Existing::Refuse)).0.unwrap();
    let (summary, _) = run_job(&timed(2.5, Existing::Resume));
    assert_eq!(summary.unwrap().skipped, 1);
    match run_job(&timed(0.25, Existing::Resume)).0 {
        Err(JobError::Usage { message, help }) => {
            assert!(
                message.contains("was computed with other settings") && message.contains("time budget 2.5 s"),
                "{message}"
            );
            assert!(help.starts_with("this run uses ") && help.contains("time budget 0.25 s"), "{help}");
        }
        other => panic!("a resume with another time budget: {other:?}"),
    }
}

/// Lowering builds no member, so an error that only a later member has is found by the job,
/// which builds every member before it plans: the run stops with that error and writes nothing.
#[test]
fn an_error_in_a_later_member_stops_the_job_before_any_row() {
    let sandbox = Sandbox::new("cpg-late-error");
    sandbox.write("rooms.irsd", crate::common::ROOMS);
    sandbox.write(
        "late.irsp",
        "problem late for rooms\nparam k in 1..3\nobject r{i}: room for i in 1..2\ninit at(r1)\ngoal at(r{(1, 2)[k - 1]})\n",
    );
    let out = sandbox.run(&["cpg", "rooms.irsd", "late.irsp", "-o", "late.jsonl"]);
    assert_eq!(out.code, 1, "{}{}", out.stdout, out.stderr);
    assert!(out.stderr.contains("E0311") && out.stderr.contains("index `2` out of range"), "{}", out.stderr);
    assert!(!sandbox.path("late.jsonl").exists(), "no dataset is written");
}

/// A run that fails in setup (an error in a member) or in its first scenario (no scene, so no
/// effort) writes no row: a file it would have created is not left behind empty (nor its lock
/// record), and a file `--force` or `--resume` would have changed is kept whole.
#[test]
fn a_run_that_fails_before_its_first_row_changes_no_file() {
    let sandbox = Sandbox::new("cpg-early-failure");
    sandbox.write("rooms.irsd", crate::common::ROOMS);
    sandbox.write(
        "walk.irsp",
        "problem walk for rooms\nobject hall: room\nobject den: room\ninit at(hall), door(hall, den)\ngoal at(den)\n",
    );
    sandbox.write(
        "big.irsp",
        "problem big for rooms\nparam a in 1..101\nparam b in 1..100\nobject hall: room\ninit at(hall)\ngoal at(hall)\n",
    );
    let kept = std::fs::read_to_string(data_path("handover")).unwrap();
    // A family too large is refused before the file is opened (exit 2), a member without a scene
    // in its first row (exit 1); resuming another run's file is refused before anything is
    // computed (exit 2).
    for (family, says, failed) in
        [("big.irsp", "has 10100 members", 2), ("walk.irsp", "no row was written; `old.jsonl` is as it was", 1)]
    {
        let out = sandbox.run(&["cpg", "rooms.irsd", family, "-o", "new.jsonl"]);
        assert_eq!(out.code, failed, "{family}: {}", out.stderr);
        assert!(!sandbox.path("new.jsonl").exists() && !sandbox.path(".new.jsonl.irsc-lock").exists(), "{family}");
        sandbox.write("old.jsonl", &kept);
        for flag in ["--force", "--resume"] {
            let out = sandbox.run(&["cpg", "rooms.irsd", family, "-o", "old.jsonl", flag]);
            assert_eq!(out.code, if flag == "--force" { failed } else { 2 }, "{family} {flag}: {}", out.stderr);
            if flag == "--force" {
                assert!(out.stderr.contains(says), "{family}: {}", out.stderr);
            }
            assert_eq!(sandbox.read("old.jsonl"), kept, "{family} {flag}");
        }
    }
    // `--force` with nothing to write (an empty shard) still replaces the file, with no rows.
    let out = sandbox.run(&["cpg", "rooms.irsd", "walk.irsp", "-o", "old.jsonl", "--force", "--shard", "2/2"]);
    assert_eq!(out.code, 0, "{}", out.stderr);
    assert_eq!(sandbox.read("old.jsonl"), "");
}
