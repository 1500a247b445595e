//! Features: functions of one time slice's configuration (frame poses, distances, joint values),
//! each returning its value and its Jacobian with respect to the active variables.
//!
//! A feature sees one slice through [`At`]: the frame tree of the slice's mode (which objects
//! ride on which grippers), the poses of that tree at the slice's configuration, the colliders
//! and the active variables. The Jacobians are the geometric ones of `geom::frames`, composed
//! by the chain rule; tests/it/motion.rs checks every feature against central finite
//! differences.

use nalgebra::{Point3, Quaternion, Vector3};

use crate::geom::collision::Collisions;
use crate::geom::frames::{Frames, Jacobian};
use crate::geom::kinematics::Pose;
use crate::model::Shape;

/// What a term measures at a slice.
#[derive(Clone, Debug, PartialEq)]
pub enum Feature {
    /// The world position of a frame's origin (3), or with `relative_to` its position in that
    /// frame's coordinates.
    Position { frame: usize, relative_to: Option<usize> },
    /// The frame's orientation as a unit quaternion `(w, x, y, z)` (4), or with `relative_to`
    /// the orientation relative to that frame, `q_b⁻¹ q_a`.
    Orientation { frame: usize, relative_to: Option<usize> },
    /// The world vector from a point fixed on frame `from` to a point fixed on frame `to`
    /// (points in their frames' coordinates) (3).
    Vector { from: usize, from_point: [f64; 3], to: usize, to_point: [f64; 3] },
    /// `margin − d` for the signed distance `d` of colliders `a` and `b` (1): as an inequality
    /// it keeps them at least `margin` apart.
    Distance { a: usize, b: usize, margin: f64 },
    /// For every active variable with limits `(lo, hi)`: `lo + margin − q` and `q − hi + margin`
    /// (2 per limited variable); as an inequality it keeps the joints inside their limits.
    JointLimits { margin: f64 },
    /// The active variables themselves (one each): of order 1 their velocity, of order 2 their
    /// acceleration.
    Joints,
    /// The bottom of `object` above the top of `support`: `top(support) − bottom(object)` (1),
    /// from the shapes' vertical half extents.
    Above { object: usize, support: usize },
    /// The centre of `object` inside the footprint of `support` shrunk by `margin`, in the
    /// support's frame: `±x − (half_x − margin)`, `±y − (half_y − margin)` (4).
    Inside { object: usize, support: usize, margin: f64 },
    /// The frame's z axis minus world z (3): zero when the frame stands upright.
    Upright { frame: usize },
    /// For every pair of colliders `(a, b)`: `margin − min(d, range)` for their signed distance
    /// `d` (one row a pair); as an inequality it keeps every pair at least `margin` apart, as
    /// KOMO's collision inequalities do. A pair whose frames ride on one another in the slice's
    /// mode (a held object and its arm, a placed object and its support) and a pair farther
    /// apart than `range` have the constant `margin − range` and no gradient, so far pairs
    /// need no narrow-phase query; `range` above `margin` keeps every row that can be active
    /// exact.
    Clearance { pairs: Vec<(usize, usize)>, margin: f64, range: f64 },
    /// The inner feature at the configuration halfway between slice `t − 1` and slice `t`, in
    /// slice `t − 1`'s mode (the linear interpolation a path is checked on passes there). Its
    /// rows depend on both slices, half the inner Jacobian each, so its term has order 1; it is
    /// not differenced. A clearance kept halfway as well as at the slices stops the optimiser
    /// from moving a link through another between two slices that are both clear.
    Midway(Box<Feature>),
}

/// One slice as a feature sees it.
pub struct At<'a> {
    /// The frame tree of the slice's mode.
    pub frames: &'a Frames,
    pub collisions: &'a Collisions,
    /// The world pose of every frame at the slice's configuration.
    pub poses: &'a [Pose],
    /// The slice's whole configuration (every variable).
    pub q: &'a [f64],
    /// The optimised variables, in column order.
    pub active: &'a [usize],
}

/// Scratch Jacobians, allocated once per evaluation pass.
pub struct Scratch {
    a: Jacobian,
    b: Jacobian,
}

