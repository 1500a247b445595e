//! What the learners' measurement drivers (rrl_train, carl_train) share: a dataset file's table
//! and its stratified split as `irsc learn` makes them, the rows left over as test rows, and a
//! model's accuracy on some rows as a JSON number, and the file of each row's split.

use std::path::Path;

use irs::cpg::store;
use irs::learn::model::Model;
use irs::learn::split::{self, Fractions, Split};
use irs::learn::table::Table;

/// The table of `path`, its split with `seed`, and the rows neither trains nor validates.
pub fn read(path: &str, seed: u64, fractions: Fractions) -> Result<(Table, Split, Vec<usize>), String> {
    let rows = store::read(Path::new(path)).map(|(_, parsed)| parsed.rows).map_err(|e| format!("{path}: {e:?}"))?;
    let table = Table::from_rows(&rows);
    let all: Vec<usize> = (0..table.len()).collect();
    let split = split::stratified(&table.labels, &all, fractions, seed);
    let test = all.into_iter().filter(|r| !split.train.contains(r) && !split.validation.contains(r)).collect();
    Ok((table, split, test))
}

/// The model's accuracy on `rows`, or `null` without rows.
pub fn accuracy(model: &Model, table: &Table, rows: &[usize]) -> String {
    let right =
        rows.iter().filter(|&&r| model.predict(table.row(r)) == table.labels.get(r).copied().unwrap_or(false)).count();
    if rows.is_empty() {
        "null".to_string()
    } else {
        format!("{}", right as f64 / rows.len() as f64)
    }
}

/// The command line `DATA.jsonl SEED TRAIN,VAL [MORE…]`: the path, the seed, the fractions and
/// every argument (MORE from index 3); `None` when the first three do not parse.
pub fn arguments() -> Option<(String, u64, Fractions, Vec<String>)> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let path = args.first()?.clone();
    let seed = args.get(1)?.parse::<u64>().ok()?;
    let fractions = Fractions::parse(args.get(2)?).ok()?;
    Some((path, seed, fractions, args))
}

/// A driver's inputs: the table, split and test rows of the command line's dataset, its seed
/// and every argument.
pub struct Run {
    pub table: Table,
    pub split: Split,
    pub test: Vec<usize>,
    pub seed: u64,
    pub args: Vec<String>,
}

/// Reads the command line and the dataset; on failure prints `usage` or the error and gives
/// the exit code 2.
pub fn start(usage: &str) -> Result<Run, std::process::ExitCode> {
    let Some((path, seed, fractions, args)) = arguments() else {
        eprintln!("usage: {usage}");
        return Err(std::process::ExitCode::from(2));
    };
    let (table, split, test) = read(&path, seed, fractions).map_err(|e| {
        eprintln!("{e}");
        std::process::ExitCode::from(2)
    })?;
    Ok(Run { table, split, test, seed, args })
}

/// Writes each row's id and part (`train`, `validation`, `test`) to `out`, one row a line, so
/// that benches/learn.py trains its peers on the same rows; prints the error and gives exit
/// code 2 on failure.
#[allow(dead_code, reason = "carl_train writes no split file")]
pub fn write_split(out: &str, table: &Table, split: &Split, test: &[usize]) -> Result<(), std::process::ExitCode> {
    use std::fmt::Write as _;
    let mut text = String::new();
    for (part, rows) in [("train", &split.train[..]), ("validation", &split.validation[..]), ("test", test)] {
        for &r in rows {
            let _ = writeln!(text, "{}\t{part}", table.ids.get(r).map_or("", String::as_str));
        }
    }
    std::fs::write(out, text).map_err(|e| {
        eprintln!("{out}: {e}");
        std::process::ExitCode::from(2)
    })
}
