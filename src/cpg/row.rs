//! One dataset row: a scenario, its two plans, their efforts and the label, as one JSON line.
//!
//! docs/reference/dataset.md is the schema's specification. The field order of [`Row`] is the
//! order of the keys on the line, and [`Ordered`] keeps `params` and `features` in the order
//! they were computed, so that a row written, read and written again is byte-identical.

use std::fmt;

use serde::de::{MapAccess, Visitor};
use serde::ser::SerializeMap;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::plan::chain::End;
use crate::plan::search::{Algorithm, Heuristic};

/// The schema version written in every row; bumped when a field changes meaning or a field is
/// added (version 2 added `budget_memory`).
pub const VERSION: u32 = 2;

/// One scenario of the counterfactual dataset. Every field is required when a row is read, the
/// `Option` ones too (as `null`), and no other field is accepted: a row that lacks a field or
/// has one more is not a row this version wrote.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Row {
    /// `<problem>/<member>`, e.g. `serving/n=3,goal_at=dining,tray_at=counter`: stable across
    /// runs, machines and versions, since it is built from names in the problem file only.
    pub id: String,
    /// The row's position in the run's enumeration (families in command-line order, members in
    /// family order); `irsc cpg merge` restores this order from shards.
    pub seq: u64,
    /// The domain's name.
    pub task: String,
    /// The problem (family) name.
    pub problem: String,
    /// Parameter → value label, in declaration order.
    pub params: Ordered<String>,
    /// The auxiliary objects the `with` plan uses.
    pub auxiliary: Vec<String>,
    /// The initial state, one fact a line, as in the problem language: `on(kitchen_counter, obj0)`.
    pub init: Vec<String>,
    /// The goal conjunction; negative literals start with `not `.
    pub goal: Vec<String>,
    /// Named features in a fixed order: the reference schema's binary features first, then the
    /// rule conditions; each name is a [`crate::cpg::features::FeatureKey`]'s text.
    pub features: Ordered<Feature>,
    /// `found`, `unsolvable` or `budget`, for the plan without and with the auxiliary objects.
    pub outcome_without: End,
    pub outcome_with: End,
    /// The plans, one `(action arg ...)` per step; empty when no plan was found.
    pub plan_without: Vec<String>,
    pub plan_with: Vec<String>,
    /// `None` when the corresponding plan was not found.
    #[serde(deserialize_with = "Option::deserialize")]
    pub effort_without: Option<f64>,
    #[serde(deserialize_with = "Option::deserialize")]
    pub effort_with: Option<f64>,
    /// effort_with − effort_without (the thesis's individual treatment effect).
    #[serde(deserialize_with = "Option::deserialize")]
    pub ite: Option<f64>,
    /// 1 when the auxiliary objects lower the effort (ITE < 0, strictly), 0 otherwise; `None`
    /// without both plans.
    #[serde(deserialize_with = "Option::deserialize")]
    pub label: Option<u8>,
    /// `reference` (the reference implementation's formulas) or `trajectory`.
    pub effort_kind: EffortKind,
    /// The search both plans were found with (`bfs`, `astar`, `gbfs`) and its heuristic
    /// (`blind` for `bfs`).
    pub search: Algorithm,
    pub heuristic: Heuristic,
    /// The search budget of each plan: expanded nodes and seconds (`None`: unlimited). A time
    /// budget makes outcomes depend on the machine and its load, so a row records it.
    #[serde(deserialize_with = "Option::deserialize")]
    pub budget_nodes: Option<u64>,
    #[serde(deserialize_with = "Option::deserialize")]
    pub budget_seconds: Option<f64>,
    /// The search's memory budget in bytes of counted memory (`--budget-memory`; `None`:
    /// unlimited). Counted, not measured, so it decides outcomes deterministically, and a
    /// resumed run must use the same one.
    #[serde(deserialize_with = "Option::deserialize")]
    pub budget_memory: Option<u64>,
    pub seed: u64,
    pub version: u32,
}

/// A feature's value: a fact that holds or not, or a measured number (a count, a distance in
/// metres). JSON keeps them apart as `true`/`false` and numbers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Feature {
    Binary(bool),
    Number(f64),
}

impl Feature {
    /// The value as a number: binary features are 0 or 1.
    pub fn as_f64(self) -> f64 {
        match self {
            Feature::Binary(value) => f64::from(u8::from(value)),
            Feature::Number(value) => value,
        }
    }
}

impl Serialize for Feature {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        match *self {
            Feature::Binary(value) => serializer.serialize_bool(value),
            Feature::Number(value) => serializer.serialize_f64(value),
        }
    }
}

impl<'de> Deserialize<'de> for Feature {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct FeatureVisitor;
        impl Visitor<'_> for FeatureVisitor {
            type Value = Feature;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("true, false or a number")
            }
            fn visit_bool<E>(self, value: bool) -> Result<Feature, E> {
                Ok(Feature::Binary(value))
            }
            fn visit_f64<E>(self, value: f64) -> Result<Feature, E> {
                Ok(Feature::Number(value))
            }
            // Integral numbers arrive as integers; they stay numbers, never binary features.
            fn visit_u64<E>(self, value: u64) -> Result<Feature, E> {
                Ok(Feature::Number(value as f64))
            }
            fn visit_i64<E>(self, value: i64) -> Result<Feature, E> {
                Ok(Feature::Number(value as f64))
            }
        }
        deserializer.deserialize_any(FeatureVisitor)
    }
}

