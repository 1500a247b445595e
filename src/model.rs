//! The model every stage shares: ground atoms, literals and formulas, instances, scene types and
//! plan steps.
//!
//! This is the bottom layer: it imports nothing but `std`, `serde` and [`crate::source`], so any
//! stage may use it and none of its types drags a stage in. Lowering produces these values
//! ([`crate::lower`] instantiates a family member into an [`Instance`]); grounding, search,
//! validation, the decision, effort, kinematics, the dataset and the PDDL export read them.

mod atom;
mod formula;
mod instance;
mod scene;
mod step;

pub use atom::{GoalLiteral, GroundAtom, Literal};
pub use formula::Formula;
pub use instance::{Instance, NumericTable, ObjectId};
pub use scene::{Base, BaseKind, Body, Collision, Gripper, Joint, JointKind, Robot, Shape};
pub use step::Step;
