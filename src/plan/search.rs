//! Forward state-space search over a ground task: breadth-first, A* and greedy best-first.
//!
//! States are fact bitsets stored in one arena ([`states::States`]); successors come from an
//! index of actions by one precondition fact ([`successor::Successors`]), always in ground action
//! order. Breadth-first search expands in FIFO order and generates children in ground action order
//! (domain declaration order, then parameter bindings in object order), so its plans are
//! deterministic. A* orders by f = g + h, then lower h, then insertion order. Greedy best-first
//! with h_FF is lazy (children are queued under their parent's value and evaluated when popped)
//! and alternates between all successors and the preferred ones (the relaxed plan's actions);
//! with the other heuristics it evaluates children on generation and orders by h, then insertion
//! order. A* with LM-cut searches the task's projection onto what can matter for the goal
//! ([`relevance`]). docs/reference/planning.md states the tie-breaking.

pub mod heuristic;
pub mod lmcut;
mod memory;
pub mod relaxed;
pub mod relevance;
mod states;
mod successor;

use std::cmp::Ordering;
use std::collections::{BinaryHeap, VecDeque};
use std::time::{Duration, Instant};

use serde::{Deserialize, Serialize};

use crate::model::Step;
use crate::plan::ground::{apply_into, Task};
use lmcut::LmCut;
use relaxed::{Combine, Relaxed};
use states::States;
use successor::Successors;

/// The start of each bucket in a flat array holding `counts[i]` entries for bucket `i`, and the
/// array's length: the index layout the successor generator and the relaxed exploration share.
fn bucket_starts(counts: &[u32]) -> (Vec<u32>, u32) {
    let mut starts = Vec::with_capacity(counts.len());
    let mut total = 0u32;
    for c in counts {
        starts.push(total);
        total += c;
    }
    (starts, total)
}

/// `(bucket, item)` pairs grouped by bucket in one flat array (the layout of [`bucket_starts`]):
/// bucket `b`'s items are `items[starts[b]..starts[b + 1]]`, in the order given; a pair whose
/// bucket is `buckets` or more is left out.
fn group_by_bucket<I: Iterator<Item = (usize, u32)> + Clone>(buckets: usize, pairs: I) -> (Vec<u32>, Vec<u32>) {
    let mut counts = vec![0u32; buckets + 1];
    for (bucket, _) in pairs.clone() {
        if let Some(c) = counts.get_mut(bucket).filter(|_| bucket < buckets) {
            *c += 1;
        }
    }
    let (starts, total) = bucket_starts(&counts);
    let mut fill = starts.clone();
    let mut items = vec![0u32; total as usize];
    for (bucket, item) in pairs {
        if let Some(at) = fill.get_mut(bucket).filter(|_| bucket < buckets) {
            if let Some(slot) = items.get_mut(*at as usize) {
                *slot = item;
            }
            *at += 1;
        }
    }
    (starts, items)
}

/// The facts a state bitset holds, in increasing order.
fn facts_of(state: &[u64]) -> impl Iterator<Item = usize> + '_ {
    state.iter().enumerate().flat_map(|(w, word)| {
        let mut bits = *word;
        std::iter::from_fn(move || {
            (bits != 0).then(|| {
                let fact = w * 64 + bits.trailing_zeros() as usize;
                bits &= bits - 1;
                fact
            })
        })
    })
}

/// A search algorithm; serialised as `--search` spells it (plan reports and dataset rows).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Algorithm {
    Bfs,
    Astar,
    Gbfs,
}

/// A heuristic; serialised as `--heuristic` spells it (plan reports and dataset rows).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Heuristic {
    /// 0 everywhere (A* becomes uniform-cost search; admissible).
    Blind,
    /// h_max over the delete relaxation (admissible).
    Hmax,
    /// h_add over the delete relaxation (not admissible).
    Hadd,
    /// h_FF: a relaxed plan's cost (not admissible).
    Hff,
    /// LM-cut: a cost partitioning over landmark cuts of h_max's justification graph
    /// (admissible, and at least h_max).
    Lmcut,
}

impl Algorithm {
    /// The name `--search` spells it with.
    pub fn as_str(self) -> &'static str {
        match self {
            Algorithm::Bfs => "bfs",
            Algorithm::Astar => "astar",
            Algorithm::Gbfs => "gbfs",
        }
    }
}

