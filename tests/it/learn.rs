//! Integration tests of rule learning: emitted rule files decide every bundled row's member
//! exactly as the model predicts it (random models in both modes, pooled models, RRL), the
//! weighted vote of the decision, and `irsc learn` / `irsc rules diff`.

use std::path::Path;
use std::sync::Arc;

use irs::cpg::row::Row;
use irs::decide::{decide, Strategy};
use irs::learn::emit::{emit, Emitted, Source, Target};
use irs::learn::model::{Body, LearnedRule, Literal, Mode, Model, Test};
use irs::learn::table::{ColumnKind, Table};
use irs::lower::{lower_unit, Lowered, Unit};
use irs::model::Instance;
use irs::random::Rng;
use irs::source::SourceFile;
use irs::syntax::ast::{DomainFile, ProblemFile, Verdict};
use irs::syntax::{parse_domain, parse_problem, parse_rules};
use proptest::prelude::*;

use crate::common::Built;

pub const TASKS: &[&str] = &["serving", "pouring", "handover"];

pub fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

pub fn committed(task: &str) -> Vec<Row> {
    let text = std::fs::read_to_string(root().join(format!("domains/{task}/data/{task}.jsonl"))).unwrap();
    text.lines().map(|line| Row::from_line(line).unwrap()).collect()
}

/// A bundled task's domain and problem files, parsed.
pub struct Files {
    pub domain: (Arc<SourceFile>, DomainFile),
    pub problems: Vec<(Arc<SourceFile>, ProblemFile)>,
}

pub fn files(task: &str) -> Files {
    let read = |name: &str| {
        let path = format!("domains/{task}/{name}");
        SourceFile::new(path.clone(), std::fs::read_to_string(root().join(&path)).unwrap())
    };
    let domain_file = read("domain.irsd");
    let problem_file = read(&format!("{task}.irsp"));
    let domain = parse_domain(&domain_file).ast.unwrap();
    let problem = parse_problem(&problem_file).ast.unwrap();
    Files { domain: (domain_file, domain), problems: vec![(problem_file, problem)] }
}

fn source() -> Source {
    Source { dataset: "bundled.jsonl".into(), hash: "fnv1a64:0000000000000000".into(), seed: 0, split: (0.8, 0.2) }
}

/// Emits `model` for `task`, checking it against the task's rows `rows` of `table`.
pub fn emit_for(model: &Model, table: &Table, task: &str, rows: &[usize]) -> Emitted {
    let files = files(task);
    let path = format!("{}_{task}.irs", model.learner);
    let target = Target { domain: &files.domain, problems: &files.problems, task, path: &path, rows };
    emit(model, table, &target, &source()).unwrap_or_else(|e| panic!("{task}: {e}: {e:?}"))
}

/// The task lowered with one rule file.
fn lowered_with(task: &str, text: &str) -> Lowered {
    let files = files(task);
    let file = SourceFile::new(format!("{task}.irs"), text);
    let parsed = parse_rules(&file);
    assert!(parsed.diags.is_empty(), "{task}: {:?}\n{text}", parsed.diags);
    let unit = Unit { domain: Some(files.domain), problems: files.problems, rules: vec![(file, parsed.ast.unwrap())] };
    let lowered = lower_unit(&unit);
    assert!(lowered.diags.is_empty(), "{task}: {:?}\n{text}", lowered.diags);
    lowered
}

/// `irsc check`- and `irsc fmt --check`-clean: no diagnostic about the file, lints included,
/// and the formatter leaves it as it is.
fn assert_clean(task: &str, text: &str) {
    let files = files(task);
    let file = SourceFile::new(format!("{task}.irs"), text);
    let unit = Unit {
        domain: Some(files.domain),
        problems: files.problems,
        rules: vec![(file.clone(), parse_rules(&file).ast.unwrap())],
    };
    let (_, diags) = irs::check::check_unit(&unit);
    let own: Vec<_> = diags.into_iter().filter(|d| d.file.path == file.path).collect();
    assert!(own.is_empty(), "{task}: {}\n{text}", irs::diag::render::plain(&own));
    let formatted = irs::fmt::format_source(&file, irs::source::FileKind::Rules).unwrap();
    assert_eq!(formatted, text, "{task}: not fmt-clean");
}

