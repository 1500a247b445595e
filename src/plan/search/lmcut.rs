//! The LM-cut heuristic (Helmert & Domshlak 2009): a cost partitioning over disjunctive action
//! landmarks found as cuts in h_max's justification graph. Admissible, and far better informed
//! than h_max.
//!
//! One evaluation repeats, until h_max of the goal is 0: compute h_max with the actions'
//! remaining costs, recording each operator's *precondition choice* (its precondition of largest
//! h_max, the last to be reached); grow the *goal zone* backwards from the goal's most expensive
//! fact over zero-cost operators; walk forwards from the state over precondition choices without
//! entering the zone and without passing through an operator that enters it; the operators that
//! step into the zone form the cut, a set of which every relaxed plan, hence every plan, uses
//! one. The ties among equals follow Fast Downward 26.6 where it measured better, among them its
//! choice of the goal zone's supporters in the zone or on its border, the zone preferred
//! (docs/reference/planning.md "LM-cut"). The cut's smallest remaining cost is added to h and taken off every
//! action in it.
//!
//! The operators are [`Relaxed`]'s: one per ground action, one more per conditional effect,
//! zero-cost ones for disjunctive preconditions. An action's conditional effects are several
//! operators of one action, and a plan pays the action once however many of its effects fire,
//! so remaining cost is kept *per ground action*, shared by all its operators: a cut holding two
//! operators of one action takes the landmark's cost off that action once. Each cut's actions
//! are a disjunctive action landmark of the task, and the landmarks' costs partition the
//! actions' costs, so the sum stays below the optimal plan's cost (charging a cut per operator
//! instead would not: one application of an action with two needed conditional effects would
//! be paid twice). Sharing costs can leave the sum below h_max, which charges every operator on
//! a chain in full (a chain that uses an action twice pays it twice, as a plan does), so the
//! value is the larger of the two, admissible as both are.
//!
//! The first h_max runs to the fixpoint, with no early stop: a cut needs every operator
//! reachable in the relaxation, not only those reached before the goal. After a cut, costs only
//! fall, so h_max is updated incrementally (as Fast Downward's LM-cut does): the operators of the
//! cut's actions are re-fired, and a fact whose value falls re-evaluates the operators it is
//! the precondition choice of, which pick their new largest precondition; nothing else changes.

use std::collections::BinaryHeap;

use crate::plan::ground::Task;
use crate::plan::search::relaxed::{Entry, Relaxed, NONE};

/// The h_max exploration's heap entries pop the cheapest fact first and, among equals, the one
/// pushed last: the tie is (push number, fact). Fast Downward's bucket queue is last-in
/// first-out within a bucket; the order decides which of equally expensive preconditions is
/// reached last and becomes the choice.
type Tied = Entry<(u64, u32)>;

/// The precondition choice of an operator without preconditions: it hangs from the state itself.
const SOURCE: u32 = u32::MAX - 1;

/// The compiled task and the buffers one evaluation reuses.
#[derive(Clone, Debug)]
pub struct LmCut {
    relaxed: Relaxed,
    /// Fact → the operators adding it (CSR layout), for the goal zone's backward walk.
    adder_start: Vec<u32>,
    adders: Vec<u32>,
    /// Ground action → its operators (CSR layout), re-fired when a cut lowers the action's cost.
    action_op_start: Vec<u32>,
    action_ops: Vec<u32>,
    /// Per ground action: the cost not yet given to a landmark in this evaluation.
    remaining: Vec<f64>,
    hmax: Vec<f64>,
    done: Vec<bool>,
    /// Per operator: preconditions not yet reached, and the precondition choice ([`NONE`]: not
    /// reached; [`SOURCE`]: no preconditions).
    left: Vec<u32>,
    choice: Vec<u32>,
    heap: BinaryHeap<Tied>,
    zone: Vec<bool>,
    reached: Vec<bool>,
    stack: Vec<u32>,
    /// The goal zone's depth-first walk: (fact, position of its next adder in `adders`).
    frames: Vec<(u32, u32)>,
    cut: Vec<u32>,
    in_cut: Vec<bool>,
    /// The actions of the current cut, each once.
    cut_actions: Vec<u32>,
    action_in_cut: Vec<bool>,
    /// Heap pushes so far in this evaluation, the heap's tie-breaker.
    seq: u64,
}