impl Heuristic {
    /// The name `--heuristic` spells it with.
    pub fn as_str(self) -> &'static str {
        match self {
            Heuristic::Blind => "blind",
            Heuristic::Hmax => "hmax",
            Heuristic::Hadd => "hadd",
            Heuristic::Hff => "hff",
            Heuristic::Lmcut => "lmcut",
        }
    }
}

/// The memory budget `irsc plan` and `irsc cpg` search with unless `--budget-memory` says
/// otherwise: 2 GiB of counted search memory. It is a fixed figure, not a share of the machine's
/// memory, so that whether a search runs out of it does not depend on the machine (dataset rows
/// and plan reports stay the same everywhere); vectors grow by doubling, so the process's own
/// peak can be up to about twice the counted figure, which still leaves a 8 GiB machine usable.
pub const DEFAULT_BUDGET_MEMORY: u64 = 2 << 30;

#[derive(Clone, Debug, PartialEq)]
pub struct Options {
    pub algorithm: Algorithm,
    pub heuristic: Heuristic,
    /// Stop after expanding this many nodes.
    pub budget_nodes: Option<u64>,
    /// Stop after this much wall-clock time.
    pub budget_time: Option<Duration>,
    /// Stop when the search's counted memory exceeds this many bytes (see [`Stats::memory`]):
    /// the states stored, their bookkeeping, the open list and the ground task, counted from
    /// their lengths, not measured from the process, so the outcome is reproducible.
    pub budget_memory: Option<u64>,
}

impl Default for Options {
    fn default() -> Options {
        Options {
            algorithm: Algorithm::Bfs,
            heuristic: Heuristic::Blind,
            budget_nodes: None,
            budget_time: None,
            budget_memory: Some(DEFAULT_BUDGET_MEMORY),
        }
    }
}

/// Which budget ran out; serialised as `nodes`, `time` or `memory` (plan reports).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Limit {
    Nodes,
    Time,
    Memory,
}

impl Limit {
    /// The budget's name in messages: `no plan within the memory budget`.
    pub fn as_str(self) -> &'static str {
        match self {
            Limit::Nodes => "nodes",
            Limit::Time => "time",
            Limit::Memory => "memory",
        }
    }

    /// The command-line flag that sets the budget.
    pub fn flag(self) -> &'static str {
        match self {
            Limit::Nodes => "--budget-nodes",
            Limit::Time => "--budget-time",
            Limit::Memory => "--budget-memory",
        }
    }
}

#[derive(Clone, Debug, Default, PartialEq)]
pub struct Stats {
    pub expanded: u64,
    pub generated: u64,
    pub seconds: f64,
    /// The largest counted memory of the search in bytes, measured before each expansion: the
    /// figure `budget_memory` is compared with. It depends on the task and the search only.
    pub memory: u64,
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
        /// The budget that ran out.
        limit: Limit,
    },
}

impl Outcome {
    pub fn stats(&self) -> &Stats {
        match self {
            Outcome::Found { stats, .. } | Outcome::Unsolvable { stats } | Outcome::Budget { stats, .. } => stats,
        }
    }
}

/// No parent (the initial state).
const NONE: u32 = u32::MAX;

/// An open-list entry, ordered so that `BinaryHeap` pops the smallest (key, tie, seq).
struct Open {
    key: f64,
    tie: f64,
    seq: u64,
    /// The state (eager search) or the parent state (lazy search).
    node: u32,
    /// The path cost the entry was queued with (eager) or the action to apply (lazy).
    g: f64,
    action: u32,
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
    memory: Option<u64>,
}

impl Budget {
    /// The budget that ran out, if one did; `memory` is the search's counted memory now, kept in
    /// `stats` as its peak. The deterministic budgets are named before the time budget.
    fn exhausted(&self, stats: &mut Stats, memory: u64) -> Option<Limit> {
        stats.memory = stats.memory.max(memory);
        if self.nodes.is_some_and(|n| stats.expanded >= n) {
            Some(Limit::Nodes)
        } else if self.memory.is_some_and(|m| memory > m) {
            Some(Limit::Memory)
        // Checked at every expansion: one evaluation on a task with a million ground actions
        // takes milliseconds, so checking only every few hundred overshoots by seconds.
        } else if self.time.is_some_and(|t| self.start.elapsed() >= t) {
            Some(Limit::Time)
        } else {
            None
        }
    }
}

