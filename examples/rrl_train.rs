//! Measurement driver for RRL: `rrl_train DATA.jsonl [EPOCHS]` trains RRL at the IRS
//! hyper-parameters (seed 0, every fifth labelled row validating) and prints one tab-separated
//! line: rows, table columns, network inputs, training seconds, kept epoch, training and
//! validation accuracy, rules. It exists to time the learner without the CLI (benches/learn.py);
//! it is not part of the test suite.

use std::path::Path;
use std::process::ExitCode;
use std::time::Instant;

use irs::cpg::store;
use irs::learn::rrl::{self, Params};
use irs::learn::table::Table;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some(path) = args.first() else {
        eprintln!("usage: rrl_train DATA.jsonl [EPOCHS]");
        return ExitCode::from(2);
    };
    let mut params = Params::default();
    if let Some(epochs) = args.get(1).and_then(|e| e.parse().ok()) {
        params.epochs = epochs;
    }
    let rows = match store::read(Path::new(path)) {
        Ok((_, parsed)) => parsed.rows,
        Err(e) => {
            eprintln!("{path}: {e:?}");
            return ExitCode::from(2);
        }
    };
    let table = Table::from_rows(&rows);
    let (train, validation): (Vec<usize>, Vec<usize>) = (0..table.len()).partition(|i| i % 5 != 0);
    let start = Instant::now();
    let trained = rrl::train(&table, &train, &validation, &params, 0, &mut |_| {});
    let seconds = start.elapsed().as_secs_f64();
    let kept = trained.log.iter().find(|l| l.epoch == trained.epoch);
    println!(
        "{}\t{}\t{}\t{seconds:.3}\t{}\t{:.4}\t{:.4}\t{}",
        table.len(),
        table.width(),
        trained.inputs,
        trained.epoch,
        kept.map_or(f64::NAN, |l| l.train_accuracy),
        kept.and_then(|l| l.validation_accuracy).unwrap_or(f64::NAN),
        trained.model.rules.len()
    );
    ExitCode::SUCCESS
}
