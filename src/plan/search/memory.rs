//! The counted memory of a ground task: what `--budget-memory` charges a search for the task it
//! searches, from the lengths of the task's vectors and strings.
//!
//! The figure is counted, not measured from the process: it depends only on the task, so a
//! search runs out of its memory budget at the same point on every machine and with any number
//! of threads. It leaves out allocator overhead and the spare capacity of growing vectors.

use std::mem::size_of;

use crate::model::{Formula, GroundAtom, ObjectId};
use crate::plan::ground::{Action, Task};

/// The counted bytes of `task`: its facts, its actions with their fact lists, formulas and
/// names, and its initial state and goal.
pub fn task_bytes(task: &Task) -> u64 {
    let facts: u64 = task.facts.iter().map(atom_bytes).sum();
    let actions: u64 = task.actions.iter().map(action_bytes).sum();
    let lists = (task.init.len() + task.goal_pos.len() + task.goal_neg.len()) * size_of::<u32>();
    (size_of::<Task>() + lists) as u64 + facts + actions + formula_bytes(&task.goal_other)
}

fn strings_bytes(strings: &[String]) -> u64 {
    strings.iter().map(|s| (size_of::<String>() + s.len()) as u64).sum()
}

fn atom_bytes(atom: &GroundAtom) -> u64 {
    (size_of::<GroundAtom>() + atom.pred.len()) as u64 + strings_bytes(&atom.args)
}

fn action_bytes(action: &Action) -> u64 {
    let facts = action.pre_pos.len() + action.pre_neg.len() + action.add.len() + action.del.len();
    let effects: u64 = action
        .cond
        .iter()
        .map(|effect| ((effect.add.len() + effect.del.len()) * size_of::<u32>()) as u64 + formula_bytes(&effect.cond))
        .sum();
    (size_of::<Action>() + action.name.len() + action.objects.len() * size_of::<ObjectId>() + facts * size_of::<u32>())
        as u64
        + strings_bytes(&action.args)
        + formula_bytes(&action.pre_other)
        + effects
}

/// The heap bytes of a formula's nodes below its root (the root lives in its owner). Walked with
/// an explicit stack: formulas come from input text and may nest deeply.
fn formula_bytes(formula: &Formula<u32>) -> u64 {
    let node = size_of::<Formula<u32>>() as u64;
    let mut bytes = 0;
    let mut stack = vec![formula];
    while let Some(at) = stack.pop() {
        match at {
            Formula::True | Formula::False | Formula::Atom(_) => {}
            Formula::Not(inner) => {
                bytes += node;
                stack.push(inner);
            }
            Formula::And(items) | Formula::Or(items) => {
                bytes += node * items.len() as u64;
                stack.extend(items);
            }
        }
    }
    bytes
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_formula_counts_every_node_below_its_root() {
        let leaf = Formula::Atom(1);
        assert_eq!(formula_bytes(&leaf), 0);
        let tree = Formula::And(vec![Formula::Atom(1), Formula::Not(Box::new(Formula::Atom(2)))]);
        assert_eq!(formula_bytes(&tree), 3 * size_of::<Formula<u32>>() as u64);
    }

    #[test]
    fn a_task_counts_more_with_more_facts() {
        let small = Task::default();
        let mut large = Task::default();
        large.facts.push(GroundAtom { pred: "at".into(), args: vec!["r1".into()] });
        assert!(task_bytes(&large) > task_bytes(&small));
    }
}