/// Searches the task for a plan.
pub fn search(task: &Task, options: &Options) -> Outcome {
    let mut first = None;
    let enumerated = search_plans(task, options, &mut |plan: Vec<Step>, cost: f64, _: &mut Stats| {
        first = Some((plan, cost));
        Next::Stop
    });
    match (enumerated, first) {
        (Enumerated::Stopped { stats }, Some((plan, cost))) => Outcome::Found { plan, cost, stats },
        (Enumerated::Stopped { stats } | Enumerated::Exhausted { stats }, _) => Outcome::Unsolvable { stats },
        (Enumerated::Budget { stats, limit }, _) => Outcome::Budget { stats, limit },
    }
}

/// What the caller of [`search_plans`] wants after a plan.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Next {
    /// The search's next plan.
    Continue,
    /// No more plans: the enumeration ends.
    Stop,
}

/// How an enumeration of plans ended.
#[derive(Clone, Debug, PartialEq)]
pub enum Enumerated {
    /// The visitor said [`Next::Stop`].
    Stopped { stats: Stats },
    /// The search has no further plan.
    Exhausted { stats: Stats },
    /// A budget ran out before the next plan.
    Budget { stats: Stats, limit: Limit },
}

impl Enumerated {
    pub fn stats(&self) -> &Stats {
        match self {
            Enumerated::Stopped { stats } | Enumerated::Exhausted { stats } | Enumerated::Budget { stats, .. } => stats,
        }
    }
}

/// The callback of [`search_plans`]: a plan, its cost and the search's statistics so far. The
/// visitor may add work it did on the plan (later phases' searches) to the statistics' counts,
/// which the node budget then counts too.
pub type Visit<'v> = dyn FnMut(Vec<Step>, f64, &mut Stats) -> Next + 'v;

/// Enumerates the task's plans, one search that goes on past each plan the visitor declines
/// (docs/reference/planning.md, "Further plans"): every plan leads to a goal state no earlier
/// plan reached, along the path the search keeps to it (the first path found, for A* the
/// cheapest found when the state is taken from the open list), in the order the search reaches
/// those states; goal states are not expanded. The first plan is the one [`search`] returns,
/// with the same statistics, and the budgets count the whole enumeration.
pub fn search_plans(task: &Task, options: &Options, visit: &mut Visit<'_>) -> Enumerated {
    let budget = Budget {
        start: Instant::now(),
        nodes: options.budget_nodes,
        time: options.budget_time,
        memory: options.budget_memory,
    };
    let mut stats = Stats::default();
    let finish = |stats: &mut Stats| stats.seconds = budget.start.elapsed().as_secs_f64();
    if !task.goal_possible {
        finish(&mut stats);
        return Enumerated::Exhausted { stats };
    }
    // A* with LM-cut searches the projection onto what can matter for the goal, as Fast
    // Downward does (see relevance.rs); the other searches keep the whole task, so their plans
    // (and the bundled datasets built from them) stay as they were.
    let projected;
    let task = if options.algorithm == Algorithm::Astar && options.heuristic == Heuristic::Lmcut {
        projected = relevance::project(task);
        &projected
    } else {
        task
    };
    let mut space = Space::new(task);
    let result = match (options.algorithm, options.heuristic) {
        (Algorithm::Bfs, _) => space.bfs(&budget, &mut stats, visit),
        (Algorithm::Gbfs, Heuristic::Hff) => space.lazy(&budget, &mut stats, visit),
        (Algorithm::Astar | Algorithm::Gbfs, _) => space.best_first(options, &budget, &mut stats, visit),
    };
    finish(&mut stats);
    match result {
        Ok(Flow::Stopped) => Enumerated::Stopped { stats },
        Ok(Flow::Exhausted) => Enumerated::Exhausted { stats },
        Err(limit) => Enumerated::Budget { stats, limit },
    }
}

/// Whether the visitor stopped the enumeration or the space ran out of plans.
enum Flow {
    Stopped,
    Exhausted,
}

/// How an enumeration ended, or the budget that ran out first.
type Found = Result<Flow, Limit>;