impl LmCut {
    pub fn new(task: &Task) -> LmCut {
        let relaxed = Relaxed::new(task);
        let vars = relaxed.vars();
        let n_ops = relaxed.ops.len();
        let (adder_start, adders) = super::group_by_bucket(
            vars,
            relaxed
                .ops
                .iter()
                .enumerate()
                .flat_map(|(id, op)| relaxed.effects(op).iter().map(move |e| (*e as usize, id as u32))),
        );
        let actions = relaxed.action_cost.len();
        // Disjunction branches (action `NONE`) fall outside the buckets.
        let (action_op_start, action_ops) = super::group_by_bucket(
            actions,
            relaxed.ops.iter().enumerate().map(|(id, op)| (op.action as usize, id as u32)),
        );
        LmCut {
            action_op_start,
            action_ops,
            adder_start,
            adders,
            remaining: vec![0.0; actions],
            hmax: vec![f64::INFINITY; vars],
            done: vec![false; vars],
            left: vec![0; n_ops],
            choice: vec![NONE; n_ops],
            heap: BinaryHeap::new(),
            zone: vec![false; vars],
            reached: vec![false; vars],
            stack: Vec::new(),
            frames: Vec::new(),
            cut: Vec::new(),
            in_cut: vec![false; n_ops],
            cut_actions: Vec::new(),
            action_in_cut: vec![false; actions],
            seq: 0,
            relaxed,
        }
    }

    /// The counted bytes of the tables and buffers, at their bounds (see [`Relaxed::bytes`]).
    pub fn bytes(&self) -> u64 {
        let vars = self.hmax.len();
        let ops = self.left.len();
        let actions = self.remaining.len();
        self.relaxed.bytes()
            + ((self.adder_start.len() + self.adders.len() + self.action_op_start.len() + self.action_ops.len())
                * size_of::<u32>()
                + vars * (size_of::<f64>() + 3 + size_of::<u32>() + size_of::<Tied>() + size_of::<(u32, u32)>())
                + ops * (2 * size_of::<u32>() + 1 + size_of::<u32>())
                + actions * (size_of::<f64>() + 1 + size_of::<u32>())) as u64
    }

    /// The cost an operator has now: its action's remaining cost (0 for a disjunction branch).
    fn op_cost(&self, op: u32) -> f64 {
        match self.relaxed.ops.get(op as usize) {
            Some(o) if o.action != NONE => self.remaining.get(o.action as usize).copied().unwrap_or(0.0),
            _ => 0.0,
        }
    }

    /// LM-cut of the goal from `state`; infinite when the goal is relaxed-unreachable.
    pub fn h(&mut self, state: &[u64]) -> f64 {
        self.remaining.clear();
        self.remaining.extend_from_slice(&self.relaxed.action_cost);
        let mut h = 0.0;
        // h_max of the first round, with the full costs.
        let mut hmax = 0.0;
        // Every round zeroes at least one action's remaining cost (the cut's cheapest), so there
        // are at most as many rounds as actions; the bound only guards against a cut that breaks
        // that argument through rounding.
        for round in 0..=self.remaining.len() {
            if round == 0 {
                self.explore(state);
            } else {
                self.update();
            }
            let Some((goal_cost, top)) = self.goal_cost() else { return h };
            if !goal_cost.is_finite() {
                return f64::INFINITY;
            }
            if round == 0 {
                hmax = goal_cost;
            }
            if goal_cost <= 0.0 {
                return h.max(hmax);
            }
            self.goal_zone(top, state);
            let landmark = self.find_cut(state);
            if landmark.is_none_or(|cost| cost <= 0.0) {
                return h.max(hmax);
            }
            let cost = landmark.unwrap_or(0.0);
            h += cost;
            for a in &self.cut_actions {
                if let Some(r) = self.remaining.get_mut(*a as usize) {
                    // The cheapest action of the cut lands on exactly 0.
                    *r = (*r - cost).max(0.0);
                }
            }
        }
        h.max(hmax)
    }

