//! The scene of a member: rigid bodies and robots (bases, joint chains, grippers, their collision
//! shapes) as lowered from a problem file's `body` and `robot` items.

use crate::source::Span;

/// A body's shape and dimensions in metres.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    Box {
        size: [f64; 3],
    },
    Cylinder {
        radius: f64,
        height: f64,
    },
    Sphere {
        radius: f64,
    },
    /// A segment of `length` along the local z axis, centred, with its ends rounded by `radius`
    /// (the whole capsule is `length + 2 radius` long).
    Capsule {
        radius: f64,
        length: f64,
    },
}

/// A collision shape on a robot frame (its base, a link or a gripper), placed in that frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Collision {
    pub shape: Shape,
    /// The shape's centre in the frame (metres).
    pub origin: [f64; 3],
    /// Roll, pitch, yaw in degrees (the joints' convention, docs/reference/effort.md).
    pub rpy_deg: [f64; 3],
}

/// A rigid body of the scene in its initial pose.
#[derive(Clone, Debug, PartialEq)]
pub struct Body {
    pub name: String,
    /// The object this body is (`body of NAME`, `body NAME of OBJECT`); `None` for a body that is
    /// no object (a wall). The effort, `distance` and the features find objects through this.
    pub object: Option<String>,
    pub shape: Shape,
    /// The centre in world coordinates (metres).
    pub position: [f64; 3],
    /// Roll, pitch, yaw in degrees (`yaw Y` is `(0, 0, Y)`).
    pub rpy_deg: [f64; 3],
    /// The centre the reference code used (its object centres, 2.5–10 cm above the table tops
    /// for the bundled items): the reference effort and `distance` read this, so that labels
    /// and datasets stay the reference's while `position` puts the body where it is.
    pub reference: [f64; 3],
    /// The body it rests on.
    pub on: Option<String>,
    /// The declaration's name, where the scene lints point.
    pub span: Span,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BaseKind {
    /// x, y and heading move.
    Planar,
    Fixed,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Base {
    pub kind: BaseKind,
    pub position: [f64; 3],
    pub yaw_deg: f64,
    /// The base body's collision shape in the base frame.
    pub link: Option<Collision>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointKind {
    Revolute,
    Continuous,
    Prismatic,
    Fixed,
}

/// One joint of a robot; its child link has the joint's name.
#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    pub name: String,
    pub kind: JointKind,
    /// `base` or the name of an earlier joint.
    pub parent: String,
    /// The joint frame relative to the parent link (metres); default the origin.
    pub origin: [f64; 3],
    /// Roll, pitch, yaw in degrees; default zero.
    pub rpy_deg: [f64; 3],
    /// Default `(0, 0, 1)`.
    pub axis: [f64; 3],
    /// Radians (revolute) or metres (prismatic); `None` means unlimited.
    pub limits: Option<(f64, f64)>,
    /// The child link's collision shape in the link frame.
    pub link: Option<Collision>,
}

/// A named gripper frame on a link.
#[derive(Clone, Debug, PartialEq)]
pub struct Gripper {
    pub name: String,
    /// The object this gripper frame is (`gripper of NAME`), as for [`Body::object`].
    pub object: Option<String>,
    pub link: String,
    pub origin: [f64; 3],
    pub rpy_deg: [f64; 3],
    /// The gripper's collision shape in the gripper frame.
    pub shape: Option<Collision>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Robot {
    pub name: String,
    pub base: Base,
    pub joints: Vec<Joint>,
    pub grippers: Vec<Gripper>,
    /// Start values of the listed joints (unlisted joints start at 0).
    pub start: Vec<(String, f64)>,
    /// The declaration's name, where the scene lints point.
    pub span: Span,
}
