//! Geometry of the scene: rigid transforms, the robots' forward kinematics, the frame tree with
//! its Jacobians and attachments, and collision (parry shapes, signed distances, gradients).
//!
//! Poses are nalgebra isometries (a rotation and a translation) in world coordinates, metres and
//! radians. The problem language writes angles in degrees; the conversion happens once, when a
//! chain is built from a lowered robot.

pub mod codes;
pub mod collision;
pub mod frames;
pub mod kinematics;
