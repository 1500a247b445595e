//! The bounds of a skeleton, cheapest first as Multi-Bound Tree Search orders them: P_pose (each
//! switch alone, in plan order), P_seq (every keyframe jointly, one slice each) and P_path (`T`
//! slices per step, started from the P_seq keyframes), the path held against `motion`'s
//! independent checker on a densely interpolated trajectory and refined once when it fails.
//!
//! A released object's pose on its support is chosen by its switch's P_pose (the rest-on terms
//! on the still-held object) and fixed for P_seq and P_path, where the gripper must touch it
//! there: `motion`'s switches attach at a fixed relative pose.

use crate::geom::frames::Frames;
use crate::geom::kinematics::Pose;
use crate::ir;
use crate::lgp::keyframe;
use crate::lgp::skeleton::{self, Constraint, Skeleton, SkeletonError};
use crate::model::{Instance, Step};
use crate::motion::check::check;
use crate::motion::nlp::Nlp;
use crate::motion::report::Violation;
use crate::motion::{solve, Feature, Kind, Options, Problem, ProblemError, Report, Term};

/// Which bound a report is of.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Bound {
    Pose,
    Seq,
    Path,
}

impl Bound {
    pub fn word(self) -> &'static str {
        match self {
            Bound::Pose => "pose",
            Bound::Seq => "seq",
            Bound::Path => "path",
        }
    }
}

/// One solved bound problem.
#[derive(Clone, Debug, PartialEq)]
pub struct BoundReport {
    pub bound: Bound,
    /// The switch a P_pose problem solves (0-based).
    pub switch: Option<usize>,
    /// The problem's slices.
    pub slices: usize,
    /// Every constraint within [`Settings::tolerance`] (for P_path: by the checker, within
    /// [`Settings::check_tolerance`]).
    pub feasible: bool,
    /// The worst violated constraint (term, slice, amount), when infeasible.
    pub violation: Option<Violation>,
    /// Augmented-Lagrangian and Gauss–Newton iterations.
    pub outer: usize,
    pub inner: usize,
    /// Wall-clock seconds (the only field that differs between runs).
    pub seconds: f64,
}

/// How the bounds are solved.
#[derive(Clone, Debug, PartialEq)]
pub struct Settings {
    /// P_path's slices per plan step (`--steps`).
    pub steps: usize,
    /// The largest violation (metres, radians, unit vectors) a feasible bound may have.
    pub tolerance: f64,
    /// The largest violation the independent checker accepts on the dense path.
    pub check_tolerance: f64,
    /// The dense check's points per P_path slice.
    pub density: usize,
    pub options: Options,
}

impl Default for Settings {
    fn default() -> Settings {
        Settings { steps: 20, tolerance: 1e-3, check_tolerance: 1e-3, density: 4, options: Options::default() }
    }
}

/// P_path's trajectory and what the checker found.
#[derive(Clone, Debug, PartialEq)]
pub struct Path {
    /// Slices per plan step (twice [`Settings::steps`] when refined).
    pub steps: usize,
    /// The whole configuration at every slice, `steps` per plan step.
    pub configurations: Vec<Vec<f64>>,
    /// The variables' names, in configuration order.
    pub joints: Vec<String>,
    /// The checker's largest violation on the densely interpolated trajectory, and its term.
    pub checked_max: f64,
    pub checked_worst: Option<Violation>,
    /// The deepest penetration of two shapes the sweep found on the dense trajectory (metres,
    /// 0 without one), with the frames and the dense point.
    pub collision: Option<Contact>,
    /// The first P_path failed the checker and was solved again with twice the slices.
    pub refined: bool,
}

impl Path {
    /// The dense check passed.
    pub fn passed(&self, tolerance: f64) -> bool {
        self.checked_max <= tolerance
    }
}

/// Two shapes that overlap at a point of the dense trajectory.
#[derive(Clone, Debug, PartialEq)]
pub struct Contact {
    pub a: String,
    pub b: String,
    /// The dense point's index (`density` points per P_path slice).
    pub point: usize,
    /// How far they overlap (metres, positive).
    pub depth: f64,
}

/// Everything LGP did on one plan.
#[derive(Clone, Debug, PartialEq)]
pub struct Lgp {
    pub skeleton: Skeleton,
    /// In the order solved; it ends at the first infeasible bound.
    pub reports: Vec<BoundReport>,
    /// P_seq's keyframe configurations (empty unless P_seq was solved).
    pub keyframes: Vec<Vec<f64>>,
    /// `None` unless P_path was solved.
    pub path: Option<Path>,
}

impl Lgp {
    /// The first infeasible bound's report, if any.
    pub fn rejected(&self) -> Option<&BoundReport> {
        self.reports.iter().find(|r| !r.feasible)
    }
}

