//! Forward kinematics of one robot by joint vector: a view of the frame tree
//! ([`crate::geom::frames`]), which holds the one implementation of the conventions below and
//! computes every pose; this module names the poses by link and gripper for the reference effort.
//!
//! The conventions are URDF's, which is where the bundled chains come from
//! (docs/reference/effort.md states them with the checks):
//!
//! - the base frame is `at` translated, rotated by `yaw` about world z;
//! - a joint's child link is `parent · T(at) · R(rpy) · M(q)`: the joint origin is applied before
//!   its motion, and the motion `M(q)` is about (revolute, continuous) or along (prismatic) the
//!   joint's `axis` expressed in the joint frame;
//! - `rpy (R, P, Y)` (degrees) is the fixed-axis rotation `Rz(Y) · Ry(P) · Rx(R)`: roll about x
//!   first, then pitch about the original y, then yaw about the original z;
//! - a gripper frame is `link · T(at) · R(rpy)` on its link (`base` is the base frame).
//!
//! A joint's parent must be `base` or an earlier joint, so one forward pass over the joints in
//! declaration order computes every pose without recursion. A joint vector has one value per
//! joint, fixed ones included (their value is ignored), where the frame tree's configuration has
//! one per moving variable; [`Chain`] maps the one onto the other.

use std::fmt;

use nalgebra::{Isometry3, Translation3, UnitQuaternion};

use crate::diag::Code;
use crate::geom::codes;
use crate::geom::frames::{Frames, Motion};
use crate::model::Robot;

/// A rigid transform in world coordinates (metres, radians).
pub type Pose = Isometry3<f64>;

/// Why a robot's chain cannot be built or evaluated.
#[derive(Clone, Debug, PartialEq)]
pub enum KinematicsError {
    /// A joint's parent is neither `base` nor an earlier joint.
    UnknownParent { robot: String, joint: String, parent: String },
    /// A gripper sits on a link that is neither `base` nor a joint's link.
    UnknownLink { robot: String, gripper: String, link: String },
    /// A moving joint's axis is the zero vector.
    ZeroAxis { robot: String, joint: String },
    /// The start configuration names a joint the robot does not have.
    UnknownJoint { robot: String, joint: String },
    /// A joint vector with the wrong number of values.
    WrongLength { robot: String, expected: usize, found: usize },
}

impl KinematicsError {
    /// The registered code of the error (E08xx), which `irsc explain` documents.
    pub fn code(&self) -> &'static Code {
        match self {
            KinematicsError::UnknownParent { .. } => &codes::UNKNOWN_PARENT,
            KinematicsError::UnknownLink { .. } => &codes::UNKNOWN_LINK,
            KinematicsError::ZeroAxis { .. } => &codes::ZERO_AXIS,
            KinematicsError::UnknownJoint { .. } => &codes::UNKNOWN_JOINT,
            KinematicsError::WrongLength { .. } => &codes::WRONG_LENGTH,
        }
    }
}

impl fmt::Display for KinematicsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            KinematicsError::UnknownParent { robot, joint, parent } => write!(
                f,
                "joint `{joint}` of robot `{robot}` has parent `{parent}`, which is neither `base` nor an earlier joint"
            ),
            KinematicsError::UnknownLink { robot, gripper, link } => {
                write!(f, "gripper `{gripper}` of robot `{robot}` is on unknown link `{link}`")
            }
            KinematicsError::ZeroAxis { robot, joint } => {
                write!(f, "joint `{joint}` of robot `{robot}` moves about the zero axis")
            }
            KinematicsError::UnknownJoint { robot, joint } => {
                write!(f, "the start configuration of robot `{robot}` names unknown joint `{joint}`")
            }
            KinematicsError::WrongLength { robot, expected, found } => {
                write!(f, "robot `{robot}` has {expected} joints but the joint vector has {found} values")
            }
        }
    }
}

impl std::error::Error for KinematicsError {}

/// The world poses of a robot's frames at one configuration.
#[derive(Clone, Debug, PartialEq)]
pub struct Poses {
    pub base: Pose,
    /// Every joint's child link, in joint order.
    pub links: Vec<(String, Pose)>,
    /// Every gripper frame, in declaration order.
    pub grippers: Vec<(String, Pose)>,
}

impl Poses {
    /// The pose of a link by name (`base` is the base frame).
    pub fn link(&self, name: &str) -> Option<&Pose> {
        if name == "base" {
            return Some(&self.base);
        }
        self.links.iter().find(|(link, _)| link == name).map(|(_, pose)| pose)
    }

    /// The pose of a gripper frame by name.
    pub fn gripper(&self, name: &str) -> Option<&Pose> {
        self.grippers.iter().find(|(gripper, _)| gripper == name).map(|(_, pose)| pose)
    }
}

/// The frame `T(at) · R(rpy)`, `rpy` in degrees (see the module documentation for the order).
pub fn frame(at: [f64; 3], rpy_deg: [f64; 3]) -> Pose {
    let [x, y, z] = at;
    let [roll, pitch, yaw] = rpy_deg.map(f64::to_radians);
    Isometry3::from_parts(Translation3::new(x, y, z), UnitQuaternion::from_euler_angles(roll, pitch, yaw))
}

