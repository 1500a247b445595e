//! Integration tests of ORS: its rule files decide every bundled row's member exactly as the
//! model predicts, the committed rules/<task>.irs are its files at seed 0 with the default
//! split and `irsc plan` decides with them by default, and `irsc learn --learner ors` reports
//! its combination search.

use irs::learn::emit::Emitted;
use irs::learn::model::{Mode, Model};
use irs::learn::table::Table;

use crate::cli::run_in;
use crate::cli::Sandbox;
use crate::learn::{assert_decides_as_predicted, data, fenced, learnt_file, root, sandbox_with, TASKS};

/// The model and file `irsc learn domains/TASK/data/TASK.jsonl --learner ors` computes, through
/// the same library calls: the default split, ORS's defaults, the pool's learners, at `seed`.
fn ors_file(task: &str, seed: u64) -> (Table, irs::learn::ors::Trained, Emitted) {
    learnt_file(task, seed, |table, split| {
        let params = irs::learn::ors::Params::default();
        let learners = irs::learn::pool::LEARNERS;
        let trained =
            irs::learn::ors::train(table, &split.train, &split.validation, &params, seed, learners, &mut |_, _| {});
        (trained.model.clone(), trained)
    })
}

/// ORS's file of every bundled task at seed 0, as a snapshot; check- and fmt-clean, deciding
/// every row as the model predicts; within the aim (at most 12 rules of at most 6
/// conditions, the `use` default counted as a rule); and the committed rules/<task>.irs.
#[test]
fn ors_rule_files_of_the_bundled_tasks_decide_as_the_model_and_are_the_committed_rules() {
    for task in TASKS {
        let (table, trained, emitted) = ors_file(task, 0);
        let model: &Model = &trained.model;
        assert_eq!(model.mode, Mode::HighestConfidence);
        let rows: Vec<usize> = (0..table.len()).collect();
        assert_decides_as_predicted(model, &table, task, &rows, &emitted);
        insta::assert_snapshot!(format!("ors_{task}_seed0"), emitted.text);
        assert!(emitted.rules <= 12, "{task}: {} rules", emitted.rules);
        assert!(model.rules.iter().all(|r| r.body.literals().len() <= 6), "{task}");
        assert!(trained.pool.len() <= 24, "{task}");
        assert!((trained.examined as f64) < trained.space() * trained.runs.len() as f64, "{task}");
        let committed = std::fs::read_to_string(root().join(format!("rules/{task}.irs"))).unwrap();
        assert_eq!(
            committed, emitted.text,
            "rules/{task}.irs is not ORS's file at seed 0: regenerate it (docs/dev/learning.md)"
        );
    }
}

/// `irsc learn --learner ors` writes the library's file and reports the search: the pool's size,
/// the combinations examined against 2^|pool| per run, the runs and each run's rule count.
#[test]
fn learn_ors_writes_the_library_file_and_reports_the_search() {
    let sandbox = sandbox_with("learn-ors", &["handover"]);
    let run = run_in(
        &sandbox.path(""),
        &["learn", &data("handover"), "--learner", "ors", "-o", "handover.irs", "--format", "json"],
        &[],
    );
    assert_eq!(run.code, 0, "{}", run.snapshot());
    let (_, trained, emitted) = ors_file("handover", 0);
    assert_eq!(std::fs::read_to_string(sandbox.path("handover.irs")).unwrap(), emitted.text);
    let summary: serde_json::Value = serde_json::from_str(&run.stdout).unwrap();
    assert_eq!(summary["learner"], "ors");
    let search = &summary["tasks"][0]["search"];
    assert_eq!(search["pool"].as_u64(), Some(trained.pool.len() as u64));
    assert_eq!(search["runs"].as_u64(), Some(10));
    assert_eq!(search["examined"].as_u64(), Some(trained.examined));
    assert_eq!(search["space"].as_f64(), Some(trained.space() * 10.0));
    assert_eq!(search["rules_per_run"].as_array().map(Vec::len), Some(10));
    assert!(search["offered"].as_u64().unwrap() >= search["pool"].as_u64().unwrap());
    // Another seed, the same bytes whatever the thread count.
    let again = |threads: &'static str, out: &'static str| {
        run_in(
            &sandbox.path(""),
            &["learn", &data("handover"), "--learner", "ors", "--seed", "3", "-o", out],
            &[("RAYON_NUM_THREADS", threads)],
        )
    };
    assert_eq!(again("1", "a.irs").code, 0);
    assert_eq!(again("2", "b.irs").code, 0);
    let read = |f: &str| std::fs::read_to_string(sandbox.path(f)).unwrap();
    assert_eq!(read("a.irs"), read("b.irs"));
    assert!(read("a.irs").starts_with("rules ors_handover for handover\n  decide by confidence\n"));
    assert!(read("a.irs").contains(" seed 3 split 0.8, 0.2\n"));
}

