//! ORS, Optimized Rule Synthesis (thesis §4.3, Algorithm 1): the best combination of the pool's
//! rules (RRL's and CARL's), grown from one rule up and chosen on validation rows by Eq. 4.3's
//! balance of accuracy and interpretability, over β random splits joined by majority.
//!
//! ```text
//!  train rows ─► pool (learners, cap) ─► rules in decision order
//!  train ∪ validation ─► β splits ─► per split: best of 1, 2, … rules (search) ─► level by balance (select)
//!                                            └► rules chosen in most runs ─► Model (decide by confidence)
//! ```
//!
//! A combination decides per row as the rule language's `decide by confidence` does, so the
//! emitted file reproduces every prediction. A rule's Eq. 4.1 confidence on a row is the
//! fraction of its conditions that hold; the rules of a combination that hold fully (Eq. 4.1
//! confidence 1) decide, the one of highest training confidence first (an `avoid` rule before a
//! `use` rule, then pool order: decision order); a row no rule fully matches takes the
//! combination's default, the label of most such training rows. No label is read before a
//! prediction, a negated condition means the feature is false (`Test::Fails`), and every row is
//! predicted by itself. The design and where it departs from the reference is in
//! docs/dev/learning.md.

pub mod search;
pub mod select;

use crate::learn::model::{Body, LearnedRule, Mode, Model};
use crate::learn::pool::{self, Candidate, Learner, Pool};
use crate::learn::split::{self, Fractions};
use crate::learn::table::Table;
use crate::random::Rng;
use crate::syntax::ast::Verdict;
use search::{Bits, Problem};

/// ORS's parameters. The default: β = 10 splits, a pool of 24 rules, α = 0.5, at most 12 rules.
#[derive(Clone, Debug, PartialEq)]
pub struct Params {
    /// The number of random splits (Algorithm 1's β).
    pub beta: usize,
    /// The pool's cap (see [`pool::pool`]).
    pub cap: usize,
    /// Eq. 4.3's α.
    pub alpha: f64,
    /// The largest combination tried.
    pub max_rules: usize,
}

impl Default for Params {
    fn default() -> Params {
        Params { beta: 10, cap: 24, alpha: 0.5, max_rules: 12 }
    }
}

/// One complexity level of a run: the best combination of that many rules on the run's
/// training rows, and how it does on its validation rows.
#[derive(Clone, Debug, PartialEq)]
pub struct Level {
    /// Indices into [`Trained::pool`], ascending (decision order).
    pub rules: Vec<usize>,
    pub default_use: bool,
    pub conditions: usize,
    pub train_accuracy: f64,
    /// On the run's validation rows; the training accuracy stands in when it has none.
    pub validation_accuracy: f64,
    pub interpretability: f64,
    pub balance: f64,
}

impl Level {
    pub fn score(&self) -> select::Score {
        select::Score { balance: self.balance, train_accuracy: self.train_accuracy }
    }
}

