//! Training: one hierarchical-gradient-grafting step per batch, Adam, clamping the logical
//! layer to [0, 1], and the parameters it updates.

use crate::learn::rrl::net::{self, Kind, Mat, Readout};
use crate::learn::rrl::Params;
use crate::random::Rng;

/// The trainable parameters: the logical layer's two halves (`inputs × nodes` each) and the
/// read-out over their `2 × nodes` outputs (conjunctions first).
#[derive(Clone, Debug, PartialEq)]
pub struct Net {
    pub conj: Mat,
    pub disj: Mat,
    pub readout: Readout,
}

impl Net {
    /// RRL's initialisation: logical weights U(0, 0.5), the read-out U(±1/√fan_in) (torch's
    /// default for a linear layer), the log-temperature at ln(temperature).
    pub fn new(inputs: usize, params: &Params, rng: &mut Rng) -> Net {
        let n = params.nodes;
        let conj = Mat::from_fn(inputs, n, |_, _| rng.uniform(0.0, 0.5));
        let disj = Mat::from_fn(inputs, n, |_, _| rng.uniform(0.0, 0.5));
        let bound = 1.0 / ((2 * n).max(1) as f64).sqrt();
        let w = Mat::from_fn(2 * n, 2, |_, _| rng.uniform(-bound, bound));
        let b = [rng.uniform(-bound, bound), rng.uniform(-bound, bound)];
        Net { conj, disj, readout: Readout { w, b, log_t: params.temperature.ln() } }
    }

    /// The discrete logical layer's outputs on 0/1 inputs: `batch × 2n`, conjunctions first.
    pub fn hidden(&self, x: &Mat) -> Mat {
        let (conj, disj) =
            rayon::join(|| net::discrete(Kind::Conj, &self.conj, x), || net::discrete(Kind::Disj, &self.disj, x));
        concat(&conj, &disj)
    }

    /// One batch's loss (cross-entropy on the discrete network, plus the L2 penalty) and the
    /// gradients hierarchical gradient grafting gives: the read-out sees the discrete outputs
    /// only, and the gradient arriving at them is used as the gradient of the relaxed outputs
    /// computed from the same (discrete) input, which carries it into the logical weights.
    pub fn step_gradients(&self, x: &Mat, labels: &[bool], params: &Params) -> (f64, Net) {
        let h = self.hidden(x);
        let z = self.readout.logits(&h);
        let (ce, g_z) = net::cross_entropy(&z, labels);
        let rg = self.readout.backward(&h, &z, &g_z);
        let (g_conj_y, g_disj_y) = split(&rg.h, self.conj.cols);
        let back = |kind: Kind, w: &Mat, g_y: &Mat| {
            let w = net::PhiW::new(&params.nlaf, w);
            let fwd = net::relaxed(kind, &params.nlaf, &w, x);
            // The first logical layer reads the binarised table, which learns nothing, so no
            // gradient is taken with respect to its input.
            net::relaxed_backward(kind, &params.nlaf, &w, x, &fwd, g_y, false).0
        };
        // The two halves share nothing, so they run side by side; each is computed exactly as
        // alone, so the result does not depend on the number of threads.
        let (g_conj, g_disj) =
            rayon::join(|| back(Kind::Conj, &self.conj, &g_conj_y), || back(Kind::Disj, &self.disj, &g_disj_y));
        let l2 = params.l2;
        let penalty = l2 * [&self.conj, &self.disj, &self.readout.w].iter().map(|m| sum_sq(m)).sum::<f64>();
        let grad = Net {
            conj: add_scaled(&g_conj, 2.0 * l2, &self.conj),
            disj: add_scaled(&g_disj, 2.0 * l2, &self.disj),
            readout: Readout { w: add_scaled(&rg.w, 2.0 * l2, &self.readout.w), b: rg.b, log_t: rg.log_t },
        };
        (ce + penalty, grad)
    }

    /// Every parameter tensor, in one fixed order, for the optimiser.
    fn tensors_mut(&mut self) -> [&mut [f64]; 4] {
        let r = &mut self.readout;
        [&mut self.conj.data, &mut self.disj.data, &mut r.w.data, &mut r.b]
    }

    fn tensors(&self) -> [&[f64]; 4] {
        let r = &self.readout;
        [&self.conj.data, &self.disj.data, &r.w.data, &r.b]
    }

    /// Clamps the logical layer's weights to [0, 1] (the read-out and the temperature are
    /// never clamped, as in RRL).
    pub fn clamp(&mut self) {
        for w in self.conj.data.iter_mut().chain(self.disj.data.iter_mut()) {
            *w = w.clamp(0.0, 1.0);
        }
    }
}

fn sum_sq(m: &Mat) -> f64 {
    m.data.iter().map(|v| v * v).sum()
}

fn add_scaled(g: &Mat, k: f64, w: &Mat) -> Mat {
    Mat { rows: g.rows, cols: g.cols, data: g.data.iter().zip(&w.data).map(|(g, w)| g + k * w).collect() }
}

fn concat(a: &Mat, b: &Mat) -> Mat {
    Mat::from_fn(a.rows, a.cols + b.cols, |r, c| {
        if c < a.cols { a.row(r).get(c) } else { b.row(r).get(c - a.cols) }.copied().unwrap_or(0.0)
    })
}

fn split(m: &Mat, left: usize) -> (Mat, Mat) {
    let l = Mat::from_fn(m.rows, left, |r, c| m.row(r).get(c).copied().unwrap_or(0.0));
    let right = m.cols.saturating_sub(left);
    let rr = Mat::from_fn(m.rows, right, |r, c| m.row(r).get(left + c).copied().unwrap_or(0.0));
    (l, rr)
}

