//! A mobile base's route between two keyframes around the furniture: P_path's initial guess
//! where the straight line between the keyframes' base positions runs through a table.
//!
//! P_path starts from the keyframes linearly interpolated. For an arm that is a fair guess;
//! for a base crossing a room it drives the torso straight through the table in between, and
//! from inside a slab the clearance gradient pushes out sideways, never round the table. The
//! route is the grid search a mobile manipulation stack's global planner does (a 2-D
//! occupancy grid, A*, the path shortened by line of sight): the floor at `CELL` spacing, a
//! cell blocked where some shape of the robot's trunk (the base and what rides on it without a
//! revolute joint), as a disc of its horizontal reach, overlaps an obstacle's footprint at the
//! obstacle's heights. Height matters: the PR2's base box passes under a table top that its
//! torso does not.
//!
//! A blocked cell is not forbidden, only dear: a keyframe stands closer to a table than the
//! trunk's disc allows (its real shapes are clear), so the route leaves it through the blocked
//! cells around it and then keeps to free ones.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use crate::geom::frames::{FrameKind, Frames, Motion};
use crate::geom::kinematics::Pose;
use crate::lgp::standoff::{trunk, Base};
use crate::motion::nlp::Nlp;
use crate::motion::Problem;

/// The grid's spacing (metres).
const CELL: f64 = 0.05;
/// The most cells a side: a larger floor is searched more coarsely.
const MAX_SIDE: usize = 300;
/// The trunk's discs are kept this much further off the obstacles (metres).
const MARGIN: f64 = 0.05;
/// A blocked cell costs this many times its length.
const BLOCKED_COST: f64 = 100.0;

/// A trunk shape as the grid sees it: a disc of `radius` around the base's centre spanning
/// the heights `z`.
struct Disc {
    radius: f64,
    z: [f64; 2],
}

/// An obstacle's footprint (world x, y box) and heights.
struct Footprint {
    min: [f64; 2],
    max: [f64; 2],
    z: [f64; 2],
}

/// The route's grid: the floor, each cell blocked or free.
struct Grid {
    origin: [f64; 2],
    cell: f64,
    nx: usize,
    ny: usize,
    blocked: Vec<bool>,
}

impl Grid {
    fn cell_of(&self, p: [f64; 2]) -> (usize, usize) {
        let index = |v: f64, o: f64, n: usize| (((v - o) / self.cell).round().max(0.0) as usize).min(n - 1);
        (index(p[0], self.origin[0], self.nx), index(p[1], self.origin[1], self.ny))
    }

    fn centre(&self, (i, j): (usize, usize)) -> [f64; 2] {
        [self.origin[0] + i as f64 * self.cell, self.origin[1] + j as f64 * self.cell]
    }

    fn is_blocked(&self, (i, j): (usize, usize)) -> bool {
        self.blocked.get(j * self.nx + i).copied().unwrap_or(true)
    }

    /// The straight segment between two points crosses no blocked cell (sampled at half cells).
    fn clear(&self, a: [f64; 2], b: [f64; 2]) -> bool {
        let length = (b[0] - a[0]).hypot(b[1] - a[1]);
        let samples = ((length / (self.cell / 2.0)).ceil() as usize).max(1);
        (0..=samples).all(|k| {
            let s = k as f64 / samples as f64;
            !self.is_blocked(self.cell_of([a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1])]))
        })
    }
}

