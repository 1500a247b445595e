//! The frame tree of a member's scene: every body, robot base, joint link and gripper as one
//! frame, evaluated at a configuration vector without allocating, with the position and
//! orientation Jacobians of any frame and attachments that change the tree at a mode switch.
//!
//! A configuration has one value per moving variable, robot by robot in declaration order: a
//! planar base's `ROBOT.base_x`, `ROBOT.base_y` (world coordinates, metres) and
//! `ROBOT.base_theta` (radians about world z), then every non-fixed joint's `ROBOT.JOINT`
//! (radians or metres). A frame's pose is `parent · origin · M(q)`, the conventions of
//! [`crate::geom::kinematics`] (URDF's); a body's parent is the world until it is attached.
//!
//! Frames are stored in an evaluation order in which every parent precedes its children, so one
//! forward pass computes every pose; [`Frames::attach`] re-parents a frame (a grasp, an object
//! put on a tray) keeping its current world pose, as KOMO's mode switches do, and recomputes
//! that order once.

use nalgebra::{Isometry3, Point3, Translation3, Unit, UnitQuaternion, Vector3};

use crate::geom::kinematics::{frame, KinematicsError, Pose};
use crate::model::{BaseKind, Collision, Instance, JointKind, Robot};

/// What a frame is, for naming and drawing.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FrameKind {
    /// A `body` of the scene; `support` is the body it rests on (its index among frames).
    Body { support: Option<usize> },
    /// A robot's base frame (`ROBOT.base`).
    Base { robot: usize },
    /// A joint's child link, named by the joint.
    Link { robot: usize },
    /// A gripper frame.
    Gripper { robot: usize },
}

/// How a frame moves relative to `parent · origin`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Motion {
    Fixed,
    /// Rotation by variable `var` (radians) about the unit axis (in the frame after `origin`).
    Rotate {
        var: usize,
        axis: Unit<Vector3<f64>>,
    },
    /// Translation by variable `var` (metres) along the unit axis.
    Slide {
        var: usize,
        axis: Unit<Vector3<f64>>,
    },
    /// A planar base: world `x`, `y` and heading `theta` are variables, `z` is fixed.
    Planar {
        x: usize,
        y: usize,
        theta: usize,
        z: f64,
    },
}

/// One frame of the tree.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    pub name: String,
    pub kind: FrameKind,
    /// `None` is the world.
    pub parent: Option<usize>,
    /// The frame's pose in its parent before its motion (the world pose for a body).
    pub origin: Pose,
    pub motion: Motion,
    /// Collision shapes in the frame.
    pub shapes: Vec<Collision>,
}

/// One variable of the configuration vector.
#[derive(Clone, Debug, PartialEq)]
pub struct Variable {
    /// `ROBOT.JOINT`, `ROBOT.base_x`, `ROBOT.base_y` or `ROBOT.base_theta`.
    pub name: String,
    /// The frame it moves.
    pub frame: usize,
    /// Radians or metres; `None` is unlimited.
    pub limits: Option<(f64, f64)>,
    /// The value at the start configuration.
    pub start: f64,
}

/// A member's frame tree.
#[derive(Clone, Debug, PartialEq)]
pub struct Frames {
    pub frames: Vec<Frame>,
    pub variables: Vec<Variable>,
    /// The robots' names, indexed by the `robot` of [`FrameKind`].
    pub robots: Vec<String>,
    /// Every frame once, parents before children.
    order: Vec<usize>,
}

/// A 6 × n Jacobian: rows 0–2 the position (linear velocity), rows 3–5 the angular velocity in
/// the world frame, one column per variable; row-major in `data`.
#[derive(Clone, Debug, PartialEq)]
pub struct Jacobian {
    pub columns: usize,
    pub data: Vec<f64>,
}

impl Jacobian {
    /// A zero Jacobian with `columns` columns, allocated once and refilled by the evaluations.
    pub fn zeros(columns: usize) -> Jacobian {
        Jacobian { columns, data: vec![0.0; 6 * columns] }
    }

    /// The entry at `row` (0–5) and `column`; 0 outside.
    pub fn get(&self, row: usize, column: usize) -> f64 {
        self.data.get(row * self.columns + column).copied().unwrap_or(0.0)
    }

    /// One row as a slice (empty outside 0–5).
    pub fn row(&self, row: usize) -> &[f64] {
        self.data.get(row * self.columns..(row + 1) * self.columns).unwrap_or(&[])
    }

