//! Lowering one member's scene: its bodies (shapes, positions, supports) and robots (bases,
//! joint chains, grippers, start configurations), with the scene's own errors.
//!
//! ```irs
//! body kitchen_counter: box(1, 3, 0.1) at (3, 0, 0.6)
//! body obj{i}: box(0.08, 0.08, 0.15) at (2.65, 0.4 + 0.19 * i, 0.725) reference at (2.65, 0.4 + 0.19 * i, 0.75) on kitchen_counter for i in 0..n - 1
//! robot pr2
//!   base planar at (2, 2, 0.05) yaw 90 link box(0.67, 0.67, 0.3) at (0, 0, 0.1)
//!   joint torso_lift: prismatic parent base at (-0.05, 0, 0.739675) axis (0, 0, 1) limits (0, 0.31)
//! ```
//!
//! Objects and frames are tied by declarations, never by equal names: `body of NAME` (or `body
//! NAME of OBJECT`, `gripper of NAME on LINK`) says which object a frame is, and `abstract TYPE`
//! which objects have none. In a member with a scene every other object needs exactly one such
//! frame (E0322, E0325); a tie to a name that is no object (E0324) or to an abstract object
//! (E0326) is an error. Bodies, joints and grippers share one namespace (E0323), so a frame is
//! named by its bare name.

use std::collections::{BTreeMap, BTreeSet};
use std::sync::Arc;

use crate::diag::{did_you_mean, Code, Diag};
use crate::lower::codes;
use crate::lower::value::{eval_name, expand, EvalError, Evaluator, Value};
use crate::model::{Base, BaseKind, Body, Collision, Gripper, Joint, JointKind, Robot, Shape};
use crate::source::{SourceFile, Span};
use crate::syntax::ast::{
    BodyDecl, Expr, NameTemplate, PlacedShape, RobotClause, RobotDecl, Shape as AstShape, ShapeKind, Tie,
};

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
    /// Every body, joint and gripper name with the span that declared it, in declaration order.
    names: Vec<(String, Span)>,
    /// Every declared tie: the object, the span naming it and the frame that is it.
    ties: Vec<(String, Span, String)>,
}

/// The member's objects as the scene's ties are checked against them.
pub(super) struct Objects<'o> {
    /// Every object (domain constants included) with its type.
    pub types: &'o BTreeMap<String, String>,
    /// Where the problem's own objects are declared.
    pub spans: &'o BTreeMap<String, Span>,
    /// The problem's header, where a domain constant's error points.
    pub header: Span,
    /// Whether a type is declared `abstract` (or below one that is).
    pub is_abstract: &'o dyn Fn(&str) -> bool,
}

