//! The delete-relaxation exploration behind h_max, h_add and h_FF: unary operators with
//! precondition counters, explored cheapest fact first (generalised Dijkstra).
//!
//! Every ground action becomes one operator (its positive preconditions, its unconditional adds),
//! and every conditional effect one more (the action's preconditions plus the effect condition's,
//! its adds). Negated parts of a condition are free in the relaxation. A disjunction that is not
//! free becomes a *virtual fact* with one zero-cost operator per branch, so a fact's cost is
//! exactly what the fixpoint over formulas computes (`min` over branches, `max` or `+` over
//! conjuncts) without expanding formulas into disjunctive normal form.

use std::cmp::{Ordering, Reverse};
use std::collections::BinaryHeap;

use crate::model::Formula;
use crate::plan::ground::Task;

/// Formulas nested deeper than this count as free; the grounder bounds nesting below it.
const MAX_DEPTH: usize = 128;

/// No operator (facts of the state, unreached facts) or no action (virtual operators).
pub(super) const NONE: u32 = u32::MAX;

/// How fact costs combine over a conjunction.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Combine {
    /// h_max: the most expensive conjunct (admissible).
    Max,
    /// h_add: the sum (not admissible; also the basis of h_FF).
    Sum,
}

/// A unary operator: preconditions `pre_start..pre_end` of [`Relaxed::pre`], effects likewise.
#[derive(Clone, Debug)]
pub(super) struct Op {
    pub(super) pre_start: u32,
    pub(super) pre_end: u32,
    eff_start: u32,
    eff_end: u32,
    cost: f64,
    /// The ground action, or [`NONE`] for a disjunction branch.
    pub(super) action: u32,
}

/// A heap entry: pops the cheapest fact first, then the greatest `tie`. Here the tie is the
/// fact id reversed (the lowest id first); LM-cut's exploration orders its ties otherwise.
#[derive(Clone, Copy, Debug)]
pub(super) struct Entry<T> {
    pub(super) cost: f64,
    pub(super) tie: T,
}

impl<T: Ord> PartialEq for Entry<T> {
    fn eq(&self, other: &Entry<T>) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}
impl<T: Ord> Eq for Entry<T> {}
impl<T: Ord> PartialOrd for Entry<T> {
    fn partial_cmp(&self, other: &Entry<T>) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl<T: Ord> Ord for Entry<T> {
    fn cmp(&self, other: &Entry<T>) -> Ordering {
        other.cost.total_cmp(&self.cost).then(self.tie.cmp(&other.tie))
    }
}

/// The compiled relaxed task and the buffers one evaluation reuses.
#[derive(Clone, Debug)]
pub struct Relaxed {
    /// Unary operators over facts `0..task.facts.len()` and, after them, the virtual facts.
    pub(super) ops: Vec<Op>,
    pub(super) pre: Vec<u32>,
    eff: Vec<u32>,
    /// Fact → the operators it is a precondition of, once per occurrence (CSR layout).
    watch_start: Vec<u32>,
    pub(super) watch: Vec<u32>,
    /// Operators without preconditions.
    pub(super) free_ops: Vec<u32>,
    pub(super) goal: Vec<u32>,
    is_goal: Vec<bool>,
    pub(super) action_cost: Vec<f64>,
    cost: Vec<f64>,
    support: Vec<u32>,
    done: Vec<bool>,
    remaining: Vec<u32>,
    acc: Vec<f64>,
    heap: BinaryHeap<Entry<Reverse<u32>>>,
    marked: Vec<bool>,
    chosen: Vec<bool>,
    plan: Vec<u32>,
}

/// Collects the facts a formula needs in the relaxation, creating virtual facts for
/// disjunctions; `false` when the formula can never hold (it contains a bare `False`).
struct Compiler {
    /// The next virtual fact's id.
    next: u32,
    virtual_ops: Vec<(Vec<u32>, u32)>,
}

impl Compiler {
    fn needs(&mut self, f: &Formula<u32>, out: &mut Vec<u32>, depth: usize) -> bool {
        if depth > MAX_DEPTH {
            return true;
        }
        match f {
            Formula::True | Formula::Not(_) => true,
            Formula::False => false,
            Formula::Atom(fact) => {
                out.push(*fact);
                true
            }
            Formula::And(items) => items.iter().all(|item| self.needs(item, out, depth + 1)),
            Formula::Or(items) => {
                let mut branches = Vec::new();
                for item in items {
                    let mut branch = Vec::new();
                    if self.needs(item, &mut branch, depth + 1) {
                        if branch.is_empty() {
                            // A free branch makes the whole disjunction free.
                            return true;
                        }
                        branches.push(branch);
                    }
                }
                if branches.is_empty() {
                    return false;
                }
                let id = self.next;
                self.next += 1;
                for branch in branches {
                    self.virtual_ops.push((branch, id));
                }
                out.push(id);
                true
            }
        }
    }
}

impl Relaxed {
    /// The number of facts the operators range over: the task's, then the virtual ones.
    pub(super) fn vars(&self) -> usize {
        self.cost.len()
    }