    fn set_column(&mut self, column: usize, linear: Vector3<f64>, angular: Vector3<f64>) {
        let values = [linear.x, linear.y, linear.z, angular.x, angular.y, angular.z];
        for (row, value) in values.into_iter().enumerate() {
            if let Some(slot) = self.data.get_mut(row * self.columns + column) {
                *slot = value;
            }
        }
    }
}

impl Frames {
    /// The frame tree of a member: its bodies in declaration order, then each robot's base,
    /// links and grippers.
    pub fn new(instance: &Instance) -> Result<Frames, KinematicsError> {
        let mut frames: Vec<Frame> = Vec::new();
        for body in &instance.bodies {
            frames.push(Frame {
                name: body.name.clone(),
                kind: FrameKind::Body { support: None },
                parent: None,
                origin: frame(body.position, body.rpy_deg),
                motion: Motion::Fixed,
                shapes: vec![Collision { shape: body.shape.clone(), origin: [0.0; 3], rpy_deg: [0.0; 3] }],
            });
        }
        let supports: Vec<Option<usize>> = instance
            .bodies
            .iter()
            .map(|body| body.on.as_ref().and_then(|on| instance.bodies.iter().position(|b| &b.name == on)))
            .collect();
        for (slot, support) in frames.iter_mut().zip(supports) {
            slot.kind = FrameKind::Body { support };
        }
        let mut variables = Vec::new();
        let mut robots = Vec::new();
        for (index, robot) in instance.robots.iter().enumerate() {
            add_robot(&mut frames, &mut variables, index, robot)?;
            robots.push(robot.name.clone());
        }
        let mut tree = Frames { frames, variables, robots, order: Vec::new() };
        tree.reorder();
        Ok(tree)
    }

    /// The frame tree of one robot alone (no bodies): its base, links and grippers. The base is
    /// fixed at its start pose whatever its kind, so the variables are exactly the robot's moving
    /// joints; this is the tree `geom::kinematics` evaluates for the reference effort.
    pub fn of_robot(robot: &Robot) -> Result<Frames, KinematicsError> {
        let mut frames = Vec::new();
        let mut variables = Vec::new();
        let fixed = Robot { base: crate::model::Base { kind: BaseKind::Fixed, ..robot.base.clone() }, ..robot.clone() };
        add_robot(&mut frames, &mut variables, 0, &fixed)?;
        let mut tree = Frames { frames, variables, robots: vec![robot.name.clone()], order: Vec::new() };
        tree.reorder();
        Ok(tree)
    }

    /// The index of a frame by name (`ROBOT.base` for a base).
    pub fn frame_index(&self, name: &str) -> Option<usize> {
        self.frames.iter().position(|f| f.name == name)
    }

    /// The index of a variable by name.
    pub fn variable_index(&self, name: &str) -> Option<usize> {
        self.variables.iter().position(|v| v.name == name)
    }

    /// The start configuration.
    pub fn start(&self) -> Vec<f64> {
        self.variables.iter().map(|v| v.start).collect()
    }

    /// A pose buffer for [`Frames::forward`], allocated once.
    pub fn pose_buffer(&self) -> Vec<Pose> {
        vec![Pose::identity(); self.frames.len()]
    }

    /// The world pose of every frame at `q` into `poses` (one per frame), without allocating.
    /// `q` has one value per variable; missing values count as 0.
    pub fn forward(&self, q: &[f64], poses: &mut [Pose]) {
        let value = |var: usize| q.get(var).copied().unwrap_or(0.0);
        for &index in &self.order {
            let Some(frame) = self.frames.get(index) else { continue };
            let parent = frame.parent.and_then(|p| poses.get(p)).copied().unwrap_or_else(Pose::identity);
            let pose = match frame.motion {
                Motion::Fixed => parent * frame.origin,
                Motion::Rotate { var, axis } => {
                    parent
                        * frame.origin
                        * Isometry3::from_parts(
                            Translation3::identity(),
                            UnitQuaternion::from_axis_angle(&axis, value(var)),
                        )
                }
                Motion::Slide { var, axis } => {
                    parent
                        * frame.origin
                        * Isometry3::from_parts(
                            Translation3::from(axis.into_inner() * value(var)),
                            UnitQuaternion::identity(),
                        )
                }
                Motion::Planar { x, y, theta, z } => Isometry3::from_parts(
                    Translation3::new(value(x), value(y), z),
                    UnitQuaternion::from_axis_angle(&Vector3::z_axis(), value(theta)),
                ),
            };
            if let Some(slot) = poses.get_mut(index) {
                *slot = pose;
            }
        }
    }