impl<'s> Scene<'s> {
    pub(super) fn new(file: &'s Arc<SourceFile>, params: &'s [(String, Value)], diags: &'s mut Vec<Diag>) -> Scene<'s> {
        Scene {
            file,
            params,
            diags,
            bodies: Vec::new(),
            body_spans: Vec::new(),
            robots: Vec::new(),
            names: Vec::new(),
            ties: Vec::new(),
        }
    }

    /// The bodies and robots, once every body is declared: a body resting on an unknown body, a
    /// name declared twice in the scene and the ties between frames and `objects` are checked.
    pub(super) fn finish(mut self, objects: &Objects<'_>) -> (Vec<Body>, Vec<Robot>) {
        let mut first: BTreeMap<&str, Span> = BTreeMap::new();
        for (name, span) in &self.names {
            match first.get(name.as_str()) {
                Some(earlier) => self.diags.push(
                    Diag::new(
                        &codes::DUPLICATE_SCENE_NAME,
                        self.file,
                        *span,
                        format!("`{name}` is declared twice in the scene"),
                        "declared again here".to_string(),
                    )
                    .with_label(*earlier, "first declared here".to_string())
                    .with_help("bodies, joints and grippers share one namespace; give each its own name"),
                ),
                None => {
                    first.insert(name, *span);
                }
            }
        }
        self.check_ties(objects);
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

    /// Every tie names an object that is not abstract and has no other frame; in a member with a
    /// scene, every object that is not abstract has a frame. A rejected tie is dropped.
    fn check_ties(&mut self, objects: &Objects<'_>) {
        let mut tied: BTreeMap<String, Span> = BTreeMap::new();
        let mut rejected: BTreeSet<usize> = BTreeSet::new();
        for (index, (object, span, frame)) in self.ties.iter().enumerate() {
            let diag = match objects.types.get(object) {
                None => {
                    let help = match did_you_mean(object, objects.types.keys().map(String::as_str)) {
                        Some(close) => format!("did you mean `{close}`?"),
                        None => format!(
                            "declare `object {object}: TYPE`, or write the body without `of` if it is no object"
                        ),
                    };
                    Some(
                        Diag::new(
                            &codes::UNKNOWN_TIED_OBJECT,
                            self.file,
                            *span,
                            format!("`{frame}` is declared the body of `{object}`, which is no object of the problem"),
                            "no object of this name".to_string(),
                        )
                        .with_help(help),
                    )
                }
                Some(ty) if (objects.is_abstract)(ty) => Some(
                    Diag::new(
                        &codes::BODY_OF_ABSTRACT_OBJECT,
                        self.file,
                        *span,
                        format!("`{frame}` is declared the body of `{object}`, whose type `{ty}` is abstract"),
                        "an abstract object has no body".to_string(),
                    )
                    .with_help("write the body without `of`, or remove the type from `abstract`"),
                ),
                Some(_) => match tied.get(object) {
                    Some(earlier) => Some(
                        Diag::new(
                            &codes::OBJECT_WITH_TWO_BODIES,
                            self.file,
                            *span,
                            format!("object `{object}` is given a second body, `{frame}`"),
                            "second body here".to_string(),
                        )
                        .with_label(*earlier, "first body here".to_string())
                        .with_help("tie one frame to the object and write the other without `of`"),
                    ),
                    None => {
                        tied.insert(object.clone(), *span);
                        None
                    }
                },
            };
            if let Some(diag) = diag {
                self.diags.push(diag);
                rejected.insert(index);
            }
        }
        // A rejected tie is left out of the model, so nothing reads a frame as an object it is not.
        let dropped: BTreeSet<&str> = self
            .ties
            .iter()
            .enumerate()
            .filter(|(i, _)| rejected.contains(i))
            .map(|(_, (_, _, f))| f.as_str())
            .collect();
        let kept = |object: &mut Option<String>, frame: &str| {
            if dropped.contains(frame) {
                *object = None;
            }
        };
        for body in &mut self.bodies {
            kept(&mut body.object, &body.name);
        }
        for gripper in self.robots.iter_mut().flat_map(|robot| robot.grippers.iter_mut()) {
            kept(&mut gripper.object, &gripper.name);
        }
        // Only a member with a scene has positions; a PDDL-like problem has none and no effort
        // (E0711 says so once a plan asks).
        if self.bodies.is_empty() && self.robots.is_empty() {
            return;
        }
        for (object, ty) in objects.types {
            if tied.contains_key(object) || (objects.is_abstract)(ty) {
                continue;
            }
            let (span, label) = match objects.spans.get(object) {
                Some(span) => (*span, "declared here".to_string()),
                None => (objects.header, format!("`{object}` is a constant of the domain")),
            };
            self.diags.push(
                Diag::new(
                    &codes::OBJECT_WITHOUT_BODY,
                    self.file,
                    span,
                    format!("object `{object}` ({ty}) has no body"),
                    label,
                )
                .with_help(format!(
                    "declare its body, `body of {object}: SHAPE at (x, y, z)`, or, if objects of type `{ty}` have no pose, `abstract {ty}`"
                )),
            );
        }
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
            (ShapeKind::Capsule, [radius, length]) => (Some(Shape::Capsule { radius: *radius, length: *length }), 2),
            (ShapeKind::Box, _) => (None, 3),
            (ShapeKind::Cylinder | ShapeKind::Capsule, _) => (None, 2),
            (ShapeKind::Sphere, _) => (None, 1),
        };
        if result.is_none() {
            let name = match shape.kind {
                ShapeKind::Box => "box",
                ShapeKind::Cylinder => "cylinder",
                ShapeKind::Sphere => "sphere",
                ShapeKind::Capsule => "capsule",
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

    /// A collision shape on a robot frame with its offset and orientation (default none).
    fn collision(&mut self, evaluator: &Evaluator<'_>, placed: &PlacedShape) -> Option<Collision> {
        let shape = self.shape(evaluator, &placed.shape)?;
        let mut triple = |expr: &Option<Expr>| match expr {
            None => Some([0.0; 3]),
            Some(expr) => evaluator.triple(expr).map_err(|error| self.report(error)).ok(),
        };
        let origin = triple(&placed.at)?;
        let rpy_deg = triple(&placed.rpy)?;
        Some(Collision { shape, origin, rpy_deg })
    }

    pub(super) fn bodies(&mut self, decl: &BodyDecl) {
        for locals in self.expand(&decl.comps, decl.span) {
            let evaluator = Evaluator { params: self.params, locals };
            let Some(name) = self.eval_name(&evaluator, &decl.name, "a body") else {
                continue;
            };
            // The tie is recorded before the body's geometry is evaluated, so that a body whose
            // shape or position is in error is reported once, not again as a missing body.
            let object = match &decl.of {
                Tie::None => None,
                Tie::Own => Some((name.clone(), decl.name.span)),
                Tie::Object(template) => match self.eval_name(&evaluator, template, "an object") {
                    Some(object) => Some((object, template.span)),
                    None => continue,
                },
            };
            if let Some((object, span)) = &object {
                self.ties.push((object.clone(), *span, name.clone()));
            }
            let Some(shape) = self.shape(&evaluator, &decl.shape) else { continue };
            let position = match evaluator.triple(&decl.at) {
                Ok(position) => position,
                Err(error) => {
                    self.report(error);
                    continue;
                }
            };
            let rpy_deg = match (&decl.yaw, &decl.rpy) {
                (Some(yaw), _) => evaluator.float(yaw).map(|yaw| [0.0, 0.0, yaw]),
                (None, Some(rpy)) => evaluator.triple(rpy),
                (None, None) => Ok([0.0; 3]),
            };
            let rpy_deg = match rpy_deg {
                Ok(rpy) => rpy,
                Err(error) => {
                    self.report(error);
                    continue;
                }
            };
            let reference = match decl.reference.as_ref().map(|at| evaluator.triple(at)).transpose() {
                Ok(reference) => reference.unwrap_or(position),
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
            self.names.push((name.clone(), decl.name.span));
            let object = object.map(|(object, _)| object);
            self.bodies.push(Body { name, object, shape, position, rpy_deg, reference, on, span: decl.name.span });
        }
    }

    pub(super) fn robot(&mut self, decl: &RobotDecl) {
        let evaluator = self.evaluator();
        let mut errors: Vec<EvalError> = Vec::new();
        let mut scene: Vec<(&'static Code, Span, String)> = Vec::new();
        // Collision shapes by frame: the base, a joint's link (by index) or a gripper (by index).
        let mut shapes: Vec<(Frame, &PlacedShape)> = Vec::new();
        let mut robot = Robot {
            name: decl.name.name.clone(),
            base: Base { kind: BaseKind::Fixed, position: [0.0; 3], yaw_deg: 0.0, link: None },
            joints: Vec::new(),
            grippers: Vec::new(),
            start: Vec::new(),
            span: decl.name.span,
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
                RobotClause::Base { kind, at, yaw, link, .. } => {
                    if let Some(link) = link {
                        shapes.push((Frame::Base, link));
                    }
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
                        shapes.push((Frame::Link(robot.joints.len()), link));
                    }
                    self.names.push((joint.name.name.clone(), joint.name.span));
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
                RobotClause::Gripper { name, of, link, at, rpy, shape, .. } => {
                    if let Some(shape) = shape {
                        shapes.push((Frame::Gripper(robot.grippers.len()), shape));
                    }
                    let object = match of {
                        Tie::None => None,
                        Tie::Own => Some(name),
                        Tie::Object(object) => Some(object),
                    };
                    if let Some(object) = object {
                        self.ties.push((object.name.clone(), object.span, name.name.clone()));
                    }
                    self.names.push((name.name.clone(), name.span));
                    if !links.contains(&link.name) {
                        scene.push((
                            &codes::UNKNOWN_GRIPPER_LINK,
                            link.span,
                            format!("unknown link `{}` for gripper `{}`", link.name, name.name),
                        ));
                    }
                    robot.grippers.push(Gripper {
                        name: name.name.clone(),
                        object: object.map(|object| object.name.clone()),
                        link: link.name.clone(),
                        origin: triple_or(at, [0.0; 3], &mut errors),
                        rpy_deg: triple_or(rpy, [0.0; 3], &mut errors),
                        shape: None,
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
        for (frame, placed) in shapes {
            let collision = self.collision(&evaluator, placed);
            let slot = match frame {
                Frame::Base => Some(&mut robot.base.link),
                Frame::Link(index) => robot.joints.get_mut(index).map(|joint| &mut joint.link),
                Frame::Gripper(index) => robot.grippers.get_mut(index).map(|gripper| &mut gripper.shape),
            };
            if let Some(slot) = slot {
                *slot = collision;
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

/// The robot frame a collision shape is declared on, while the robot is lowered.
#[derive(Clone, Copy)]
enum Frame {
    Base,
    Link(usize),
    Gripper(usize),
}