    /// An operator's effects.
    pub(super) fn effects(&self, op: &Op) -> &[u32] {
        self.eff.get(op.eff_start as usize..op.eff_end as usize).unwrap_or_default()
    }

    /// The positions in `watch` of the operators `var` is a precondition of.
    pub(super) fn watchers(&self, var: u32) -> std::ops::Range<usize> {
        let from = self.watch_start.get(var as usize).copied().unwrap_or(0) as usize;
        let to = self.watch_start.get(var as usize + 1).copied().unwrap_or(0) as usize;
        from..to
    }

    /// The counted bytes of the tables, from their lengths; the heap and the relaxed plan are
    /// counted at their bounds (every fact, every operator), so the figure does not depend on
    /// the last state evaluated.
    pub fn bytes(&self) -> u64 {
        let u32s = self.pre.len()
            + self.eff.len()
            + self.watch_start.len()
            + self.watch.len()
            + self.free_ops.len()
            + self.goal.len()
            + self.support.len()
            + self.remaining.len()
            + self.ops.len();
        let f64s = self.action_cost.len() + self.cost.len() + self.acc.len();
        let bools = self.is_goal.len() + self.done.len() + self.marked.len() + self.chosen.len();
        (self.ops.len() * size_of::<Op>()
            + u32s * size_of::<u32>()
            + f64s * size_of::<f64>()
            + bools
            + self.cost.len() * size_of::<Entry<Reverse<u32>>>()) as u64
    }

    /// Compiles the task's actions into unary operators.
    pub fn new(task: &Task) -> Relaxed {
        let facts = task.facts.len();
        let mut compiler = Compiler { next: facts as u32, virtual_ops: Vec::new() };
        // (preconditions, effects, cost, action) before flattening.
        let mut raw: Vec<(Vec<u32>, Vec<u32>, f64, u32)> = Vec::new();
        for (index, action) in task.actions.iter().enumerate() {
            let mut pre = action.pre_pos.clone();
            if !compiler.needs(&action.pre_other, &mut pre, 0) {
                continue;
            }
            if !action.add.is_empty() {
                raw.push((pre.clone(), action.add.clone(), action.cost, index as u32));
            }
            for effect in &action.cond {
                if effect.add.is_empty() {
                    continue;
                }
                let mut cpre = pre.clone();
                if compiler.needs(&effect.cond, &mut cpre, 0) {
                    raw.push((cpre, effect.add.clone(), action.cost, index as u32));
                }
            }
        }
        let virtual_ops = std::mem::take(&mut compiler.virtual_ops);
        let vars = compiler.next as usize;
        for (branch, var) in virtual_ops {
            raw.push((branch, vec![var], 0.0, NONE));
        }
        let mut ops = Vec::with_capacity(raw.len());
        let mut pre = Vec::new();
        let mut eff = Vec::new();
        let mut free_ops = Vec::new();
        let mut watch_count = vec![0u32; vars + 1];
        for (id, (p, e, cost, action)) in raw.into_iter().enumerate() {
            if p.is_empty() {
                free_ops.push(id as u32);
            }
            for v in &p {
                if let Some(c) = watch_count.get_mut(*v as usize) {
                    *c += 1;
                }
            }
            let pre_start = pre.len() as u32;
            pre.extend(p);
            let eff_start = eff.len() as u32;
            eff.extend(e);
            ops.push(Op { pre_start, pre_end: pre.len() as u32, eff_start, eff_end: eff.len() as u32, cost, action });
        }
        let (watch_start, total) = super::bucket_starts(&watch_count);
        let mut fill = watch_start.clone();
        let mut watch = vec![0u32; total as usize];
        for (id, op) in ops.iter().enumerate() {
            for v in pre.get(op.pre_start as usize..op.pre_end as usize).unwrap_or_default() {
                if let Some(at) = fill.get_mut(*v as usize) {
                    if let Some(slot) = watch.get_mut(*at as usize) {
                        *slot = id as u32;
                    }
                    *at += 1;
                }
            }
        }
        let n_ops = ops.len();
        let mut is_goal = vec![false; vars];
        for g in &task.goal_pos {
            if let Some(slot) = is_goal.get_mut(*g as usize) {
                *slot = true;
            }
        }
        Relaxed {
            ops,
            pre,
            eff,
            watch_start,
            watch,
            free_ops,
            goal: task.goal_pos.clone(),
            is_goal,
            action_cost: task.actions.iter().map(|a| a.cost).collect(),
            cost: vec![f64::INFINITY; vars],
            support: vec![NONE; vars],
            done: vec![false; vars],
            remaining: vec![0; n_ops],
            acc: vec![0.0; n_ops],
            heap: BinaryHeap::new(),
            marked: vec![false; vars],
            chosen: vec![false; task.actions.len()],
            plan: Vec::new(),
        }
    }

