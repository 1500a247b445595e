//! The rule pool ORS combines: the rules of the pool's learners (RRL, CARL), each learnt on the
//! training rows only, made flat conjunctions, measured on the training rows and capped.
//!
//! ```text
//!  table, train rows ─► each learner (rrl, carl, …) ─► models ─► conjunctions ─► measured ─► capped pool
//! ```
//!
//! No validation or test row is passed to a learner (RRL then keeps its last epoch) or read
//! when a rule is measured: the pool depends on the training rows alone, so the validation
//! rows ORS chooses its combination on are rows no pool rule was fitted to.

use std::collections::BTreeSet;

use crate::learn::model::{Body, Literal, Model, Test};
use crate::learn::table::Table;
use crate::syntax::ast::Verdict;

/// A learner of the pool: its name, as the provenance clause writes it, and how it learns a
/// model from the training rows (indices into the table) with a seed.
pub struct Learner {
    pub name: &'static str,
    pub learn: fn(&Table, &[usize], u64) -> Model,
}

fn rrl(table: &Table, train: &[usize], seed: u64) -> Model {
    let params = crate::learn::rrl::Params::default();
    crate::learn::rrl::train(table, train, &[], &params, seed, &mut |_| {}).model
}

fn carl(table: &Table, train: &[usize], seed: u64) -> Model {
    let params = crate::learn::carl::Params::default();
    crate::learn::carl::train(table, train, &[], &params, seed, &mut |_| {}).model
}

/// The pool's learners, in the order the cap takes their rules in turn.
pub static LEARNERS: &[Learner] = &[Learner { name: "rrl", learn: rrl }, Learner { name: "carl", learn: carl }];

/// A rule of the pool: a conjunction of literals with a verdict, measured on the training rows.
#[derive(Clone, Debug, PartialEq)]
pub struct Candidate {
    /// Distinct literals, bounds on one column merged (see [`conjunction`]); never empty.
    pub literals: Vec<Literal>,
    pub verdict: Verdict,
    /// The fraction of the training rows the rule matches whose label is its verdict.
    pub confidence: f64,
    /// The number of training rows it matches.
    pub support: u64,
    /// The learner that wrote it.
    pub learner: &'static str,
}

impl Candidate {
    pub fn holds(&self, row: &[f64]) -> bool {
        self.literals.iter().all(|l| row.get(l.column).is_some_and(|&v| l.test.holds(v)))
    }

    /// Right minus wrong among the training rows it matches: what the rule alone adds to an
    /// accuracy whose rows it would otherwise get wrong.
    fn gain(&self) -> f64 {
        self.support as f64 * (2.0 * self.confidence - 1.0)
    }
}

/// The pool and what went into it.
#[derive(Clone, Debug, PartialEq)]
pub struct Pool {
    /// The capped pool, in the order the cap picked it.
    pub rules: Vec<Candidate>,
    /// Distinct conjunctions with a confidence above 0.5 the learners gave, before the cap.
    pub offered: usize,
}

/// A body as flat conjunctions with the same truth on every row: a conjunction is itself (its
/// literals made distinct, bounds merged), a disjunction is one conjunction per literal (a row
/// matches some of them exactly when it matches the disjunction). `None` for a conjunction no
/// row can satisfy.
pub fn conjunctions(body: &Body) -> Vec<Vec<Literal>> {
    match body {
        Body::All(literals) => conjunction(literals).into_iter().collect(),
        Body::Any(literals) => literals.iter().filter_map(|l| conjunction(std::slice::from_ref(l))).collect(),
    }
}

