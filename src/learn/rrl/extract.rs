//! From a trained network to the typed model: the deployed read-out (dead nodes dropped,
//! always-active ones folded into the bias, weights on an exact grid), and its rules (selected
//! literals with bounds merged, duplicates summed, sorted by |weight|).
//!
//! The model must decide as the network does on every row, not only on most. Two things make
//! that exact rather than approximately true:
//!
//! - **Pruning is part of the network.** RRL drops nodes that fire on no training row and folds
//!   those that fire on all of them into the bias when it prints rules; on other rows such a
//!   node may fire or not, so the printed model and the network could disagree there. Here the
//!   network itself is deployed pruned ([`Deployed`]), and its own predictions, its validation
//!   accuracy and the model all come from that one deployed form.
//! - **Weights on a grid.** The two-class read-out `argmax(b_use + Σ w_use, b_avoid + Σ w_avoid)`
//!   becomes one score `b + Σ w` with `w = w_use − w_avoid`, deciding use iff the score is > 0
//!   (a tie is avoid, as in [`crate::learn::model::Mode::WeightedVote`]). The temperature
//!   divides both logits by the same positive number, so it does not change the decision. The
//!   weights and the bias are rounded to a multiple of a power of two `q` small enough to keep
//!   50 significant bits but large enough that every partial sum is an exact multiple of `q`:
//!   the sum is then the same whatever the order, so folding a node into the bias, summing
//!   duplicates and sorting rules cannot change a single decision.

use crate::learn::model::{Body, LearnedRule, Literal, Mode, Model, Test};
use crate::learn::rrl::encode::Encoding;
use crate::learn::rrl::net::{self, Mat};
use crate::learn::rrl::optim::Net;
use crate::learn::table::Table;
use crate::syntax::ast::Verdict;

/// The deployed read-out: a weight per logical node (conjunctions first; 0 for a dropped or
/// folded node) and the bias, every one a multiple of the same power of two.
#[derive(Clone, Debug, PartialEq)]
pub struct Deployed {
    pub weights: Vec<f64>,
    pub bias: f64,
}

/// Significant bits a weight keeps; partial sums then need at most 52 of f64's 53.
const GRID_BITS: i32 = 50;

/// The deployed form of `net`, pruned on `hidden`, its discrete logical layer's outputs on the
/// training rows ([`Net::hidden`]).
pub fn deploy(net: &Net, hidden: &Mat) -> Deployed {
    let r = &net.readout;
    let raw: Vec<f64> = (0..r.w.rows).map(|i| score_weight(r.w.row(i))).collect();
    let raw_bias = r.b.get(1).zip(r.b.first()).map_or(0.0, |(u, a)| u - a);
    let total = raw.iter().fold(raw_bias.abs(), |s, w| s + w.abs());
    let q = grid(total);
    let on_grid = |v: f64| (v / q).round() * q;
    let mut fired = vec![0usize; hidden.cols];
    for row in 0..hidden.rows {
        for (count, &h) in fired.iter_mut().zip(hidden.row(row)) {
            if h == 1.0 {
                *count += 1;
            }
        }
    }
    let mut bias = on_grid(raw_bias);
    let mut weights = Vec::with_capacity(raw.len());
    for (&w, &count) in raw.iter().zip(&fired) {
        let w = on_grid(w);
        if count == 0 {
            weights.push(0.0);
        } else if count == hidden.rows {
            bias += w;
            weights.push(0.0);
        } else {
            weights.push(w);
        }
    }
    Deployed { weights, bias }
}

/// A class-use-minus-class-avoid weight from a read-out row `[avoid, use]`.
fn score_weight(row: &[f64]) -> f64 {
    row.get(1).zip(row.first()).map_or(0.0, |(u, a)| u - a)
}

/// The grid step for weights whose absolute values sum to `total`: `2^(⌈log2 total⌉ − 50)`.
fn grid(total: f64) -> f64 {
    if !(total.is_finite() && total > 0.0) {
        return 1.0;
    }
    let exponent = total.log2().ceil().clamp(-900.0, 900.0) as i32;
    2f64.powi(exponent - GRID_BITS)
}

/// The deployed network's decisions from its discrete logical layer's outputs `hidden`
/// ([`Net::hidden`] of rows of bits): use iff `bias + Σ weight·output > 0`.
pub fn predict(deployed: &Deployed, hidden: &Mat) -> Vec<bool> {
    (0..hidden.rows)
        .map(|r| hidden.row(r).iter().zip(&deployed.weights).fold(deployed.bias, |s, (h, w)| s + h * w) > 0.0)
        .collect()
}

