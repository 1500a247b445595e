//! The solver: an augmented Lagrangian over the equalities and inequalities (as KOMO's), each
//! inner problem minimised by damped Gauss–Newton steps whose QP — the block-banded
//! Gauss–Newton matrix, the gradient and the box of the joint limits and a step bound — is
//! solved by clarabel.
//!
//! The inner objective is `Σ r² + Σ (λ h + μ h²) + Σ (λ g + μ [g > 0 ∨ λ > 0] g²)`; after each
//! inner solve the multipliers are updated (`λ ← λ + 2μh`, `λ ← max(0, λ + 2μg)`) and the
//! penalty grows by `mu_inc` up to `mu_max`. Everything runs on one thread in a fixed order, so
//! the same problem and initial guess give the same iterates bit for bit.

use std::time::Instant;

use crate::motion::feature::limited;
use crate::motion::nlp::{Nlp, Values};
use crate::motion::problem::{Kind, Problem};
use crate::motion::qp::{Banded, Bound, StepSolver};
use crate::motion::report::{summarize, Report, Termination, Work};

/// The solver's settings; the defaults follow rai's NLP_Solver where they have a counterpart.
#[derive(Clone, Debug, PartialEq)]
pub struct Options {
    /// Multiplier updates at most.
    pub max_outer: usize,
    /// Gauss–Newton steps per inner solve at most.
    pub max_inner: usize,
    /// The largest constraint violation accepted as feasible.
    pub tolerance: f64,
    /// An inner solve ends when a step moves no value by more than this.
    pub step_tolerance: f64,
    /// An inner solve also ends when a step lowers its objective by less than this (relative).
    pub decrease_tolerance: f64,
    pub mu_init: f64,
    pub mu_inc: f64,
    pub mu_max: f64,
    /// The Levenberg damping added to the Gauss–Newton matrix's diagonal.
    pub damping: f64,
    /// No value moves by more than this in one step (a longer step is shortened).
    pub step_max: f64,
}

impl Default for Options {
    fn default() -> Options {
        Options {
            max_outer: 50,
            max_inner: 8,
            tolerance: 1e-5,
            step_tolerance: 1e-2,
            decrease_tolerance: 1e-5,
            mu_init: 1.0,
            mu_inc: 10.0,
            mu_max: 1e4,
            damping: 1e-6,
            step_max: 2.0,
        }
    }
}

/// The multipliers and penalty of the augmented Lagrangian.
struct Lagrangian {
    lambda: Vec<f64>,
    mu: f64,
}

impl Lagrangian {
    /// The weight `w` of a row's square and the coefficient `c` of its linear part: the row
    /// contributes `c v + w v²`.
    fn weights(&self, kind: Kind, row: usize, v: f64) -> (f64, f64) {
        let lambda = self.lambda.get(row).copied().unwrap_or(0.0);
        match kind {
            Kind::Squares => (1.0, 0.0),
            Kind::Equal => (self.mu, lambda),
            Kind::Inequal if v > 0.0 || lambda > 0.0 => (self.mu, lambda),
            Kind::Inequal => (0.0, 0.0),
        }
    }

    fn value(&self, nlp: &Nlp<'_>, values: &Values) -> f64 {
        nlp.rows
            .iter()
            .zip(&values.value)
            .enumerate()
            .map(|(i, (row, &v))| {
                let (w, c) = self.weights(row.kind, i, v);
                c * v + w * v * v
            })
            .sum()
    }
}

/// The Gauss–Newton matrix `H` and gradient `g` of the inner objective at `values`.
fn assemble(nlp: &Nlp<'_>, values: &Values, al: &Lagrangian, h: &mut Banded, g: &mut [f64]) {
    let n = nlp.problem.active.len();
    h.data.iter_mut().for_each(|v| *v = 0.0);
    g.iter_mut().for_each(|v| *v = 0.0);
    for (i, (row, &v)) in nlp.rows.iter().zip(&values.value).enumerate() {
        let (w, c) = al.weights(row.kind, i, v);
        if w == 0.0 && c == 0.0 {
            continue;
        }
        let jac = nlp.row_jacobian(values, i);
        let gradient = c + 2.0 * w * v;
        for (k, &j) in jac.iter().enumerate() {
            if let Some(slot) = g.get_mut(row.first * n + k) {
                *slot += gradient * j;
            }
        }
        for b1 in 0..row.blocks {
            for b2 in b1..row.blocks {
                let base = h.block(row.first + b1, b2 - b1);
                for a1 in 0..n {
                    let j1 = jac.get(b1 * n + a1).copied().unwrap_or(0.0);
                    if j1 == 0.0 {
                        continue;
                    }
                    for a2 in 0..n {
                        let j2 = jac.get(b2 * n + a2).copied().unwrap_or(0.0);
                        if let Some(slot) = h.data.get_mut(base + a1 * n + a2) {
                            *slot += 2.0 * w * j1 * j2;
                        }
                    }
                }
            }
        }
    }
}

/// The joint limits as bounds on one step at `x`, for every value of a limited variable within
/// the step bound of a limit; other values get none, as a (shortened) step cannot reach theirs.
fn step_bounds(problem: &Problem, x: &[f64], step_max: f64) -> Vec<Bound> {
    let n = problem.active.len();
    let mut bounds = Vec::new();
    for (column, lo, hi) in limited(&problem.frames, &problem.active) {
        for t in 0..problem.slices {
            let i = t * n + column;
            let Some(&xi) = x.get(i) else { continue };
            // A limit farther than the step bound cannot be crossed by a (shortened) step, so
            // it needs no bound.
            if xi - lo >= step_max && hi - xi >= step_max {
                continue;
            }
            // A value outside its limits (a start there) may move back, but not further out.
            bounds.push(Bound { index: i, lower: (lo - xi).min(0.0), upper: (hi - xi).max(0.0) });
        }
    }
    bounds.sort_by_key(|b| b.index);
    bounds
}