    /// Runs the exploration from `state` until every goal fact has its final cost (or the queue
    /// empties); returns h_max or h_add of the goal.
    fn explore(&mut self, state: &[u64], combine: Combine) -> f64 {
        self.cost.iter_mut().for_each(|c| *c = f64::INFINITY);
        self.support.iter_mut().for_each(|s| *s = NONE);
        self.done.iter_mut().for_each(|d| *d = false);
        self.acc.iter_mut().for_each(|a| *a = 0.0);
        for (op, left) in self.ops.iter().zip(self.remaining.iter_mut()) {
            *left = op.pre_end - op.pre_start;
        }
        self.heap.clear();
        for fact in super::facts_of(state) {
            if let Some(c) = self.cost.get_mut(fact) {
                *c = 0.0;
                self.heap.push(Entry { cost: 0.0, tie: Reverse(fact as u32) });
            }
        }
        for i in 0..self.free_ops.len() {
            if let Some(op) = self.free_ops.get(i).copied() {
                self.fire(op, 0.0);
            }
        }
        let mut goals_left = self.goal.len();
        while let Some(Entry { cost, tie: Reverse(var) }) = self.heap.pop() {
            if goals_left == 0 {
                break;
            }
            match self.done.get_mut(var as usize) {
                Some(d) if !*d => *d = true,
                _ => continue,
            }
            if self.is_goal.get(var as usize).copied().unwrap_or(false) {
                goals_left -= 1;
            }
            let from = self.watch_start.get(var as usize).copied().unwrap_or(0) as usize;
            let to = self.watch_start.get(var as usize + 1).copied().unwrap_or(0) as usize;
            for i in from..to {
                let Some(op) = self.watch.get(i).copied() else { continue };
                let (Some(left), Some(acc)) = (self.remaining.get_mut(op as usize), self.acc.get_mut(op as usize))
                else {
                    continue;
                };
                *acc = match combine {
                    Combine::Max => acc.max(cost),
                    Combine::Sum => *acc + cost,
                };
                *left -= 1;
                if *left == 0 {
                    let value = *acc;
                    self.fire(op, value);
                }
            }
        }
        self.goal.iter().fold(0.0, |acc, g| {
            let c = self.cost.get(*g as usize).copied().unwrap_or(f64::INFINITY);
            match combine {
                Combine::Max => acc.max(c),
                Combine::Sum => acc + c,
            }
        })
    }

    fn fire(&mut self, op: u32, pre_cost: f64) {
        let Some(o) = self.ops.get(op as usize) else { return };
        let value = pre_cost + o.cost;
        for e in self.eff.get(o.eff_start as usize..o.eff_end as usize).unwrap_or_default() {
            if let Some(c) = self.cost.get_mut(*e as usize) {
                if value < *c {
                    *c = value;
                    if let Some(s) = self.support.get_mut(*e as usize) {
                        *s = op;
                    }
                    self.heap.push(Entry { cost: value, tie: Reverse(*e) });
                }
            }
        }
    }

    /// h_max (`Combine::Max`) or h_add (`Combine::Sum`) of the goal from `state`; infinite when
    /// the goal is relaxed-unreachable.
    pub fn h(&mut self, state: &[u64], combine: Combine) -> f64 {
        self.explore(state, combine)
    }

    /// h_FF: the cost of a relaxed plan extracted along h_add's best supporters. The relaxed
    /// plan's actions (in extraction order) are left in [`Relaxed::plan`].
    pub fn h_ff(&mut self, state: &[u64]) -> f64 {
        self.plan.clear();
        if !self.explore(state, Combine::Sum).is_finite() {
            return f64::INFINITY;
        }
        self.marked.iter_mut().for_each(|m| *m = false);
        self.chosen.iter_mut().for_each(|c| *c = false);
        let mut open: Vec<u32> = self.goal.clone();
        let mut total = 0.0;
        while let Some(var) = open.pop() {
            match self.marked.get_mut(var as usize) {
                Some(m) if !*m => *m = true,
                _ => continue,
            }
            let Some(op) = self.support.get(var as usize).copied().filter(|s| *s != NONE) else { continue };
            let Some(o) = self.ops.get(op as usize) else { continue };
            if let Some(chosen) = self.chosen.get_mut(o.action as usize) {
                if !*chosen {
                    *chosen = true;
                    total += self.action_cost.get(o.action as usize).copied().unwrap_or(0.0);
                    self.plan.push(o.action);
                }
            }
            open.extend(self.pre.get(o.pre_start as usize..o.pre_end as usize).unwrap_or_default());
        }
        total
    }

    /// The actions of the last relaxed plan [`Relaxed::h_ff`] extracted.
    pub fn plan(&self) -> &[u32] {
        &self.plan
    }
}
