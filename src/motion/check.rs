//! The independent trajectory checker: every term's value recomputed from a trajectory of whole
//! configurations with the frame tree's forward kinematics and parry's distance queries, without
//! the optimiser's NLP, features or Jacobians, so that a test can hold a solve's report against
//! it.

use nalgebra::{Point3, Vector3};
use parry3d_f64::query;

use crate::geom::frames::Frames;
use crate::geom::kinematics::Pose;
use crate::model::Shape;
use crate::motion::feature::Feature;
use crate::motion::problem::{Kind, Problem};
use crate::motion::report::Violation;

/// What the checker found.
#[derive(Clone, Debug, PartialEq)]
pub struct Checked {
    /// The sum of the squared values of the sum-of-squares terms.
    pub cost: f64,
    pub eq_max: f64,
    pub ineq_max: f64,
    /// Per term, in term order: its largest violation (constraints) or its cost.
    pub terms: Vec<Violation>,
}

/// The world poses of every frame at each slice of `trajectory` (whole configurations), index
/// 0 the start and index `t + 1` slice `t`, each in the tree of its slice's mode, and that
/// mode's index into the trees (the tree after that many switches), which are returned too.
fn slice_poses(problem: &Problem, trajectory: &[Vec<f64>]) -> (Vec<(Vec<Pose>, usize)>, Vec<Frames>) {
    let mut out = Vec::new();
    let mut tree = problem.frames.clone();
    let mut trees = vec![tree.clone()];
    let mut applied = 0;
    let mut poses = tree.pose_buffer();
    tree.forward(&problem.start, &mut poses);
    out.push((poses.clone(), 0));
    for (t, q) in trajectory.iter().enumerate() {
        while let Some(switch) = problem.switches.get(applied).filter(|s| s.slice <= t) {
            // Re-parent at the switch's relative pose, measured at the start configuration.
            let mut at_start = tree.pose_buffer();
            tree.forward(&problem.start, &mut at_start);
            let parent = at_start.get(switch.parent).copied().unwrap_or_else(Pose::identity);
            if let Some(slot) = at_start.get_mut(switch.child) {
                *slot = parent * switch.relative;
            }
            tree.attach(switch.child, Some(switch.parent), &at_start);
            trees.push(tree.clone());
            applied += 1;
        }
        tree.forward(q, &mut poses);
        out.push((poses.clone(), applied));
    }
    (out, trees)
}

/// The signed distance of two colliders by parry's queries: its distance, 0 for touching or
/// penetrating shapes, whose depth its contact query gives.
fn signed_distance(problem: &Problem, poses: &[Pose], a: usize, b: usize) -> Option<f64> {
    let (ca, cb) = (problem.collisions.colliders.get(a)?, problem.collisions.colliders.get(b)?);
    let pose = |f: usize| poses.get(f).copied().unwrap_or_else(Pose::identity);
    let (pa, pb) = (pose(ca.frame) * ca.local, pose(cb.frame) * cb.local);
    Some(match query::distance(&pa, &*ca.shape, &pb, &*cb.shape) {
        Ok(d) if d > 0.0 => d,
        _ => query::contact(&pa, &*ca.shape, &pb, &*cb.shape, 0.0).ok().flatten().map_or(0.0, |c| c.dist),
    })
}

fn position(poses: &[Pose], frame: usize) -> Vector3<f64> {
    poses.get(frame).map_or_else(Vector3::zeros, |p| p.translation.vector)
}

fn first_shape(frames: &Frames, frame: usize) -> Option<&Shape> {
    frames.frames.get(frame).and_then(|f| f.shapes.first()).map(|c| &c.shape)
}

