//! Forward kinematics: the world pose of every link and gripper of a lowered robot at a joint vector.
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
//! declaration order computes every pose without recursion.

use std::fmt;

use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};

use crate::diag::Code;
use crate::geom::codes;
use crate::model::{JointKind, Robot};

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

/// How a joint moves its child link.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Motion {
    Fixed,
    /// Rotation by the joint value (radians) about the unit axis.
    Rotate(Unit<Vector3<f64>>),
    /// Translation by the joint value (metres) along the unit axis.
    Slide(Unit<Vector3<f64>>),
}

/// One joint of a [`Chain`].
#[derive(Clone, Debug, PartialEq)]
pub struct ChainJoint {
    /// The joint's name, which is also its child link's name.
    pub name: String,
    /// The parent joint's index; `None` is the base.
    pub parent: Option<usize>,
    /// The joint frame in the parent link's frame.
    pub origin: Pose,
    pub motion: Motion,
    /// Radians or metres; `None` means unlimited.
    pub limits: Option<(f64, f64)>,
}

/// A gripper frame of a [`Chain`].
#[derive(Clone, Debug, PartialEq)]
pub struct ChainGripper {
    pub name: String,
    /// The link's joint index; `None` is the base.
    pub link: Option<usize>,
    /// The gripper frame in the link's frame.
    pub origin: Pose,
}

/// A robot's kinematic chain, ready to be evaluated at joint vectors.
#[derive(Clone, Debug, PartialEq)]
pub struct Chain {
    pub robot: String,
    /// The base frame in the world at the start.
    pub base: Pose,
    /// In declaration order; a joint vector has one value per joint, in this order (fixed joints
    /// included, their value is ignored).
    pub joints: Vec<ChainJoint>,
    pub grippers: Vec<ChainGripper>,
    /// The start configuration (unlisted joints at 0).
    pub start: Vec<f64>,
}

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

/// The link a joint or gripper is mounted on: `Some(None)` for the base, `Some(Some(i))` for
/// joint `i` declared before it, `None` for a name that is neither.
fn link_of(joints: &[ChainJoint], link: &str) -> Option<Option<usize>> {
    if link == "base" {
        Some(None)
    } else {
        joints.iter().position(|j| j.name == link).map(Some)
    }
}

impl Chain {
    /// Builds the chain of a lowered robot and checks its links and start configuration.
    pub fn new(robot: &Robot) -> Result<Chain, KinematicsError> {
        let name = robot.name.clone();
        let mut joints: Vec<ChainJoint> = Vec::with_capacity(robot.joints.len());
        for joint in &robot.joints {
            let parent = link_of(&joints, &joint.parent).ok_or_else(|| KinematicsError::UnknownParent {
                robot: name.clone(),
                joint: joint.name.clone(),
                parent: joint.parent.clone(),
            })?;
            let axis = || {
                Unit::try_new(Vector3::from(joint.axis), 1e-12)
                    .ok_or_else(|| KinematicsError::ZeroAxis { robot: name.clone(), joint: joint.name.clone() })
            };
            let motion = match joint.kind {
                JointKind::Fixed => Motion::Fixed,
                JointKind::Revolute | JointKind::Continuous => Motion::Rotate(axis()?),
                JointKind::Prismatic => Motion::Slide(axis()?),
            };
            joints.push(ChainJoint {
                name: joint.name.clone(),
                parent,
                origin: frame(joint.origin, joint.rpy_deg),
                motion,
                limits: joint.limits,
            });
        }
        let mut grippers = Vec::with_capacity(robot.grippers.len());
        for gripper in &robot.grippers {
            let link = link_of(&joints, &gripper.link).ok_or_else(|| KinematicsError::UnknownLink {
                robot: name.clone(),
                gripper: gripper.name.clone(),
                link: gripper.link.clone(),
            })?;
            grippers.push(ChainGripper {
                name: gripper.name.clone(),
                link,
                origin: frame(gripper.origin, gripper.rpy_deg),
            });
        }
        let mut start = vec![0.0; joints.len()];
        for (joint, value) in &robot.start {
            let slot = joints
                .iter()
                .position(|j| &j.name == joint)
                .and_then(|index| start.get_mut(index))
                .ok_or_else(|| KinematicsError::UnknownJoint { robot: name.clone(), joint: joint.clone() })?;
            *slot = *value;
        }
        let base = frame(robot.base.position, [0.0, 0.0, robot.base.yaw_deg]);
        Ok(Chain { robot: name, base, joints, grippers, start })
    }

    /// The index of a joint in joint vectors.
    pub fn joint_index(&self, name: &str) -> Option<usize> {
        self.joints.iter().position(|j| j.name == name)
    }

    /// The poses at the start configuration with the base at its start pose.
    pub fn start_poses(&self) -> Poses {
        self.evaluate(&self.base, &self.start)
    }

    /// The poses at joint vector `q` with the base at its start pose.
    pub fn poses(&self, q: &[f64]) -> Result<Poses, KinematicsError> {
        self.poses_at(&self.base, q)
    }

    /// The poses at joint vector `q` with the base frame at `base` (a planar base that moved).
    pub fn poses_at(&self, base: &Pose, q: &[f64]) -> Result<Poses, KinematicsError> {
        if q.len() != self.joints.len() {
            return Err(KinematicsError::WrongLength {
                robot: self.robot.clone(),
                expected: self.joints.len(),
                found: q.len(),
            });
        }
        Ok(self.evaluate(base, q))
    }

    /// The forward pass; `q` has one value per joint (the callers check it).
    fn evaluate(&self, base: &Pose, q: &[f64]) -> Poses {
        let mut links: Vec<(String, Pose)> = Vec::with_capacity(self.joints.len());
        for (joint, value) in self.joints.iter().zip(q) {
            let parent = link_pose(base, &links, joint.parent);
            let motion = match joint.motion {
                Motion::Fixed => Pose::identity(),
                Motion::Rotate(axis) => {
                    Isometry3::from_parts(Translation3::identity(), UnitQuaternion::from_axis_angle(&axis, *value))
                }
                Motion::Slide(axis) => {
                    Isometry3::from_parts(Translation3::from(axis.into_inner() * *value), UnitQuaternion::identity())
                }
            };
            links.push((joint.name.clone(), parent * joint.origin * motion));
        }
        let grippers = self
            .grippers
            .iter()
            .map(|gripper| (gripper.name.clone(), link_pose(base, &links, gripper.link) * gripper.origin))
            .collect();
        Poses { base: *base, links, grippers }
    }
}

/// The pose of the link with joint index `index` among those computed so far (`None`: the base).
fn link_pose(base: &Pose, links: &[(String, Pose)], index: Option<usize>) -> Pose {
    // Chain::new only admits parents that are earlier joints, so the lookup always succeeds.
    index.and_then(|i| links.get(i)).map_or(*base, |(_, pose)| *pose)
}

/// The world poses of a robot's frames at its start configuration.
pub fn start_poses(robot: &Robot) -> Result<Poses, KinematicsError> {
    Ok(Chain::new(robot)?.start_poses())
}
