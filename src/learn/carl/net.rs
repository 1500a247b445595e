//! CARL's network for bodies of length 3 (rule-learners.md §2.4–§2.5): relation embeddings
//! with a positional encoding, the ProbSparse correlation pass over the relation table, the
//! pair encoder, the attention merge with its feed-forward block, the attention scoring of the
//! head, the entropy term, and their hand-written backward passes; Adam.
//!
//! ```text
//!  E[b0]+PE0, E[b1]+PE1, E[b2]+PE2 ─► pair(0,1), pair(1,2) ─► argmax of sigmoid(fc(z))
//!      ─► FFN(MHA(z_chosen, Rel)) replaces the pair (the other position is a detached copy)
//!      ─► pair(·,·) ─► MHA(z, Rel): logits = head-averaged scores over R relations + "self"
//!  Rel = LN(E + 0.1·ProbSparse(E))                  loss = α·CE + (1−α)·mean(entropies)
//! ```
//!
//! Matrices are row-major [`Mat`]s, rows are samples; all parameters live in one flat vector
//! (`theta`) so that Adam and the gradient check walk them alike. What the reference builds and
//! never runs (its LSTM, the unused weights and attention variants) is not here.

use crate::learn::rrl::net::Mat;
use crate::random::Rng;

/// The sizes of a network: `relations` (inverse ones included) and the embedding `dim`,
/// split into `heads` attention heads of `dim / heads` each.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Dims {
    pub relations: usize,
    pub dim: usize,
    pub heads: usize,
}

impl Dims {
    /// The classes a body is scored against: every relation, then `None` (the "self" key).
    pub fn classes(&self) -> usize {
        self.relations + 1
    }

    fn head_dim(&self) -> usize {
        self.dim / self.heads.max(1)
    }
}

/// LayerNorm's ε, torch's default.
const EPS: f64 = 1e-5;
/// The weight of the correlation pass's attention in `Rel = LN(E + 0.1·ctx)`.
const CORRELATION: f64 = 0.1;

/// A linear layer's place in the parameter vector: `out × inp` weights, then `out` biases.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Lin {
    at: usize,
    inp: usize,
    out: usize,
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn axpy(out: &mut [f64], a: f64, x: &[f64]) {
    for (o, &v) in out.iter_mut().zip(x) {
        *o += a * v;
    }
}

/// Head `h`'s part of a row.
fn part(row: &[f64], h: usize, dh: usize) -> &[f64] {
    row.get(h * dh..(h + 1) * dh).unwrap_or(&[])
}

fn part_mut(row: &mut [f64], h: usize, dh: usize) -> &mut [f64] {
    row.get_mut(h * dh..(h + 1) * dh).unwrap_or(&mut [])
}

fn add(a: &mut Mat, b: &Mat) {
    for (x, y) in a.data.iter_mut().zip(&b.data) {
        *x += y;
    }
}

fn softmax(scores: &[f64]) -> Vec<f64> {
    let top = scores.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let exp: Vec<f64> = scores.iter().map(|&s| (s - top).exp()).collect();
    let sum: f64 = exp.iter().sum();
    exp.into_iter().map(|e| e / sum).collect()
}

/// `-Σ p ln p` and its gradient `-(ln p + 1)` (0 where p is 0, the limit of p ln p).
fn entropy(p: &[f64]) -> (f64, Vec<f64>) {
    let value = -p.iter().filter(|&&x| x > 0.0).map(|&x| x * x.ln()).sum::<f64>();
    (value, p.iter().map(|&x| if x > 0.0 { -(x.ln() + 1.0) } else { 0.0 }).collect())
}

impl Lin {
    fn size(&self) -> usize {
        self.inp * self.out + self.out
    }

    fn weights<'a>(&self, theta: &'a [f64]) -> &'a [f64] {
        theta.get(self.at..self.at + self.inp * self.out).unwrap_or(&[])
    }

    fn bias<'a>(&self, theta: &'a [f64]) -> &'a [f64] {
        let start = self.at + self.inp * self.out;
        theta.get(start..start + self.out).unwrap_or(&[])
    }

    fn forward(&self, theta: &[f64], x: &Mat) -> Mat {
        let (w, b) = (self.weights(theta), self.bias(theta));
        let mut y = Mat::zeros(x.rows, self.out);
        for r in 0..x.rows {
            let xr = x.row(r);
            for ((o, wr), &bo) in y.row_mut(r).iter_mut().zip(w.chunks_exact(self.inp.max(1))).zip(b) {
                *o = bo + dot(wr, xr);
            }
        }
        y
    }

    /// Adds dL/dW and dL/db to `grad` and returns dL/dx.
    fn backward(&self, theta: &[f64], x: &Mat, gy: &Mat, grad: &mut [f64]) -> Mat {
        let w = self.weights(theta);
        let mut gx = Mat::zeros(x.rows, self.inp);
        let slot = grad.get_mut(self.at..self.at + self.size()).unwrap_or(&mut []);
        let Some((gw, gb)) = slot.split_at_mut_checked(self.inp * self.out) else { return gx };
        for r in 0..x.rows {
            let (xr, gyr) = (x.row(r), gy.row(r));
            let gxr = gx.row_mut(r);
            for ((&g, wr), gwr) in
                gyr.iter().zip(w.chunks_exact(self.inp.max(1))).zip(gw.chunks_exact_mut(self.inp.max(1)))
            {
                if g != 0.0 {
                    axpy(gxr, g, wr);
                    axpy(gwr, g, xr);
                }
            }
            for (b, &g) in gb.iter_mut().zip(gyr) {
                *b += g;
            }
        }
        gx
    }
}

