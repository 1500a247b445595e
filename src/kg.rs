//! The knowledge graph: entities, types, predicates, facts, actions, auxiliaries and rules.
//!
//! Nodes are typed ([`NodeKind`]) and named; edges carry a [`Relation`]. The graph holds the
//! domain's vocabulary, the default (first) member of every problem family and the rules; the
//! node and edge kinds are documented in docs/reference/knowledge-graph.md. Ids are newtypes
//! over petgraph indices so that ids of different graphs are not mixed up with plain integers.

pub mod build;
pub mod dataset;

use std::collections::BTreeMap;

use petgraph::stable_graph::{EdgeIndex, NodeIndex, StableGraph};
use petgraph::visit::EdgeRef;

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
    /// An object declared by a problem (its default member).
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
}

impl NodeKind {
    /// The prefix of the node's name in dumps and triples.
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

/// What an edge says.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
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
    /// reified fact → its argument at this 1-based position.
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
    Decides(&'static str),
    /// rule → a predicate, constant or object its condition mentions.
    Mentions,
    /// problem → an object of its default member.
    Declares,
    /// constant or object → its alias in the problem's default member.
    AliasedAs,
}

impl Relation {
    /// The relation as written in dumps and triples.
    pub fn text(&self) -> String {
        match self {
            Relation::IsA => "is_a".to_string(),
            Relation::HasType => "has_type".to_string(),
            Relation::Init(pred) => format!("init:{pred}"),
            Relation::Goal(pred) => format!("goal:{pred}"),
            Relation::GoalNot(pred) => format!("goal_not:{pred}"),
            Relation::Arg(position) => format!("arg{position}"),
            Relation::Pre => "pre".to_string(),
            Relation::Adds => "adds".to_string(),
            Relation::Deletes => "deletes".to_string(),
            Relation::Uses => "uses".to_string(),
            Relation::Shares => "shares".to_string(),
            Relation::Prepares => "prepares".to_string(),
            Relation::Decides(verdict) => format!("decides:{verdict}"),
            Relation::Mentions => "mentions".to_string(),
            Relation::Declares => "declares".to_string(),
            Relation::AliasedAs => "aliased_as".to_string(),
        }
    }
}

/// The knowledge graph of one domain together with its problems and rule files.
#[derive(Debug, Default)]
pub struct KnowledgeGraph {
    graph: StableGraph<Node, Relation>,
    index: BTreeMap<NodeKind, BTreeMap<String, NodeId>>,
    summary: Vec<String>,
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
        let mut triples: Vec<(String, String, String)> = self
            .graph
            .edge_indices()
            .filter_map(|e| {
                let (source, target) = self.graph.edge_endpoints(e)?;
                let relation = self.graph.edge_weight(e)?;
                Some((self.key(NodeId(source)), relation.text(), self.key(NodeId(target))))
            })
            .collect();
        triples.sort();
        triples.dedup();
        triples
    }

    /// A short human summary: counts of types, predicates, actions, auxiliaries, members, rules.
    pub fn summary(&self) -> String {
        self.summary.join("\n")
    }
}
