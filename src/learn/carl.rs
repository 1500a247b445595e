//! CARL, correlation- and order-aware rule learning over the scenarios' knowledge graph (thesis
//! §3.5; rule-learners.md §2): relation-path rules `label ← g, inv_g, label` scored by an
//! attention network, turned into `use`/`avoid` rules that name feature values.
//!
//! ```text
//!  table, train rows ─► graph (scenarios, values, labels) ─► samples (DFS from anchors)
//!        ─► net (PE, correlation, pair encoder, attention, entropy; Adam) ─► confidences
//!        ─► completion = vote of value rules ─► Model
//! ```
//!
//! The design, and where it departs from the reference code, is in docs/dev/learning.md.

pub mod graph;
pub mod net;
pub mod rules;

use crate::learn::model::Model;
use crate::learn::table::Table;
use crate::random::Rng;
use graph::Graph;
use net::{Adam, Dims, Dropout, Net};
use rules::Confidence;

/// CARL's hyper-parameters. The default is a small model that trains on a bundled task in
/// well under a second in a release build: d = 8 in 2 heads, 50 steps of 100 samples, 200
/// anchors (docs/benchmarks.md compares it with the paper's size, [`Params::paper`]); the
/// rest is CARL's as IRS ran it (rule-learners.md §2.5): learning rate 1e-3, α = 0.8, dropout
/// 0.1, top 100 bodies per head, negatives at rate 0.1.
#[derive(Clone, Debug, PartialEq)]
pub struct Params {
    /// The embedding size, rounded down to a multiple of `heads`.
    pub dim: usize,
    pub heads: usize,
    /// Adam steps, each on `min(batch, samples)` samples drawn without replacement.
    pub steps: usize,
    pub batch: usize,
    pub learning_rate: f64,
    /// The cross-entropy's weight in the loss; the entropy term has `1 − alpha`.
    pub alpha: f64,
    pub dropout: f64,
    /// Anchor facts for the sampler, shared out equally among the base relations.
    pub anchors: usize,
    /// The probability of keeping a path that closes on no relation as a `None` sample.
    pub negative_rate: f64,
    /// Bodies kept per head.
    pub top_k: usize,
}

impl Default for Params {
    fn default() -> Params {
        Params {
            dim: 8,
            heads: 2,
            steps: 50,
            batch: 100,
            learning_rate: 1e-3,
            alpha: 0.8,
            dropout: 0.1,
            anchors: 200,
            negative_rate: 0.1,
            top_k: 100,
        }
    }
}

impl Params {
    /// The paper's size, as IRS ran it: d = 512 in 8 heads, 1000 steps of 1000 samples, 5000
    /// anchors.
    pub fn paper() -> Params {
        Params { dim: 512, heads: 8, steps: 1000, batch: 1000, anchors: 5000, ..Params::default() }
    }
}

pub use crate::learn::Epoch;

#[derive(Clone, Debug, PartialEq)]
pub struct Trained {
    /// The value rules; `model.predict` equals [`Trained::predictions`] on every row.
    pub model: Model,
    /// CARL's own decisions on every table row, in table order: the knowledge-graph completion
    /// of the row's label, positive margin meaning "use".
    pub predictions: Vec<bool>,
    /// The feature bodies' confidences the completion uses.
    pub confidences: Vec<Confidence>,
    /// Every step's training loss.
    pub losses: Vec<f64>,
    /// The samples drawn by the sampler (duplicates counted) and the distinct ones.
    pub samples: u64,
    pub distinct_samples: usize,
    pub graph: Graph,
    pub net: Net,
}

