//! The knowledge graph: entities, types, predicates, facts, actions, auxiliaries and rules.
//!
//! Nodes are typed ([`NodeKind`]) and named; edges carry a [`Relation`]. A unit's graph
//! ([`build::unit`]) holds the domain's vocabulary, the actions, auxiliaries, rules and problems;
//! a member's graph ([`build::member`]) adds one family member's objects, facts, bodies and
//! aliases to it, for any member of any problem. The CARL export's dataset-level graph is
//! [`dataset::DatasetGraph`]. The node and edge kinds are documented in
//! docs/reference/knowledge-graph.md. Ids are newtypes over petgraph indices so that ids of
//! different graphs are not mixed up with plain integers.

pub mod build;
pub mod dataset;

use std::collections::BTreeMap;

use petgraph::stable_graph::{EdgeIndex, NodeIndex, StableGraph};
use petgraph::visit::EdgeRef;
use serde::Serialize;

/// A node of a [`KnowledgeGraph`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct NodeId(pub NodeIndex);

/// An edge of a [`KnowledgeGraph`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct EdgeId(pub EdgeIndex);

/// What a node stands for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum NodeKind {
    Type,
    /// A domain constant (exists in every problem).
    Constant,
    /// An object declared by a problem (in the member the graph holds).
    Object,
    Predicate,
    Action,
    Auxiliary,
    Rule,
    Problem,
    /// A reified fact of arity 3 or more (binary and unary facts are plain edges).
    Fact,
    /// A dataset name given by a problem's `alias` item (`alias:table_south`).
    Alias,
    /// A rigid body of a member's scene (`body:dining_table`).
    Body,
}

impl NodeKind {
    /// Every kind, in the order of the documentation's table.
    pub const ALL: [NodeKind; 11] = [
        NodeKind::Type,
        NodeKind::Constant,
        NodeKind::Object,
        NodeKind::Predicate,
        NodeKind::Action,
        NodeKind::Auxiliary,
        NodeKind::Rule,
        NodeKind::Problem,
        NodeKind::Fact,
        NodeKind::Alias,
        NodeKind::Body,
    ];

    /// The prefix of the node's name in dumps, triples and JSON.
    pub fn prefix(self) -> &'static str {
        match self {
            NodeKind::Type => "type",
            NodeKind::Constant => "const",
            NodeKind::Object => "object",
            NodeKind::Predicate => "pred",
            NodeKind::Action => "action",
            NodeKind::Auxiliary => "aux",
            NodeKind::Rule => "rule",
            NodeKind::Problem => "problem",
            NodeKind::Fact => "fact",
            NodeKind::Alias => "alias",
            NodeKind::Body => "body",
        }
    }
}

/// A node: its kind and name (a fact node's name is `problem/init/p(a, b, c)`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Node {
    pub kind: NodeKind,
    pub name: String,
}

impl Node {
    /// `type:item`, `pred:on`, `rule:far_goal`.
    pub fn key(&self) -> String {
        format!("{}:{}", self.kind.prefix(), self.name)
    }
}

/// A rule's verdict about its auxiliary, as the graph records it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Verdict {
    Use,
    Avoid,
}

impl Verdict {
    /// `use`, `avoid`.
    pub fn name(self) -> &'static str {
        match self {
            Verdict::Use => "use",
            Verdict::Avoid => "avoid",
        }
    }
}

/// What an edge says: a closed set of relations, named by [`Relation::name`]; a fact relation
/// also carries its predicate, an argument its position and a decision its verdict.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Relation {
    /// type → direct supertype (root types → `object`).
    IsA,
    /// constant/object/auxiliary → its type.
    HasType,
    /// A fact of the initial state: `a -init:on-> b`, `a -init:p-> pred:p`, `fact -init:p-> pred:p`.
    Init(String),
    /// A positive goal fact, shaped like [`Relation::Init`].
    Goal(String),
    /// A negated goal fact, shaped like [`Relation::Init`].
    GoalNot(String),
    /// reified fact → its argument at this 1-based position; predicate or action → the type of
    /// its parameter at this position.
    Arg(usize),
    /// action → a predicate its precondition (or an effect filter) mentions.
    Pre,
    /// action → a predicate it adds.
    Adds,
    /// action → a predicate it deletes.
    Deletes,
    /// auxiliary → an action of its `using` subset.
    Uses,
    /// auxiliary → an action through which it shares responsibility.
    Shares,
    /// auxiliary → a predicate its preparing sub-goal mentions.
    Prepares,
    /// rule → the auxiliary it decides about, with the verdict (`decides:use`).
    Decides(Verdict),
    /// rule → a predicate, constant or object its condition mentions; problem → a predicate its
    /// facts mention (in any member).
    Mentions,
    /// problem → an object of the member the graph holds.
    Declares,
    /// problem → the type of objects an `object` item declares (in any member).
    DeclaresType,
    /// action, auxiliary, rule or problem → the type of a variable it quantifies over
    /// (`forall`, `exists`, `count`).
    Binds,
    /// constant or object → its alias in the member; a body → its alias when no object or
    /// constant has the body's name.
    AliasedAs,
    /// object or constant → the body of the same name in the member's scene.
    HasBody,
    /// body → the body it rests on.
    RestsOn,
}