/// Adam with torch's semantics (bias-corrected moments, ε added to √v̂), weight decay 0: RRL
/// v2 puts its L2 penalty in the loss instead. The moments are kept per tensor (the last one is
/// the log-temperature's), so the update runs over plain slices.
pub struct Adam {
    moments: Vec<(Vec<f64>, Vec<f64>)>,
    t: i32,
}

/// A subnormal moment as 0. A weight whose gradient stays 0 has moments decaying by 0.9 and
/// 0.999 per step, which reach subnormal numbers after a few thousand steps (a 10,000-row table
/// takes 37,500), and subnormal arithmetic is so slow that Adam took half the training time.
/// The update such a moment gives (below 1e-300) is absorbed by any weight it is added to, and
/// √v that small is absorbed by ε, so flushing changes nothing else.
fn flush(x: f64) -> f64 {
    if x.abs() < f64::MIN_POSITIVE {
        0.0
    } else {
        x
    }
}

const BETA1: f64 = 0.9;
const BETA2: f64 = 0.999;
const EPS: f64 = 1e-8;

impl Adam {
    pub fn new(net: &Net) -> Adam {
        let mut moments: Vec<(Vec<f64>, Vec<f64>)> =
            net.tensors().iter().map(|t| (vec![0.0; t.len()], vec![0.0; t.len()])).collect();
        moments.push((vec![0.0], vec![0.0]));
        Adam { moments, t: 0 }
    }

    pub fn step(&mut self, net: &mut Net, grad: &Net, lr: f64) {
        self.t += 1;
        // θ −= lr·m̂/(√v̂ + ε) with m̂ = m/c1, v̂ = v/c2, rearranged to one division per
        // parameter (Adam was a quarter of the training time otherwise).
        let step = lr / (1.0 - BETA1.powi(self.t));
        let root_c2 = (1.0 - BETA2.powi(self.t)).sqrt();
        let update = |p: &mut [f64], g: &[f64], (m, v): &mut (Vec<f64>, Vec<f64>)| {
            for (((p, g), m), v) in p.iter_mut().zip(g).zip(m.iter_mut()).zip(v.iter_mut()) {
                *m = flush(BETA1 * *m + (1.0 - BETA1) * g);
                *v = flush(BETA2 * *v + (1.0 - BETA2) * g * g);
                *p -= step * *m / (v.sqrt() / root_c2 + EPS);
            }
        };
        let mut moments = self.moments.iter_mut();
        for (p, g) in net.tensors_mut().into_iter().zip(grad.tensors()) {
            if let Some(m) = moments.next() {
                update(p, g, m);
            }
        }
        if let Some(m) = moments.next() {
            update(std::slice::from_mut(&mut net.readout.log_t), &[grad.readout.log_t], m);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn small() -> Params {
        Params { nodes: 3, ..Params::default() }
    }

    #[test]
    fn grafted_gradient_is_the_relaxed_backward_on_the_discrete_input() {
        let mut rng = Rng::new(2);
        let params = small();
        let net = Net::new(4, &params, &mut rng);
        let x = Mat { rows: 3, cols: 4, data: vec![1.0, 0.0, 1.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0, 1.0, 0.0, 0.0] };
        let labels = [true, false, true];
        let (_, grad) = net.step_gradients(&x, &labels, &params);
        // Recompute by hand: the read-out's input gradient at the discrete outputs, then the
        // relaxed conjunction's backward from it.
        let h = net.hidden(&x);
        let z = net.readout.logits(&h);
        let (_, g_z) = net::cross_entropy(&z, &labels);
        let g_h = net.readout.backward(&h, &z, &g_z).h;
        let g_y = Mat::from_fn(3, 3, |r, c| g_h.row(r)[c]);
        let phi_w = net::PhiW::new(&params.nlaf, &net.conj);
        let fwd = net::relaxed(Kind::Conj, &params.nlaf, &phi_w, &x);
        let (g_w, _) = net::relaxed_backward(Kind::Conj, &params.nlaf, &phi_w, &x, &fwd, &g_y, false);
        let expected = add_scaled(&g_w, 2.0 * params.l2, &net.conj);
        assert_eq!(grad.conj, expected);
    }

    #[test]
    fn adam_first_step_moves_each_parameter_by_the_learning_rate_and_clamp_bounds_logic() {
        let mut rng = Rng::new(4);
        let params = small();
        let mut net = Net::new(2, &params, &mut rng);
        let before = net.clone();
        let mut grad = net.clone();
        grad.conj.data.iter_mut().for_each(|g| *g = -3.0);
        grad.disj.data.iter_mut().for_each(|g| *g = 2.0);
        let mut adam = Adam::new(&net);
        adam.step(&mut net, &grad, 0.01);
        // Bias correction makes the first step lr·sign(g) (up to ε).
        for (a, b) in net.conj.data.iter().zip(&before.conj.data) {
            assert!((a - b - 0.01).abs() < 1e-9);
        }
        for (a, b) in net.disj.data.iter().zip(&before.disj.data) {
            assert!((b - a - 0.01).abs() < 1e-9);
        }
        net.conj.data[0] = 1.7;
        net.disj.data[0] = -0.2;
        net.readout.w.data[0] = 5.0;
        net.clamp();
        assert_eq!((net.conj.data[0], net.disj.data[0], net.readout.w.data[0]), (1.0, 0.0, 5.0));
    }
}
