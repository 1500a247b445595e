//! Binarisation: the table's columns become the 0/1 literals RRL's logical layer reads.
//!
//! Every input of the network is a [`Literal`] of the model, and its bit on a row is
//! [`Test::holds`] on the row's raw value: the network and the printed rule compare the same
//! `f64` with the same test, so a threshold needs no de-standardisation and cannot drift from
//! what the decision compares.

use std::collections::BTreeSet;

use crate::learn::model::{Literal, Test};
use crate::learn::table::{ColumnKind, Table};

/// The network's inputs, in order: per column (table order) `Holds`, `Fails` for a binary
/// column, and `AtMost(t)`, `Above(t)` for each threshold `t` of a numeric one, ascending.
#[derive(Clone, Debug, PartialEq)]
pub struct Encoding {
    pub literals: Vec<Literal>,
}

impl Encoding {
    /// The literals the training rows make useful. A binary column gets both polarities (RRL's
    /// one-hot encoding drops the first category, which keeps one polarity chosen by string
    /// order; with both, a conjunction can say `x ∧ ¬y` whatever the names), unless it is
    /// constant on the training rows. A numeric column gets up to `thresholds` thresholds among
    /// its distinct finite training values (see [`thresholds`]). A literal that holds on exactly
    /// the training rows an earlier one holds on is left out: the network cannot tell the two
    /// apart, and the bundled data has many (distances between bodies that move together), so
    /// this keeps the layer about a third narrower.
    pub fn new(table: &Table, train: &[usize], thresholds: usize) -> Encoding {
        let mut literals = Vec::new();
        for (column, c) in table.columns.iter().enumerate() {
            let values = train.iter().filter_map(|&r| table.row(r).get(column).copied());
            match c.kind {
                ColumnKind::Binary => {
                    let (mut ones, mut zeros) = (false, false);
                    for v in values {
                        ones |= Test::Holds.holds(v);
                        zeros |= Test::Fails.holds(v);
                    }
                    if ones && zeros {
                        literals.push(Literal { column, test: Test::Holds });
                        literals.push(Literal { column, test: Test::Fails });
                    }
                }
                ColumnKind::Numeric => {
                    for t in self::thresholds(values.collect(), thresholds) {
                        literals.push(Literal { column, test: Test::AtMost(t) });
                        literals.push(Literal { column, test: Test::Above(t) });
                    }
                }
            }
        }
        let mut seen: BTreeSet<Vec<bool>> = BTreeSet::new();
        literals.retain(|l| {
            seen.insert(train.iter().map(|&r| table.row(r).get(l.column).is_some_and(|&v| l.test.holds(v))).collect())
        });
        Encoding { literals }
    }

    pub fn width(&self) -> usize {
        self.literals.len()
    }

    /// Row `row`'s bits: 1.0 where the literal holds, else 0.0.
    pub fn bits(&self, row: &[f64]) -> Vec<f64> {
        self.literals
            .iter()
            .map(|l| if row.get(l.column).is_some_and(|&v| l.test.holds(v)) { 1.0 } else { 0.0 })
            .collect()
    }
}

/// Up to `k` thresholds from a column's training values: the distinct finite values but the
/// largest (`x <= max` holds on every row that has the feature and `x > max` on none), all of
/// them when there are at most `k`, else `k` spread evenly over their order (quantiles of the
/// distinct values). A threshold is a value a training row has, so `x <= t` splits the rows at
/// an observed value and prints as that value (a count prints as a whole number).
pub fn thresholds(mut values: Vec<f64>, k: usize) -> Vec<f64> {
    values.retain(|v| v.is_finite());
    values.sort_by(f64::total_cmp);
    values.dedup();
    values.pop();
    let m = values.len();
    if m <= k {
        return values;
    }
    let mut picked: Vec<f64> = (0..k).filter_map(|i| values.get((i * 2 + 1) * m / (2 * k)).copied()).collect();
    picked.dedup();
    picked
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cpg::features::FeatureKey;
    use crate::learn::table::Column;

    fn key(name: &str) -> FeatureKey {
        FeatureKey::from_name(name).unwrap()
    }

    #[test]
    fn thresholds_are_observed_values_without_the_maximum() {
        assert_eq!(thresholds(vec![3.0, 1.0, 2.0, 2.0, f64::NAN], 8), vec![1.0, 2.0]);
        assert_eq!(thresholds(vec![5.0], 8), Vec::<f64>::new());
        let many: Vec<f64> = (0..101).map(f64::from).collect();
        let picked = thresholds(many, 4);
        assert_eq!(picked, vec![12.0, 37.0, 62.0, 87.0]);
    }

    #[test]
    fn binary_columns_get_both_polarities_unless_constant_and_bits_use_the_model_test() {
        let table = Table {
            columns: vec![
                Column { key: key("init on(a, b)"), kind: ColumnKind::Binary },
                Column { key: key("init on(a, c)"), kind: ColumnKind::Binary },
                Column { key: key("distance(a, b)"), kind: ColumnKind::Numeric },
            ],
            values: vec![1.0, 1.0, 0.5, 0.0, 1.0, f64::NAN, 1.0, 1.0, 2.5],
            labels: vec![true, false, true],
            ids: vec!["r0".into(), "r1".into(), "r2".into()],
        };
        let enc = Encoding::new(&table, &[0, 1, 2], 8);
        assert_eq!(
            enc.literals,
            vec![
                Literal { column: 0, test: Test::Holds },
                Literal { column: 0, test: Test::Fails },
                Literal { column: 2, test: Test::AtMost(0.5) },
                Literal { column: 2, test: Test::Above(0.5) },
            ]
        );
        // A distance the member lacks (NaN) is neither at most nor above the threshold.
        assert_eq!(enc.bits(table.row(1)), vec![0.0, 1.0, 0.0, 0.0]);
        assert_eq!(enc.bits(table.row(2)), vec![1.0, 0.0, 0.0, 1.0]);
        // Constant on the training rows 0 and 2: column 0 gives no literal.
        assert_eq!(Encoding::new(&table, &[0, 2], 8).width(), 2);
        // On rows 0 and 1, `distance(a, b) <= 0.5` holds where `init on(a, b)` does (and no
        // threshold splits the single finite value, so no threshold at all); with column 0
        // repeated, the copy's literals are dropped as the same bits.
        let mut twice = table.clone();
        twice.columns.insert(1, twice.columns[0].clone());
        twice.values = vec![1.0, 1.0, 1.0, 0.5, 0.0, 0.0, 1.0, f64::NAN, 1.0, 1.0, 1.0, 2.5];
        let literals = Encoding::new(&twice, &[0, 1, 2], 8).literals;
        assert_eq!(literals.iter().filter(|l| l.column == 1).count(), 0, "{literals:?}");
        assert_eq!(literals.len(), 4);
    }
}
