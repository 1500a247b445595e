//! ORS on planted rules with stand-in learners (the bundled tasks with the real pool are
//! tests/it/learn_ors.rs's, which a debug build trains once).

use super::*;
use crate::learn::model::{Literal, Test};
use crate::learn::table::test_support::{planted, synthetic};

fn lit(column: usize, test: Test) -> Literal {
    Literal { column, test }
}

fn rule(verdict: Verdict, literals: Vec<Literal>) -> LearnedRule {
    LearnedRule { body: Body::All(literals), verdict, weight: 0.0, confidence: 0.0, support: 0 }
}

/// A stand-in learner: the planted rules, decoys, and a disjunction, whatever the rows.
fn planted_learner(_: &Table, _: &[usize], _: u64) -> Model {
    let rules = vec![
        rule(Verdict::Use, vec![lit(5, Test::Holds)]),
        rule(Verdict::Use, vec![lit(0, Test::Holds), lit(3, Test::Holds)]),
        rule(Verdict::Avoid, vec![lit(0, Test::Fails), lit(7, Test::Fails)]),
        rule(Verdict::Use, vec![lit(7, Test::Holds), lit(12, Test::Fails)]),
        rule(Verdict::Use, vec![lit(7, Test::Holds), lit(12, Test::Fails), lit(2, Test::Holds)]),
        rule(Verdict::Avoid, vec![lit(9, Test::Holds), lit(1, Test::Fails)]),
        LearnedRule { body: Body::Any(vec![lit(4, Test::Holds), lit(6, Test::Fails)]), ..rule(Verdict::Avoid, vec![]) },
    ];
    Model { learner: "planted".to_string(), mode: Mode::WeightedVote { bias: 0.0 }, rules }
}

static PLANTED: &[Learner] = &[Learner { name: "planted", learn: planted_learner }];

/// Every fifth row validates, the others train.
fn split(n: usize) -> (Vec<usize>, Vec<usize>) {
    (0..n).partition(|i| i % 5 != 0)
}

fn assert_model_is_the_combination(table: &Table, trained: &Trained) {
    for r in 0..table.len() {
        let row = table.row(r);
        assert_eq!(
            trained.model.predict(row),
            predict(&trained.pool, &trained.rules, trained.default_use, row),
            "row {r}"
        );
    }
    assert_eq!(trained.model.mode, Mode::HighestConfidence);
    assert_eq!(trained.model.learner, "ors");
    assert!(trained.rules.windows(2).all(|w| w[0] < w[1]));
}

#[test]
fn planted_rules_are_found_among_decoys() {
    let table = synthetic(400, 16, 1, planted);
    let (train, validation) = split(table.len());
    let trained = super::train(&table, &train, &validation, &Params::default(), 0, PLANTED, &mut |_, _| {});
    assert_model_is_the_combination(&table, &trained);
    let chosen: Vec<&Candidate> = trained.rules.iter().map(|&r| &trained.pool[r]).collect();
    let mut bodies: Vec<&[Literal]> = chosen.iter().map(|c| c.literals.as_slice()).collect();
    bodies.sort_by_key(|b| b.len());
    assert_eq!(
        bodies,
        vec![&[lit(0, Test::Holds), lit(3, Test::Holds)][..], &[lit(7, Test::Holds), lit(12, Test::Fails)][..]]
    );
    assert!(chosen.iter().all(|c| c.verdict == Verdict::Use && c.confidence == 1.0));
    assert!(!trained.default_use);
    let right = (0..table.len()).filter(|&r| trained.model.predict(table.row(r)) == table.labels[r]).count();
    assert_eq!(right, table.len());
    // Every run found the two rules at level 2 and stopped growing there.
    for run in &trained.runs {
        assert_eq!(run.levels.len(), 2, "{:?}", run.levels);
        assert_eq!(run.chosen, Some(1));
        assert_eq!(run.levels[1].train_accuracy, 1.0);
    }
    assert_eq!(trained.runs.len(), 10);
    assert!(trained.examined > 0 && (trained.examined as f64) < trained.space() * 10.0);
}

