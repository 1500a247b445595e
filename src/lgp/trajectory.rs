//! An accepted path as `irsc plan --motion` reports it: its constraints checked once more by
//! `motion::check` with the placements where the path lets go of each object, the violations per
//! feature kind in their own units, the trajectory effort (total joint displacement,
//! docs/reference/effort.md) and the time-parameterised trajectory of `--trajectory-out` (ROS's
//! JointTrajectory layout).

use std::collections::BTreeMap;

use serde::Serialize;

use crate::geom::frames::Frames;
use crate::lgp::bounds::{interpolate, Bound, LgpError, Path};
use crate::lgp::drive::{Driven, Rejected, Verdict};
use crate::lgp::keyframe::{self, Fixed};
use crate::lgp::skeleton::{Constraint, Skeleton};
use crate::model::Instance;
use crate::motion::check::check;
use crate::motion::nlp::Nlp;
use crate::motion::report::Violation;
use crate::motion::{Feature, Kind, Problem, ProblemError, Term};
use crate::plan::report::{
    MotionOutcome, MotionReport, PlanReport, RejectedReport, SegmentReport, TimingReport, TrajectoryReport,
    ViolationsReport,
};

/// The duration of one P_path slice in `--trajectory-out` (seconds): the optimiser's `tau`, so
/// the velocities written are the ones its velocity cost measured.
pub const SLICE_SECONDS: f64 = 1.0;

/// What the second check found.
#[derive(Clone, Debug, PartialEq)]
pub struct Rechecked {
    /// The largest violation as the checker's tolerance reads it (each term's scale applied).
    pub max: f64,
    /// The worst violated term.
    pub worst: Option<Violation>,
    /// Per feature kind (`position`, `above`, `joint_limits`…), its largest violation in the
    /// kind's own unit: metres, radians (or metres for prismatic joints), unit-quaternion and
    /// unit-vector components; every constraint kind of the problem is listed, 0 when held.
    pub by_kind: BTreeMap<String, f64>,
}

/// Checks `path` against the skeleton's constraints once more: `motion::check` on the path
/// interpolated linearly with `density` points per slice, each released object placed where the
/// path's gripper holds it at the release keyframe (so the touch terms hold by construction and
/// the rest-on terms judge where the object was really put down).
pub fn recheck(
    instance: &Instance,
    skeleton: &Skeleton,
    fixed: &[Fixed],
    path: &Path,
    density: usize,
) -> Result<Rechecked, LgpError> {
    let frames = Frames::new(instance).map_err(|failure| LgpError::Scene { message: failure.to_string() })?;
    let steps = path.steps.max(1);
    let chosen = placements(&frames, skeleton, fixed, path)?;
    let density = density.max(1);
    let dense_steps = steps * density;
    let mut problem = limits(&frames, (skeleton.switches.len() * dense_steps).max(1));
    for (index, switch) in skeleton.switches.iter().enumerate() {
        let at = chosen.get(index).copied().unwrap_or_default();
        keyframe::add(&mut problem, switch, (index + 1) * dense_steps - 1, &at)?;
    }
    let trajectory = interpolate(&problem.start, &path.configurations, density);
    let checked = check(&problem, &trajectory);
    let mut by_kind = BTreeMap::new();
    let mut max: f64 = 0.0;
    let mut worst: Option<Violation> = None;
    for (term, violation) in problem.terms.iter().zip(&checked.terms) {
        let Some(kind) = kind_name(&term.feature).filter(|_| term.kind != Kind::Squares) else { continue };
        let own = if term.scale > 0.0 { violation.amount / term.scale } else { violation.amount };
        let slot = by_kind.entry(kind.to_string()).or_insert(0.0_f64);
        *slot = slot.max(own);
        max = max.max(violation.amount);
        if violation.amount > 0.0 && worst.as_ref().is_none_or(|w| violation.amount > w.amount) {
            worst = Some(violation.clone());
        }
    }
    Ok(Rechecked { max, worst, by_kind })
}

/// A problem over every variable with only the joint limits, over all slices.
fn limits(frames: &Frames, slices: usize) -> Problem {
    let mut problem = Problem::new(frames.clone(), slices, 1.0);
    let limits = Term::new("joint limits", Feature::JointLimits { margin: 0.0 }, Kind::Inequal);
    problem.terms.push(Term { last: slices - 1, ..limits });
    problem
}