/// The literals of a conjunction made distinct, with one `<=` (the smallest) and one `>` (the
/// largest) per column, in column order; `None` when it cannot hold (a fact both held and not,
/// `v > a and v <= b` with `b <= a`, an empty body).
fn conjunction(literals: &[Literal]) -> Option<Vec<Literal>> {
    let mut out: Vec<Literal> = Vec::new();
    for l in literals {
        let merged = out
            .iter_mut()
            .find(|o| o.column == l.column && std::mem::discriminant(&o.test) == std::mem::discriminant(&l.test));
        match (merged, l.test) {
            (Some(o), Test::AtMost(t)) => o.test = Test::AtMost(t.min(o.bound())),
            (Some(o), Test::Above(t)) => o.test = Test::Above(t.max(o.bound())),
            (Some(_), _) => {}
            (None, _) => out.push(*l),
        }
    }
    out.sort_by(|a, b| a.column.cmp(&b.column).then(rank(a.test).cmp(&rank(b.test))));
    let contradicts = out.windows(2).any(|w| match w {
        [a, b] if a.column == b.column => match (a.test, b.test) {
            (Test::Holds, Test::Fails) => true,
            (Test::AtMost(high), Test::Above(low)) => high <= low,
            _ => false,
        },
        _ => false,
    });
    (!out.is_empty() && !contradicts).then_some(out)
}

fn rank(test: Test) -> u8 {
    match test {
        Test::Holds => 0,
        Test::Fails => 1,
        Test::AtMost(_) => 2,
        Test::Above(_) => 3,
    }
}

trait Bound {
    fn bound(&self) -> f64;
}

impl Bound for Literal {
    fn bound(&self) -> f64 {
        match self.test {
            Test::AtMost(t) | Test::Above(t) => t,
            Test::Holds | Test::Fails => f64::NAN,
        }
    }
}

/// The candidate of a conjunction with a verdict, measured on the training rows.
pub fn measure(
    table: &Table,
    train: &[usize],
    literals: Vec<Literal>,
    verdict: Verdict,
    learner: &'static str,
) -> Candidate {
    let mut candidate = Candidate { literals, verdict, confidence: 0.0, support: 0, learner };
    let matched: Vec<usize> = train.iter().copied().filter(|&r| candidate.holds(table.row(r))).collect();
    let agree = matched.iter().filter(|&&r| table.labels.get(r).copied() == Some(verdict == Verdict::Use)).count();
    candidate.support = matched.len() as u64;
    candidate.confidence = if matched.is_empty() { 0.0 } else { agree as f64 / matched.len() as f64 };
    candidate
}