    /// h_max of every fact from `state` with the full costs, to the fixpoint, recording
    /// precondition choices.
    fn explore(&mut self, state: &[u64]) {
        self.hmax.iter_mut().for_each(|c| *c = f64::INFINITY);
        self.done.iter_mut().for_each(|d| *d = false);
        self.choice.iter_mut().for_each(|c| *c = NONE);
        for (op, left) in self.relaxed.ops.iter().zip(self.left.iter_mut()) {
            *left = op.pre_end - op.pre_start;
        }
        self.heap.clear();
        self.seq = 0;
        for fact in super::facts_of(state) {
            if let Some(c) = self.hmax.get_mut(fact) {
                *c = 0.0;
                self.push(0.0, fact as u32);
            }
        }
        for i in 0..self.relaxed.free_ops.len() {
            if let Some(op) = self.relaxed.free_ops.get(i).copied() {
                if let Some(c) = self.choice.get_mut(op as usize) {
                    *c = SOURCE;
                }
                self.fire(op, 0.0);
            }
        }
        while let Some(Entry { cost, tie: (_, var) }) = self.heap.pop() {
            match self.done.get_mut(var as usize) {
                Some(d) if !*d => *d = true,
                _ => continue,
            }
            for i in self.relaxed.watchers(var) {
                let Some(op) = self.relaxed.watch.get(i).copied() else { continue };
                let Some(left) = self.left.get_mut(op as usize) else { continue };
                *left -= 1;
                if *left == 0 {
                    // Facts are reached in order of h_max, so the precondition reached last
                    // is one of largest h_max: the precondition choice.
                    if let Some(c) = self.choice.get_mut(op as usize) {
                        *c = var;
                    }
                    self.fire(op, cost);
                }
            }
        }
    }

    /// h_max after the last cut lowered its actions' costs: their operators fire again at the
    /// new cost, and every fact whose value falls passes the change on to the operators whose
    /// precondition choice it is (a lower value of another precondition changes no maximum).
    fn update(&mut self) {
        self.heap.clear();
        for i in 0..self.cut_actions.len() {
            let Some(action) = self.cut_actions.get(i).copied() else { continue };
            let from = self.action_op_start.get(action as usize).copied().unwrap_or(0) as usize;
            let to = self.action_op_start.get(action as usize + 1).copied().unwrap_or(0) as usize;
            for j in from..to {
                let Some(op) = self.action_ops.get(j).copied() else { continue };
                let base = match self.choice.get(op as usize).copied() {
                    None | Some(NONE) => continue,
                    Some(SOURCE) => 0.0,
                    Some(pcf) => self.hmax.get(pcf as usize).copied().unwrap_or(f64::INFINITY),
                };
                self.fire(op, base);
            }
        }
        while let Some(Entry { cost, tie: (_, var) }) = self.heap.pop() {
            if self.hmax.get(var as usize).is_none_or(|c| cost > *c) {
                continue;
            }
            for i in self.relaxed.watchers(var) {
                let Some(op) = self.relaxed.watch.get(i).copied() else { continue };
                if self.choice.get(op as usize).copied() != Some(var) {
                    continue;
                }
                let Some(o) = self.relaxed.ops.get(op as usize) else { continue };
                let pre = self.relaxed.pre.get(o.pre_start as usize..o.pre_end as usize).unwrap_or_default();
                let best = self.largest(var, pre);
                if let Some(choice) = self.choice.get_mut(op as usize) {
                    *choice = best;
                }
                let base = self.hmax.get(best as usize).copied().unwrap_or(f64::INFINITY);
                self.fire(op, base);
            }
        }
    }

    /// The new precondition choice among `facts` after the value of the old one, `old`, fell:
    /// `old` while it is still of largest h_max, else the first of largest h_max (Fast
    /// Downward's rule; keeping the old choice among equals keeps the justification graph, and
    /// so the cuts, from shifting between equally good supporters).
    fn largest(&self, old: u32, facts: &[u32]) -> u32 {
        let value = |f: u32| self.hmax.get(f as usize).copied().unwrap_or(f64::INFINITY);
        let mut best = (value(old), old);
        for f in facts {
            let c = value(*f);
            if c > best.0 {
                best = (c, *f);
            }
        }
        best.1
    }

