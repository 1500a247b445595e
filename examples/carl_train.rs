//! Measurement driver for CARL: `carl_train DATA.jsonl SEED TRAIN,VAL [DIM HEADS STEPS BATCH ANCHORS]` builds
//! the table and the stratified split exactly as `irsc learn` does (one task), trains CARL at
//! the default parameters or at the given size, and prints one JSON line: rows, relations, the
//! samples drawn, training seconds (training alone), the first and last step's loss, accuracy
//! on the training, validation and left-over (test) rows, and the number of rules. Used by
//! benches/carl.py to compare the default model with the paper's size. Not part of the tests.

use std::process::ExitCode;
use std::time::Instant;

use irs::learn::carl::{self, Params};

#[path = "common/split_rows.rs"]
mod split_rows;

fn main() -> ExitCode {
    let split_rows::Run { table, split, test, seed, args } =
        match split_rows::start("carl_train DATA.jsonl SEED TRAIN,VAL [DIM HEADS STEPS BATCH ANCHORS]") {
            Ok(run) => run,
            Err(code) => return code,
        };
    let number = |i: usize| args.get(i).and_then(|s| s.parse::<usize>().ok());
    let mut params = Params::default();
    if let (Some(dim), Some(heads), Some(steps)) = (number(3), number(4), number(5)) {
        params = Params { dim, heads, steps, ..params };
    }
    if let (Some(batch), Some(anchors)) = (number(6), number(7)) {
        params = Params { batch, anchors, ..params };
    }
    let start = Instant::now();
    let trained = carl::train(&table, &split.train, &split.validation, &params, seed, &mut |_| {});
    let seconds = start.elapsed().as_secs_f64();
    let accuracy = |rows: &[usize]| split_rows::accuracy(&trained.model, &table, rows);
    let loss = |l: Option<&f64>| l.map_or_else(|| "null".to_string(), |l| format!("{l}"));
    println!(
        "{{\"rows\": {}, \"relations\": {}, \"samples\": {}, \"dim\": {}, \"heads\": {}, \"steps\": {}, \"seconds\": {seconds}, \"first_loss\": {}, \"last_loss\": {}, \"train\": {}, \"validation\": {}, \"test\": {}, \"test_rows\": {}, \"rules\": {}}}",
        table.len(),
        trained.graph.relations(),
        trained.samples,
        trained.net.dims.dim,
        trained.net.dims.heads,
        trained.losses.len(),
        loss(trained.losses.first()),
        loss(trained.losses.last()),
        accuracy(&split.train),
        accuracy(&split.validation),
        accuracy(&test),
        test.len(),
        trained.model.rules.len()
    );
    ExitCode::SUCCESS
}