/// Dropout: where masks come from. Off (`p` = 0, or no generator: evaluation), every mask is
/// empty and applying it changes nothing.
pub struct Dropout<'a> {
    pub p: f64,
    pub rng: Option<&'a mut Rng>,
}

/// A dropout mask: 0 for a dropped entry, `1 / (1 − p)` for a kept one; empty when off.
#[derive(Clone, Debug, Default)]
struct Mask(Vec<f64>);

impl Dropout<'_> {
    fn mask(&mut self, len: usize) -> Mask {
        match self.rng.as_deref_mut() {
            Some(rng) if self.p > 0.0 => {
                let keep = 1.0 / (1.0 - self.p);
                Mask((0..len).map(|_| if rng.unit() < self.p { 0.0 } else { keep }).collect())
            }
            _ => Mask(Vec::new()),
        }
    }
}

impl Mask {
    fn apply(&self, m: &mut Mat) {
        if !self.0.is_empty() {
            for (x, k) in m.data.iter_mut().zip(&self.0) {
                *x *= k;
            }
        }
    }

    fn applied(&self, mut m: Mat) -> Mat {
        self.apply(&mut m);
        m
    }
}

/// What LayerNorm's backward pass needs: the normalised input and 1/σ per row.
#[derive(Clone, Debug)]
struct Norm {
    xhat: Mat,
    rstd: Vec<f64>,
}

/// A pair-encoder pass: `z = LN(Drop(slider2(Drop(ReLU(slider1([a ; b]))))))`.
struct PairPass {
    u: Mat,
    h1pre: Mat,
    m1: Mask,
    h1: Mat,
    m2: Mask,
    norm: Norm,
    z: Mat,
}

/// The keys and values of the relation table in one attention block, after their dropout.
struct RelKv {
    k: Mat,
    v: Mat,
    km: Mask,
    vm: Mask,
}

/// An attention pass `MHA(x, Rel)` of one query vector per sample against the R relations
/// and the sample itself.
struct Attn {
    x: Mat,
    qm: Mask,
    q: Mat,
    ksm: Mask,
    ks: Mat,
    vsm: Mask,
    vs: Mat,
    kv: RelKv,
    /// Per sample, each head's attention over the `classes` keys.
    a: Mat,
    c: Mat,
    norm: Norm,
    y: Mat,
    /// The attention and the raw scores averaged over heads.
    abar: Mat,
    sbar: Mat,
}

/// A feed-forward pass `LN(x + Drop(w2(Drop(ReLU(w1·x)))))`.
struct FfnPass {
    x: Mat,
    h1pre: Mat,
    m1: Mask,
    h1: Mat,
    m2: Mask,
    norm: Norm,
    y: Mat,
}

/// The correlation pass over the relation table.
struct Corr {
    /// Per head and query: full attention (with its weights over all R keys) or the mean.
    attention: Vec<Option<Vec<f64>>>,
    norm: Norm,
    rel: Mat,
}

/// A forward pass over a batch of bodies, kept for the backward pass.
pub struct Pass {
    bodies: Vec<[usize; 3]>,
    /// The embedded positions, `E[b_i] + PE_i`.
    x: Vec<Mat>,
    corr: Corr,
    pairs: [PairPass; 2],
    /// Per sample, the pair merged first (0: positions 0 and 1, 1: positions 1 and 2).
    choice: Vec<usize>,
    merge: Attn,
    ffn: FfnPass,
    last: PairPass,
    score: Attn,
}

