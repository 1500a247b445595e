//! The bounds of a skeleton, cheapest first as Multi-Bound Tree Search orders them: P_pose (each
//! switch alone, in plan order), P_seq (every keyframe jointly, one slice each) and P_path (`T`
//! slices per step, started from the P_seq keyframes), the path held against `motion`'s
//! independent checker on a densely interpolated trajectory, refined once when it fails and
//! then started from the arms tucked.
//!
//! A released object's pose on its support is chosen by its switch's P_pose (the rest-on terms
//! on the still-held object) and fixed for P_seq and P_path, where the gripper must touch it
//! there: `motion`'s switches attach at a fixed relative pose.

use crate::geom::frames::Frames;
use crate::geom::kinematics::Pose;
use crate::ir;
use crate::lgp::clearance::{self, Clearance, Sampled};
use crate::lgp::keyframe::{self, Fixed, Grip};
use crate::lgp::placement;
use crate::lgp::route;
use crate::lgp::skeleton::{self, Constraint, Skeleton, SkeletonError};
use crate::lgp::standoff;
use crate::model::{Instance, Step};
use crate::motion::check::check;
use crate::motion::nlp::Nlp;
use crate::motion::report::Violation;
use crate::motion::{solve, Feature, Kind, Options, Problem, ProblemError, Report, Term};
use crate::random::Rng;

/// P_pose's restarts of a rejected switch from its perturbed solution, and the perturbation's
/// half-width (metres for the base and prismatic joints, radians for revolute ones).
const RESTARTS: usize = 4;
const RESTART_NOISE: f64 = 0.2;
/// The restarts' clearance scale, KOMO's usual 10 for collision terms: at the bounds' 1 the
/// first Gauss–Newton steps, before the penalty grows, jump back into the overlap.
const RESTART_SCALE: f64 = 10.0;
/// The restarts' seed (xor the switch's index).
const RESTART_SEED: u64 = 0x4c47_5021;
/// A rejected place's free spots tried, and how far apart they are at least (metres).
const SPOTS: usize = 3;
const SPOT_SEPARATION: f64 = 0.1;
/// The penalty's cap in P_seq's third start (the solver's default is 1e4).
const SEQ_MU_MAX: f64 = 1e6;
/// A mobile robot's base poses tried around a rejected switch's target, how far apart they are
/// at least, and how far its trunk stays off every other shape there (metres).
const STANDOFFS: usize = 4;
const STANDOFF_SEPARATION: f64 = 0.2;
const STANDOFF_CLEARANCE: f64 = 0.05;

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
    /// When that constraint is a clearance: the two frames closest to touching (or deepest in
    /// each other) at its slice, so that a rejection names what collides.
    pub contact: Option<Contact>,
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
    /// The first P_path failed the checker and was solved again with twice the slices (and,
    /// if that failed too, from the arms tucked).
    pub refined: bool,
}

impl Path {
    /// The dense check passed.
    pub fn passed(&self, tolerance: f64) -> bool {
        self.checked_max <= tolerance
    }
}

/// Two shapes that overlap at a point of the dense trajectory (the sweep's), or the closest pair
/// of a violated clearance term at its slice (a bound's).
#[derive(Clone, Debug, PartialEq)]
pub struct Contact {
    pub a: String,
    pub b: String,
    /// The dense point's index (`density` points per P_path slice) for the sweep's; the slice
    /// for a bound's.
    pub point: usize,
    /// How far they overlap (metres; negative: a gap narrower than the optimiser's margin).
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
    /// The relative poses each switch's P_pose chose (grasps, placements), one per switch whose
    /// P_pose was feasible: what P_seq and P_path attach at, and what a second check needs.
    pub fixed: Vec<Fixed>,
    /// `None` unless P_path was solved.
    pub path: Option<Path>,
}