/// Why LGP could not run on a plan.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum LgpError {
    #[error(transparent)]
    Skeleton(#[from] SkeletonError),
    #[error(transparent)]
    Problem(#[from] ProblemError),
    #[error("the scene's frame tree cannot be built: {message}")]
    Scene { message: String },
}

impl LgpError {
    pub fn code(&self) -> &'static crate::diag::Code {
        match self {
            LgpError::Skeleton(failure) => failure.code(),
            LgpError::Problem(failure) => failure.code(),
            LgpError::Scene { .. } => &crate::lgp::codes::NO_FRAME,
        }
    }
}

/// Builds the plan's skeleton and solves its bounds cheapest first, stopping at the first
/// infeasible one.
pub fn run(domain: &ir::Domain, instance: &Instance, plan: &[Step], settings: &Settings) -> Result<Lgp, LgpError> {
    let skeleton = skeleton::skeleton(domain, instance, plan)?;
    let frames = Frames::new(instance).map_err(|failure| LgpError::Scene { message: failure.to_string() })?;
    let joints = frames.variables.iter().map(|v| v.name.clone()).collect();
    let mut lgp = Lgp { skeleton, reports: Vec::new(), keyframes: Vec::new(), path: None };
    // P_pose, switch by switch: each sees the modes the switches before it left, releases at
    // the placements their own P_pose chose.
    let mut placements: Vec<Option<Pose>> = Vec::new();
    let mut poses: Vec<Vec<f64>> = Vec::new();
    for (index, switch) in lgp.skeleton.switches.iter().enumerate() {
        let mut problem = base(&frames, 2);
        for (earlier, placement) in lgp.skeleton.switches.iter().zip(&placements) {
            keyframe::modes(&mut problem, earlier, 0, placement.as_ref())?;
        }
        keyframe::add(&mut problem, switch, 1, None)?;
        // Started at the previous switch's keyframe: consecutive keyframes are near each other
        // (the object just grasped is where the gripper was).
        let guess = match poses.last() {
            Some(previous) => [previous.clone(), previous.clone()].concat(),
            None => problem.initial(),
        };
        let report = solve(&problem, &guess, &settings.options);
        let bound = bound_report(Bound::Pose, Some(index), &problem, &report, settings.tolerance);
        let feasible = bound.feasible;
        lgp.reports.push(bound);
        if !feasible {
            return Ok(lgp);
        }
        placements.push(placement(&problem, switch, &report));
        poses.push(report.trajectory.get(1).cloned().unwrap_or_default());
    }
    // P_seq: every keyframe jointly, started at the P_pose solutions.
    let switches = lgp.skeleton.switches.len();
    let problem = sequence(&frames, &lgp.skeleton, 1, &placements)?;
    let report = solve(&problem, &poses.concat(), &settings.options);
    let bound = bound_report(Bound::Seq, None, &problem, &report, settings.tolerance);
    let feasible = bound.feasible;
    lgp.reports.push(bound);
    if !feasible || switches == 0 {
        return Ok(lgp);
    }
    lgp.keyframes = report.trajectory.clone();
    // P_path from the P_seq keyframes, refined once with twice the slices if the checker
    // rejects it.
    let mut steps = settings.steps.max(1);
    let mut refined = false;
    loop {
        let problem = sequence(&frames, &lgp.skeleton, steps, &placements)?;
        let guess = interpolate(&problem.start, &lgp.keyframes, steps);
        let report = solve(&problem, &guess.concat(), &settings.options);
        let dense = sequence(&frames, &lgp.skeleton, steps * settings.density.max(1), &placements)?;
        let trajectory = interpolate(&problem.start, &report.trajectory, settings.density.max(1));
        let checked = check(&dense, &trajectory);
        let worst = worst(&checked.terms);
        let collision = sweep(&dense, &trajectory);
        let checked_max = checked.eq_max.max(checked.ineq_max);
        let passed = checked_max <= settings.check_tolerance;
        let mut bound = bound_report(Bound::Path, None, &problem, &report, settings.tolerance);
        bound.feasible = passed;
        bound.violation = if passed { None } else { worst.clone() };
        lgp.reports.push(bound);
        if passed || refined {
            lgp.path = Some(Path {
                steps,
                configurations: report.trajectory,
                joints,
                checked_max,
                checked_worst: worst,
                collision,
                refined,
            });
            return Ok(lgp);
        }
        steps *= 2;
        refined = true;
    }
}

