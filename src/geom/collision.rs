//! Collision: parry shapes on the frames of a [`Frames`] tree, the pairs the model checks, their
//! signed distances (negative inside) with witness points and normals, distance gradients from
//! the witness points' Jacobians, and a sweep-and-prune broad phase.
//!
//! The pairs checked: every robot shape against every body; a body that rests on another (an
//! object: items, trays, goal regions) against every other body except its support and what
//! rests on it; shapes of different robots against each other; and a robot's own shapes except
//! adjacent ones (a shape and the nearest shaped frame above it, which touch at their joint).
//! Two bodies that rest on nothing (furniture, walls) never move and are not checked.

use nalgebra::{Point3, Vector3};
use parry3d_f64::bounding_volume::{Aabb, BoundingVolume};
use parry3d_f64::query::{self, ClosestPoints};
use parry3d_f64::shape::{Ball, Capsule, Cuboid, Cylinder, Shape as ParryShape};

use crate::geom::frames::{FrameKind, Frames, Jacobian};
use crate::geom::kinematics::{frame, Pose};
use crate::model::Shape;

/// One collision shape on a frame.
pub struct Collider {
    /// The frame it is fixed on.
    pub frame: usize,
    /// The shape's pose in the frame (parry's cylinders stand on y; ours on z, turned here).
    pub local: Pose,
    pub shape: Box<dyn ParryShape>,
}

impl std::fmt::Debug for Collider {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Collider").field("frame", &self.frame).field("local", &self.local).finish_non_exhaustive()
    }
}

/// The signed distance of one checked pair at one configuration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Distance {
    /// Collider indices.
    pub a: usize,
    pub b: usize,
    /// Metres; negative is the penetration depth.
    pub distance: f64,
    /// Witness points in world coordinates: the closest (or deepest) points of each shape.
    pub point_a: Point3<f64>,
    pub point_b: Point3<f64>,
    /// Unit normal from a to b: moving b along it increases the distance.
    pub normal: Vector3<f64>,
}

/// The colliders of a frame tree and the pairs the model checks.
#[derive(Debug)]
pub struct Collisions {
    pub colliders: Vec<Collider>,
    /// Every checked pair `(a, b)` with `a < b`, in collider order.
    pub pairs: Vec<(usize, usize)>,
    /// `checked[a * n + b]` for `a < b`: the pair is in `pairs` (the broad phase's filter).
    checked: Vec<bool>,
}

/// Scratch space for the broad phase, allocated once.
#[derive(Debug, Default)]
pub struct BroadPhase {
    boxes: Vec<Aabb>,
    order: Vec<usize>,
}

/// The parry shape and its pose in the frame of a model shape.
fn parry_shape(shape: &Shape) -> (Box<dyn ParryShape>, Pose) {
    match *shape {
        Shape::Box { size: [x, y, z] } => {
            (Box::new(Cuboid::new(Vector3::new(x / 2.0, y / 2.0, z / 2.0))), Pose::identity())
        }
        Shape::Sphere { radius } => (Box::new(Ball::new(radius)), Pose::identity()),
        // parry's cylinder's axis is y; a quarter turn about x stands it on z.
        Shape::Cylinder { radius, height } => {
            (Box::new(Cylinder::new(height / 2.0, radius)), frame([0.0; 3], [90.0, 0.0, 0.0]))
        }
        Shape::Capsule { radius, length } => (Box::new(Capsule::new_z(length / 2.0, radius)), Pose::identity()),
    }
}

/// What a frame is to pair selection.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Role {
    Robot(usize),
    /// A body resting on the body at this frame index.
    Object(usize),
    World,
}

impl Collisions {
    /// The colliders of every shaped frame and the pairs the model checks.
    pub fn new(frames: &Frames) -> Collisions {
        let mut colliders = Vec::new();
        for (index, f) in frames.frames.iter().enumerate() {
            for collision in &f.shapes {
                let (shape, turn) = parry_shape(&collision.shape);
                colliders.push(Collider {
                    frame: index,
                    local: frame(collision.origin, collision.rpy_deg) * turn,
                    shape,
                });
            }
        }
        let role = |frame: usize| match frames.frames.get(frame).map(|f| f.kind) {
            Some(FrameKind::Base { robot } | FrameKind::Link { robot } | FrameKind::Gripper { robot }) => {
                Role::Robot(robot)
            }
            Some(FrameKind::Body { support: Some(support) }) => Role::Object(support),
            Some(FrameKind::Body { support: None }) | None => Role::World,
        };
        let n = colliders.len();
        let mut pairs = Vec::new();
        let mut checked = vec![false; n * n];
        for (a, ca) in colliders.iter().enumerate() {
            for (b, cb) in colliders.iter().enumerate().skip(a + 1) {
                let (fa, fb) = (ca.frame, cb.frame);
                let check = match (role(fa), role(fb)) {
                    (Role::World, Role::World) => false,
                    (Role::Robot(ra), Role::Robot(rb)) if ra == rb => {
                        fa != fb && frames.shaped_ancestor(fa) != Some(fb) && frames.shaped_ancestor(fb) != Some(fa)
                    }
                    (Role::Robot(_), _) | (_, Role::Robot(_)) => true,
                    (Role::Object(sa), Role::Object(sb)) => sa != fb && sb != fa,
                    (Role::Object(support), Role::World) => support != fb,
                    (Role::World, Role::Object(support)) => support != fa,
                };
                if check {
                    pairs.push((a, b));
                    if let Some(slot) = checked.get_mut(a * n + b) {
                        *slot = true;
                    }
                }
            }
        }
        Collisions { colliders, pairs, checked }
    }