impl Lgp {
    /// The infeasible bound's report, if any: the last report, since `run` stops at the first
    /// infeasible bound except P_path's first solve, whose rejection the refinement (the last
    /// report) overrides.
    pub fn rejected(&self) -> Option<&BoundReport> {
        self.reports.last().filter(|r| !r.feasible)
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
    let clearance = Clearance::new(&frames, &skeleton);
    let mut lgp = Lgp { skeleton, reports: Vec::new(), keyframes: Vec::new(), fixed: Vec::new(), path: None };
    // P_pose, switch by switch: each sees the modes the switches before it left, grasps and
    // releases at the relative poses their own P_pose chose.
    let mut fixed: Vec<Fixed> = Vec::new();
    let mut poses: Vec<Vec<f64>> = Vec::new();
    for (index, switch) in lgp.skeleton.switches.iter().enumerate() {
        let pose_problem = |grip: Grip| -> Result<Problem, ProblemError> {
            let mut problem = base(&frames, 2);
            for (earlier, chosen) in lgp.skeleton.switches.iter().zip(&fixed) {
                keyframe::modes(&mut problem, earlier, 0, chosen)?;
            }
            keyframe::add_with(&mut problem, switch, 1, &Fixed::default(), grip)?;
            Ok(problem)
        };
        let problem = pose_problem(Grip::Centre)?;
        // Started at the previous switch's keyframe: consecutive keyframes are near each other
        // (the object just grasped is where the gripper was).
        let guess = match poses.last() {
            Some(previous) => [previous.clone(), previous.clone()].concat(),
            None => problem.initial(),
        };
        let mut keyframes = vec![None; index];
        keyframes.push(Some(1));
        // Slice 0 is only the way there: the keyframe alone is kept clear, as KOMO's pose bound
        // checks its final slice.
        let (problem, report) = staged(problem, &clearance, 1, &keyframes, &guess, &settings.options, false)?;
        let bound = bound_report(Bound::Pose, Some(index), &problem, &report, settings.tolerance);
        let mut attempt = Attempt { problem, report, bound };
        if !attempt.bound.feasible {
            let starts =
                Starts { index, switch, clearance: &clearance, keyframes: &keyframes, guess: &guess, settings };
            starts.run(&mut attempt, &pose_problem)?;
        }
        let Attempt { problem, report, bound } = attempt;
        let feasible = bound.feasible;
        lgp.reports.push(bound);
        if !feasible {
            return Ok(lgp);
        }
        let held = held(&lgp.skeleton, &fixed, switch);
        fixed.push(choose(&problem, switch, &report, held));
        poses.push(report.trajectory.get(1).cloned().unwrap_or_default());
    }
    lgp.fixed.clone_from(&fixed);
    // P_seq: every keyframe jointly, started at the P_pose solutions.
    let switches = lgp.skeleton.switches.len();
    let problem = sequence(&frames, &lgp.skeleton, 1, &fixed)?;
    let keyframes = slices(switches, 1);
    let (problem, report) = staged(problem, &clearance, 0, &keyframes, &poses.concat(), &settings.options, false)?;
    let bound = bound_report(Bound::Seq, None, &problem, &report, settings.tolerance);
    let mut attempt = Attempt { problem, report, bound };
    // Then from the P_pose solutions with the clearance on from the start, at the restarts'
    // scale: the free solve pulls keyframes towards one another along straight lines, and a
    // mobile base's keyframes on two sides of a table meet inside it. Last the same with the
    // penalty allowed to grow to `SEQ_MU_MAX`: jointly, a touch and a clearance pair inside its
    // margin at the same keyframe can stall the multiplier updates at the default cap with the
    // touch short of its target (pouring's reach of the glass, 0.7 to 1.0 mm, beside the right
    // arm holding the pitcher).
    let raised = Options { mu_max: SEQ_MU_MAX, ..settings.options.clone() };
    for options in [&settings.options, &raised] {
        if attempt.bound.feasible {
            break;
        }
        let retried = sequence(&frames, &lgp.skeleton, 1, &fixed)?;
        let (retried, again) =
            cleared(retried, &clearance, (0, &keyframes), RESTART_SCALE, false, &poses.concat(), options)?;
        let again_bound = bound_report(Bound::Seq, None, &retried, &again, settings.tolerance);
        attempt.adopt(retried, again, again_bound);
    }
    let Attempt { report, bound, .. } = attempt;
    let feasible = bound.feasible;
    lgp.reports.push(bound);
    if !feasible || switches == 0 {
        return Ok(lgp);
    }
    lgp.keyframes = report.trajectory.clone();
    // P_path from the P_seq keyframes, refined once with twice the slices if the checker
    // rejects it, and then started once more from the arms tucked between keyframes.
    let attempts = [(1, Start::Straight), (2, Start::Straight), (2, Start::Tucked)];
    for (attempt, &(factor, start)) in attempts.iter().enumerate() {
        let steps = settings.steps.max(1) * factor;
        let refined = attempt > 0;
        let problem = sequence(&frames, &lgp.skeleton, steps, &fixed)?;
        let mut guess = match start {
            Start::Straight => interpolate(&problem.start, &lgp.keyframes, steps),
            Start::Tucked => tucked(&problem, &lgp.keyframes, steps),
        };
        // A base routed round the furniture starts with the clearance on: the free solve would
        // pull it straight through the tables again.
        let keyframes = slices(switches, steps);
        let (problem, report) = if route::reroute(&problem, &mut guess, steps) {
            cleared(problem, &clearance, (0, &keyframes), clearance::SCALE, true, &guess.concat(), &settings.options)?
        } else {
            staged(problem, &clearance, 0, &keyframes, &guess.concat(), &settings.options, true)?
        };
        // The dense check holds the property itself, no overlap (margin 0, in metres), not the
        // optimiser's safety margin.
        let density = settings.density.max(1);
        let mut dense = sequence(&frames, &lgp.skeleton, steps * density, &fixed)?;
        clearance.add(&mut dense, (0, &slices(switches, steps * density)), 0.0, 1.0, Sampled::Slices)?;
        let trajectory = interpolate(&problem.start, &report.trajectory, density);
        let checked = check(&dense, &trajectory);
        let worst = worst(&checked.terms);
        let collision = sweep(&dense, &trajectory, &clearance);
        let checked_max = checked.eq_max.max(checked.ineq_max);
        let passed = checked_max <= settings.check_tolerance;
        let mut bound = bound_report(Bound::Path, None, &problem, &report, settings.tolerance);
        bound.feasible = passed;
        bound.violation = if passed { None } else { worst.clone() };
        // The checker's finding names the sweep's deepest pair, not the optimiser's slice.
        bound.contact = match &worst {
            Some(w) if !passed && w.term.starts_with("clearance") => collision.clone(),
            _ => None,
        };
        lgp.reports.push(bound);
        if passed || attempt + 1 == attempts.len() {
            lgp.path = Some(Path {
                steps,
                configurations: report.trajectory,
                joints,
                checked_max,
                checked_worst: worst,
                collision,
                refined,
            });
            break;
        }
    }
    Ok(lgp)
}

/// How a P_path attempt's initial trajectory goes from keyframe to keyframe.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Start {
    /// Every joint linearly ([`interpolate`]).
    Straight,
    /// The arms by way of their start configuration ([`tucked`]).
    Tucked,
}

