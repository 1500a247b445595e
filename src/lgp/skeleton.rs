//! The skeleton of a plan: per step a switch with the step's motion constraints bound to its
//! arguments, and the mode after it (which object rests on what, which rides on which gripper).

use std::collections::BTreeMap;

use crate::ir::{self, MotionKind};
use crate::lgp::codes;
use crate::model::{Instance, Step};

/// One motion constraint of a step, its arguments the scene's frame names.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Constraint {
    /// The gripper touches the object, which rides rigidly on it from this switch on.
    Grasp { gripper: String, object: String },
    /// The gripper lets go of the object.
    Release { gripper: String, object: String },
    /// The object rests upright on top of the support, inside its footprint.
    RestOn { object: String, support: String },
    /// The gripper touches the object without holding it.
    Reach { gripper: String, object: String },
    /// The held container is tilted above the target.
    Pour { container: String, target: String },
    /// The object passes from the giver, which holds it, to the taker: both grippers on it at
    /// the switch, the object riding on the taker from it on.
    HandOver { giver: String, taker: String, object: String },
}

/// What an object is attached to in a mode.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Holder {
    /// Where it stands in the scene (its body's support, or nothing).
    Scene,
    /// Riding on a gripper.
    Gripper(String),
    /// Put down on a support by a release.
    Support(String),
}

/// The objects a switch or an earlier one moved, by name, and what holds each; an object not
/// listed is where the scene puts it.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Mode {
    pub holders: BTreeMap<String, Holder>,
}

impl Mode {
    /// What holds `object`.
    pub fn holder(&self, object: &str) -> &Holder {
        self.holders.get(object).unwrap_or(&Holder::Scene)
    }
}

/// One plan step as a mode switch: its keyframe's constraints and the mode after it.
#[derive(Clone, Debug, PartialEq)]
pub struct Switch {
    /// 0-based, in plan order.
    pub step: usize,
    /// The step as the plan prints it, `(pick pr2R obj0)`.
    pub action: String,
    pub constraints: Vec<Constraint>,
    /// The mode from this switch on.
    pub mode: Mode,
}

/// A plan's modes and switches.
#[derive(Clone, Debug, PartialEq)]
pub struct Skeleton {
    /// The mode before the first switch: every object where the scene puts it.
    pub initial: Mode,
    pub switches: Vec<Switch>,
}

/// A plan that has no skeleton.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SkeletonError {
    #[error("step {step} `{action}` names an action the domain does not have")]
    UnknownAction { step: usize, action: String },
    #[error("step {step} `{action}` binds motion argument {position} to no argument of the step")]
    UnboundArgument { step: usize, action: String, position: usize },
    #[error("step {step} `{action}`: `{object}` has no frame in the scene")]
    NoFrame { step: usize, action: String, object: String },
    #[error("step {step} `{action}`: the `{kind}` constraint has no keyframe terms without a `rest-on` of its object in the same step")]
    Unsupported { step: usize, action: String, kind: &'static str },
    #[error("step {step} `{action}`: `{gripper}` lets go of `{object}`, which it does not hold there ({holder})")]
    NotHeld { step: usize, action: String, gripper: String, object: String, holder: String },
}

impl SkeletonError {
    /// The registered code (E12xx).
    pub fn code(&self) -> &'static crate::diag::Code {
        match self {
            SkeletonError::UnknownAction { .. } | SkeletonError::UnboundArgument { .. } => &codes::UNKNOWN_ACTION,
            SkeletonError::NoFrame { .. } => &codes::NO_FRAME,
            SkeletonError::Unsupported { .. } => &codes::UNSUPPORTED,
            SkeletonError::NotHeld { .. } => &codes::NOT_HELD,
        }
    }
}