    /// The Jacobian of a point fixed on frame `frame` (given in world coordinates at `poses`)
    /// and of the frame's orientation, into `out` (every column is written), without
    /// allocating. Column `k` is the velocity of the point and the angular velocity of the frame
    /// per unit velocity of variable `k`.
    pub fn jacobian(&self, poses: &[Pose], frame: usize, point: &Point3<f64>, out: &mut Jacobian) {
        out.data.iter_mut().for_each(|v| *v = 0.0);
        let mut current = Some(frame);
        // Bounded by the frame count: a tree has no cycle, but a bound costs nothing.
        let mut steps = 0;
        while let Some(index) = current {
            if steps > self.frames.len() {
                break;
            }
            steps += 1;
            let Some(f) = self.frames.get(index) else { break };
            let Some(pose) = poses.get(index) else { break };
            match f.motion {
                Motion::Fixed => {}
                Motion::Rotate { var, axis } => {
                    // The motion leaves the frame's origin in place, so the axis passes through it.
                    let axis = pose.rotation * axis.into_inner();
                    let at = pose.translation.vector;
                    out.set_column(var, axis.cross(&(point.coords - at)), axis);
                }
                Motion::Slide { var, axis } => out.set_column(var, pose.rotation * axis.into_inner(), Vector3::zeros()),
                Motion::Planar { x, y, theta, .. } => {
                    out.set_column(x, Vector3::x(), Vector3::zeros());
                    out.set_column(y, Vector3::y(), Vector3::zeros());
                    let at = pose.translation.vector;
                    out.set_column(theta, Vector3::z().cross(&(point.coords - at)), Vector3::z());
                }
            }
            current = f.parent;
        }
    }

    /// Re-parents frame `child` onto `parent` (`None`: the world) keeping its world pose at
    /// `poses`, as at a mode switch (a grasp: the object rides on the gripper; an object put
    /// on a tray rides with it). Refused (false) if `parent` is `child` or one of its
    /// descendants, which would make a cycle, or if either index is out of range.
    pub fn attach(&mut self, child: usize, parent: Option<usize>, poses: &[Pose]) -> bool {
        if child >= self.frames.len() || parent.is_some_and(|p| p >= self.frames.len() || self.descends(p, child)) {
            return false;
        }
        let Some(world) = poses.get(child).copied() else { return false };
        let parent_pose = parent.and_then(|p| poses.get(p)).copied().unwrap_or_else(Pose::identity);
        if let Some(frame) = self.frames.get_mut(child) {
            // An attached body is rigid on its new parent: its motion (none for a body) is
            // folded into the origin.
            frame.origin = parent_pose.inverse() * world;
            frame.motion = Motion::Fixed;
            frame.parent = parent;
        }
        self.reorder();
        true
    }

    /// True if `frame` is `ancestor` or lies below it.
    pub fn descends(&self, frame: usize, ancestor: usize) -> bool {
        let mut current = Some(frame);
        let mut steps = 0;
        while let Some(index) = current {
            if index == ancestor {
                return true;
            }
            steps += 1;
            if steps > self.frames.len() {
                return false;
            }
            current = self.frames.get(index).and_then(|f| f.parent);
        }
        false
    }

    /// The nearest ancestor of `frame` (itself excluded) that carries a collision shape.
    pub fn shaped_ancestor(&self, frame: usize) -> Option<usize> {
        let mut current = self.frames.get(frame).and_then(|f| f.parent);
        let mut steps = 0;
        while let Some(index) = current {
            let f = self.frames.get(index)?;
            if !f.shapes.is_empty() {
                return Some(index);
            }
            steps += 1;
            if steps > self.frames.len() {
                return None;
            }
            current = f.parent;
        }
        None
    }