/// Solves `problem` from `guess` without its clearance terms, then with them from that
/// solution, as LGP solvers commonly stage collisions: the first solve reaches the keyframes'
/// constraints from any start, the second only pushes the shapes apart from there. The
/// report's iterations and seconds are both solves'.
fn staged(
    problem: Problem,
    clearance: &Clearance,
    first: usize,
    keyframes: &[Option<usize>],
    guess: &[f64],
    options: &Options,
    midway: bool,
) -> Result<(Problem, Report), ProblemError> {
    let free = solve(&problem, guess, options);
    let (problem, mut report) =
        cleared(problem, clearance, (first, keyframes), clearance::SCALE, midway, &free.x, options)?;
    report.work.outer += free.work.outer;
    report.work.inner += free.work.inner;
    report.seconds += free.seconds;
    Ok((problem, report))
}

/// Solves `problem` from `start` with its clearance terms on from the start (at the slices
/// from `first`, and with `midway` halfway between them too), at `scale`: the second solve of
/// [`staged`], and by itself a start already near clear that a free solve would pull back
/// into an overlap (the second starts, a routed base).
fn cleared(
    mut problem: Problem,
    clearance: &Clearance,
    (first, keyframes): (usize, &[Option<usize>]),
    scale: f64,
    midway: bool,
    start: &[f64],
    options: &Options,
) -> Result<(Problem, Report), ProblemError> {
    clearance.add(&mut problem, (first, keyframes), clearance::MARGIN, scale, Sampled::Slices)?;
    if midway {
        clearance.add(&mut problem, (first, keyframes), clearance::MARGIN, scale, Sampled::Halfway)?;
    }
    let report = solve(&problem, start, options);
    Ok((problem, report))
}