/// The skeleton of `plan` (validated against the member): each step's motion constraints bound
/// to its arguments, checked to name frames of the member's scene.
pub fn skeleton(domain: &ir::Domain, instance: &Instance, plan: &[Step]) -> Result<Skeleton, SkeletonError> {
    let frames = frame_names(instance);
    let mut mode = Mode::default();
    let mut switches = Vec::new();
    for (step, s) in plan.iter().enumerate() {
        let action = s.text();
        let Some(lifted) = domain.actions.iter().find(|a| a.name == s.action) else {
            return Err(SkeletonError::UnknownAction { step, action });
        };
        let mut constraints = Vec::new();
        for motion in &lifted.motion {
            let mut args = Vec::new();
            for (position, slot) in motion.args.iter().enumerate() {
                let Some(name) = s.args.get(*slot) else {
                    return Err(SkeletonError::UnboundArgument { step, action, position });
                };
                if !frames.contains(name.as_str()) {
                    return Err(SkeletonError::NoFrame { step, action, object: name.clone() });
                }
                args.push(name.clone());
            }
            let arg = |i: usize| args.get(i).cloned().unwrap_or_default();
            let constraint = match motion.kind {
                MotionKind::Grasp => Constraint::Grasp { gripper: arg(0), object: arg(1) },
                MotionKind::Release => Constraint::Release { gripper: arg(0), object: arg(1) },
                MotionKind::RestOn => Constraint::RestOn { object: arg(0), support: arg(1) },
                MotionKind::Reach => Constraint::Reach { gripper: arg(0), object: arg(1) },
                MotionKind::Pour => Constraint::Pour { container: arg(0), target: arg(1) },
                MotionKind::HandOver => Constraint::HandOver { giver: arg(0), taker: arg(1), object: arg(2) },
            };
            constraints.push(constraint);
        }
        // A release puts the object down on the support its step's rest-on names: without one
        // the object's pose after the switch is not defined.
        for constraint in &constraints {
            if let Constraint::Release { object, .. } = constraint {
                let rests =
                    constraints.iter().any(|c| matches!(c, Constraint::RestOn { object: o, .. } if o == object));
                if !rests {
                    return Err(SkeletonError::Unsupported { step, action, kind: MotionKind::Release.as_str() });
                }
            }
        }
        // A release or hand-over lets go of what its gripper holds: the object's pose at the
        // switch is its grasp on that gripper, which an object held elsewhere does not have.
        for constraint in &constraints {
            if let Constraint::Release { gripper, object } | Constraint::HandOver { giver: gripper, object, .. } =
                constraint
            {
                let holder = mode.holder(object);
                if holder != &Holder::Gripper(gripper.clone()) {
                    let holder = match holder {
                        Holder::Scene => "where the scene puts it".to_string(),
                        Holder::Gripper(other) => format!("held by `{other}`"),
                        Holder::Support(support) => format!("on `{support}`"),
                    };
                    let (gripper, object) = (gripper.clone(), object.clone());
                    return Err(SkeletonError::NotHeld { step, action, gripper, object, holder });
                }
            }
        }
        for constraint in &constraints {
            match constraint {
                Constraint::Grasp { gripper, object } | Constraint::HandOver { taker: gripper, object, .. } => {
                    mode.holders.insert(object.clone(), Holder::Gripper(gripper.clone()));
                }
                Constraint::RestOn { object, support } => {
                    mode.holders.insert(object.clone(), Holder::Support(support.clone()));
                }
                _ => {}
            }
        }
        switches.push(Switch { step, action, constraints, mode: mode.clone() });
    }
    Ok(Skeleton { initial: Mode::default(), switches })
}

/// Every frame name of the member's scene that an object can be: bodies and grippers.
fn frame_names(instance: &Instance) -> std::collections::BTreeSet<&str> {
    let bodies = instance.bodies.iter().map(|b| b.name.as_str());
    let grippers = instance.robots.iter().flat_map(|r| r.grippers.iter().map(|g| g.name.as_str()));
    bodies.chain(grippers).collect()
}