/// The searched space: every state seen, with how it was first (or most cheaply) reached.
struct Space<'t> {
    task: &'t Task,
    states: States,
    parent: Vec<u32>,
    action: Vec<u32>,
    g: Vec<f64>,
    successors: Successors,
    relaxed: Option<Relaxed>,
    lmcut: Option<LmCut>,
    /// The counted bytes of the ground task and the successor index, fixed for the search.
    fixed_bytes: u64,
    /// Scratch buffers: the state being expanded, a successor, the applicable actions.
    current: Vec<u64>,
    next: Vec<u64>,
    applicable: Vec<u32>,
}

impl<'t> Space<'t> {
    fn new(task: &'t Task) -> Space<'t> {
        let successors = Successors::new(task);
        Space {
            task,
            states: States::new(task.words()),
            parent: Vec::new(),
            action: Vec::new(),
            g: Vec::new(),
            fixed_bytes: memory::task_bytes(task) + successors.bytes(),
            successors,
            relaxed: None,
            lmcut: None,
            current: Vec::new(),
            next: Vec::new(),
            applicable: Vec::new(),
        }
    }

    /// The counted memory of the search with an open list of `open` bytes: the fixed part, the
    /// states with their parent, action and path cost, and the heuristic's tables once built.
    fn bytes(&self, open: u64) -> u64 {
        let per_state = (size_of::<u32>() * 2 + size_of::<f64>()) as u64;
        self.fixed_bytes
            + self.states.bytes()
            + per_state * self.parent.len() as u64
            + self.relaxed.as_ref().map_or(0, Relaxed::bytes)
            + self.lmcut.as_ref().map_or(0, LmCut::bytes)
            + open
    }

    /// Adds the state in `self.next` if it is new; returns its id and whether it was new.
    fn add_next(&mut self, parent: u32, action: u32, g: f64) -> (u32, bool) {
        let (id, new) = self.states.insert(&self.next);
        if new {
            self.parent.push(parent);
            self.action.push(action);
            self.g.push(g);
        }
        (id, new)
    }

    fn load(&mut self, id: u32) {
        self.current.clear();
        self.current.extend_from_slice(self.states.get(id));
    }

    /// The plan to state `at` and its cost, summed along the parent chain (in A* a parent may
    /// have been reached more cheaply after its child was generated).
    fn extract(&self, mut at: u32) -> (Vec<Step>, f64) {
        let mut plan = Vec::new();
        let mut cost = 0.0;
        for _ in 0..=self.parent.len() {
            let Some(parent) = self.parent.get(at as usize).copied().filter(|p| *p != NONE) else { break };
            if let Some(action) = self.action.get(at as usize).and_then(|a| self.task.actions.get(*a as usize)) {
                plan.push(Step { action: action.name.clone(), args: action.args.clone() });
                cost += action.cost;
            }
            at = parent;
        }
        plan.reverse();
        (plan, cost)
    }

    fn init(&mut self) -> u32 {
        self.next = self.task.init_state();
        self.add_next(NONE, NONE, 0.0).0
    }

    /// Breadth-first search with the goal test on generation (equivalent to testing on expansion
    /// in FIFO order, but without expanding the goal's siblings).
    fn bfs(&mut self, budget: &Budget, stats: &mut Stats, visit: &mut Visit<'_>) -> Found {
        let init = self.init();
        if self.task.is_goal(self.states.get(init)) {
            // Goal states are not expanded, so the empty plan is the only one.
            return Ok(match self.offer(init, stats, visit) {
                Next::Stop => Flow::Stopped,
                Next::Continue => Flow::Exhausted,
            });
        }
        let mut queue = VecDeque::from([init]);
        let mut applicable = std::mem::take(&mut self.applicable);
        while let Some(at) = queue.pop_front() {
            let open = (queue.len() * size_of::<u32>()) as u64;
            if let Some(limit) = budget.exhausted(stats, self.bytes(open)) {
                return Err(limit);
            }
            stats.expanded += 1;
            self.load(at);
            let g = self.g.get(at as usize).copied().unwrap_or(0.0);
            self.successors.applicable(self.task, &self.current, &mut applicable);
            for index in &applicable {
                let Some(action) = self.task.actions.get(*index as usize) else { continue };
                apply_into(action, &self.current, &mut self.next);
                stats.generated += 1;
                let (id, new) = self.add_next(at, *index, g + action.cost);
                if new {
                    if self.task.is_goal(&self.next) {
                        if self.offer(id, stats, visit) == Next::Stop {
                            return Ok(Flow::Stopped);
                        }
                        continue;
                    }
                    queue.push_back(id);
                }
            }
        }
        Ok(Flow::Exhausted)
    }

    /// Hands the plan to state `at` to the visitor.
    fn offer(&self, at: u32, stats: &mut Stats, visit: &mut Visit<'_>) -> Next {
        let (plan, cost) = self.extract(at);
        visit(plan, cost, stats)
    }

    fn h(&mut self, which: Heuristic, state_is_next: bool) -> f64 {
        if which == Heuristic::Blind {
            return 0.0;
        }
        let task = self.task;
        let state = if state_is_next { &self.next } else { &self.current };
        if which == Heuristic::Lmcut {
            return self.lmcut.get_or_insert_with(|| LmCut::new(task)).h(state);
        }
        let relaxed = self.relaxed.get_or_insert_with(|| Relaxed::new(task));
        match which {
            Heuristic::Blind | Heuristic::Lmcut => 0.0,
            Heuristic::Hmax => relaxed.h(state, Combine::Max),
            Heuristic::Hadd => relaxed.h(state, Combine::Sum),
            Heuristic::Hff => relaxed.h_ff(state),
        }
    }

    /// A* (f = g + h, ties by lower h, then FIFO) or greedy best-first (h, then FIFO), evaluating
    /// children when they are generated. A* reopens states reached again more cheaply; greedy
    /// search keeps the first path to each state.
    fn best_first(&mut self, options: &Options, budget: &Budget, stats: &mut Stats, visit: &mut Visit<'_>) -> Found {
        let astar = options.algorithm == Algorithm::Astar;
        let init = self.init();
        let h0 = self.h(options.heuristic, true);
        if !h0.is_finite() {
            return Ok(Flow::Exhausted);
        }
        // A* may take a goal state from the open list again after reaching it more cheaply;
        // each goal state is offered once.
        let mut offered = std::collections::BTreeSet::new();
        let mut seq = 0u64;
        let mut open = BinaryHeap::new();
        open.push(Open { key: h0, tie: if astar { h0 } else { 0.0 }, seq, node: init, g: 0.0, action: NONE });
        let mut applicable = std::mem::take(&mut self.applicable);
        while let Some(entry) = open.pop() {
            let g = entry.g;
            if self.g.get(entry.node as usize).is_some_and(|best| *best < g) {
                continue;
            }
            self.load(entry.node);
            if self.task.is_goal(&self.current) {
                if offered.insert(entry.node) && self.offer(entry.node, stats, visit) == Next::Stop {
                    return Ok(Flow::Stopped);
                }
                continue;
            }
            let open_bytes = (open.len() * size_of::<Open>()) as u64;
            if let Some(limit) = budget.exhausted(stats, self.bytes(open_bytes)) {
                return Err(limit);
            }
            stats.expanded += 1;
            self.successors.applicable(self.task, &self.current, &mut applicable);
            for index in &applicable {
                let Some(action) = self.task.actions.get(*index as usize) else { continue };
                apply_into(action, &self.current, &mut self.next);
                stats.generated += 1;
                let g2 = g + action.cost;
                let (id, new) = self.add_next(entry.node, *index, g2);
                if !new {
                    let better = astar && self.g.get(id as usize).is_some_and(|old| g2 < *old);
                    if !better {
                        continue;
                    }
                    if let (Some(p), Some(a), Some(old)) = (
                        self.parent.get_mut(id as usize),
                        self.action.get_mut(id as usize),
                        self.g.get_mut(id as usize),
                    ) {
                        *p = entry.node;
                        *a = *index;
                        *old = g2;
                    }
                }
                let hv = self.h(options.heuristic, true);
                if !hv.is_finite() {
                    continue;
                }
                seq += 1;
                let (key, tie) = if astar { (g2 + hv, hv) } else { (hv, 0.0) };
                open.push(Open { key, tie, seq, node: id, g: g2, action: NONE });
            }
        }
        Ok(Flow::Exhausted)
    }

    /// Lazy greedy best-first search with h_FF and preferred operators, as Fast Downward's
    /// `lazy_greedy([ff], preferred=[ff])`: a state's successors are queued under the state's own
    /// h and evaluated only when popped. Two queues alternate, one with every successor and one
    /// with the preferred ones (the actions of the state's relaxed plan); each pop raises that
    /// queue's priority counter by one, the lower counter is popped next (the full queue on a
    /// tie), and every new best h lowers the preferred queue's counter by 1000.
    fn lazy(&mut self, budget: &Budget, stats: &mut Stats, visit: &mut Visit<'_>) -> Found {
        const BOOST: i64 = 1000;
        // `init` leaves the initial state in `self.next`.
        let init = self.init();
        let h0 = self.h(Heuristic::Hff, true);
        if !h0.is_finite() {
            return Ok(Flow::Exhausted);
        }
        let mut open = [BinaryHeap::new(), BinaryHeap::new()];
        let mut priority = [0i64, 0i64];
        let mut best_h = h0;
        let mut seq = 0u64;
        let mut preferred = vec![false; self.task.actions.len()];
        let mut applicable = std::mem::take(&mut self.applicable);
        let mut at = init;
        let mut hv = h0;
        loop {
            // `self.next` holds the state `at`, just evaluated to `hv`. A goal state is offered
            // and not expanded.
            if self.task.is_goal(&self.next) {
                if self.offer(at, stats, visit) == Next::Stop {
                    return Ok(Flow::Stopped);
                }
            } else {
                if let Some(limit) = budget.exhausted(stats, self.bytes(lazy_open_bytes(&open))) {
                    return Err(limit);
                }
                stats.expanded += 1;
                if hv < best_h {
                    best_h = hv;
                    let [_, pref_priority] = &mut priority;
                    *pref_priority -= BOOST;
                }
                let plan: Vec<u32> = self.relaxed.as_ref().map(|r| r.plan().to_vec()).unwrap_or_default();
                for a in &plan {
                    if let Some(p) = preferred.get_mut(*a as usize) {
                        *p = true;
                    }
                }
                std::mem::swap(&mut self.current, &mut self.next);
                self.successors.applicable(self.task, &self.current, &mut applicable);
                let g = self.g.get(at as usize).copied().unwrap_or(0.0);
                for index in &applicable {
                    seq += 1;
                    let entry = |seq| Open { key: hv, tie: 0.0, seq, node: at, g, action: *index };
                    let [full, pref] = &mut open;
                    if preferred.get(*index as usize).copied().unwrap_or(false) {
                        pref.push(entry(seq));
                    }
                    full.push(entry(seq));
                }
                for a in &plan {
                    if let Some(p) = preferred.get_mut(*a as usize) {
                        *p = false;
                    }
                }
            }
            // Pop entries until one yields a new, non-dead-end state. Dead ends and duplicates
            // are not expansions, so the budget is checked here too: on a task full of dead ends
            // this loop can evaluate h_FF many times between two expansions.
            loop {
                if let Some(limit) = budget.exhausted(stats, self.bytes(lazy_open_bytes(&open))) {
                    return Err(limit);
                }
                let [full, pref] = &mut open;
                let [full_priority, pref_priority] = &mut priority;
                let (queue, p) = match (full.is_empty(), pref.is_empty()) {
                    (true, true) => return Ok(Flow::Exhausted),
                    (false, true) => (full, full_priority),
                    (true, false) => (pref, pref_priority),
                    (false, false) if *pref_priority < *full_priority => (pref, pref_priority),
                    (false, false) => (full, full_priority),
                };
                *p += 1;
                let Some(entry) = queue.pop() else { continue };
                let Some(action) = self.task.actions.get(entry.action as usize) else { continue };
                self.load(entry.node);
                apply_into(action, &self.current, &mut self.next);
                stats.generated += 1;
                let (id, new) = self.add_next(entry.node, entry.action, entry.g + action.cost);
                if !new {
                    continue;
                }
                let h = self.h(Heuristic::Hff, true);
                if h.is_finite() {
                    at = id;
                    hv = h;
                    break;
                }
            }
        }
    }
}

/// The counted bytes of lazy search's two open lists.
fn lazy_open_bytes(open: &[BinaryHeap<Open>; 2]) -> u64 {
    open.iter().map(|queue| (queue.len() * size_of::<Open>()) as u64).sum()
}