/// Decides the member of every listed table row with the emitted file and asserts that every
/// auxiliary object's verdict is the model's prediction of the row.
pub fn assert_decides_as_predicted(model: &Model, table: &Table, task: &str, rows: &[usize], emitted: &Emitted) {
    assert_clean(task, &emitted.text);
    let lowered = lowered_with(task, &emitted.text);
    let instances: Vec<Instance> = lowered.problems[0].instances();
    for &row in rows {
        let id = &table.ids[row];
        let instance = instances.iter().find(|i| *id == format!("{}/{}", i.problem, i.member)).unwrap();
        let decision = decide(&lowered.rules, &lowered.ir, instance, Strategy::Irs);
        let predicted = model.predict(table.row(row));
        assert!(!decision.objects.is_empty(), "{id}: no auxiliary object");
        for object in &decision.objects {
            assert_eq!(
                object.used,
                predicted,
                "{task}: row {id}: the file decides {} for `{}`, the model predicts {predicted}\n{}\n{}",
                object.used,
                object.object,
                decision.text(),
                emitted.text
            );
        }
    }
}

/// A threshold at an observed value of the column or midway between two neighbouring ones.
fn threshold(table: &Table, column: usize, rng: &mut Rng) -> f64 {
    let mut values: Vec<f64> = (0..table.len()).map(|r| table.row(r)[column]).filter(|v| !v.is_nan()).collect();
    values.sort_by(f64::total_cmp);
    values.dedup();
    if values.is_empty() {
        return rng.uniform(0.0, 3.0);
    }
    let i = rng.below(values.len());
    if i + 1 < values.len() && rng.below(2) == 0 {
        (values[i] + values[i + 1]) / 2.0
    } else {
        values[i]
    }
}

/// A random model over the table's columns: bodies of both kinds with up to four literals,
/// thresholds at and between observed values, confidences from a small set (so ties happen),
/// both modes. Weights may disagree with the verdict and be 0: the file states the weight's.
fn random_model(table: &Table, seed: u64, vote: bool) -> Model {
    let mut rng = Rng::new(seed);
    let rules = (0..1 + rng.below(8))
        .map(|_| {
            let literals: Vec<Literal> = (0..rng.below(5))
                .map(|_| {
                    let column = rng.below(table.width());
                    let test = match (table.columns[column].kind, rng.below(6)) {
                        (ColumnKind::Binary, 0..=2) => Test::Holds,
                        (ColumnKind::Binary, 3..=4) => Test::Fails,
                        (ColumnKind::Binary, _) => Test::AtMost(0.5),
                        (ColumnKind::Numeric, 0..=2) => Test::AtMost(threshold(table, column, &mut rng)),
                        (ColumnKind::Numeric, _) => Test::Above(threshold(table, column, &mut rng)),
                    };
                    Literal { column, test }
                })
                .collect();
            let body = if rng.below(3) == 0 { Body::Any(literals) } else { Body::All(literals) };
            let verdict = if rng.below(2) == 0 { Verdict::Use } else { Verdict::Avoid };
            let weight = match rng.below(10) {
                0 => 0.0,
                _ => rng.uniform(-2.0, 2.0),
            };
            let confidence = [0.5, 0.75, 0.9, 1.0][rng.below(4)];
            LearnedRule { body, verdict, weight, confidence, support: rng.below(50) as u64 }
        })
        .collect();
    let mode = if vote { Mode::WeightedVote { bias: rng.uniform(-1.0, 1.0) } } else { Mode::HighestConfidence };
    Model { learner: "random".into(), mode, rules }
}

pub fn table_of(task: &str) -> Table {
    Table::from_rows(&committed(task))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 8, failure_persistence: None, ..ProptestConfig::default() })]

    /// Random models over each bundled task's table, emitted and decided row by row.
    #[test]
    fn emitted_random_models_decide_every_row_as_predicted(seed in any::<u64>(), vote in any::<bool>()) {
        for task in TASKS {
            let table = table_of(task);
            let model = random_model(&table, seed, vote);
            let rows: Vec<usize> = (0..table.len()).collect();
            let emitted = emit_for(&model, &table, task, &rows);
            assert_decides_as_predicted(&model, &table, task, &rows, &emitted);
        }
    }

    /// `--pool`: one random model over all three tasks' rows, emitted for each task; literals over
    /// another task's facts, counts and distances fold to the table's value for the task's rows.
    #[test]
    fn pooled_random_models_decide_every_task_as_predicted(seed in any::<u64>(), vote in any::<bool>()) {
        let rows: Vec<Row> = TASKS.iter().flat_map(|task| committed(task)).collect();
        let table = Table::from_rows(&rows);
        let model = random_model(&table, seed, vote);
        for task in TASKS {
            let mine: Vec<usize> = (0..table.len()).filter(|&r| table.ids[r].starts_with(&format!("{task}/"))).collect();
            let emitted = emit_for(&model, &table, task, &mine);
            assert_decides_as_predicted(&model, &table, task, &mine, &emitted);
        }
    }
}

