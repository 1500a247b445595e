//! Measurement driver for RRL: `rrl_train DATA.jsonl SEED TRAIN,VAL [SPLIT.tsv]` builds the
//! table and the stratified split exactly as `irsc learn` does (one task), trains RRL at the
//! default (IRS) hyper-parameters and prints one JSON line: rows, table columns, network
//! inputs, training seconds (training alone, without reading or emitting), the kept epoch,
//! accuracy on the training, validation and left-over (test) rows, and the number of rules.
//! With SPLIT.tsv it writes each row's id and split (`train`, `validation`, `test`), so that
//! benches/learn.py can train a peer on the same rows. Not part of the test suite.

use std::process::ExitCode;
use std::time::Instant;

use irs::learn::rrl::{self, Params};

#[path = "common/split_rows.rs"]
mod split_rows;

fn main() -> ExitCode {
    let split_rows::Run { table, split, test, seed, args } =
        match split_rows::start("rrl_train DATA.jsonl SEED TRAIN,VAL [SPLIT.tsv]") {
            Ok(run) => run,
            Err(code) => return code,
        };
    let start = Instant::now();
    let trained = rrl::train(&table, &split.train, &split.validation, &Params::default(), seed, &mut |_| {});
    let seconds = start.elapsed().as_secs_f64();
    let accuracy = |rows: &[usize]| split_rows::accuracy(&trained.model, &table, rows);
    println!(
        "{{\"rows\": {}, \"columns\": {}, \"inputs\": {}, \"seconds\": {seconds}, \"epoch\": {}, \"train\": {}, \"validation\": {}, \"test\": {}, \"rules\": {}}}",
        table.len(),
        table.width(),
        trained.inputs,
        trained.epoch,
        accuracy(&split.train),
        accuracy(&split.validation),
        accuracy(&test),
        trained.model.rules.len()
    );
    if let Some(out) = args.get(3) {
        if let Err(code) = split_rows::write_split(out, &table, &split, &test) {
            return code;
        }
    }
    ExitCode::SUCCESS
}