/// The feature's values at one slice, from poses and the configuration alone.
fn values(problem: &Problem, feature: &Feature, poses: &[Pose], q: &[f64], tree: &Frames) -> Vec<f64> {
    let frames = &problem.frames;
    let pose = |f: usize| poses.get(f).copied().unwrap_or_else(Pose::identity);
    match *feature {
        Feature::Position { frame, relative_to } => {
            let p = match relative_to {
                None => position(poses, frame),
                Some(b) => pose(b).inverse_transform_vector(&(position(poses, frame) - position(poses, b))),
            };
            vec![p.x, p.y, p.z]
        }
        Feature::Orientation { frame, relative_to } => {
            let r = match relative_to {
                None => pose(frame).rotation,
                Some(b) => pose(b).rotation.inverse() * pose(frame).rotation,
            };
            vec![r.w, r.i, r.j, r.k]
        }
        Feature::Vector { from, from_point, to, to_point } => {
            let d = pose(to) * Point3::from(to_point) - pose(from) * Point3::from(from_point);
            vec![d.x, d.y, d.z]
        }
        Feature::Distance { a, b, margin } => vec![margin - signed_distance(problem, poses, a, b).unwrap_or(0.0)],
        Feature::Clearance { ref pairs, margin, range } => pairs
            .iter()
            .map(|&(a, b)| {
                let frame = |c: usize| problem.collisions.colliders.get(c).map(|c| c.frame);
                // A pair riding on one another in this mode (held, placed) is not measured.
                let rides = match (frame(a), frame(b)) {
                    (Some(fa), Some(fb)) => tree.descends(fa, fb) || tree.descends(fb, fa),
                    _ => true,
                };
                let d = if rides { range } else { signed_distance(problem, poses, a, b).unwrap_or(range) };
                margin - d.min(range)
            })
            .collect(),
        Feature::JointLimits { margin } => problem
            .active
            .iter()
            .filter_map(|&v| {
                let (lo, hi) = frames.variables.get(v)?.limits?;
                let x = q.get(v).copied().unwrap_or(0.0);
                Some([lo + margin - x, x - hi + margin])
            })
            .flatten()
            .collect(),
        Feature::Joints => problem.active.iter().map(|&v| q.get(v).copied().unwrap_or(0.0)).collect(),
        Feature::Above { object, support } => {
            let half = |f: usize| match first_shape(frames, f) {
                Some(Shape::Box { size }) => size[2] / 2.0,
                Some(Shape::Cylinder { height, .. }) => height / 2.0,
                Some(Shape::Sphere { radius }) => *radius,
                Some(Shape::Capsule { radius, length }) => radius + length / 2.0,
                None => 0.0,
            };
            vec![position(poses, support).z + half(support) - (position(poses, object).z - half(object))]
        }
        Feature::Inside { object, support, margin } => {
            let local = pose(support).inverse_transform_vector(&(position(poses, object) - position(poses, support)));
            let (hx, hy) = match first_shape(frames, support) {
                Some(Shape::Box { size }) => (size[0] / 2.0, size[1] / 2.0),
                Some(Shape::Cylinder { radius, .. } | Shape::Sphere { radius } | Shape::Capsule { radius, .. }) => {
                    (*radius, *radius)
                }
                None => (0.0, 0.0),
            };
            let (hx, hy) = (hx - margin, hy - margin);
            vec![local.x - hx, -local.x - hx, local.y - hy, -local.y - hy]
        }
        Feature::Upright { frame } => {
            let z = pose(frame).rotation * Vector3::z();
            vec![z.x, z.y, z.z - 1.0]
        }
        // `check` evaluates it at the halfway configuration ([`midway`]).
        Feature::Midway(ref inner) => values(problem, inner, poses, q, tree),
    }
}

/// Counts one residual `v` of `worst`'s term at `slice`: a cost's square, or a constraint's
/// violation into the largest of its kind and the term's worst.
fn tally(checked: &mut Checked, worst: &mut Violation, v: f64, slice: usize) {
    let amount = match worst.kind {
        Kind::Squares => {
            checked.cost += v * v;
            worst.amount += v * v;
            return;
        }
        Kind::Equal => v.abs(),
        Kind::Inequal => v.max(0.0),
    };
    if worst.kind == Kind::Equal {
        checked.eq_max = checked.eq_max.max(amount);
    } else {
        checked.ineq_max = checked.ineq_max.max(amount);
    }
    if amount > worst.amount {
        worst.amount = amount;
        worst.slice = slice;
    }
}