// ---------------------------------------------------------------------------------------------
// RRL on the bundled tasks
// ---------------------------------------------------------------------------------------------

/// The model and file `irsc learn domains/TASK/data/TASK.jsonl --learner rrl` computes, through
/// the same library calls: the default split and RRL's default parameters at `seed`.
fn rrl_file(task: &str, seed: u64) -> (Table, Model, Emitted) {
    let (table, trained, emitted) = learnt_file(task, seed, |table, split| {
        let params = irs::learn::rrl::Params::default();
        let trained = irs::learn::rrl::train(table, &split.train, &split.validation, &params, seed, &mut |_| {});
        (trained.model.clone(), trained)
    });
    (table, trained.model, emitted)
}

/// The table of a bundled task, what `learn` trains on its default split at `seed` and the
/// file `irsc learn` emits for that model: the same library calls as the command.
pub fn learnt_file<T>(
    task: &str,
    seed: u64,
    learn: impl FnOnce(&Table, &irs::learn::split::Split) -> (Model, T),
) -> (Table, T, Emitted) {
    let rows = committed(task);
    let table = Table::from_rows(&rows);
    let all: Vec<usize> = (0..table.len()).collect();
    let fractions = irs::learn::split::Fractions::default();
    let split = irs::learn::split::stratified(&table.labels, &all, fractions, seed);
    let (model, trained) = learn(&table, &split);
    let lines: Vec<String> = rows.iter().map(|row| row.to_line().unwrap()).collect();
    let source = Source {
        dataset: format!("{task}.jsonl"),
        hash: irs::learn::emit::content_hash(lines.iter().map(String::as_bytes)),
        seed,
        split: (fractions.train, fractions.validation),
    };
    let files = files(task);
    let path = format!("{task}.irs");
    let target = Target { domain: &files.domain, problems: &files.problems, task, path: &path, rows: &all };
    let emitted = emit(&model, &table, &target, &source).unwrap();
    (table, trained, emitted)
}

/// The RRL rule file of every bundled task at seed 0, as a snapshot (any change in learning
/// shows as a diff in review), check- and fmt-clean, deciding every row as the model predicts.
/// Debug builds train pouring's 165 rows in about 15 s; the other two take a few seconds.
#[test]
fn rrl_rule_files_of_the_bundled_tasks_decide_as_the_model() {
    for task in TASKS {
        let (table, model, emitted) = rrl_file(task, 0);
        let rows: Vec<usize> = (0..table.len()).collect();
        assert_decides_as_predicted(&model, &table, task, &rows, &emitted);
        insta::assert_snapshot!(format!("rrl_{task}_seed0"), emitted.text);
    }
}

// ---------------------------------------------------------------------------------------------
// `irsc learn` and `irsc rules diff`
// ---------------------------------------------------------------------------------------------

use crate::cli::{run_in, Sandbox};

/// A sandbox holding the bundled files of `tasks` at their repository paths.
pub fn sandbox_with(name: &str, tasks: &[&str]) -> Sandbox {
    let sandbox = Sandbox::new(name);
    for task in tasks {
        for rel in [format!("domains/{task}/domain.irsd"), format!("domains/{task}/{task}.irsp"), data(task)] {
            sandbox.copy(&rel);
        }
    }
    sandbox
}

/// The folder tutorial 4 works in: the serving domain, problem and dataset under `serving/`.
pub fn tutorial_sandbox(name: &str) -> Sandbox {
    let sandbox = Sandbox::new(name);
    for (from, to) in [
        ("domains/serving/domain.irsd", "serving/domain.irsd"),
        ("domains/serving/serving.irsp", "serving/serving.irsp"),
        ("domains/serving/data/serving.jsonl", "serving/serving.jsonl"),
    ] {
        sandbox.write(to, std::fs::read_to_string(root().join(from)).unwrap());
    }
    sandbox
}