/// The README's first command plans with the bundled (learnt) serving rules: the deciding rule
/// is ORS's, its provenance says so, and the lines the README shows are what it prints.
#[test]
fn plan_decides_with_the_learnt_rules_by_default() {
    let args = ["plan", "--scenario", "n=3,goal_at=dining,tray_at=counter"];
    let run = run_in(&root().join("tests"), &[&args[..], &["--format", "json"]].concat(), &[]);
    assert_eq!(run.code, 0, "{}", run.snapshot());
    let report: serde_json::Value = serde_json::from_str(&run.stdout).unwrap();
    let tray = &report["decision"][0];
    assert_eq!(tray["provenance"]["learner"], "ors", "{tray}");
    assert_eq!(tray["use"], true, "{tray}");
    assert!(tray["file"].as_str().unwrap().ends_with("rules/serving.irs"), "{tray}");
    let human = Sandbox::new("readme-first").run(&args);
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    let shown = fenced(&readme, "text");
    assert!(!shown.is_empty());
    for line in shown[0].lines() {
        assert!(human.stdout.lines().any(|l| l == line), "README's `{line}` in\n{}", human.stdout);
    }
}

/// Tutorial 4's ORS part: `irsc learn --learner ors` prints the line shown and writes the file
/// shown, which is the bundled rules/serving.irs, and planning with it prints the lines shown.
#[test]
fn tutorial_four_ors_part_shows_what_irsc_prints() {
    let markdown = std::fs::read_to_string(root().join("docs/tutorial/04-learning.md")).unwrap();
    let ors = &markdown[markdown.find("## ORS").unwrap()..];
    let (texts, files) = (fenced(ors, "text"), fenced(ors, "irs"));
    assert_eq!((texts.len(), files.len()), (2, 1));
    let sandbox = crate::learn::tutorial_sandbox("tutorial4-ors");
    let learn =
        run_in(&sandbox.path(""), &["learn", "serving/serving.jsonl", "--learner", "ors", "-o", "ors.irs"], &[]);
    assert_eq!((learn.code, learn.stdout.as_str()), (0, texts[0]), "{}", learn.snapshot());
    let learnt = std::fs::read_to_string(sandbox.path("ors.irs")).unwrap();
    assert_eq!(learnt, files[0]);
    assert_eq!(learnt, std::fs::read_to_string(root().join("rules/serving.irs")).unwrap());
    let plan = run_in(
        &sandbox.path(""),
        &[
            "plan",
            "serving/domain.irsd",
            "serving/serving.irsp",
            "--rules",
            "ors.irs",
            "--scenario",
            "n=3,goal_at=dining,tray_at=counter",
        ],
        &[],
    );
    assert_eq!(plan.code, 0, "{}", plan.snapshot());
    for line in texts[1].lines() {
        assert!(plan.stdout.lines().any(|l| l == line), "`{line}` in\n{}", plan.stdout);
    }
}
