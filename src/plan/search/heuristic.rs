//! Delete-relaxation heuristics as one-call functions, and the reference fixpoint they replace.
//!
//! Search uses [`super::relaxed::Relaxed`], which compiles the task once and reuses its buffers.
//! The functions here compile per call; [`h_combine_fixpoint`] and [`h_ff_fixpoint`] keep the
//! original formulation (iterate over all actions until no fact cost changes) so that tests can
//! check the fast exploration against it.

use crate::model::Formula;
use crate::plan::ground::{has, Task};
pub use crate::plan::search::relaxed::Combine;
use crate::plan::search::relaxed::Relaxed;

/// Formulas nested deeper than this count as free; the grounder bounds nesting below it.
const MAX_DEPTH: usize = 128;

/// Which achiever last lowered a fact's cost: action index and conditional effect, if any.
type Supporter = Option<(usize, Option<usize>)>;

/// The relaxed cost of every fact from `state`, with best supporters.
fn costs(task: &Task, state: &[u64], combine: Combine) -> (Vec<f64>, Vec<Supporter>) {
    let mut cost: Vec<f64> =
        (0..task.facts.len() as u32).map(|f| if has(state, f) { 0.0 } else { f64::INFINITY }).collect();
    let mut support: Vec<Supporter> = vec![None; task.facts.len()];
    loop {
        let mut changed = false;
        for (index, action) in task.actions.iter().enumerate() {
            let pre = join(
                combine,
                join(combine, conj(&cost, &action.pre_pos, combine), formula(&cost, &action.pre_other, combine, 0)),
                0.0,
            );
            if !pre.is_finite() {
                continue;
            }
            let mut lower = |facts: &[u32], value: f64, via: Option<usize>, cost: &mut Vec<f64>| {
                for fact in facts {
                    if let Some(c) = cost.get_mut(*fact as usize) {
                        if value < *c {
                            *c = value;
                            if let Some(s) = support.get_mut(*fact as usize) {
                                *s = Some((index, via));
                            }
                            changed = true;
                        }
                    }
                }
            };
            lower(&action.add, pre + action.cost, None, &mut cost);
            for (ci, effect) in action.cond.iter().enumerate() {
                let c = join(combine, pre, formula(&cost, &effect.cond, combine, 0));
                if c.is_finite() {
                    lower(&effect.add, c + action.cost, Some(ci), &mut cost);
                }
            }
        }
        if !changed {
            return (cost, support);
        }
    }
}

fn join(combine: Combine, a: f64, b: f64) -> f64 {
    match combine {
        Combine::Max => a.max(b),
        Combine::Sum => a + b,
    }
}

fn conj(cost: &[f64], facts: &[u32], combine: Combine) -> f64 {
    facts.iter().fold(0.0, |acc, f| join(combine, acc, cost.get(*f as usize).copied().unwrap_or(f64::INFINITY)))
}

/// The relaxed cost of a formula: negated parts are free, disjunctions take their cheapest branch.
fn formula(cost: &[f64], f: &Formula<u32>, combine: Combine, depth: usize) -> f64 {
    if depth > MAX_DEPTH {
        return 0.0;
    }
    match f {
        Formula::True | Formula::Not(_) => 0.0,
        Formula::False => f64::INFINITY,
        Formula::Atom(fact) => cost.get(*fact as usize).copied().unwrap_or(f64::INFINITY),
        Formula::And(items) => {
            items.iter().fold(0.0, |acc, i| join(combine, acc, formula(cost, i, combine, depth + 1)))
        }
        Formula::Or(items) => items.iter().map(|i| formula(cost, i, combine, depth + 1)).fold(f64::INFINITY, f64::min),
    }
}

/// h_max or h_add of the goal from `state`; infinite when the goal is relaxed-unreachable.
pub fn h_combine(task: &Task, state: &[u64], combine: Combine) -> f64 {
    Relaxed::new(task).h(state, combine)
}

/// h_FF: the cost of a relaxed plan extracted along h_add's best supporters.
pub fn h_ff(task: &Task, state: &[u64]) -> f64 {
    Relaxed::new(task).h_ff(state)
}

/// [`h_combine`] by the reference fixpoint: the same values, far slower.
pub fn h_combine_fixpoint(task: &Task, state: &[u64], combine: Combine) -> f64 {
    let (cost, _) = costs(task, state, combine);
    conj(&cost, &task.goal_pos, combine)
}

/// h_FF by the reference fixpoint. Its best supporters break ties differently from
/// [`h_ff`]'s (last improver in action order rather than first in exploration order), so the two
/// may extract different relaxed plans.
pub fn h_ff_fixpoint(task: &Task, state: &[u64]) -> f64 {
    let (cost, support) = costs(task, state, Combine::Sum);
    if !conj(&cost, &task.goal_pos, Combine::Sum).is_finite() {
        return f64::INFINITY;
    }
    let mut chosen = vec![false; task.actions.len()];
    let mut seen = vec![false; task.facts.len()];
    let mut open: Vec<u32> = task.goal_pos.clone();
    let mut total = 0.0;
    while let Some(fact) = open.pop() {
        match seen.get_mut(fact as usize) {
            Some(s) if !*s => *s = true,
            _ => continue,
        }
        let Some(Some((index, via))) = support.get(fact as usize).copied() else { continue };
        let Some(action) = task.actions.get(index) else { continue };
        if let Some(c) = chosen.get_mut(index) {
            if !*c {
                *c = true;
                total += action.cost;
                open.extend(action.pre_pos.iter().copied());
                cheapest_facts(&cost, &action.pre_other, &mut open, 0);
            }
        }
        if let Some(effect) = via.and_then(|ci| action.cond.get(ci)) {
            cheapest_facts(&cost, &effect.cond, &mut open, 0);
        }
    }
    total
}

/// The positive facts a formula needs along its cheapest disjuncts.
fn cheapest_facts(cost: &[f64], f: &Formula<u32>, out: &mut Vec<u32>, depth: usize) {
    if depth > MAX_DEPTH {
        return;
    }
    match f {
        Formula::Atom(fact) => out.push(*fact),
        Formula::And(items) => items.iter().for_each(|i| cheapest_facts(cost, i, out, depth + 1)),
        Formula::Or(items) => {
            let best = items.iter().min_by(|a, b| {
                formula(cost, a, Combine::Sum, depth + 1).total_cmp(&formula(cost, b, Combine::Sum, depth + 1))
            });
            if let Some(best) = best {
                cheapest_facts(cost, best, out, depth + 1);
            }
        }
        Formula::True | Formula::False | Formula::Not(_) => {}
    }
}