pub fn data(task: &str) -> String {
    format!("domains/{task}/data/{task}.jsonl")
}

/// `irsc learn` writes what the library computes: the snapshot's file, byte for byte.
#[test]
fn learn_writes_the_library_file_and_a_json_summary() {
    let sandbox = sandbox_with("learn-one", &["serving"]);
    let run = run_in(
        &sandbox.path(""),
        &["learn", &data("serving"), "--learner", "rrl", "-o", "serving.irs", "--format", "json"],
        &[],
    );
    assert_eq!(run.code, 0, "{}", run.snapshot());
    let written = std::fs::read_to_string(sandbox.path("serving.irs")).unwrap();
    let (table, model, emitted) = rrl_file("serving", 0);
    assert_eq!(written, emitted.text);
    let summary: serde_json::Value = serde_json::from_str(&run.stdout).unwrap();
    assert_eq!(
        (summary["learner"].as_str(), summary["seed"].as_u64(), summary["pool"].as_bool()),
        (Some("rrl"), Some(0), Some(false))
    );
    let task = &summary["tasks"][0];
    assert_eq!(task["task"], "serving");
    assert_eq!(task["rules"].as_u64(), Some(emitted.rules as u64));
    assert_eq!(task["conditions"].as_u64(), Some(emitted.conditions as u64));
    // The scores are the model's on its split (36 training, 9 validation rows of 45).
    let all: Vec<usize> = (0..table.len()).collect();
    let split = irs::learn::split::stratified(&table.labels, &all, irs::learn::split::Fractions::default(), 0);
    let scores = model.scores(&table, &split.validation);
    assert_eq!(task["validation"]["rows"].as_u64(), Some(9));
    assert_eq!(task["train"]["rows"].as_u64(), Some(36));
    assert_eq!(task["validation"]["accuracy"].as_f64(), scores.accuracy);
    for key in ["accuracy", "precision", "recall", "f1"] {
        assert!(task["train"].get(key).is_some(), "{key}");
    }
    // The file is what `irsc check` and `irsc fmt --check` accept.
    let check = run_in(&sandbox.path(""), &["check", "domains/serving/", "serving.irs", "--deny-warnings"], &[]);
    assert_eq!(check.code, 0, "{}", check.snapshot());
    let fmt = run_in(&sandbox.path(""), &["fmt", "--check", "serving.irs"], &[]);
    assert_eq!(fmt.code, 0, "{}", fmt.snapshot());
}

/// Several tasks go to `--out-dir`, one file each; the same data and seed give the same bytes
/// whatever the number of threads; another seed gives another file.
#[test]
fn learn_out_dir_is_deterministic_across_thread_counts() {
    let sandbox = sandbox_with("learn-dir", &["serving", "handover"]);
    let args = |dir: &'static str, seed: &'static str| {
        vec![
            "learn",
            "domains/serving/data/serving.jsonl",
            "domains/handover/data/handover.jsonl",
            "--learner",
            "rrl",
            "--seed",
            seed,
            "--out-dir",
            dir,
        ]
    };
    let one = run_in(&sandbox.path(""), &args("one", "1"), &[("RAYON_NUM_THREADS", "1")]);
    assert_eq!(one.code, 0, "{}", one.snapshot());
    let two = run_in(&sandbox.path(""), &args("two", "1"), &[("RAYON_NUM_THREADS", "2")]);
    assert_eq!(two.code, 0, "{}", two.snapshot());
    let other = run_in(&sandbox.path(""), &args("other", "2"), &[]);
    assert_eq!(other.code, 0, "{}", other.snapshot());
    for task in ["serving", "handover"] {
        let read = |dir: &str| std::fs::read_to_string(sandbox.path(&format!("{dir}/{task}.irs"))).unwrap();
        assert_eq!(read("one"), read("two"), "{task}");
        assert_ne!(read("one"), read("other"), "{task}");
        assert!(read("one").starts_with(&format!("rules rrl_{task} for {task}\n  decide by vote bias ")), "{task}");
        assert!(read("one").contains(" seed 1 split 0.8, 0.2\n"), "{task}");
    }
    assert!(one.stdout.contains("serving: ") && one.stdout.contains("handover: "), "{}", one.stdout);
}

