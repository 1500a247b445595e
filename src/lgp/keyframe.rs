//! A switch's keyframe as `motion` terms: each motion constraint of the step becomes mode
//! switches of the frame tree and equalities and inequalities at the keyframe's slice.
//!
//! | constraint | at the keyframe slice |
//! |---|---|
//! | `grasp(g, o)` | with a grasp: `o` rides on `g` at it, `o`'s position and orientation do not jump (order 1, = 0); without one (P_pose): `g`'s origin at the centre of `o`'s top face (= 0), the orientation free |
//! | `release(g, o)` + `rest-on(o, s)` | with a placement: `o` stays on `s` at it, `g` touches `o` (`o`'s pose relative to `g` its grasp); without one (P_pose): `o` still on `g`; both: `o` above `s` (= 0), inside its footprint (≤ 0), upright (= 0) |
//! | `reach(g, o)` | `g`'s origin at `o`'s centre (= 0) |
//! | `pour(c, o)` | `c` above `o` (≤ 0), its centre inside `o`'s footprint (≤ 0), tilted by at least 45.6° (z axis's z ≤ 0.7) |
//! | `hand-over(g, h, o)` | with a grasp: `o` rides on `h` at it, `g` still touches `o` (`o`'s pose relative to `g` the grasp it was held at); without one (P_pose): `o` still on `g`, `h`'s origin at the centre of `o`'s lower half (= 0), the orientation free |

use crate::geom::kinematics::Pose;
use crate::lgp::clearance;
use crate::lgp::skeleton::{Constraint, Switch};
use crate::motion::feature::{half_footprint, half_height};
use crate::motion::{Feature, Kind, Problem, ProblemError, Term};

/// The scale of every keyframe constraint (KOMO's usual 10 for switch terms).
const SCALE: f64 = 10.0;
/// A placed object's centre stays this far inside its support's footprint.
pub(crate) const FOOTPRINT_MARGIN: f64 = 0.02;
/// A hand-over's taker holds the object within this fraction of its half height of its centre.
const HAND_OVER_BAND: f64 = 0.5;
/// A target no row of a unit-scale feature reaches (metres): the row it stands for is inactive.
const BEYOND: f64 = 100.0;
/// A pouring container's z axis has at most this z component (tilted by at least acos(0.7)).
const POUR_TILT: f64 = 0.7;

/// The relative poses a switch's P_pose chose, fixed for every later problem: `motion`'s
/// switches attach at a fixed relative pose, as KOMO's free stable joint is once its switch is
/// solved.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Fixed {
    /// A grasped object's pose in its gripper's frame.
    pub grasp: Option<Pose>,
    /// A released object's pose in its support's frame.
    pub placement: Option<Pose>,
    /// A released object's pose in its gripper's frame: the grasp it was held at.
    pub held: Option<Pose>,
}

/// Applies the switch's mode changes at `slice` without its terms: a keyframe before the one a
/// P_pose problem solves. A grasp or release without its fixed pose is skipped (the object
/// stays where it was).
pub fn modes(problem: &mut Problem, switch: &Switch, slice: usize, fixed: &Fixed) -> Result<(), ProblemError> {
    for constraint in &switch.constraints {
        match constraint {
            Constraint::Grasp { gripper, object } => {
                if let Some(pose) = fixed.grasp {
                    problem.switch(slice, object, gripper, pose)?;
                }
            }
            Constraint::RestOn { object, support } => {
                if let Some(pose) = fixed.placement {
                    problem.switch(slice, object, support, pose)?;
                }
            }
            Constraint::HandOver { taker, object, .. } => {
                if let Some(pose) = fixed.grasp {
                    problem.switch(slice, object, taker, pose)?;
                }
            }
            _ => {}
        }
    }
    Ok(())
}

/// Applies the switch's mode changes at `slice` and adds its terms there. `fixed` holds the
/// grasp (the object's pose in its gripper's frame) and the placement (a released object's pose
/// in its support's frame) for P_seq and P_path; without them (P_pose) the grasp's touch and
/// the rest-on terms on the still-held object choose them.
pub fn add(problem: &mut Problem, switch: &Switch, slice: usize, fixed: &Fixed) -> Result<(), ProblemError> {
    add_with(problem, switch, slice, fixed, Grip::Centre)
}

/// Where a grasp's P_pose puts the gripper's origin on the object's top face.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Grip {
    /// At the face's centre.
    Centre,
    /// Anywhere on the face, `FOOTPRINT_MARGIN` inside its edges: a second start for an
    /// object whose centre is covered (items standing on a tray).
    Face,
}

