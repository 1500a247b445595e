//! The typed model every learner returns: rules as literals over table columns, a decision
//! mode, and the prediction the emitted `.irs` file must reproduce row by row.

use crate::learn::table::Table;
use crate::syntax::ast::Verdict;

/// A test of one column's value. Thresholds are in the column's own units (metres, a count),
/// the numbers the emitted file prints and the decision compares.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Test {
    /// A binary column is 1 (`init F`).
    Holds,
    /// A binary column is 0 (`not init F`).
    Fails,
    /// `value <= t`; false on NaN (a feature the member lacks).
    AtMost(f64),
    /// `value > t`; false on NaN.
    Above(f64),
}

impl Test {
    pub fn holds(self, value: f64) -> bool {
        match self {
            Test::Holds => value == 1.0,
            Test::Fails => value == 0.0,
            Test::AtMost(t) => value <= t,
            Test::Above(t) => value > t,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Literal {
    /// Index into [`Table::columns`].
    pub column: usize,
    pub test: Test,
}

/// A rule's condition: all of its literals (a conjunction node) or any of them (a disjunction
/// node). An empty `All` always holds, an empty `Any` never does.
#[derive(Clone, Debug, PartialEq)]
pub enum Body {
    All(Vec<Literal>),
    Any(Vec<Literal>),
}

impl Body {
    pub fn holds(&self, row: &[f64]) -> bool {
        let lit = |l: &Literal| row.get(l.column).is_some_and(|&v| l.test.holds(v));
        match self {
            Body::All(literals) => literals.iter().all(lit),
            Body::Any(literals) => literals.iter().any(lit),
        }
    }

    pub fn literals(&self) -> &[Literal] {
        match self {
            Body::All(literals) | Body::Any(literals) => literals,
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct LearnedRule {
    pub body: Body,
    pub verdict: Verdict,
    /// The rule's vote in [`Mode::WeightedVote`] (its sign agrees with `verdict`); unused by
    /// [`Mode::HighestConfidence`].
    pub weight: f64,
    /// The fraction of the training rows the rule matches whose label agrees with its verdict.
    pub confidence: f64,
    /// The number of training rows the rule matches.
    pub support: u64,
}

/// How a model's rules decide together: the rule language's decision modes themselves
/// (`decide by confidence`, `decide by vote bias B`), so a model and its emitted file cannot
/// disagree on what a mode means. `HighestConfidence` is `decide::best_match`'s rule (among
/// equals an `avoid` rule, then the first in model order; no match means avoid);
/// `WeightedVote { bias }` uses iff `bias + Σ weight` over the matching rules, summed in model
/// order, is > 0.
pub use crate::ir::rule::Mode;

#[derive(Clone, Debug, PartialEq)]
pub struct Model {
    /// The learner's name as the provenance clause writes it (`rrl`, `carl`, `ors`).
    pub learner: String,
    pub mode: Mode,
    pub rules: Vec<LearnedRule>,
}

impl Model {
    /// The model's decision on one row: `true` is "use".
    pub fn predict(&self, row: &[f64]) -> bool {
        match self.mode {
            Mode::HighestConfidence => {
                let mut best: Option<&LearnedRule> = None;
                for rule in self.rules.iter().filter(|r| r.body.holds(row)) {
                    let better = best.is_none_or(|b| {
                        rule.confidence > b.confidence
                            || (rule.confidence == b.confidence
                                && rule.verdict == Verdict::Avoid
                                && b.verdict == Verdict::Use)
                    });
                    if better {
                        best = Some(rule);
                    }
                }
                best.is_some_and(|r| r.verdict == Verdict::Use)
            }
            Mode::WeightedVote { bias } => {
                let score = self.rules.iter().filter(|r| r.body.holds(row)).fold(bias, |sum, r| sum + r.weight);
                score > 0.0
            }
        }
    }

    /// Predictions for every row of `table`, in table order.
    pub fn predict_all(&self, table: &Table) -> Vec<bool> {
        (0..table.len()).map(|i| self.predict(table.row(i))).collect()
    }
}

/// How a model's predictions on some rows compare with their labels, "use" the positive class.
/// A ratio whose denominator is 0 (no row, no predicted or no actual "use") is `None`.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Scores {
    pub rows: usize,
    pub accuracy: Option<f64>,
    pub precision: Option<f64>,
    pub recall: Option<f64>,
    pub f1: Option<f64>,
}

impl Model {
    /// The scores of the model's predictions on `rows` (indices into `table`).
    pub fn scores(&self, table: &Table, rows: &[usize]) -> Scores {
        let (mut tp, mut fp, mut fn_, mut right) = (0usize, 0usize, 0usize, 0usize);
        for &row in rows {
            let predicted = self.predict(table.row(row));
            let actual = table.labels.get(row).copied().unwrap_or(false);
            right += usize::from(predicted == actual);
            match (predicted, actual) {
                (true, true) => tp += 1,
                (true, false) => fp += 1,
                (false, true) => fn_ += 1,
                (false, false) => {}
            }
        }
        let ratio = |a: usize, b: usize| (b > 0).then(|| a as f64 / b as f64);
        let precision = ratio(tp, tp + fp);
        let recall = ratio(tp, tp + fn_);
        let f1 = match (precision, recall) {
            (Some(p), Some(r)) if p + r > 0.0 => Some(2.0 * p * r / (p + r)),
            (Some(_), Some(_)) => Some(0.0),
            _ => None,
        };
        Scores { rows: rows.len(), accuracy: ratio(right, rows.len()), precision, recall, f1 }
    }
}