/// The rule for outputs: `-o` with several tasks, an existing file without `--force`, and an
/// `--out-dir` where one of the files exists are refused before any training, nothing written.
#[test]
fn learn_refuses_outputs_before_any_work() {
    let sandbox = sandbox_with("learn-refused", &["serving", "handover"]);
    let both = ["domains/serving/data/serving.jsonl", "domains/handover/data/handover.jsonl"];
    let several = run_in(&sandbox.path(""), &["learn", both[0], both[1], "--learner", "rrl", "-o", "x.irs"], &[]);
    assert_eq!(several.code, 2, "{}", several.snapshot());
    assert!(several.stderr.contains("E0904"), "{}", several.stderr);
    assert!(!sandbox.path("x.irs").exists());
    sandbox.write("x.irs", "old");
    let exists = run_in(&sandbox.path(""), &["learn", both[0], "--learner", "rrl", "-o", "x.irs"], &[]);
    assert_eq!(exists.code, 2, "{}", exists.snapshot());
    assert!(exists.stderr.contains("E0902"), "{}", exists.stderr);
    assert_eq!(std::fs::read_to_string(sandbox.path("x.irs")).unwrap(), "old");
    sandbox.write("out/handover.irs", "old");
    let partly = run_in(&sandbox.path(""), &["learn", both[0], both[1], "--learner", "rrl", "--out-dir", "out"], &[]);
    assert_eq!(partly.code, 2, "{}", partly.snapshot());
    assert!(!sandbox.path("out/serving.irs").exists(), "all or nothing");
    let forced =
        run_in(&sandbox.path(""), &["learn", both[0], both[1], "--learner", "rrl", "--out-dir", "out", "--force"], &[]);
    assert_eq!(forced.code, 0, "{}", forced.snapshot());
    assert!(std::fs::read_to_string(sandbox.path("out/handover.irs")).unwrap().starts_with("rules rrl_handover"));
    for split in ["0.9,0.2", "0.8", "x,0.2"] {
        let bad =
            run_in(&sandbox.path(""), &["learn", both[0], "--learner", "rrl", "-o", "y.irs", "--split", split], &[]);
        assert_eq!(bad.code, 2, "{split}: {}", bad.snapshot());
        assert!(bad.stderr.contains("invalid `--split`"), "{}", bad.stderr);
    }
}

/// Data without a row (an empty file) is refused with E1002, exit 1, and nothing is written;
/// it used to exit 0 having learnt nothing.
#[test]
fn learn_refuses_data_without_rows() {
    let sandbox = Sandbox::new("learn-empty");
    sandbox.write("empty.jsonl", "");
    for format in ["human", "json"] {
        let run = run_in(
            &sandbox.path(""),
            &["learn", "empty.jsonl", "--learner", "rrl", "-o", "x.irs", "--format", format],
            &[],
        );
        assert_eq!(run.code, 1, "{}", run.snapshot());
        let shown = if format == "json" { &run.stdout } else { &run.stderr };
        assert!(shown.contains("E1002") && shown.contains("no row"), "{}", run.snapshot());
        assert!(!sandbox.path("x.irs").exists());
    }
}

/// `--pool`: one model over both tasks, a file per task that checks clean against its own
/// task, each rule's provenance hashing all rows.
#[test]
fn learn_pool_writes_a_valid_file_per_task() {
    let sandbox = sandbox_with("learn-pool", &["serving", "handover"]);
    let run = run_in(
        &sandbox.path(""),
        &[
            "learn",
            &data("serving"),
            &data("handover"),
            "--learner",
            "rrl",
            "--pool",
            "--out-dir",
            "out",
            "--format",
            "json",
        ],
        &[],
    );
    assert_eq!(run.code, 0, "{}", run.snapshot());
    let summary: serde_json::Value = serde_json::from_str(&run.stdout).unwrap();
    assert_eq!(summary["pool"].as_bool(), Some(true));
    let mut hashes = Vec::new();
    for task in ["serving", "handover"] {
        let text = std::fs::read_to_string(sandbox.path(&format!("out/{task}.irs"))).unwrap();
        assert_clean(task, &text);
        let hash = text.split(" hash \"").nth(1).unwrap().split('"').next().unwrap().to_string();
        hashes.push(hash);
    }
    assert_eq!(hashes[0], hashes[1], "a pooled model's rules name one dataset");
}

