//! Measurement driver for RRL: `rrl_train DATA.jsonl SEED TRAIN,VAL [SPLIT.tsv]` builds the
//! table and the stratified split exactly as `irsc learn` does (one task), trains RRL at the
//! default (IRS) hyper-parameters and prints one JSON line: rows, table columns, network
//! inputs, training seconds (training alone, without reading or emitting), the kept epoch,
//! accuracy on the training, validation and left-over (test) rows, and the number of rules.
//! With SPLIT.tsv it writes each row's id and split (`train`, `validation`, `test`), so that
//! benches/learn.py can train a peer on the same rows. Not part of the test suite.

use std::fmt::Write as _;
use std::path::Path;
use std::process::ExitCode;
use std::time::Instant;

use irs::cpg::store;
use irs::learn::rrl::{self, Params};
use irs::learn::split::{self, Fractions};
use irs::learn::table::Table;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (Some(path), Some(seed), Some(fractions)) = (
        args.first(),
        args.get(1).and_then(|s| s.parse::<u64>().ok()),
        args.get(2).and_then(|s| Fractions::parse(s).ok()),
    ) else {
        eprintln!("usage: rrl_train DATA.jsonl SEED TRAIN,VAL [SPLIT.tsv]");
        return ExitCode::from(2);
    };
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
    let trained = rrl::train(&table, &split.train, &split.validation, &Params::default(), seed, &mut |_| {});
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
        let mut text = String::new();
        for (part, rows) in [("train", &split.train), ("validation", &split.validation), ("test", &test)] {
            for &r in rows.iter() {
                let _ = writeln!(text, "{}\t{part}", table.ids.get(r).map_or("", String::as_str));
            }
        }
        if let Err(e) = std::fs::write(out, text) {
            eprintln!("{out}: {e}");
            return ExitCode::from(2);
        }
    }
    ExitCode::SUCCESS
}