    /// h_max of the goal and the fact the goal zone grows from (`None` for an empty goal): the
    /// first goal fact of largest h_max on the zone's border (see [`Self::goal_zone`]), else the
    /// first of largest h_max, in goal order. A goal fact whose adders were all cut before
    /// would pull the zone back over those cuts.
    fn goal_cost(&self) -> Option<(f64, u32)> {
        let mut top: Option<(f64, u32, bool)> = None;
        for g in &self.relaxed.goal {
            let c = self.hmax.get(*g as usize).copied().unwrap_or(f64::INFINITY);
            let better = match top {
                None => true,
                Some((best, _, border)) => c > best || (c == best && !border && self.border(*g)),
            };
            if better {
                top = Some((c, *g, self.border(*g)));
            }
        }
        top.map(|(c, g, _)| (c, g))
    }

    fn push(&mut self, cost: f64, var: u32) {
        self.seq += 1;
        self.heap.push(Entry { cost, tie: (self.seq, var) });
    }

    fn fire(&mut self, op: u32, pre_cost: f64) {
        let value = pre_cost + self.op_cost(op);
        let Some(o) = self.relaxed.ops.get(op as usize) else { return };
        for e in self.relaxed.effects(o) {
            if let Some(c) = self.hmax.get_mut(*e as usize) {
                if value < *c {
                    *c = value;
                    self.seq += 1;
                    self.heap.push(Entry { cost: value, tie: (self.seq, *e) });
                }
            }
        }
    }

    /// The goal zone: the goal's most expensive fact and every fact from which a zero-cost
    /// operator's precondition choice leads into the zone, without the state's facts (which the
    /// forward walk starts from, so the zone and the walk's facts stay disjoint, as the cut's
    /// landmark argument needs).
    ///
    /// The walk is depth-first and settles each zero-cost operator's choice when it reaches it:
    /// among the preconditions as expensive as the choice, the first that is already in the zone,
    /// else the first on its *border* (no adder of zero remaining cost, so the zone stops there),
    /// replaces it, for good, so the forward walk and later rounds use it too (Fast Downward's
    /// `goal_zone_detection` and `border_detection`, its defaults since 26.6, take the first of
    /// either; the zone first expanded no more states anywhere measured). Any precondition of
    /// largest h_max is a valid choice, so h_max and the landmark argument are unchanged; what
    /// changes is that the zone stays small, and the cut does not reach back into the landmarks
    /// of facts cut before (docs/reference/planning.md "LM-cut").
    fn goal_zone(&mut self, top: u32, state: &[u64]) {
        self.zone.iter_mut().for_each(|z| *z = false);
        self.frames.clear();
        self.enter(top);
        while let Some((fact, next)) = self.frames.last().copied() {
            let to = self.adder_start.get(fact as usize + 1).copied().unwrap_or(0);
            if next >= to {
                self.frames.pop();
                continue;
            }
            if let Some(frame) = self.frames.last_mut() {
                frame.1 = next + 1;
            }
            let Some(op) = self.adders.get(next as usize).copied() else { continue };
            let pcf = self.choice.get(op as usize).copied().unwrap_or(NONE);
            if pcf == NONE || pcf == SOURCE || self.op_cost(op) > 0.0 {
                continue;
            }
            let best = self.settle(op, pcf);
            if let Some(c) = self.choice.get_mut(op as usize) {
                *c = best;
            }
            self.enter(best);
        }
        for fact in super::facts_of(state) {
            if let Some(z) = self.zone.get_mut(fact) {
                *z = false;
            }
        }
    }

    /// Marks a fact as in the goal zone and schedules its adders, unless it is there already.
    fn enter(&mut self, fact: u32) {
        if let Some(z) = self.zone.get_mut(fact as usize) {
            if !*z {
                *z = true;
                let from = self.adder_start.get(fact as usize).copied().unwrap_or(0);
                self.frames.push((fact, from));
            }
        }
    }