/// Minimises the problem's sums of squares subject to its constraints from the initial guess
/// `x0` (slice-major optimised values; [`Problem::initial`] is the start held constant).
pub fn solve(problem: &Problem, x0: &[f64], options: &Options) -> Report {
    let clock = Instant::now();
    let nlp = Nlp::new(problem);
    let n = problem.active.len();
    let mut x = x0.to_vec();
    x.resize(problem.dimension(), 0.0);
    if n == 0 {
        // Nothing to move (a scene without a robot, or every variable held): the start is the
        // answer, judged like any other; the step QPs below need a variable.
        let mut values = Values::default();
        nlp.eval(&x, false, &mut values);
        let summary = summarize(&nlp, &values);
        let feasible = summary.eq_max.max(summary.ineq_max) <= options.tolerance;
        return Report {
            termination: if feasible { Termination::Converged } else { Termination::Infeasible },
            summary,
            work: Work { evaluations: 1, ..Work::default() },
            seconds: clock.elapsed().as_secs_f64(),
            trajectory: problem.configurations(&x),
            x,
        };
    }
    let mut work = Work::default();
    let mut al = Lagrangian { lambda: vec![0.0; nlp.rows.len()], mu: options.mu_init };
    let mut values = Values::default();
    let mut trial = Values::default();
    let mut hessian = Banded::new(n, problem.slices, problem.order());
    let mut qp = StepSolver::new(&hessian);
    let mut gradient = vec![0.0; x.len()];
    let mut candidate = x.clone();
    let mut termination = Termination::Infeasible;
    let mut previous = f64::INFINITY;
    let mut stalled = 0;
    // `values` holds the evaluation (with Jacobians) at `x` throughout: an accepted trial point
    // was evaluated with its Jacobians, so the next step needs no evaluation of its own.
    nlp.eval(&x, true, &mut values);
    work.evaluations += 1;
    'outer: for _ in 0..options.max_outer {
        work.outer += 1;
        let mut last_step = f64::INFINITY;
        for _ in 0..options.max_inner {
            let current = al.value(&nlp, &values);
            assemble(&nlp, &values, &al, &mut hessian, &mut gradient);
            let bounds = step_bounds(problem, &x, options.step_max);
            // More damping on a failed QP: a singular matrix (a term-free variable) stays solvable.
            let mut step = None;
            let mut damping = options.damping;
            for _ in 0..4 {
                step = qp.step(&hessian, &gradient, &bounds, damping, &mut work);
                if step.is_some() {
                    break;
                }
                damping = (damping * 100.0).max(1e-4);
            }
            let Some(mut d) = step else {
                termination = Termination::SolverFailed;
                break 'outer;
            };
            // No value moves by more than the step bound: the Gauss–Newton model is local.
            let longest = d.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            if longest > options.step_max {
                let shrink = options.step_max / longest;
                d.iter_mut().for_each(|v| *v *= shrink);
            }
            let slope: f64 = gradient.iter().zip(&d).map(|(g, d)| g * d).sum();
            let mut alpha = 1.0;
            let mut accepted = None;
            for _ in 0..12 {
                for ((c, &xi), &di) in candidate.iter_mut().zip(&x).zip(&d) {
                    *c = xi + alpha * di;
                }
                nlp.eval(&candidate, true, &mut trial);
                work.evaluations += 1;
                let value = al.value(&nlp, &trial);
                if value <= current + 1e-4 * alpha * slope.min(0.0) {
                    accepted = Some(value);
                    break;
                }
                alpha *= 0.5;
            }
            let Some(value) = accepted else {
                // No descent along the step: the inner problem is at a stationary point.
                last_step = 0.0;
                break;
            };
            std::mem::swap(&mut x, &mut candidate);
            std::mem::swap(&mut values, &mut trial);
            work.inner += 1;
            last_step = d.iter().fold(0.0f64, |m, v| m.max(v.abs())) * alpha;
            let decrease = current - value;
            if last_step < options.step_tolerance || decrease <= options.decrease_tolerance * (1.0 + current.abs()) {
                break;
            }
        }
        let summary = summarize(&nlp, &values);
        let violation = summary.eq_max.max(summary.ineq_max);
        if violation <= options.tolerance && last_step < options.step_tolerance.max(options.tolerance) {
            termination = Termination::Converged;
            break;
        }
        // Infeasible once the penalty is at its maximum and three multiplier updates in a row
        // did not shrink the violation by a percent: an unreachable target stays as far.
        stalled = if al.mu >= options.mu_max && violation > 0.99 * previous { stalled + 1 } else { 0 };
        if stalled >= 3 {
            termination = Termination::Infeasible;
            break;
        }
        previous = violation;
        for (i, (row, &v)) in nlp.rows.iter().zip(&values.value).enumerate() {
            let Some(lambda) = al.lambda.get_mut(i) else { continue };
            match row.kind {
                Kind::Squares => {}
                Kind::Equal => *lambda += 2.0 * al.mu * v,
                Kind::Inequal => *lambda = (*lambda + 2.0 * al.mu * v).max(0.0),
            }
        }
        al.mu = (al.mu * options.mu_inc).min(options.mu_max);
    }
    let summary = summarize(&nlp, &values);
    if termination == Termination::Converged && summary.eq_max.max(summary.ineq_max) > options.tolerance {
        termination = Termination::Infeasible;
    }
    Report {
        termination,
        summary,
        work,
        seconds: clock.elapsed().as_secs_f64(),
        trajectory: problem.configurations(&x),
        x,
    }
}
