//! RRL, the Rule-based Representation Learner (v2, as IRS runs it): one logical layer of
//! conjunction and disjunction nodes relaxed with NLAF, trained by hierarchical gradient
//! grafting with Adam, read out linearly with a temperature, and extracted as weighted rules.
//!
//! ```text
//!  table ─► encode (literals, bits) ─► optim (Net, Adam, grafting, clamp) ─► extract ─► Model
//! ```
//!
//! The design, and where it departs from the reference code, is in docs/dev/learning.md.

pub mod encode;
pub mod extract;
pub mod net;
pub mod optim;
pub mod rng;

use crate::learn::model::Model;
use crate::learn::table::Table;
use encode::Encoding;
use net::Mat;
use optim::{Adam, Net};
use rng::Rng;

/// The non-linear activation function's shape parameters (α ∈ (0, 1), β, γ > 0).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Nlaf {
    pub alpha: f64,
    pub beta: f64,
    pub gamma: f64,
}

/// RRL's hyper-parameters. The default is the IRS run (rule-learners.md §1.5): structure
/// `1@64`, batch 16, 100 epochs, learning rate 0.01 (decay 0.75 every 200 epochs, which never
/// triggers in 100), L2 1e-4, NLAF (0.8, 3, 3), temperature 0.001.
#[derive(Clone, Debug, PartialEq)]
pub struct Params {
    /// Nodes of each kind in the logical layer: `nodes` conjunctions and `nodes` disjunctions.
    pub nodes: usize,
    pub batch: usize,
    pub epochs: usize,
    pub learning_rate: f64,
    /// The learning rate is multiplied by `decay_rate` every `decay_every` epochs.
    pub decay_rate: f64,
    pub decay_every: usize,
    /// λ of the penalty λ·ΣW² over the logical weights and the read-out's (not its bias).
    pub l2: f64,
    pub nlaf: Nlaf,
    /// The initial temperature; the logits are divided by it, and its log is learnt.
    pub temperature: f64,
    /// Thresholds per numeric column, among its training values (see [`encode::thresholds`]).
    /// The IRS data was all binary; 8 lets a distance or a count split at up to 8 places.
    pub thresholds: usize,
}

impl Default for Params {
    fn default() -> Params {
        Params {
            nodes: 64,
            batch: 16,
            epochs: 100,
            learning_rate: 0.01,
            decay_rate: 0.75,
            decay_every: 200,
            l2: 1e-4,
            nlaf: Nlaf { alpha: 0.8, beta: 3.0, gamma: 3.0 },
            temperature: 0.001,
            thresholds: 8,
        }
    }
}

/// Progress after an epoch: `epoch` of `epochs` (from 1), its mean training loss.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Epoch {
    pub epoch: usize,
    pub epochs: usize,
    pub loss: f64,
}

/// One epoch's record in the training log.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EpochLog {
    pub epoch: usize,
    /// Mean training loss over the epoch's batches (cross-entropy plus the L2 penalty).
    pub loss: f64,
    /// Accuracy of the deployed network (see [`extract`]) on the training rows.
    pub train_accuracy: f64,
    /// The same on the validation rows; `None` without validation rows.
    pub validation_accuracy: Option<f64>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Trained {
    /// The extracted rules; `model.predict` equals [`Trained::predictions`] on every row.
    pub model: Model,
    /// The network's own decisions on every table row, in table order.
    pub predictions: Vec<bool>,
    /// The epoch whose network was kept (0: the initial network, when `epochs` is 0).
    pub epoch: usize,
    pub log: Vec<EpochLog>,
    /// The literals the network read (the width of its input).
    pub inputs: usize,
}

/// Trains RRL on the `train` rows of `table` (indices into it), keeping the epoch of best
/// accuracy on the `validation` rows (the earliest among equals; the last epoch when there are
/// no validation rows). Deterministic: the same arguments give the same model, bit for bit.
pub fn train(
    table: &Table,
    train: &[usize],
    validation: &[usize],
    params: &Params,
    seed: u64,
    progress: &mut dyn FnMut(Epoch),
) -> Trained {
    let encoding = Encoding::new(table, train, params.thresholds);
    let width = encoding.width();
    let mut bits = Mat::zeros(0, width);
    for r in 0..table.len() {
        bits.data.extend(encoding.bits(table.row(r)));
        bits.rows += 1;
    }
    let train_bits = gather(&bits, train);
    let validation_bits = gather(&bits, validation);
    let train_labels = labels(table, train);
    let validation_labels = labels(table, validation);

    let mut rng = Rng::new(seed);
    let mut net = Net::new(width, params, &mut rng);
    let mut adam = Adam::new(&net);
    let mut order = train.to_vec();
    let mut best = (0, f64::NEG_INFINITY, net.clone(), extract::deploy(&net, &train_bits));
    let mut log = Vec::with_capacity(params.epochs);
    for epoch in 1..=params.epochs {
        let decays = (epoch - 1) / params.decay_every.max(1);
        let lr = params.learning_rate * params.decay_rate.powi(i32::try_from(decays).unwrap_or(i32::MAX));
        rng.shuffle(&mut order);
        let mut total = 0.0;
        for batch in order.chunks(params.batch.max(1)) {
            let (loss, grad) = net.step_gradients(&gather(&bits, batch), &labels(table, batch), params);
            adam.step(&mut net, &grad, lr);
            net.clamp();
            total += loss * batch.len() as f64;
        }
        let loss = total / train.len().max(1) as f64;
        let deployed = extract::deploy(&net, &train_bits);
        let train_accuracy = accuracy(&extract::predict(&net, &deployed, &train_bits), &train_labels);
        let validation_accuracy = (!validation.is_empty())
            .then(|| accuracy(&extract::predict(&net, &deployed, &validation_bits), &validation_labels));
        log.push(EpochLog { epoch, loss, train_accuracy, validation_accuracy });
        progress(Epoch { epoch, epochs: params.epochs, loss });
        // Strictly better only, so that among equal accuracies the earliest epoch stays.
        let score = validation_accuracy.unwrap_or(f64::INFINITY);
        if score > best.1 || validation_accuracy.is_none() {
            best = (epoch, score, net.clone(), deployed);
        }
    }
    let (epoch, _, net, deployed) = best;
    Trained {
        model: extract::model(&net, &deployed, &encoding, table, train),
        predictions: extract::predict(&net, &deployed, &bits),
        epoch,
        log,
        inputs: width,
    }
}

fn gather(bits: &Mat, rows: &[usize]) -> Mat {
    let mut out = Mat::zeros(0, bits.cols);
    for &r in rows {
        out.data.extend_from_slice(bits.row(r));
        out.rows += 1;
    }
    out
}

fn labels(table: &Table, rows: &[usize]) -> Vec<bool> {
    rows.iter().map(|&r| table.labels.get(r).copied().unwrap_or(false)).collect()
}

fn accuracy(predicted: &[bool], labels: &[bool]) -> f64 {
    let right = predicted.iter().zip(labels).filter(|(p, l)| p == l).count();
    right as f64 / labels.len().max(1) as f64
}
