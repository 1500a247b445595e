//! Geometry of the scene: rigid transforms and the robots' forward kinematics.
//!
//! Poses are nalgebra isometries (a rotation and a translation) in world coordinates, metres and
//! radians. The problem language writes angles in degrees; the conversion happens once, when a
//! chain is built from a lowered robot.

pub mod codes;
pub mod kinematics;
