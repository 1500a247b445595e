//! Logic-Geometric Programming: a validated symbolic plan becomes a skeleton of modes and
//! switches ([`skeleton`]), each switch a keyframe whose terms come from the actions' motion
//! constraints ([`keyframe`]), solved by `motion`'s optimiser as the bounds P_pose, P_seq and
//! P_path, cheapest first ([`bounds`]), the path held against `motion`'s independent checker.
//!
//! See docs/dev/lgp.md for the design and what is not covered yet.

pub mod bounds;
pub mod clearance;
pub mod codes;
pub mod drive;
pub mod keyframe;
pub mod placement;
pub mod route;
pub mod skeleton;
pub mod standoff;
pub mod trajectory;

pub use bounds::{run, Bound, BoundReport, Lgp, Settings};
pub use skeleton::{skeleton, Constraint, Holder, Mode, Skeleton, SkeletonError, Switch};
