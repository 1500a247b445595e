//! The inner step's QP: `min ½ dᵀPd + gᵀd` with box bounds on some values, `P` the block-banded
//! Gauss–Newton matrix, solved by an active-set method on clarabel's sparse LDLᵀ (QDLDL, one
//! symbolic factorisation per solve) with clarabel's interior point as the fallback.
//!
//! Bounds are the only constraints of the step (the joint limits), and `P` is positive
//! definite (damped), so fixing the values at their active bounds leaves an unconstrained
//! problem in the others: one sparse linear system. The active set starts from the previous
//! step's (consecutive steps mostly hold the same limits; empty at first, so a step far from
//! every limit is one factorisation), adds every free value its solution pushes out of its
//! box and frees every fixed value whose bound no longer pushes back (the sign of its
//! gradient), until neither happens: then the step satisfies the QP's optimality conditions
//! exactly. The fixed values' rows and columns become identity rows in place, so the pattern,
//! the ordering and the symbolic factorisation stay those of the first step of the solve. The
//! interior point solves what the active set has not settled after a bounded number of changes.

use clarabel::algebra::CscMatrix;
use clarabel::qdldl::{QDLDLFactorisation, QDLDLSettingsBuilder};
use clarabel::solver::{DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus};

use crate::motion::report::Work;

/// The block-banded Gauss–Newton matrix: block `(t, t + d)` for `d ≤ band` at
/// `(t · (band + 1) + d) · n²`, row-major `n × n`.
pub struct Banded {
    pub n: usize,
    pub slices: usize,
    pub band: usize,
    pub data: Vec<f64>,
}

impl Banded {
    pub fn new(n: usize, slices: usize, band: usize) -> Banded {
        Banded { n, slices, band, data: vec![0.0; slices * (band + 1) * n * n] }
    }

    pub fn block(&self, t: usize, d: usize) -> usize {
        (t * (self.band + 1) + d) * self.n * self.n
    }
}

/// A box on one value of the step: `lower ≤ d[index] ≤ upper`, `lower ≤ 0 ≤ upper`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bound {
    pub index: usize,
    pub lower: f64,
    pub upper: f64,
}

/// Active-set changes before the interior point takes over: each costs one refactorisation,
/// and a cycle (possible in principle when many bounds change at once) must not run on.
const MAX_CHANGES: usize = 12;

/// The upper triangle of the band as a fixed CSC pattern, its values for the current step and
/// the factorisation reused across the steps of one solve.
pub struct StepSolver {
    size: usize,
    colptr: Vec<usize>,
    rowval: Vec<usize>,
    /// For each stored entry, its index in [`Banded::data`].
    source: Vec<usize>,
    /// The scaled and damped QP matrix of the current step.
    values: Vec<f64>,
    /// The matrix with the fixed values' rows and columns made identity.
    reduced: Vec<f64>,
    /// `0..nnz`, the entries [`QDLDLFactorisation::update_values`] overwrites.
    all: Vec<usize>,
    factor: Option<QDLDLFactorisation<f64>>,
    /// The active set the last step settled on, where the next one starts.
    last: Vec<Fixed>,
}

/// The stored entries of a CSC pattern column by column: `(row, column, entry index)`.
fn entries<'a>(colptr: &'a [usize], rowval: &'a [usize]) -> impl Iterator<Item = (usize, usize, usize)> + 'a {
    colptr.windows(2).enumerate().flat_map(move |(column, w)| {
        let (start, end) = (w.first().copied().unwrap_or(0), w.get(1).copied().unwrap_or(0));
        (start..end).map(move |k| (rowval.get(k).copied().unwrap_or(0), column, k))
    })
}

/// Where a value of the step stands in the active set.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Fixed {
    Free,
    Lower(f64),
    Upper(f64),
}

