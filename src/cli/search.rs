//! The search options `irsc plan` and `irsc cpg` share: algorithm, heuristic and budgets.

use std::time::Duration;

use clap::ValueEnum;

use irs::plan::search::{Algorithm, Heuristic, Options, DEFAULT_BUDGET_MEMORY};

use crate::cli::{usage, ExitStatus};

#[derive(Debug, clap::Args)]
pub struct SearchArgs {
    /// Breadth-first search (the thesis's; it reproduces the reference's plans), A* or greedy
    /// best-first.
    #[arg(long, value_enum, default_value_t = SearchArg::Bfs)]
    pub search: SearchArg,

    /// The heuristic of `astar` (default `hmax`, admissible) and `gbfs` (default `hff`).
    #[arg(long, value_enum)]
    pub heuristic: Option<HeuristicArg>,

    /// Give up after expanding this many nodes (all sub-problems of a plan together).
    #[arg(long, value_name = "N")]
    pub budget_nodes: Option<u64>,

    /// Give up after this many seconds of search (all sub-problems of a plan together).
    #[arg(long, value_name = "SECONDS")]
    pub budget_time: Option<f64>,

    /// Give up when a search's counted memory exceeds SIZE: bytes, or with a suffix K, M or G
    /// (KiB, MiB, GiB), e.g. `512M` (default 2G; counted from the states stored, the open list
    /// and the ground task, so the outcome is the same on every machine).
    #[arg(long, value_name = "SIZE")]
    pub budget_memory: Option<String>,
}

/// A usage error in the search options: what is wrong and how to fix it.
#[derive(Clone, Debug, PartialEq)]
pub struct UsageError {
    pub message: String,
    pub help: String,
}

/// `4096`, `64K`, `512M`, `2G` (also `KiB`, `MiB`, `GiB`, any case) as bytes; `None` for anything
/// else, zero, or more than `u64` holds.
fn parse_size(text: &str) -> Option<u64> {
    let lower = text.trim().to_ascii_lowercase();
    let digits_end = lower.find(|c: char| !c.is_ascii_digit()).unwrap_or(lower.len());
    let (digits, unit) = lower.split_at(digits_end);
    let shift = match unit.trim_start() {
        "" | "b" => 0,
        "k" | "kb" | "kib" => 10,
        "m" | "mb" | "mib" => 20,
        "g" | "gb" | "gib" => 30,
        "t" | "tb" | "tib" => 40,
        _ => return None,
    };
    let value: u64 = digits.parse().ok()?;
    value.checked_mul(1u64 << shift).filter(|bytes| *bytes > 0)
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum SearchArg {
    Bfs,
    Astar,
    Gbfs,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum HeuristicArg {
    Blind,
    Hmax,
    Hadd,
    Hff,
    Lmcut,
}

impl SearchArgs {
    /// The planner's options; a usage error is printed (status 2).
    pub fn options(&self) -> Result<Options, ExitStatus> {
        self.try_options().map_err(|failure| usage(&failure.message, &failure.help))
    }

    /// The planner's options; a heuristic with breadth-first search, a time budget that is not a
    /// positive number of seconds, or a memory budget that is not a positive size, is a usage
    /// error.
    pub fn try_options(&self) -> Result<Options, UsageError> {
        let fail = |message: String, help: &str| UsageError { message, help: help.to_string() };
        let algorithm = match self.search {
            SearchArg::Bfs => Algorithm::Bfs,
            SearchArg::Astar => Algorithm::Astar,
            SearchArg::Gbfs => Algorithm::Gbfs,
        };
        let heuristic = match (self.search, self.heuristic) {
            (SearchArg::Bfs, Some(_)) => {
                return Err(fail(
                    "`--heuristic` has no effect with `--search bfs`".to_string(),
                    "use `--search astar` or `--search gbfs` with a heuristic",
                ));
            }
            (SearchArg::Bfs, None) => Heuristic::Blind,
            (SearchArg::Astar, None) => Heuristic::Hmax,
            (SearchArg::Gbfs, None) => Heuristic::Hff,
            (_, Some(HeuristicArg::Blind)) => Heuristic::Blind,
            (_, Some(HeuristicArg::Hmax)) => Heuristic::Hmax,
            (_, Some(HeuristicArg::Hadd)) => Heuristic::Hadd,
            (_, Some(HeuristicArg::Hff)) => Heuristic::Hff,
            (_, Some(HeuristicArg::Lmcut)) => Heuristic::Lmcut,
        };
        let budget_time = match self.budget_time {
            None => None,
            Some(seconds) if seconds.is_finite() && seconds > 0.0 => Some(Duration::from_secs_f64(seconds.min(1e9))),
            Some(seconds) => {
                return Err(fail(
                    format!("`--budget-time {seconds}` is not a positive number of seconds"),
                    "give the seconds all searches of one plan may take together, e.g. `--budget-time 30`",
                ));
            }
        };
        let budget_memory = match &self.budget_memory {
            None => DEFAULT_BUDGET_MEMORY,
            Some(text) => parse_size(text).ok_or_else(|| {
                fail(
                    format!("`--budget-memory {text}` is not a positive size"),
                    "give bytes or a size with K, M or G (KiB, MiB, GiB), e.g. `--budget-memory 512M`",
                )
            })?,
        };
        Ok(Options {
            algorithm,
            heuristic,
            budget_nodes: self.budget_nodes,
            budget_time,
            budget_memory: Some(budget_memory),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::parse_size;

    #[test]
    fn sizes_read_with_binary_suffixes_and_reject_zero_and_overflow() {
        assert_eq!(parse_size("4096"), Some(4096));
        assert_eq!(parse_size("64K"), Some(64 << 10));
        assert_eq!(parse_size("512m"), Some(512 << 20));
        assert_eq!(parse_size("2GiB"), Some(2 << 30));
        assert_eq!(parse_size("0"), None);
        assert_eq!(parse_size("-1"), None);
        assert_eq!(parse_size("1.5G"), None);
        assert_eq!(parse_size("99999999999T"), None);
        assert_eq!(parse_size("G"), None);
    }
}
