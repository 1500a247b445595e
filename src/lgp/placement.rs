//! A free spot on a support for a place whose P_pose the solver left in an overlap: the
//! placement sampler of sampling-based task and motion planners (PDDLStream's placement
//! streams), used as a second start.
//!
//! P_pose chooses a placement by optimisation from the previous keyframe, so the next item goes
//! where the last one went (the corner of the goal region nearest the robot), and two boxes of
//! the same size overlapping almost fully have no penetration gradient that leads out past the
//! footprint's walls. The sampler looks at the support from above: a grid over its footprint
//! (the centres the `inside` term allows), the bodies already there as rectangles, the item as
//! a disc around its centre (its yaw is the solver's), and the free centre nearest where the
//! solver put the item.

use crate::geom::frames::{FrameKind, Frames};
use crate::geom::kinematics::Pose;
use crate::motion::feature::{half_footprint, half_height};
use crate::motion::Problem;

/// The grid's spacing on the support (metres).
const SPACING: f64 = 0.01;
/// The most grid points a side: a larger support is sampled more coarsely.
const MAX_SIDE: usize = 400;

/// What a free-spot query asks for.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Wanted {
    /// Where the solver left the item's centre (world x, y): the spots nearest it come first.
    pub near: [f64; 2],
    /// How far inside the support's footprint the centre stays (the `inside` term's margin).
    pub margin: f64,
    /// How far the item's disc stays off the other bodies (metres).
    pub clearance: f64,
    /// At most this many spots, each at least `separation` from those before it (a spot the
    /// arm cannot reach is likely to have unreachable neighbours).
    pub count: usize,
    pub separation: f64,
}

/// World positions for `object`'s centre resting on `support`, clear of every other body
/// whose shape reaches into the layer the item would fill: free grid points as `wanted` asks,
/// nearest first. `poses` are every frame's world poses in the problem's tree at the
/// placement's slice. Empty when no point is free.
pub fn free_spots(problem: &Problem, poses: &[Pose], object: usize, support: usize, wanted: &Wanted) -> Vec<[f64; 3]> {
    let Wanted { near, margin, clearance, count, separation } = *wanted;
    let frames: &Frames = &problem.frames;
    let Some(&support_pose) = poses.get(support) else { return Vec::new() };
    let [hx, hy] = half_footprint(frames, support);
    let (hx, hy) = (hx - margin, hy - margin);
    if hx < 0.0 || hy < 0.0 {
        return Vec::new();
    }
    let top = support_pose.translation.vector.z + half_height(frames, support);
    let height = 2.0 * half_height(frames, object);
    let [ox, oy] = half_footprint(frames, object);
    let radius = ox.hypot(oy) + clearance;
    // The other bodies' boxes from above, where they reach into the item's layer.
    let blockers: Vec<[f64; 4]> = problem
        .collisions
        .colliders
        .iter()
        .filter(|c| c.frame != object && c.frame != support)
        .filter(|c| matches!(frames.frames.get(c.frame).map(|f| f.kind), Some(FrameKind::Body { .. })))
        .filter_map(|c| {
            let aabb = c.shape.compute_aabb(&(*poses.get(c.frame)? * c.local));
            let layer = aabb.maxs.z > top + 1e-6 && aabb.mins.z < top + height;
            layer.then_some([aabb.mins.x, aabb.mins.y, aabb.maxs.x, aabb.maxs.y])
        })
        .collect();
    let side = |half: f64| ((2.0 * half / SPACING).ceil() as usize).clamp(1, MAX_SIDE);
    let (nx, ny) = (side(hx), side(hy));
    let mut free: Vec<([f64; 3], f64)> = Vec::new();
    for i in 0..=nx {
        for j in 0..=ny {
            let local = nalgebra::Point3::new(
                -hx + 2.0 * hx * i as f64 / nx as f64,
                -hy + 2.0 * hy * j as f64 / ny as f64,
                0.0,
            );
            let world = support_pose * local;
            let clear = blockers.iter().all(|&[x0, y0, x1, y1]| {
                let dx = (x0 - world.x).max(world.x - x1).max(0.0);
                let dy = (y0 - world.y).max(world.y - y1).max(0.0);
                dx.hypot(dy) > radius
            });
            if clear {
                let distance = (world.x - near[0]).hypot(world.y - near[1]);
                free.push(([world.x, world.y, top + height / 2.0], distance));
            }
        }
    }
    // Nearest first; the sort is stable, so ties keep grid order (deterministic).
    free.sort_by(|a, b| a.1.total_cmp(&b.1));
    let mut spots: Vec<[f64; 3]> = Vec::new();
    for (spot, _) in free {
        if spots.len() >= count {
            break;
        }
        if spots.iter().all(|s| (s[0] - spot[0]).hypot(s[1] - spot[1]) >= separation) {
            spots.push(spot);
        }
    }
    spots
}
