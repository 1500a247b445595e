//! CARL's rules read out and turned into a model: the confidence of each feature's body
//! `label ← g, inv_g, label`, the knowledge-graph completion that predicts a row's label from
//! them, and the `use`/`avoid` rules naming feature values that decide exactly as it does.
//!
//! A relation-path rule names a feature, not a value: "X has the label of the training
//! scenarios that share its value of g". CARL's completion of `(X, label, ?)` sums, over the
//! rules, the rule's confidence times the number of paths from X to each label entity; X's only
//! first step along `g` is its own value v, so the rule adds `conf_g · (n⁺(g, v) − n⁻(g, v))`
//! to the score of `positive` over `negative`, where n⁺ and n⁻ count the training rows with
//! `g = v` by label. One rule per (feature, value) with that weight, under
//! `decide by vote bias 0`, is therefore the completion itself: the vote sums the same terms in
//! the same order, and "use" is a positive margin (a tie avoids, as when no rule matches).

use crate::learn::carl::graph::Graph;
use crate::learn::carl::net::{Dropout, Net};
use crate::learn::model::{Body, LearnedRule, Literal, Mode, Model, Test};
use crate::learn::table::{ColumnKind, Table};
use crate::random::Rng;
use crate::syntax::ast::Verdict;

/// The confidence CARL's network gives the body `g, inv_g, label` for the head `label`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Confidence {
    /// The feature's relation (an index into [`Graph::features`]).
    pub relation: usize,
    /// Its table column.
    pub column: usize,
    /// The softmax of the body's logits at `label`, in (0, 1).
    pub value: f64,
}

/// The confidences of the feature bodies, in relation order, of the `top_k` best (CARL keeps
/// the top k bodies per head; ties keep the earlier relation). Only these bodies reach a label
/// entity from a scenario outside the graph, so CARL's other bodies of the head `label` never
/// add to a completion and are not scored. Dropout is off; the correlation pass's key sample
/// stays random, as in the reference's evaluation, and is drawn from `rng`.
pub fn confidences(net: &Net, graph: &Graph, top_k: usize, rng: &mut Rng) -> Vec<Confidence> {
    let bodies: Vec<[usize; 3]> = (0..graph.features.len()).map(|g| [g, graph.inverse(g), graph.label()]).collect();
    if bodies.is_empty() {
        return Vec::new();
    }
    let pass = net.forward(&bodies, rng, &mut Dropout { p: 0.0, rng: None });
    let logits = pass.logits();
    let mut all: Vec<Confidence> = graph
        .features
        .iter()
        .enumerate()
        .map(|(relation, &column)| {
            let row = logits.row(relation);
            let top = row.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let sum: f64 = row.iter().map(|l| (l - top).exp()).sum();
            let value = row.get(graph.label()).map_or(0.0, |l| (l - top).exp() / sum);
            Confidence { relation, column, value }
        })
        .collect();
    all.sort_by(|a, b| b.value.total_cmp(&a.value).then(a.relation.cmp(&b.relation)));
    all.truncate(top_k);
    all.sort_by_key(|c| c.relation);
    all
}

/// The completion's margin of `positive` over `negative` for a scenario whose value of each
/// feature `value_of` gives: Σ conf_g · (n⁺ − n⁻), in relation order.
pub fn margin(graph: &Graph, confidences: &[Confidence], value_of: impl Fn(usize) -> Option<f64>) -> f64 {
    confidences.iter().fold(0.0, |sum, c| match value_of(c.relation) {
        Some(v) => {
            let (pos, neg) = graph.label_paths(c.relation, v);
            sum + c.value * (pos as f64 - neg as f64)
        }
        None => sum,
    })
}

/// The literals of `column = value`: a fact holds or fails; a count (a whole number) is above
/// `value − 1` and at most `value`.
fn literals(table: &Table, column: usize, value: f64) -> Vec<Literal> {
    match table.columns.get(column).map(|c| c.kind) {
        Some(ColumnKind::Numeric) => {
            vec![Literal { column, test: Test::Above(value - 1.0) }, Literal { column, test: Test::AtMost(value) }]
        }
        _ => vec![Literal { column, test: if value == 1.0 { Test::Holds } else { Test::Fails } }],
    }
}

/// The model that decides as the completion: per feature in relation order, per training
/// value in increasing order, a rule of weight `conf_g · (n⁺ − n⁻)` (none where that is 0),
/// `use` when it is positive; its confidence and support are those of its value's training
/// rows (the share with the majority label, their number).
pub fn model(graph: &Graph, confidences: &[Confidence], table: &Table) -> Model {
    let mut rules = Vec::new();
    for c in confidences {
        for v in graph.values_of(c.relation) {
            let (pos, neg) = graph.label_paths(c.relation, v);
            let weight = c.value * (pos as f64 - neg as f64);
            if weight == 0.0 {
                continue;
            }
            let support = pos + neg;
            rules.push(LearnedRule {
                body: Body::All(literals(table, c.column, v)),
                verdict: if weight > 0.0 { Verdict::Use } else { Verdict::Avoid },
                weight,
                confidence: pos.max(neg) as f64 / support.max(1) as f64,
                support,
            });
        }
    }
    Model { learner: "carl".to_string(), mode: Mode::WeightedVote { bias: 0.0 }, rules }
}
