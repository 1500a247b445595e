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

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus};

use crate::motion::feature::limited;
use crate::motion::nlp::{Nlp, Values};
use crate::motion::problem::{Kind, Problem};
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

/// The block-banded Gauss–Newton matrix: block `(t, t + d)` for `d ≤ band` at
/// `(t · (band + 1) + d) · n²`, row-major `n × n`.
struct Banded {
    n: usize,
    slices: usize,
    band: usize,
    data: Vec<f64>,
}

impl Banded {
    fn new(n: usize, slices: usize, band: usize) -> Banded {
        Banded { n, slices, band, data: vec![0.0; slices * (band + 1) * n * n] }
    }

    fn block(&self, t: usize, d: usize) -> usize {
        (t * (self.band + 1) + d) * self.n * self.n
    }

    /// The upper triangle of the matrix plus `damping · I`, as clarabel's CSC, every entry of
    /// the band stored (zeros too) so the structure depends only on the sizes.
    fn upper_csc(&self, damping: f64) -> CscMatrix<f64> {
        let n = self.n;
        let size = n * self.slices;
        let mut colptr = Vec::with_capacity(size + 1);
        let mut rowval = Vec::new();
        let mut nzval = Vec::new();
        colptr.push(0);
        for t2 in 0..self.slices {
            for a2 in 0..n {
                let column = t2 * n + a2;
                for t1 in t2.saturating_sub(self.band)..=t2 {
                    let base = self.block(t1, t2 - t1);
                    let rows = if t1 == t2 { a2 + 1 } else { n };
                    for a1 in 0..rows {
                        let mut v = self.data.get(base + a1 * n + a2).copied().unwrap_or(0.0);
                        if t1 == t2 && a1 == a2 {
                            v += damping;
                        }
                        rowval.push(t1 * n + a1);
                        nzval.push(v);
                    }
                }
                colptr.push(rowval.len());
                debug_assert!(column < size);
            }
        }
        CscMatrix::new(size, size, colptr, rowval, nzval)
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

/// One QP step: `min ½ dᵀ(H + βI)d + gᵀd` inside the box; `None` if clarabel fails.
fn qp_step(h: &Banded, g: &[f64], bounds: &[(usize, f64, f64)], damping: f64, work: &mut Work) -> Option<Vec<f64>> {
    let size = g.len();
    let mut p = h.upper_csc(0.0);
    work.nonzeros = p.nzval.len();
    // The matrix and gradient scaled by the largest diagonal entry, the damping relative to it:
    // velocities over a short slice duration make entries of 1e6 and more, which the interior
    // point handles better at unit scale. The minimiser is unchanged.
    let diagonal = (0..size)
        .filter_map(|column| {
            let end = *p.colptr.get(column + 1)?;
            (end > 0).then(|| p.nzval.get(end - 1).copied()).flatten()
        })
        .fold(0.0f64, |m, v| m.max(v.abs()));
    let unit = if diagonal > 0.0 { 1.0 / diagonal } else { 1.0 };
    p.nzval.iter_mut().for_each(|v| *v *= unit);
    for column in 0..size {
        // The last entry of each column of the upper triangle is its diagonal.
        if let Some(end) = p.colptr.get(column + 1).copied().filter(|&e| e > 0) {
            if let Some(v) = p.nzval.get_mut(end - 1) {
                *v += damping;
            }
        }
    }
    let g: Vec<f64> = g.iter().map(|v| v * unit).collect();
    let g = &g[..];
    // Rows 2k and 2k + 1 hold d_i ≤ upper and −d_i ≤ −lower of the k-th bound (on value i).
    let mut colptr = Vec::with_capacity(size + 1);
    let mut rowval = Vec::with_capacity(2 * bounds.len());
    let mut nzval = Vec::with_capacity(2 * bounds.len());
    let mut next = bounds.iter().enumerate().peekable();
    colptr.push(0);
    for column in 0..size {
        while let Some((k, _)) = next.next_if(|(_, b)| b.0 == column) {
            rowval.extend([2 * k, 2 * k + 1]);
            nzval.extend([1.0, -1.0]);
        }
        colptr.push(rowval.len());
    }
    let a = CscMatrix::new(2 * bounds.len(), size, colptr, rowval, nzval);
    let b: Vec<f64> = bounds.iter().flat_map(|&(_, l, u)| [u, -l]).collect();
    let cones: Vec<_> = if bounds.is_empty() { Vec::new() } else { vec![NonnegativeConeT(2 * bounds.len())] };
    // No iterative refinement: the QP is at unit scale and small, so the regularised KKT solves
    // are accurate enough for a Gauss–Newton step the outer loop corrects anyway; refinement's
    // extra solves per interior-point iteration were a quarter of pick-and-place's time
    // (benches/motion.py: 3.7 → 2.7 ms, the same cost and violation to the printed digits).
    let settings = DefaultSettingsBuilder::default().verbose(false).iterative_refinement_enable(false).build().ok()?;
    let mut solver = DefaultSolver::new(&p, g, &a, &b, &cones, settings).ok()?;
    solver.solve();
    work.qps += 1;
    work.qp_iterations += solver.solution.iterations as usize;
    match solver.solution.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => Some(solver.solution.x.clone()),
        _ => None,
    }
}

/// The joint limits as bounds on one step at `x`: `(index, lower, upper)` for every value of a
/// limited variable within the step bound of a limit; other values get no row, so a step far
/// from every limit is an unconstrained QP (one factorisation).
fn step_bounds(problem: &Problem, x: &[f64], step_max: f64) -> Vec<(usize, f64, f64)> {
    let n = problem.active.len();
    let mut bounds = Vec::new();
    for (column, lo, hi) in limited(&problem.frames, &problem.active) {
        for t in 0..problem.slices {
            let i = t * n + column;
            let Some(&xi) = x.get(i) else { continue };
            // A limit farther than the step bound cannot be crossed by a (shortened) step, so
            // it needs no row; an empty set of rows is an unconstrained QP.
            if xi - lo >= step_max && hi - xi >= step_max {
                continue;
            }
            // A value outside its limits (a start there) may move back, but not further out.
            bounds.push((i, (lo - xi).min(0.0), (hi - xi).max(0.0)));
        }
    }
    bounds.sort_by_key(|b| b.0);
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
    let mut work = Work::default();
    let mut al = Lagrangian { lambda: vec![0.0; nlp.rows.len()], mu: options.mu_init };
    let mut values = Values::default();
    let mut trial = Values::default();
    let mut hessian = Banded::new(n, problem.slices, problem.order());
    let mut gradient = vec![0.0; x.len()];
    let mut termination = Termination::Infeasible;
    let mut previous = f64::INFINITY;
    let mut stalled = 0;
    'outer: for _ in 0..options.max_outer {
        work.outer += 1;
        let mut last_step = f64::INFINITY;
        for _ in 0..options.max_inner {
            nlp.eval(&x, true, &mut values);
            work.evaluations += 1;
            let current = al.value(&nlp, &values);
            assemble(&nlp, &values, &al, &mut hessian, &mut gradient);
            let bounds = step_bounds(problem, &x, options.step_max);
            // More damping on a failed QP: a singular matrix (a term-free variable) stays solvable.
            let mut step = None;
            let mut damping = options.damping;
            for _ in 0..4 {
                step = qp_step(&hessian, &gradient, &bounds, damping, &mut work);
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
            let mut accepted = false;
            let mut candidate = x.clone();
            for _ in 0..12 {
                for ((c, &xi), &di) in candidate.iter_mut().zip(&x).zip(&d) {
                    *c = xi + alpha * di;
                }
                nlp.eval(&candidate, false, &mut trial);
                work.evaluations += 1;
                if al.value(&nlp, &trial) <= current + 1e-4 * alpha * slope.min(0.0) {
                    accepted = true;
                    break;
                }
                alpha *= 0.5;
            }
            if !accepted {
                // No descent along the step: the inner problem is at a stationary point.
                last_step = 0.0;
                break;
            }
            std::mem::swap(&mut x, &mut candidate);
            work.inner += 1;
            last_step = d.iter().fold(0.0f64, |m, v| m.max(v.abs())) * alpha;
            let decrease = current - al.value(&nlp, &trial);
            if last_step < options.step_tolerance || decrease <= options.decrease_tolerance * (1.0 + current.abs()) {
                break;
            }
        }
        nlp.eval(&x, false, &mut values);
        work.evaluations += 1;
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
    nlp.eval(&x, false, &mut values);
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