/// Each switch's relative poses for the second check: the grasps P_pose chose (the object rides
/// on its gripper at them), and each released object's pose in its support's frame where the
/// path lets go of it, which is where it rides on its gripper at the release keyframe.
fn placements(frames: &Frames, skeleton: &Skeleton, fixed: &[Fixed], path: &Path) -> Result<Vec<Fixed>, ProblemError> {
    let steps = path.steps.max(1);
    let mut problem = limits(frames, (skeleton.switches.len() * steps).max(1));
    let mut out = Vec::new();
    for (index, switch) in skeleton.switches.iter().enumerate() {
        let slice = (index + 1) * steps - 1;
        let rest = switch.constraints.iter().find_map(|c| match c {
            Constraint::RestOn { object, support } => Some((object, support)),
            _ => None,
        });
        let placement = match (rest, path.configurations.get(slice)) {
            (Some((object, support)), Some(q)) => {
                // The tree of this slice before the switch's own modes: the object still held.
                let nlp = Nlp::new(&problem);
                let tree = nlp.tree(isize::try_from(slice).unwrap_or(isize::MAX));
                let mut poses = tree.pose_buffer();
                tree.forward(q, &mut poses);
                let (o, s) = (problem.frame(object)?, problem.frame(support)?);
                match (poses.get(o), poses.get(s)) {
                    (Some(o), Some(s)) => Some(s.inverse() * o),
                    _ => None,
                }
            }
            _ => None,
        };
        let chosen = Fixed { placement, ..fixed.get(index).copied().unwrap_or_default() };
        keyframe::modes(&mut problem, switch, slice, &chosen)?;
        out.push(chosen);
    }
    Ok(out)
}

/// The name a constraint's feature is reported under in `violations.by_kind`.
fn kind_name(feature: &Feature) -> Option<&'static str> {
    Some(match feature {
        Feature::Position { .. } => "position",
        Feature::Orientation { .. } => "orientation",
        Feature::Vector { .. } => "vector",
        Feature::Distance { .. } => "distance",
        Feature::JointLimits { .. } => "joint_limits",
        Feature::Above { .. } => "above",
        Feature::Inside { .. } => "inside",
        Feature::Upright { .. } => "upright",
        Feature::Clearance { .. } => "clearance",
        Feature::Midway(inner) => return kind_name(inner),
        Feature::Joints => return None,
    })
}

/// The trajectory effort of a path from the member's start configuration: what `irsc plan
/// --motion` reports and `irsc cpg --effort trajectory` labels by.
pub fn path_effort(instance: &Instance, path: &Path) -> f64 {
    let start = Frames::new(instance).map(|frames| frames.start()).unwrap_or_default();
    effort(instance, &path.joints, &start, &path.configurations)
}

/// The trajectory effort (docs/reference/effort.md, "Trajectory effort"): over every pair of
/// consecutive configurations, from the start through every slice, each robot's displacement —
/// the L2 norm of its variables' changes (radians and metres alike), except that in a member
/// with more than one robot (handover) its base's x and y are measured by their Manhattan
/// distance and added to the L2 norm of the rest — summed over the robots, helpers included.
pub fn effort(instance: &Instance, joints: &[String], start: &[f64], configurations: &[Vec<f64>]) -> f64 {
    let dual = instance.robots.len() > 1;
    // Each variable's robot and whether it is a base's x or y.
    let owner: Vec<(Option<usize>, bool)> = joints
        .iter()
        .map(|name| {
            let (robot, variable) = name.split_once('.').unwrap_or((name.as_str(), ""));
            let index = instance.robots.iter().position(|r| r.name == robot);
            (index, matches!(variable, "base_x" | "base_y"))
        })
        .collect();
    let mut total = 0.0;
    let mut from = start;
    for to in configurations {
        let mut squares = vec![0.0; instance.robots.len()];
        let mut manhattan = vec![0.0; instance.robots.len()];
        for ((a, b), (robot, planar)) in from.iter().zip(to).zip(&owner) {
            let Some(robot) = robot else { continue };
            let d = b - a;
            if dual && *planar {
                if let Some(slot) = manhattan.get_mut(*robot) {
                    *slot += d.abs();
                }
            } else if let Some(slot) = squares.get_mut(*robot) {
                *slot += d * d;
            }
        }
        total += squares.iter().map(|s| s.sqrt()).sum::<f64>() + manhattan.iter().sum::<f64>();
        from = to;
    }
    total
}

/// A trajectory in the layout of ROS's `trajectory_msgs/JointTrajectory`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct JointTrajectory {
    pub joint_names: Vec<String>,
    pub points: Vec<JointTrajectoryPoint>,
}

/// One `trajectory_msgs/JointTrajectoryPoint`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct JointTrajectoryPoint {
    pub positions: Vec<f64>,
    pub velocities: Vec<f64>,
    /// Empty: the trajectory prescribes positions and velocities only.
    pub accelerations: Vec<f64>,
    pub effort: Vec<f64>,
    pub time_from_start: Duration,
}

/// `builtin_interfaces/Duration`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct Duration {
    pub sec: i32,
    pub nanosec: u32,
}

