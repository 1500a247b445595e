//! Collision avoidance of the bounds' problems: every pair of shapes the collision model checks
//! kept `MARGIN` apart at every slice (KOMO's collision inequalities, one row a pair), except
//! the pairs the skeleton's constraints make touch.
//!
//! A gripper and the object it grasps, releases or reaches touch by definition (its shape is
//! the hand's envelope around the object), so that pair is left out on the whole path; a
//! placed object and its support touch at the placement's keyframe, so that pair is left out
//! at that slice only (before it, the held object is kept off the support like any other
//! pair), and so is an object picked up again from where a release put it at the grasp's
//! keyframe. Pairs that ride on one another in a slice's mode are left out by the feature itself.

use crate::geom::frames::Frames;
use crate::lgp::skeleton::{Constraint, Holder, Skeleton};
use crate::motion::{Feature, Kind, Problem, ProblemError, Term};

/// The optimiser's clearance (metres): above the check's 0 so that the corners the linear
/// interpolation between slices cuts stay clear.
pub const MARGIN: f64 = 0.01;
/// Pairs farther apart than this are measured by their bounding boxes only (the rows'
/// constant value): every row that can become active within a step is exact.
const RANGE: f64 = 0.25;
/// The optimiser's scale of the clearance rows: 1 keeps their violations in metres, the unit
/// the bounds' tolerance is stated in.
pub const SCALE: f64 = 1.0;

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
                Constraint::Grasp { object, .. } => frames.frame_index(object),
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
    /// are none).
    pub fn add(
        &self,
        problem: &mut Problem,
        first: usize,
        keyframes: &[Option<usize>],
        margin: f64,
        scale: f64,
    ) -> Result<(), ProblemError> {
        let frame = |c: usize| problem.collisions.colliders.get(c).map_or(usize::MAX, |c| c.frame);
        let checked: Vec<(usize, usize)> = problem
            .collisions
            .pairs
            .iter()
            .copied()
            .filter(|&(a, b)| !self.touching(frame(a), frame(b)) && !self.still(frame(a), frame(b)))
            .collect();
        let feature = |pairs: Vec<(usize, usize)>| Feature::Clearance { pairs, margin, range: RANGE.max(2.0 * margin) };
        // Every slice gets one term; a keyframe with a resting pair gets its own without it.
        let mut special: Vec<(usize, &[(usize, usize)])> = self
            .resting
            .iter()
            .zip(keyframes)
            .filter_map(|(rest, slice)| Some(((*slice)?, rest.as_slice())).filter(|_| !rest.is_empty()))
            .collect();
        special.sort_unstable();
        let mut terms = Vec::new();
        let mut first = first;
        for &(slice, rest) in &special {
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
            terms.push((first, problem.slices - 1, feature(checked.clone())));
        }
        for (from, to, feature) in terms {
            problem.add(Term::new("clearance", feature, Kind::Inequal).over(from, to).scale(scale))?;
        }
        Ok(())
    }
}
