//! Integration tests of rule learning: emitted rule files decide every bundled row's member
//! exactly as the model predicts it (random models in both modes, pooled models, RRL), the
//! weighted vote of the decision, and `irsc learn` / `irsc rules diff`.

use std::path::Path;
use std::sync::Arc;

use irs::cpg::row::Row;
use irs::decide::{decide, Strategy};
use irs::learn::emit::{emit, Emitted, Source, Target};
use irs::learn::model::{Body, LearnedRule, Literal, Mode, Model, Test};
use irs::learn::rrl::rng::Rng;
use irs::learn::table::{ColumnKind, Table};
use irs::lower::{lower_unit, Lowered, Unit};
use irs::model::Instance;
use irs::source::SourceFile;
use irs::syntax::ast::{DomainFile, ProblemFile, Verdict};
use irs::syntax::{parse_domain, parse_problem, parse_rules};
use proptest::prelude::*;

use crate::common::Built;

pub const TASKS: &[&str] = &["serving", "pouring", "handover"];

fn root() -> &'static Path {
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
fn emit_for(model: &Model, table: &Table, task: &str, rows: &[usize]) -> Emitted {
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
fn assert_decides_as_predicted(model: &Model, table: &Table, task: &str, rows: &[usize], emitted: &Emitted) {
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

fn table_of(task: &str) -> Table {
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
    let rows = committed(task);
    let table = Table::from_rows(&rows);
    let all: Vec<usize> = (0..table.len()).collect();
    let fractions = irs::learn::split::Fractions::default();
    let split = irs::learn::split::stratified(&table.labels, &all, fractions, seed);
    let params = irs::learn::rrl::Params::default();
    let trained = irs::learn::rrl::train(&table, &split.train, &split.validation, &params, seed, &mut |_| {});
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
    let emitted = emit(&trained.model, &table, &target, &source).unwrap();
    (table, trained.model, emitted)
}

/// The RRL rule file of every bundled task at seed 0, as a snapshot (any change in learning
/// shows as a diff in review), check- and fmt-clean, deciding every row as the model predicts.
/// Debug builds train pouring's 165 rows in about 30 s; the other two take a few seconds.
#[test]
fn rrl_rule_files_of_the_bundled_tasks_decide_as_the_model() {
    for task in TASKS {
        let (table, model, emitted) = rrl_file(task, 0);
        let rows: Vec<usize> = (0..table.len()).collect();
        assert_decides_as_predicted(&model, &table, task, &rows, &emitted);
        insta::assert_snapshot!(format!("rrl_{task}_seed0"), emitted.text);
    }
}
