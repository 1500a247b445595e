//! Successor generation: the actions applicable in a state, in ground action order.
//!
//! Each action is indexed under one of its positive preconditions, the one the fewest actions
//! share (so lists stay short and their facts are rarely all true at once); a state then tests
//! only the actions listed under its true facts, plus those without positive preconditions.

use crate::plan::ground::Task;

pub struct Successors {
    /// Fact → actions indexed under it (CSR layout).
    start: Vec<u32>,
    listed: Vec<u32>,
    /// Actions without positive preconditions.
    always: Vec<u32>,
}

impl Successors {
    pub fn new(task: &Task) -> Successors {
        let facts = task.facts.len();
        let mut uses = vec![0u32; facts];
        for action in &task.actions {
            for f in &action.pre_pos {
                if let Some(u) = uses.get_mut(*f as usize) {
                    *u += 1;
                }
            }
        }
        let mut key = Vec::with_capacity(task.actions.len());
        let mut count = vec![0u32; facts + 1];
        let mut always = Vec::new();
        for (index, action) in task.actions.iter().enumerate() {
            let best = action.pre_pos.iter().copied().min_by_key(|f| uses.get(*f as usize).copied().unwrap_or(0));
            match best {
                Some(f) => {
                    if let Some(c) = count.get_mut(f as usize) {
                        *c += 1;
                    }
                }
                None => always.push(index as u32),
            }
            key.push(best);
        }
        let (start, total) = super::bucket_starts(&count);
        let mut fill = start.clone();
        let mut listed = vec![0u32; total as usize];
        for (index, fact) in key.iter().enumerate() {
            let Some(f) = fact else { continue };
            if let Some(at) = fill.get_mut(*f as usize) {
                if let Some(slot) = listed.get_mut(*at as usize) {
                    *slot = index as u32;
                }
                *at += 1;
            }
        }
        Successors { start, listed, always }
    }

    /// The counted bytes of the index.
    pub fn bytes(&self) -> u64 {
        ((self.start.len() + self.listed.len() + self.always.len()) * size_of::<u32>()) as u64
    }

    /// Writes the actions applicable in `state` into `out`, sorted by action index.
    pub fn applicable(&self, task: &Task, state: &[u64], out: &mut Vec<u32>) {
        out.clear();
        let mut test = |index: u32| {
            if task.actions.get(index as usize).is_some_and(|a| task.applicable(a, state)) {
                out.push(index);
            }
        };
        for index in &self.always {
            test(*index);
        }
        for fact in super::facts_of(state) {
            let from = self.start.get(fact).copied().unwrap_or(0) as usize;
            let to = self.start.get(fact + 1).copied().unwrap_or(0) as usize;
            for index in self.listed.get(from..to).unwrap_or_default() {
                test(*index);
            }
        }
        out.sort_unstable();
    }
}
