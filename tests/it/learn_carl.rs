//! Integration tests of CARL (`irsc learn --learner carl`): the rule file of every bundled task
//! at seed 0 as a snapshot, deciding every row as CARL's completion predicts it, and the command
//! in both output formats, the same bytes on one thread as on two; CARL on random splits (and
//! pooled) decides row by row as predicted.

use irs::learn::emit::Emitted;
use irs::learn::model::Model;
use irs::learn::table::Table;

use crate::cli::run_in;
use crate::learn::{
    assert_decides_as_predicted, committed, data, emit_for, learnt_file, sandbox_with, table_of, TASKS,
};

/// The table, CARL's training result and the file `irsc learn domains/TASK/data/TASK.jsonl
/// --learner carl` computes, through the same library calls: the default split and CARL's
/// default parameters at `seed`.
fn carl_file(task: &str, seed: u64) -> (Table, irs::learn::carl::Trained, Emitted) {
    learnt_file(task, seed, |table, split| {
        let params = irs::learn::carl::Params::default();
        let trained = irs::learn::carl::train(table, &split.train, &split.validation, &params, seed, &mut |_| {});
        (trained.model.clone(), trained)
    })
}

/// CARL's rule file of every bundled task at seed 0, as a snapshot, check- and fmt-clean,
/// deciding every row's member exactly as CARL's own completion predicts the row (the model's
/// prediction is the completion's, and the file's decision the model's).
#[test]
fn carl_rule_files_of_the_bundled_tasks_decide_as_the_completion() {
    for task in TASKS {
        let (table, trained, emitted) = carl_file(task, 0);
        let model: &Model = &trained.model;
        assert_eq!(model.predict_all(&table), trained.predictions, "{task}");
        let rows: Vec<usize> = (0..table.len()).collect();
        assert_decides_as_predicted(model, &table, task, &rows, &emitted);
        assert!(emitted.text.starts_with(&format!("rules carl_{task} for {task}\n  decide by vote bias 0")), "{task}");
        assert!(emitted.rules > 0, "{task}: no rule\n{}", emitted.text);
        insta::assert_snapshot!(format!("carl_{task}_seed0"), emitted.text);
    }
}

/// `irsc learn --learner carl` writes what the library computes, with the human summary and
/// the JSON one; the same data and seed give the same bytes on one thread and on two.
#[test]
fn learn_carl_writes_the_library_file_in_both_formats_on_any_thread_count() {
    let sandbox = sandbox_with("learn-carl", &["serving"]);
    let (table, trained, emitted) = carl_file("serving", 0);
    let json = run_in(
        &sandbox.path(""),
        &["learn", &data("serving"), "--learner", "carl", "-o", "json.irs", "--format", "json"],
        &[("RAYON_NUM_THREADS", "1")],
    );
    assert_eq!(json.code, 0, "{}", json.snapshot());
    assert_eq!(std::fs::read_to_string(sandbox.path("json.irs")).unwrap(), emitted.text);
    let summary: serde_json::Value = serde_json::from_str(&json.stdout).unwrap();
    assert_eq!(summary["learner"].as_str(), Some("carl"));
    let task = &summary["tasks"][0];
    assert_eq!(task["rules"].as_u64(), Some(emitted.rules as u64));
    assert_eq!(task["conditions"].as_u64(), Some(emitted.conditions as u64));
    let all: Vec<usize> = (0..table.len()).collect();
    let split = irs::learn::split::stratified(&table.labels, &all, irs::learn::split::Fractions::default(), 0);
    assert_eq!(task["validation"]["accuracy"].as_f64(), trained.model.scores(&table, &split.validation).accuracy);

    let human = run_in(
        &sandbox.path(""),
        &["learn", &data("serving"), "--learner", "carl", "-o", "human.irs"],
        &[("RAYON_NUM_THREADS", "2")],
    );
    assert_eq!(human.code, 0, "{}", human.snapshot());
    assert_eq!(std::fs::read_to_string(sandbox.path("human.irs")).unwrap(), emitted.text);
    assert!(human.stdout.starts_with("serving: "), "{}", human.stdout);
    assert!(human.stdout.contains(&format!(": {} rule", emitted.rules)), "{}", human.stdout);
    let check = run_in(&sandbox.path(""), &["check", "domains/serving/", "human.irs", "--deny-warnings"], &[]);
    assert_eq!(check.code, 0, "{}", check.snapshot());
}

/// A CARL small enough for many runs in a debug build.
fn tiny() -> irs::learn::carl::Params {
    irs::learn::carl::Params { dim: 4, heads: 2, steps: 5, batch: 50, anchors: 100, ..Default::default() }
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig { cases: 2, failure_persistence: None, ..Default::default() })]

    /// CARL trained on a random split of each task (and, as `--pool` does, of all three tasks'
    /// rows together), emitted and decided row by row: the file decides as CARL's completion.
    #[test]
    fn carl_models_on_random_splits_decide_every_row_as_predicted(seed in proptest::prelude::any::<u64>()) {
        let pooled: Vec<irs::cpg::row::Row> = TASKS.iter().flat_map(|task| committed(task)).collect();
        let pooled = Table::from_rows(&pooled);
        for (task, table) in TASKS.iter().map(|task| (Some(*task), table_of(task))).chain([(None, pooled)]) {
            let all: Vec<usize> = (0..table.len()).collect();
            let split = irs::learn::split::stratified(&table.labels, &all, irs::learn::split::Fractions::default(), seed);
            let trained = irs::learn::carl::train(&table, &split.train, &split.validation, &tiny(), seed, &mut |_| {});
            assert_eq!(trained.model.predict_all(&table), trained.predictions);
            for target in task.map_or_else(|| TASKS.to_vec(), |task| vec![task]) {
                let rows: Vec<usize> = all.iter().copied().filter(|&r| table.ids[r].starts_with(&format!("{target}/"))).collect();
                let emitted = emit_for(&trained.model, &table, target, &rows);
                assert_decides_as_predicted(&trained.model, &table, target, &rows, &emitted);
            }
        }
    }
}
