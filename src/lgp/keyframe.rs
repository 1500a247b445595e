//! A switch's keyframe as `motion` terms: each motion constraint of the step becomes mode
//! switches of the frame tree and equalities and inequalities at the keyframe's slice.
//!
//! | constraint | at the keyframe slice |
//! |---|---|
//! | `grasp(g, o)` | with a grasp: `o` rides on `g` at it, `o`'s position and orientation do not jump (order 1, = 0); without one (P_pose): `g`'s origin at the centre of `o`'s top face (= 0), the orientation free |
//! | `release(g, o)` + `rest-on(o, s)` | with a placement: `o` stays on `s` at it, `g` touches `o` (`o`'s pose relative to `g` its grasp); without one (P_pose): `o` still on `g`; both: `o` above `s` (= 0), inside its footprint (≤ 0), upright (= 0) |
//! | `reach(g, o)` | `g`'s origin at `o`'s centre (= 0) |
//! | `pour(c, o)` | `c` above `o` (≤ 0), its centre inside `o`'s footprint (≤ 0), tilted by at least 45.6° (z axis's z ≤ 0.7) |

use crate::geom::kinematics::Pose;
use crate::lgp::skeleton::{Constraint, Switch};
use crate::motion::feature::half_height;
use crate::motion::{Feature, Kind, Problem, ProblemError, Term};

/// The scale of every keyframe constraint (KOMO's usual 10 for switch terms).
const SCALE: f64 = 10.0;
/// A placed object's centre stays this far inside its support's footprint.
pub(crate) const FOOTPRINT_MARGIN: f64 = 0.02;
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
                    let top = [0.0, 0.0, half_height(&problem.frames, o)];
                    let touch = Feature::Position { frame: g, relative_to: Some(o) };
                    problem.add(term("touch", touch, Kind::Equal).target(&top))?;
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
                    // The gripper still where it held the object: the object's origin and two
                    // points a metre along its x and y axes at their grasp places on the
                    // gripper (points, not quaternions: a quaternion's sign is arbitrary).
                    let (g, o) = (problem.frame(gripper)?, problem.frame(object)?);
                    let held = fixed.held.unwrap_or_else(Pose::identity);
                    let target: Vec<f64> = held.translation.vector.iter().copied().collect();
                    let touch = Feature::Position { frame: o, relative_to: Some(g) };
                    problem.add(term("touch position", touch, Kind::Equal).target(&target))?;
                    for (axis, point) in [("x", [1.0, 0.0, 0.0]), ("y", [0.0, 1.0, 0.0])] {
                        let on_gripper = held * nalgebra::Point3::from(point);
                        let feature = Feature::Vector {
                            from: g,
                            from_point: [on_gripper.x, on_gripper.y, on_gripper.z],
                            to: o,
                            to_point: point,
                        };
                        problem.add(term(&format!("touch orientation {axis}"), feature, Kind::Equal))?;
                    }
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
            // The skeleton refuses hand-overs (E1203).
            Constraint::HandOver { .. } => {}
        }
    }
    Ok(())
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