/// The model of a deployed network: a rule per live node, in weighted-vote mode.
pub fn model(net: &Net, deployed: &Deployed, encoding: &Encoding, table: &Table, train: &[usize]) -> Model {
    let n = net.conj.cols;
    let mut rules: Vec<(Body, f64)> = Vec::new();
    for (i, &weight) in deployed.weights.iter().enumerate() {
        if weight == 0.0 {
            continue;
        }
        let (w, node, all) = if i < n { (&net.conj, i, true) } else { (&net.disj, i - n, false) };
        let literals: Vec<Literal> = encoding
            .literals
            .iter()
            .enumerate()
            .filter(|&(j, _)| w.row(j).get(node).is_some_and(|&v| net::selected(v)))
            .map(|(_, &l)| l)
            .collect();
        let literals = merge_bounds(literals, all);
        let body = if all { Body::All(literals) } else { Body::Any(literals) };
        // Identical nodes (the same kind and literals once bounds are merged) are one rule whose
        // weight is their sum; the sum is exact on the grid.
        match rules.iter_mut().find(|(b, _)| *b == body) {
            Some((_, sum)) => *sum += weight,
            None => rules.push((body, weight)),
        }
    }
    rules.retain(|&(_, w)| w != 0.0);
    // Stable: equal magnitudes keep node order (conjunctions first).
    rules.sort_by(|a, b| b.1.abs().total_cmp(&a.1.abs()));
    let rules = rules
        .into_iter()
        .map(|(body, weight)| {
            let verdict = if weight > 0.0 { Verdict::Use } else { Verdict::Avoid };
            let (mut support, mut agree) = (0u64, 0u64);
            for &r in train {
                if body.holds(table.row(r)) {
                    support += 1;
                    if table.labels.get(r).is_some_and(|&l| l == (verdict == Verdict::Use)) {
                        agree += 1;
                    }
                }
            }
            let confidence = if support == 0 { 0.0 } else { agree as f64 / support as f64 };
            LearnedRule { body, verdict, weight, confidence, support }
        })
        .collect();
    Model { learner: "rrl".to_string(), mode: Mode::WeightedVote { bias: deployed.bias }, rules }
}