/// A [`Feature::Midway`] term: its inner feature at the configuration halfway between each
/// slice and the one before it (the start before slice 0), in the earlier slice's mode.
fn midway(
    problem: &Problem,
    term: &crate::motion::problem::Term,
    inner: &Feature,
    trajectory: &[Vec<f64>],
    trees: &[Frames],
    poses: &[(Vec<Pose>, usize)],
    checked: &mut Checked,
) -> Violation {
    let mut worst = Violation { term: term.name.clone(), kind: term.kind, slice: term.first, amount: 0.0 };
    for t in term.first..=term.last {
        let now = trajectory.get(t).unwrap_or(&problem.start);
        let before = t.checked_sub(1).and_then(|s| trajectory.get(s)).unwrap_or(&problem.start);
        let q: Vec<f64> = before.iter().zip(now).map(|(a, b)| 0.5 * (a + b)).collect();
        // `poses[t]` is slice t − 1 (index 0 the start): its mode's tree.
        let tree = poses.get(t).and_then(|(_, mode)| trees.get(*mode)).unwrap_or(&problem.frames);
        let mut at = tree.pose_buffer();
        tree.forward(&q, &mut at);
        for (component, value) in values(problem, inner, &at, &q, tree).iter().enumerate() {
            let target = term.target.get(component).copied().unwrap_or(0.0);
            tally(checked, &mut worst, term.scale * (value - target), t);
        }
    }
    worst
}

/// Recomputes every term of `problem` on `trajectory` (one whole configuration per slice).
pub fn check(problem: &Problem, trajectory: &[Vec<f64>]) -> Checked {
    let (poses, trees) = slice_poses(problem, trajectory);
    let mut checked = Checked { cost: 0.0, eq_max: 0.0, ineq_max: 0.0, terms: Vec::new() };
    for term in &problem.terms {
        if let Feature::Midway(inner) = &term.feature {
            let worst = midway(problem, term, inner, trajectory, &trees, &poses, &mut checked);
            checked.terms.push(worst);
            continue;
        }
        let k = term.order;
        // The feature at slice s (−1 and −2 are the start) is at index s + 1 of `poses`.
        let at = |s: isize| -> Vec<f64> {
            let index = usize::try_from(s + 1).unwrap_or(0);
            let q = usize::try_from(s).ok().and_then(|t| trajectory.get(t)).unwrap_or(&problem.start);
            poses.get(index).map_or_else(Vec::new, |(p, mode)| {
                values(problem, &term.feature, p, q, trees.get(*mode).unwrap_or(&problem.frames))
            })
        };
        let mut worst = Violation { term: term.name.clone(), kind: term.kind, slice: term.first, amount: 0.0 };
        for t in term.first..=term.last {
            let t = t as isize;
            let now = at(t);
            // Orientations are compared up to the quaternion's sign: each earlier slice's
            // quaternion is taken on the side of the later one's.
            let orientation = matches!(term.feature, Feature::Orientation { .. });
            let toward = |earlier: Vec<f64>, later: &[f64]| -> Vec<f64> {
                let dot: f64 = earlier.iter().zip(later).map(|(a, b)| a * b).sum();
                if orientation && dot < 0.0 {
                    earlier.iter().map(|v| -v).collect()
                } else {
                    earlier
                }
            };
            let diff: Vec<f64> = match k {
                0 => now,
                1 => {
                    let before = toward(at(t - 1), &now);
                    now.iter().zip(before).map(|(a, b)| a - b).collect()
                }
                _ => {
                    let before = toward(at(t - 1), &now);
                    let earliest = toward(at(t - 2), &before);
                    now.iter().zip(&before).zip(earliest).map(|((a, b), c)| a - 2.0 * b + c).collect()
                }
            };
            for (component, d) in diff.iter().enumerate() {
                let target = term.target.get(component).copied().unwrap_or(0.0);
                tally(&mut checked, &mut worst, term.scale * (d / problem.tau.powi(k as i32) - target), t as usize);
            }
        }
        checked.terms.push(worst);
    }
    checked
}
