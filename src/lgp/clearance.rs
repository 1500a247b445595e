//! Collision avoidance of the bounds' problems: every pair of shapes the collision model checks
//! kept `MARGIN` apart at every slice (KOMO's collision inequalities, one row a pair), except
//! the pairs the skeleton's constraints make touch.
//!
//! A gripper and the object it grasps, releases, reaches or hands over (giver and taker) touch
//! by definition (its shape is the hand's envelope around the object), so that pair is left out on the whole path; a
//! placed object and its support touch at the placement's keyframe, so that pair is left out
//! at that slice only (before it, the held object is kept off the support like any other
//! pair), and so is an object picked up again from where a release put it at the grasp's
//! keyframe. Pairs that ride on one another in a slice's mode are left out by the feature itself.

use crate::geom::frames::Frames;
use crate::lgp::skeleton::{Constraint, Holder, Skeleton};
use crate::motion::{Feature, Kind, Problem, ProblemError, Term};

/// The optimiser's clearance (metres): above the check's 0 so that the corners the linear
/// interpolation between slices cuts stay clear.
pub const MARGIN: f64 = 0.02;
/// Pairs farther apart than this are measured by their bounding boxes only (the rows'
/// constant value): every row that can become active within a step is exact.
const RANGE: f64 = 0.25;
/// The optimiser's scale of the clearance rows: 1 keeps their violations in metres, the unit
/// the bounds' tolerance is stated in.
pub const SCALE: f64 = 1.0;

/// Where the clearance is held: at the slices, or halfway between consecutive ones.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sampled {
    Slices,
    Halfway,
}

/// The pairs a skeleton leaves out, by frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Clearance {
    /// Frame pairs that touch on the whole path (gripper and object).
    touching: Vec<(usize, usize)>,
    /// Per switch, the frame pairs that touch at its keyframe: its rest-on's object and
    /// support, a grasped object and the support an earlier release put it on.
    resting: Vec<Vec<(usize, usize)>>,
    /// Per frame: some variable moves it, or it is grasped (and what rides on it with it).
    moving: Vec<bool>,
}

impl Clearance {
    pub fn new(frames: &Frames, skeleton: &Skeleton) -> Clearance {
        let pair = |a: &str, b: &str| Some((frames.frame_index(a)?, frames.frame_index(b)?));
        let mut touching = Vec::new();
        let mut resting = Vec::new();
        let mut mode = &skeleton.initial;
        for switch in &skeleton.switches {
            let mut rest = Vec::new();
            for constraint in &switch.constraints {
                match constraint {
                    Constraint::Grasp { gripper, object } => {
                        touching.extend(pair(gripper, object));
                        // Picked up from where an earlier release put it, the object still
                        // stands on that support at the grasp's keyframe.
                        if let Holder::Support(support) = mode.holder(object) {
                            rest.extend(pair(object, support));
                        }
                    }
                    Constraint::Release { gripper, object } | Constraint::Reach { gripper, object } => {
                        touching.extend(pair(gripper, object));
                    }
                    Constraint::HandOver { giver, taker, object } => {
                        touching.extend(pair(giver, object));
                        touching.extend(pair(taker, object));
                    }
                    Constraint::RestOn { object, support } => rest.extend(pair(object, support)),
                    Constraint::Pour { .. } => {}
                }
            }
            resting.push(rest);
            mode = &switch.mode;
        }
        touching.sort_unstable();
        touching.dedup();
        let grasped: Vec<usize> = skeleton
            .switches
            .iter()
            .flat_map(|s| &s.constraints)
            .filter_map(|c| match c {
                Constraint::Grasp { object, .. } | Constraint::HandOver { object, .. } => frames.frame_index(object),
                _ => None,
            })
            .collect();
        let moving = (0..frames.frames.len())
            .map(|f| {
                frames.variables.iter().any(|v| frames.descends(f, v.frame))
                    || grasped.iter().any(|&g| frames.descends(f, g))
            })
            .collect();
        Clearance { touching, resting, moving }
    }