/// The pool of the given learners' rules on the training rows, capped at `cap` rules.
///
/// Every model rule becomes its conjunctions (a disjunction one per literal), each measured on
/// the training rows; a conjunction whose confidence is 0.5 or less (it is wrong as often as
/// right where it matches) or that repeats an earlier one with the same verdict is left out.
/// The cap gives each verdict half of it (the other verdict's unused half when one has fewer).
/// Within a verdict the learners take turns, each picking its rule of highest marginal gain:
/// right minus wrong among the training rows no rule picked for that verdict matches yet (the
/// first among equals in the learner's order by standalone gain, then fewer literals). A
/// learner whose best marginal gain is 0 or less passes; when all pass, the rest of the quota
/// is filled by standalone gain, the learners in turn. Marginal gain keeps the pool from being
/// many copies of one rule (the bundled data has many near-identical distances); both verdicts
/// are offered so that a combination can state either, and every learner so that no one
/// learner's rules crowd out another's.
pub fn pool(table: &Table, train: &[usize], seed: u64, learners: &[Learner], cap: usize) -> Pool {
    let mut seen: BTreeSet<String> = BTreeSet::new();
    // Per learner, per verdict (avoid, use): its candidates, best first.
    let mut lists: Vec<[Vec<Candidate>; 2]> = Vec::new();
    for learner in learners {
        let model = (learner.learn)(table, train, seed);
        let mut mine: [Vec<Candidate>; 2] = [Vec::new(), Vec::new()];
        for rule in &model.rules {
            for literals in conjunctions(&rule.body) {
                let key = format!("{:?} {:?}", rule.verdict, literals);
                if seen.contains(&key) {
                    continue;
                }
                let candidate = measure(table, train, literals, rule.verdict, learner.name);
                if candidate.confidence > 0.5 {
                    seen.insert(key);
                    if let Some(list) = mine.get_mut(usize::from(rule.verdict == Verdict::Use)) {
                        list.push(candidate);
                    }
                }
            }
        }
        for list in &mut mine {
            // Stable: among equals the learner's own order stays.
            list.sort_by(|a, b| b.gain().total_cmp(&a.gain()).then(a.literals.len().cmp(&b.literals.len())));
        }
        lists.push(mine);
    }
    let offered = lists.iter().map(|l| l[0].len() + l[1].len()).sum();
    let available = |v: usize| lists.iter().map(|l| l.get(v).map_or(0, Vec::len)).sum::<usize>();
    let avoid = (cap / 2).min(available(0));
    let use_ = cap.saturating_sub(avoid).min(available(1));
    let quota = [cap.saturating_sub(use_).min(available(0)), use_];
    let mut rules = Vec::new();
    for (v, &wanted) in quota.iter().enumerate() {
        let mut left: Vec<Vec<Candidate>> = lists.iter().map(|l| l.get(v).cloned().unwrap_or_default()).collect();
        let mut picked: Vec<Candidate> = Vec::new();
        // The training rows the picked rules of this verdict match.
        let mut covered = vec![false; table.len()];
        let mut stalled = false;
        while picked.len() < wanted && !stalled {
            stalled = true;
            for list in &mut left {
                if picked.len() >= wanted {
                    break;
                }
                let marginal = |c: &Candidate| -> i64 {
                    train
                        .iter()
                        .filter(|&&r| !covered.get(r).copied().unwrap_or(true) && c.holds(table.row(r)))
                        .map(|&r| if table.labels.get(r).copied() == Some(v == 1) { 1 } else { -1 })
                        .sum()
                };
                // The first of the best: the list is in standalone order.
                let best = list.iter().enumerate().map(|(i, c)| (i, marginal(c))).fold(
                    None,
                    |best: Option<(usize, i64)>, (i, g)| {
                        if best.is_none_or(|(_, top)| g > top) {
                            Some((i, g))
                        } else {
                            best
                        }
                    },
                );
                if let Some((i, _)) = best.filter(|&(_, g)| g > 0) {
                    let c = list.remove(i);
                    for &r in train {
                        if c.holds(table.row(r)) {
                            if let Some(slot) = covered.get_mut(r) {
                                *slot = true;
                            }
                        }
                    }
                    picked.push(c);
                    stalled = false;
                }
            }
        }
        // What no rule adds to: the rest by standalone gain, the learners in turn.
        let mut depth = 0;
        while picked.len() < wanted && left.iter().any(|l| l.len() > depth) {
            for list in &left {
                if let Some(c) = list.get(depth).filter(|_| picked.len() < wanted) {
                    picked.push(c.clone());
                }
            }
            depth += 1;
        }
        rules.extend(picked);
    }
    Pool { rules, offered }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lit(column: usize, test: Test) -> Literal {
        Literal { column, test }
    }

    #[test]
    fn bodies_become_flat_satisfiable_conjunctions() {
        let all = Body::All(vec![
            lit(2, Test::AtMost(3.0)),
            lit(0, Test::Holds),
            lit(2, Test::AtMost(1.0)),
            lit(0, Test::Holds),
        ]);
        assert_eq!(conjunctions(&all), vec![vec![lit(0, Test::Holds), lit(2, Test::AtMost(1.0))]]);
        let contradiction = Body::All(vec![lit(1, Test::Holds), lit(1, Test::Fails)]);
        assert!(conjunctions(&contradiction).is_empty());
        let empty_range = Body::All(vec![lit(1, Test::Above(2.0)), lit(1, Test::AtMost(2.0))]);
        assert!(conjunctions(&empty_range).is_empty());
        let any = Body::Any(vec![lit(3, Test::Fails), lit(1, Test::Above(0.5))]);
        assert_eq!(conjunctions(&any), vec![vec![lit(3, Test::Fails)], vec![lit(1, Test::Above(0.5))]]);
    }
}