/// The floor as `base`'s trunk sees it at configuration `q` (every variable) in `tree`.
fn grid(problem: &Problem, tree: &Frames, q: &[f64], base: Base, ends: [[f64; 2]; 2]) -> Grid {
    let mut poses = tree.pose_buffer();
    tree.forward(q, &mut poses);
    let base_pose = poses.get(base.frame).copied().unwrap_or_else(Pose::identity);
    let mut discs = Vec::new();
    let mut footprints = Vec::new();
    for collider in &problem.collisions.colliders {
        let world = poses.get(collider.frame).copied().unwrap_or_else(Pose::identity) * collider.local;
        let aabb = collider.shape.compute_aabb(&world);
        if trunk(tree, collider.frame, base.frame) {
            // The shape's reach from the base's centre, over its box's corners in the base's
            // frame: a disc that covers it at every heading.
            let local = collider.shape.compute_aabb(&(base_pose.inverse() * world));
            let radius = [local.mins.x.abs(), local.maxs.x.abs()]
                .iter()
                .flat_map(|x| [local.mins.y.abs(), local.maxs.y.abs()].map(|y| x.hypot(y)))
                .fold(0.0, f64::max);
            discs.push(Disc { radius, z: [aabb.mins.z, aabb.maxs.z] });
        } else if !tree.descends(collider.frame, base.frame) {
            footprints.push(Footprint {
                min: [aabb.mins.x, aabb.mins.y],
                max: [aabb.maxs.x, aabb.maxs.y],
                z: [aabb.mins.z, aabb.maxs.z],
            });
        }
    }
    // The floor: every obstacle and both ends, with a disc's room round them.
    let room = discs.iter().map(|d| d.radius).fold(0.0, f64::max) + MARGIN + CELL;
    let (mut min, mut max) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for point in footprints.iter().flat_map(|f| [f.min, f.max]).chain(ends) {
        min = [min[0].min(point[0] - room), min[1].min(point[1] - room)];
        max = [max[0].max(point[0] + room), max[1].max(point[1] + room)];
    }
    let cell = ((max[0] - min[0]).max(max[1] - min[1]) / MAX_SIDE as f64).max(CELL);
    let side = |extent: f64| ((extent / cell).ceil() as usize + 1).clamp(1, MAX_SIDE + 1);
    let (nx, ny) = (side(max[0] - min[0]), side(max[1] - min[1]));
    let blocked = (0..ny)
        .flat_map(|j| (0..nx).map(move |i| [min[0] + i as f64 * cell, min[1] + j as f64 * cell]))
        .map(|p| {
            footprints.iter().any(|f| {
                let gap = (f.min[0] - p[0])
                    .max(p[0] - f.max[0])
                    .max(0.0)
                    .hypot((f.min[1] - p[1]).max(p[1] - f.max[1]).max(0.0));
                discs.iter().any(|d| d.z[0] < f.z[1] && f.z[0] < d.z[1] && gap < d.radius + MARGIN)
            })
        })
        .collect();
    Grid { origin: min, cell, nx, ny, blocked }
}

/// The base positions (world x, y) from `from` to `to` around the obstacles, shortened by line
/// of sight, as `points` points evenly spaced along the route (the last at `to`); `None` when
/// the straight line is already clear.
pub fn route(
    problem: &Problem,
    tree: &Frames,
    q: &[f64],
    base: Base,
    ends: [[f64; 2]; 2],
    points: usize,
) -> Option<Vec<[f64; 2]>> {
    let [from, to] = ends;
    let grid = grid(problem, tree, q, base, ends);
    if grid.clear(from, to) {
        return None;
    }
    let cells = search(&grid, grid.cell_of(from), grid.cell_of(to))?;
    // The route's corners: from each kept point, the farthest cell in line of sight.
    let mut corners = vec![from];
    let mut k = 0;
    while k + 1 < cells.len() {
        let here = *corners.last().unwrap_or(&from);
        let mut next = k + 1;
        for (m, &c) in cells.iter().enumerate().skip(k + 1) {
            if grid.clear(here, grid.centre(c)) {
                next = m;
            }
        }
        if let Some(&cell) = cells.get(next) {
            corners.push(grid.centre(cell));
        }
        k = next;
    }
    if let Some(last) = corners.last_mut() {
        *last = to;
    }
    Some(resample(&corners, points))
}