/// A bound's solve: its problem, the solver's report and the bound's verdict.
struct Attempt {
    problem: Problem,
    report: Report,
    bound: BoundReport,
}

impl Attempt {
    /// Keeps a second start's solve if it is feasible (`second` its verdict); either way its
    /// work is counted.
    fn adopt(&mut self, retried: Problem, again: Report, second: BoundReport) {
        let spent =
            (self.bound.outer + second.outer, self.bound.inner + second.inner, self.bound.seconds + second.seconds);
        if second.feasible {
            *self = Attempt { problem: retried, report: again, bound: second };
        }
        (self.bound.outer, self.bound.inner, self.bound.seconds) = spent;
    }
}

/// P_pose's second starts for a switch its first solve left infeasible, tried in order until
/// one is feasible (each only where it applies):
///
/// 1. a grasp as a top grasp (KOMO's): the hand above the object, approaching straight down.
///    Under a flat object (the tray, 4 cm) only that hand clears the support; the solver does
///    not turn a tilted hand over on its own, and started from the top grasp without keeping
///    it the velocity cost turns it back;
/// 2. a place at a free spot on its support ([`placement::free_spots`]), the item's centre held
///    there: the solver puts the next item where the last one went;
/// 3. for a gripper on a planar base, the base moved to standoffs round the target
///    ([`standoff::standoffs`], [`Starts::standoffs`]);
/// 4. restarts from the rejected solution, every variable moved by up to `RESTART_NOISE`
///    (seeded by the switch: the same plan gives the same restarts), the clearance on from the
///    start at `RESTART_SCALE`: a solve stuck in a deep overlap starts again from a partial one;
/// 5. last, a grasp anywhere on the object's top face ([`Grip::Face`]) from above: the tray
///    with items standing round its centre is grasped by a free part of its face. Tried after
///    every other start, so that a grasp they make feasible stays at the face's centre.
///
/// The kept attempt's iterations and seconds include every start's.
struct Starts<'a> {
    index: usize,
    switch: &'a skeleton::Switch,
    clearance: &'a Clearance,
    keyframes: &'a [Option<usize>],
    guess: &'a [f64],
    settings: &'a Settings,
}