impl Pass {
    /// The logits, `samples × classes`.
    pub fn logits(&self) -> &Mat {
        &self.score.sbar
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Net {
    pub dims: Dims,
    pub theta: Vec<f64>,
    slider1: Lin,
    slider2: Lin,
    fc: Lin,
    w1: Lin,
    w2: Lin,
    q: Lin,
    k: Lin,
    v: Lin,
    out: Lin,
    /// The shared LayerNorm's weight, then its bias (`dim` each).
    norm: usize,
}

/// A standard normal draw (Box–Muller).
fn normal(rng: &mut Rng) -> f64 {
    let (u1, u2) = (1.0 - rng.unit(), rng.unit());
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

impl Net {
    /// A network with torch's initialisation: embeddings N(0, 1), linear weights and biases
    /// U(±1/√fan_in), LayerNorm weight 1 and bias 0; drawn in parameter order from `rng`.
    pub fn new(dims: Dims, rng: &mut Rng) -> Net {
        let d = dims.head_dim() * dims.heads.max(1);
        let dims = Dims { dim: d, heads: dims.heads.max(1), ..dims };
        let mut at = dims.relations * d;
        let mut lin = |inp: usize, out: usize| {
            let layer = Lin { at, inp, out };
            at += layer.size();
            layer
        };
        let (slider1, slider2, fc) = (lin(2 * d, 2 * d), lin(2 * d, d), lin(d, 1));
        let (w1, w2, q, k, v, out) = (lin(d, d), lin(d, d), lin(d, d), lin(d, d), lin(d, d), lin(d, d));
        let norm = at;
        let mut theta = Vec::with_capacity(at + 2 * d);
        theta.extend((0..dims.relations * d).map(|_| normal(rng)));
        for layer in [slider1, slider2, fc, w1, w2, q, k, v, out] {
            let bound = 1.0 / (layer.inp.max(1) as f64).sqrt();
            theta.extend((0..layer.size()).map(|_| rng.uniform(-bound, bound)));
        }
        theta.extend(std::iter::repeat_n(1.0, d));
        theta.extend(std::iter::repeat_n(0.0, d));
        Net { dims, theta, slider1, slider2, fc, w1, w2, q, k, v, out, norm }
    }

    fn embedding(&self, r: usize) -> &[f64] {
        let d = self.dims.dim;
        self.theta.get(r * d..(r + 1) * d).unwrap_or(&[])
    }

    fn layer_norm(&self, x: &Mat) -> (Mat, Norm) {
        let d = self.dims.dim;
        let gamma = self.theta.get(self.norm..self.norm + d).unwrap_or(&[]);
        let beta = self.theta.get(self.norm + d..self.norm + 2 * d).unwrap_or(&[]);
        let (mut y, mut xhat) = (Mat::zeros(x.rows, d), Mat::zeros(x.rows, d));
        let mut rstd = Vec::with_capacity(x.rows);
        for r in 0..x.rows {
            let row = x.row(r);
            let mean = row.iter().sum::<f64>() / d as f64;
            let var = row.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / d as f64;
            let s = 1.0 / (var + EPS).sqrt();
            for (h, &v) in xhat.row_mut(r).iter_mut().zip(row) {
                *h = (v - mean) * s;
            }
            for (((o, &h), &g), &b) in y.row_mut(r).iter_mut().zip(xhat.row(r)).zip(gamma).zip(beta) {
                *o = g * h + b;
            }
            rstd.push(s);
        }
        (y, Norm { xhat, rstd })
    }

    fn layer_norm_backward(&self, norm: &Norm, gy: &Mat, grad: &mut [f64]) -> Mat {
        let d = self.dims.dim;
        let gamma = self.theta.get(self.norm..self.norm + d).unwrap_or(&[]);
        let mut gx = Mat::zeros(gy.rows, d);
        let slot = grad.get_mut(self.norm..self.norm + 2 * d).unwrap_or(&mut []);
        let Some((gg, gb)) = slot.split_at_mut_checked(d) else { return gx };
        for (r, &s) in norm.rstd.iter().enumerate() {
            let (g, h) = (gy.row(r), norm.xhat.row(r));
            let gh: Vec<f64> = g.iter().zip(gamma).map(|(a, b)| a * b).collect();
            let mean_gh = gh.iter().sum::<f64>() / d as f64;
            let mean_ghh = gh.iter().zip(h).map(|(a, b)| a * b).sum::<f64>() / d as f64;
            for ((o, &a), &hv) in gx.row_mut(r).iter_mut().zip(&gh).zip(h) {
                *o = s * (a - mean_gh - hv * mean_ghh);
            }
            for ((wg, wb), (&gv, &hv)) in gg.iter_mut().zip(gb.iter_mut()).zip(g.iter().zip(h)) {
                *wg += gv * hv;
                *wb += gv;
            }
        }
        gx
    }

    /// The correlation pass: per head, the `u` queries of highest sparsity score over `U`
    /// sampled keys attend to every relation, the others take the mean value.
    fn correlation(&self, rng: &mut Rng) -> Corr {
        let (rn, d, dh, heads) = (self.dims.relations, self.dims.dim, self.dims.head_dim(), self.dims.heads);
        let e = Mat::from_fn(rn, d, |r, c| self.embedding(r).get(c).copied().unwrap_or(0.0));
        // u = U = min(R, 5·⌈ln R⌉); one sample of key indices for every head.
        let u = rn.min(5 * (rn.max(1) as f64).ln().ceil() as usize);
        let sample: Vec<usize> = (0..rn * u).map(|_| rng.below(rn.max(1))).collect();
        let scale = 1.0 / (dh.max(1) as f64).sqrt();
        let mut ctx = Mat::zeros(rn, d);
        let mut attention: Vec<Option<Vec<f64>>> = Vec::with_capacity(heads * rn);
        for h in 0..heads {
            let sparsity: Vec<f64> = (0..rn)
                .map(|q| {
                    let keys = sample.get(q * u..(q + 1) * u).unwrap_or(&[]);
                    let s: Vec<f64> = keys.iter().map(|&k| dot(part(e.row(q), h, dh), part(e.row(k), h, dh))).collect();
                    s.iter().copied().fold(f64::NEG_INFINITY, f64::max) - s.iter().sum::<f64>() / rn as f64
                })
                .collect();
            let mut order: Vec<usize> = (0..rn).collect();
            order.sort_by(|&a, &b| {
                let (sa, sb) = (sparsity.get(a).copied().unwrap_or(0.0), sparsity.get(b).copied().unwrap_or(0.0));
                sb.total_cmp(&sa).then(a.cmp(&b))
            });
            let mut chosen = vec![false; rn];
            for &q in order.iter().take(u) {
                if let Some(c) = chosen.get_mut(q) {
                    *c = true;
                }
            }
            let mut mean = vec![0.0; dh];
            for k in 0..rn {
                axpy(&mut mean, 1.0 / rn as f64, part(e.row(k), h, dh));
            }
            for (q, &full) in chosen.iter().enumerate() {
                let out = part_mut(ctx.row_mut(q), h, dh);
                if full {
                    let scores: Vec<f64> =
                        (0..rn).map(|k| scale * dot(part(e.row(q), h, dh), part(e.row(k), h, dh))).collect();
                    let a = softmax(&scores);
                    for (k, &w) in a.iter().enumerate() {
                        axpy(out, w, part(e.row(k), h, dh));
                    }
                    attention.push(Some(a));
                } else {
                    out.copy_from_slice(&mean);
                    attention.push(None);
                }
            }
        }
        let mut pre = e;
        axpy(&mut pre.data, CORRELATION, &ctx.data);
        let (rel, norm) = self.layer_norm(&pre);
        Corr { attention, norm, rel }
    }

    /// dL/dE from dL/dRel (the `relations × dim` embedding table, padding row excluded).
    fn correlation_backward(&self, corr: &Corr, g_rel: &Mat, grad: &mut [f64]) -> Mat {
        let (rn, dh, heads) = (self.dims.relations, self.dims.head_dim(), self.dims.heads);
        let g_pre = self.layer_norm_backward(&corr.norm, g_rel, grad);
        let e = Mat::from_fn(rn, self.dims.dim, |r, c| self.embedding(r).get(c).copied().unwrap_or(0.0));
        let scale = 1.0 / (dh.max(1) as f64).sqrt();
        let mut g_e = g_pre.clone();
        for h in 0..heads {
            for q in 0..rn {
                let gc: Vec<f64> = part(g_pre.row(q), h, dh).iter().map(|g| CORRELATION * g).collect();
                match corr.attention.get(h * rn + q) {
                    Some(Some(a)) => {
                        let g_a: Vec<f64> = (0..rn).map(|k| dot(&gc, part(e.row(k), h, dh))).collect();
                        let weighted = a.iter().zip(&g_a).map(|(x, y)| x * y).sum::<f64>();
                        for (k, (&w, &ga)) in a.iter().zip(&g_a).enumerate() {
                            let gs = w * (ga - weighted) * scale;
                            axpy(part_mut(g_e.row_mut(k), h, dh), w, &gc);
                            let eq: Vec<f64> = part(e.row(q), h, dh).to_vec();
                            let ek: Vec<f64> = part(e.row(k), h, dh).to_vec();
                            axpy(part_mut(g_e.row_mut(q), h, dh), gs, &ek);
                            axpy(part_mut(g_e.row_mut(k), h, dh), gs, &eq);
                        }
                    }
                    _ => {
                        for k in 0..rn {
                            axpy(part_mut(g_e.row_mut(k), h, dh), 1.0 / rn as f64, &gc);
                        }
                    }
                }
            }
        }
        g_e
    }

    fn pair(&self, a: &Mat, b: &Mat, drop: &mut Dropout) -> PairPass {
        let d = self.dims.dim;
        let u = Mat::from_fn(a.rows, 2 * d, |r, c| {
            if c < d { a.row(r).get(c) } else { b.row(r).get(c - d) }.copied().unwrap_or(0.0)
        });
        let h1pre = self.slider1.forward(&self.theta, &u);
        let m1 = drop.mask(h1pre.data.len());
        let h1 = m1.applied(h1pre.map(|v| v.max(0.0)));
        let h2 = self.slider2.forward(&self.theta, &h1);
        let m2 = drop.mask(h2.data.len());
        let (z, norm) = self.layer_norm(&m2.applied(h2));
        PairPass { u, h1pre, m1, h1, m2, norm, z }
    }

    fn pair_backward(&self, p: &PairPass, gz: &Mat, grad: &mut [f64]) -> (Mat, Mat) {
        let d = self.dims.dim;
        let g_h2 = p.m2.applied(self.layer_norm_backward(&p.norm, gz, grad));
        let mut g_h1 = p.m1.applied(self.slider2.backward(&self.theta, &p.h1, &g_h2, grad));
        for (g, &pre) in g_h1.data.iter_mut().zip(&p.h1pre.data) {
            if pre <= 0.0 {
                *g = 0.0;
            }
        }
        let g_u = self.slider1.backward(&self.theta, &p.u, &g_h1, grad);
        let ga = Mat::from_fn(gz.rows, d, |r, c| g_u.row(r).get(c).copied().unwrap_or(0.0));
        let gb = Mat::from_fn(gz.rows, d, |r, c| g_u.row(r).get(c + d).copied().unwrap_or(0.0));
        (ga, gb)
    }

    fn relation_kv(&self, rel: &Mat, drop: &mut Dropout) -> RelKv {
        let k = self.k.forward(&self.theta, rel);
        let km = drop.mask(k.data.len());
        let v = self.v.forward(&self.theta, rel);
        let vm = drop.mask(v.data.len());
        RelKv { k: km.applied(k), v: vm.applied(v), km, vm }
    }

    fn attend(&self, x: &Mat, rel: &Mat, drop: &mut Dropout) -> Attn {
        let (rn, classes, dh, heads) =
            (self.dims.relations, self.dims.classes(), self.dims.head_dim(), self.dims.heads);
        let scale = 1.0 / (dh.max(1) as f64).sqrt();
        let q = self.q.forward(&self.theta, x);
        let qm = drop.mask(q.data.len());
        let q = qm.applied(q);
        let kv = self.relation_kv(rel, drop);
        let ks = self.k.forward(&self.theta, x);
        let ksm = drop.mask(ks.data.len());
        let ks = ksm.applied(ks);
        let vs = self.v.forward(&self.theta, x);
        let vsm = drop.mask(vs.data.len());
        let vs = vsm.applied(vs);
        let n = x.rows;
        let (mut a, mut c) = (Mat::zeros(n, heads * classes), Mat::zeros(n, self.dims.dim));
        let (mut abar, mut sbar) = (Mat::zeros(n, classes), Mat::zeros(n, classes));
        for r in 0..n {
            for h in 0..heads {
                let qh = part(q.row(r), h, dh);
                let mut scores: Vec<f64> = (0..rn).map(|k| scale * dot(qh, part(kv.k.row(k), h, dh))).collect();
                scores.push(scale * dot(qh, part(ks.row(r), h, dh)));
                let w = softmax(&scores);
                let ch = part_mut(c.row_mut(r), h, dh);
                for (k, &wk) in w.iter().take(rn).enumerate() {
                    axpy(ch, wk, part(kv.v.row(k), h, dh));
                }
                axpy(ch, w.get(rn).copied().unwrap_or(0.0), part(vs.row(r), h, dh));
                axpy(abar.row_mut(r), 1.0 / heads as f64, &w);
                axpy(sbar.row_mut(r), 1.0 / heads as f64, &scores);
                part_mut(a.row_mut(r), h, classes).copy_from_slice(&w);
            }
        }
        let mut pre = self.out.forward(&self.theta, &c);
        add(&mut pre, x);
        let (y, norm) = self.layer_norm(&pre);
        Attn { x: x.clone(), qm, q, ksm, ks, vsm, vs, kv, a, c, norm, y, abar, sbar }
    }

    /// dL/dx of an attention pass; dL/dRel is added to `g_rel`.
    /// `upstream` is dL/dy, dL/d(mean attention), dL/d(mean scores).
    fn attend_backward(
        &self,
        t: &Attn,
        upstream: (&Mat, &Mat, &Mat),
        rel: &Mat,
        g_rel: &mut Mat,
        grad: &mut [f64],
    ) -> Mat {
        let (rn, classes, dh, heads, d) =
            (self.dims.relations, self.dims.classes(), self.dims.head_dim(), self.dims.heads, self.dims.dim);
        let scale = 1.0 / (dh.max(1) as f64).sqrt();
        let (gy, g_abar, g_sbar) = upstream;
        let g_pre = self.layer_norm_backward(&t.norm, gy, grad);
        let mut gx = g_pre.clone();
        let g_c = self.out.backward(&self.theta, &t.c, &g_pre, grad);
        let n = t.x.rows;
        let (mut g_q, mut g_ks, mut g_vs) = (Mat::zeros(n, d), Mat::zeros(n, d), Mat::zeros(n, d));
        let (mut g_k, mut g_v) = (Mat::zeros(rn, d), Mat::zeros(rn, d));
        let inv_heads = 1.0 / heads as f64;
        for r in 0..n {
            for h in 0..heads {
                let w = part(t.a.row(r), h, classes);
                let gch = part(g_c.row(r), h, dh);
                let mut g_a: Vec<f64> = (0..rn).map(|k| dot(gch, part(t.kv.v.row(k), h, dh))).collect();
                g_a.push(dot(gch, part(t.vs.row(r), h, dh)));
                for (ga, &gb) in g_a.iter_mut().zip(g_abar.row(r)) {
                    *ga += gb * inv_heads;
                }
                for (k, &wk) in w.iter().take(rn).enumerate() {
                    axpy(part_mut(g_v.row_mut(k), h, dh), wk, gch);
                }
                axpy(part_mut(g_vs.row_mut(r), h, dh), w.get(rn).copied().unwrap_or(0.0), gch);
                let weighted = w.iter().zip(&g_a).map(|(x, y)| x * y).sum::<f64>();
                let g_s: Vec<f64> = w
                    .iter()
                    .zip(&g_a)
                    .zip(g_sbar.row(r))
                    .map(|((&wk, &ga), &gs)| wk * (ga - weighted) + gs * inv_heads)
                    .collect();
                let qh: Vec<f64> = part(t.q.row(r), h, dh).to_vec();
                let gqh = part_mut(g_q.row_mut(r), h, dh);
                for (k, &gs) in g_s.iter().take(rn).enumerate() {
                    axpy(gqh, scale * gs, part(t.kv.k.row(k), h, dh));
                }
                let gs_self = g_s.get(rn).copied().unwrap_or(0.0);
                axpy(gqh, scale * gs_self, part(t.ks.row(r), h, dh));
                for (k, &gs) in g_s.iter().take(rn).enumerate() {
                    axpy(part_mut(g_k.row_mut(k), h, dh), scale * gs, &qh);
                }
                axpy(part_mut(g_ks.row_mut(r), h, dh), scale * gs_self, &qh);
            }
        }
        for (mask, g) in
            [(&t.qm, &mut g_q), (&t.ksm, &mut g_ks), (&t.vsm, &mut g_vs), (&t.kv.km, &mut g_k), (&t.kv.vm, &mut g_v)]
        {
            mask.apply(g);
        }
        add(&mut gx, &self.q.backward(&self.theta, &t.x, &g_q, grad));
        add(&mut gx, &self.k.backward(&self.theta, &t.x, &g_ks, grad));
        add(&mut gx, &self.v.backward(&self.theta, &t.x, &g_vs, grad));
        add(g_rel, &self.k.backward(&self.theta, rel, &g_k, grad));
        add(g_rel, &self.v.backward(&self.theta, rel, &g_v, grad));
        gx
    }

    fn ffn(&self, x: &Mat, drop: &mut Dropout) -> FfnPass {
        let h1pre = self.w1.forward(&self.theta, x);
        let m1 = drop.mask(h1pre.data.len());
        let h1 = m1.applied(h1pre.map(|v| v.max(0.0)));
        let h2 = self.w2.forward(&self.theta, &h1);
        let m2 = drop.mask(h2.data.len());
        let mut pre = m2.applied(h2);
        add(&mut pre, x);
        let (y, norm) = self.layer_norm(&pre);
        FfnPass { x: x.clone(), h1pre, m1, h1, m2, norm, y }
    }

    fn ffn_backward(&self, f: &FfnPass, gy: &Mat, grad: &mut [f64]) -> Mat {
        let g_pre = self.layer_norm_backward(&f.norm, gy, grad);
        let g_h2 = f.m2.applied(g_pre.clone());
        let mut g_h1 = f.m1.applied(self.w2.backward(&self.theta, &f.h1, &g_h2, grad));
        for (g, &pre) in g_h1.data.iter_mut().zip(&f.h1pre.data) {
            if pre <= 0.0 {
                *g = 0.0;
            }
        }
        let mut gx = g_pre;
        add(&mut gx, &self.w1.backward(&self.theta, &f.x, &g_h1, grad));
        gx
    }

    /// The sinusoidal positional encoding of position `p`, column `c`.
    fn position(&self, p: usize, c: usize) -> f64 {
        let angle = p as f64 / 10000f64.powf((c - c % 2) as f64 / self.dims.dim as f64);
        if c.is_multiple_of(2) {
            angle.sin()
        } else {
            angle.cos()
        }
    }

    /// The forward pass over `bodies` (relation ids below `dims.relations`); `rng` draws the
    /// correlation pass's key sample, `drop` the dropout masks.
    pub fn forward(&self, bodies: &[[usize; 3]], rng: &mut Rng, drop: &mut Dropout) -> Pass {
        self.forward_detached(bodies, rng, drop, None)
    }

    /// [`Net::forward`], the copies of the unmerged positions taken from `detached`'s inputs
    /// when given: what the backward pass differentiates (it treats them as constants), for
    /// checking it against finite differences.
    pub fn forward_detached(
        &self,
        bodies: &[[usize; 3]],
        rng: &mut Rng,
        drop: &mut Dropout,
        detached: Option<&Pass>,
    ) -> Pass {
        let d = self.dims.dim;
        let corr = self.correlation(rng);
        let n = bodies.len();
        let x: Vec<Mat> = (0..3)
            .map(|p| {
                Mat::from_fn(n, d, |r, c| {
                    let rel = bodies.get(r).and_then(|b| b.get(p)).copied().unwrap_or(0);
                    self.embedding(rel).get(c).copied().unwrap_or(0.0) + self.position(p, c)
                })
            })
            .collect();
        let empty = Mat::zeros(n, d);
        let at = |i: usize| x.get(i).unwrap_or(&empty);
        let pairs = [self.pair(at(0), at(1), drop), self.pair(at(1), at(2), drop)];
        // The pair scores pick which pair merges first: not differentiable, so `fc` gets no
        // gradient (as in the reference); ties go to the first pair, as torch's argmax.
        let fc: Vec<Mat> = pairs.iter().map(|p| self.fc.forward(&self.theta, &p.z)).collect();
        let masks: Vec<Mask> = fc.iter().map(|f| drop.mask(f.data.len())).collect();
        let scores: Vec<Vec<f64>> = fc
            .into_iter()
            .zip(&masks)
            .map(|(f, m)| m.applied(f).data.iter().map(|&v| 1.0 / (1.0 + (-v).exp())).collect())
            .collect();
        let choice: Vec<usize> = (0..n)
            .map(|r| {
                let s = |i: usize| scores.get(i).and_then(|s| s.get(r)).copied().unwrap_or(0.0);
                usize::from(s(1) > s(0))
            })
            .collect();
        let [p0, p1] = &pairs;
        let chosen = Mat::from_fn(n, d, |r, c| {
            let p = if choice.get(r) == Some(&1) { p1 } else { p0 };
            p.z.row(r).get(c).copied().unwrap_or(0.0)
        });
        let merge = self.attend(&chosen, &corr.rel, drop);
        let ffn = self.ffn(&merge.y, drop);
        let merged = |r: usize, c: usize| ffn.y.row(r).get(c).copied().unwrap_or(0.0);
        let copies = detached.map_or(&x, |p| &p.x);
        let kept = |i: usize, r: usize, c: usize| copies.get(i).and_then(|m| m.row(r).get(c)).copied().unwrap_or(0.0);
        let first = Mat::from_fn(n, d, |r, c| if choice.get(r) == Some(&1) { kept(0, r, c) } else { merged(r, c) });
        let second = Mat::from_fn(n, d, |r, c| if choice.get(r) == Some(&1) { merged(r, c) } else { kept(2, r, c) });
        let last = self.pair(&first, &second, drop);
        let score = self.attend(&last.z, &corr.rel, drop);
        Pass { bodies: bodies.to_vec(), x, corr, pairs, choice, merge, ffn, last, score }
    }

    /// The loss of a pass against the samples' head classes: α·cross-entropy plus (1 − α)
    /// times the mean of the entropy row `[merge, 0, score]` (the length-2 reduction has none),
    /// averaged over the samples.
    pub fn loss(&self, pass: &Pass, heads: &[usize], alpha: f64) -> f64 {
        let n = heads.len().max(1) as f64;
        (0..heads.len())
            .map(|r| {
                let logits = pass.score.sbar.row(r);
                let top = logits.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                let lse = top + logits.iter().map(|l| (l - top).exp()).sum::<f64>().ln();
                let target = heads.get(r).and_then(|&h| logits.get(h)).copied().unwrap_or(0.0);
                let (e1, _) = entropy(pass.merge.abar.row(r));
                let (e2, _) = entropy(pass.score.abar.row(r));
                alpha * (lse - target) + (1.0 - alpha) * (e1 + e2) / 3.0
            })
            .sum::<f64>()
            / n
    }

    /// The gradient of [`Net::loss`] with respect to `theta`.
    pub fn backward(&self, pass: &Pass, heads: &[usize], alpha: f64) -> Vec<f64> {
        let (n, classes, d) = (heads.len(), self.dims.classes(), self.dims.dim);
        let inv_n = 1.0 / n.max(1) as f64;
        let mut grad = vec![0.0; self.theta.len()];
        let mut g_logits = Mat::zeros(n, classes);
        let (mut g_score_abar, mut g_merge_abar) = (Mat::zeros(n, classes), Mat::zeros(n, classes));
        for r in 0..n {
            let p = softmax(pass.score.sbar.row(r));
            for (k, (g, &pk)) in g_logits.row_mut(r).iter_mut().zip(&p).enumerate() {
                let hot = if heads.get(r) == Some(&k) { 1.0 } else { 0.0 };
                *g = alpha * inv_n * (pk - hot);
            }
            let weight = (1.0 - alpha) * inv_n / 3.0;
            for (abar, g) in [(&pass.score.abar, &mut g_score_abar), (&pass.merge.abar, &mut g_merge_abar)] {
                let (_, de) = entropy(abar.row(r));
                for (o, v) in g.row_mut(r).iter_mut().zip(de) {
                    *o = weight * v;
                }
            }
        }
        let rel = &pass.corr.rel;
        let mut g_rel = Mat::zeros(self.dims.relations, d);
        let zero = Mat::zeros(n, d);
        let g_last = self.attend_backward(&pass.score, (&zero, &g_score_abar, &g_logits), rel, &mut g_rel, &mut grad);
        let (g_first, g_second) = self.pair_backward(&pass.last, &g_last, &mut grad);
        let mut g_kept = [Mat::zeros(n, d), Mat::zeros(n, d)];
        // The merged vector's gradient; the position beside it was a detached copy.
        let g_merged = Mat::from_fn(n, d, |r, c| {
            let from = if pass.choice.get(r) == Some(&1) { &g_second } else { &g_first };
            from.row(r).get(c).copied().unwrap_or(0.0)
        });
        let g_y = self.ffn_backward(&pass.ffn, &g_merged, &mut grad);
        let no_scores = Mat::zeros(n, classes);
        let g_chosen = self.attend_backward(&pass.merge, (&g_y, &g_merge_abar, &no_scores), rel, &mut g_rel, &mut grad);
        for (i, g) in g_kept.iter_mut().enumerate() {
            *g = Mat::from_fn(n, d, |r, c| {
                if pass.choice.get(r) == Some(&i) {
                    g_chosen.row(r).get(c).copied().unwrap_or(0.0)
                } else {
                    0.0
                }
            });
        }
        let [p0, p1] = &pass.pairs;
        let [k0, k1] = &g_kept;
        let (g0, g1a) = self.pair_backward(p0, k0, &mut grad);
        let (g1b, g2) = self.pair_backward(p1, k1, &mut grad);
        let mut g_e = self.correlation_backward(&pass.corr, &g_rel, &mut grad);
        for (r, body) in pass.bodies.iter().enumerate() {
            let (b0, b1, b2) = (body.first(), body.get(1), body.get(2));
            for (b, g) in [(b0, &g0), (b1, &g1a), (b1, &g1b), (b2, &g2)] {
                if let Some(&b) = b {
                    axpy(g_e.row_mut(b), 1.0, g.row(r));
                }
            }
        }
        if let Some(slot) = grad.get_mut(..self.dims.relations * d) {
            for (o, g) in slot.iter_mut().zip(&g_e.data) {
                *o += g;
            }
        }
        grad
    }
}

/// Adam with torch's defaults (β = 0.9, 0.999, ε = 1e-8, bias-corrected, no weight decay).
#[derive(Clone, Debug)]
pub struct Adam {
    m: Vec<f64>,
    v: Vec<f64>,
    t: i32,
}

impl Adam {
    pub fn new(size: usize) -> Adam {
        Adam { m: vec![0.0; size], v: vec![0.0; size], t: 0 }
    }

    pub fn step(&mut self, theta: &mut [f64], grad: &[f64], lr: f64) {
        const B1: f64 = 0.9;
        const B2: f64 = 0.999;
        self.t = self.t.saturating_add(1);
        let (c1, c2) = (1.0 - B1.powi(self.t), 1.0 - B2.powi(self.t));
        for (((p, &g), m), v) in theta.iter_mut().zip(grad).zip(&mut self.m).zip(&mut self.v) {
            *m = B1 * *m + (1.0 - B1) * g;
            *v = B2 * *v + (1.0 - B2) * g * g;
            *p -= lr * (*m / c1) / ((*v / c2).sqrt() + 1e-8);
        }
    }
}
