//! Lowering one member's scene: its bodies (shapes, positions, supports) and robots (bases,
//! joint chains, grippers, start configurations), with the scene's own errors.
//!
//! ```irs
//! body kitchen_counter: box(1, 3, 0.1) at (3, 0, 0.6)
//! body obj{i}: box(0.08, 0.08, 0.15) at (2.65, 0.4 + 0.19 * i, 0.75) on kitchen_counter for i in 0..n - 1
//! robot pr2
//!   base planar at (2, 2, 0.05) yaw 90
//!   joint torso_lift: prismatic parent base at (-0.05, 0, 0.739675) axis (0, 0, 1) limits (0, 0.31)
//! ```

use std::collections::BTreeSet;
use std::sync::Arc;

use crate::diag::{did_you_mean, Code, Diag};
use crate::lower::codes;
use crate::lower::value::{eval_name, expand, EvalError, Evaluator, Value};
use crate::model::{Base, BaseKind, Body, Gripper, Joint, JointKind, Robot, Shape};
use crate::source::{SourceFile, Span};
use crate::syntax::ast::{BodyDecl, Expr, NameTemplate, RobotClause, RobotDecl, Shape as AstShape, ShapeKind};

/// One member's scene as it is lowered: the bodies and robots so far, errors into the member's
/// diagnostics.
pub(super) struct Scene<'s> {
    file: &'s Arc<SourceFile>,
    params: &'s [(String, Value)],
    diags: &'s mut Vec<Diag>,
    bodies: Vec<Body>,
    /// For every body of `bodies`, the span of its declaration's `on` clause (or of the
    /// declaration), so a body resting on an unknown body can be reported there.
    body_spans: Vec<Span>,
    robots: Vec<Robot>,
}

impl<'s> Scene<'s> {
    pub(super) fn new(file: &'s Arc<SourceFile>, params: &'s [(String, Value)], diags: &'s mut Vec<Diag>) -> Scene<'s> {
        Scene { file, params, diags, bodies: Vec::new(), body_spans: Vec::new(), robots: Vec::new() }
    }

    /// The bodies and robots, once every body is declared: a body resting on an unknown body is
    /// reported here.
    pub(super) fn finish(self) -> (Vec<Body>, Vec<Robot>) {
        let names: BTreeSet<String> = self.bodies.iter().map(|b| b.name.clone()).collect();
        for (body, span) in self.bodies.iter().zip(self.body_spans.iter().copied()) {
            let Some(on) = &body.on else { continue };
            if names.contains(on) {
                continue;
            }
            let help = did_you_mean(on, names.iter().map(String::as_str)).map(|n| format!("did you mean `{n}`?"));
            let mut diag = Diag::new(
                &codes::UNKNOWN_SUPPORT_BODY,
                self.file,
                span,
                format!("body `{}` rests on unknown body `{on}`", body.name),
                "no body of this name in the scene".to_string(),
            );
            if let Some(help) = help {
                diag = diag.with_help(help);
            }
            self.diags.push(diag);
        }
        (self.bodies, self.robots)
    }

    fn evaluator(&self) -> Evaluator<'s> {
        Evaluator { params: self.params, locals: Vec::new() }
    }

    fn report(&mut self, error: EvalError) {
        self.diags.push(error.into_diag(self.file));
    }

    /// Evaluates a declared name; anything but a name is reported once.
    fn eval_name(&mut self, evaluator: &Evaluator<'_>, template: &NameTemplate, what: &str) -> Option<String> {
        eval_name(evaluator, template, what).map_err(|error| self.report(error)).ok()
    }

    fn expand(&mut self, comps: &[crate::syntax::ast::Comprehension], span: Span) -> Vec<Vec<(String, Value)>> {
        expand(self.file, self.params, comps, span, self.diags)
    }

