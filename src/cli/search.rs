//! The search options `irsc plan` and `irsc cpg` share: algorithm, heuristic and budgets.

use std::time::Duration;

use clap::ValueEnum;

use irs::plan::search::{Algorithm, Heuristic, Options};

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
}

impl SearchArgs {
    /// The planner's options; a heuristic with breadth-first search, or a budget that is not a
    /// positive number of seconds, is a usage error.
    pub fn options(&self) -> Result<Options, ExitStatus> {
        let algorithm = match self.search {
            SearchArg::Bfs => Algorithm::Bfs,
            SearchArg::Astar => Algorithm::Astar,
            SearchArg::Gbfs => Algorithm::Gbfs,
        };
        let heuristic = match (self.search, self.heuristic) {
            (SearchArg::Bfs, Some(_)) => {
                return Err(usage(
                    "`--heuristic` has no effect with `--search bfs`",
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
        };
        let budget_time = match self.budget_time {
            None => None,
            Some(seconds) if seconds.is_finite() && seconds > 0.0 => Some(Duration::from_secs_f64(seconds.min(1e9))),
            Some(seconds) => {
                return Err(usage(
                    &format!("`--budget-time {seconds}` is not a positive number of seconds"),
                    "give the seconds all searches of one plan may take together, e.g. `--budget-time 30`",
                ));
            }
        };
        Ok(Options { algorithm, heuristic, budget_nodes: self.budget_nodes, budget_time })
    }
}
