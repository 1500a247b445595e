//! What a solve returns: the termination reason, the final cost, the violations per term kind,
//! per slice and per term, the work done, the time and the trajectory.

use crate::motion::nlp::{Nlp, Values};
use crate::motion::problem::Kind;

/// Why the optimiser stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Termination {
    /// Every constraint holds within the tolerance and the last step was below the step
    /// tolerance.
    Converged,
    /// The constraints could not be met: the penalty reached its maximum and the violation stopped
    /// shrinking (or the outer iterations ran out); [`Report::worst`] names the term, slice and
    /// amount.
    Infeasible,
    /// The inner QP could not be solved even with more damping (a numerical failure).
    SolverFailed,
}

impl Termination {
    pub fn word(self) -> &'static str {
        match self {
            Termination::Converged => "converged",
            Termination::Infeasible => "infeasible",
            Termination::SolverFailed => "solver-failed",
        }
    }
}

/// The largest violation of one constraint term.
#[derive(Clone, Debug, PartialEq)]
pub struct Violation {
    pub term: String,
    pub kind: Kind,
    /// The slice where it is largest (the first such slice).
    pub slice: usize,
    /// `|h|` of an equality, `max(0, g)` of an inequality; for a sum of squares its total
    /// squared value over all slices.
    pub amount: f64,
}

/// The violations and cost of one evaluation.
#[derive(Clone, Debug, PartialEq)]
pub struct Summary {
    /// The sum of the squared values of the sum-of-squares terms.
    pub cost: f64,
    /// Sum and largest of `|h|` over the equalities.
    pub eq_sum: f64,
    pub eq_max: f64,
    /// Sum and largest of `max(0, g)` over the inequalities.
    pub ineq_sum: f64,
    pub ineq_max: f64,
    /// The largest constraint violation at each slice.
    pub per_slice: Vec<f64>,
    /// Per term, in term order: its largest violation (constraints) or its cost (sums of squares).
    pub terms: Vec<Violation>,
    /// The constraint term with the largest violation, if any is violated at all.
    pub worst: Option<Violation>,
}

/// The amount a row of `kind` with value `v` is violated by (0 for sums of squares).
pub fn violation(kind: Kind, v: f64) -> f64 {
    match kind {
        Kind::Squares => 0.0,
        Kind::Equal => v.abs(),
        Kind::Inequal => v.max(0.0),
    }
}

/// Summarises an evaluation of the NLP.
pub fn summarize(nlp: &Nlp<'_>, values: &Values) -> Summary {
    let problem = nlp.problem;
    let mut summary = Summary {
        cost: 0.0,
        eq_sum: 0.0,
        eq_max: 0.0,
        ineq_sum: 0.0,
        ineq_max: 0.0,
        per_slice: vec![0.0; problem.slices],
        terms: problem
            .terms
            .iter()
            .map(|t| Violation { term: t.name.clone(), kind: t.kind, slice: t.first, amount: 0.0 })
            .collect(),
        worst: None,
    };
    for (row, &v) in nlp.rows.iter().zip(&values.value) {
        let amount = violation(row.kind, v);
        match row.kind {
            Kind::Squares => summary.cost += v * v,
            Kind::Equal => {
                summary.eq_sum += amount;
                summary.eq_max = summary.eq_max.max(amount);
            }
            Kind::Inequal => {
                summary.ineq_sum += amount;
                summary.ineq_max = summary.ineq_max.max(amount);
            }
        }
        if let Some(slot) = summary.per_slice.get_mut(row.slice) {
            *slot = slot.max(amount);
        }
        if let Some(term) = summary.terms.get_mut(row.term) {
            if row.kind == Kind::Squares {
                term.amount += v * v;
            } else if amount > term.amount {
                term.amount = amount;
                term.slice = row.slice;
            }
        }
    }
    summary.worst = summary
        .terms
        .iter()
        .filter(|t| t.kind != Kind::Squares && t.amount > 0.0)
        .fold(None, |best: Option<&Violation>, t| match best {
            Some(b) if b.amount >= t.amount => Some(b),
            _ => Some(t),
        })
        .cloned();
    summary
}

/// The work one solve did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Work {
    /// Augmented-Lagrangian updates of the multipliers.
    pub outer: usize,
    /// Accepted Gauss–Newton steps.
    pub inner: usize,
    /// Step QPs solved (steps and their damped retries).
    pub qps: usize,
    /// Numerical LDLᵀ factorisations of the active-set method (at least one per QP).
    pub factorisations: usize,
    /// QPs the active set left to clarabel's interior point.
    pub interior_points: usize,
    /// Interior-point iterations over those QPs.
    pub qp_iterations: usize,
    /// Evaluations of the NLP (with and without Jacobians).
    pub evaluations: usize,
    /// Nonzeros of the QP's upper-triangular matrix: fixed by `T`, the order and the active
    /// variables, linear in `T`.
    pub nonzeros: usize,
}

/// The result of [`crate::motion::solve`].
#[derive(Clone, Debug, PartialEq)]
pub struct Report {
    pub termination: Termination,
    pub summary: Summary,
    pub work: Work,
    /// Wall-clock seconds of the solve (not part of any comparison of two solves).
    pub seconds: f64,
    /// The optimised values, slice-major.
    pub x: Vec<f64>,
    /// The whole configuration at every slice.
    pub trajectory: Vec<Vec<f64>>,
}

impl Report {
    /// One line saying why the solve failed, naming the term, the slice and the amount; `None`
    /// when it converged.
    pub fn failure(&self) -> Option<String> {
        if self.termination == Termination::Converged {
            return None;
        }
        Some(match &self.summary.worst {
            Some(w) => format!(
                "{}: term `{}` ({}) is violated by {:.3e} at slice {}",
                self.termination.word(),
                w.term,
                w.kind.word(),
                w.amount,
                w.slice
            ),
            None => format!("{}: no constraint is violated", self.termination.word()),
        })
    }
}
