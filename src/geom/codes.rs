//! Error codes of geometry (E08xx): a robot's kinematic chain that cannot be built or evaluated.
//!
//! Checking a problem file reports the declaration errors a chain would meet with a span
//! (E0319–E0321); these codes are for chains built at run time, from a lowered robot that was not
//! checked (a library caller's) or at a joint vector of the wrong length, so they have no span.

use crate::diag::{Code, Severity};

pub static UNKNOWN_PARENT: Code = Code {
    code: "E0801",
    name: "kinematics-unknown-parent",
    severity: Severity::Error,
    summary: "a joint's parent is neither `base` nor an earlier joint of the robot",
    why: "A chain is evaluated in one pass over the joints in declaration order, so a joint's \
          parent link must already have its pose; checking a problem file reports the same \
          mistake as E0319 with its span.",
    example: "problem p for serving\nrobot arm\n  base fixed at (0, 0, 0)\n  joint elbow: revolute parent shoulder\n  joint shoulder: revolute parent base",
    fix: "problem p for serving\nrobot arm\n  base fixed at (0, 0, 0)\n  joint shoulder: revolute parent base\n  joint elbow: revolute parent shoulder",
};

pub static UNKNOWN_LINK: Code = Code {
    code: "E0802",
    name: "kinematics-unknown-link",
    severity: Severity::Error,
    summary: "a gripper sits on a link that is neither `base` nor a joint's link",
    why: "A gripper's pose is its link's pose composed with its own origin; a link the chain does \
          not have has no pose. Checking a problem file reports the same mistake as E0320.",
    example: "problem p for serving\nrobot arm\n  base fixed at (0, 0, 0)\n  gripper hand on wrist",
    fix: "problem p for serving\nrobot arm\n  base fixed at (0, 0, 0)\n  joint wrist: revolute parent base\n  gripper hand on wrist",
};

pub static ZERO_AXIS: Code = Code {
    code: "E0803",
    name: "kinematics-zero-axis",
    severity: Severity::Error,
    summary: "a moving joint's axis is the zero vector",
    why: "A revolute, continuous or prismatic joint moves about or along its unit axis; the zero \
          vector has no direction, so the joint's motion is undefined.",
    example:
        "problem p for serving\nrobot arm\n  base fixed at (0, 0, 0)\n  joint j: revolute parent base axis (0, 0, 0)",
    fix: "problem p for serving\nrobot arm\n  base fixed at (0, 0, 0)\n  joint j: revolute parent base axis (0, 0, 1)",
};

pub static UNKNOWN_JOINT: Code = Code {
    code: "E0804",
    name: "kinematics-unknown-joint",
    severity: Severity::Error,
    summary: "a robot's start configuration names a joint the robot does not have",
    why: "The start configuration sets listed joints and leaves the others at 0; a value for a \
          joint that does not exist is a misspelling whose intended joint would silently stay at \
          0. Checking a problem file reports the same mistake as E0321.",
    example:
        "problem p for serving\nrobot arm\n  base fixed at (0, 0, 0)\n  joint j: revolute parent base\n  start k = 0.5",
    fix:
        "problem p for serving\nrobot arm\n  base fixed at (0, 0, 0)\n  joint j: revolute parent base\n  start j = 0.5",
};

pub static WRONG_LENGTH: Code = Code {
    code: "E0805",
    name: "kinematics-wrong-vector-length",
    severity: Severity::Error,
    summary: "a joint vector has a different number of values than the robot has joints",
    why: "A joint vector has one value per joint in declaration order, fixed joints included; \
          with more or fewer values the values cannot be matched to joints.",
    example: "# Chain::poses(&[0.0]) on a robot with two joints",
    fix: "# pass one value per joint, e.g. chain.start.clone()",
};

pub static VALUE_OUTSIDE_LIMITS: Code = Code {
    code: "W0806",
    name: "value-outside-limits",
    severity: Severity::Warning,
    summary: "a configuration value given on the command line is outside its joint's limits",
    why: "`irsc scene --q` evaluates any configuration, also one the robot cannot reach, so that a \
          pose can be inspected; a value outside the joint's `limits` is shown as asked and \
          flagged, since a planner would never choose it.",
    example: "irsc scene domains/serving/domain.irsd domains/serving/serving.irsp --q pr2.torso_lift=0.5",
    fix: "irsc scene domains/serving/domain.irsd domains/serving/serving.irsp --q pr2.torso_lift=0.3",
};

/// Every code this stage can report.
pub static ALL: &[&Code] =
    &[&UNKNOWN_PARENT, &UNKNOWN_LINK, &ZERO_AXIS, &UNKNOWN_JOINT, &WRONG_LENGTH, &VALUE_OUTSIDE_LIMITS];
