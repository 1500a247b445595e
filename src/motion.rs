//! Motion: a KOMO-style trajectory optimiser over a member's frame tree (`geom`).
//!
//! A [`problem::Problem`] holds the decision variables (the active configuration variables at
//! each of `T` time slices, the start configuration fixed before the first), the mode switches
//! (an object riding on a gripper from a slice on) and the terms: features of the configuration
//! ([`feature::Feature`]) over slice ranges, of order 0, 1 or 2 (the value, its velocity or its
//! acceleration as finite differences of neighbouring slices), each a sum of squares, an
//! equality or an inequality with a scale and a target. [`solve::solve`] minimises the sums of
//! squares subject to the constraints by an augmented Lagrangian whose inner Gauss–Newton steps
//! are sparse banded QPs solved by clarabel, and returns a [`report::Report`]. [`check`]
//! recomputes every term's violation from a trajectory independently of the optimiser.
//!
//! See docs/dev/motion.md for the formulation and the solver's design.

pub mod check;
pub mod codes;
pub mod feature;
pub mod nlp;
pub mod problem;
pub mod qp;
pub mod report;
pub mod solve;
pub mod spec;

pub use feature::Feature;
pub use problem::{Kind, Problem, ProblemError, Switch, Term};
pub use report::{Report, Termination};
pub use solve::{solve, Options};
