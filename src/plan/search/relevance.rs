//! Backward relevance analysis: the actions and facts that can matter for the goal, and the task
//! projected onto them (what Fast Downward's translator does before its search, and LM-cut then
//! sees only what can matter).
//!
//! A fact is *relevant* when the goal or a relevant action's condition mentions it; an action is
//! relevant when it adds a relevant fact, or deletes one that is *sensitive*: mentioned other
//! than as a plain positive precondition or goal (negated, or inside a formula), where a
//! deletion can enable something. The projection keeps the relevant actions, each with its
//! effects on relevant facts only, so states that differ in irrelevant facts alone become one.
//!
//! Why it keeps plans and their optimal cost: every condition of a kept action and the goal
//! mention relevant facts only, whose values evolve alike with and without the dropped effects,
//! so a plan of the projection is a plan of the task. Conversely, dropping the irrelevant
//! actions from a plan of the task leaves a plan of the projection costing no more: such an
//! action adds no relevant fact and deletes only insensitive ones, which are only ever required
//! to hold, so without it every later state holds at least the same of them and the same
//! sensitive facts.

use crate::model::Formula;
use crate::plan::ground::{Action, CondEffect, Task};

/// The task projected onto its relevant actions and facts; the facts keep their ids, and the
/// irrelevant ones keep their initial values for good.
pub fn project(task: &Task) -> Task {
    let facts = task.facts.len();
    let mut relevant = vec![false; facts];
    let mut sensitive = vec![false; facts];
    for f in &task.goal_pos {
        mark(&mut relevant, *f);
    }
    for f in &task.goal_neg {
        mark(&mut relevant, *f);
        mark(&mut sensitive, *f);
    }
    atoms(&task.goal_other, &mut |f| {
        mark(&mut relevant, f);
        mark(&mut sensitive, f);
    });
    let mut kept = vec![false; task.actions.len()];
    // Each pass that changes something keeps one more action, so the fixpoint comes within as
    // many passes as there are actions, plus the one that finds nothing new.
    for _ in 0..=task.actions.len() {
        let mut changed = false;
        for (action, keep) in task.actions.iter().zip(kept.iter_mut()) {
            if *keep || !matters(action, &relevant, &sensitive) {
                continue;
            }
            *keep = true;
            changed = true;
            needs(action, &mut relevant, &mut sensitive);
        }
        if !changed {
            break;
        }
    }
    let on = |list: &[u32]| list.iter().copied().filter(|f| flag(&relevant, *f)).collect::<Vec<u32>>();
    let actions = task
        .actions
        .iter()
        .zip(&kept)
        .filter(|(_, keep)| **keep)
        .map(|(action, _)| Action {
            add: on(&action.add),
            del: on(&action.del),
            cond: action
                .cond
                .iter()
                .map(|e| CondEffect { cond: e.cond.clone(), add: on(&e.add), del: on(&e.del) })
                .filter(|e| !e.add.is_empty() || !e.del.is_empty())
                .collect(),
            ..action.clone()
        })
        .collect();
    Task { actions, ..task.clone() }
}

fn flag(set: &[bool], fact: u32) -> bool {
    set.get(fact as usize).copied().unwrap_or(false)
}

fn mark(set: &mut [bool], fact: u32) {
    if let Some(s) = set.get_mut(fact as usize) {
        *s = true;
    }
}

/// Whether an action can matter: it adds a relevant fact or deletes a sensitive relevant one.
fn matters(action: &Action, relevant: &[bool], sensitive: &[bool]) -> bool {
    let adds = |list: &[u32]| list.iter().any(|f| flag(relevant, *f));
    let dels = |list: &[u32]| list.iter().any(|f| flag(relevant, *f) && flag(sensitive, *f));
    adds(&action.add) || dels(&action.del) || action.cond.iter().any(|e| adds(&e.add) || dels(&e.del))
}

/// Marks what a kept action's conditions mention: relevant, and sensitive unless a plain
/// positive precondition.
fn needs(action: &Action, relevant: &mut [bool], sensitive: &mut [bool]) {
    for f in &action.pre_pos {
        mark(relevant, *f);
    }
    let mut both = |f: u32| {
        mark(relevant, f);
        mark(sensitive, f);
    };
    for f in &action.pre_neg {
        both(*f);
    }
    atoms(&action.pre_other, &mut both);
    for e in &action.cond {
        atoms(&e.cond, &mut both);
    }
}

/// Calls `each` on every atom of a formula.
fn atoms(formula: &Formula<u32>, each: &mut impl FnMut(u32)) {
    match formula {
        Formula::True | Formula::False => {}
        Formula::Atom(f) => each(*f),
        Formula::Not(inner) => atoms(inner, each),
        Formula::And(items) | Formula::Or(items) => {
            for item in items {
                atoms(item, each);
            }
        }
    }
}
