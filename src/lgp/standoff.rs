//! Base poses for a mobile robot's switch whose P_pose the solver left in an overlap: the base
//! placement sampler (inverse reachability) of sampling-based task and motion planners, used
//! as a second start.
//!
//! Started from the previous keyframe, P_pose drives the base straight towards the target, and
//! where furniture stands in between the torso ends up inside it: a box 20 cm deep in a table
//! slab has no penetration gradient that leads round the table to the side the arm can reach
//! from. The sampler puts the base on rings around the target, facing it, and keeps the poses
//! where the robot's trunk (the base and whatever rides on it without a revolute joint: the
//! PR2's torso) clears every other shape; the arms are the solver's to move.

use crate::geom::frames::{FrameKind, Frames, Motion};
use crate::geom::kinematics::Pose;
use crate::motion::Problem;

/// The rings' radii around the target (metres): an arm's reach from the base's centre.
const RADII: [f64; 4] = [0.55, 0.65, 0.75, 0.85];
/// Directions tried on each ring.
const DIRECTIONS: usize = 24;

/// A robot's planar base: its frame and its `x`, `y`, `theta` variables.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Base {
    pub frame: usize,
    pub x: usize,
    pub y: usize,
    pub theta: usize,
}

/// The planar base `frame` rides on, if any (a fixed robot's gripper has none).
pub fn base_of(frames: &Frames, frame: usize) -> Option<Base> {
    let mut current = Some(frame);
    while let Some(index) = current {
        let f = frames.frames.get(index)?;
        if let (FrameKind::Base { .. }, Motion::Planar { x, y, theta, .. }) = (f.kind, f.motion) {
            return Some(Base { frame: index, x, y, theta });
        }
        current = f.parent;
    }
    None
}

/// What a standoff query asks for.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Wanted {
    /// The point the gripper has to reach (world x, y).
    pub target: [f64; 2],
    /// How far the trunk stays off every other shape (metres).
    pub clearance: f64,
    /// At most this many poses, each at least `separation` from those before it, nearest the
    /// base's current position first (the least travel).
    pub count: usize,
    pub separation: f64,
}

/// Base poses `[x, y, theta]` around `wanted.target` where the trunk is clear, in `tree` (the
/// keyframe's mode) at configuration `q` (every variable) with the base moved; `theta` is
/// the heading facing the target, unwrapped to the turn nearest `q`'s. Empty when none is.
pub fn standoffs(problem: &Problem, tree: &Frames, q: &[f64], base: Base, wanted: &Wanted) -> Vec<[f64; 3]> {
    let value = |v: usize| q.get(v).copied().unwrap_or(0.0);
    let (here, heading) = ([value(base.x), value(base.y)], value(base.theta));
    let collisions = &problem.collisions;
    let frame = |c: usize| collisions.colliders.get(c).map_or(usize::MAX, |c| c.frame);
    // The pairs of a trunk shape and a shape off the robot.
    let pairs: Vec<(usize, usize)> = collisions
        .pairs
        .iter()
        .copied()
        .filter(|&(a, b)| {
            let (fa, fb) = (frame(a), frame(b));
            let on = |f: usize| tree.descends(f, base.frame);
            (trunk(tree, fa, base.frame) && !on(fb)) || (trunk(tree, fb, base.frame) && !on(fa))
        })
        .collect();
    let mut poses = tree.pose_buffer();
    let mut moved = q.to_vec();
    let mut free: Vec<([f64; 3], f64)> = Vec::new();
    for radius in RADII {
        for k in 0..DIRECTIONS {
            let angle = std::f64::consts::TAU * k as f64 / DIRECTIONS as f64;
            let (x, y) = (wanted.target[0] + radius * angle.cos(), wanted.target[1] + radius * angle.sin());
            let facing = angle + std::f64::consts::PI;
            let theta = facing + std::f64::consts::TAU * ((heading - facing) / std::f64::consts::TAU).round();
            for (v, set) in [(base.x, x), (base.y, y), (base.theta, theta)] {
                if let Some(slot) = moved.get_mut(v) {
                    *slot = set;
                }
            }
            tree.forward(&moved, &mut poses);
            let clear = pairs
                .iter()
                .all(|&(a, b)| collisions.distance(&poses, a, b).is_none_or(|d| d.distance >= wanted.clearance));
            if clear {
                free.push(([x, y, theta], (x - here[0]).hypot(y - here[1])));
            }
        }
    }
    // Nearest first; the sort is stable, so ties keep ring order (deterministic).
    free.sort_by(|a, b| a.1.total_cmp(&b.1));
    let mut chosen: Vec<[f64; 3]> = Vec::new();
    for (pose, _) in free {
        if chosen.len() >= wanted.count {
            break;
        }
        if chosen.iter().all(|c| (c[0] - pose[0]).hypot(c[1] - pose[1]) >= wanted.separation) {
            chosen.push(pose);
        }
    }
    chosen
}

/// `frame` is the base or rides on it through fixed and prismatic joints only.
pub(crate) fn trunk(tree: &Frames, frame: usize, base: usize) -> bool {
    let mut current = Some(frame);
    while let Some(index) = current {
        if index == base {
            return true;
        }
        let Some(f) = tree.frames.get(index) else { return false };
        if matches!(f.motion, Motion::Rotate { .. } | Motion::Planar { .. }) {
            return false;
        }
        current = f.parent;
    }
    false
}

/// The world (x, y) of `frame` at `poses`.
pub fn planar(poses: &[Pose], frame: usize) -> Option<[f64; 2]> {
    poses.get(frame).map(|p| [p.translation.vector.x, p.translation.vector.y])
}