impl Starts<'_> {
    fn run(
        &self,
        attempt: &mut Attempt,
        pose_problem: &dyn Fn(Grip) -> Result<Problem, ProblemError>,
    ) -> Result<(), ProblemError> {
        let options = &self.settings.options;
        for constraint in &self.switch.constraints {
            let hints: Vec<Term> = match constraint {
                Constraint::Grasp { gripper, .. } => vec![top_grasp(&attempt.problem, gripper)?],
                Constraint::RestOn { object, support } => self.spots(attempt, object, support)?,
                _ => continue,
            };
            for hint in hints {
                if attempt.bound.feasible {
                    return Ok(());
                }
                let mut hinted = pose_problem(Grip::Centre)?;
                hinted.add(hint)?;
                let (retried, again) = staged(hinted, self.clearance, 1, self.keyframes, self.guess, options, false)?;
                self.adopt(attempt, retried, again);
            }
        }
        if attempt.bound.feasible {
            return Ok(());
        }
        for start in self.standoffs(attempt)? {
            if attempt.bound.feasible {
                return Ok(());
            }
            let problem = pose_problem(Grip::Centre)?;
            let (retried, again) =
                cleared(problem, self.clearance, (1, self.keyframes), RESTART_SCALE, false, &start, options)?;
            self.adopt(attempt, retried, again);
        }
        let mut rng = Rng::new(RESTART_SEED ^ self.index as u64);
        for _ in 0..RESTARTS {
            if attempt.bound.feasible {
                return Ok(());
            }
            let start: Vec<f64> =
                attempt.report.x.iter().map(|v| v + rng.uniform(-RESTART_NOISE, RESTART_NOISE)).collect();
            let problem = pose_problem(Grip::Centre)?;
            let (retried, again) =
                cleared(problem, self.clearance, (1, self.keyframes), RESTART_SCALE, false, &start, options)?;
            self.adopt(attempt, retried, again);
        }
        // Last, a grasp anywhere on the object's top face from above: where the face's centre
        // is covered (items standing on the tray), the hand takes the object by a free part.
        for constraint in &self.switch.constraints {
            if attempt.bound.feasible {
                return Ok(());
            }
            let Constraint::Grasp { gripper, .. } = constraint else { continue };
            let mut face = pose_problem(Grip::Face)?;
            face.add(top_grasp(&attempt.problem, gripper)?)?;
            let (retried, again) = staged(face, self.clearance, 1, self.keyframes, self.guess, options, false)?;
            self.adopt(attempt, retried, again);
        }
        Ok(())
    }

    /// The starts of a switch whose gripper rides on a planar base: the first start (the
    /// previous keyframe) with the base at each of up to `STANDOFFS` poses around the target
    /// ([`standoff::standoffs`]) at both slices. The target is a place's support's centre (the
    /// place's `inside` term lets the item go anywhere on it), the object a grasp or reach
    /// touches, or a hand-over's taker.
    fn standoffs(&self, attempt: &Attempt) -> Result<Vec<Vec<f64>>, ProblemError> {
        let problem = &attempt.problem;
        let Some(poses) = keyframe_poses(problem, &attempt.report) else { return Ok(Vec::new()) };
        let Some((gripper, target)) = reach_target(problem, &poses, self.switch)? else { return Ok(Vec::new()) };
        let Some(base) = standoff::base_of(&problem.frames, problem.frame(gripper)?) else { return Ok(Vec::new()) };
        let columns = problem.active.len();
        let Some(q) = self.guess.get(columns..2 * columns) else { return Ok(Vec::new()) };
        // The guess's columns as a whole configuration (inactive variables at the start).
        let mut whole = problem.start.clone();
        for (&v, &value) in problem.active.iter().zip(q) {
            if let Some(slot) = whole.get_mut(v) {
                *slot = value;
            }
        }
        let nlp = Nlp::new(problem);
        let wanted = standoff::Wanted {
            target,
            clearance: STANDOFF_CLEARANCE,
            count: STANDOFFS,
            separation: STANDOFF_SEPARATION,
        };
        let poses = standoff::standoffs(problem, nlp.tree(1), &whole, base, &wanted);
        Ok(poses
            .iter()
            .map(|&[x, y, theta]| {
                let column = |v: usize, value: f64| match v {
                    v if v == base.x => x,
                    v if v == base.y => y,
                    v if v == base.theta => theta,
                    _ => value,
                };
                let slice: Vec<f64> = problem.active.iter().zip(q).map(|(&v, &value)| column(v, value)).collect();
                [slice.clone(), slice].concat()
            })
            .collect())
    }

    /// The free spots of a place on its support ([`placement::free_spots`]), nearest where
    /// the rejected solve put the item first.
    fn free_spots(&self, attempt: &Attempt, object: &str, support: &str) -> Result<Vec<[f64; 3]>, ProblemError> {
        let problem = &attempt.problem;
        let (o, s) = (problem.frame(object)?, problem.frame(support)?);
        let Some(poses) = keyframe_poses(problem, &attempt.report) else { return Ok(Vec::new()) };
        let near = poses.get(o).map_or([0.0; 2], |p| [p.translation.vector.x, p.translation.vector.y]);
        let wanted = placement::Wanted {
            near,
            margin: keyframe::FOOTPRINT_MARGIN,
            clearance: clearance::MARGIN,
            count: SPOTS,
            separation: SPOT_SEPARATION,
        };
        Ok(placement::free_spots(problem, &poses, o, s, &wanted))
    }

    /// The free-spot terms of a place: the item's centre at each of up to `SPOTS` free spots
    /// on its support, nearest where the rejected solve put it first.
    fn spots(&self, attempt: &Attempt, object: &str, support: &str) -> Result<Vec<Term>, ProblemError> {
        let problem = &attempt.problem;
        let o = problem.frame(object)?;
        let spots = self.free_spots(attempt, object, support)?;
        let name = format!("{}: free spot", self.switch.action);
        let centre = Feature::Position { frame: o, relative_to: None };
        Ok(spots
            .iter()
            .map(|spot| Term::new(&name, centre.clone(), Kind::Equal).at(1).scale(10.0).target(spot))
            .collect())
    }

    /// Keeps the retried solve if it is feasible; either way its work is counted.
    fn adopt(&self, attempt: &mut Attempt, retried: Problem, again: Report) {
        let second = bound_report(Bound::Pose, Some(self.index), &retried, &again, self.settings.tolerance);
        attempt.adopt(retried, again, second);
    }
}