/// Data without its task's files nearby is checked against the bundled task of its name.
#[test]
fn learn_falls_back_to_the_bundled_task() {
    let sandbox = Sandbox::new("learn-embedded");
    sandbox.write("h.jsonl", std::fs::read_to_string(root().join(data("handover"))).unwrap());
    let run = run_in(&sandbox.path(""), &["learn", "h.jsonl", "--learner", "rrl", "-o", "h.irs"], &[]);
    assert_eq!(run.code, 0, "{}", run.snapshot());
    assert!(std::fs::read_to_string(sandbox.path("h.irs")).unwrap().contains("dataset \"h.jsonl\""));
}

/// `irsc rules diff`: the members whose decision flips, with the deciding rules, in text and
/// JSON; no flip between a file and itself.
#[test]
fn rules_diff_lists_flipped_members_with_their_rules() {
    let sandbox = sandbox_with("rules-diff", &["serving"]);
    sandbox.copy("rules/serving.irs");
    let (table, model, emitted) = rrl_file("serving", 0);
    sandbox.write("new.irs", &emitted.text);
    let run = run_in(
        &sandbox.path(""),
        &["rules", "diff", "rules/serving.irs", "new.irs", "--data", &data("serving"), "--format", "json"],
        &[],
    );
    let doc: serde_json::Value = serde_json::from_str(&run.stdout).unwrap_or_else(|_| panic!("{}", run.snapshot()));
    assert_eq!(doc["members"].as_u64(), Some(45));
    // The expected flips, computed independently: the bundled file's decisions against the
    // model's predictions.
    let lowered = lowered_with("serving", &std::fs::read_to_string(root().join("rules/serving.irs")).unwrap());
    let instances = lowered.problems[0].instances();
    let mut expected = Vec::new();
    for row in 0..table.len() {
        let instance = instances.iter().find(|i| table.ids[row] == format!("{}/{}", i.problem, i.member)).unwrap();
        let old = decide(&lowered.rules, &lowered.ir, instance, Strategy::Irs).objects[0].used;
        if old != model.predict(table.row(row)) {
            expected.push(table.ids[row].clone());
        }
    }
    let found: Vec<String> =
        doc["flips"].as_array().unwrap().iter().map(|f| f["id"].as_str().unwrap().to_string()).collect();
    let mut sorted = found.clone();
    sorted.sort();
    expected.sort();
    assert_eq!(sorted, expected);
    assert_eq!(run.code, if expected.is_empty() { 0 } else { 1 }, "{}", run.snapshot());
    for flip in doc["flips"].as_array().unwrap() {
        assert_ne!(flip["old"]["use"], flip["new"]["use"]);
        if flip["new"]["use"] == true {
            assert!(flip["new"]["rule"].is_string(), "{flip}");
        }
        assert!(flip["new"]["score"].is_number(), "a vote file's side has its score: {flip}");
    }
    let text =
        run_in(&sandbox.path(""), &["rules", "diff", "rules/serving.irs", "new.irs", "--data", &data("serving")], &[]);
    assert!(
        text.stdout.ends_with(&format!(
            "{} of 45 members flip\n",
            if expected.len() == 1 { "1 decision".to_string() } else { format!("{} decisions", expected.len()) }
        )),
        "{}",
        text.stdout
    );
    let same = run_in(&sandbox.path(""), &["rules", "diff", "new.irs", "new.irs", "--data", &data("serving")], &[]);
    assert_eq!(same.code, 0, "{}", same.snapshot());
    assert_eq!(same.stdout, "0 decisions of 45 members flip\n");
}

// ---------------------------------------------------------------------------------------------
// The weighted vote and features a task lacks
// ---------------------------------------------------------------------------------------------

