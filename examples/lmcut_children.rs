//! Diagnostic driver: `lmcut_children DOMAIN PROBLEM [DEPTH]` prints LM-cut's value of the
//! initial state and of every state reachable within DEPTH steps (default 1), one line per
//! state with the actions leading there, over the task A* with LM-cut searches (the relevance
//! projection). It exists to compare the heuristic's values with Fast Downward's state by state;
//! it is not part of the test suite.

use irs::lower::{lower_unit, Unit};
use irs::plan::ground::{ground, Task};
use irs::plan::search::lmcut::LmCut;
use irs::plan::search::relevance;
use irs::source::SourceFile;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let (domain, problem, depth) = match args.as_slice() {
        [_, d, p] => (d, p, 1),
        [_, d, p, n] => (d, p, n.parse().unwrap_or(1)),
        _ => {
            eprintln!("usage: lmcut_children DOMAIN PROBLEM [DEPTH]");
            std::process::exit(2);
        }
    };
    let read = |p: &String| std::fs::read_to_string(p).unwrap_or_default();
    let dfile = SourceFile::new(domain.clone(), read(domain));
    let pfile = SourceFile::new(problem.clone(), read(problem));
    let (Some(dast), Some(past)) = (irs::pddl::parse_domain(&dfile).ast, irs::pddl::parse_problem(&pfile).ast) else {
        println!("parse-error");
        return;
    };
    let unit = Unit { domain: Some((dfile, dast)), problems: vec![(pfile, past)], rules: vec![] };
    let lowered = lower_unit(&unit);
    let Some((instance, _)) = lowered.problems.first().and_then(|p| p.build(0)) else {
        println!("lower-error");
        return;
    };
    let Ok(task) = ground(&lowered.ir, &instance) else {
        println!("ground-error");
        return;
    };
    let task = relevance::project(&task);
    let mut lmcut = LmCut::new(&task);
    walk(&task, &mut lmcut, &task.init_state(), &mut Vec::new(), depth);
}

fn walk(task: &Task, lmcut: &mut LmCut, state: &[u64], path: &mut Vec<String>, depth: usize) {
    println!("{}\t{}", lmcut.h(state), if path.is_empty() { "init".to_string() } else { path.join(" ") });
    if depth == 0 {
        return;
    }
    for action in &task.actions {
        if task.applicable(action, state) {
            path.push(format!("({} {})", action.name, action.args.join(" ")));
            walk(task, lmcut, &task.apply(action, state), path, depth - 1);
            path.pop();
        }
    }
}
