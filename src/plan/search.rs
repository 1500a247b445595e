//! Forward state-space search over a ground task: breadth-first, A* and greedy best-first.
//!
//! States are fact bitsets. Breadth-first search expands in FIFO order and generates children in
//! ground action order (domain declaration order, then parameter bindings in object order), so
//! its plans are deterministic. A* orders by f = g + h, then lower h, then insertion order; greedy
//! best-first by h, then insertion order.

pub mod heuristic;

use std::cmp::Ordering;
use std::collections::hash_map::Entry;
use std::collections::{BinaryHeap, HashMap, VecDeque};
use std::time::{Duration, Instant};

use crate::plan::ground::Task;
use crate::plan::Step;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Algorithm {
    Bfs,
    Astar,
    Gbfs,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Heuristic {
    /// 0 everywhere (A* becomes uniform-cost search; admissible).
    Blind,
    /// h_max over the delete relaxation (admissible).
    Hmax,
    /// h_add over the delete relaxation (not admissible).
    Hadd,
    /// h_FF: a relaxed plan's cost (not admissible).
    Hff,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Options {
    pub algorithm: Algorithm,
    pub heuristic: Heuristic,
    /// Stop after expanding this many nodes.
    pub budget_nodes: Option<u64>,
    /// Stop after this much wall-clock time.
    pub budget_time: Option<Duration>,
}

impl Default for Options {
    fn default() -> Options {
        Options { algorithm: Algorithm::Bfs, heuristic: Heuristic::Blind, budget_nodes: None, budget_time: None }
    }
}

#[derive(Clone, Debug, Default, PartialEq)]
pub struct Stats {
    pub expanded: u64,
    pub generated: u64,
    pub seconds: f64,
}

#[derive(Clone, Debug, PartialEq)]
pub enum Outcome {
    Found {
        plan: Vec<Step>,
        cost: f64,
        stats: Stats,
    },
    /// The reachable state space (after dead-end pruning by an infinite heuristic) has no goal.
    Unsolvable {
        stats: Stats,
    },
    Budget {
        stats: Stats,
    },
}

impl Outcome {
    pub fn stats(&self) -> &Stats {
        match self {
            Outcome::Found { stats, .. } | Outcome::Unsolvable { stats } | Outcome::Budget { stats } => stats,
        }
    }
}

/// A search node: its state, how it was reached and its path cost.
struct Node {
    state: Vec<u64>,
    parent: Option<usize>,
    action: usize,
    g: f64,
}

/// An open-list entry, ordered so that `BinaryHeap` pops the smallest (key, tie, seq).
struct Open {
    key: f64,
    tie: f64,
    seq: u64,
    node: usize,
}

impl PartialEq for Open {
    fn eq(&self, other: &Open) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}
impl Eq for Open {}
impl PartialOrd for Open {
    fn partial_cmp(&self, other: &Open) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Open {
    fn cmp(&self, other: &Open) -> Ordering {
        other.key.total_cmp(&self.key).then(other.tie.total_cmp(&self.tie)).then(other.seq.cmp(&self.seq))
    }
}

struct Budget {
    start: Instant,
    nodes: Option<u64>,
    time: Option<Duration>,
}

impl Budget {
    fn exhausted(&self, stats: &Stats) -> bool {
        self.nodes.is_some_and(|n| stats.expanded >= n)
            || (stats.expanded % 256 == 0 && self.time.is_some_and(|t| self.start.elapsed() >= t))
    }
}

/// Searches the task for a plan.
pub fn search(task: &Task, options: &Options) -> Outcome {
    let budget = Budget { start: Instant::now(), nodes: options.budget_nodes, time: options.budget_time };
    let mut stats = Stats::default();
    let finish = |stats: &mut Stats| stats.seconds = budget.start.elapsed().as_secs_f64();
    if !task.goal_possible {
        finish(&mut stats);
        return Outcome::Unsolvable { stats };
    }
    let result = match options.algorithm {
        Algorithm::Bfs => bfs(task, &budget, &mut stats),
        Algorithm::Astar | Algorithm::Gbfs => best_first(task, options, &budget, &mut stats),
    };
    finish(&mut stats);
    match result {
        Some(Some((plan, cost))) => Outcome::Found { plan, cost, stats },
        Some(None) => Outcome::Unsolvable { stats },
        None => Outcome::Budget { stats },
    }
}

type Found = Option<Option<(Vec<Step>, f64)>>;

fn extract(task: &Task, nodes: &[Node], mut at: usize) -> (Vec<Step>, f64) {
    let mut plan = Vec::new();
    let cost = nodes.get(at).map_or(0.0, |n| n.g);
    while let Some(node) = nodes.get(at) {
        let Some(parent) = node.parent else { break };
        if let Some(action) = task.actions.get(node.action) {
            plan.push(Step { action: action.name.clone(), args: action.args.clone() });
        }
        at = parent;
    }
    plan.reverse();
    (plan, cost)
}

/// Breadth-first search with the goal test on generation (equivalent to testing on expansion in
/// FIFO order, but without expanding the goal's siblings).
fn bfs(task: &Task, budget: &Budget, stats: &mut Stats) -> Found {
    let init = task.init_state();
    let mut nodes = vec![Node { state: init.clone(), parent: None, action: 0, g: 0.0 }];
    if task.is_goal(&init) {
        return Some(Some(extract(task, &nodes, 0)));
    }
    let mut seen: HashMap<Vec<u64>, ()> = HashMap::new();
    seen.insert(init, ());
    let mut queue = VecDeque::from([0usize]);
    while let Some(at) = queue.pop_front() {
        if budget.exhausted(stats) {
            return None;
        }
        stats.expanded += 1;
        let (state, g) = match nodes.get(at) {
            Some(node) => (node.state.clone(), node.g),
            None => continue,
        };
        for (index, action) in task.actions.iter().enumerate() {
            if !task.applicable(action, &state) {
                continue;
            }
            let next = task.apply(action, &state);
            stats.generated += 1;
            if let Entry::Vacant(slot) = seen.entry(next.clone()) {
                slot.insert(());
                let goal = task.is_goal(&next);
                nodes.push(Node { state: next, parent: Some(at), action: index, g: g + action.cost });
                let id = nodes.len() - 1;
                if goal {
                    return Some(Some(extract(task, &nodes, id)));
                }
                queue.push_back(id);
            }
        }
    }
    Some(None)
}

fn h(task: &Task, state: &[u64], which: Heuristic) -> f64 {
    match which {
        Heuristic::Blind => 0.0,
        Heuristic::Hmax => heuristic::h_combine(task, state, heuristic::Combine::Max),
        Heuristic::Hadd => heuristic::h_combine(task, state, heuristic::Combine::Sum),
        Heuristic::Hff => heuristic::h_ff(task, state),
    }
}

/// A* (f = g + h, ties by lower h, then FIFO) or greedy best-first (h, then FIFO). A* reopens
/// states reached again more cheaply; greedy search keeps the first path to each state.
fn best_first(task: &Task, options: &Options, budget: &Budget, stats: &mut Stats) -> Found {
    let astar = options.algorithm == Algorithm::Astar;
    let init = task.init_state();
    let h0 = h(task, &init, options.heuristic);
    if !h0.is_finite() {
        return Some(None);
    }
    let mut nodes = vec![Node { state: init.clone(), parent: None, action: 0, g: 0.0 }];
    let mut best: HashMap<Vec<u64>, f64> = HashMap::new();
    best.insert(init, 0.0);
    let mut seq = 0u64;
    let mut open = BinaryHeap::new();
    open.push(Open { key: h0, tie: if astar { h0 } else { 0.0 }, seq, node: 0 });
    while let Some(entry) = open.pop() {
        let (state, g) = match nodes.get(entry.node) {
            Some(node) => (node.state.clone(), node.g),
            None => continue,
        };
        if best.get(&state).is_some_and(|b| *b < g) {
            continue;
        }
        if task.is_goal(&state) {
            return Some(Some(extract(task, &nodes, entry.node)));
        }
        if budget.exhausted(stats) {
            return None;
        }
        stats.expanded += 1;
        for (index, action) in task.actions.iter().enumerate() {
            if !task.applicable(action, &state) {
                continue;
            }
            let next = task.apply(action, &state);
            stats.generated += 1;
            let g2 = g + action.cost;
            let better = match best.get(&next) {
                None => true,
                Some(old) => astar && g2 < *old,
            };
            if !better {
                continue;
            }
            let hv = h(task, &next, options.heuristic);
            best.insert(next.clone(), g2);
            if !hv.is_finite() {
                continue;
            }
            nodes.push(Node { state: next, parent: Some(entry.node), action: index, g: g2 });
            seq += 1;
            let (key, tie) = if astar { (g2 + hv, hv) } else { (hv, 0.0) };
            open.push(Open { key, tie, seq, node: nodes.len() - 1 });
        }
    }
    Some(None)
}