/// `decide by vote`: the sign of the bias plus the matching rules' weights decides (a score of
/// exactly 0 avoids), and the explanation says how the vote came out.
#[test]
fn the_vote_decides_by_the_sign_of_bias_plus_weights() {
    let rules = |bias: &str| {
        format!(
            "rules vote for serving\n  decide by vote bias {bias}\n\nrule many: use tray\n  when count(o: item) > 2.5\n  weight 0.75\n\nrule far: use tray\n  when goal on(dining_goal, _)\n  weight 0.5\n\nrule near: avoid tray\n  when goal on(kitchen_counter_goal, _)\n  weight -2\n"
        )
    };
    let member = |lowered: &Lowered, name: &str| -> Instance {
        lowered.problems[0].instances().into_iter().find(|i| i.member == name).unwrap()
    };
    // n=3 at the dining table: many and far match: -1 + 0.75 + 0.5 = 0.25 > 0.
    let lowered = lowered_with("serving", &rules("-1"));
    let instance = member(&lowered, "n=3,goal_at=dining,tray_at=counter");
    let decision = decide(&lowered.rules, &lowered.ir, &instance, Strategy::Irs);
    let tray = &decision.objects[0];
    assert!(tray.used);
    let vote = tray.vote.as_ref().unwrap();
    assert_eq!((vote.bias, vote.score), (-1.0, 0.25));
    let voters: Vec<(&str, f64)> = vote.rules.iter().map(|r| (r.rule.as_str(), r.weight)).collect();
    assert_eq!(voters, vec![("many", 0.75), ("far", 0.5)]);
    assert_eq!(tray.rule.as_deref(), Some("many"), "the rule that pulled hardest towards use");
    let text = decision.text();
    assert!(text.contains("  vote: bias -1, +0.75 `many`, +0.5 `far` = 0.25 > 0\n"), "{text}");
    assert!(text.contains("reason: the bias and the weights of 2 matching rules sum to 0.25, above 0: use"), "{text}");
    let json = serde_json::to_value(tray).unwrap();
    assert_eq!(json["vote"]["score"], 0.25);
    // A score of exactly 0 avoids: -1.25 + 0.75 + 0.5.
    let lowered = lowered_with("serving", &rules("-1.25"));
    let decision =
        decide(&lowered.rules, &lowered.ir, &member(&lowered, "n=3,goal_at=dining,tray_at=counter"), Strategy::Irs);
    assert!(!decision.objects[0].used);
    assert_eq!(decision.objects[0].vote.as_ref().unwrap().score, 0.0);
    assert_eq!(decision.objects[0].rule, None, "no matching rule voted to avoid");
    // Nothing matches n=1 in the kitchen but the bias: 0.5 > 0 uses the tray.
    let lowered = lowered_with("serving", &rules("0.5"));
    let decision =
        decide(&lowered.rules, &lowered.ir, &member(&lowered, "n=1,goal_at=kitchen,tray_at=counter"), Strategy::Irs);
    assert!(decision.objects[0].used);
    assert!(decision.objects[0].reason.starts_with("no rule about `tray` matched and the bias alone is above 0"));
}

/// Under `--pool` a literal over a feature the task lacks folds to the table's value for the
/// task's rows: a fact of another domain is false (so `not` it holds and drops out of a
/// conjunction, and a conjunction needing it is pruned), a count or distance another task has
/// is NaN (every threshold false); the file names only the task's own conditions.
#[test]
fn pooled_features_a_task_lacks_fold_to_the_table_value() {
    let rows: Vec<Row> = TASKS.iter().flat_map(|task| committed(task)).collect();
    let table = Table::from_rows(&rows);
    let column = |name: &str| table.columns.iter().position(|c| c.key.to_string() == name).unwrap();
    let filled = column("goal filled(glass0)"); // pouring's
    let glasses = column("count(o: glass)"); // pouring's, NaN on serving rows
    let items = column("count(o: item)"); // serving's
    let lit = |column, test| Literal { column, test };
    let rule = |body, weight: f64| LearnedRule { body, verdict: Verdict::Use, weight, confidence: 1.0, support: 1 };
    let model = Model {
        learner: "pool".into(),
        mode: Mode::WeightedVote { bias: -0.5 },
        rules: vec![
            rule(Body::All(vec![lit(filled, Test::Fails), lit(items, Test::Above(2.5))]), 1.0),
            rule(Body::All(vec![lit(filled, Test::Holds), lit(items, Test::Above(0.5))]), 4.0),
            rule(Body::Any(vec![lit(glasses, Test::AtMost(10.0)), lit(glasses, Test::Above(-1.0))]), 8.0),
        ],
    };
    let serving: Vec<usize> = (0..table.len()).filter(|&r| table.ids[r].starts_with("serving/")).collect();
    assert!(serving.iter().all(|&r| table.row(r)[glasses].is_nan() && table.row(r)[filled] == 0.0));
    let emitted = emit_for(&model, &table, "serving", &serving);
    assert!(emitted.text.contains("rule r0: use tray\n  when count(o: item) > 2.5\n"), "{}", emitted.text);
    assert!(!emitted.text.contains("rule r1:") && !emitted.text.contains("rule r2:"), "{}", emitted.text);
    assert!(!emitted.text.contains("glass"), "{}", emitted.text);
    assert_eq!((emitted.rules, emitted.pruned), (1, 2));
    assert_decides_as_predicted(&model, &table, "serving", &serving, &emitted);
    // For pouring the same model keeps its own features and folds serving's count away.
    let pouring: Vec<usize> = (0..table.len()).filter(|&r| table.ids[r].starts_with("pouring/")).collect();
    let emitted = emit_for(&model, &table, "pouring", &pouring);
    assert!(!emitted.text.contains("count(o: item)"), "{}", emitted.text);
    assert_decides_as_predicted(&model, &table, "pouring", &pouring, &emitted);
}