impl Scratch {
    pub fn new(variables: usize) -> Scratch {
        Scratch { a: Jacobian::zeros(variables), b: Jacobian::zeros(variables) }
    }
}

impl Feature {
    /// The number of values the feature returns.
    pub fn dim(&self, frames: &Frames, active: &[usize]) -> usize {
        match self {
            Feature::Position { .. } | Feature::Vector { .. } | Feature::Upright { .. } => 3,
            Feature::Orientation { .. } | Feature::Inside { .. } => 4,
            Feature::Distance { .. } | Feature::Above { .. } => 1,
            Feature::Joints => active.len(),
            Feature::Clearance { pairs, .. } => pairs.len(),
            Feature::JointLimits { .. } => 2 * limited(frames, active).count(),
            Feature::Midway(inner) => inner.dim(frames, active),
        }
    }

    /// The value into `value` (`dim` entries) and the Jacobian into `jac` (`dim` rows of one
    /// column per active variable, row-major); both are overwritten.
    pub fn eval(&self, at: &At<'_>, scratch: &mut Scratch, value: &mut [f64], jac: &mut [f64]) {
        value.iter_mut().for_each(|v| *v = 0.0);
        jac.iter_mut().for_each(|v| *v = 0.0);
        let columns = at.active.len();
        match *self {
            // The NLP evaluates it at the halfway configuration's poses (motion::nlp).
            Feature::Midway(ref inner) => inner.eval(at, scratch, value, jac),
            Feature::Clearance { ref pairs, margin, range } => {
                let mut gradient = vec![0.0; at.frames.variables.len()];
                for (row, &(a, b)) in pairs.iter().enumerate() {
                    if let Some(slot) = value.get_mut(row) {
                        *slot = margin - range;
                    }
                    if rides(at, a, b) {
                        continue;
                    }
                    let Some(distance) = at.collisions.within(at.poses, a, b, range) else { continue };
                    if distance.distance >= range {
                        continue;
                    }
                    if let Some(slot) = value.get_mut(row) {
                        *slot = margin - distance.distance;
                    }
                    at.collisions.gradient(
                        at.frames,
                        at.poses,
                        &distance,
                        &mut scratch.a,
                        &mut scratch.b,
                        &mut gradient,
                    );
                    for (column, &var) in at.active.iter().enumerate() {
                        set(jac, columns, row, column, -gradient.get(var).copied().unwrap_or(0.0));
                    }
                }
            }
            Feature::Position { frame, relative_to } => {
                let p = origin(at, frame);
                at.frames.jacobian(at.poses, frame, &p, &mut scratch.a);
                match relative_to {
                    None => {
                        put(value, &[p.x, p.y, p.z]);
                        for row in 0..3 {
                            copy_row(at, &scratch.a, row, 1.0, jac, row);
                        }
                    }
                    Some(b) => {
                        let pose_b = pose(at, b);
                        let rel = pose_b.rotation.inverse() * (p.coords - pose_b.translation.vector);
                        put(value, &[rel.x, rel.y, rel.z]);
                        // The velocity of p relative to a point riding on b at p, in b's axes.
                        at.frames.jacobian(at.poses, b, &p, &mut scratch.b);
                        let inverse = pose_b.rotation.inverse();
                        for (column, &var) in at.active.iter().enumerate() {
                            let v = linear(&scratch.a, var) - linear(&scratch.b, var);
                            let r = inverse * v;
                            set(jac, columns, 0, column, r.x);
                            set(jac, columns, 1, column, r.y);
                            set(jac, columns, 2, column, r.z);
                        }
                    }
                }
            }
            Feature::Orientation { frame, relative_to } => {
                let pose_a = pose(at, frame);
                let p = origin(at, frame);
                at.frames.jacobian(at.poses, frame, &p, &mut scratch.a);
                let qa = pose_a.rotation.into_inner();
                let qb = relative_to.map(|b| {
                    at.frames.jacobian(at.poses, b, &origin(at, b), &mut scratch.b);
                    pose(at, b).rotation.into_inner().conjugate()
                });
                let q = qb.map_or(qa, |c| c * qa);
                put(value, &[q.w, q.i, q.j, q.k]);
                for (column, &var) in at.active.iter().enumerate() {
                    // dq/dt = ½ (0, ω) q in world angular velocity; relative: ½ q̄_b (0, ω_a − ω_b) q_a.
                    let mut w = angular(&scratch.a, var);
                    if relative_to.is_some() {
                        w -= angular(&scratch.b, var);
                    }
                    let pure = Quaternion::new(0.0, w.x, w.y, w.z);
                    let dq = qb.map_or(pure * qa, |c| c * pure * qa) * 0.5;
                    for (row, v) in [dq.w, dq.i, dq.j, dq.k].into_iter().enumerate() {
                        set(jac, columns, row, column, v);
                    }
                }
            }
            Feature::Vector { from, from_point, to, to_point } => {
                let pa = pose(at, from) * Point3::from(from_point);
                let pb = pose(at, to) * Point3::from(to_point);
                at.frames.jacobian(at.poses, from, &pa, &mut scratch.a);
                at.frames.jacobian(at.poses, to, &pb, &mut scratch.b);
                let d = pb - pa;
                put(value, &[d.x, d.y, d.z]);
                for row in 0..3 {
                    copy_row(at, &scratch.b, row, 1.0, jac, row);
                    add_row(at, &scratch.a, row, -1.0, jac, row);
                }
            }
            Feature::Distance { a, b, margin } => {
                let Some(distance) = at.collisions.distance(at.poses, a, b) else { return };
                put(value, &[margin - distance.distance]);
                let mut gradient = vec![0.0; at.frames.variables.len()];
                at.collisions.gradient(at.frames, at.poses, &distance, &mut scratch.a, &mut scratch.b, &mut gradient);
                for (column, &var) in at.active.iter().enumerate() {
                    set(jac, columns, 0, column, -gradient.get(var).copied().unwrap_or(0.0));
                }
            }
            Feature::JointLimits { margin } => {
                for (k, (column, lo, hi)) in limited(at.frames, at.active).enumerate() {
                    let q = at.active.get(column).and_then(|&v| at.q.get(v)).copied().unwrap_or(0.0);
                    if let Some(slot) = value.get_mut(2 * k) {
                        *slot = lo + margin - q;
                    }
                    if let Some(slot) = value.get_mut(2 * k + 1) {
                        *slot = q - hi + margin;
                    }
                    set(jac, columns, 2 * k, column, -1.0);
                    set(jac, columns, 2 * k + 1, column, 1.0);
                }
            }
            Feature::Joints => {
                for (column, &var) in at.active.iter().enumerate() {
                    if let Some(slot) = value.get_mut(column) {
                        *slot = at.q.get(var).copied().unwrap_or(0.0);
                    }
                    set(jac, columns, column, column, 1.0);
                }
            }
            Feature::Above { object, support } => {
                let (po, ps) = (origin(at, object), origin(at, support));
                let top = ps.z + half_height(at.frames, support);
                let bottom = po.z - half_height(at.frames, object);
                put(value, &[top - bottom]);
                at.frames.jacobian(at.poses, object, &po, &mut scratch.a);
                at.frames.jacobian(at.poses, support, &ps, &mut scratch.b);
                copy_row(at, &scratch.b, 2, 1.0, jac, 0);
                add_row(at, &scratch.a, 2, -1.0, jac, 0);
            }
            Feature::Inside { object, support, margin } => {
                let po = origin(at, object);
                let pose_s = pose(at, support);
                let inverse = pose_s.rotation.inverse();
                let rel = inverse * (po.coords - pose_s.translation.vector);
                let [hx, hy] = half_footprint(at.frames, support).map(|h| h - margin);
                put(value, &[rel.x - hx, -rel.x - hx, rel.y - hy, -rel.y - hy]);
                at.frames.jacobian(at.poses, object, &po, &mut scratch.a);
                at.frames.jacobian(at.poses, support, &po, &mut scratch.b);
                for (column, &var) in at.active.iter().enumerate() {
                    let r = inverse * (linear(&scratch.a, var) - linear(&scratch.b, var));
                    for (row, v) in [r.x, -r.x, r.y, -r.y].into_iter().enumerate() {
                        set(jac, columns, row, column, v);
                    }
                }
            }
            Feature::Upright { frame } => {
                let z = pose(at, frame).rotation * Vector3::z();
                put(value, &[z.x, z.y, z.z - 1.0]);
                at.frames.jacobian(at.poses, frame, &origin(at, frame), &mut scratch.a);
                for (column, &var) in at.active.iter().enumerate() {
                    let dz = angular(&scratch.a, var).cross(&z);
                    for (row, v) in [dz.x, dz.y, dz.z].into_iter().enumerate() {
                        set(jac, columns, row, column, v);
                    }
                }
            }
        }
    }
}

