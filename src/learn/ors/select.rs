//! Choosing among the complexity levels of one run (Eq. 4.3's balance on the validation rows)
//! and joining the β runs' choices into one rule set.

/// Interpretability in [0, 1] of a combination of `rules` rules with `conditions` conditions in
/// all: `1 − (rules + conditions) / (R + 6R)`, 0 at and beyond the aim of R rules of 6
/// conditions each (R = `max_rules`).
///
/// Each rule and each condition costs the same small step, 1/(7R) (1/84 at R = 12): under the
/// balance with α = 0.5 a rule of three conditions must buy 4/84 ≈ 4.8 points of validation
/// accuracy to be worth adding. A reciprocal (1/rules, as the reference's 1/M) would make the
/// second rule cost a quarter of the balance, so that the balance always chose a single rule.
pub fn interpretability(rules: usize, conditions: usize, max_rules: usize) -> f64 {
    let scale = (7 * max_rules.max(1)) as f64;
    (1.0 - (rules + conditions) as f64 / scale).clamp(0.0, 1.0)
}

/// Eq. 4.3: α·accuracy + (1 − α)·interpretability.
pub fn balance(alpha: f64, accuracy: f64, interpretability: f64) -> f64 {
    alpha * accuracy + (1.0 - alpha) * interpretability
}

/// The index of the level of highest balance; among equals the first, that is the simplest, as
/// complexity grows from low to high. `None` for no level.
pub fn best_level(balances: &[f64]) -> Option<usize> {
    let mut best: Option<(usize, f64)> = None;
    for (i, &b) in balances.iter().enumerate() {
        if best.is_none_or(|(_, top)| b > top) {
            best = Some((i, b));
        }
    }
    best.map(|(i, _)| i)
}

/// The rules (pool indices, ascending) chosen in more than half of the runs; when no rule is,
/// the choice of the run of highest balance (the first among equals). `runs` holds each run's
/// chosen rules and its balance.
pub fn majority(runs: &[(Vec<usize>, f64)], pool: usize) -> Vec<usize> {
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
    let balances: Vec<f64> = runs.iter().map(|(_, b)| *b).collect();
    best_level(&balances).and_then(|i| runs.get(i)).map(|(rules, _)| rules.clone()).unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpretability_falls_in_small_steps_and_stays_in_the_unit_interval() {
        assert_eq!(interpretability(0, 0, 12), 1.0);
        assert_eq!(interpretability(1, 3, 12), 1.0 - 4.0 / 84.0);
        assert_eq!(interpretability(12, 72, 12), 0.0);
        assert_eq!(interpretability(30, 200, 12), 0.0);
        // Two good rules beat one: 0.95 with 2 rules of 2 conditions against 0.85 with one.
        let two = balance(0.5, 0.95, interpretability(2, 4, 12));
        let one = balance(0.5, 0.85, interpretability(1, 2, 12));
        assert!(two > one, "{two} {one}");
    }

    #[test]
    fn the_simplest_best_level_and_the_majority_are_chosen() {
        assert_eq!(best_level(&[0.5, 0.7, 0.7, 0.6]), Some(1));
        assert_eq!(best_level(&[]), None);
        let runs = vec![(vec![0, 2], 0.8), (vec![2, 3], 0.9), (vec![0, 2, 3], 0.7)];
        assert_eq!(majority(&runs, 5), vec![0, 2, 3]);
        let split = vec![(vec![0], 0.8), (vec![1], 0.9), (vec![2], 0.9)];
        assert_eq!(majority(&split, 3), vec![1]);
    }
}