/// A JSON object whose key order is kept, both ways: serde_json's own map sorts its keys.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Ordered<V>(pub Vec<(String, V)>);

impl<V> Ordered<V> {
    pub fn get(&self, key: &str) -> Option<&V> {
        self.0.iter().find(|(k, _)| k == key).map(|(_, v)| v)
    }

    pub fn iter(&self) -> impl Iterator<Item = (&str, &V)> {
        self.0.iter().map(|(k, v)| (k.as_str(), v))
    }
}

impl<V: Serialize> Serialize for Ordered<V> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut map = serializer.serialize_map(Some(self.0.len()))?;
        for (key, value) in &self.0 {
            map.serialize_entry(key, value)?;
        }
        map.end()
    }
}

impl<'de, V: Deserialize<'de>> Deserialize<'de> for Ordered<V> {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct OrderedVisitor<V>(std::marker::PhantomData<V>);
        impl<'de, V: Deserialize<'de>> Visitor<'de> for OrderedVisitor<V> {
            type Value = Ordered<V>;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("an object")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut access: A) -> Result<Ordered<V>, A::Error> {
                let mut entries = Vec::new();
                while let Some(entry) = access.next_entry::<String, V>()? {
                    entries.push(entry);
                }
                Ok(Ordered(entries))
            }
        }
        deserializer.deserialize_map(OrderedVisitor(std::marker::PhantomData))
    }
}

/// How a row's efforts are measured; the JSON text is the name `--effort` spells.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum EffortKind {
    /// The reference implementation's formulas on the symbolic plan.
    Reference,
    /// Measured on the motion planner's trajectories.
    Trajectory,
}

impl EffortKind {
    /// `reference` or `trajectory`.
    pub fn as_str(self) -> &'static str {
        match self {
            EffortKind::Reference => "reference",
            EffortKind::Trajectory => "trajectory",
        }
    }
}

/// The settings a row is computed with: a resumed run must use the same ones, compared as
/// values. Its text (for messages) is one line:
/// `effort reference, search bfs with blind, node budget none, time budget none, memory budget
/// 2147483648 bytes, seed 0`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RowSettings {
    pub effort_kind: EffortKind,
    pub search: Algorithm,
    pub heuristic: Heuristic,
    pub budget_nodes: Option<u64>,
    pub budget_seconds: Option<f64>,
    pub budget_memory: Option<u64>,
    pub seed: u64,
}

impl fmt::Display for RowSettings {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "effort {}, search {} with {}, node budget ",
            self.effort_kind.as_str(),
            self.search.as_str(),
            self.heuristic.as_str()
        )?;
        match self.budget_nodes {
            Some(nodes) => write!(f, "{nodes}")?,
            None => f.write_str("none")?,
        }
        f.write_str(", time budget ")?;
        match self.budget_seconds {
            Some(seconds) => write!(f, "{seconds} s")?,
            None => f.write_str("none")?,
        }
        f.write_str(", memory budget ")?;
        match self.budget_memory {
            Some(bytes) => write!(f, "{bytes} bytes")?,
            None => f.write_str("none")?,
        }
        write!(f, ", seed {}", self.seed)
    }
}

impl Row {
    /// The settings the row was computed with.
    pub fn settings(&self) -> RowSettings {
        RowSettings {
            effort_kind: self.effort_kind,
            search: self.search,
            heuristic: self.heuristic,
            budget_nodes: self.budget_nodes,
            budget_seconds: self.budget_seconds,
            budget_memory: self.budget_memory,
            seed: self.seed,
        }
    }

    /// The row as one line of JSON, without the newline.
    pub fn to_line(&self) -> Result<String, serde_json::Error> {
        serde_json::to_string(self)
    }

    /// Reads one line written by [`Row::to_line`].
    pub fn from_line(line: &str) -> Result<Row, serde_json::Error> {
        serde_json::from_str(line)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn settings_text_names_every_setting() {
        // The defaults of `irsc cpg`: breadth-first search, no node or time budget, 2 GiB of
        // counted memory, seed 0.
        let defaults = crate::cpg::run::Settings { search: Default::default(), seed: 0, motion: None };
        let mut settings = defaults.recorded();
        assert_eq!(
            settings.to_string(),
            "effort reference, search bfs with blind, node budget none, time budget none, \
             memory budget 2147483648 bytes, seed 0"
        );
        settings = RowSettings {
            search: Algorithm::Astar,
            heuristic: Heuristic::Hmax,
            budget_nodes: Some(500),
            budget_seconds: Some(2.5),
            budget_memory: None,
            seed: 7,
            ..settings
        };
        assert_eq!(
            settings.to_string(),
            "effort reference, search astar with hmax, node budget 500, time budget 2.5 s, \
             memory budget none, seed 7"
        );
    }

    #[test]
    fn vocabularies_are_written_as_today_and_unknown_words_are_refused() {
        fn json(value: impl Serialize) -> String {
            serde_json::to_string(&value).unwrap()
        }
        assert_eq!(json(End::Unsolvable), "\"unsolvable\"");
        assert_eq!(json(EffortKind::Trajectory), "\"trajectory\"");
        assert_eq!(json(Algorithm::Gbfs), "\"gbfs\"");
        assert_eq!(json(Heuristic::Hff), "\"hff\"");
        assert!(serde_json::from_str::<End>("\"solved\"").is_err());
        assert!(serde_json::from_str::<Algorithm>("\"dfs\"").is_err());
    }
}
