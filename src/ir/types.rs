//! The type DAG of a domain: declared types, their supertypes and the implicit root `object`.

use std::collections::{BTreeMap, BTreeSet};

/// The name of the implicit root type every type is a subtype of.
pub const ROOT_TYPE: &str = "object";

/// The domain's types with their direct supertypes, and an index that answers subtyping in time
/// independent of the hierarchy's depth for tree-shaped parts.
///
/// Subtyping is not stored as a closure: a chain of `n` types has `n²/2` ancestor pairs, which
/// made a 10,000-deep chain take gigabytes. Instead the types form a spanning forest (each type
/// under the supertype it was first reached from, going down from `object`), numbered by a
/// depth-first walk so that "is a forest ancestor" is two comparisons; a supertype edge outside
/// the forest (multiple inheritance) is followed explicitly, and each type knows its nearest
/// forest ancestor with such an edge, so a query only visits those.
///
/// INVARIANT: every known type, `object` included, has an entry in `index`; `object` is an
/// ancestor of every known type; cycles are reported during lowering and leave every query
/// finite.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TypeTable {
    /// The declared types in declaration order (`object` only if declared), for output whose
    /// order follows the file: the dataset's count features.
    declared: Vec<String>,
    supers: BTreeMap<String, Vec<String>>,
    /// Each known type's position in `nodes`.
    index: BTreeMap<String, usize>,
    nodes: Vec<Node>,
}

