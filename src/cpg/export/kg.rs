//! The knowledge-graph export in CARL's layout: the dataset-level graph of
//! [`crate::kg::dataset`] (one entity per scenario, features as relations from it to per-feature
//! value entities, the label held out of the facts) written as CARL's files, the labels split
//! into train/valid/test.
//!
//! ```text
//!  serving/n=2,…  ─obj0_on_table_south─►  obj0_on_table_south=1
//!                 ─count_o_item────────►  count_o_item=2
//!                 ─label───────────────►  positive            (labels.txt → train|valid|test)
//! ```

use std::collections::BTreeSet;

use crate::cpg::export::{number, sanitised_names, Column, ExportError, ExportFile, Kind, Table};
use crate::kg::dataset::{self, DatasetError, Scenario, LABEL};
use crate::random::Rng;

/// The prefix CARL gives inverse relations; it takes any relation whose name contains it for
/// one, so no feature's relation may.
const INVERSE: &str = "inv_";

pub(super) fn files(table: &Table<'_>, seed: u64) -> Result<(Vec<ExportFile>, Vec<String>), ExportError> {
    // Counts take few values, so `count_o_item=2` is an entity many scenarios share; distances
    // are continuous and would give every scenario entities of its own, which no path crosses.
    let (kept, left_out): (Vec<&Column>, Vec<&Column>) =
        table.columns.iter().partition(|column| column.kind == Kind::Binary || column.name.starts_with("count("));
    let relations = sanitised_names(&kept, |name| {
        if name == LABEL {
            Some("the relation the graph gives the labels")
        } else if name.contains(INVERSE) {
            Some("which CARL would read as an inverse relation")
        } else {
            None
        }
    })?;

    let scenarios = table.rows.iter().map(|labelled| Scenario {
        id: labelled.row.id.as_str(),
        features: kept
            .iter()
            .zip(&relations)
            .filter_map(|(column, relation)| {
                let value = match column.kind {
                    Kind::Binary => Some(String::from(if labelled.holds(column) { "1" } else { "0" })),
                    Kind::Number => labelled.number(column).map(number),
                };
                value.map(|value| (relation.as_str(), value))
            })
            .collect(),
        positive: labelled.positive,
    });
    let graph = dataset::build(scenarios).map_err(|failure| match failure {
        DatasetError::EntityCollision { first, second, entity } => {
            ExportError::EntityCollision { first, second, entity }
        }
        DatasetError::ValueEntity { id, entity } => ExportError::ValueEntity { id, entity },
    })?;
    let (facts, labels) = (&graph.facts, &graph.labels);

    let mut inverse = String::new();
    for [head, relation, tail] in facts {
        inverse.push_str(&triple(head, relation, tail));
        inverse.push_str(&triple(tail, &format!("{INVERSE}{relation}"), head));
    }
    let entities = graph.entities();
    let used = graph.relations();
    let [train, valid, test] = split(labels.len(), seed);
    let lines = |triples: &[[String; 3]]| -> String { triples.iter().map(|[h, r, t]| triple(h, r, t)).collect() };
    let pick = |indices: &[usize]| -> String {
        indices.iter().filter_map(|&i| labels.get(i)).map(|[h, r, t]| triple(h, r, t)).collect()
    };
    let names = |set: &BTreeSet<&str>| -> String { set.iter().map(|name| format!("{name}\n")).collect() };
    let files = vec![
        ExportFile { name: "facts.txt".to_string(), text: lines(facts) },
        ExportFile { name: "facts.txt.inv".to_string(), text: inverse },
        ExportFile { name: "entities.txt".to_string(), text: names(&entities) },
        ExportFile { name: "relations.txt".to_string(), text: names(&used) },
        ExportFile { name: "labels.txt".to_string(), text: lines(labels) },
        ExportFile { name: "train.txt".to_string(), text: pick(&train) },
        ExportFile { name: "valid.txt".to_string(), text: pick(&valid) },
        ExportFile { name: "test.txt".to_string(), text: pick(&test) },
    ];
    Ok((files, left_out.iter().map(|column| column.name.clone()).collect()))
}

fn triple(head: &str, relation: &str, tail: &str) -> String {
    format!("{head}\t{relation}\t{tail}\n")
}

/// The positions `0..n` shuffled by `seed` and cut into train (the first half, rounded up),
/// valid (half the rest, rounded up) and test (the rest); each part in ascending order, so a
/// split file lists its rows in the dataset's order.
fn split(n: usize, seed: u64) -> [Vec<usize>; 3] {
    let mut order: Vec<usize> = (0..n).collect();
    let mut random = Rng::new(seed);
    // Fisher–Yates, from the end, by remainder (not `Rng::shuffle`'s rejection): the split
    // files CARL reads stay those of every earlier export.
    for i in (1..n).rev() {
        let bound = u64::try_from(i + 1).unwrap_or(u64::MAX);
        let j = usize::try_from(random.next_u64() % bound).unwrap_or(0);
        order.swap(i, j);
    }
    let train = n.div_ceil(2);
    let valid = (n - train).div_ceil(2);
    let mut parts = [Vec::new(), Vec::new(), Vec::new()];
    for (position, index) in order.into_iter().enumerate() {
        let part = if position < train {
            0
        } else if position < train + valid {
            1
        } else {
            2
        };
        if let Some(list) = parts.get_mut(part) {
            list.push(index);
        }
    }
    for list in &mut parts {
        list.sort_unstable();
    }
    parts
}