/// The fenced blocks of a language in a markdown text, in order.
pub fn fenced<'m>(markdown: &'m str, lang: &str) -> Vec<&'m str> {
    let open = format!("```{lang}\n");
    markdown.split(&open).skip(1).map(|rest| &rest[..rest.find("```").unwrap()]).collect()
}

/// Tutorial 4 shows what `irsc learn`, the learnt file, `irsc plan` and `irsc rules diff` print
/// (the dataset of tutorial 3 is the bundled one, byte for byte, so it is copied, not generated).
#[test]
fn tutorial_four_shows_what_irsc_prints() {
    let markdown = std::fs::read_to_string(root().join("docs/tutorial/04-learning.md")).unwrap();
    let (texts, files) = (fenced(&markdown, "text"), fenced(&markdown, "irs"));
    // The RRL part's blocks come first; the ORS part's are tests/it/learn_ors.rs's.
    assert!(texts.len() >= 2 && !files.is_empty(), "{} text and {} irs blocks", texts.len(), files.len());
    let sandbox = tutorial_sandbox("tutorial4");
    sandbox.write("hand.irs", std::fs::read_to_string(root().join("rules/handwritten/serving.irs")).unwrap());
    let learn =
        run_in(&sandbox.path(""), &["learn", "serving/serving.jsonl", "--learner", "rrl", "-o", "learnt.irs"], &[]);
    assert_eq!((learn.code, learn.stdout.as_str()), (0, texts[0]), "{}", learn.snapshot());
    // The hash names the rows' bytes, which change with every field a dataset row gains; the
    // tutorial's shows one such version.
    let unhashed = |text: &str| {
        text.split(" hash \"")
            .enumerate()
            .map(|(i, part)| if i == 0 { part } else { &part[part.find('"').unwrap()..] })
            .collect::<Vec<_>>()
            .join(" hash \"H")
    };
    let learnt = std::fs::read_to_string(sandbox.path("learnt.irs")).unwrap();
    assert!(unhashed(&learnt).starts_with(&unhashed(files[0])), "the tutorial shows the file's start:\n{learnt}");
    let plan = run_in(
        &sandbox.path(""),
        &[
            "plan",
            "serving/domain.irsd",
            "serving/serving.irsp",
            "--rules",
            "learnt.irs",
            "--scenario",
            "n=3,goal_at=dining,tray_at=counter",
        ],
        &[],
    );
    assert_eq!(plan.code, 0, "{}", plan.snapshot());
    let shown = unhashed(&plan.stdout);
    for line in unhashed(texts[1]).lines() {
        match line.split_once('…') {
            Some((start, end)) => {
                assert!(shown.lines().any(|l| l.starts_with(start) && l.ends_with(end)), "`{line}` in\n{shown}")
            }
            None => assert!(shown.lines().any(|l| l == line), "`{line}` in\n{shown}"),
        }
    }
    let diff =
        run_in(&sandbox.path(""), &["rules", "diff", "hand.irs", "learnt.irs", "--data", "serving/serving.jsonl"], &[]);
    assert!(markdown.contains(&format!("`{}`", diff.stdout.lines().last().unwrap())), "{}", diff.stdout);
}