/// A problem over every variable with the velocity cost and the joint limits. Nothing keeps the
/// robots off the scenery yet: [`sweep`] measures it (docs/dev/lgp.md, "Not covered").
fn base(frames: &Frames, slices: usize) -> Problem {
    let mut problem = Problem::new(frames.clone(), slices, 1.0);
    // Both terms hold on any problem: every variable is active, the slices start at 0.
    let velocity = Term::new("velocity", Feature::Joints, Kind::Squares).order(1);
    let limits = Term::new("joint limits", Feature::JointLimits { margin: 0.0 }, Kind::Inequal);
    for term in [velocity, limits] {
        problem.terms.push(Term { last: slices - 1, ..term });
    }
    problem
}

/// Every keyframe at the last of its step's `steps` slices, releases at their placements.
fn sequence(
    frames: &Frames,
    skeleton: &Skeleton,
    steps: usize,
    placements: &[Option<Pose>],
) -> Result<Problem, ProblemError> {
    let mut problem = base(frames, (skeleton.switches.len() * steps).max(1));
    for (index, switch) in skeleton.switches.iter().enumerate() {
        let placement = placements.get(index).and_then(Option::as_ref);
        keyframe::add(&mut problem, switch, (index + 1) * steps - 1, placement)?;
    }
    Ok(problem)
}

/// A released object's pose in its support's frame at the P_pose solution's keyframe.
fn placement(problem: &Problem, switch: &skeleton::Switch, report: &Report) -> Option<Pose> {
    let (object, support) = switch.constraints.iter().find_map(|c| match c {
        Constraint::RestOn { object, support } => Some((object, support)),
        _ => None,
    })?;
    let nlp = Nlp::new(problem);
    let tree = nlp.tree(1);
    let mut poses = tree.pose_buffer();
    tree.forward(report.trajectory.get(1)?, &mut poses);
    let (o, s) = (problem.frame(object).ok()?, problem.frame(support).ok()?);
    Some(poses.get(s)?.inverse() * poses.get(o)?)
}

/// `points` configurations per keyframe interval, linear in the joints from the start to the
/// first keyframe and between keyframes, each interval ending at its keyframe.
fn interpolate(start: &[f64], keyframes: &[Vec<f64>], points: usize) -> Vec<Vec<f64>> {
    let mut out = Vec::new();
    let mut from = start;
    for to in keyframes {
        for i in 1..=points {
            let s = i as f64 / points as f64;
            out.push(from.iter().zip(to).map(|(a, b)| a + s * (b - a)).collect());
        }
        from = to;
    }
    out
}

/// The collision sweep: every checked pair of shapes at every point, each in its mode's tree,
/// leaving out pairs where one frame rides on the other (a held object and its gripper's arm,
/// a placed object and its support, which its rest-on terms hold); the deepest overlap.
fn sweep(problem: &Problem, trajectory: &[Vec<f64>]) -> Option<Contact> {
    let nlp = Nlp::new(problem);
    let collisions = &problem.collisions;
    let mut deepest: Option<Contact> = None;
    let mut distances = Vec::new();
    for (point, q) in trajectory.iter().enumerate() {
        let tree = nlp.tree(isize::try_from(point).unwrap_or(isize::MAX));
        let mut poses = tree.pose_buffer();
        tree.forward(q, &mut poses);
        collisions.all(&poses, &mut distances);
        for d in &distances {
            let frame = |c: usize| collisions.colliders.get(c).map_or(usize::MAX, |c| c.frame);
            let (fa, fb) = (frame(d.a), frame(d.b));
            if tree.descends(fa, fb) || tree.descends(fb, fa) || d.distance >= 0.0 {
                continue;
            }
            if deepest.as_ref().is_none_or(|c| -d.distance > c.depth) {
                let name = |f: usize| tree.frames.get(f).map_or_else(String::new, |f| f.name.clone());
                deepest = Some(Contact { a: name(fa), b: name(fb), point, depth: -d.distance });
            }
        }
    }
    deepest
}

/// The constraint term with the largest violation.
fn worst(terms: &[Violation]) -> Option<Violation> {
    terms
        .iter()
        .filter(|v| v.kind != Kind::Squares && v.amount > 0.0)
        .fold(None, |best: Option<&Violation>, v| match best {
            Some(b) if b.amount >= v.amount => Some(b),
            _ => Some(v),
        })
        .cloned()
}

fn bound_report(
    bound: Bound,
    switch: Option<usize>,
    problem: &Problem,
    report: &Report,
    tolerance: f64,
) -> BoundReport {
    let summary = &report.summary;
    let feasible = summary.eq_max.max(summary.ineq_max) <= tolerance;
    BoundReport {
        bound,
        switch,
        slices: problem.slices,
        feasible,
        violation: if feasible { None } else { summary.worst.clone() },
        outer: report.work.outer,
        inner: report.work.inner,
        seconds: report.seconds,
    }
}
