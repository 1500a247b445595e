//! The knowledge graph: entities, types, predicates, facts, actions, auxiliaries and rules.

/// The knowledge graph of one domain together with its problems and rule files.
#[derive(Debug, Default)]
pub struct KnowledgeGraph {}

impl KnowledgeGraph {
    /// A stable, sorted text dump (for snapshots).
    pub fn dump(&self) -> String {
        String::new()
    }

    /// head/relation/tail triples, sorted.
    pub fn triples(&self) -> Vec<(String, String, String)> {
        Vec::new()
    }

    /// A short human summary: counts of types, predicates, actions, auxiliaries, members, rules.
    pub fn summary(&self) -> String {
        String::new()
    }
}
