//! Measurement driver for ORS: `ors_train DATA.jsonl SEED TRAIN,VAL [SPLIT.tsv]` builds the
//! table and the stratified split exactly as `irsc learn` does (one task), trains ORS at the
//! defaults and prints one JSON line: rows, pool size, the seconds of the whole of `ors::train`
//! and of the pool alone (the combination search is the difference), the combinations examined
//! against 2^|pool| per run, accuracy on the training, validation and left-over (test) rows, the
//! rules and conditions of the model (`ors::train` is `pool::pool` then `ors::combine`, timed apart), and RRL's and CARL's right test rows on the same split (trained as
//! `irsc learn --learner rrl` does) and CARL's. With SPLIT.tsv it writes each row's id and split (`train`,
//! `validation`, `test`), so that benches/learn.py can train peers on the same rows. With
//! `ORS_LEVELS=1` in the environment it prints every run's levels to stderr. Not part of the
//! test suite.

use std::process::ExitCode;
use std::time::Instant;

use irs::learn::model::Model;
use irs::learn::{carl, ors, pool, rrl};

#[path = "common/split_rows.rs"]
mod split_rows;

fn main() -> ExitCode {
    let split_rows::Run { table, split, test, seed, args } =
        match split_rows::start("ors_train DATA.jsonl SEED TRAIN,VAL [SPLIT.tsv]") {
            Ok(run) => run,
            Err(code) => return code,
        };
    let params = ors::Params::default();
    let start = Instant::now();
    let pool = pool::pool(&table, &split.train, seed, pool::LEARNERS, params.cap);
    let pool_seconds = start.elapsed().as_secs_f64();
    let trained = ors::combine(&table, pool, &split.train, &split.validation, &params, seed, &mut |_, _| {});
    let seconds = start.elapsed().as_secs_f64();
    if std::env::var_os("ORS_LEVELS").is_some() {
        for (i, c) in trained.pool.iter().enumerate() {
            eprintln!("pool {i}: {:?} {:?} conf {} support {}", c.verdict, c.literals, c.confidence, c.support);
        }
        for run in &trained.runs {
            eprintln!("run (chosen {:?}, examined {})", run.chosen, run.examined);
            for l in &run.levels {
                eprintln!(
                    "  {:?} default_use {} conditions {} train {:.3} val {:.3} interp {:.3} balance {:.4}",
                    l.rules,
                    l.default_use,
                    l.conditions,
                    l.train_accuracy,
                    l.validation_accuracy,
                    l.interpretability,
                    l.balance
                );
            }
        }
        eprintln!("joined {:?} default_use {}", trained.rules, trained.default_use);
    }
    let rrl = rrl::train(&table, &split.train, &split.validation, &rrl::Params::default(), seed, &mut |_| {}).model;
    let carl = carl::train(&table, &split.train, &split.validation, &carl::Params::default(), seed, &mut |_| {}).model;
    let accuracy = |model: &Model, rows: &[usize]| split_rows::accuracy(model, &table, rows);
    let right = |model: &Model| {
        test.iter().filter(|&&r| model.predict(table.row(r)) == table.labels.get(r).copied().unwrap_or(false)).count()
    };
    let conditions: usize = trained.model.rules.iter().map(|r| r.body.literals().len()).sum();
    println!(
        "{{\"rows\": {}, \"pool\": {}, \"seconds\": {seconds}, \"pool_seconds\": {pool_seconds}, \"examined\": {}, \"space\": {}, \"train\": {}, \"validation\": {}, \"test\": {}, \"test_rows\": {}, \"test_right\": {}, \"rules\": {}, \"conditions\": {conditions}, \"rrl_test\": {}, \"rrl_test_right\": {}, \"rrl_rules\": {}, \"carl_test_right\": {}, \"carl_rules\": {}}}",
        table.len(),
        trained.pool.len(),
        trained.examined,
        trained.space() * trained.runs.len() as f64,
        accuracy(&trained.model, &split.train),
        accuracy(&trained.model, &split.validation),
        accuracy(&trained.model, &test),
        test.len(),
        right(&trained.model),
        trained.model.rules.len(),
        accuracy(&rrl, &test),
        right(&rrl),
        rrl.rules.len(),
        right(&carl),
        carl.rules.len(),
    );
    if let Some(out) = args.get(3) {
        if let Err(code) = split_rows::write_split(out, &table, &split, &test) {
            return code;
        }
    }
    ExitCode::SUCCESS
}
