//! The reference effort of a plan: the distance metric the reference implementation labels its
//! counterfactual dataset with (reference-implementation.md §3.4), computed from the plan's steps,
//! the instance's initial scene and the domain's effort roles (`effort ROLE` clauses; the
//! reference reads them from action-name prefixes instead).
//!
//! The metric is a heuristic on purpose and keeps the reference's quirks, so labels computed here
//! compare with the reference's: steps are visited in reverse, object displacements are measured
//! from initial positions, the gripper travel is chained backwards from the robot's start.
//! docs/reference/effort.md states the formulas, the quirks kept and the reference bugs not kept.

use std::collections::BTreeMap;
use std::fmt;

use serde::Serialize;

use crate::diag::Code;
use crate::geom::kinematics::{start_poses, KinematicsError};
use crate::ir::{Domain, EffortRole};
use crate::model::{Instance, Step};
use crate::plan::codes;

/// Which of the reference's two cost functions applies.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Metric {
    /// `estimateCost`: one robot, Euclidean distances.
    Single,
    /// `estimateCostDual`: more than one robot, Manhattan distances for the first robot and half
    /// the Euclidean distance from its start for a helper robot's deliveries.
    Dual,
}

/// One step's share of the effort.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Contribution {
    /// 1-based, in plan order.
    pub step: usize,
    /// The step as text, `(pick pr2R obj1)`.
    pub text: String,
    /// The action's `effort` role; `None` for an action without one, which charges nothing.
    pub role: Option<EffortRole>,
    /// True when the step is a delivery by a helper robot (the dual metric's `0.5 · d₂` term).
    pub helper: bool,
    pub cost: f64,
}

impl Contribution {
    /// `step 3 (pick pr2R obj1): +0.19`.
    pub fn line(&self) -> String {
        format!("step {} {}: +{:.2}", self.step, self.text, self.cost)
    }
}

/// The effort of a plan with each step's contribution.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Breakdown {
    pub metric: Metric,
    /// The sum of the contributions, added up in reverse plan order as the reference does.
    pub total: f64,
    /// One entry per step, in plan order.
    pub steps: Vec<Contribution>,
}

/// Why the effort of a plan cannot be computed.
#[derive(Clone, Debug, PartialEq)]
pub enum EffortError {
    /// The instance has no scene at all: no bodies and no robots (any PDDL problem).
    NoScene,
    /// The scene has bodies but no robot.
    NoRobot,
    /// The first robot has no gripper to start the travel chain from.
    NoGripper { robot: String },
    /// A step names an object that has no body in the scene, so it has no position.
    NoBody { step: usize, object: String },
    /// A step has fewer arguments than its action kind needs.
    MissingArgument { step: usize, action: String, position: usize },
    /// A robot's chain is broken.
    Kinematics(KinematicsError),
}

impl EffortError {
    /// The registered code of the error (E07xx, or the chain's E08xx), which `irsc explain`
    /// documents.
    pub fn code(&self) -> &'static Code {
        match self {
            EffortError::NoScene => &codes::EFFORT_NO_SCENE,
            EffortError::NoRobot => &codes::EFFORT_NO_ROBOT,
            EffortError::NoGripper { .. } => &codes::EFFORT_NO_GRIPPER,
            EffortError::NoBody { .. } => &codes::EFFORT_NO_BODY,
            EffortError::MissingArgument { .. } => &codes::EFFORT_MISSING_ARGUMENT,
            EffortError::Kinematics(error) => error.code(),
        }
    }
}

impl fmt::Display for EffortError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            EffortError::NoScene => write!(f, "the problem has no scene, so the plan has no reference effort"),
            EffortError::NoRobot => write!(f, "the problem has no robot, so the plan has no reference effort"),
            EffortError::NoGripper { robot } => write!(f, "robot `{robot}` has no gripper to measure travel from"),
            EffortError::NoBody { step, object } => {
                write!(f, "step {step} names `{object}`, which has no body in the scene")
            }
            EffortError::MissingArgument { step, action, position } => {
                write!(f, "step {step} `{action}` has no argument {position}")
            }
            EffortError::Kinematics(error) => write!(f, "{error}"),
        }
    }
}

impl std::error::Error for EffortError {}

impl From<KinematicsError> for EffortError {
    fn from(error: KinematicsError) -> EffortError {
        EffortError::Kinematics(error)
    }
}

/// The reference effort of `plan` on `instance` (reference-implementation.md §3.4), each step
/// charged by its action's role in `domain`.
pub fn reference(domain: &Domain, instance: &Instance, plan: &[Step]) -> Result<f64, EffortError> {
    breakdown(domain, instance, plan).map(|b| b.total)
}