/// The active variables with limits: `(column, lo, hi)`.
pub fn limited<'a>(frames: &'a Frames, active: &'a [usize]) -> impl Iterator<Item = (usize, f64, f64)> + 'a {
    active
        .iter()
        .enumerate()
        .filter_map(|(column, &var)| frames.variables.get(var).and_then(|v| v.limits).map(|(lo, hi)| (column, lo, hi)))
}

/// Half the vertical extent of a frame's first shape (0 without one), the shape taken as
/// standing upright in its frame.
pub fn half_height(frames: &Frames, frame: usize) -> f64 {
    match frames.frames.get(frame).and_then(|f| f.shapes.first()).map(|c| &c.shape) {
        Some(Shape::Box { size: [_, _, z] }) => z / 2.0,
        Some(Shape::Cylinder { height, .. }) => height / 2.0,
        Some(Shape::Sphere { radius }) => *radius,
        Some(Shape::Capsule { radius, length }) => length / 2.0 + radius,
        None => 0.0,
    }
}

/// Half the x and y extents of a frame's first shape in its frame (0 without one).
pub fn half_footprint(frames: &Frames, frame: usize) -> [f64; 2] {
    match frames.frames.get(frame).and_then(|f| f.shapes.first()).map(|c| &c.shape) {
        Some(Shape::Box { size: [x, y, _] }) => [x / 2.0, y / 2.0],
        Some(Shape::Cylinder { radius, .. } | Shape::Sphere { radius } | Shape::Capsule { radius, .. }) => {
            [*radius, *radius]
        }
        None => [0.0, 0.0],
    }
}