/// One of the β runs.
#[derive(Clone, Debug, PartialEq)]
pub struct Run {
    pub seed: u64,
    pub train: Vec<usize>,
    pub validation: Vec<usize>,
    /// Levels of 1, 2, … rules; a size with no combination of useful rules is left out.
    pub levels: Vec<Level>,
    /// The index into `levels` of the chosen level; `None` when the pool is empty.
    pub chosen: Option<usize>,
    /// The combinations whose decisions the search computed in this run.
    pub examined: u64,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Trained {
    /// The joined rule set; `decide by confidence`. `model.predict` is [`predict`] of
    /// `rules` and `default_use` on every row.
    pub model: Model,
    /// The pool's rules in decision order.
    pub pool: Vec<Candidate>,
    /// The conjunctions the learners offered before the cap.
    pub offered: usize,
    pub runs: Vec<Run>,
    /// The joined rules: indices into `pool`, ascending.
    pub rules: Vec<usize>,
    pub default_use: bool,
    /// All runs' examined combinations, against 2^|pool| per run.
    pub examined: u64,
}

impl Trained {
    /// The number of combinations of the pool (2^|pool|), which an exhaustive search would
    /// examine in each run.
    pub fn space(&self) -> f64 {
        2f64.powi(i32::try_from(self.pool.len()).unwrap_or(i32::MAX))
    }
}

/// The decision-order position of a rule: higher training confidence first, then `avoid`
/// before `use` (the decision's tie rule), then the pool's own order (a stable sort).
fn decision_order(mut rules: Vec<Candidate>) -> Vec<Candidate> {
    rules.sort_by(|a, b| {
        b.confidence.total_cmp(&a.confidence).then((a.verdict == Verdict::Use).cmp(&(b.verdict == Verdict::Use)))
    });
    rules
}

/// A combination's decision on a row: the first rule (in decision order) that holds, else the
/// default.
pub fn predict(pool: &[Candidate], rules: &[usize], default_use: bool, row: &[f64]) -> bool {
    rules.iter().filter_map(|&r| pool.get(r)).find(|c| c.holds(row)).map_or(default_use, |c| c.verdict == Verdict::Use)
}

fn accuracy(table: &Table, pool: &[Candidate], rules: &[usize], default_use: bool, rows: &[usize]) -> Option<f64> {
    let right = rows
        .iter()
        .filter(|&&r| table.labels.get(r).copied() == Some(predict(pool, rules, default_use, table.row(r))))
        .count();
    (!rows.is_empty()).then(|| right as f64 / rows.len() as f64)
}

/// Trains ORS on `table`: the pool on the `train` rows with `learners`, the combination on β
/// splits of `train ∪ validation`. Deterministic: the same arguments give the same model.
/// `progress` is called after each run with (runs done, β).
pub fn train(
    table: &Table,
    train: &[usize],
    validation: &[usize],
    params: &Params,
    seed: u64,
    learners: &[Learner],
    progress: &mut dyn FnMut(usize, usize),
) -> Trained {
    let pool = pool::pool(table, train, seed, learners, params.cap);
    combine(table, pool, train, validation, params, seed, progress)
}

/// ORS after its pool: the β runs and the joined model over a given pool (learnt on `train`).
pub fn combine(
    table: &Table,
    pool: Pool,
    train: &[usize],
    validation: &[usize],
    params: &Params,
    seed: u64,
    progress: &mut dyn FnMut(usize, usize),
) -> Trained {
    let Pool { rules, offered } = pool;
    let pool = decision_order(rules);
    let mut given: Vec<usize> = train.iter().chain(validation).copied().collect();
    given.sort_unstable();
    given.dedup();
    let total = train.len() + validation.len();
    let fractions = Fractions {
        train: train.len() as f64 / total.max(1) as f64,
        validation: validation.len() as f64 / total.max(1) as f64,
    };
    let mut seeds = Rng::new(seed ^ 0x4f52_5300);
    let mut runs = Vec::with_capacity(params.beta);
    for b in 0..params.beta {
        let run_seed = seeds.next_u64();
        let split = split::stratified(&table.labels, &given, fractions, run_seed);
        runs.push(run(table, &pool, split.train, split.validation, params, run_seed));
        progress(b + 1, params.beta);
    }
    let choices: Vec<(Vec<usize>, select::Score)> = runs
        .iter()
        .filter_map(|r| r.chosen.and_then(|c| r.levels.get(c)).map(|l| (l.rules.clone(), l.score())))
        .collect();
    let rules = select::majority(&choices, pool.len());
    // The default of the joined rules: the label of most training rows they leave undecided.
    let undecided: Vec<usize> = train
        .iter()
        .copied()
        .filter(|&r| !rules.iter().filter_map(|&i| pool.get(i)).any(|c| c.holds(table.row(r))))
        .collect();
    let used = undecided.iter().filter(|&&r| table.labels.get(r).copied() == Some(true)).count();
    let default_use = 2 * used > undecided.len();
    let examined = runs.iter().map(|r| r.examined).sum();
    let model = model(&pool, &rules, default_use, used, undecided.len());
    Trained { model, pool, offered, runs, rules, default_use, examined }
}

/// One run: levels of 1 to `max_rules` rules on its training rows, the level of best balance on
/// its validation rows. Growing stops at a level that gets every training row right: a larger
/// one cannot do better there.
fn run(
    table: &Table,
    pool: &[Candidate],
    train: Vec<usize>,
    validation: Vec<usize>,
    params: &Params,
    seed: u64,
) -> Run {
    let rows = train.len();
    let problem = Problem {
        masks: pool
            .iter()
            .map(|c| Bits::from_fn(rows, |i| train.get(i).is_some_and(|&r| c.holds(table.row(r)))))
            .collect(),
        uses: pool.iter().map(|c| c.verdict == Verdict::Use).collect(),
        conditions: pool.iter().map(|c| c.literals.len()).collect(),
        positive: Bits::from_fn(rows, |i| train.get(i).and_then(|&r| table.labels.get(r)).copied() == Some(true)),
        all: Bits::from_fn(rows, |_| true),
    };
    let mut examined = 0;
    let mut levels = Vec::new();
    for size in 1..=params.max_rules.min(pool.len()) {
        let Some(found) = search::best_of_size(&problem, size, &mut examined) else { continue };
        let train_accuracy = found.correct as f64 / rows.max(1) as f64;
        let validation_accuracy =
            accuracy(table, pool, &found.rules, found.default_use, &validation).unwrap_or(train_accuracy);
        let interpretability = select::interpretability(found.rules.len(), found.conditions);
        levels.push(Level {
            balance: select::balance(params.alpha, validation_accuracy, interpretability),
            rules: found.rules,
            default_use: found.default_use,
            conditions: found.conditions,
            train_accuracy,
            validation_accuracy,
            interpretability,
        });
        if found.correct == rows {
            break;
        }
    }
    let scores: Vec<select::Score> = levels.iter().map(Level::score).collect();
    Run { seed, train, validation, chosen: select::best_level(&scores), levels, examined }
}

/// The joined rules as a model: each rule with its training confidence and support, in
/// decision order, and a `use` default as a last rule that always holds, whose confidence is
/// at most every other rule's so that it decides only rows no other rule matches.
fn model(pool: &[Candidate], rules: &[usize], default_use: bool, used: usize, undecided: usize) -> Model {
    let mut learnt: Vec<LearnedRule> = rules
        .iter()
        .filter_map(|&r| pool.get(r))
        .map(|c| LearnedRule {
            body: Body::All(c.literals.clone()),
            verdict: c.verdict,
            weight: 0.0,
            confidence: c.confidence,
            support: c.support,
        })
        .collect();
    if default_use {
        let own = used as f64 / undecided.max(1) as f64;
        let lowest = learnt.iter().map(|r| r.confidence).fold(own, f64::min);
        learnt.push(LearnedRule {
            body: Body::All(Vec::new()),
            verdict: Verdict::Use,
            weight: 0.0,
            confidence: lowest,
            support: undecided as u64,
        });
    }
    Model { learner: "ors".to_string(), mode: Mode::HighestConfidence, rules: learnt }
}

#[cfg(test)]
mod tests;
