//! The knowledge graph CARL learns from, built from the training rows only, and its rule-body
//! samples: the intended design of the thesis' graph (docs/reference/dataset.md, "Knowledge
//! graph"), in memory instead of through files.
//!
//! ```text
//!  scenario ─g→ g=v ─inv_g→ scenario' ─label→ positive|negative
//! ```
//!
//! One entity per training row, one entity per value of each binary or count feature (`g=1`,
//! `g=0`, `count=3`; distances are continuous and left out, as the export does), the two label
//! entities. Every fact is stored with its inverse (`inv_g`), as CARL reads `facts.txt.inv`.
//! The label edges of the training rows close the paths; no other row is in the graph.

use std::collections::{BTreeMap, BTreeSet};

use crate::cpg::features::FeatureKey;
use crate::learn::table::{ColumnKind, Table};
use crate::random::Rng;

/// The length of the rule bodies CARL learns here: with the label held out of the facts no
/// shorter path from a scenario reaches a label entity.
pub const BODY: usize = 3;

#[derive(Clone, Debug, PartialEq)]
pub struct Graph {
    /// The table columns that are relations, in column order: relation `i` is column
    /// `features[i]`, relation `features.len()` is `label`; inverse relations follow all base
    /// ones (`inv_r` is `r + base`).
    pub features: Vec<usize>,
    /// Value entities by (relation, value bits), numbered after the scenarios.
    values: BTreeMap<(usize, u64), usize>,
    /// Out-edges of every entity, (relation, entity), in the order the facts were added.
    out: Vec<Vec<(usize, usize)>>,
    /// Every fact of each base relation, (head, tail), in order.
    facts: Vec<Vec<(usize, usize)>>,
    pub positive: usize,
    pub negative: usize,
}

/// Rule-body samples: distinct (body, head class) pairs with how often the sampler drew each.
#[derive(Clone, Debug, PartialEq)]
pub struct Samples {
    pub items: Vec<([usize; BODY], usize, u64)>,
    /// Running totals of the counts, for drawing from the multiset.
    ends: Vec<u64>,
}

impl Samples {
    /// All samples, duplicates counted.
    pub fn total(&self) -> u64 {
        self.ends.last().copied().unwrap_or(0)
    }

    /// `n` samples drawn without replacement from the multiset (Floyd's algorithm), in sample
    /// order: CARL's `min(batch, N)` samples of a training step.
    pub fn draw(&self, n: usize, rng: &mut Rng) -> Vec<([usize; BODY], usize)> {
        let total = self.total();
        let n = (n as u64).min(total);
        let mut picked: BTreeSet<u64> = BTreeSet::new();
        for j in total - n..total {
            let t = rng.below(usize::try_from(j + 1).unwrap_or(usize::MAX)) as u64;
            if !picked.insert(t) {
                picked.insert(j);
            }
        }
        picked
            .into_iter()
            .filter_map(|i| {
                let at = self.ends.partition_point(|&end| end <= i);
                self.items.get(at).map(|&(body, head, _)| (body, head))
            })
            .collect()
    }
}

/// Whether column `c` of `table` is a relation of the graph: facts and counts.
fn is_relation(table: &Table, c: usize) -> bool {
    table
        .columns
        .get(c)
        .is_some_and(|column| column.kind == ColumnKind::Binary || matches!(column.key, FeatureKey::Count { .. }))
}

impl Graph {
    /// The graph of the `train` rows of `table`.
    pub fn new(table: &Table, train: &[usize]) -> Graph {
        let features: Vec<usize> = (0..table.width()).filter(|&c| is_relation(table, c)).collect();
        let base = features.len() + 1;
        let mut graph = Graph {
            features,
            values: BTreeMap::new(),
            out: vec![Vec::new(); train.len()],
            facts: vec![Vec::new(); base],
            positive: 0,
            negative: 0,
        };
        for (scenario, &row) in train.iter().enumerate() {
            for relation in 0..graph.features.len() {
                let Some(value) = graph.value(table, row, relation) else { continue };
                let entity = graph.value_entity(relation, value);
                graph.add(scenario, relation, entity);
            }
        }
        graph.positive = graph.entity();
        graph.negative = graph.entity();
        for (scenario, &row) in train.iter().enumerate() {
            let tail = if table.labels.get(row).copied().unwrap_or(false) { graph.positive } else { graph.negative };
            graph.add(scenario, graph.label(), tail);
        }
        graph
    }

    /// Base relations: the features and `label`.
    pub fn base(&self) -> usize {
        self.features.len() + 1
    }

    /// Relations with their inverses.
    pub fn relations(&self) -> usize {
        2 * self.base()
    }

    pub fn label(&self) -> usize {
        self.features.len()
    }

    pub fn inverse(&self, relation: usize) -> usize {
        relation + self.base()
    }

    /// Row `row`'s value of relation `relation` (a feature): 0 or 1 for a fact, the count for
    /// a count; `None` for a count the row lacks.
    pub fn value(&self, table: &Table, row: usize, relation: usize) -> Option<f64> {
        let column = self.features.get(relation).copied()?;
        let value = table.row(row).get(column).copied()?;
        match table.columns.get(column)?.kind {
            ColumnKind::Binary => Some(if value == 1.0 { 1.0 } else { 0.0 }),
            ColumnKind::Numeric => (!value.is_nan()).then_some(value),
        }
    }