/// [`add`], a grasp without its fixed pose touching where `grip` says.
pub fn add_with(
    problem: &mut Problem,
    switch: &Switch,
    slice: usize,
    fixed: &Fixed,
    grip: Grip,
) -> Result<(), ProblemError> {
    modes(problem, switch, slice, fixed)?;
    let placement = fixed.placement;
    for constraint in &switch.constraints {
        let name = |part: &str| format!("{} {}: {part}", switch.action, word(constraint));
        let term =
            |part: &str, feature: Feature, kind: Kind| Term::new(&name(part), feature, kind).at(slice).scale(SCALE);
        match constraint {
            Constraint::Grasp { gripper, object } => {
                let (g, o) = (problem.frame(gripper)?, problem.frame(object)?);
                if fixed.grasp.is_none() {
                    // The gripper's origin at the centre of the object's top face, its
                    // orientation free: the grasp is KOMO's free stable joint, its relative pose
                    // chosen here. (At the object's centre the hand's shape would reach into the
                    // support under a flat object such as a tray.)
                    let top = half_height(&problem.frames, o);
                    let touch = Feature::Position { frame: g, relative_to: Some(o) };
                    match grip {
                        Grip::Centre => problem.add(term("touch", touch, Kind::Equal).target(&[0.0, 0.0, top]))?,
                        Grip::Face => {
                            // The origin in the face's rectangle, at its height.
                            let [x, y] = half_footprint(&problem.frames, o).map(|h| (h - FOOTPRINT_MARGIN).max(0.0));
                            for side in between(&term("touch", touch, Kind::Inequal), [-x, -y, top], [x, y, top]) {
                                problem.add(side)?;
                            }
                        }
                    }
                    continue;
                }
                problem.add(
                    term("no jump position", Feature::Position { frame: o, relative_to: None }, Kind::Equal).order(1),
                )?;
                let orientation = Feature::Orientation { frame: o, relative_to: None };
                problem.add(term("no jump orientation", orientation, Kind::Equal).order(1))?;
            }
            Constraint::Release { gripper, object } => {
                if placement.is_some() {
                    let (g, o) = (problem.frame(gripper)?, problem.frame(object)?);
                    for (part, feature, target) in still_held(g, o, fixed.held.unwrap_or_else(Pose::identity)) {
                        problem.add(term(part, feature, Kind::Equal).target(&target))?;
                    }
                }
            }
            Constraint::HandOver { giver, taker, object } => {
                let (g, t, o) = (problem.frame(giver)?, problem.frame(taker)?, problem.frame(object)?);
                if fixed.grasp.is_none() {
                    // P_pose: the object still on the giver and upright (as it stood, and as it
                    // will stand where the taker puts it); the taker's origin on its vertical
                    // axis within its middle half, the orientation free: the taker's grasp is
                    // chosen here, as a grasp's is. The taker's hand keeps clear of the object's
                    // bottom face by the optimiser's clearance, so that it can put the object
                    // down: a grasp chosen without it reaches below the object, clear of the
                    // giver's hand on the top face, and no later pose of the arm lifts it out
                    // of the support.
                    let half = half_height(&problem.frames, o);
                    let band = HAND_OVER_BAND * half;
                    let touch =
                        term("taker touch", Feature::Position { frame: t, relative_to: Some(o) }, Kind::Inequal);
                    for side in between(&touch, [0.0, 0.0, -band], [0.0, 0.0, band]) {
                        problem.add(side)?;
                    }
                    problem.add(term("upright", Feature::Upright { frame: o }, Kind::Equal))?;
                    for corner in corners(problem, t) {
                        let feature =
                            Feature::Vector { from: o, from_point: [0.0, 0.0, -half], to: t, to_point: corner };
                        // Only the z row is bounded: the x and y rows' targets are out of reach.
                        let clear = term("taker above bottom", feature, Kind::Inequal).scale(-SCALE);
                        problem.add(clear.target(&[-BEYOND, -BEYOND, clearance::MARGIN]))?;
                    }
                    continue;
                }
                // The object rides on the taker at its chosen grasp from this slice on, and the
                // giver still holds it there: both grippers on the object at the switch.
                for (part, feature, target) in still_held(g, o, fixed.held.unwrap_or_else(Pose::identity)) {
                    problem.add(term(&format!("giver {part}"), feature, Kind::Equal).target(&target))?;
                }
            }
            Constraint::RestOn { object, support } => {
                let (o, s) = (problem.frame(object)?, problem.frame(support)?);
                problem.add(term("above", Feature::Above { object: o, support: s }, Kind::Equal))?;
                let inside = Feature::Inside { object: o, support: s, margin: FOOTPRINT_MARGIN };
                problem.add(term("inside footprint", inside, Kind::Inequal))?;
                problem.add(term("upright", Feature::Upright { frame: o }, Kind::Equal))?;
            }
            Constraint::Reach { gripper, object } => {
                // The gripper's origin at the object's centre, the hand around it, which keeps
                // the top free for pouring. (A signed distance of 0 between the shapes, KOMO's
                // touch, stalls the solver millimetres short: at contact parry's distance
                // switches from closest points to penetration depth, and its gradient with it.)
                let (g, o) = (problem.frame(gripper)?, problem.frame(object)?);
                let touch = Feature::Position { frame: g, relative_to: Some(o) };
                problem.add(term("touch", touch, Kind::Equal))?;
            }
            Constraint::Pour { container, target } => {
                let (c, t) = (problem.frame(container)?, problem.frame(target)?);
                problem.add(term("above", Feature::Above { object: c, support: t }, Kind::Inequal))?;
                let inside = Feature::Inside { object: c, support: t, margin: 0.0 };
                problem.add(term("over target", inside, Kind::Inequal))?;
                // Only the z component is bounded: the x and y rows' targets are out of reach of a
                // unit vector minus world z.
                let tilt = [3.0, 3.0, POUR_TILT - 1.0];
                problem.add(term("tilted", Feature::Upright { frame: c }, Kind::Inequal).target(&tilt))?;
            }
        }
    }
    Ok(())
}