impl StepSolver {
    /// The pattern of `h`'s upper triangle, every entry of the band stored (zeros too), so it
    /// depends only on the sizes.
    pub fn new(h: &Banded) -> StepSolver {
        let n = h.n;
        let size = n * h.slices;
        let mut colptr = Vec::with_capacity(size + 1);
        let mut rowval = Vec::new();
        let mut source = Vec::new();
        colptr.push(0);
        for t2 in 0..h.slices {
            for a2 in 0..n {
                for t1 in t2.saturating_sub(h.band)..=t2 {
                    let base = h.block(t1, t2 - t1);
                    // INVARIANT: the last entry of each column is its diagonal.
                    let rows = if t1 == t2 { a2 + 1 } else { n };
                    for a1 in 0..rows {
                        rowval.push(t1 * n + a1);
                        source.push(base + a1 * n + a2);
                    }
                }
                colptr.push(rowval.len());
            }
        }
        let nnz = rowval.len();
        StepSolver {
            size,
            colptr,
            rowval,
            source,
            values: vec![0.0; nnz],
            reduced: vec![0.0; nnz],
            all: (0..nnz).collect(),
            factor: None,
            last: vec![Fixed::Free; size],
        }
    }

    /// The number of stored entries of the upper triangle (affine in `T`).
    pub fn nonzeros(&self) -> usize {
        self.rowval.len()
    }

    /// The step `argmin ½ dᵀ(H + βI)d + gᵀd` over the box, `β` the damping relative to `H`'s
    /// largest diagonal entry; `None` if the matrix is not numerically positive definite or
    /// clarabel fails.
    pub fn step(&mut self, h: &Banded, g: &[f64], bounds: &[Bound], damping: f64, work: &mut Work) -> Option<Vec<f64>> {
        work.qps += 1;
        work.nonzeros = self.nonzeros();
        for (value, &i) in self.values.iter_mut().zip(&self.source) {
            *value = h.data.get(i).copied().unwrap_or(0.0);
        }
        // The matrix and gradient scaled by the largest diagonal entry, the damping relative
        // to it: velocities over a short slice duration make entries of 1e6 and more, and a
        // unit scale keeps one damping and one set of tolerances meaningful. The minimiser is
        // unchanged.
        let diagonal: Vec<usize> = self.colptr.iter().skip(1).filter_map(|&end| end.checked_sub(1)).collect();
        let largest = diagonal.iter().filter_map(|&k| self.values.get(k)).fold(0.0f64, |m, v| m.max(v.abs()));
        let unit = if largest > 0.0 { 1.0 / largest } else { 1.0 };
        self.values.iter_mut().for_each(|v| *v *= unit);
        for &k in &diagonal {
            if let Some(v) = self.values.get_mut(k) {
                *v += damping;
            }
        }
        let g: Vec<f64> = g.iter().map(|v| v * unit).collect();
        if let Some(d) = self.active_set(&g, bounds, work) {
            return Some(d);
        }
        self.interior_point(&g, bounds, work)
    }