/// Colliders `a` and `b` are on frames one of which rides on the other in the slice's tree.
fn rides(at: &At<'_>, a: usize, b: usize) -> bool {
    let frame = |c: usize| at.collisions.colliders.get(c).map(|c| c.frame);
    let (Some(fa), Some(fb)) = (frame(a), frame(b)) else { return true };
    at.frames.descends(fa, fb) || at.frames.descends(fb, fa)
}

fn pose(at: &At<'_>, frame: usize) -> Pose {
    at.poses.get(frame).copied().unwrap_or_else(Pose::identity)
}

fn origin(at: &At<'_>, frame: usize) -> Point3<f64> {
    Point3::from(pose(at, frame).translation.vector)
}

fn linear(jac: &Jacobian, var: usize) -> Vector3<f64> {
    Vector3::new(jac.get(0, var), jac.get(1, var), jac.get(2, var))
}

fn angular(jac: &Jacobian, var: usize) -> Vector3<f64> {
    Vector3::new(jac.get(3, var), jac.get(4, var), jac.get(5, var))
}

fn put(value: &mut [f64], values: &[f64]) {
    for (slot, v) in value.iter_mut().zip(values) {
        *slot = *v;
    }
}

fn set(jac: &mut [f64], columns: usize, row: usize, column: usize, v: f64) {
    if let Some(slot) = jac.get_mut(row * columns + column) {
        *slot = v;
    }
}

/// `out[row_out] = factor · J[row]` on the active columns.
fn copy_row(at: &At<'_>, jac: &Jacobian, row: usize, factor: f64, out: &mut [f64], row_out: usize) {
    let columns = at.active.len();
    for (column, &var) in at.active.iter().enumerate() {
        set(out, columns, row_out, column, factor * jac.get(row, var));
    }
}

/// `out[row_out] += factor · J[row]` on the active columns.
fn add_row(at: &At<'_>, jac: &Jacobian, row: usize, factor: f64, out: &mut [f64], row_out: usize) {
    let columns = at.active.len();
    for (column, &var) in at.active.iter().enumerate() {
        if let Some(slot) = out.get_mut(row_out * columns + column) {
            *slot += factor * jac.get(row, var);
        }
    }
}
