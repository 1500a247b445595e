//! The type DAG of a domain: declared types, their supertypes and the implicit root `object`.

use std::collections::{BTreeMap, BTreeSet};

/// The name of the implicit root type every type is a subtype of.
pub const ROOT_TYPE: &str = "object";

/// The domain's types with their reflexive-transitive supertype sets.
///
/// INVARIANT: every key of `ancestors` is a known type, `object` included, and its set contains
/// the type itself and `object`; cycles are reported during lowering and leave finite sets.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TypeTable {
    /// The declared types in declaration order (`object` only if declared), for output whose
    /// order follows the file: the dataset's count features.
    declared: Vec<String>,
    supers: BTreeMap<String, Vec<String>>,
    ancestors: BTreeMap<String, BTreeSet<String>>,
}

impl TypeTable {
    /// Builds the table from `(type, direct supertypes)` pairs whose supertypes are all known.
    /// Returns the table and the types that lie on a cycle, in the order given.
    pub fn new(declared: &[(String, Vec<String>)]) -> (TypeTable, Vec<String>) {
        let mut supers: BTreeMap<String, Vec<String>> = BTreeMap::new();
        supers.insert(ROOT_TYPE.to_string(), Vec::new());
        for (name, direct) in declared {
            supers.entry(name.clone()).or_default().extend(direct.iter().cloned());
        }
        let mut ancestors = BTreeMap::new();
        let mut cyclic = Vec::new();
        for name in supers.keys() {
            // An explicit work list instead of recursion: type hierarchies come from user input.
            let mut seen: BTreeSet<String> = BTreeSet::new();
            let mut stack: Vec<&String> = supers.get(name).map(|s| s.iter().collect()).unwrap_or_default();
            let mut on_cycle = false;
            while let Some(next) = stack.pop() {
                if next == name {
                    on_cycle = true;
                }
                if seen.insert(next.clone()) {
                    if let Some(more) = supers.get(next) {
                        stack.extend(more.iter());
                    }
                }
            }
            if on_cycle {
                cyclic.push(name.clone());
            }
            seen.insert(name.clone());
            seen.insert(ROOT_TYPE.to_string());
            ancestors.insert(name.clone(), seen);
        }
        let order: Vec<String> = declared.iter().map(|(n, _)| n.clone()).filter(|n| cyclic.contains(n)).collect();
        let declared = declared.iter().map(|(n, _)| n.clone()).collect();
        (TypeTable { declared, supers, ancestors }, order)
    }

    /// True if `name` is a declared type or `object`.
    pub fn contains(&self, name: &str) -> bool {
        self.supers.contains_key(name)
    }

    /// Reflexive-transitive subtyping; unknown types are subtypes of nothing but themselves.
    pub fn is_subtype(&self, sub: &str, sup: &str) -> bool {
        sub == sup || self.ancestors.get(sub).is_some_and(|set| set.contains(sup))
    }

    /// Every known type, sorted, `object` included.
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.supers.keys().map(String::as_str)
    }

    /// The declared types in declaration order, as given to [`TypeTable::new`].
    pub fn declared(&self) -> impl Iterator<Item = &str> {
        self.declared.iter().map(String::as_str)
    }

    /// The direct supertypes of a type as declared (empty for root types).
    pub fn direct_supers(&self, name: &str) -> &[String] {
        self.supers.get(name).map_or(&[], Vec::as_slice)
    }

    /// The reflexive-transitive supertypes of a type.
    pub fn ancestors(&self, name: &str) -> impl Iterator<Item = &str> {
        self.ancestors.get(name).into_iter().flat_map(|set| set.iter().map(String::as_str))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(pairs: &[(&str, &[&str])]) -> (TypeTable, Vec<String>) {
        let declared: Vec<(String, Vec<String>)> =
            pairs.iter().map(|(n, s)| (n.to_string(), s.iter().map(|x| x.to_string()).collect())).collect();
        TypeTable::new(&declared)
    }

    #[test]
    fn subtyping_is_reflexive_transitive_with_multiple_supertypes() {
        let (types, cyclic) = table(&[
            ("surface", &[]),
            ("item", &[]),
            ("table", &["surface"]),
            ("tray", &["item", "surface"]),
            ("big_tray", &["tray"]),
        ]);
        assert!(cyclic.is_empty());
        assert!(types.is_subtype("tray", "tray"));
        assert!(types.is_subtype("tray", "item"));
        assert!(types.is_subtype("big_tray", "surface"));
        assert!(types.is_subtype("table", ROOT_TYPE));
        assert!(!types.is_subtype("table", "item"));
        assert!(!types.is_subtype("surface", "table"));
    }

    #[test]
    fn cycles_are_found() {
        let (types, cyclic) = table(&[("a", &["b"]), ("b", &["a"]), ("c", &["a"])]);
        assert_eq!(cyclic, vec!["a".to_string(), "b".to_string()]);
        assert!(types.is_subtype("c", "b"));
    }
}