    /// A zero-cost operator's precondition choice for the goal zone: the first precondition as
    /// expensive as `pcf` that is in the zone, else the first on its border, else `pcf`.
    fn settle(&self, op: u32, pcf: u32) -> u32 {
        let value = |f: u32| self.hmax.get(f as usize).copied().unwrap_or(f64::INFINITY);
        let Some(o) = self.relaxed.ops.get(op as usize) else { return pcf };
        let pre = self.relaxed.pre.get(o.pre_start as usize..o.pre_end as usize).unwrap_or_default();
        let level = value(pcf);
        // In the zone first, else on the border: the tied precondition already in the zone
        // keeps the zone from growing at all (docs/reference/planning.md, "LM-cut").
        let tied = || pre.iter().copied().filter(|f| value(*f) == level);
        tied()
            .find(|f| self.zone.get(*f as usize).copied().unwrap_or(false))
            .or_else(|| tied().find(|f| self.border(*f)))
            .unwrap_or(pcf)
    }

    /// Whether every adder of `fact` still has a positive remaining cost: a zone entered there
    /// grows no further.
    fn border(&self, fact: u32) -> bool {
        let from = self.adder_start.get(fact as usize).copied().unwrap_or(0) as usize;
        let to = self.adder_start.get(fact as usize + 1).copied().unwrap_or(0) as usize;
        self.adders.get(from..to).unwrap_or_default().iter().all(|op| self.op_cost(*op) > 0.0)
    }

    /// The cut between the facts reached from `state` outside the goal zone and the zone: the
    /// operators whose precondition choice is reached and which add a zone fact. Returns the
    /// cut's smallest remaining cost and leaves its actions in `cut_actions`.
    fn find_cut(&mut self, state: &[u64]) -> Option<f64> {
        self.reached.iter_mut().for_each(|r| *r = false);
        for op in self.cut.drain(..) {
            if let Some(c) = self.in_cut.get_mut(op as usize) {
                *c = false;
            }
        }
        for a in self.cut_actions.drain(..) {
            if let Some(c) = self.action_in_cut.get_mut(a as usize) {
                *c = false;
            }
        }
        self.stack.clear();
        for fact in super::facts_of(state) {
            if let Some(r) = self.reached.get_mut(fact) {
                *r = true;
                self.stack.push(fact as u32);
            }
        }
        for i in 0..self.relaxed.free_ops.len() {
            if let Some(op) = self.relaxed.free_ops.get(i).copied() {
                self.step(op);
            }
        }
        while let Some(fact) = self.stack.pop() {
            for i in self.relaxed.watchers(fact) {
                let Some(op) = self.relaxed.watch.get(i).copied() else { continue };
                if self.choice.get(op as usize).copied() == Some(fact) {
                    self.step(op);
                }
            }
        }
        let mut cheapest: Option<f64> = None;
        for i in 0..self.cut.len() {
            let Some(op) = self.cut.get(i).copied() else { continue };
            let cost = self.op_cost(op);
            if cheapest.is_none_or(|c| cost < c) {
                cheapest = Some(cost);
            }
            let action = self.relaxed.ops.get(op as usize).map_or(NONE, |o| o.action);
            if let Some(seen) = self.action_in_cut.get_mut(action as usize) {
                if !*seen {
                    *seen = true;
                    self.cut_actions.push(action);
                }
            }
        }
        cheapest
    }

    /// Follows an operator out of a reached fact: into the cut when it adds a zone fact, else on
    /// to its effects. A cut operator's other effects are not followed (as in Fast Downward): the
    /// facts reached stay those a plan can reach without any cut operator, so the cut is still
    /// a landmark, and a smaller one than the paper's, which follows them: fewer operators share
    /// the landmark's cost, and its cheapest one costs at least as much.
    fn step(&mut self, op: u32) {
        let Some(o) = self.relaxed.ops.get(op as usize) else { return };
        let effects = self.relaxed.effects(o);
        if effects.iter().any(|e| self.zone.get(*e as usize).copied().unwrap_or(false)) {
            if let Some(c) = self.in_cut.get_mut(op as usize) {
                if !*c {
                    *c = true;
                    self.cut.push(op);
                }
            }
            return;
        }
        for e in effects {
            if let Some(r) = self.reached.get_mut(*e as usize) {
                if !*r {
                    *r = true;
                    self.stack.push(*e);
                }
            }
        }
    }
}