/// An inequality term twice, holding each row of its feature between `lo` and `hi`: as it is
/// (≤ `hi`) and scaled by −1 (≥ `lo`).
fn between(term: &Term, lo: [f64; 3], hi: [f64; 3]) -> [Term; 2] {
    let above = Term { scale: -term.scale, ..term.clone() }.target(&lo);
    [term.clone().target(&hi), above]
}

/// The corners of the bounding boxes of `frame`'s shapes, in its coordinates.
fn corners(problem: &Problem, frame: usize) -> Vec<[f64; 3]> {
    let mut out = Vec::new();
    for collider in problem.collisions.colliders.iter().filter(|c| c.frame == frame) {
        let aabb = collider.shape.compute_aabb(&collider.local);
        for i in 0..8 {
            let pick = |bit: usize, lo: f64, hi: f64| if i & bit == 0 { lo } else { hi };
            let (lo, hi) = (aabb.mins, aabb.maxs);
            out.push([pick(1, lo.x, hi.x), pick(2, lo.y, hi.y), pick(4, lo.z, hi.z)]);
        }
    }
    out
}

/// The terms that keep gripper `g` where it holds object `o` at grasp `held` (`o`'s pose in
/// `g`'s frame): `o`'s origin, and two points a metre along its x and y axes, at their grasp
/// places on the gripper (points, not quaternions: a quaternion's sign is arbitrary). Each is
/// the term's name part, its feature and its target.
fn still_held(g: usize, o: usize, held: Pose) -> Vec<(&'static str, Feature, Vec<f64>)> {
    let position = held.translation.vector.iter().copied().collect();
    let mut terms = vec![("touch position", Feature::Position { frame: o, relative_to: Some(g) }, position)];
    for (part, point) in [("touch orientation x", [1.0, 0.0, 0.0]), ("touch orientation y", [0.0, 1.0, 0.0])] {
        let on_gripper = held * nalgebra::Point3::from(point);
        let from_point = [on_gripper.x, on_gripper.y, on_gripper.z];
        terms.push((part, Feature::Vector { from: g, from_point, to: o, to_point: point }, Vec::new()));
    }
    terms
}

/// The constraint as the domain language writes it, with its arguments.
pub fn word(constraint: &Constraint) -> String {
    match constraint {
        Constraint::Grasp { gripper, object } => format!("grasp({gripper}, {object})"),
        Constraint::Release { gripper, object } => format!("release({gripper}, {object})"),
        Constraint::RestOn { object, support } => format!("rest-on({object}, {support})"),
        Constraint::Reach { gripper, object } => format!("reach({gripper}, {object})"),
        Constraint::Pour { container, target } => format!("pour({container}, {target})"),
        Constraint::HandOver { giver, taker, object } => format!("hand-over({giver}, {taker}, {object})"),
    }
}