    /// The values of `relation` some training row has, in increasing order.
    pub fn values_of(&self, relation: usize) -> Vec<f64> {
        let mut values: Vec<f64> =
            self.values.keys().filter(|(r, _)| *r == relation).map(|&(_, bits)| f64::from_bits(bits)).collect();
        values.sort_by(f64::total_cmp);
        values
    }

    fn entity(&mut self) -> usize {
        self.out.push(Vec::new());
        self.out.len() - 1
    }

    fn value_entity(&mut self, relation: usize, value: f64) -> usize {
        if let Some(&e) = self.values.get(&(relation, value.to_bits())) {
            return e;
        }
        let e = self.entity();
        self.values.insert((relation, value.to_bits()), e);
        e
    }

    /// Adds `head —relation→ tail` and its inverse `tail —inv_relation→ head`.
    fn add(&mut self, head: usize, relation: usize, tail: usize) {
        let inverse = self.inverse(relation);
        if let Some(edges) = self.out.get_mut(head) {
            edges.push((relation, tail));
        }
        if let Some(edges) = self.out.get_mut(tail) {
            edges.push((inverse, head));
        }
        if let Some(facts) = self.facts.get_mut(relation) {
            facts.push((head, tail));
        }
    }

    fn edges(&self, entity: usize) -> &[(usize, usize)] {
        self.out.get(entity).map(Vec::as_slice).unwrap_or_default()
    }

    /// CARL's sampler (rule-learners.md §2.3): `anchors / base` facts of each base relation
    /// drawn without replacement, a depth-first walk from each, and for every path of length
    /// [`BODY`] it reaches, the first relation joining the anchor's head to the path's end as
    /// the head class, or `None` (class `relations`) with probability `negative_rate` when
    /// none does. Shorter paths draw their negative too, as the reference does, but are not
    /// kept.
    pub fn samples(&self, anchors: usize, negative_rate: f64, rng: &mut Rng) -> Samples {
        let none = self.relations();
        let per_relation = anchors / self.base();
        let mut counts: BTreeMap<([usize; BODY], usize), u64> = BTreeMap::new();
        let mut expanded = vec![usize::MAX; self.out.len()];
        let mut search = 0usize;
        for (relation, facts) in self.facts.iter().enumerate() {
            let mut order: Vec<usize> = (0..facts.len()).collect();
            // A partial Fisher–Yates: the first `per_relation` of a random permutation.
            let take = per_relation.min(order.len());
            for i in 0..take {
                let j = i + rng.below(order.len() - i);
                order.swap(i, j);
            }
            for &(h0, t0) in order.iter().take(take).filter_map(|&i| facts.get(i)) {
                search += 1;
                let mut stack: Vec<(usize, Vec<usize>, usize)> = vec![(h0, vec![relation], t0)];
                while let Some((prev, path, cur)) = stack.pop() {
                    let fresh = expanded.get(cur).is_some_and(|&s| s != search);
                    if path.len() < BODY && fresh && !self.edges(cur).is_empty() {
                        for &(r, t) in self.edges(cur) {
                            if t != prev && t != h0 {
                                let mut longer = path.clone();
                                longer.push(r);
                                stack.push((cur, longer, t));
                            }
                        }
                        if let Some(s) = expanded.get_mut(cur) {
                            *s = search;
                        }
                    }
                    let head = self.edges(h0).iter().find(|&&(_, t)| t == cur).map(|&(r, _)| r);
                    let class = match head {
                        Some(_) if cur == t0 => continue,
                        Some(r) => r,
                        None if rng.unit() < negative_rate => none,
                        None => continue,
                    };
                    if let Ok(body) = <[usize; BODY]>::try_from(path.as_slice()) {
                        *counts.entry((body, class)).or_insert(0) += 1;
                    }
                }
            }
        }
        let mut total = 0;
        let mut ends = Vec::with_capacity(counts.len());
        let items = counts
            .into_iter()
            .map(|((body, head), count)| {
                total += count;
                ends.push(total);
                (body, head, count)
            })
            .collect();
        Samples { items, ends }
    }

    /// The paths `feature, inv_feature, label` from a scenario whose value of `feature` is
    /// `value` (a training row or any other: its own edge is the first step) to `positive` and
    /// to `negative`: the training rows sharing the value, by label.
    pub fn label_paths(&self, feature: usize, value: f64) -> (u64, u64) {
        let Some(&start) = self.values.get(&(feature, value.to_bits())) else { return (0, 0) };
        let mut reached: BTreeMap<usize, u64> = BTreeMap::from([(start, 1)]);
        for relation in [self.inverse(feature), self.label()] {
            let mut next: BTreeMap<usize, u64> = BTreeMap::new();
            for (&entity, &count) in &reached {
                for &(r, t) in self.edges(entity) {
                    if r == relation {
                        *next.entry(t).or_insert(0) += count;
                    }
                }
            }
            reached = next;
        }
        let at = |e: usize| reached.get(&e).copied().unwrap_or(0);
        (at(self.positive), at(self.negative))
    }
}