    /// The world pose of collider `index` at the frame poses `poses`.
    pub fn pose(&self, poses: &[Pose], index: usize) -> Pose {
        self.colliders
            .get(index)
            .map(|c| poses.get(c.frame).copied().unwrap_or_else(Pose::identity) * c.local)
            .unwrap_or_else(Pose::identity)
    }

    /// The signed distance of colliders `a` and `b` at `poses`; `None` only for a shape pair
    /// parry cannot measure (none of the shapes the languages have).
    pub fn distance(&self, poses: &[Pose], a: usize, b: usize) -> Option<Distance> {
        let (ca, cb) = (self.colliders.get(a)?, self.colliders.get(b)?);
        let (pa, pb) = (self.pose(poses, a), self.pose(poses, b));
        match query::closest_points(&pa, &*ca.shape, &pb, &*cb.shape, f64::MAX).ok()? {
            ClosestPoints::WithinMargin(point_a, point_b) => {
                let delta = point_b - point_a;
                let distance = delta.norm();
                // Touching shapes (distance 0) have no direction between their witness points;
                // the contact query's normal stands in.
                let normal = if distance > 1e-12 {
                    delta / distance
                } else {
                    query::contact(&pa, &*ca.shape, &pb, &*cb.shape, 0.0).ok()??.normal1.into_inner()
                };
                Some(Distance { a, b, distance, point_a, point_b, normal })
            }
            ClosestPoints::Intersecting | ClosestPoints::Disjoint => {
                let contact = query::contact(&pa, &*ca.shape, &pb, &*cb.shape, 0.0).ok()??;
                Some(Distance {
                    a,
                    b,
                    distance: contact.dist,
                    point_a: contact.point1,
                    point_b: contact.point2,
                    normal: contact.normal1.into_inner(),
                })
            }
        }
    }

    /// The signed distance of colliders `a` and `b` when it may be below `range`: `None` when
    /// their bounding boxes, each grown by half the range, do not overlap (the boxes' gap, a
    /// lower bound of the shapes' distance, is then above the range), so a caller that clips
    /// distances at `range` needs no narrow-phase query for far pairs.
    pub fn within(&self, poses: &[Pose], a: usize, b: usize, range: f64) -> Option<Distance> {
        let (ca, cb) = (self.colliders.get(a)?, self.colliders.get(b)?);
        let box_a = ca.shape.compute_aabb(&self.pose(poses, a)).loosened(range / 2.0);
        let box_b = cb.shape.compute_aabb(&self.pose(poses, b)).loosened(range / 2.0);
        if !box_a.intersects(&box_b) {
            return None;
        }
        self.distance(poses, a, b)
    }

    /// The signed distance of every checked pair, in pair order, into `out` (cleared first).
    pub fn all(&self, poses: &[Pose], out: &mut Vec<Distance>) {
        out.clear();
        out.extend(self.pairs.iter().filter_map(|&(a, b)| self.distance(poses, a, b)));
    }

    /// The signed distance of every checked pair closer than `margin` (bounding boxes grown by
    /// half the margin each overlap), into `out` (cleared first), found by sweep and prune on
    /// x: the work grows with the number of shapes and of near pairs, not of all pairs.
    pub fn near(&self, poses: &[Pose], margin: f64, scratch: &mut BroadPhase, out: &mut Vec<Distance>) {
        out.clear();
        let n = self.colliders.len();
        scratch.boxes.clear();
        for (index, collider) in self.colliders.iter().enumerate() {
            scratch.boxes.push(collider.shape.compute_aabb(&self.pose(poses, index)).loosened(margin / 2.0));
        }
        scratch.order.clear();
        scratch.order.extend(0..n);
        let boxes = &scratch.boxes;
        let min_x = |i: usize| boxes.get(i).map_or(f64::INFINITY, |b| b.mins.x);
        scratch.order.sort_unstable_by(|&i, &j| min_x(i).total_cmp(&min_x(j)));
        for (rank, &i) in scratch.order.iter().enumerate() {
            let Some(bi) = boxes.get(i) else { continue };
            for &j in scratch.order.iter().skip(rank + 1) {
                let Some(bj) = boxes.get(j) else { continue };
                if bj.mins.x > bi.maxs.x {
                    break;
                }
                let (a, b) = (i.min(j), i.max(j));
                if !self.checked.get(a * n + b).copied().unwrap_or(false) || !bi.intersects(bj) {
                    continue;
                }
                if let Some(distance) = self.distance(poses, a, b) {
                    if distance.distance < margin {
                        out.push(distance);
                    }
                }
            }
        }
        out.sort_unstable_by_key(|d| (d.a, d.b));
    }

    /// The gradient of a pair's distance with respect to the configuration into `out` (one
    /// value per variable): `nᵀ (J_b(p_b) − J_a(p_a))`, the witness points taken as fixed on
    /// their frames. `jac_a` and `jac_b` are scratch Jacobians with one column per variable.
    pub fn gradient(
        &self,
        frames: &Frames,
        poses: &[Pose],
        d: &Distance,
        jac_a: &mut Jacobian,
        jac_b: &mut Jacobian,
        out: &mut [f64],
    ) {
        let frame_of = |i: usize| self.colliders.get(i).map(|c| c.frame);
        let (Some(fa), Some(fb)) = (frame_of(d.a), frame_of(d.b)) else { return };
        frames.jacobian(poses, fa, &d.point_a, jac_a);
        frames.jacobian(poses, fb, &d.point_b, jac_b);
        for (column, slot) in out.iter_mut().enumerate() {
            *slot =
                d.normal.iter().enumerate().map(|(row, n)| n * (jac_b.get(row, column) - jac_a.get(row, column))).sum();
        }
    }
}
