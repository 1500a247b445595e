//! The training table: the rule-condition features of dataset rows as numeric columns, with
//! each row's label and id.
//!
//! Only keys that are rule conditions ([`FeatureKey::is_rule_condition`]) become columns, so a
//! learner can only write rules the decision can evaluate. Columns are the union of the rows'
//! keys in sorted key order (rows of different members name different facts), which makes the
//! table, and everything learnt from it, independent of row order in the file.

use std::collections::BTreeMap;

use crate::cpg::features::FeatureKey;
use crate::cpg::row::{Feature, Row};

/// What values a column holds, which decides the literals a learner may form on it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ColumnKind {
    /// A fact (`init F`, `goal F`): 0 or 1.
    Binary,
    /// A count or a distance, compared with thresholds in its own units.
    Numeric,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Column {
    pub key: FeatureKey,
    pub kind: ColumnKind,
}

/// Row-major values, `rows × columns`. A binary feature a row does not record is 0: every row
/// records the facts of its member's initial state and goal, so an unrecorded fact is one the
/// member does not hold. A numeric feature a row does not record (a distance to a body the
/// member lacks) is NaN, and a threshold test on NaN is false (see [`crate::learn::model::Test`]).
/// Both agree with the decision's evaluator: an atom naming an object the member lacks is false,
/// a distance to a missing body has no value and every comparison with it is false. A column no
/// row of a task records at all (another task's, under `irsc learn --pool`) takes the same
/// values, which `learn::emit` folds into constants when it writes that task's file.
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    pub columns: Vec<Column>,
    pub values: Vec<f64>,
    /// `true`: the auxiliary objects lower the effort (label 1, "use").
    pub labels: Vec<bool>,
    /// The rows' ids, in table order.
    pub ids: Vec<String>,
}

impl Table {
    /// The table of the labelled rows (rows without a label, where a plan was not found, are
    /// left out: there is nothing to learn from them), in the order given.
    pub fn from_rows<'a>(rows: impl IntoIterator<Item = &'a Row>) -> Table {
        let rows: Vec<(&Row, bool)> = rows.into_iter().filter_map(|row| Some((row, row.label? == 1))).collect();
        let mut kinds: BTreeMap<FeatureKey, ColumnKind> = BTreeMap::new();
        for (row, _) in &rows {
            for (name, value) in row.features.iter() {
                let Some(key) = FeatureKey::from_name(name).filter(FeatureKey::is_rule_condition) else {
                    continue;
                };
                let kind = match value {
                    Feature::Binary(_) => ColumnKind::Binary,
                    Feature::Number(_) => ColumnKind::Numeric,
                };
                kinds.entry(key).or_insert(kind);
            }
        }
        let columns: Vec<Column> = kinds.into_iter().map(|(key, kind)| Column { key, kind }).collect();
        let index: BTreeMap<String, usize> = columns.iter().enumerate().map(|(i, c)| (c.key.to_string(), i)).collect();
        let mut values = Vec::with_capacity(rows.len() * columns.len());
        let (mut labels, mut ids) = (Vec::with_capacity(rows.len()), Vec::with_capacity(rows.len()));
        for (row, label) in rows {
            let start = values.len();
            values.extend(columns.iter().map(|c| match c.kind {
                ColumnKind::Binary => 0.0,
                ColumnKind::Numeric => f64::NAN,
            }));
            for (name, value) in row.features.iter() {
                if let Some(slot) = index.get(name).and_then(|&i| values.get_mut(start + i)) {
                    *slot = value.as_f64();
                }
            }
            labels.push(label);
            ids.push(row.id.clone());
        }
        Table { columns, values, labels, ids }
    }

    pub fn len(&self) -> usize {
        self.labels.len()
    }

    pub fn is_empty(&self) -> bool {
        self.labels.is_empty()
    }

    pub fn width(&self) -> usize {
        self.columns.len()
    }

    /// Row `i`'s values, one per column; empty past the last row.
    pub fn row(&self, i: usize) -> &[f64] {
        let width = self.width();
        self.values.get(i * width..(i + 1) * width).unwrap_or(&[])
    }
}

/// Tables the learners' unit tests train on.
#[cfg(test)]
pub(crate) mod test_support {
    use super::{Column, ColumnKind, Table};
    use crate::cpg::features::FeatureKey;
    use crate::random::Rng;

    /// `rows` random rows over `width` binary columns `init p(xNN)`, labelled by `rule`.
    pub fn synthetic(rows: usize, width: usize, seed: u64, rule: impl Fn(&[f64]) -> bool) -> Table {
        let mut rng = Rng::new(seed);
        let columns = (0..width)
            .map(|i| Column {
                key: FeatureKey::from_name(&format!("init p(x{i:02})")).unwrap(),
                kind: ColumnKind::Binary,
            })
            .collect();
        let mut values = Vec::new();
        let mut labels = Vec::new();
        for _ in 0..rows {
            let row: Vec<f64> = (0..width).map(|_| if rng.unit() < 0.5 { 1.0 } else { 0.0 }).collect();
            labels.push(rule(&row));
            values.extend(row);
        }
        Table { columns, values, labels, ids: (0..rows).map(|i| format!("r{i}")).collect() }
    }

    /// The planted rule both learners must find: (x00 ∧ x03) ∨ (x07 ∧ ¬x12).
    pub fn planted(row: &[f64]) -> bool {
        (row[0] == 1.0 && row[3] == 1.0) || (row[7] == 1.0 && row[12] == 0.0)
    }
}
