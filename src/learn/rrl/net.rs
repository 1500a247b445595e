//! RRL's network: one logical layer of conjunction and disjunction nodes with NLAF relaxations,
//! and a linear read-out with a learnable temperature; forward passes (discrete and continuous)
//! and hand-written backward passes.
//!
//! Matrices are row-major [`Mat`]s. The logical layer's weights are `inputs × nodes`, so the
//! relaxations are the GEMMs of rule-learners.md §1.3: `S = φ(X')·φ(W)`.

use crate::learn::rrl::Nlaf;

/// A dense row-major matrix; rows past the end read as empty, so no access can panic.
#[derive(Clone, Debug, PartialEq)]
pub struct Mat {
    pub rows: usize,
    pub cols: usize,
    pub data: Vec<f64>,
}

impl Mat {
    pub fn zeros(rows: usize, cols: usize) -> Mat {
        Mat { rows, cols, data: vec![0.0; rows * cols] }
    }

    pub fn from_fn(rows: usize, cols: usize, mut f: impl FnMut(usize, usize) -> f64) -> Mat {
        let data = (0..rows).flat_map(|r| (0..cols).map(move |c| (r, c))).map(|(r, c)| f(r, c)).collect();
        Mat { rows, cols, data }
    }

    pub fn row(&self, r: usize) -> &[f64] {
        self.data.get(r * self.cols..(r + 1) * self.cols).unwrap_or(&[])
    }

    pub fn row_mut(&mut self, r: usize) -> &mut [f64] {
        let cols = self.cols;
        self.data.get_mut(r * cols..(r + 1) * cols).unwrap_or(&mut [])
    }

    pub fn map(&self, f: impl Fn(f64) -> f64) -> Mat {
        Mat { rows: self.rows, cols: self.cols, data: self.data.iter().map(|&v| f(v)).collect() }
    }

    /// `self · other`. Zero entries of `self` are skipped: binary inputs make φ(X') half zeros.
    /// The inner dimension is walked in blocks of [`BLOCK`] rows of `other`, which stay in the
    /// first-level cache while every row of `self` reads them (φ(W) of a wide layer does not fit).
    pub fn mul(&self, other: &Mat) -> Mat {
        let mut out = Mat::zeros(self.rows, other.cols);
        for start in (0..self.cols).step_by(BLOCK) {
            let end = (start + BLOCK).min(self.cols);
            for r in 0..self.rows {
                let a_row = self.row(r).get(start..end).unwrap_or(&[]);
                let out_row = out.row_mut(r);
                for (k, &a) in (start..end).zip(a_row) {
                    if a != 0.0 {
                        axpy(out_row, a, other.row(k));
                    }
                }
            }
        }
        out
    }

    /// `selfᵀ · other` (both with the same number of rows). Each output row is finished before
    /// the next is started, so it is written once, not once per row of `self`.
    pub fn t_mul(&self, other: &Mat) -> Mat {
        let mut out = Mat::zeros(self.cols, other.cols);
        for k in 0..self.cols {
            let out_row = out.row_mut(k);
            for r in 0..self.rows {
                let a = self.row(r).get(k).copied().unwrap_or(0.0);
                if a != 0.0 {
                    axpy(out_row, a, other.row(r));
                }
            }
        }
        out
    }

    /// `self · otherᵀ` (both with the same number of columns).
    pub fn mul_t(&self, other: &Mat) -> Mat {
        Mat::from_fn(self.rows, other.rows, |r, c| self.row(r).iter().zip(other.row(c)).map(|(a, b)| a * b).sum())
    }

    /// Elementwise product.
    pub fn hadamard(&self, other: &Mat) -> Mat {
        let data = self.data.iter().zip(&other.data).map(|(a, b)| a * b).collect();
        Mat { rows: self.rows, cols: self.cols, data }
    }
}

/// Rows of the right-hand matrix per block in [`Mat::mul`]: 64 rows of 64 f64 are 32 KiB.
const BLOCK: usize = 64;

fn axpy(out: &mut [f64], a: f64, x: &[f64]) {
    for (o, &v) in out.iter_mut().zip(x) {
        *o += a * v;
    }
}

/// `x^e`, by square-and-multiply when `e` is a small whole number (β and γ usually are):
/// `powf`, and the `powi` runtime call, dominated training time.
fn pow(x: f64, e: f64) -> f64 {
    let n = e as i32;
    if f64::from(n) != e || n.abs() > 64 {
        return x.powf(e);
    }
    let (mut result, mut base, mut k) = (1.0, x, n.unsigned_abs());
    while k > 0 {
        if k & 1 == 1 {
            result *= base;
        }
        base *= base;
        k >>= 1;
    }
    if n < 0 {
        1.0 / result
    } else {
        result
    }
}

