//! Solves a trajectory problem described in JSON (docs/dev/motion.md, "Problem descriptions")
//! on a member's scene and prints the report as JSON; the irs side of benches/motion.py.
//!
//! ```text
//! motion solve DOMAIN PROBLEM SPEC.json [SCENARIO] [REPEATS]   # the report of the last solve
//! motion check DOMAIN PROBLEM SPEC.json SCENARIO PATH.txt      # the checker on a trajectory
//! ```
//!
//! `SCENARIO` is a member (`n=1,goal_at=counter,tray_at=counter`, or `-` for the first).
//! `solve` runs `REPEATS` (default 1) identical solves and reports the median time; `check`
//! reads one slice a line (the active variables, blank-separated) and prints what the
//! independent checker finds, so that another optimiser's trajectory is measured by the same
//! terms.

use std::path::PathBuf;

use serde_json::{json, Value};

use irs::driver::task::{load_task, Request};
use irs::geom::frames::Frames;
use irs::motion::check::check;
use irs::motion::report::Violation;
use irs::motion::spec::Spec;
use irs::motion::{solve, Options, Problem};

fn main() {
    match run() {
        Ok(out) => println!("{out}"),
        Err(message) => {
            eprintln!("error: {message}");
            std::process::exit(2);
        }
    }
}

fn run() -> Result<Value, String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let arg = |i: usize| args.get(i).cloned().ok_or_else(|| format!("missing argument {i}; see the module doc"));
    let scenario = args.get(4).filter(|s| s.as_str() != "-").cloned();
    let problem = load(&arg(1)?, &arg(2)?, &arg(3)?, scenario)?;
    match arg(0)?.as_str() {
        "solve" => {
            let repeats: usize = args.get(5).map_or(Ok(1), |r| r.parse()).map_err(|e| format!("{e}"))?;
            let mut times = Vec::new();
            let mut last = None;
            for _ in 0..repeats.max(1) {
                let report = solve(&problem, &problem.initial(), &Options::default());
                times.push(report.seconds);
                last = Some(report);
            }
            let report = last.ok_or("no solve ran")?;
            times.sort_by(f64::total_cmp);
            let median = times.get(times.len() / 2).copied().unwrap_or(0.0);
            let s = &report.summary;
            Ok(json!({
                "termination": report.termination.word(),
                "failure": report.failure(),
                "cost": s.cost,
                "eq_sum": s.eq_sum, "eq_max": s.eq_max, "ineq_sum": s.ineq_sum, "ineq_max": s.ineq_max,
                "per_slice": s.per_slice,
                "terms": terms(&s.terms),
                "work": {
                    "outer": report.work.outer, "inner": report.work.inner, "qps": report.work.qps,
                    "factorisations": report.work.factorisations, "interior_points": report.work.interior_points,
                    "qp_iterations": report.work.qp_iterations, "evaluations": report.work.evaluations,
                    "nonzeros": report.work.nonzeros,
                },
                "seconds_median": median,
                "repeats": times.len(),
                "path": report.x.chunks(problem.active.len().max(1)).collect::<Vec<_>>(),
            }))
        }
        "check" => {
            let text = std::fs::read_to_string(arg(5)?).map_err(|e| e.to_string())?;
            let mut trajectory = Vec::new();
            for line in text.lines().filter(|l| !l.trim().is_empty()) {
                let values: Vec<f64> =
                    line.split_whitespace().map(str::parse).collect::<Result<_, _>>().map_err(|e| format!("{e}"))?;
                let mut q = problem.start.clone();
                for (&var, v) in problem.active.iter().zip(values) {
                    if let Some(slot) = q.get_mut(var) {
                        *slot = v;
                    }
                }
                trajectory.push(q);
            }
            if trajectory.len() != problem.slices {
                return Err(format!("{} slices in the path, the problem has {}", trajectory.len(), problem.slices));
            }
            let checked = check(&problem, &trajectory);
            Ok(json!({
                "cost": checked.cost, "eq_max": checked.eq_max, "ineq_max": checked.ineq_max,
                "terms": terms(&checked.terms),
            }))
        }
        other => Err(format!("unknown mode `{other}`")),
    }
}

fn terms(terms: &[Violation]) -> Vec<Value> {
    terms
        .iter()
        .map(|t| json!({ "term": t.term, "kind": t.kind.word(), "slice": t.slice, "amount": t.amount }))
        .collect()
}

fn load(domain: &str, problem: &str, spec: &str, scenario: Option<String>) -> Result<Problem, String> {
    let request = Request {
        files: Some((PathBuf::from(domain), PathBuf::from(problem))),
        rules: Vec::new(),
        scenario,
        no_rules: true,
    };
    let task = load_task(&request).map_err(|_| "the files do not load; run `irsc check` on them".to_string())?;
    let instance = task.instance().ok_or("the problem has no member")?;
    let text = std::fs::read_to_string(spec).map_err(|e| format!("{spec}: {e}"))?;
    let spec = Spec::from_json(&text).map_err(|e| format!("{}: {e}", e.code().code))?;
    let frames = Frames::new(&spec.scene(instance)).map_err(|e| format!("{}: {e:?}", e.code().code))?;
    spec.problem(frames).map_err(|e| format!("{}: {e}", e.code().code))
}
