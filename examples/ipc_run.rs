//! Measurement driver for the IPC benchmarks: `ipc_run DOMAIN PROBLEM SEARCH HEURISTIC SECONDS`.
//!
//! Prints one tab-separated line: outcome, plan cost, expanded nodes, grounding and search
//! seconds. It exists to time the planner without the CLI; it is not part of the test suite.

use std::time::{Duration, Instant};

use irs::lower::{lower_unit, Unit};
use irs::plan::ground::ground;
use irs::plan::search::{search, Algorithm, Heuristic, Options, Outcome};
use irs::source::SourceFile;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let [_, domain, problem, algorithm, heuristic, seconds] = args.as_slice() else {
        eprintln!("usage: ipc_run DOMAIN PROBLEM bfs|astar|gbfs blind|hmax|hadd|hff|lmcut SECONDS");
        std::process::exit(2);
    };
    let read = |p: &String| std::fs::read_to_string(p).unwrap_or_default();
    let start = Instant::now();
    let dfile = SourceFile::new(domain.clone(), read(domain));
    let pfile = SourceFile::new(problem.clone(), read(problem));
    let d = irs::pddl::parse_domain(&dfile);
    let p = irs::pddl::parse_problem(&pfile);
    let (Some(dast), Some(past)) = (d.ast, p.ast) else {
        println!("parse-error");
        return;
    };
    let unit = Unit { domain: Some((dfile, dast.clone())), problems: vec![(pfile, past)], rules: vec![] };
    let lowered = lower_unit(&unit);
    let Some((instance, _)) = lowered.problems.first().and_then(|p| p.build(0)) else {
        println!("lower-error");
        return;
    };
    let task = match ground(&lowered.ir, &instance) {
        Ok(task) => task,
        Err(e) => {
            println!("ground-error\t{e}");
            return;
        }
    };
    let grounded = start.elapsed().as_secs_f64();
    let algorithm = match algorithm.as_str() {
        "bfs" => Algorithm::Bfs,
        "astar" => Algorithm::Astar,
        _ => Algorithm::Gbfs,
    };
    let heuristic = match heuristic.as_str() {
        "blind" => Heuristic::Blind,
        "hmax" => Heuristic::Hmax,
        "hadd" => Heuristic::Hadd,
        "lmcut" => Heuristic::Lmcut,
        _ => Heuristic::Hff,
    };
    // `n500` is a budget of 500 expanded nodes, anything else seconds.
    let options = match seconds.strip_prefix('n') {
        Some(nodes) => {
            Options { algorithm, heuristic, budget_nodes: nodes.parse().ok(), budget_time: None, budget_memory: None }
        }
        None => {
            let budget = Duration::from_secs_f64(seconds.parse().unwrap_or(10.0));
            Options { algorithm, heuristic, budget_nodes: None, budget_time: Some(budget), budget_memory: None }
        }
    };
    let outcome = search(&task, &options);
    let (name, cost) = match &outcome {
        Outcome::Found { cost, .. } => ("found", *cost),
        Outcome::Unsolvable { .. } => ("unsolvable", f64::NAN),
        Outcome::Budget { .. } => ("budget", f64::NAN),
    };
    let stats = outcome.stats();
    println!(
        "{name}\t{cost}\t{}\t{:.3}\t{:.3}\t{}\t{}",
        stats.expanded,
        grounded,
        stats.seconds,
        task.actions.len(),
        task.facts.len()
    );
}
