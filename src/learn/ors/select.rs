//! Choosing among the complexity levels of one run (Eq. 4.3's balance on the validation rows)
//! and joining the β runs' choices into one rule set.

/// The longest rule the aim allows (at most 12 rules of at most 6 conditions): a rule set whose
/// rules average this many conditions has interpretability 0.
pub const LONGEST: usize = 6;

/// Interpretability in [0, 1] of a combination of `rules` rules with `conditions` conditions in
/// all, from its average rule length m = conditions / rules: `1 − (m − 1) / (LONGEST − 1)`,
/// 1 for rules of one condition each (and for no rules), 0 at an average of [`LONGEST`].
///
/// The thesis measures interpretability by the average rule length (§4.3: "simpler rule sets are
/// easier to interpret, which often corresponds to fewer conditions per rule"; Figure 5.2's axis).
/// Counting rules as well (the first definition here, `1 − (rules + conditions) / 84`) made a rule
/// of three conditions buy 4.8 points of validation accuracy, more than one row of a 33-row
/// validation set gives, so the runs chose a single rule; the number of rules is bounded instead
/// by `Params::max_rules`. The `use` default, a rule without conditions, is not counted: it
/// would shorten the average for free.
pub fn interpretability(rules: usize, conditions: usize) -> f64 {
    if rules == 0 {
        return 1.0;
    }
    let mean = conditions as f64 / rules as f64;
    (1.0 - (mean - 1.0) / (LONGEST - 1) as f64).clamp(0.0, 1.0)
}

/// Eq. 4.3: α·accuracy + (1 − α)·interpretability.
pub fn balance(alpha: f64, accuracy: f64, interpretability: f64) -> f64 {
    alpha * accuracy + (1.0 - alpha) * interpretability
}

/// How a level (or a run's chosen level) scores: the balance on validation rows, and the
/// training accuracy that breaks ties.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Score {
    pub balance: f64,
    pub train_accuracy: f64,
}

/// The index of the level of highest balance; among equals the one of higher training accuracy,
/// then the first, that is the simplest, as complexity grows from low to high. `None` for no
/// level. A validation set of a few dozen rows ties often (one row is 3 points at 33 rows); the
/// training rows, three times as many, then say which level fits the task better.
pub fn best_level(scores: &[Score]) -> Option<usize> {
    let mut best: Option<(usize, Score)> = None;
    for (i, &s) in scores.iter().enumerate() {
        let better = best.is_none_or(|(_, top)| {
            s.balance > top.balance || (s.balance == top.balance && s.train_accuracy > top.train_accuracy)
        });
        if better {
            best = Some((i, s));
        }
    }
    best.map(|(i, _)| i)
}

/// The rules (pool indices, ascending) chosen in more than half of the runs; when no rule is,
/// the choice of the run of highest balance (ties as [`best_level`]). `runs` holds each run's
/// chosen rules and their score.
pub fn majority(runs: &[(Vec<usize>, Score)], pool: usize) -> Vec<usize> {
    let mut votes = vec![0usize; pool];
    for (rules, _) in runs {
        for &r in rules {
            if let Some(v) = votes.get_mut(r) {
                *v += 1;
            }
        }
    }
    let chosen: Vec<usize> = (0..pool).filter(|&r| votes.get(r).is_some_and(|&v| 2 * v > runs.len())).collect();
    if !chosen.is_empty() {
        return chosen;
    }
    let scores: Vec<Score> = runs.iter().map(|(_, s)| *s).collect();
    best_level(&scores).and_then(|i| runs.get(i)).map(|(rules, _)| rules.clone()).unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn score(balance: f64, train_accuracy: f64) -> Score {
        Score { balance, train_accuracy }
    }

    #[test]
    fn interpretability_falls_with_the_average_rule_length_and_stays_in_the_unit_interval() {
        assert_eq!(interpretability(0, 0), 1.0);
        assert_eq!(interpretability(1, 1), 1.0);
        assert_eq!(interpretability(12, 12), 1.0);
        assert_eq!(interpretability(2, 4), 0.8);
        assert_eq!(interpretability(1, 6), 0.0);
        assert_eq!(interpretability(3, 30), 0.0);
        // More short rules that are more accurate beat one short rule: the balance does not
        // degenerate to a single rule.
        let four = balance(0.5, 0.97, interpretability(4, 4));
        let one = balance(0.5, 0.94, interpretability(1, 1));
        assert!(four > one, "{four} {one}");
        // A long rule must pay for its length: 0.5 * 0.2 = 0.1 of balance for two more conditions.
        let long = balance(0.5, 0.97, interpretability(1, 3));
        assert!(long < one, "{long} {one}");
    }

    #[test]
    fn the_best_level_breaks_ties_by_training_accuracy_then_simplicity() {
        assert_eq!(best_level(&[score(0.5, 0.9), score(0.7, 0.8), score(0.7, 0.8), score(0.6, 1.0)]), Some(1));
        assert_eq!(best_level(&[score(0.7, 0.8), score(0.7, 0.9), score(0.7, 0.9)]), Some(1));
        assert_eq!(best_level(&[]), None);
    }

    #[test]
    fn the_majority_of_the_runs_and_its_fallback() {
        let runs = vec![(vec![0, 2], score(0.8, 0.9)), (vec![2, 3], score(0.9, 0.9)), (vec![0, 2, 3], score(0.7, 0.9))];
        assert_eq!(majority(&runs, 5), vec![0, 2, 3]);
        let split = vec![(vec![0], score(0.8, 0.9)), (vec![1], score(0.9, 0.8)), (vec![2], score(0.9, 0.85))];
        assert_eq!(majority(&split, 3), vec![2]);
    }
}