    fn shape(&mut self, evaluator: &Evaluator<'_>, shape: &AstShape) -> Option<Shape> {
        let mut dims = Vec::with_capacity(shape.dims.len());
        for dim in &shape.dims {
            match evaluator.float(dim) {
                Ok(value) => dims.push(value),
                Err(error) => {
                    self.report(error);
                    return None;
                }
            }
        }
        let (result, wanted) = match (shape.kind, dims.as_slice()) {
            (ShapeKind::Box, [x, y, z]) => (Some(Shape::Box { size: [*x, *y, *z] }), 3),
            (ShapeKind::Cylinder, [radius, height]) => (Some(Shape::Cylinder { radius: *radius, height: *height }), 2),
            (ShapeKind::Sphere, [radius]) => (Some(Shape::Sphere { radius: *radius }), 1),
            (ShapeKind::Box, _) => (None, 3),
            (ShapeKind::Cylinder, _) => (None, 2),
            (ShapeKind::Sphere, _) => (None, 1),
        };
        if result.is_none() {
            let name = match shape.kind {
                ShapeKind::Box => "box",
                ShapeKind::Cylinder => "cylinder",
                ShapeKind::Sphere => "sphere",
            };
            self.diags.push(Diag::new(
                &codes::SHAPE_DIMENSION_MISMATCH,
                self.file,
                shape.span,
                format!(
                    "`{name}` takes {wanted} dimension{}, found {}",
                    if wanted == 1 { "" } else { "s" },
                    dims.len()
                ),
                "wrong number of dimensions".to_string(),
            ));
        }
        result
    }

    pub(super) fn bodies(&mut self, decl: &BodyDecl) {
        for locals in self.expand(&decl.comps, decl.span) {
            let evaluator = Evaluator { params: self.params, locals };
            let Some(name) = self.eval_name(&evaluator, &decl.name, "a body") else {
                continue;
            };
            let Some(shape) = self.shape(&evaluator, &decl.shape) else { continue };
            let position = match evaluator.triple(&decl.at) {
                Ok(position) => position,
                Err(error) => {
                    self.report(error);
                    continue;
                }
            };
            let yaw_deg = match decl.yaw.as_ref().map(|yaw| evaluator.float(yaw)).transpose() {
                Ok(yaw) => yaw.unwrap_or(0.0),
                Err(error) => {
                    self.report(error);
                    continue;
                }
            };
            let on = match decl.on.as_ref().map(|on| evaluator.eval(on)).transpose() {
                Ok(None) => None,
                Ok(Some(Value::Name(on))) => Some(on),
                Ok(Some(other)) => {
                    self.report(EvalError::new(
                        &codes::EXPRESSION_TYPE_ERROR,
                        decl.on.as_ref().map(Expr::span).unwrap_or(decl.span),
                        format!("`on` must name a body, found `{}`", other.text()),
                        &format!("this is {}", other.kind()),
                    ));
                    continue;
                }
                Err(error) => {
                    self.report(error);
                    continue;
                }
            };
            self.body_spans.push(decl.on.as_ref().map_or(decl.span, Expr::span));
            self.bodies.push(Body { name, shape, position, yaw_deg, on });
        }
    }