    /// The active-set method; `None` if a factorisation fails or the set has not settled
    /// after [`MAX_CHANGES`] changes.
    fn active_set(&mut self, g: &[f64], bounds: &[Bound], work: &mut Work) -> Option<Vec<f64>> {
        // The previous step's held values, held at this step's bounds on the same side.
        let mut fixed = vec![Fixed::Free; self.size];
        for b in bounds {
            if let (Some(slot), Some(last)) = (fixed.get_mut(b.index), self.last.get(b.index)) {
                *slot = match last {
                    Fixed::Free => Fixed::Free,
                    Fixed::Lower(_) => Fixed::Lower(b.lower),
                    Fixed::Upper(_) => Fixed::Upper(b.upper),
                };
            }
        }
        self.last.iter_mut().for_each(|f| *f = Fixed::Free);
        for _ in 0..=MAX_CHANGES {
            let d = self.solve_fixed(g, &fixed, work)?;
            let mut changed = false;
            for b in bounds {
                let (Some(slot), Some(&v)) = (fixed.get_mut(b.index), d.get(b.index)) else { continue };
                if *slot == Fixed::Free && v < b.lower {
                    *slot = Fixed::Lower(b.lower);
                    changed = true;
                } else if *slot == Fixed::Free && v > b.upper {
                    *slot = Fixed::Upper(b.upper);
                    changed = true;
                }
            }
            if changed {
                continue;
            }
            // Every free value is inside its box: a fixed value stays only while moving it
            // inwards would raise the objective (its gradient points outwards).
            let gradient = self.gradient(&d, g);
            for b in bounds {
                let (Some(slot), Some(&q)) = (fixed.get_mut(b.index), gradient.get(b.index)) else { continue };
                let wrong = match *slot {
                    Fixed::Free => false,
                    Fixed::Lower(_) => q < 0.0,
                    Fixed::Upper(_) => q > 0.0,
                };
                if wrong {
                    *slot = Fixed::Free;
                    changed = true;
                }
            }
            if !changed {
                self.last = fixed;
                return Some(d);
            }
        }
        None
    }

    /// `P d + g` from the upper triangle.
    fn gradient(&self, d: &[f64], g: &[f64]) -> Vec<f64> {
        let mut out = g.to_vec();
        for (row, column, k) in entries(&self.colptr, &self.rowval) {
            let p = self.values.get(k).copied().unwrap_or(0.0);
            let (dr, dc) = (d.get(row).copied().unwrap_or(0.0), d.get(column).copied().unwrap_or(0.0));
            if let Some(slot) = out.get_mut(row) {
                *slot += p * dc;
            }
            if row != column {
                if let Some(slot) = out.get_mut(column) {
                    *slot += p * dr;
                }
            }
        }
        out
    }

    /// The minimiser with the fixed values held at their bounds: their rows and columns are
    /// identity rows, their bound on the right-hand side, the free rows less their coupling
    /// to the fixed values.
    fn solve_fixed(&mut self, g: &[f64], fixed: &[Fixed], work: &mut Work) -> Option<Vec<f64>> {
        let held = |i: usize| match fixed.get(i) {
            Some(Fixed::Lower(v) | Fixed::Upper(v)) => Some(*v),
            _ => None,
        };
        let mut rhs: Vec<f64> = (0..self.size).map(|i| held(i).unwrap_or(-g.get(i).copied().unwrap_or(0.0))).collect();
        for (row, column, k) in entries(&self.colptr, &self.rowval) {
            let p = self.values.get(k).copied().unwrap_or(0.0);
            let value = match (held(row), held(column)) {
                (None, None) => p,
                (Some(_), Some(_)) => f64::from(u8::from(row == column)),
                (Some(v), None) => {
                    if let Some(slot) = rhs.get_mut(column) {
                        *slot -= p * v;
                    }
                    0.0
                }
                (None, Some(v)) => {
                    if let Some(slot) = rhs.get_mut(row) {
                        *slot -= p * v;
                    }
                    0.0
                }
            };
            if let Some(slot) = self.reduced.get_mut(k) {
                *slot = value;
            }
        }
        work.factorisations += 1;
        let factor = match &mut self.factor {
            Some(factor) => {
                factor.update_values(&self.all, &self.reduced);
                factor.refactor().ok()?;
                factor
            }
            None => {
                let matrix = CscMatrix::new(
                    self.size,
                    self.size,
                    self.colptr.clone(),
                    self.rowval.clone(),
                    self.reduced.clone(),
                );
                let settings = QDLDLSettingsBuilder::default().build().ok()?;
                self.factor.insert(QDLDLFactorisation::new(&matrix, Some(settings)).ok()?)
            }
        };
        // A pivot QDLDL had to regularise, or a negative one, means the matrix is not
        // numerically positive definite: the caller retries with more damping.
        if factor.regularize_count() > 0 || factor.positive_inertia() != self.size {
            return None;
        }
        factor.solve(&mut rhs);
        rhs.iter().all(|v| v.is_finite()).then_some(rhs)
    }