/// One type in the forest index.
#[derive(Clone, Debug, Default, PartialEq)]
struct Node {
    /// Entry and exit numbers of the depth-first walk of the forest.
    enter: usize,
    exit: usize,
    /// The forest parent (`None` for `object` and for the roots of cycles not below it).
    parent: Option<usize>,
    /// Direct supertypes that are not the forest parent.
    extra: Vec<usize>,
    /// The nearest forest ancestor-or-self with `extra` edges.
    next_extra: Option<usize>,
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
        let index: BTreeMap<String, usize> = supers.keys().enumerate().map(|(i, name)| (name.clone(), i)).collect();
        let ids = |names: &Vec<String>| -> Vec<usize> { names.iter().filter_map(|n| index.get(n).copied()).collect() };
        let up: Vec<Vec<usize>> = supers.values().map(ids).collect();
        let root = index.get(ROOT_TYPE).copied().unwrap_or(0);
        // Children: a type without supertypes hangs below `object`.
        let mut down: Vec<Vec<usize>> = vec![Vec::new(); up.len()];
        for (child, parents) in up.iter().enumerate() {
            if child == root {
                continue;
            }
            if parents.is_empty() {
                if let Some(list) = down.get_mut(root) {
                    list.push(child);
                }
            }
            for parent in parents {
                if let Some(list) = down.get_mut(*parent) {
                    list.push(child);
                }
            }
        }
        let mut nodes: Vec<Node> = vec![Node::default(); up.len()];
        let mut visited = vec![false; up.len()];
        let mut clock = 0usize;
        // The forest walk, iterative: type hierarchies come from user input. Types not below
        // `object` (only cycles) start trees of their own.
        let starts = std::iter::once(root).chain(0..up.len());
        for start in starts {
            if visited.get(start).copied().unwrap_or(true) {
                continue;
            }
            let mut stack: Vec<(usize, usize)> = vec![(start, 0)];
            if let Some(v) = visited.get_mut(start) {
                *v = true;
            }
            if let Some(node) = nodes.get_mut(start) {
                node.enter = clock;
            }
            clock += 1;
            while let Some((at, next)) = stack.last_mut() {
                let at = *at;
                let child = down.get(at).and_then(|c| c.get(*next)).copied();
                *next += 1;
                match child {
                    Some(child) if !visited.get(child).copied().unwrap_or(true) => {
                        if let Some(v) = visited.get_mut(child) {
                            *v = true;
                        }
                        if let Some(node) = nodes.get_mut(child) {
                            node.enter = clock;
                            node.parent = Some(at);
                        }
                        clock += 1;
                        stack.push((child, 0));
                    }
                    Some(_) => {}
                    None => {
                        if let Some(node) = nodes.get_mut(at) {
                            node.exit = clock;
                        }
                        clock += 1;
                        stack.pop();
                    }
                }
            }
        }
        for (id, parents) in up.iter().enumerate() {
            let parent = nodes.get(id).and_then(|n| n.parent);
            let extra: Vec<usize> = parents.iter().copied().filter(|p| Some(*p) != parent).collect();
            if let Some(node) = nodes.get_mut(id) {
                node.extra = extra;
            }
        }
        // `next_extra` in forest order: a parent is entered before its children.
        let mut order: Vec<usize> = (0..nodes.len()).collect();
        order.sort_by_key(|id| nodes.get(*id).map_or(0, |n| n.enter));
        for id in order {
            let Some(node) = nodes.get(id) else { continue };
            let next = if node.extra.is_empty() {
                node.parent.and_then(|p| nodes.get(p)).and_then(|p| p.next_extra)
            } else {
                Some(id)
            };
            if let Some(node) = nodes.get_mut(id) {
                node.next_extra = next;
            }
        }
        let mut table = TypeTable { declared: Vec::new(), supers, index, nodes };
        let cyclic_ids = cycle_members(&up);
        let order: Vec<String> = declared
            .iter()
            .map(|(n, _)| n.clone())
            .filter(|n| table.index.get(n).is_some_and(|id| cyclic_ids.contains(id)))
            .collect();
        table.declared = declared.iter().map(|(n, _)| n.clone()).collect();
        (table, order)
    }

    /// True if `name` is a declared type or `object`.
    pub fn contains(&self, name: &str) -> bool {
        self.supers.contains_key(name)
    }

    /// Reflexive-transitive subtyping; unknown types are subtypes of nothing but themselves.
    pub fn is_subtype(&self, sub: &str, sup: &str) -> bool {
        if sub == sup {
            return true;
        }
        let (Some(&sub), Some(&sup)) = (self.index.get(sub), self.index.get(sup)) else {
            return false;
        };
        self.reaches(sub, sup)
    }

    /// Whether `sup` is a reflexive-transitive supertype of `sub`, by id.
    fn reaches(&self, sub: usize, sup: usize) -> bool {
        let Some(target) = self.nodes.get(sup) else { return false };
        if self.index.get(ROOT_TYPE) == Some(&sup) {
            return true;
        }
        let below = |id: usize| self.nodes.get(id).is_some_and(|n| target.enter <= n.enter && n.exit <= target.exit);
        let mut seen: BTreeSet<usize> = BTreeSet::new();
        let mut stack = vec![sub];
        while let Some(at) = stack.pop() {
            if below(at) {
                return true;
            }
            // Every ancestor off the forest path is reached through an `extra` edge of a forest
            // ancestor-or-self of `at`.
            let mut with_extra = self.nodes.get(at).and_then(|n| n.next_extra);
            while let Some(id) = with_extra {
                if !seen.insert(id) {
                    break;
                }
                let Some(node) = self.nodes.get(id) else { break };
                stack.extend(node.extra.iter().copied());
                with_extra = node.parent.and_then(|p| self.nodes.get(p)).and_then(|p| p.next_extra);
            }
        }
        false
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

    /// The reflexive-transitive supertypes of a type, sorted by name (none for an unknown type),
    /// computed on each call in time linear in their number.
    pub fn ancestors(&self, name: &str) -> impl Iterator<Item = &str> {
        let mut found: BTreeSet<&str> = BTreeSet::new();
        if let Some((name, _)) = self.supers.get_key_value(name) {
            let mut stack = vec![name.as_str()];
            while let Some(at) = stack.pop() {
                if found.insert(at) {
                    stack.extend(self.direct_supers(at).iter().map(String::as_str));
                }
            }
            found.insert(ROOT_TYPE);
        }
        found.into_iter()
    }
}