/// The path as a JointTrajectory: the start configuration at time 0, then slice `t` at
/// `(t + 1) · SLICE_SECONDS`; velocities by central differences of the neighbouring points, 0
/// at the first and the last point (the robot starts and ends at rest).
pub fn joint_trajectory(joints: &[String], start: &[f64], configurations: &[Vec<f64>]) -> JointTrajectory {
    let mut positions: Vec<&[f64]> = vec![start];
    positions.extend(configurations.iter().map(Vec::as_slice));
    let last = positions.len().saturating_sub(1);
    let points = positions
        .iter()
        .enumerate()
        .map(|(i, q)| {
            let velocities = match (i.checked_sub(1).and_then(|p| positions.get(p)), positions.get(i + 1)) {
                (Some(before), Some(after)) if i < last => {
                    before.iter().zip(after.iter()).map(|(a, b)| (b - a) / (2.0 * SLICE_SECONDS)).collect()
                }
                _ => vec![0.0; q.len()],
            };
            JointTrajectoryPoint {
                positions: q.to_vec(),
                velocities,
                accelerations: Vec::new(),
                effort: Vec::new(),
                time_from_start: duration(i as f64 * SLICE_SECONDS),
            }
        })
        .collect();
    JointTrajectory { joint_names: joints.to_vec(), points }
}

/// Seconds as whole seconds and nanoseconds, rounded to the nanosecond.
fn duration(seconds: f64) -> Duration {
    let nanos = (seconds * 1e9).round().max(0.0);
    let sec = (nanos / 1e9).floor();
    let nanosec = nanos - sec * 1e9;
    // Both fit: a plan of a million slices is 11 days, far from i32's 68 years.
    Duration { sec: sec.min(f64::from(i32::MAX)) as i32, nanosec: nanosec.clamp(0.0, 999_999_999.0) as u32 }
}

/// Fills the `--motion` parts of a plan report from a drive: `motion`, `timing`, and for an
/// accepted plan `trajectory`, `violations` and `effort.trajectory`.
pub fn fill(report: &mut PlanReport, instance: &Instance, driven: &Driven, tolerance: f64) {
    let mut timing = TimingReport { path: 0.0, pose: 0.0, seq: 0.0 };
    for bound in &driven.reports {
        match bound.bound {
            Bound::Pose => timing.pose += bound.seconds,
            Bound::Seq => timing.seq += bound.seconds,
            Bound::Path => timing.path += bound.seconds,
        }
    }
    report.timing = Some(timing);
    let rejected = driven.rejected.iter().map(rejected_report).collect();
    let (outcome, plans) = match &driven.verdict {
        Verdict::Accepted(..) => (MotionOutcome::Feasible, driven.rejected.len() + 1),
        Verdict::Infeasible { .. } => (MotionOutcome::Infeasible, driven.rejected.len()),
        Verdict::CheckFailed => (MotionOutcome::CheckFailed, driven.rejected.len()),
        Verdict::NoPlan => (MotionOutcome::NoPlan, driven.rejected.len()),
    };
    let mut motion = MotionReport { outcome, plans, rejected, steps: None };
    if let Verdict::Accepted(lgp, rechecked) = &driven.verdict {
        if let Some(path) = &lgp.path {
            motion.steps = Some(path.steps);
            report.effort.trajectory = Some(path_effort(instance, path));
            let segments = lgp
                .skeleton
                .switches
                .iter()
                .zip(path.configurations.chunks(path.steps.max(1)))
                .map(|(switch, rows)| SegmentReport {
                    action: switch.action.clone(),
                    step: switch.step + 1,
                    values: rows.to_vec(),
                })
                .collect();
            report.trajectory = Some(TrajectoryReport { joints: path.joints.clone(), segments });
            let max = rechecked.by_kind.values().copied().fold(0.0, f64::max);
            report.violations = Some(ViolationsReport { by_kind: rechecked.by_kind.clone(), max, tolerance });
        }
    }
    report.motion = Some(motion);
}

fn rejected_report(rejected: &Rejected) -> RejectedReport {
    let violation = rejected.report.violation.as_ref();
    RejectedReport {
        action: rejected.action.clone(),
        amount: violation.map(|v| v.amount),
        between: rejected.report.contact.as_ref().map(|c| [c.a.clone(), c.b.clone()]),
        // A path the checker rejected after P_pose and P_seq held is the checker's finding.
        bound: if rejected.checked_at.is_some() { "check" } else { rejected.report.bound.word() }.to_string(),
        mode: rejected.mode.clone(),
        plan: rejected.plan.iter().map(crate::model::Step::text).collect(),
        slice: violation.map(|v| v.slice),
        switch: rejected.report.switch.map(|s| s + 1),
        term: violation.map(|v| v.term.clone()),
        time: rejected.checked_at,
    }
}