    /// Neither frame can move on the path (a fixed robot's base and its table): the pair's
    /// distance is the scene's, not the path's.
    pub fn still(&self, a: usize, b: usize) -> bool {
        let moving = |f: usize| self.moving.get(f).copied().unwrap_or(true);
        !moving(a) && !moving(b)
    }

    /// The two frames touch on the whole path.
    pub fn touching(&self, a: usize, b: usize) -> bool {
        self.touching.iter().any(|&(x, y)| (x, y) == (a, b) || (x, y) == (b, a))
    }

    /// Adds the clearance terms to the slices of `problem` from `first` on; `keyframes` is each
    /// switch's keyframe slice, in switch order (those of a P_pose problem's earlier switches
    /// are none). With [`Sampled::Halfway`] the terms hold halfway between consecutive slices
    /// instead (the interval into slice `first` included), as [`Feature::Midway`] terms:
    /// P_path's, so that no link passes through another between two slices that are both
    /// clear; a keyframe's resting pairs are then left out on the intervals into and out of it
    /// (the object is on its way onto, or off, its support there).
    pub fn add(
        &self,
        problem: &mut Problem,
        (first, keyframes): (usize, &[Option<usize>]),
        margin: f64,
        scale: f64,
        sampled: Sampled,
    ) -> Result<(), ProblemError> {
        let halfway = sampled == Sampled::Halfway;
        for (from, to, feature) in self.terms(problem, first, keyframes, margin, halfway) {
            let (name, feature) = if halfway {
                ("clearance halfway", Feature::Midway(Box::new(feature)))
            } else {
                ("clearance", feature)
            };
            problem.add(Term::new(name, feature, Kind::Inequal).over(from, to).scale(scale))?;
        }
        Ok(())
    }

    /// The clearance features and the slice ranges they hold over: one for every run of
    /// slices, and one of its own for each keyframe with resting pairs, without them (with
    /// `around`, for the slice after it as well).
    fn terms(
        &self,
        problem: &Problem,
        first: usize,
        keyframes: &[Option<usize>],
        margin: f64,
        around: bool,
    ) -> Vec<(usize, usize, Feature)> {
        let frame = |c: usize| problem.collisions.colliders.get(c).map_or(usize::MAX, |c| c.frame);
        let checked: Vec<(usize, usize)> = problem
            .collisions
            .pairs
            .iter()
            .copied()
            .filter(|&(a, b)| !self.touching(frame(a), frame(b)) && !self.still(frame(a), frame(b)))
            .collect();
        let feature = |pairs: Vec<(usize, usize)>| Feature::Clearance { pairs, margin, range: RANGE.max(2.0 * margin) };
        // The slices with resting pairs, each with every pair resting there.
        let mut special: std::collections::BTreeMap<usize, Vec<(usize, usize)>> = std::collections::BTreeMap::new();
        for (rest, slice) in self.resting.iter().zip(keyframes) {
            let Some(slice) = *slice else { continue };
            if rest.is_empty() {
                continue;
            }
            let slices = if around { vec![slice, slice + 1] } else { vec![slice] };
            for s in slices {
                special.entry(s).or_default().extend(rest.iter().copied());
            }
        }
        let mut terms = Vec::new();
        let mut first = first;
        for (&slice, rest) in &special {
            if slice < first || slice >= problem.slices {
                continue;
            }
            if slice > first {
                terms.push((first, slice - 1, feature(checked.clone())));
            }
            let resting = |a: usize, b: usize| rest.iter().any(|&(x, y)| (x, y) == (a, b) || (x, y) == (b, a));
            let pairs = checked.iter().copied().filter(|&(a, b)| !resting(frame(a), frame(b))).collect();
            terms.push((slice, slice, feature(pairs)));
            first = slice + 1;
        }
        if first < problem.slices {
            terms.push((first, problem.slices - 1, feature(checked)));
        }
        terms
    }
}