/// The gripper a switch moves and the point it has to reach (world x, y) at `poses`: a
/// place's support's centre (the `inside` term lets the item go anywhere on it), the object a
/// grasp or reach touches, or a hand-over's taker. `None` for a switch without a gripper (a
/// pour).
fn reach_target<'s>(
    problem: &Problem,
    poses: &[Pose],
    switch: &'s skeleton::Switch,
) -> Result<Option<(&'s str, [f64; 2])>, ProblemError> {
    let mut gripper = None;
    let mut target = None;
    for constraint in &switch.constraints {
        match constraint {
            Constraint::Grasp { gripper: g, object } | Constraint::Reach { gripper: g, object } => {
                gripper = gripper.or(Some(g.as_str()));
                target = target.or(standoff::planar(poses, problem.frame(object)?));
            }
            // The giver carries the object to the taker, which has to reach it too.
            Constraint::HandOver { giver, taker, .. } => {
                gripper = gripper.or(Some(giver.as_str()));
                target = target.or(standoff::planar(poses, problem.frame(taker)?));
            }
            Constraint::Release { gripper: g, .. } => gripper = gripper.or(Some(g.as_str())),
            Constraint::RestOn { support, .. } => target = standoff::planar(poses, problem.frame(support)?),
            Constraint::Pour { .. } => {}
        }
    }
    Ok(gripper.zip(target))
}

/// The top grasp's term at the keyframe: the gripper's approach axis pointing straight down.
/// The approach is the direction from the link the gripper hangs on to the gripper (the PR2's
/// gripper frames point their z axis back along it, the Panda's forward), so the term holds
/// the point a metre back along it straight above the gripper's origin.
fn top_grasp(problem: &Problem, gripper: &str) -> Result<Term, ProblemError> {
    let g = problem.frame(gripper)?;
    let origin = problem.frames.frames.get(g).map(|f| f.origin).unwrap_or_else(Pose::identity);
    // The link's origin in the gripper's frame, then the unit direction towards it.
    let back = origin.inverse_transform_point(&nalgebra::Point3::origin()).coords;
    let back = if back.norm() > 1e-9 { back.normalize() } else { nalgebra::Vector3::z() };
    let feature = Feature::Vector { from: g, from_point: [0.0; 3], to: g, to_point: [back.x, back.y, back.z] };
    Ok(Term::new(&format!("{gripper}: top grasp"), feature, Kind::Equal).at(1).scale(10.0).target(&[0.0, 0.0, 1.0]))
}

/// Each switch's keyframe slice with `steps` slices a step.
fn slices(switches: usize, steps: usize) -> Vec<Option<usize>> {
    (1..=switches).map(|i| Some(i * steps - 1)).collect()
}

/// A problem over every variable with the velocity cost and the joint limits; the clearance
/// terms are added by [`staged`].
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

/// Every keyframe at the last of its step's `steps` slices, grasps and releases at the relative
/// poses P_pose chose.
fn sequence(frames: &Frames, skeleton: &Skeleton, steps: usize, fixed: &[Fixed]) -> Result<Problem, ProblemError> {
    let mut problem = base(frames, (skeleton.switches.len() * steps).max(1));
    for (index, switch) in skeleton.switches.iter().enumerate() {
        let chosen = fixed.get(index).copied().unwrap_or_default();
        keyframe::add(&mut problem, switch, (index + 1) * steps - 1, &chosen)?;
    }
    Ok(problem)
}