impl Nlaf {
    /// φ(u) = 1 − 1/(1 − (αu)^β), ≤ 0 on [0, 1] with φ(0) = 0.
    pub fn phi(&self, u: f64) -> f64 {
        self.phi_dphi(u).0
    }

    /// φ'(u) = −βα(αu)^(β−1) / (1 − (αu)^β)², written without dividing by `u` so that it is
    /// 0 at u = 0 (β > 1) instead of 0/0.
    pub fn dphi(&self, u: f64) -> f64 {
        self.phi_dphi(u).1
    }

    /// φ(u) and φ'(u) from one power: the weights need both at every step.
    pub fn phi_dphi(&self, u: f64) -> (f64, f64) {
        let au = self.alpha * u;
        let p = pow(au, self.beta - 1.0);
        // A weight near 0 gives a subnormal power: φ is then exactly 0 (1 − p·au rounds to 1)
        // and φ' below 1e-300; both as 0 keep subnormal numbers out of the products, which
        // are many times slower.
        if p < f64::MIN_POSITIVE {
            return (0.0, 0.0);
        }
        let inv = 1.0 / (1.0 - p * au);
        (1.0 - inv, -self.beta * self.alpha * p * inv * inv)
    }
}

/// Which half of the logical layer.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// Fires iff no selected input is 0; relaxed as `(1 + φ(1−X)·φ(W))^(−γ)`.
    Conj,
    /// Fires iff some selected input is 1; relaxed as `1 − (1 + φ(X)·φ(W))^(−γ)`.
    Disj,
}

/// What the continuous forward of one half keeps for its backward.
pub struct Relaxed {
    /// φ(X'), X' = 1 − X (conjunction) or X (disjunction).
    phi_x: Mat,
    s: Mat,
    /// The relaxed node outputs, `batch × nodes`.
    pub y: Mat,
}

/// Weights `inputs × nodes` of one half of the logical layer, each in [0, 1]; an input is
/// selected by a node when its weight is above 0.5.
pub fn selected(w: f64) -> bool {
    w > 0.5
}

/// The discrete half-layer on 0/1 inputs `x` (`batch × inputs`): 0/1 outputs `batch × nodes`.
pub fn discrete(kind: Kind, w: &Mat, x: &Mat) -> Mat {
    // Each node's selected inputs, listed once: weights start below 0.5 and few cross it, so a
    // node costs the length of its selection per row, not the width of the layer.
    let mut chosen: Vec<Vec<usize>> = vec![Vec::new(); w.cols];
    for j in 0..w.rows {
        for (inputs, &v) in chosen.iter_mut().zip(w.row(j)) {
            if selected(v) {
                inputs.push(j);
            }
        }
    }
    let mut out = Mat::zeros(x.rows, w.cols);
    for r in 0..x.rows {
        let bits = x.row(r);
        let on = |j: &usize| bits.get(*j) == Some(&1.0);
        for (o, inputs) in out.row_mut(r).iter_mut().zip(&chosen) {
            let fires = match kind {
                Kind::Conj => inputs.iter().all(on),
                Kind::Disj => inputs.iter().any(on),
            };
            *o = if fires { 1.0 } else { 0.0 };
        }
    }
    out
}

/// φ(W) and φ'(W) of one half-layer's weights, computed once per step for the forward and the
/// backward.
pub struct PhiW {
    pub phi: Mat,
    pub dphi: Mat,
}

impl PhiW {
    pub fn new(nlaf: &Nlaf, w: &Mat) -> PhiW {
        let (phi, dphi) = w.data.iter().map(|&v| nlaf.phi_dphi(v)).unzip();
        let shape = |data| Mat { rows: w.rows, cols: w.cols, data };
        PhiW { phi: shape(phi), dphi: shape(dphi) }
    }
}

/// The NLAF relaxation of one half-layer on inputs `x` in [0, 1].
pub fn relaxed(kind: Kind, nlaf: &Nlaf, w: &PhiW, x: &Mat) -> Relaxed {
    let phi_x = match kind {
        Kind::Conj => x.map(|v| nlaf.phi(1.0 - v)),
        Kind::Disj => x.map(|v| nlaf.phi(v)),
    };
    let s = phi_x.mul(&w.phi);
    let g = nlaf.gamma;
    let y = match kind {
        Kind::Conj => s.map(|v| pow(1.0 + v, -g)),
        Kind::Disj => s.map(|v| 1.0 - pow(1.0 + v, -g)),
    };
    Relaxed { phi_x, s, y }
}

