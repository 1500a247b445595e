//! The dataset-level knowledge graph CARL learns from: one entity per scenario, one entity per
//! feature value, a relation per feature from the scenario to its value, and each scenario's
//! label held apart from the facts.
//!
//! ```text
//!  serving/n=2,…  ─obj0_on_table_south─►  obj0_on_table_south=1
//!                 ─count_o_item────────►  count_o_item=2
//!                 ─label───────────────►  positive
//! ```
//!
//! The CARL export (`cpg::export`, format `kg`) writes this graph in CARL's file layout; which
//! features become relations and how they are named is the export's business.

use std::collections::{BTreeMap, BTreeSet};

/// The relation from a scenario to its label.
pub const LABEL: &str = "label";

/// One scenario as the graph reads it.
#[derive(Clone, Debug)]
pub struct Scenario<'a> {
    /// The dataset row's id; the scenario's entity is [`entity`] of it.
    pub id: &'a str,
    /// `(relation, value)` per feature with a value, in the order the facts list them; the value
    /// entity is `relation=value`.
    pub features: Vec<(&'a str, String)>,
    pub positive: bool,
}

/// A head/relation/tail triple.
pub type Triple = [String; 3];

/// The graph: scenario and value entities, facts and labels.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct DatasetGraph {
    /// Scenario entity → the id of the row it stands for.
    pub scenarios: BTreeMap<String, String>,
    /// Every value entity: `relation=value` and the labels `positive`, `negative`.
    pub values: BTreeSet<String>,
    /// `scenario relation relation=value`, scenario by scenario, features in their order.
    pub facts: Vec<Triple>,
    /// `scenario label positive|negative`, one per scenario, in order.
    pub labels: Vec<Triple>,
}

/// Why scenarios do not make a graph: two would be one entity, or a scenario a value.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum DatasetError {
    /// Two rows become one entity (`first == second` when two rows share an id).
    EntityCollision { first: String, second: String, entity: String },
    /// A row becomes the entity of a value (`positive`, `count_o_item=2`).
    ValueEntity { id: String, entity: String },
}

/// Builds the graph of the scenarios, in their order.
pub fn build<'a>(scenarios: impl IntoIterator<Item = Scenario<'a>>) -> Result<DatasetGraph, DatasetError> {
    let mut graph = DatasetGraph::default();
    for scenario in scenarios {
        let head = entity(scenario.id);
        if let Some(first) = graph.scenarios.insert(head.clone(), scenario.id.to_string()) {
            return Err(DatasetError::EntityCollision { first, second: scenario.id.to_string(), entity: head });
        }
        for (relation, value) in scenario.features {
            let tail = format!("{relation}={value}");
            graph.values.insert(tail.clone());
            graph.facts.push([head.clone(), relation.to_string(), tail]);
        }
        let label = if scenario.positive { "positive" } else { "negative" };
        graph.values.insert(label.to_string());
        graph.labels.push([head, LABEL.to_string(), label.to_string()]);
    }
    for value in &graph.values {
        if let Some(id) = graph.scenarios.get(value) {
            return Err(DatasetError::ValueEntity { id: id.clone(), entity: value.clone() });
        }
    }
    Ok(graph)
}

impl DatasetGraph {
    /// Every entity, scenarios and values, sorted.
    pub fn entities(&self) -> BTreeSet<&str> {
        self.scenarios.keys().chain(&self.values).map(String::as_str).collect()
    }

    /// Every relation some fact or label uses, sorted.
    pub fn relations(&self) -> BTreeSet<&str> {
        let mut used: BTreeSet<&str> = self.facts.iter().map(|[_, relation, _]| relation.as_str()).collect();
        if !self.labels.is_empty() {
            used.insert(LABEL);
        }
        used
    }
}

/// A row id as an entity: every character other than an ASCII letter, digit or one of
/// `_ - . = , / +` becomes `_` (so no entity has a tab or a space), and the empty id is `_`.
pub fn entity(id: &str) -> String {
    if id.is_empty() {
        return "_".to_string();
    }
    id.chars().map(|c| if c.is_ascii_alphanumeric() || "_-.=,/+".contains(c) { c } else { '_' }).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scenario<'a>(id: &'a str, features: &[(&'a str, &str)], positive: bool) -> Scenario<'a> {
        Scenario { id, features: features.iter().map(|(r, v)| (*r, v.to_string())).collect(), positive }
    }

    #[test]
    fn scenarios_share_value_entities_and_keep_their_order() {
        let graph = build([
            scenario("s/n=2", &[("count_o_item", "2"), ("far", "1")], true),
            scenario("s/n=1", &[("count_o_item", "1"), ("far", "1")], false),
        ])
        .unwrap();
        assert_eq!(
            graph.facts.first().unwrap(),
            &["s/n=2".to_string(), "count_o_item".into(), "count_o_item=2".into()]
        );
        assert_eq!(graph.facts.len(), 4);
        assert_eq!(graph.values.iter().filter(|v| v.as_str() == "far=1").count(), 1);
        assert_eq!(graph.labels.last().unwrap()[2], "negative");
        assert_eq!(
            graph.entities().into_iter().collect::<Vec<_>>(),
            ["count_o_item=1", "count_o_item=2", "far=1", "negative", "positive", "s/n=1", "s/n=2"]
        );
        assert_eq!(graph.relations().into_iter().collect::<Vec<_>>(), ["count_o_item", "far", "label"]);
    }

    #[test]
    fn colliding_and_value_entities_are_refused() {
        let collision = build([scenario("a b", &[], true), scenario("a_b", &[], true)]);
        assert_eq!(
            collision,
            Err(DatasetError::EntityCollision { first: "a b".into(), second: "a_b".into(), entity: "a_b".into() })
        );
        let value = build([scenario("positive", &[], true)]);
        assert_eq!(value, Err(DatasetError::ValueEntity { id: "positive".into(), entity: "positive".into() }));
    }
}