    /// The evaluation order: depth-first from the roots, children in index order.
    fn reorder(&mut self) {
        let mut children: Vec<Vec<usize>> = vec![Vec::new(); self.frames.len()];
        let mut roots = Vec::new();
        for (index, frame) in self.frames.iter().enumerate() {
            match frame.parent.and_then(|p| children.get_mut(p)) {
                Some(list) => list.push(index),
                None => roots.push(index),
            }
        }
        let mut order = Vec::with_capacity(self.frames.len());
        let mut stack: Vec<usize> = roots.into_iter().rev().collect();
        while let Some(index) = stack.pop() {
            order.push(index);
            if let Some(list) = children.get(index) {
                stack.extend(list.iter().rev());
            }
        }
        self.order = order;
    }
}

/// Adds a robot's base, links and grippers (in declaration order) and its variables.
fn add_robot(
    frames: &mut Vec<Frame>,
    variables: &mut Vec<Variable>,
    index: usize,
    robot: &Robot,
) -> Result<(), KinematicsError> {
    let base = frames.len();
    let base_name = format!("{}.base", robot.name);
    let [x, y, z] = robot.base.position;
    let yaw = robot.base.yaw_deg.to_radians();
    let (origin, motion) = match robot.base.kind {
        BaseKind::Planar => {
            let first = variables.len();
            for (suffix, start) in [("base_x", x), ("base_y", y), ("base_theta", yaw)] {
                variables.push(Variable { name: format!("{}.{suffix}", robot.name), frame: base, limits: None, start });
            }
            (Pose::identity(), Motion::Planar { x: first, y: first + 1, theta: first + 2, z })
        }
        BaseKind::Fixed => (frame(robot.base.position, [0.0, 0.0, robot.base.yaw_deg]), Motion::Fixed),
    };
    frames.push(Frame {
        name: base_name,
        kind: FrameKind::Base { robot: index },
        parent: None,
        origin,
        motion,
        shapes: robot.base.link.iter().cloned().collect(),
    });
    let link_of = |frames: &[Frame], name: &str| -> Option<usize> {
        if name == "base" {
            return Some(base);
        }
        frames
            .iter()
            .enumerate()
            .skip(base + 1)
            .find(|(_, f)| f.name == name && matches!(f.kind, FrameKind::Link { .. }))
            .map(|(i, _)| i)
    };
    for joint in &robot.joints {
        let parent = link_of(frames, &joint.parent).ok_or_else(|| KinematicsError::UnknownParent {
            robot: robot.name.clone(),
            joint: joint.name.clone(),
            parent: joint.parent.clone(),
        })?;
        let axis = || {
            Unit::try_new(Vector3::from(joint.axis), 1e-12)
                .ok_or_else(|| KinematicsError::ZeroAxis { robot: robot.name.clone(), joint: joint.name.clone() })
        };
        let this = frames.len();
        let mut variable = |limits: Option<(f64, f64)>| {
            let start = robot.start.iter().rev().find(|(name, _)| name == &joint.name).map_or(0.0, |(_, v)| *v);
            variables.push(Variable { name: format!("{}.{}", robot.name, joint.name), frame: this, limits, start });
            variables.len() - 1
        };
        let motion = match joint.kind {
            JointKind::Fixed => Motion::Fixed,
            JointKind::Revolute => Motion::Rotate { axis: axis()?, var: variable(joint.limits) },
            JointKind::Continuous => Motion::Rotate { axis: axis()?, var: variable(None) },
            JointKind::Prismatic => Motion::Slide { axis: axis()?, var: variable(joint.limits) },
        };
        frames.push(Frame {
            name: joint.name.clone(),
            kind: FrameKind::Link { robot: index },
            parent: Some(parent),
            origin: frame(joint.origin, joint.rpy_deg),
            motion,
            shapes: joint.link.iter().cloned().collect(),
        });
    }
    for gripper in &robot.grippers {
        let link = link_of(frames, &gripper.link).ok_or_else(|| KinematicsError::UnknownLink {
            robot: robot.name.clone(),
            gripper: gripper.name.clone(),
            link: gripper.link.clone(),
        })?;
        frames.push(Frame {
            name: gripper.name.clone(),
            kind: FrameKind::Gripper { robot: index },
            parent: Some(link),
            origin: frame(gripper.origin, gripper.rpy_deg),
            motion: Motion::Fixed,
            shapes: gripper.shape.iter().cloned().collect(),
        });
    }
    for (joint, _) in &robot.start {
        if !robot.joints.iter().any(|j| &j.name == joint) {
            return Err(KinematicsError::UnknownJoint { robot: robot.name.clone(), joint: joint.clone() });
        }
    }
    Ok(())
}