/// Keeps the tightest bound per column and direction: in a conjunction the largest `>` and the
/// smallest `<=`, in a disjunction the smallest `>` and the largest `<=`. Both forms are false on
/// NaN, so the merged literal holds on exactly the rows the merged ones did. Literal order
/// (the encoding's) is kept; a merged bound stays where its first literal was.
pub fn merge_bounds(literals: Vec<Literal>, conjunction: bool) -> Vec<Literal> {
    let mut out: Vec<Literal> = Vec::with_capacity(literals.len());
    for lit in literals {
        let same = out.iter_mut().find(|o| {
            o.column == lit.column
                && matches!((o.test, lit.test), (Test::AtMost(_), Test::AtMost(_)) | (Test::Above(_), Test::Above(_)))
        });
        match (same, lit.test) {
            (Some(o), Test::AtMost(t)) => {
                if let Test::AtMost(s) = o.test {
                    o.test = Test::AtMost(if conjunction { s.min(t) } else { s.max(t) });
                }
            }
            (Some(o), Test::Above(t)) => {
                if let Test::Above(s) = o.test {
                    o.test = Test::Above(if conjunction { s.max(t) } else { s.min(t) });
                }
            }
            _ => out.push(lit),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cpg::features::FeatureKey;
    use crate::learn::rrl::net::Readout;
    use crate::learn::table::{Column, ColumnKind};

    /// A hand-built network over 4 literals and 4 training rows with every case of extraction:
    /// bounds to merge, two nodes that merge into one rule, an always-active node (folded), a
    /// node that never fires (dropped however large its weight), a zero-weight node.
    #[test]
    fn extraction_of_a_hand_built_network() {
        let table = Table {
            columns: vec![
                Column { key: FeatureKey::from_name("init on(a, b)").unwrap(), kind: ColumnKind::Binary },
                Column { key: FeatureKey::from_name("distance(a, b)").unwrap(), kind: ColumnKind::Numeric },
            ],
            values: vec![1.0, 0.5, 1.0, 1.5, 0.0, 2.5, 0.0, 3.5],
            labels: vec![true, false, false, false],
            ids: (0..4).map(|i| format!("r{i}")).collect(),
        };
        let encoding = Encoding {
            literals: vec![
                lit(0, Test::Holds),
                lit(1, Test::AtMost(1.0)),
                lit(1, Test::AtMost(2.0)),
                lit(1, Test::Above(3.0)),
            ],
        };
        let (on, off) = (0.9, 0.1);
        let net = Net {
            // conj0 selects literals 0, 1, 2; conj1 0, 1; conj2 none.
            conj: Mat { rows: 4, cols: 3, data: vec![on, on, off, on, on, off, on, off, off, off, off, off] },
            // disj0 selects literal 3; disj1 none; disj2 literals 1, 2.
            disj: Mat { rows: 4, cols: 3, data: vec![off, off, off, off, off, on, off, off, on, on, off, off] },
            readout: Readout {
                w: Mat {
                    rows: 6,
                    cols: 2,
                    data: vec![0.25, 0.5, 0.125, 0.25, 0.125, 0.0, 0.5, 0.0, 0.0, 1.0, 0.25, 0.25],
                },
                b: [0.125, 0.375],
                log_t: 0.001f64.ln(),
            },
        };
        let train = [0, 1, 2, 3];
        let bits = Mat { rows: 4, cols: 4, data: (0..4).flat_map(|r| encoding.bits(table.row(r))).collect() };
        let hidden = net.hidden(&bits);
        let deployed = deploy(&net, &hidden);
        assert_eq!(deployed, Deployed { weights: vec![0.25, 0.125, 0.0, -0.5, 0.0, 0.0], bias: 0.125 });
        let model = model(&net, &deployed, &encoding, &table, &train);
        assert_eq!(model.mode, Mode::WeightedVote { bias: 0.125 });
        assert_eq!(
            model.rules,
            vec![
                LearnedRule {
                    body: Body::Any(vec![lit(1, Test::Above(3.0))]),
                    verdict: Verdict::Avoid,
                    weight: -0.5,
                    confidence: 1.0,
                    support: 1,
                },
                LearnedRule {
                    body: Body::All(vec![lit(0, Test::Holds), lit(1, Test::AtMost(1.0))]),
                    verdict: Verdict::Use,
                    weight: 0.375,
                    confidence: 1.0,
                    support: 1,
                },
            ]
        );
        let network = predict(&deployed, &hidden);
        assert_eq!(network, vec![true, true, true, false]);
        assert_eq!(model.predict_all(&table), network);
    }

    fn lit(column: usize, test: Test) -> Literal {
        Literal { column, test }
    }

    #[test]
    fn bounds_merge_to_the_tightest_per_column_and_direction() {
        let literals = vec![
            lit(0, Test::Holds),
            lit(1, Test::AtMost(1.0)),
            lit(1, Test::AtMost(3.0)),
            lit(1, Test::Above(0.5)),
            lit(1, Test::Above(0.7)),
            lit(2, Test::AtMost(2.0)),
        ];
        assert_eq!(
            merge_bounds(literals.clone(), true),
            vec![lit(0, Test::Holds), lit(1, Test::AtMost(1.0)), lit(1, Test::Above(0.7)), lit(2, Test::AtMost(2.0))]
        );
        assert_eq!(
            merge_bounds(literals, false),
            vec![lit(0, Test::Holds), lit(1, Test::AtMost(3.0)), lit(1, Test::Above(0.5)), lit(2, Test::AtMost(2.0))]
        );
    }

    #[test]
    fn grid_keeps_sums_exact_in_any_order() {
        let weights = [0.1, 0.2, 0.3, -0.6000000000000001, 1e-9, 7.25];
        let q = grid(weights.iter().map(|w: &f64| w.abs()).sum());
        let on: Vec<f64> = weights.iter().map(|w| (w / q).round() * q).collect();
        let forward = on.iter().fold(0.0, |s, w| s + w);
        let backward = on.iter().rev().fold(0.0, |s, w| s + w);
        assert_eq!(forward.to_bits(), backward.to_bits());
        // Plain f64 sums of these weights depend on the order; on the grid they do not.
        assert_ne!((0.1f64 + 0.2) + 0.3, 0.1 + (0.2 + 0.3));
        assert!(on.iter().zip(&weights).all(|(a, b)| (a - b).abs() <= q));
    }
}