/// A planar base pose: `at` translated, `yaw` (radians) about world z.
pub fn base_pose(at: [f64; 3], yaw: f64) -> Pose {
    let [x, y, z] = at;
    Isometry3::from_parts(Translation3::new(x, y, z), UnitQuaternion::from_euler_angles(0.0, 0.0, yaw))
}

/// A robot's kinematic chain, ready to be evaluated at joint vectors: its frame tree
/// ([`Frames::of_robot`], the base fixed at its start pose) with the joints' and grippers' frames.
#[derive(Clone, Debug, PartialEq)]
pub struct Chain {
    pub robot: String,
    /// The start configuration, one value per joint (unlisted joints at 0).
    pub start: Vec<f64>,
    tree: Frames,
    /// For every joint in declaration order: its names, its frame and its variable (`None`: fixed).
    joints: Vec<(String, usize, Option<usize>)>,
    /// For every gripper in declaration order: its name and frame.
    grippers: Vec<(String, usize)>,
    /// The base's frame.
    base: usize,
}

impl Chain {
    /// Builds the chain of a lowered robot and checks its links and start configuration.
    pub fn new(robot: &Robot) -> Result<Chain, KinematicsError> {
        let tree = Frames::of_robot(robot)?;
        // `Frames::of_robot` adds the base, then every joint's link, then every gripper, in
        // declaration order.
        let base = 0;
        let joints: Vec<(String, usize, Option<usize>)> = robot
            .joints
            .iter()
            .enumerate()
            .map(|(index, joint)| {
                let frame = base + 1 + index;
                let var = tree.frames.get(frame).and_then(|f| match f.motion {
                    Motion::Rotate { var, .. } | Motion::Slide { var, .. } => Some(var),
                    Motion::Fixed | Motion::Planar { .. } => None,
                });
                (joint.name.clone(), frame, var)
            })
            .collect();
        let grippers = robot
            .grippers
            .iter()
            .enumerate()
            .map(|(index, gripper)| (gripper.name.clone(), base + 1 + joints.len() + index))
            .collect();
        let mut start = vec![0.0; joints.len()];
        for (joint, value) in &robot.start {
            // `Frames::of_robot` has rejected a start value of an unknown joint.
            if let Some(slot) = joints.iter().position(|(name, _, _)| name == joint).and_then(|i| start.get_mut(i)) {
                *slot = *value;
            }
        }
        Ok(Chain { robot: robot.name.clone(), start, tree, joints, grippers, base })
    }

    /// The index of a joint in joint vectors.
    pub fn joint_index(&self, name: &str) -> Option<usize> {
        self.joints.iter().position(|(joint, _, _)| joint == name)
    }

    /// The poses at the start configuration with the base at its start pose.
    pub fn start_poses(&self) -> Poses {
        self.evaluate(&self.tree, &self.start)
    }

    /// The poses at joint vector `q` with the base at its start pose.
    pub fn poses(&self, q: &[f64]) -> Result<Poses, KinematicsError> {
        self.check_length(q)?;
        Ok(self.evaluate(&self.tree, q))
    }

    /// The poses at joint vector `q` with the base frame at `base` (a planar base that moved).
    /// The tree is copied with the base's origin replaced, so this allocates; the evaluations the
    /// effort and the optimiser repeat use the start base or [`Frames::forward`] directly.
    pub fn poses_at(&self, base: &Pose, q: &[f64]) -> Result<Poses, KinematicsError> {
        self.check_length(q)?;
        let mut tree = self.tree.clone();
        if let Some(frame) = tree.frames.get_mut(self.base) {
            frame.origin = *base;
        }
        Ok(self.evaluate(&tree, q))
    }

    fn check_length(&self, q: &[f64]) -> Result<(), KinematicsError> {
        if q.len() == self.joints.len() {
            return Ok(());
        }
        Err(KinematicsError::WrongLength { robot: self.robot.clone(), expected: self.joints.len(), found: q.len() })
    }

    /// One forward pass of `tree` (this chain's or a copy with another base) at joint vector `q`.
    fn evaluate(&self, tree: &Frames, q: &[f64]) -> Poses {
        let mut values = vec![0.0; tree.variables.len()];
        for ((_, _, var), value) in self.joints.iter().zip(q) {
            if let Some(slot) = var.and_then(|var| values.get_mut(var)) {
                *slot = *value;
            }
        }
        let mut poses = tree.pose_buffer();
        tree.forward(&values, &mut poses);
        let at = |frame: usize| poses.get(frame).copied().unwrap_or_else(Pose::identity);
        Poses {
            base: at(self.base),
            links: self.joints.iter().map(|(name, frame, _)| (name.clone(), at(*frame))).collect(),
            grippers: self.grippers.iter().map(|(name, frame)| (name.clone(), at(*frame))).collect(),
        }
    }
}

/// The world poses of a robot's frames at its start configuration.
pub fn start_poses(robot: &Robot) -> Result<Poses, KinematicsError> {
    Ok(Chain::new(robot)?.start_poses())
}
