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

use crate::learn::model::Model;
use crate::learn::table::Table;
use crate::random::Rng;
use encode::Encoding;
use net::Mat;
use optim::{Adam, Net};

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
    /// Stop after the first epoch whose validation accuracy is 1. The kept epoch is the
    /// earliest with the best validation accuracy (a later one must be strictly better to
    /// replace it), so no later epoch could be kept: the model is the same as after all
    /// `epochs`, only the log is shorter. Pouring's rows reach it at epoch 9 of 100.
    pub stop_when_perfect: bool,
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
            stop_when_perfect: true,
        }
    }
}

pub use crate::learn::Epoch;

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
    /// The kept epoch's network, before deployment, and the encoding of its input: what the
    /// model was extracted from, for inspection and tests.
    pub net: Net,
    pub encoding: Encoding,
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
    let mut best = (0, f64::NEG_INFINITY, net.clone(), extract::deploy(&net, &net.hidden(&train_bits)));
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
        let hidden = net.hidden(&train_bits);
        let deployed = extract::deploy(&net, &hidden);
        let train_accuracy = accuracy(&extract::predict(&deployed, &hidden), &train_labels);
        let validation_accuracy = (!validation.is_empty())
            .then(|| accuracy(&extract::predict(&deployed, &net.hidden(&validation_bits)), &validation_labels));
        log.push(EpochLog { epoch, loss, train_accuracy, validation_accuracy });
        progress(Epoch { epoch, epochs: params.epochs, loss });
        // Strictly better only, so that among equal accuracies the earliest epoch stays.
        let score = validation_accuracy.unwrap_or(f64::INFINITY);
        if score > best.1 || validation_accuracy.is_none() {
            best = (epoch, score, net.clone(), deployed);
        }
        if params.stop_when_perfect && validation_accuracy == Some(1.0) {
            break;
        }
    }
    let (epoch, _, net, deployed) = best;
    Trained {
        model: extract::model(&net, &deployed, &encoding, table, train),
        predictions: extract::predict(&deployed, &net.hidden(&bits)),
        epoch,
        log,
        inputs: width,
        net,
        encoding,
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cpg::features::FeatureKey;
    use crate::cpg::store;
    use crate::learn::model::{Mode, Test};
    use crate::learn::table::test_support::{planted, synthetic};
    use crate::learn::table::{Column, ColumnKind};
    use crate::syntax::ast::Verdict;

    /// A table of `rows` random rows over `width` binary columns, labelled by `rule`.
    /// Every fifth row validates, the others train.
    fn split(n: usize) -> (Vec<usize>, Vec<usize>) {
        (0..n).partition(|i| i % 5 != 0)
    }

    fn bundled(task: &str) -> Table {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("domains/{task}/data/{task}.jsonl"));
        let (_, parsed) = store::read(&path).unwrap();
        Table::from_rows(&parsed.rows)
    }

    /// What every trained model must satisfy, whatever it learnt.
    fn assert_extraction_invariants(table: &Table, train: &[usize], trained: &Trained) {
        let model = &trained.model;
        assert_eq!(model.learner, "rrl");
        assert!(matches!(model.mode, Mode::WeightedVote { .. }));
        // The model decides as the network on every row, training or not.
        for (i, &network) in trained.predictions.iter().enumerate() {
            assert_eq!(model.predict(table.row(i)), network, "row {} ({})", i, table.ids[i]);
        }
        assert_eq!(trained.predictions.len(), table.len());
        let magnitudes: Vec<f64> = model.rules.iter().map(|r| r.weight.abs()).collect();
        assert!(magnitudes.windows(2).all(|w| w[0] >= w[1]), "not sorted by |weight|: {magnitudes:?}");
        for (k, rule) in model.rules.iter().enumerate() {
            assert_ne!(rule.weight, 0.0);
            assert_eq!(rule.verdict == Verdict::Use, rule.weight > 0.0);
            let matched: Vec<usize> = train.iter().copied().filter(|&r| rule.body.holds(table.row(r))).collect();
            // Dead nodes are gone: no rule matches none or all of the training rows.
            assert!(!matched.is_empty() && matched.len() < train.len(), "rule {k} matches {}", matched.len());
            assert_eq!(rule.support, matched.len() as u64);
            let agree = matched.iter().filter(|&&r| table.labels[r] == (rule.verdict == Verdict::Use)).count();
            assert_eq!(rule.confidence, agree as f64 / matched.len() as f64);
            assert!(!model.rules[..k].iter().any(|other| other.body == rule.body), "duplicate rule {k}");
        }
    }

    #[test]
    fn planted_rule_is_learnt_to_full_training_accuracy() {
        let table = synthetic(400, 16, 1, planted);
        let (train, validation) = split(table.len());
        let params = Params { nodes: 16, epochs: 40, ..Params::default() };
        let trained = super::train(&table, &train, &validation, &params, 0, &mut |_| {});
        let best = &trained.log[trained.epoch - 1];
        assert_eq!(best.train_accuracy, 1.0, "{:?}", trained.log);
        assert_eq!(best.validation_accuracy, Some(1.0));
        assert_extraction_invariants(&table, &train, &trained);
    }

    #[test]
    fn same_arguments_give_the_same_model_and_another_seed_another_network() {
        let table = synthetic(120, 14, 2, planted);
        let (train, validation) = split(table.len());
        let params = Params { nodes: 8, epochs: 5, ..Params::default() };
        let run = |seed| super::train(&table, &train, &validation, &params, seed, &mut |_| {});
        let (a, b) = (run(3), run(3));
        assert_eq!(format!("{:?}", a), format!("{:?}", b));
        assert_eq!(a, b);
        assert_ne!(format!("{:?}", a.log), format!("{:?}", run(4).log));
    }

    #[test]
    fn progress_reports_every_epoch_and_the_kept_epoch_has_the_best_validation_accuracy() {
        let table = synthetic(100, 14, 5, planted);
        let (train, validation) = split(table.len());
        // Every epoch, even past a perfect one.
        let params = Params { nodes: 8, epochs: 12, stop_when_perfect: false, ..Params::default() };
        let mut seen = Vec::new();
        let trained = super::train(&table, &train, &validation, &params, 1, &mut |e| seen.push(e));
        assert_eq!(
            seen.iter().map(|e| (e.epoch, e.epochs)).collect::<Vec<_>>(),
            (1..=12).map(|e| (e, 12)).collect::<Vec<_>>()
        );
        assert!(seen.iter().zip(&trained.log).all(|(e, l)| e.loss == l.loss && e.loss.is_finite()));
        let accuracies: Vec<f64> = trained.log.iter().map(|l| l.validation_accuracy.unwrap()).collect();
        let best = accuracies.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        // The earliest epoch of the best accuracy.
        assert_eq!(trained.epoch, accuracies.iter().position(|&a| a == best).unwrap() + 1);
        // The model is that epoch's: its accuracy on the validation rows is the logged one.
        let right = validation.iter().filter(|&&r| trained.model.predict(table.row(r)) == table.labels[r]).count();
        assert_eq!(right as f64 / validation.len() as f64, best);
    }

    #[test]
    fn stopping_at_perfect_validation_keeps_the_model_of_the_full_run() {
        for task in ["serving", "pouring", "handover"] {
            let table = bundled(task);
            let (train, validation) = split(table.len());
            let run = |stop_when_perfect| {
                let params = Params { stop_when_perfect, ..Params::default() };
                super::train(&table, &train, &validation, &params, 0, &mut |_| {})
            };
            let (stopped, full) = (run(true), run(false));
            assert_eq!(full.log.len(), 100);
            assert_eq!(stopped.model, full.model, "{task}");
            assert_eq!((stopped.epoch, &stopped.net, &stopped.predictions), (full.epoch, &full.net, &full.predictions));
            // The shorter log is the full log's beginning, ending at the first perfect epoch.
            assert_eq!(stopped.log[..], full.log[..stopped.log.len()]);
            let first_perfect = full.log.iter().position(|l| l.validation_accuracy == Some(1.0));
            assert_eq!(first_perfect.map_or(100, |p| p + 1), stopped.log.len(), "{task}");
        }
    }

    #[test]
    fn without_validation_rows_the_last_epoch_is_kept() {
        let table = synthetic(60, 14, 8, planted);
        let train: Vec<usize> = (0..table.len()).collect();
        let params = Params { nodes: 4, epochs: 3, ..Params::default() };
        let trained = super::train(&table, &train, &[], &params, 0, &mut |_| {});
        assert_eq!(trained.epoch, 3);
        assert!(trained.log.iter().all(|l| l.validation_accuracy.is_none()));
        assert_extraction_invariants(&table, &train, &trained);
    }

    #[test]
    fn numeric_thresholds_are_learnt_in_raw_units_and_merged() {
        // use iff d <= 1.25 (d in 0.0, 0.25, …, 4.75), or NaN-free rows only: rows lacking d
        // (NaN) are labelled avoid and no threshold literal holds on them.
        let mut values = Vec::new();
        let mut labels = Vec::new();
        for i in 0..80 {
            let d = if i % 10 == 9 { f64::NAN } else { f64::from(i % 20) * 0.25 };
            values.push(d);
            labels.push(d <= 1.25);
        }
        let table = Table {
            columns: vec![Column { key: FeatureKey::from_name("distance(a, b)").unwrap(), kind: ColumnKind::Numeric }],
            values,
            labels,
            ids: (0..80).map(|i| format!("r{i}")).collect(),
        };
        let train: Vec<usize> = (0..80).collect();
        let params = Params { nodes: 8, epochs: 30, thresholds: 20, ..Params::default() };
        let trained = super::train(&table, &train, &[], &params, 0, &mut |_| {});
        assert_extraction_invariants(&table, &train, &trained);
        assert_eq!(trained.log.last().unwrap().train_accuracy, 1.0, "{:?}", trained.model);
        for rule in &trained.model.rules {
            let literals = rule.body.literals();
            // At most one bound per direction after merging, each a value the data has.
            for test in [|t: &Test| matches!(t, Test::AtMost(_)), |t: &Test| matches!(t, Test::Above(_))] {
                assert!(literals.iter().filter(|l| test(&l.test)).count() <= 1, "{rule:?}");
            }
            for l in literals {
                let (Test::AtMost(t) | Test::Above(t)) = l.test else { panic!("{l:?}") };
                assert_eq!((t / 0.25).fract(), 0.0, "{t} is not a value of the column");
            }
        }
    }

    #[test]
    fn bundled_tasks_train_and_their_models_decide_as_their_networks() {
        for task in ["serving", "pouring", "handover"] {
            let table = bundled(task);
            let (train, validation) = split(table.len());
            let trained = super::train(&table, &train, &validation, &Params::default(), 0, &mut |_| {});
            assert_extraction_invariants(&table, &train, &trained);
            assert!(trained.log.len() <= 100);
            // Pruning and the grid do not change a training row's decision against the raw
            // two-logit network of the kept epoch: argmax over (avoid, use), a tie to avoid.
            let (net, encoding) = (&trained.net, &trained.encoding);
            for &r in &train {
                let bits = encoding.bits(table.row(r));
                let x = Mat { rows: 1, cols: bits.len(), data: bits };
                let z = net.readout.logits(&net.hidden(&x));
                assert_eq!(z.data[1] > z.data[0], trained.predictions[r], "{task}: row {r}");
            }
            let best = &trained.log[trained.epoch - 1];
            let right = train.iter().filter(|&&r| trained.predictions[r] == table.labels[r]).count();
            assert_eq!(right as f64 / train.len() as f64, best.train_accuracy, "{task}");
            assert!(!trained.model.rules.is_empty(), "{task}: no rule");
        }
    }
}