/// Trains CARL on the graph of the `train` rows of `table` (indices into it). The
/// `validation` rows shape nothing (no step or rule is chosen on them, so CARL's rules are
/// learnt on the training rows only); they are taken for RRL's signature. Deterministic: the
/// same arguments give the same model, bit for bit, on one thread as on many (CARL runs on
/// one).
pub fn train(
    table: &Table,
    train: &[usize],
    validation: &[usize],
    params: &Params,
    seed: u64,
    progress: &mut dyn FnMut(Epoch),
) -> Trained {
    let _ = validation;
    let graph = Graph::new(table, train);
    let mut rng = Rng::new(seed);
    let samples = graph.samples(params.anchors, params.negative_rate, &mut rng);
    let dims = Dims { relations: graph.relations(), dim: params.dim.max(params.heads), heads: params.heads };
    let mut net = Net::new(dims, &mut rng);
    let mut adam = Adam::new(net.theta.len());
    let mut losses = Vec::with_capacity(params.steps);
    for epoch in 1..=params.steps {
        let batch = samples.draw(params.batch, &mut rng);
        if batch.is_empty() {
            break;
        }
        let bodies: Vec<[usize; graph::BODY]> = batch.iter().map(|&(b, _)| b).collect();
        let heads: Vec<usize> = batch.iter().map(|&(_, h)| h).collect();
        // The dropout masks come from a generator of their own, seeded off the stream, so that
        // a run without dropout draws the same samples and key samples as one with it.
        let mut masks = Rng::new(rng.next_u64());
        let pass = net.forward(&bodies, &mut rng, &mut Dropout { p: params.dropout, rng: Some(&mut masks) });
        let loss = net.loss(&pass, &heads, params.alpha);
        let grad = net.backward(&pass, &heads, params.alpha);
        adam.step(&mut net.theta, &grad, params.learning_rate);
        losses.push(loss);
        progress(Epoch { epoch, epochs: params.steps, loss });
    }
    let confidences = rules::confidences(&net, &graph, params.top_k, &mut rng);
    let predictions = (0..table.len())
        .map(|row| rules::margin(&graph, &confidences, |relation| graph.value(table, row, relation)) > 0.0)
        .collect();
    let model = rules::model(&graph, &confidences, table);
    Trained {
        model,
        predictions,
        confidences,
        losses,
        samples: samples.total(),
        distinct_samples: samples.items.len(),
        graph,
        net,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cpg::features::FeatureKey;
    use crate::learn::model::{Mode, Test};
    use crate::learn::table::{Column, ColumnKind};
    use crate::syntax::ast::Verdict;

    /// A table of `rows` random rows over `width` binary columns and one count column (0..=3),
    /// labelled by `rule`.
    fn synthetic(rows: usize, width: usize, seed: u64, rule: impl Fn(&[f64]) -> bool) -> Table {
        let mut rng = Rng::new(seed);
        let mut columns: Vec<Column> = (0..width)
            .map(|i| Column {
                key: FeatureKey::from_name(&format!("init p(x{i:02})")).unwrap(),
                kind: ColumnKind::Binary,
            })
            .collect();
        columns.push(Column { key: FeatureKey::Count { ty: "item".into() }, kind: ColumnKind::Numeric });
        let mut values = Vec::new();
        let mut labels = Vec::new();
        for _ in 0..rows {
            let mut row: Vec<f64> = (0..width).map(|_| if rng.unit() < 0.5 { 1.0 } else { 0.0 }).collect();
            row.push(rng.below(4) as f64);
            labels.push(rule(&row));
            values.extend(row);
        }
        let ids = (0..rows).map(|i| format!("r{i}")).collect();
        Table { columns, values, labels, ids }
    }

    fn small() -> Params {
        Params { dim: 8, heads: 2, steps: 30, batch: 64, anchors: 400, ..Params::default() }
    }

    /// Every fifth row validates, the others train.
    fn split(n: usize) -> (Vec<usize>, Vec<usize>) {
        (0..n).partition(|i| i % 5 != 0)
    }

    /// What every trained model must satisfy: it decides as CARL's completion on every row,
    /// its rules name one value each with the weight, confidence and support the training
    /// rows of that value give.
    fn assert_invariants(table: &Table, train: &[usize], trained: &Trained) {
        let model = &trained.model;
        assert_eq!(model.learner, "carl");
        assert_eq!(model.mode, Mode::WeightedVote { bias: 0.0 });
        assert_eq!(trained.predictions.len(), table.len());
        for (i, &completion) in trained.predictions.iter().enumerate() {
            assert_eq!(model.predict(table.row(i)), completion, "row {i}");
        }
        for (k, rule) in model.rules.iter().enumerate() {
            assert_ne!(rule.weight, 0.0);
            assert_eq!(rule.verdict == Verdict::Use, rule.weight > 0.0);
            let matched: Vec<usize> = train.iter().copied().filter(|&r| rule.body.holds(table.row(r))).collect();
            assert_eq!(rule.support, matched.len() as u64, "rule {k}");
            let positive = matched.iter().filter(|&&r| table.labels[r]).count();
            assert_eq!(rule.confidence, positive.max(matched.len() - positive) as f64 / matched.len() as f64);
            assert_eq!(rule.weight > 0.0, 2 * positive > matched.len(), "rule {k}");
            let column = rule.body.literals()[0].column;
            let conf = trained.confidences.iter().find(|c| c.column == column).unwrap();
            let expected = conf.value * (positive as f64 - (matched.len() - positive) as f64);
            assert_eq!(rule.weight, expected, "rule {k}");
        }
    }

    #[test]
    fn learns_a_planted_feature_and_decides_as_its_completion() {
        // The label is x03, noise aside from 1 row in 10; every other feature is random.
        let mut noise = Rng::new(99);
        let flips: Vec<bool> = (0..300).map(|_| noise.unit() < 0.1).collect();
        let table = synthetic(300, 6, 5, |row| row[3] == 1.0);
        let table = Table { labels: table.labels.iter().zip(&flips).map(|(&l, &f)| l != f).collect(), ..table };
        let (train, validation) = split(table.len());
        let mut steps = 0;
        let trained = train_fn(&table, &train, &validation, &small(), 1, &mut |e| steps = e.epoch);
        assert_eq!(steps, 30);
        assert_eq!(trained.losses.len(), 30);
        assert_invariants(&table, &train, &trained);
        let scores = trained.model.scores(&table, &validation);
        assert!(scores.accuracy.unwrap() >= 0.85, "{scores:?}");
        // The planted feature carries the largest weights: x03's rules decide.
        let top = trained.model.rules.iter().max_by(|a, b| a.weight.abs().total_cmp(&b.weight.abs())).unwrap();
        assert_eq!(top.body.literals()[0].column, 3);
        // Every value of every feature with a label majority has its rule: 7 features, 2 to 4
        // values; a count's rule brackets one whole number.
        assert!(trained.model.rules.iter().any(|r| r.body.literals()
            == [
                crate::learn::model::Literal { column: 6, test: Test::Above(0.0) },
                crate::learn::model::Literal { column: 6, test: Test::AtMost(1.0) }
            ]
            || r.body.literals().iter().all(|l| l.column != 6)));
        // The loss falls.
        let (first, last) = (trained.losses[0], trained.losses[29]);
        assert!(last < first, "{first} -> {last}");
    }

    fn train_fn(
        table: &Table,
        train_rows: &[usize],
        validation: &[usize],
        params: &Params,
        seed: u64,
        progress: &mut dyn FnMut(Epoch),
    ) -> Trained {
        train(table, train_rows, validation, params, seed, progress)
    }

    #[test]
    fn same_seed_same_model_and_the_validation_rows_shape_nothing() {
        let table = synthetic(80, 5, 2, |row| row[0] == 1.0 || row[5] >= 2.0);
        let (train_rows, validation) = split(table.len());
        let a = train(&table, &train_rows, &validation, &small(), 7, &mut |_| {});
        let b = train(&table, &train_rows, &[], &small(), 7, &mut |_| {});
        assert_eq!(a, b);
        let c = train(&table, &train_rows, &validation, &small(), 8, &mut |_| {});
        assert_ne!(a.net.theta, c.net.theta);
        // The graph holds the training rows alone: a model from other rows differs.
        let other: Vec<usize> = (0..table.len()).filter(|i| i % 5 != 1).collect();
        let d = train(&table, &other, &validation, &small(), 7, &mut |_| {});
        assert_ne!(a.graph, d.graph);
    }

    /// A hand-checked graph: the sampler's length-3 bodies are the feature paths closing on
    /// `label` (or `None`) and the value paths closing on another feature; the completion's
    /// path counts are the training rows by value and label.
    #[test]
    fn graph_samples_and_label_paths() {
        // Rows: x00, x01, count; labels: positive iff x00.
        let table = Table {
            columns: synthetic(1, 2, 0, |_| false).columns,
            values: vec![1.0, 0.0, 2.0, 1.0, 1.0, 1.0, 0.0, 1.0, 2.0, 0.0, 0.0, f64::NAN, 1.0, 0.0, 3.0],
            labels: vec![true, true, false, false, true],
            ids: (0..5).map(|i| format!("r{i}")).collect(),
        };
        // Row 4 does not train.
        let graph = Graph::new(&table, &[0, 1, 2, 3]);
        assert_eq!(graph.features, vec![0, 1, 2]);
        assert_eq!((graph.base(), graph.relations(), graph.label()), (4, 8, 3));
        assert_eq!(graph.label_paths(0, 1.0), (2, 0));
        assert_eq!(graph.label_paths(0, 0.0), (0, 2));
        assert_eq!(graph.label_paths(1, 1.0), (1, 1));
        assert_eq!(graph.label_paths(2, 2.0), (1, 1));
        assert_eq!(graph.label_paths(2, 3.0), (0, 0), "row 4's count is not in the graph");
        assert_eq!(graph.values_of(2), vec![1.0, 2.0]);
        assert_eq!(graph.value(&table, 3, 2), None);
        let samples = graph.samples(5000, 1.0, &mut Rng::new(0));
        let none = graph.relations();
        for &(body, head, count) in &samples.items {
            assert!(count > 0);
            let [g, inv, last] = body;
            // Every path goes scenario → value → scenario → entity, or starts on a label.
            assert_eq!(inv, graph.inverse(g), "{body:?}");
            if last == graph.label() {
                assert!(head == graph.label() || head == none, "{body:?} -> {head}");
            } else {
                assert!(head == last || head == none, "{body:?} -> {head}");
            }
        }
        // x00 = 1 rows (0, 1) are both positive: the body x00, inv_x00, label closes on label.
        let closes = |body: [usize; 3], head: usize| samples.items.iter().any(|&(b, h, _)| b == body && h == head);
        assert!(closes([0, 4, 3], 3));
        assert!(closes([1, 5, 3], none), "x01 = 1 rows 1 and 2 disagree");
        let drawn = samples.draw(usize::MAX, &mut Rng::new(1));
        assert_eq!(drawn.len() as u64, samples.total());
        assert_eq!(samples.draw(3, &mut Rng::new(1)).len(), 3);
    }

    /// The hand-written gradient of every parameter against central differences in f64, with
    /// dropout on (the masks and the key sample replayed from the same generators), the
    /// unmerged position's copy held at its value (the backward pass detaches it), and more
    /// relations than the correlation pass selects queries (20 > 5·⌈ln 20⌉ = 15), so that both
    /// of its branches are checked.
    #[test]
    fn gradients_match_central_differences() {
        let dims = Dims { relations: 20, dim: 8, heads: 2 };
        let mut rng = Rng::new(3);
        let net = Net::new(dims, &mut rng);
        let bodies: Vec<[usize; 3]> = (0..4).map(|_| [rng.below(20), rng.below(20), rng.below(20)]).collect();
        let heads: Vec<usize> = (0..4).map(|_| rng.below(21)).collect();
        let pass_of = |net: &Net, detached: Option<&net::Pass>| {
            let mut masks = Rng::new(11);
            let mut drop = Dropout { p: 0.1, rng: Some(&mut masks) };
            net.forward_detached(&bodies, &mut Rng::new(5), &mut drop, detached)
        };
        let pass = pass_of(&net, None);
        let loss_of = |net: &Net| (net.loss(&pass_of(net, Some(&pass)), &heads, 0.8), ());
        let grad = net.backward(&pass, &heads, 0.8);
        assert_eq!(grad.len(), net.theta.len());
        let h = 1e-6;
        let mut worst: f64 = 0.0;
        let mut nonzero = 0;
        for (i, &analytic) in grad.iter().enumerate() {
            let (mut plus, mut minus) = (net.clone(), net.clone());
            plus.theta[i] += h;
            minus.theta[i] -= h;
            let numeric = (loss_of(&plus).0 - loss_of(&minus).0) / (2.0 * h);
            let error = (numeric - analytic).abs() / (1e-4 + numeric.abs().max(analytic.abs()));
            worst = worst.max(error);
            nonzero += usize::from(analytic != 0.0);
            assert!(error < 1e-4, "parameter {i}: analytic {analytic} numeric {numeric}");
        }
        // The check is not vacuous: most parameters get a gradient (not `fc`, which only
        // picks the pair, nor ReLU units no sample activates), the unused relations' embeddings
        // through the correlation pass.
        assert!(nonzero > net.theta.len() * 3 / 4, "{nonzero} of {}", net.theta.len());
        assert!(grad[..20 * 8].iter().all(|&g| g != 0.0), "an embedding without gradient");
        assert!(worst < 1e-4);
    }
}
