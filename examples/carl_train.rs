//! Measurement driver for CARL: `carl_train DATA.jsonl SEED TRAIN,VAL [DIM HEADS STEPS BATCH ANCHORS]` builds
//! the table and the stratified split exactly as `irsc learn` does (one task), trains CARL at
//! the default parameters or at the given size, and prints one JSON line: rows, relations, the
//! samples drawn, training seconds (training alone), the first and last step's loss, accuracy
//! on the training, validation and left-over (test) rows, and the number of rules. Used by
//! benches/carl.py to compare the default model with the paper's size. Not part of the tests.

use std::path::Path;
use std::process::ExitCode;
use std::time::Instant;

use irs::cpg::store;
use irs::learn::carl::{self, Params};
use irs::learn::split::{self, Fractions};
use irs::learn::table::Table;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (Some(path), Some(seed), Some(fractions)) = (
        args.first(),
        args.get(1).and_then(|s| s.parse::<u64>().ok()),
        args.get(2).and_then(|s| Fractions::parse(s).ok()),
    ) else {
        eprintln!("usage: carl_train DATA.jsonl SEED TRAIN,VAL [DIM HEADS STEPS BATCH ANCHORS]");
        return ExitCode::from(2);
    };
    let number = |i: usize| args.get(i).and_then(|s| s.parse::<usize>().ok());
    let mut params = Params::default();
    if let (Some(dim), Some(heads), Some(steps)) = (number(3), number(4), number(5)) {
        params = Params { dim, heads, steps, ..params };
    }
    if let (Some(batch), Some(anchors)) = (number(6), number(7)) {
        params = Params { batch, anchors, ..params };
    }
    let rows = match store::read(Path::new(path)) {
        Ok((_, parsed)) => parsed.rows,
        Err(e) => {
            eprintln!("{path}: {e:?}");
            return ExitCode::from(2);
        }
    };
    let table = Table::from_rows(&rows);
    let all: Vec<usize> = (0..table.len()).collect();
    let split = split::stratified(&table.labels, &all, fractions, seed);
    let test: Vec<usize> =
        all.iter().copied().filter(|r| !split.train.contains(r) && !split.validation.contains(r)).collect();
    let start = Instant::now();
    let trained = carl::train(&table, &split.train, &split.validation, &params, seed, &mut |_| {});
    let seconds = start.elapsed().as_secs_f64();
    let accuracy = |rows: &[usize]| -> String {
        let right = rows
            .iter()
            .filter(|&&r| trained.model.predict(table.row(r)) == table.labels.get(r).copied().unwrap_or(false))
            .count();
        if rows.is_empty() {
            "null".to_string()
        } else {
            format!("{}", right as f64 / rows.len() as f64)
        }
    };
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
