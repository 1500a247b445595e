//! A problem described in JSON by frame and variable names: what `examples/motion.rs` solves
//! and benches/motion.py hands to both irs and rai, so that both build the same NLP.
//!
//! ```json
//! { "slices": 2, "tau": 1.0, "active": ["pr2.base_x", "pr2.base_y"],
//!   "bodies": [{ "name": "pillar", "size": [0.3, 0.3, 1.5], "at": [0, 1, 0.75], "on": "floor" }],
//!   "switches": [{ "slice": 0, "child": "obj0", "parent": "pr2R", "stable": true }],
//!   "terms": [{ "name": "velocity", "feature": { "type": "joints" }, "kind": "sos", "order": 1 }] }
//! ```
//!
//! A term's `slices` is `[first, last]` (default every slice), `order` 0, `scale` 1 and `target`
//! zero by default. A switch attaches its child at the parent's pose (relative pose identity);
//! `stable` adds KOMO's no-jump terms: the child's position and orientation of order 1 held at
//! 0 at the switch slice, scale 10, named `CHILD no jump position` and `… orientation`.

use serde::Deserialize;

use crate::geom::kinematics::Pose;
use crate::model::{Body, Instance, Shape};
use crate::motion::feature::Feature;
use crate::motion::problem::{Kind, Problem, ProblemError, Term};

#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Spec {
    pub slices: usize,
    pub tau: f64,
    /// Empty: every variable.
    #[serde(default)]
    pub active: Vec<String>,
    #[serde(default)]
    pub bodies: Vec<BodySpec>,
    #[serde(default)]
    pub switches: Vec<SwitchSpec>,
    pub terms: Vec<TermSpec>,
}

/// A box added to the scene (an obstacle).
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct BodySpec {
    pub name: String,
    pub size: [f64; 3],
    pub at: [f64; 3],
    #[serde(default)]
    pub on: Option<String>,
}

#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SwitchSpec {
    pub slice: usize,
    pub child: String,
    pub parent: String,
    #[serde(default)]
    pub stable: bool,
}

#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum KindSpec {
    Sos,
    Eq,
    Ineq,
}

fn one() -> f64 {
    1.0
}

#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct TermSpec {
    pub name: String,
    pub feature: FeatureSpec,
    pub kind: KindSpec,
    #[serde(default)]
    pub slices: Option<[usize; 2]>,
    #[serde(default)]
    pub order: usize,
    #[serde(default = "one")]
    pub scale: f64,
    #[serde(default)]
    pub target: Vec<f64>,
}

/// [`Feature`] by names; distances name frames and use each frame's first collision shape.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum FeatureSpec {
    Position {
        frame: String,
        #[serde(default)]
        relative_to: Option<String>,
    },
    Orientation {
        frame: String,
        #[serde(default)]
        relative_to: Option<String>,
    },
    Vector {
        from: String,
        #[serde(default)]
        from_point: [f64; 3],
        to: String,
        #[serde(default)]
        to_point: [f64; 3],
    },
    Distance {
        a: String,
        b: String,
        #[serde(default)]
        margin: f64,
    },
    JointLimits {
        #[serde(default)]
        margin: f64,
    },
    Joints,
    Above {
        object: String,
        support: String,
    },
    Inside {
        object: String,
        support: String,
        #[serde(default)]
        margin: f64,
    },
    Upright {
        frame: String,
    },
}

impl Spec {
    /// Parses a spec; a JSON or shape error is [`ProblemError::Spec`].
    pub fn from_json(text: &str) -> Result<Spec, ProblemError> {
        serde_json::from_str(text).map_err(|e| ProblemError::Spec { message: e.to_string() })
    }

    /// The member with the spec's bodies added (before its frame tree is built).
    pub fn scene(&self, instance: &Instance) -> Instance {
        let mut instance = instance.clone();
        for body in &self.bodies {
            instance.bodies.push(Body {
                name: body.name.clone(),
                shape: Shape::Box { size: body.size },
                position: body.at,
                rpy_deg: [0.0; 3],
                reference: body.at,
                on: body.on.clone(),
                // An obstacle the spec adds is scenery, the body of no object.
                object: None,
                span: Default::default(),
            });
        }
        instance
    }

    /// The problem over `frames` (built from [`Spec::scene`]).
    pub fn problem(&self, frames: crate::geom::frames::Frames) -> Result<Problem, ProblemError> {
        let mut problem = Problem::new(frames, self.slices, self.tau);
        if !self.active.is_empty() {
            let names: Vec<&str> = self.active.iter().map(String::as_str).collect();
            problem.activate(&names)?;
        }
        for switch in &self.switches {
            problem.switch(switch.slice, &switch.child, &switch.parent, Pose::identity())?;
            if switch.stable {
                let child = problem.frame(&switch.child)?;
                for (what, feature) in [
                    ("position", Feature::Position { frame: child, relative_to: None }),
                    ("orientation", Feature::Orientation { frame: child, relative_to: None }),
                ] {
                    let name = format!("{} no jump {what}", switch.child);
                    problem.add(Term::new(&name, feature, Kind::Equal).at(switch.slice).order(1).scale(10.0))?;
                }
            }
        }
        for term in &self.terms {
            let feature = self.feature(&problem, &term.feature)?;
            let kind = match term.kind {
                KindSpec::Sos => Kind::Squares,
                KindSpec::Eq => Kind::Equal,
                KindSpec::Ineq => Kind::Inequal,
            };
            let mut built =
                Term::new(&term.name, feature, kind).order(term.order).scale(term.scale).target(&term.target);
            if let Some([first, last]) = term.slices {
                built = built.over(first, last);
            }
            problem.add(built)?;
        }
        Ok(problem)
    }

    fn feature(&self, problem: &Problem, spec: &FeatureSpec) -> Result<Feature, ProblemError> {
        let f = |name: &str| problem.frame(name);
        let relative = |name: &Option<String>| name.as_deref().map(f).transpose();
        Ok(match spec {
            FeatureSpec::Position { frame, relative_to } => {
                Feature::Position { frame: f(frame)?, relative_to: relative(relative_to)? }
            }
            FeatureSpec::Orientation { frame, relative_to } => {
                Feature::Orientation { frame: f(frame)?, relative_to: relative(relative_to)? }
            }
            FeatureSpec::Vector { from, from_point, to, to_point } => {
                Feature::Vector { from: f(from)?, from_point: *from_point, to: f(to)?, to_point: *to_point }
            }
            FeatureSpec::Distance { a, b, margin } => {
                Feature::Distance { a: problem.collider(a)?, b: problem.collider(b)?, margin: *margin }
            }
            FeatureSpec::JointLimits { margin } => Feature::JointLimits { margin: *margin },
            FeatureSpec::Joints => Feature::Joints,
            FeatureSpec::Above { object, support } => Feature::Above { object: f(object)?, support: f(support)? },
            FeatureSpec::Inside { object, support, margin } => {
                Feature::Inside { object: f(object)?, support: f(support)?, margin: *margin }
            }
            FeatureSpec::Upright { frame } => Feature::Upright { frame: f(frame)? },
        })
    }
}