/// A* over the grid, 8-connected, a blocked cell's length at `BLOCKED_COST` times; the cells
/// from `start` to `goal`.
fn search(grid: &Grid, start: (usize, usize), goal: (usize, usize)) -> Option<Vec<(usize, usize)>> {
    let index = |(i, j): (usize, usize)| j * grid.nx + i;
    let h = |(i, j): (usize, usize)| {
        let (dx, dy) = (i.abs_diff(goal.0) as f64, j.abs_diff(goal.1) as f64);
        dx.max(dy) + (std::f64::consts::SQRT_2 - 1.0) * dx.min(dy)
    };
    let mut cost = vec![f64::INFINITY; grid.nx * grid.ny];
    let mut parent = vec![usize::MAX; grid.nx * grid.ny];
    let mut open = BinaryHeap::new();
    // Costs in millicells as integers keep the heap's order total and deterministic.
    let key = |f: f64| Reverse((f * 1000.0).round() as u64);
    *cost.get_mut(index(start))? = 0.0;
    open.push((key(h(start)), index(start)));
    while let Some((_, at)) = open.pop() {
        let here = (at % grid.nx, at / grid.nx);
        if here == goal {
            let mut cells = vec![here];
            let mut k = at;
            while let Some(&p) = parent.get(k).filter(|&&p| p != usize::MAX) {
                cells.push((p % grid.nx, p / grid.nx));
                k = p;
            }
            cells.reverse();
            return Some(cells);
        }
        let g = cost.get(at).copied().unwrap_or(f64::INFINITY);
        for (di, dj) in [(-1, 0), (1, 0), (0, -1), (0, 1), (-1, -1), (-1, 1), (1, -1), (1, 1)] {
            let (Some(i), Some(j)) = (here.0.checked_add_signed(di), here.1.checked_add_signed(dj)) else { continue };
            if i >= grid.nx || j >= grid.ny {
                continue;
            }
            let step = if di != 0 && dj != 0 { std::f64::consts::SQRT_2 } else { 1.0 };
            let next = g + if grid.is_blocked((i, j)) { step * BLOCKED_COST } else { step };
            let n = index((i, j));
            if let (Some(known), Some(from)) = (cost.get_mut(n), parent.get_mut(n)) {
                if next < *known {
                    (*known, *from) = (next, at);
                    open.push((key(next + h((i, j))), n));
                }
            }
        }
    }
    None
}

/// `points` points evenly spaced by arc length along the polyline `corners`, the first one
/// step past `corners[0]` and the last at its end.
fn resample(corners: &[[f64; 2]], points: usize) -> Vec<[f64; 2]> {
    let segments: Vec<([f64; 2], [f64; 2], f64)> =
        corners.iter().zip(corners.iter().skip(1)).map(|(&a, &b)| (a, b, (b[0] - a[0]).hypot(b[1] - a[1]))).collect();
    let total: f64 = segments.iter().map(|s| s.2).sum();
    let end = corners.last().copied().unwrap_or([0.0; 2]);
    (1..=points)
        .map(|k| {
            let mut along = total * k as f64 / points as f64;
            for &(a, b, length) in &segments {
                if along <= length && length > 0.0 {
                    let s = along / length;
                    return [a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1])];
                }
                along -= length;
            }
            end
        })
        .collect()
}

/// Replaces the base positions of `guess` (P_path's initial trajectory, `steps` whole
/// configurations a plan step, keyframes last) by a [`route`] wherever a planar base's straight
/// line between two keyframes is blocked; the headings and every other joint stay linearly
/// interpolated. Whether any step was rerouted.
pub fn reroute(problem: &Problem, guess: &mut [Vec<f64>], steps: usize) -> bool {
    let nlp = Nlp::new(problem);
    let bases: Vec<Base> = problem
        .frames
        .frames
        .iter()
        .enumerate()
        .filter_map(|(frame, f)| match (f.kind, f.motion) {
            (FrameKind::Base { .. }, Motion::Planar { x, y, theta, .. }) => Some(Base { frame, x, y, theta }),
            _ => None,
        })
        .collect();
    let mut rerouted = false;
    for step in 0..guess.len() / steps.max(1) {
        let first = step * steps;
        let from = match first.checked_sub(1) {
            Some(previous) => guess.get(previous).cloned().unwrap_or_default(),
            None => problem.start.clone(),
        };
        let Some(to) = guess.get(first + steps - 1).cloned() else { continue };
        let value = |q: &[f64], v: usize| q.get(v).copied().unwrap_or(0.0);
        for &base in &bases {
            let ends = [[value(&from, base.x), value(&from, base.y)], [value(&to, base.x), value(&to, base.y)]];
            if (ends[1][0] - ends[0][0]).hypot(ends[1][1] - ends[0][1]) < CELL {
                continue;
            }
            let tree = nlp.tree(isize::try_from(first).unwrap_or(isize::MAX));
            let Some(points) = route(problem, tree, &from, base, ends, steps) else { continue };
            for (row, point) in guess.iter_mut().skip(first).zip(points) {
                for (v, set) in [(base.x, point[0]), (base.y, point[1])] {
                    if let Some(slot) = row.get_mut(v) {
                        *slot = set;
                    }
                }
            }
            rerouted = true;
        }
    }
    rerouted
}
