//! Counterfactual Plan Generation: the labelled dataset the rule learners train on.
//!
//! For every member of the given scenario families, the planner solves the task twice: without
//! the auxiliary objects, and with all of them through their sub-goals Ψ. The difference of the
//! two plans' efforts is the individual treatment effect (ITE, thesis §4.2), and its sign the
//! label: use the auxiliary objects when ITE < 0. docs/reference/dataset.md specifies the rows.
//!
//! ```text
//!  families ─► scenarios ─► run (thread pool) ─► rows in order ─► store (JSON lines, append)
//!                                                                  └─► export: csv | rrl | kg
//! ```

pub mod codes;
pub mod excerpt;
pub mod export;
pub mod features;
pub mod job;
pub mod row;
pub mod run;
pub mod store;