    /// The QP by clarabel's interior point, the bounds as rows `d_i ≤ upper`, `−d_i ≤ −lower`.
    fn interior_point(&self, g: &[f64], bounds: &[Bound], work: &mut Work) -> Option<Vec<f64>> {
        let p = CscMatrix::new(self.size, self.size, self.colptr.clone(), self.rowval.clone(), self.values.clone());
        let mut sorted = bounds.to_vec();
        sorted.sort_by_key(|b| b.index);
        let mut colptr = Vec::with_capacity(self.size + 1);
        let mut rowval = Vec::with_capacity(2 * sorted.len());
        let mut nzval = Vec::with_capacity(2 * sorted.len());
        let mut next = sorted.iter().enumerate().peekable();
        colptr.push(0);
        for column in 0..self.size {
            while let Some((k, _)) = next.next_if(|(_, b)| b.index == column) {
                rowval.extend([2 * k, 2 * k + 1]);
                nzval.extend([1.0, -1.0]);
            }
            colptr.push(rowval.len());
        }
        let a = CscMatrix::new(2 * sorted.len(), self.size, colptr, rowval, nzval);
        let b: Vec<f64> = sorted.iter().flat_map(|b| [b.upper, -b.lower]).collect();
        let cones: Vec<_> = if sorted.is_empty() { Vec::new() } else { vec![NonnegativeConeT(2 * sorted.len())] };
        // No iterative refinement: the QP is at unit scale and small, so the regularised KKT
        // solves are accurate enough for a step the outer loop corrects anyway.
        let settings =
            DefaultSettingsBuilder::default().verbose(false).iterative_refinement_enable(false).build().ok()?;
        let mut solver = DefaultSolver::new(&p, g, &a, &b, &cones, settings).ok()?;
        solver.solve();
        work.interior_points += 1;
        work.qp_iterations += solver.solution.iterations as usize;
        match solver.solution.status {
            SolverStatus::Solved | SolverStatus::AlmostSolved => Some(solver.solution.x.clone()),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A deterministic pseudo-random sequence in [−1, 1).
    fn noise(seed: &mut u64) -> f64 {
        *seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((*seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }

    /// A random banded positive definite `H = Σ jjᵀ + I/10` over `slices` slices of `n`, each
    /// row `j` spanning `band + 1` neighbouring slices.
    fn banded(n: usize, slices: usize, band: usize, seed: &mut u64) -> Banded {
        let mut h = Banded::new(n, slices, band);
        for first in 0..slices {
            let blocks = (band + 1).min(slices - first);
            for _ in 0..n {
                let j: Vec<f64> = (0..blocks * n).map(|_| noise(seed)).collect();
                for b1 in 0..blocks {
                    for b2 in b1..blocks {
                        let base = h.block(first + b1, b2 - b1);
                        for a1 in 0..n {
                            for a2 in 0..n {
                                h.data[base + a1 * n + a2] += j[b1 * n + a1] * j[b2 * n + a2];
                            }
                        }
                    }
                }
            }
            for a in 0..n {
                let at = h.block(first, 0) + a * n + a;
                h.data[at] += 0.1;
            }
        }
        h
    }

    #[test]
    fn the_active_set_meets_the_interior_point_on_random_box_qps() {
        let mut seed = 7;
        let mut settled = 0;
        for case in 0..40 {
            let (n, slices, band) = (1 + case % 4, 2 + case % 5, case % 3);
            let h = banded(n, slices, band, &mut seed);
            let size = n * slices;
            let g: Vec<f64> = (0..size).map(|_| 3.0 * noise(&mut seed)).collect();
            let bounds: Vec<Bound> = (0..size)
                .filter(|i| (i + case) % 3 != 0)
                .map(|index| Bound { index, lower: -0.5 * noise(&mut seed).abs(), upper: 0.5 * noise(&mut seed).abs() })
                .collect();
            let mut solver = StepSolver::new(&h);
            let mut work = Work::default();
            let unit = 1.0 / solver_largest_diagonal(&h, &solver);
            let g = scaled(&mut solver, &h, &g, unit);
            let direct = solver.active_set(&g, &bounds, &mut work);
            let interior = solver.interior_point(&g, &bounds, &mut work).expect("clarabel solves a convex box QP");
            let Some(direct) = direct else { continue };
            settled += 1;
            for (a, b) in direct.iter().zip(&interior) {
                assert!((a - b).abs() < 1e-5, "case {case}: {direct:?} vs {interior:?}");
            }
            for b in &bounds {
                assert!(direct[b.index] >= b.lower && direct[b.index] <= b.upper, "case {case}: outside its box");
            }
        }
        // The fallback is for cycles, not for these: every case settles by active sets.
        assert_eq!(settled, 40);
    }

    fn solver_largest_diagonal(h: &Banded, solver: &StepSolver) -> f64 {
        solver.colptr.iter().skip(1).map(|&end| h.data[solver.source[end - 1]].abs()).fold(0.0, f64::max)
    }

    /// Fills the solver's values as [`StepSolver::step`] does (scale `unit`, no damping) and
    /// returns the scaled gradient.
    fn scaled(solver: &mut StepSolver, h: &Banded, g: &[f64], unit: f64) -> Vec<f64> {
        for (value, &i) in solver.values.iter_mut().zip(&solver.source) {
            *value = h.data[i] * unit;
        }
        g.iter().map(|v| v * unit).collect()
    }

    #[test]
    fn a_step_starts_from_the_last_active_set_and_settles_at_once_when_it_holds() {
        let mut seed = 5;
        let h = banded(3, 4, 1, &mut seed);
        // A gradient large enough that the unconstrained step leaves the box in several values.
        let g: Vec<f64> = (0..12).map(|_| 20.0 * noise(&mut seed)).collect();
        let bounds: Vec<Bound> = (0..12).map(|index| Bound { index, lower: -0.1, upper: 0.1 }).collect();
        let mut solver = StepSolver::new(&h);
        let mut work = Work::default();
        let first = solver.step(&h, &g, &bounds, 1e-6, &mut work).unwrap();
        let cold = work.factorisations;
        assert!(cold >= 2, "the first step should change its active set ({cold} factorisations)");
        let second = solver.step(&h, &g, &bounds, 1e-6, &mut work).unwrap();
        assert_eq!(work.factorisations - cold, 1);
        assert_eq!(first, second);
        assert!(first.iter().any(|v| v.abs() == 0.1), "no bound held: {first:?}");
    }

    #[test]
    fn a_step_far_from_every_bound_is_one_factorisation_reused_across_steps() {
        let mut seed = 11;
        let h = banded(3, 6, 2, &mut seed);
        let g: Vec<f64> = (0..18).map(|_| noise(&mut seed)).collect();
        let mut solver = StepSolver::new(&h);
        let mut work = Work::default();
        let far: Vec<Bound> = (0..18).map(|index| Bound { index, lower: -1e3, upper: 1e3 }).collect();
        let first = solver.step(&h, &g, &far, 1e-6, &mut work).unwrap();
        let second = solver.step(&h, &g, &[], 1e-6, &mut work).unwrap();
        assert_eq!(first, second);
        assert_eq!((work.qps, work.factorisations, work.interior_points), (2, 2, 0));
        // The step solves (H + βI)d = −g.
        let residual =
            solver.gradient(&first, &g.iter().map(|v| v / solver_largest_diagonal(&h, &solver)).collect::<Vec<_>>());
        assert!(residual.iter().all(|r| r.abs() < 1e-9), "{residual:?}");
    }
}