/// The reference effort of `plan` with each step's contribution.
pub fn breakdown(domain: &Domain, instance: &Instance, plan: &[Step]) -> Result<Breakdown, EffortError> {
    let scene = Scene::new(instance)?;
    let metric = if instance.robots.len() > 1 { Metric::Dual } else { Metric::Single };
    let mut costs = vec![(0.0, false); plan.len()];
    let mut total = 0.0;
    let mut rp = scene.start;
    // The reference walks from the terminal node up to the root: the last step first.
    for ((index, step), slot) in plan.iter().enumerate().zip(costs.iter_mut()).rev() {
        let number = index + 1;
        let arg = |position: usize| -> Result<&str, EffortError> {
            step.args.get(position - 1).map(String::as_str).ok_or_else(|| EffortError::MissingArgument {
                step: number,
                action: step.text(),
                position,
            })
        };
        let at = |position: usize| -> Result<[f64; 3], EffortError> {
            let object = arg(position)?;
            scene.body(object).ok_or_else(|| EffortError::NoBody { step: number, object: object.to_string() })
        };
        let travel = |a: [f64; 3], b: [f64; 3]| match metric {
            Metric::Single => euclidean(a, b),
            Metric::Dual => manhattan(a, b),
        };
        let (cost, helper) = match role_of(domain, step) {
            Some(EffortRole::Carry | EffortRole::Place | EffortRole::Give) => {
                let target = at(3)?;
                match metric {
                    Metric::Dual => match scene.helper(arg(1)?) {
                        Some(hp) => (0.5 * euclidean(hp, target), true),
                        None => (manhattan(at(2)?, target), false),
                    },
                    Metric::Single => (euclidean(at(2)?, target), false),
                }
            }
            Some(EffortRole::Pick | EffortRole::Reach) => {
                let object = at(2)?;
                let cost = travel(rp, object);
                rp = object;
                (cost, false)
            }
            Some(EffortRole::Fill) => {
                let source = at(3)?;
                let cost = travel(rp, source);
                rp = source;
                (cost, false)
            }
            Some(EffortRole::Pour | EffortRole::Hand) | None => (0.0, false),
        };
        total += cost;
        *slot = (cost, helper);
    }
    let steps = plan
        .iter()
        .zip(costs)
        .enumerate()
        .map(|(index, (step, (cost, helper)))| Contribution {
            step: index + 1,
            text: step.text(),
            role: role_of(domain, step),
            helper,
            cost,
        })
        .collect();
    Ok(Breakdown { metric, total, steps })
}

/// The `effort` role of a step's action; `None` for an action without one or not in the domain.
fn role_of(domain: &Domain, step: &Step) -> Option<EffortRole> {
    domain.action_named(&step.action).and_then(|(_, action)| action.effort)
}

/// The initial positions the metric reads.
struct Scene {
    bodies: BTreeMap<String, [f64; 3]>,
    /// The first robot's first gripper at the start: where the travel chain begins.
    start: [f64; 3],
    /// Every gripper of the other robots at its start: a delivery by one of them is a helper's.
    helpers: BTreeMap<String, [f64; 3]>,
}

impl Scene {
    fn new(instance: &Instance) -> Result<Scene, EffortError> {
        if instance.bodies.is_empty() && instance.robots.is_empty() {
            return Err(EffortError::NoScene);
        }
        // The reference coordinates, not the true poses: the metric is the reference code's, on its
        // object centres (docs/reference/effort.md).
        // Objects are found through their declared bodies (`body of NAME`), not by equal names.
        let bodies = instance.object_bodies().map(|(object, body)| (object.to_string(), body.reference)).collect();
        let mut robots = instance.robots.iter();
        let first = robots.next().ok_or(EffortError::NoRobot)?;
        let poses = start_poses(first)?;
        let (_, pose) = poses.grippers.first().ok_or_else(|| EffortError::NoGripper { robot: first.name.clone() })?;
        let start = point(pose);
        let mut helpers = BTreeMap::new();
        for robot in robots {
            // A step names the gripper's object; the poses come in the robot's gripper order.
            for (gripper, (_, pose)) in robot.grippers.iter().zip(start_poses(robot)?.grippers) {
                if let Some(object) = &gripper.object {
                    helpers.insert(object.clone(), point(&pose));
                }
            }
        }
        Ok(Scene { bodies, start, helpers })
    }

    fn body(&self, name: &str) -> Option<[f64; 3]> {
        self.bodies.get(name).copied()
    }

    /// The start position of `gripper` if it belongs to a robot other than the first.
    fn helper(&self, gripper: &str) -> Option<[f64; 3]> {
        self.helpers.get(gripper).copied()
    }
}

fn point(pose: &crate::geom::kinematics::Pose) -> [f64; 3] {
    let t = pose.translation.vector;
    [t.x, t.y, t.z]
}

/// The 3-D Euclidean distance d₂.
pub fn euclidean(a: [f64; 3], b: [f64; 3]) -> f64 {
    a.iter().zip(&b).map(|(x, y)| (x - y) * (x - y)).sum::<f64>().sqrt()
}

/// The 3-D Manhattan distance d₁.
pub fn manhattan(a: [f64; 3], b: [f64; 3]) -> f64 {
    a.iter().zip(&b).map(|(x, y)| (x - y).abs()).sum()
}