impl Relation {
    /// The relation's name: the whole text of a plain relation, the part before `:` of a fact
    /// or decision (`init:on`, `decides:use`), the part before the position of an argument.
    /// Every relation name of dumps, triples and JSON is spelled here and only here.
    pub fn name(&self) -> &'static str {
        match self {
            Relation::IsA => "is_a",
            Relation::HasType => "has_type",
            Relation::Init(_) => "init",
            Relation::Goal(_) => "goal",
            Relation::GoalNot(_) => "goal_not",
            Relation::Arg(_) => "arg",
            Relation::Pre => "pre",
            Relation::Adds => "adds",
            Relation::Deletes => "deletes",
            Relation::Uses => "uses",
            Relation::Shares => "shares",
            Relation::Prepares => "prepares",
            Relation::Decides(_) => "decides",
            Relation::Mentions => "mentions",
            Relation::Declares => "declares",
            Relation::DeclaresType => "declares_type",
            Relation::Binds => "binds",
            Relation::AliasedAs => "aliased_as",
            Relation::HasBody => "has_body",
            Relation::RestsOn => "rests_on",
        }
    }

    /// The relation as written in dumps and triples: `is_a`, `init:on`, `arg2`, `decides:use`.
    pub fn text(&self) -> String {
        let name = self.name();
        match self {
            Relation::Init(pred) | Relation::Goal(pred) | Relation::GoalNot(pred) => format!("{name}:{pred}"),
            Relation::Arg(position) => format!("{name}{position}"),
            Relation::Decides(verdict) => format!("{name}:{}", verdict.name()),
            _ => name.to_string(),
        }
    }
}

/// The knowledge graph of one domain together with its problems and rule files, and of the
/// family members added to it.
#[derive(Clone, Debug, Default)]
pub struct KnowledgeGraph {
    graph: StableGraph<Node, Relation>,
    index: BTreeMap<NodeKind, BTreeMap<String, NodeId>>,
    summary: Vec<String>,
    /// Names rule conditions mention that are no constant, with their rule: whether such a
    /// name is an object depends on the member, so adding a member links the rule to it.
    rule_names: Vec<(NodeId, String)>,
}

/// The JSON form of a graph: nodes sorted by key, edges sorted as [`KnowledgeGraph::triples`].
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GraphJson {
    pub nodes: Vec<NodeJson>,
    pub edges: Vec<EdgeJson>,
}

/// One node of [`GraphJson`]: `{"id": "type:item", "kind": "type", "name": "item"}`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct NodeJson {
    /// `KIND:NAME`, as in dumps; edges refer to nodes by it.
    pub id: String,
    /// The kind's prefix (`type`, `const`, `pred`, …).
    pub kind: &'static str,
    pub name: String,
}

/// One edge of [`GraphJson`]: the relation's text and, apart, its kind and parameter.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct EdgeJson {
    pub from: String,
    /// As in dumps and triples: `init:on`, `arg2`, `decides:use`.
    pub relation: String,
    /// The relation's name without its predicate, position or verdict: `init`, `arg`, `decides`, …
    pub kind: &'static str,
    /// The predicate of a fact relation (`init`, `goal`, `goal_not`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub predicate: Option<String>,
    /// The 1-based position of an `arg` relation.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub position: Option<usize>,
    /// The verdict of a `decides` relation.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub verdict: Option<&'static str>,
    pub to: String,
}

