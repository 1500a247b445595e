//! A switch's keyframe as `motion` terms: each motion constraint of the step becomes mode
//! switches of the frame tree and equalities and inequalities at the keyframe's slice.
//!
//! | constraint | at the keyframe slice |
//! |---|---|
//! | `grasp(g, o)` | `o` rides on `g` at `g`'s pose; `o`'s position and orientation do not jump (order 1, = 0) |
//! | `release(g, o)` + `rest-on(o, s)` | with a placement: `o` stays on `s` at it, `g` touches `o` (`o`'s pose relative to `g` the identity); without one (P_pose): `o` still on `g`; both: `o` above `s` (= 0), inside its footprint (≤ 0), upright (= 0) |
//! | `reach(g, o)` | the signed distance of `g`'s and `o`'s shapes = 0 |
//! | `pour(c, o)` | `c` above `o` (≤ 0), its centre inside `o`'s footprint (≤ 0), tilted by at least 45.6° (z axis's z ≤ 0.7) |

use crate::geom::kinematics::Pose;
use crate::lgp::skeleton::{Constraint, Switch};
use crate::motion::{Feature, Kind, Problem, ProblemError, Term};

/// The scale of every keyframe constraint (KOMO's usual 10 for switch terms).
const SCALE: f64 = 10.0;
/// A placed object's centre stays this far inside its support's footprint.
const FOOTPRINT_MARGIN: f64 = 0.02;
/// A pouring container's z axis has at most this z component (tilted by at least acos(0.7)).
const POUR_TILT: f64 = 0.7;

/// Applies the switch's mode changes at `slice` without its terms: a keyframe before the one a
/// P_pose problem solves. A release without a placement is skipped (the object stays held).
pub fn modes(
    problem: &mut Problem,
    switch: &Switch,
    slice: usize,
    placement: Option<&Pose>,
) -> Result<(), ProblemError> {
    for constraint in &switch.constraints {
        match constraint {
            Constraint::Grasp { gripper, object } => problem.switch(slice, object, gripper, Pose::identity())?,
            Constraint::RestOn { object, support } => {
                if let Some(pose) = placement {
                    problem.switch(slice, object, support, *pose)?;
                }
            }
            _ => {}
        }
    }
    Ok(())
}

/// Applies the switch's mode changes at `slice` and adds its terms there. `placement` is a
/// released object's pose in its support's frame (P_seq, P_path); `None` leaves it on the
/// gripper, where the rest-on terms choose it (P_pose).
pub fn add(problem: &mut Problem, switch: &Switch, slice: usize, placement: Option<&Pose>) -> Result<(), ProblemError> {
    modes(problem, switch, slice, placement)?;
    for constraint in &switch.constraints {
        let name = |part: &str| format!("{} {}: {part}", switch.action, word(constraint));
        let term =
            |part: &str, feature: Feature, kind: Kind| Term::new(&name(part), feature, kind).at(slice).scale(SCALE);
        match constraint {
            Constraint::Grasp { object, .. } => {
                let o = problem.frame(object)?;
                problem.add(
                    term("no jump position", Feature::Position { frame: o, relative_to: None }, Kind::Equal).order(1),
                )?;
                let orientation = Feature::Orientation { frame: o, relative_to: None };
                problem.add(term("no jump orientation", orientation, Kind::Equal).order(1))?;
            }
            Constraint::Release { gripper, object } => {
                if placement.is_some() {
                    let (g, o) = (problem.frame(gripper)?, problem.frame(object)?);
                    problem.add(term(
                        "touch position",
                        Feature::Position { frame: o, relative_to: Some(g) },
                        Kind::Equal,
                    ))?;
                    let orientation = Feature::Orientation { frame: o, relative_to: Some(g) };
                    problem.add(term("touch orientation", orientation, Kind::Equal).target(&[1.0, 0.0, 0.0, 0.0]))?;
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
                let (a, b) = (problem.collider(gripper)?, problem.collider(object)?);
                problem.add(term("touch", Feature::Distance { a, b, margin: 0.0 }, Kind::Equal))?;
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