/// Every frame's world pose at a P_pose solution's keyframe (slice 1), in that slice's mode.
fn keyframe_poses(problem: &Problem, report: &Report) -> Option<Vec<Pose>> {
    let nlp = Nlp::new(problem);
    let tree = nlp.tree(1);
    let mut poses = tree.pose_buffer();
    tree.forward(report.trajectory.get(1)?, &mut poses);
    Some(poses)
}

/// The relative poses at the P_pose solution's keyframe: a grasped object's pose in its
/// gripper's frame, a released one's in its support's frame (and the grasp it was held at).
fn choose(problem: &Problem, switch: &skeleton::Switch, report: &Report, held: Option<Pose>) -> Fixed {
    let Some(poses) = keyframe_poses(problem, report) else { return Fixed::default() };
    let relative = |child: &str, parent: &str| -> Option<Pose> {
        let (c, p) = (problem.frame(child).ok()?, problem.frame(parent).ok()?);
        Some(poses.get(p)?.inverse() * poses.get(c)?)
    };
    let mut fixed = Fixed { held, ..Fixed::default() };
    for constraint in &switch.constraints {
        match constraint {
            Constraint::Grasp { gripper, object } | Constraint::HandOver { taker: gripper, object, .. } => {
                fixed.grasp = relative(object, gripper);
            }
            Constraint::RestOn { object, support } => fixed.placement = relative(object, support),
            _ => {}
        }
    }
    fixed
}

/// The grasp a switch's released or handed-over object was held at: that of the latest earlier
/// switch that gave it to its gripper (a grasp, or a hand-over to it).
fn held(skeleton: &Skeleton, fixed: &[Fixed], switch: &skeleton::Switch) -> Option<Pose> {
    let released = switch.constraints.iter().find_map(|c| match c {
        Constraint::Release { object, .. } | Constraint::HandOver { object, .. } => Some(object),
        _ => None,
    })?;
    skeleton.switches.iter().zip(fixed).rev().find_map(|(earlier, chosen)| {
        let grasps = earlier.constraints.iter().any(|c| {
            matches!(c, Constraint::Grasp { object, .. } | Constraint::HandOver { object, .. } if object == released)
        });
        if grasps {
            chosen.grasp
        } else {
            None
        }
    })
}

/// `points` configurations per keyframe interval, linear in the joints from the start to the
/// first keyframe and between keyframes, each interval ending at its keyframe: P_path's start
/// from the keyframes, and the dense trajectory a check reads from a path's slices.
/// Like [`interpolate`], but every joint that is not a planar base's goes from each keyframe
/// back to its start value over the step's first half and on to the next keyframe over the
/// second: the arms tucked in while they turn, as a retract-move-extend motion does (the
/// bases move linearly, and [`route::reroute`] may replace that). The straight line between
/// two arm keyframes can sweep one arm through the other (pouring's left arm reaching the
/// glass through the right arm holding the pitcher) or a long arm through what stands behind
/// it (the Panda turning from its table to the goal area, into the wall); the robots' start
/// configurations are tucked, clear of their own bodies and the furniture.
fn tucked(problem: &Problem, keyframes: &[Vec<f64>], points: usize) -> Vec<Vec<f64>> {
    use crate::geom::frames::Motion;
    let base: Vec<bool> = problem
        .frames
        .variables
        .iter()
        .map(|v| problem.frames.frames.get(v.frame).is_some_and(|f| matches!(f.motion, Motion::Planar { .. })))
        .collect();
    let mut out = Vec::with_capacity(keyframes.len() * points);
    let mut from: &[f64] = &problem.start;
    for to in keyframes {
        let home: Vec<f64> =
            from.iter().zip(&problem.start).zip(&base).map(|((&f, &s), &b)| if b { f } else { s }).collect();
        for i in 1..=points {
            let s = i as f64 / points as f64;
            let row: Vec<f64> = from
                .iter()
                .zip(to)
                .zip(&home)
                .zip(&base)
                .map(|(((&a, &b), &h), &moves_base)| {
                    if moves_base {
                        a + s * (b - a)
                    } else if s <= 0.5 {
                        a + 2.0 * s * (h - a)
                    } else {
                        h + (2.0 * s - 1.0) * (b - h)
                    }
                })
                .collect();
            out.push(row);
        }
        from = to;
    }
    out
}