impl KnowledgeGraph {
    /// The node of this kind and name, adding it if it is new.
    pub fn add_node(&mut self, kind: NodeKind, name: &str) -> NodeId {
        if let Some(id) = self.node(kind, name) {
            return id;
        }
        let id = NodeId(self.graph.add_node(Node { kind, name: name.to_string() }));
        self.index.entry(kind).or_default().insert(name.to_string(), id);
        id
    }

    /// Adds an edge unless the same edge already exists.
    pub fn add_edge(&mut self, from: NodeId, relation: Relation, to: NodeId) -> EdgeId {
        if let Some(edge) = self.graph.edges_connecting(from.0, to.0).find(|e| *e.weight() == relation) {
            return EdgeId(edge.id());
        }
        EdgeId(self.graph.add_edge(from.0, to.0, relation))
    }

    /// Looks a node up by kind and name.
    pub fn node(&self, kind: NodeKind, name: &str) -> Option<NodeId> {
        self.index.get(&kind).and_then(|names| names.get(name)).copied()
    }

    /// The data of a node.
    pub fn node_data(&self, id: NodeId) -> Option<&Node> {
        self.graph.node_weight(id.0)
    }

    /// Every node of a kind, sorted by name.
    pub fn nodes_of(&self, kind: NodeKind) -> impl Iterator<Item = (NodeId, &str)> + '_ {
        self.index.get(&kind).into_iter().flat_map(|names| names.iter().map(|(name, id)| (*id, name.as_str())))
    }

    /// The outgoing edges of a node: relation and target, sorted by target key then relation.
    pub fn out_edges(&self, id: NodeId) -> Vec<(&Relation, NodeId)> {
        let mut edges: Vec<(&Relation, NodeId)> =
            self.graph.edges(id.0).map(|e| (e.weight(), NodeId(e.target()))).collect();
        edges.sort_by_key(|(relation, target)| (self.key(*target), relation.text()));
        edges
    }

    /// The incoming edges of a node: source and relation, sorted by source key then relation.
    pub fn in_edges(&self, id: NodeId) -> Vec<(NodeId, &Relation)> {
        let mut edges: Vec<(NodeId, &Relation)> = self
            .graph
            .edges_directed(id.0, petgraph::Direction::Incoming)
            .map(|e| (NodeId(e.source()), e.weight()))
            .collect();
        edges.sort_by_key(|(source, relation)| (self.key(*source), relation.text()));
        edges
    }

    /// Whether the node of this kind and name exists and has an incoming edge whose relation
    /// `refers` accepts (the lints' question "does anything refer to it?").
    pub fn is_referred_to(&self, kind: NodeKind, name: &str, refers: impl Fn(&Relation) -> bool) -> bool {
        self.node(kind, name).is_some_and(|id| {
            self.graph.edges_directed(id.0, petgraph::Direction::Incoming).any(|edge| refers(edge.weight()))
        })
    }

    /// The number of nodes and edges.
    pub fn size(&self) -> (usize, usize) {
        (self.graph.node_count(), self.graph.edge_count())
    }

    fn key(&self, id: NodeId) -> String {
        self.graph.node_weight(id.0).map(Node::key).unwrap_or_default()
    }

    pub(crate) fn set_summary(&mut self, lines: Vec<String>) {
        self.summary = lines;
    }

    /// A stable, sorted text dump (for snapshots): the nodes, then the edges as triples.
    pub fn dump(&self) -> String {
        let mut nodes: Vec<String> = self.graph.node_weights().map(Node::key).collect();
        nodes.sort();
        let mut out = format!("nodes ({}):\n", nodes.len());
        for node in nodes {
            out.push_str("  ");
            out.push_str(&node);
            out.push('\n');
        }
        let triples = self.triples();
        out.push_str(&format!("edges ({}):\n", triples.len()));
        for (head, relation, tail) in triples {
            out.push_str(&format!("  {head} -{relation}-> {tail}\n"));
        }
        out
    }

    /// head/relation/tail triples, sorted.
    pub fn triples(&self) -> Vec<(String, String, String)> {
        let mut triples: Vec<(String, String, String)> =
            self.edges().into_iter().map(|(head, relation, tail)| (head, relation.text(), tail)).collect();
        triples.sort();
        triples.dedup();
        triples
    }

    /// Every edge as (head key, relation, tail key), unsorted.
    fn edges(&self) -> Vec<(String, &Relation, String)> {
        self.graph
            .edge_indices()
            .filter_map(|e| {
                let (source, target) = self.graph.edge_endpoints(e)?;
                let relation = self.graph.edge_weight(e)?;
                Some((self.key(NodeId(source)), relation, self.key(NodeId(target))))
            })
            .collect()
    }

    /// The graph as JSON data: the nodes sorted by key, the edges in the order of
    /// [`KnowledgeGraph::triples`].
    pub fn json(&self) -> GraphJson {
        let mut nodes: Vec<NodeJson> = self
            .graph
            .node_weights()
            .map(|node| NodeJson { id: node.key(), kind: node.kind.prefix(), name: node.name.clone() })
            .collect();
        nodes.sort_by(|a, b| a.id.cmp(&b.id));
        let mut edges: Vec<EdgeJson> = self
            .edges()
            .into_iter()
            .map(|(from, relation, to)| EdgeJson {
                from,
                relation: relation.text(),
                kind: relation.name(),
                predicate: match relation {
                    Relation::Init(pred) | Relation::Goal(pred) | Relation::GoalNot(pred) => Some(pred.clone()),
                    _ => None,
                },
                position: match relation {
                    Relation::Arg(position) => Some(*position),
                    _ => None,
                },
                verdict: match relation {
                    Relation::Decides(verdict) => Some(verdict.name()),
                    _ => None,
                },
                to,
            })
            .collect();
        edges.sort_by(|a, b| (&a.from, &a.relation, &a.to).cmp(&(&b.from, &b.relation, &b.to)));
        edges.dedup();
        GraphJson { nodes, edges }
    }

    /// A short human summary: counts of types, predicates, actions, auxiliaries, members, rules.
    pub fn summary(&self) -> String {
        self.summary.join("\n")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const DOC: &str = include_str!("../docs/reference/knowledge-graph.md");

    /// One of each relation; the match makes a new variant fail to compile until it is listed.
    fn every_relation() -> Vec<Relation> {
        let all = vec![
            Relation::IsA,
            Relation::HasType,
            Relation::Init("on".into()),
            Relation::Goal("on".into()),
            Relation::GoalNot("on".into()),
            Relation::Arg(2),
            Relation::Pre,
            Relation::Adds,
            Relation::Deletes,
            Relation::Uses,
            Relation::Shares,
            Relation::Prepares,
            Relation::Decides(Verdict::Use),
            Relation::Mentions,
            Relation::Declares,
            Relation::DeclaresType,
            Relation::Binds,
            Relation::AliasedAs,
            Relation::HasBody,
            Relation::RestsOn,
        ];
        for relation in &all {
            match relation {
                Relation::IsA
                | Relation::HasType
                | Relation::Init(_)
                | Relation::Goal(_)
                | Relation::GoalNot(_)
                | Relation::Arg(_)
                | Relation::Pre
                | Relation::Adds
                | Relation::Deletes
                | Relation::Uses
                | Relation::Shares
                | Relation::Prepares
                | Relation::Decides(_)
                | Relation::Mentions
                | Relation::Declares
                | Relation::DeclaresType
                | Relation::Binds
                | Relation::AliasedAs
                | Relation::HasBody
                | Relation::RestsOn => {}
            }
        }
        all
    }

    #[test]
    fn relation_texts_are_the_name_and_its_parameter() {
        let texts: Vec<String> = every_relation().iter().map(Relation::text).collect();
        assert_eq!(texts[2], "init:on");
        assert_eq!(texts[4], "goal_not:on");
        assert_eq!(texts[5], "arg2");
        assert_eq!(texts[12], "decides:use");
        assert_eq!(Relation::Decides(Verdict::Avoid).text(), "decides:avoid");
        let names: std::collections::BTreeSet<&str> = every_relation().iter().map(Relation::name).collect();
        assert_eq!(names.len(), every_relation().len(), "two relations share a name");
    }

    #[test]
    fn every_kind_and_relation_is_documented() {
        for kind in NodeKind::ALL {
            assert!(DOC.contains(&format!("`{}:", kind.prefix())), "node kind `{}` is not documented", kind.prefix());
        }
        for relation in every_relation() {
            let written = match relation {
                Relation::Init(_) | Relation::Goal(_) | Relation::GoalNot(_) => format!("`{}:P`", relation.name()),
                Relation::Arg(_) => "`argN`".to_string(),
                _ => format!("`{}", relation.text()),
            };
            assert!(DOC.contains(&written), "relation {written} is not documented");
        }
    }
}