/// The types on a cycle of supertype edges (strongly connected components with more than one
/// type, or a type that is its own direct supertype), by Tarjan's algorithm without recursion.
fn cycle_members(up: &[Vec<usize>]) -> BTreeSet<usize> {
    let n = up.len();
    let mut number: Vec<Option<usize>> = vec![None; n];
    let mut low = vec![0usize; n];
    let mut on_stack = vec![false; n];
    let mut stack: Vec<usize> = Vec::new();
    let mut cyclic = BTreeSet::new();
    let mut counter = 0usize;
    for start in 0..n {
        if number.get(start).copied().flatten().is_some() {
            continue;
        }
        let mut work: Vec<(usize, usize)> = vec![(start, 0)];
        while let Some(top) = work.last_mut() {
            let (at, next) = *top;
            top.1 += 1;
            if next == 0 && number.get(at).copied().flatten().is_none() {
                if let Some(slot) = number.get_mut(at) {
                    *slot = Some(counter);
                }
                if let Some(slot) = low.get_mut(at) {
                    *slot = counter;
                }
                counter += 1;
                stack.push(at);
                if let Some(slot) = on_stack.get_mut(at) {
                    *slot = true;
                }
            }
            let edge = up.get(at).and_then(|e| e.get(next)).copied();
            match edge {
                Some(to) => match number.get(to).copied().flatten() {
                    None => work.push((to, 0)),
                    Some(to_number) if on_stack.get(to).copied().unwrap_or(false) => {
                        let current = low.get(at).copied().unwrap_or(0);
                        if let Some(slot) = low.get_mut(at) {
                            *slot = current.min(to_number);
                        }
                    }
                    Some(_) => {}
                },
                None => {
                    work.pop();
                    let at_low = low.get(at).copied().unwrap_or(0);
                    if let Some(&(parent, _)) = work.last() {
                        let parent_low = low.get(parent).copied().unwrap_or(0);
                        if let Some(slot) = low.get_mut(parent) {
                            *slot = parent_low.min(at_low);
                        }
                    }
                    if number.get(at).copied().flatten() == Some(at_low) {
                        let mut component = Vec::new();
                        while let Some(member) = stack.pop() {
                            if let Some(slot) = on_stack.get_mut(member) {
                                *slot = false;
                            }
                            component.push(member);
                            if member == at {
                                break;
                            }
                        }
                        let self_loop = up.get(at).is_some_and(|e| e.contains(&at));
                        if component.len() > 1 || self_loop {
                            cyclic.extend(component);
                        }
                    }
                }
            }
        }
    }
    cyclic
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

    /// Subtyping against the closure computed the obvious way, on pseudo-random hierarchies
    /// with multiple inheritance and cycles.
    #[test]
    fn subtyping_agrees_with_the_closure() {
        let mut seed = 7u64;
        let mut next = |bound: u64| {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 33) % bound
        };
        for _ in 0..200 {
            let n = 1 + next(12) as usize;
            let pairs: Vec<(String, Vec<String>)> = (0..n)
                .map(|i| {
                    let supers = (0..next(3)).map(|_| format!("t{}", next(n as u64))).collect();
                    (format!("t{i}"), supers)
                })
                .collect();
            let (types, cyclic) = TypeTable::new(&pairs);
            let direct: BTreeMap<&str, Vec<&str>> =
                pairs.iter().map(|(n, s)| (n.as_str(), s.iter().map(String::as_str).collect())).collect();
            let closure = |from: &str| {
                let mut seen = BTreeSet::new();
                let mut stack: Vec<&str> = direct.get(from).cloned().unwrap_or_default();
                while let Some(at) = stack.pop() {
                    if seen.insert(at) {
                        stack.extend(direct.get(at).cloned().unwrap_or_default());
                    }
                }
                seen
            };
            for (a, _) in &pairs {
                let up = closure(a);
                assert_eq!(cyclic.contains(a), up.contains(a.as_str()), "{pairs:?} {a}");
                assert!(types.is_subtype(a, ROOT_TYPE));
                for (b, _) in &pairs {
                    assert_eq!(types.is_subtype(a, b), a == b || up.contains(b.as_str()), "{pairs:?}: {a} <: {b}");
                }
                let mut expected: Vec<&str> = up.iter().copied().chain([a.as_str(), ROOT_TYPE]).collect();
                expected.sort();
                expected.dedup();
                assert_eq!(types.ancestors(a).collect::<Vec<_>>(), expected);
            }
        }
    }

    #[test]
    fn a_deep_chain_costs_linear_memory() {
        let pairs: Vec<(String, Vec<String>)> = (0..100_000)
            .map(|i| (format!("t{i}"), if i == 0 { Vec::new() } else { vec![format!("t{}", i - 1)] }))
            .collect();
        let (types, cyclic) = TypeTable::new(&pairs);
        assert!(cyclic.is_empty());
        assert!(types.nodes.iter().all(|node| node.extra.is_empty()), "a chain is its own forest");
        assert!(types.is_subtype("t99999", "t0"));
        assert!(!types.is_subtype("t0", "t99999"));
    }
}