pub(crate) fn interpolate(start: &[f64], keyframes: &[Vec<f64>], points: usize) -> Vec<Vec<f64>> {
    let mut out = Vec::with_capacity(keyframes.len() * points);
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
fn sweep(problem: &Problem, trajectory: &[Vec<f64>], clearance: &Clearance) -> Option<Contact> {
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
            if tree.descends(fa, fb)
                || tree.descends(fb, fa)
                || clearance.touching(fa, fb)
                || clearance.still(fa, fb)
                || d.distance >= 0.0
            {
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
    // The clearance is held against contact, as the dense check holds it: its margin is the
    // optimiser's buffer, not part of the bound (a pair 8 mm apart is clear).
    let terms: Vec<Violation> = report
        .summary
        .terms
        .iter()
        .zip(&problem.terms)
        .map(|(violation, term)| match term.feature {
            Feature::Clearance { margin, .. } => {
                Violation { amount: (violation.amount - margin * term.scale).max(0.0), ..violation.clone() }
            }
            Feature::Midway(ref inner) => match **inner {
                Feature::Clearance { margin, .. } => {
                    Violation { amount: (violation.amount - margin * term.scale).max(0.0), ..violation.clone() }
                }
                _ => violation.clone(),
            },
            _ => violation.clone(),
        })
        .collect();
    let violation = worst(&terms);
    let feasible = violation.as_ref().is_none_or(|v| v.amount <= tolerance);
    let contact = if feasible { None } else { violation.as_ref().and_then(|v| closest_pair(problem, report, v)) };
    BoundReport {
        bound,
        switch,
        slices: problem.slices,
        feasible,
        violation: if feasible { None } else { violation },
        contact,
        outer: report.work.outer,
        inner: report.work.inner,
        seconds: report.seconds,
    }
}

/// The closest pair of a violated clearance term at its slice: the pair of its own rows (the
/// skeleton's exemptions already applied) with the smallest signed distance, measured in the
/// slice's mode tree; for a halfway term, at the configuration halfway into that slice. `None`
/// when `violation` is no clearance term's.
fn closest_pair(problem: &Problem, report: &Report, violation: &Violation) -> Option<Contact> {
    let term =
        problem.terms.iter().find(|t| t.name == violation.term && (t.first..=t.last).contains(&violation.slice))?;
    let (pairs, halfway) = match &term.feature {
        Feature::Clearance { pairs, .. } => (pairs, false),
        Feature::Midway(inner) => match &**inner {
            Feature::Clearance { pairs, .. } => (pairs, true),
            _ => return None,
        },
        _ => return None,
    };
    let at = report.trajectory.get(violation.slice)?;
    let q: Vec<f64> = if halfway {
        let before = violation.slice.checked_sub(1).and_then(|s| report.trajectory.get(s)).unwrap_or(&problem.start);
        before.iter().zip(at).map(|(a, b)| 0.5 * (a + b)).collect()
    } else {
        at.clone()
    };
    let nlp = Nlp::new(problem);
    let tree = nlp.tree(isize::try_from(violation.slice).unwrap_or(isize::MAX));
    let mut poses = tree.pose_buffer();
    tree.forward(&q, &mut poses);
    let collisions = &problem.collisions;
    let frame = |c: usize| collisions.colliders.get(c).map_or(usize::MAX, |c| c.frame);
    let name = |f: usize| tree.frames.get(f).map_or_else(String::new, |f| f.name.clone());
    pairs
        .iter()
        .filter(|&&(a, b)| !(tree.descends(frame(a), frame(b)) || tree.descends(frame(b), frame(a))))
        .filter_map(|&(a, b)| collisions.distance(&poses, a, b))
        .min_by(|x, y| x.distance.total_cmp(&y.distance))
        .map(|d| Contact { a: name(frame(d.a)), b: name(frame(d.b)), point: violation.slice, depth: -d.distance })
}