/// Backward of [`relaxed`]: from the gradient `g_y` of the outputs, the gradients of the
/// weights and, when `input` asks for it, of the inputs.
pub fn relaxed_backward(
    kind: Kind,
    nlaf: &Nlaf,
    w: &PhiW,
    x: &Mat,
    fwd: &Relaxed,
    g_y: &Mat,
    input: bool,
) -> (Mat, Option<Mat>) {
    let g = nlaf.gamma;
    let sign = match kind {
        Kind::Conj => -1.0,
        Kind::Disj => 1.0,
    };
    let dy_ds = fwd.s.map(|v| sign * g * pow(1.0 + v, -g - 1.0));
    let g_s = g_y.hadamard(&dy_ds);
    let g_w = fwd.phi_x.t_mul(&g_s).hadamard(&w.dphi);
    let g_x = input.then(|| {
        // X' = 1 − X for the conjunction, so its chain rule adds a minus sign.
        let dphi_x = match kind {
            Kind::Conj => x.map(|v| -nlaf.dphi(1.0 - v)),
            Kind::Disj => x.map(|v| nlaf.dphi(v)),
        };
        g_s.mul_t(&w.phi).hadamard(&dphi_x)
    });
    (g_w, g_x)
}

/// The read-out: two logits per row, `(h · W + b) / e^t`, class 0 avoid, class 1 use.
#[derive(Clone, Debug, PartialEq)]
pub struct Readout {
    /// `2n × 2`.
    pub w: Mat,
    pub b: [f64; 2],
    /// The log of the temperature.
    pub log_t: f64,
}

/// Mean cross-entropy of logits `z` (`batch × 2`) against the labels, in log-softmax form (the
/// logits reach the thousands at temperature 0.001, where ln(softmax) overflows), and its
/// gradient with respect to `z`.
pub fn cross_entropy(z: &Mat, labels: &[bool]) -> (f64, Mat) {
    let b = z.rows.max(1) as f64;
    let mut loss = 0.0;
    let mut g = Mat::zeros(z.rows, z.cols);
    for (r, &label) in labels.iter().enumerate().take(z.rows) {
        let row = z.row(r);
        let max = row.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let lse = max + row.iter().map(|v| (v - max).exp()).sum::<f64>().ln();
        let target = usize::from(label);
        loss -= row.get(target).map_or(0.0, |zt| zt - lse);
        for (c, (gv, &zv)) in g.row_mut(r).iter_mut().zip(row).enumerate() {
            *gv = ((zv - lse).exp() - if c == target { 1.0 } else { 0.0 }) / b;
        }
    }
    (loss / b, g)
}

/// Gradients of the read-out's parameters and of its input.
pub struct ReadoutGrad {
    pub w: Mat,
    pub b: [f64; 2],
    pub log_t: f64,
    pub h: Mat,
}

impl Readout {
    pub fn logits(&self, h: &Mat) -> Mat {
        let scale = (-self.log_t).exp();
        let mut z = h.mul(&self.w);
        for r in 0..z.rows {
            for (v, &b) in z.row_mut(r).iter_mut().zip(&self.b) {
                *v = (*v + b) * scale;
            }
        }
        z
    }

