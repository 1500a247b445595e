//! Task-level planning: grounding, search and plan validation (work in progress for the planning issue).

pub mod chain;
pub mod codes;
pub mod effort;
pub mod ground;
pub mod member;
pub mod search;
pub mod validate;

/// One step of a plan: a ground action, e.g. `(pick pr2R obj0)`.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Step {
    pub action: String,
    pub args: Vec<String>,
}

impl Step {
    /// The step as VAL and the IPC write it: `(pick pr2R obj0)`.
    pub fn text(&self) -> String {
        if self.args.is_empty() {
            format!("({})", self.action)
        } else {
            format!("({} {})", self.action, self.args.join(" "))
        }
    }
}