    pub(super) fn robot(&mut self, decl: &RobotDecl) {
        let evaluator = self.evaluator();
        let mut errors: Vec<EvalError> = Vec::new();
        let mut scene: Vec<(&'static Code, Span, String)> = Vec::new();
        let mut shapes: Vec<(usize, &AstShape)> = Vec::new();
        let mut robot = Robot {
            name: decl.name.name.clone(),
            base: Base { kind: BaseKind::Fixed, position: [0.0; 3], yaw_deg: 0.0 },
            joints: Vec::new(),
            grippers: Vec::new(),
            start: Vec::new(),
        };
        let triple_or = |expr: &Option<Expr>, default: [f64; 3], errors: &mut Vec<EvalError>| match expr {
            None => default,
            Some(expr) => evaluator.triple(expr).unwrap_or_else(|error| {
                errors.push(error);
                default
            }),
        };
        let mut links: BTreeSet<String> = BTreeSet::from(["base".to_string()]);
        for clause in &decl.clauses {
            match clause {
                RobotClause::Base { kind, at, yaw, .. } => {
                    robot.base.kind = match kind.name.as_str() {
                        "planar" => BaseKind::Planar,
                        "fixed" => BaseKind::Fixed,
                        other => {
                            scene.push((
                                &codes::UNKNOWN_BASE_KIND,
                                kind.span,
                                format!("unknown base kind `{other}`; expected `planar` or `fixed`"),
                            ));
                            BaseKind::Fixed
                        }
                    };
                    robot.base.position = triple_or(&Some(at.clone()), [0.0; 3], &mut errors);
                    if let Some(yaw) = yaw {
                        match evaluator.float(yaw) {
                            Ok(value) => robot.base.yaw_deg = value,
                            Err(error) => errors.push(error),
                        }
                    }
                }
                RobotClause::Joint(joint) => {
                    let kind = match joint.kind.name.as_str() {
                        "revolute" => JointKind::Revolute,
                        "continuous" => JointKind::Continuous,
                        "prismatic" => JointKind::Prismatic,
                        "fixed" => JointKind::Fixed,
                        other => {
                            scene.push((
                                &codes::UNKNOWN_JOINT_KIND,
                                joint.kind.span,
                                format!("unknown joint kind `{other}`; expected `revolute`, `continuous`, `prismatic` or `fixed`"),
                            ));
                            JointKind::Fixed
                        }
                    };
                    if !links.contains(&joint.parent.name) {
                        scene.push((
                            &codes::UNKNOWN_PARENT_LINK,
                            joint.parent.span,
                            format!("unknown parent link `{}` of joint `{}`", joint.parent.name, joint.name.name),
                        ));
                    }
                    let limits = match &joint.limits {
                        None => None,
                        Some((lo, hi)) => match (evaluator.float(lo), evaluator.float(hi)) {
                            (Ok(lo), Ok(hi)) => Some((lo, hi)),
                            (Err(error), _) | (_, Err(error)) => {
                                errors.push(error);
                                None
                            }
                        },
                    };
                    if let Some(link) = &joint.link {
                        shapes.push((robot.joints.len(), link));
                    }
                    robot.joints.push(Joint {
                        name: joint.name.name.clone(),
                        kind,
                        parent: joint.parent.name.clone(),
                        origin: triple_or(&joint.at, [0.0; 3], &mut errors),
                        rpy_deg: triple_or(&joint.rpy, [0.0; 3], &mut errors),
                        axis: triple_or(&joint.axis, [0.0, 0.0, 1.0], &mut errors),
                        limits,
                        link: None,
                    });
                    links.insert(joint.name.name.clone());
                }
                RobotClause::Gripper { name, link, at, rpy, .. } => {
                    if !links.contains(&link.name) {
                        scene.push((
                            &codes::UNKNOWN_GRIPPER_LINK,
                            link.span,
                            format!("unknown link `{}` for gripper `{}`", link.name, name.name),
                        ));
                    }
                    robot.grippers.push(Gripper {
                        name: name.name.clone(),
                        link: link.name.clone(),
                        origin: triple_or(at, [0.0; 3], &mut errors),
                        rpy_deg: triple_or(rpy, [0.0; 3], &mut errors),
                    });
                }
                RobotClause::Start(values, _) => {
                    for (joint, value) in values {
                        if !robot.joints.iter().any(|j| j.name == joint.name) {
                            scene.push((
                                &codes::UNKNOWN_START_JOINT,
                                joint.span,
                                format!("unknown joint `{}` in `start`", joint.name),
                            ));
                        }
                        match evaluator.float(value) {
                            Ok(value) => robot.start.push((joint.name.clone(), value)),
                            Err(error) => errors.push(error),
                        }
                    }
                }
            }
        }
        for (index, shape) in shapes {
            let link = self.shape(&evaluator, shape);
            if let Some(joint) = robot.joints.get_mut(index) {
                joint.link = link;
            }
        }
        for error in errors {
            self.report(error);
        }
        for (code, span, message) in scene {
            self.diags.push(
                Diag::new(code, self.file, span, message, "in this robot".to_string())
                    .with_label(decl.name.span, format!("in robot `{}`", decl.name.name)),
            );
        }
        self.robots.push(robot);
    }
}