    /// From `g_z`, the gradient of the loss with respect to the logits `z` of input `h`.
    pub fn backward(&self, h: &Mat, z: &Mat, g_z: &Mat) -> ReadoutGrad {
        let scale = (-self.log_t).exp();
        let g_u = g_z.map(|v| v * scale);
        let mut b = [0.0; 2];
        for r in 0..g_u.rows {
            for (bv, &gv) in b.iter_mut().zip(g_u.row(r)) {
                *bv += gv;
            }
        }
        // z = u·e^(−t), so ∂z/∂t = −z.
        let log_t = -g_z.data.iter().zip(&z.data).map(|(g, z)| g * z).sum::<f64>();
        ReadoutGrad { w: h.t_mul(&g_u), b, log_t, h: g_u.mul_t(&self.w) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::random::Rng;

    const IRS: Nlaf = Nlaf { alpha: 0.8, beta: 3.0, gamma: 3.0 };

    fn random(rng: &mut Rng, rows: usize, cols: usize, lo: f64, hi: f64) -> Mat {
        Mat::from_fn(rows, cols, |_, _| rng.uniform(lo, hi))
    }

    /// Central finite differences of `f` at every entry of `m`, against `analytic`.
    fn check(m: &Mat, analytic: &Mat, f: impl Fn(&Mat) -> f64) {
        let h = 1e-6;
        for i in 0..m.data.len() {
            let (mut plus, mut minus) = (m.clone(), m.clone());
            plus.data[i] += h;
            minus.data[i] -= h;
            let numeric = (f(&plus) - f(&minus)) / (2.0 * h);
            let a = analytic.data[i];
            let err = (numeric - a).abs() / (1e-8 + numeric.abs().max(a.abs()));
            assert!(err < 1e-5 || (numeric - a).abs() < 1e-9, "entry {i}: analytic {a}, numeric {numeric}");
        }
    }

    #[test]
    fn nlaf_backward_matches_finite_differences_for_weights_and_inputs() {
        let mut rng = Rng::new(11);
        for kind in [Kind::Conj, Kind::Disj] {
            for nlaf in [IRS, Nlaf { alpha: 0.999, beta: 8.0, gamma: 1.0 }] {
                let x = random(&mut rng, 4, 5, 0.05, 0.95);
                let w = random(&mut rng, 5, 3, 0.05, 0.95);
                let g_y = random(&mut rng, 4, 3, -1.0, 1.0);
                let objective = |w: &Mat, x: &Mat| -> f64 {
                    let y = relaxed(kind, &nlaf, &PhiW::new(&nlaf, w), x).y;
                    y.data.iter().zip(&g_y.data).map(|(y, g)| y * g).sum()
                };
                let phi_w = PhiW::new(&nlaf, &w);
                let fwd = relaxed(kind, &nlaf, &phi_w, &x);
                let (g_w, g_x) = relaxed_backward(kind, &nlaf, &phi_w, &x, &fwd, &g_y, true);
                check(&w, &g_w, |w| objective(w, &x));
                check(&x, &g_x.unwrap(), |x| objective(&w, x));
            }
        }
    }

    #[test]
    fn readout_backward_matches_finite_differences_for_weights_bias_temperature_and_input() {
        let mut rng = Rng::new(5);
        let h = random(&mut rng, 6, 4, 0.0, 1.0);
        let labels = [true, false, false, true, true, false];
        let readout = Readout { w: random(&mut rng, 4, 2, -1.0, 1.0), b: [0.3, -0.2], log_t: 0.4f64.ln() };
        let loss = |r: &Readout, h: &Mat| cross_entropy(&r.logits(h), &labels).0;
        let z = readout.logits(&h);
        let (_, g_z) = cross_entropy(&z, &labels);
        let grad = readout.backward(&h, &z, &g_z);
        check(&readout.w, &grad.w, |w| loss(&Readout { w: w.clone(), ..readout.clone() }, &h));
        check(&h, &grad.h, |h| loss(&readout, h));
        let packed = Mat { rows: 1, cols: 3, data: vec![readout.b[0], readout.b[1], readout.log_t] };
        let analytic = Mat { rows: 1, cols: 3, data: vec![grad.b[0], grad.b[1], grad.log_t] };
        check(&packed, &analytic, |p| {
            loss(&Readout { b: [p.data[0], p.data[1]], log_t: p.data[2], ..readout.clone() }, &h)
        });
    }

    #[test]
    fn cross_entropy_stays_finite_at_huge_logits() {
        let z = Mat { rows: 2, cols: 2, data: vec![3000.0, -2000.0, -1500.0, 2500.0] };
        let (loss, g) = cross_entropy(&z, &[false, false]);
        assert!(loss.is_finite() && (loss - 4000.0 / 2.0).abs() < 1e-9, "{loss}");
        assert!(g.data.iter().all(|v| v.is_finite()));
    }

    #[test]
    fn discrete_nodes_follow_their_selected_inputs() {
        // Inputs 0 and 2 selected by node 0, none by node 1.
        let w = Mat { rows: 3, cols: 2, data: vec![0.9, 0.1, 0.2, 0.5, 0.6, 0.0] };
        let x = Mat { rows: 3, cols: 3, data: vec![1.0, 0.0, 1.0, 1.0, 1.0, 0.0, 0.0, 0.0, 0.0] };
        assert_eq!(discrete(Kind::Conj, &w, &x).data, vec![1.0, 1.0, 0.0, 1.0, 0.0, 1.0]);
        assert_eq!(discrete(Kind::Disj, &w, &x).data, vec![1.0, 0.0, 1.0, 0.0, 0.0, 0.0]);
    }

    #[test]
    fn relaxation_agrees_with_the_discrete_layer_at_the_corners() {
        // Binary inputs and weights 0 or 1: the relaxation is near the discrete value, on the
        // right side of 0.5, which is what makes the grafted gradient point the right way.
        let w = Mat { rows: 3, cols: 2, data: vec![1.0, 0.0, 0.0, 1.0, 1.0, 0.0] };
        let x = Mat { rows: 2, cols: 3, data: vec![1.0, 0.0, 1.0, 0.0, 1.0, 1.0] };
        for kind in [Kind::Conj, Kind::Disj] {
            let d = discrete(kind, &w, &x);
            let y = relaxed(kind, &IRS, &PhiW::new(&IRS, &w), &x).y;
            for (d, y) in d.data.iter().zip(&y.data) {
                assert_eq!(*d == 1.0, *y > 0.5, "{kind:?}: discrete {d}, relaxed {y}");
            }
        }
    }
}