#[test]
fn the_pool_is_measured_on_training_rows_and_a_disjunction_is_split() {
    let table = synthetic(200, 16, 2, planted);
    let (train, _) = split(table.len());
    let pool = pool::pool(&table, &train, 0, PLANTED, 24);
    // The disjunction gives two one-literal rules; the confidences are the training rows'.
    for c in &pool.rules {
        let matched: Vec<usize> = train.iter().copied().filter(|&r| c.holds(table.row(r))).collect();
        let agree = matched.iter().filter(|&&r| table.labels[r] == (c.verdict == Verdict::Use)).count();
        assert_eq!(c.support, matched.len() as u64);
        assert_eq!(c.confidence, agree as f64 / matched.len() as f64);
        assert!(c.confidence > 0.5);
    }
    assert!(pool
        .rules
        .iter()
        .any(|c| c.literals == vec![lit(4, Test::Holds)] || c.literals == vec![lit(6, Test::Fails)]));
    // `not init p(x12)` holds exactly where the column is 0.
    let negated = Candidate {
        literals: vec![lit(12, Test::Fails)],
        verdict: Verdict::Use,
        confidence: 1.0,
        support: 0,
        learner: "t",
    };
    assert!((0..table.len()).all(|r| negated.holds(table.row(r)) == (table.row(r)[12] == 0.0)));
    // A cap takes both verdicts: half each, the best first.
    let capped = pool::pool(&table, &train, 0, PLANTED, 2);
    assert_eq!(capped.rules.len(), 2);
    assert_eq!(capped.rules.iter().filter(|c| c.verdict == Verdict::Use).count(), 1);
}

/// A learner that records the rows it was given, to show that no validation row reaches it.
fn recording_learner(table: &Table, train: &[usize], seed: u64) -> Model {
    SEEN.with(|seen| seen.borrow_mut().push(train.to_vec()));
    planted_learner(table, train, seed)
}

thread_local! {
    static SEEN: std::cell::RefCell<Vec<Vec<usize>>> = const { std::cell::RefCell::new(Vec::new()) };
}

#[test]
fn no_validation_row_shapes_the_pool() {
    let table = synthetic(150, 16, 3, planted);
    let (train, validation) = split(table.len());
    let learners = [Learner { name: "recording", learn: recording_learner }];
    let trained = super::train(&table, &train, &validation, &Params::default(), 0, &learners, &mut |_, _| {});
    SEEN.with(|seen| assert_eq!(*seen.borrow(), vec![train.clone()]));
    // Flipping every validation label changes no pool rule.
    let mut flipped = table.clone();
    for &r in &validation {
        flipped.labels[r] = !flipped.labels[r];
    }
    let again = super::train(&flipped, &train, &validation, &Params::default(), 0, &learners, &mut |_, _| {});
    assert_eq!(again.pool, trained.pool);
}

#[test]
fn runs_are_seeded_and_deterministic() {
    let table = synthetic(120, 16, 4, |r| planted(r) != (r[9] == 1.0 && r[1] == 0.0 && r[2] == 1.0));
    let (train, validation) = split(table.len());
    let go = |seed| super::train(&table, &train, &validation, &Params::default(), seed, PLANTED, &mut |_, _| {});
    let (a, b) = (go(5), go(5));
    assert_eq!(a, b);
    assert_model_is_the_combination(&table, &a);
    let c = go(6);
    assert_ne!(
        a.runs.iter().map(|r| &r.train).collect::<Vec<_>>(),
        c.runs.iter().map(|r| &r.train).collect::<Vec<_>>()
    );
    // Each run's splits are disjoint and cover the given rows.
    for run in &a.runs {
        let mut all: Vec<usize> = run.train.iter().chain(&run.validation).copied().collect();
        all.sort_unstable();
        let mut given: Vec<usize> = train.iter().chain(&validation).copied().collect();
        given.sort_unstable();
        assert_eq!(all, given);
        // The chosen level has the highest balance, and no level of equal balance fits more
        // training rows.
        let chosen = run.chosen.and_then(|c| run.levels.get(c)).expect("a chosen level");
        for level in &run.levels {
            assert!(level.balance <= chosen.balance);
            assert!(level.balance < chosen.balance || level.train_accuracy <= chosen.train_accuracy);
        }
    }
}

#[test]
fn an_avoid_combination_states_its_use_default_as_the_lowest_rule() {
    // Use unless x0 or x1: the avoid rules decide, the rest is use.
    let table = synthetic(200, 16, 5, |r| r[0] == 0.0 && r[1] == 0.0);
    let learner = |_: &Table, _: &[usize], _: u64| Model {
        learner: "t".to_string(),
        mode: Mode::HighestConfidence,
        rules: vec![rule(Verdict::Avoid, vec![lit(0, Test::Holds)]), rule(Verdict::Avoid, vec![lit(1, Test::Holds)])],
    };
    let learners = [Learner { name: "t", learn: learner }];
    let (train, validation) = split(table.len());
    let trained = super::train(&table, &train, &validation, &Params::default(), 0, &learners, &mut |_, _| {});
    assert_model_is_the_combination(&table, &trained);
    assert!(trained.default_use);
    let last = trained.model.rules.last().unwrap();
    assert_eq!((last.verdict, &last.body), (Verdict::Use, &Body::All(vec![])));
    assert!(trained.model.rules.iter().all(|r| r.confidence >= last.confidence));
    assert!((0..table.len()).all(|r| trained.model.predict(table.row(r)) == table.labels[r]));
}
