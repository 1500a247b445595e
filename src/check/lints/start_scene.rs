//! The start scene the geometry lints read: every built member's frame tree and collision model
//! at its start configuration, with the pairs closer than a margin (support for W0108–W0111).

use std::sync::Arc;

use crate::check::lints::LintCtx;
use crate::geom::collision::{BroadPhase, Collisions, Distance};
use crate::geom::frames::Frames;
use crate::geom::kinematics::Pose;
use crate::model::Instance;
use crate::source::SourceFile;

/// Penetrations shallower than this (metres) are contact, not collision: the bundled scenes
/// stack boxes face on face, which parry may measure a rounding error deep.
pub const PENETRATION: f64 = 1e-3;

/// One member's start scene.
pub struct StartScene<'a> {
    pub file: &'a Arc<SourceFile>,
    pub instance: &'a Instance,
    pub frames: Frames,
    pub collisions: Collisions,
    pub poses: Vec<Pose>,
    /// The checked pairs that penetrate deeper than [`PENETRATION`].
    pub colliding: Vec<Distance>,
}

impl StartScene<'_> {
    /// The name of a collider's frame.
    pub fn name(&self, collider: usize) -> &str {
        self.collisions
            .colliders
            .get(collider)
            .and_then(|c| self.frames.frames.get(c.frame))
            .map_or("?", |f| f.name.as_str())
    }
}

/// Calls `f` with the start scene of every built member that has one (a frame tree that builds
/// and at least one body or robot).
pub fn each(ctx: &LintCtx<'_>, mut f: impl FnMut(&StartScene<'_>)) {
    let mut broad = BroadPhase::default();
    for problem in &ctx.lowered.problems {
        for instance in problem.built.values() {
            if instance.bodies.is_empty() && instance.robots.is_empty() {
                continue;
            }
            // A chain that does not build has its own lowering error already.
            let Ok(frames) = Frames::new(instance) else { continue };
            let collisions = Collisions::new(&frames);
            let mut poses = frames.pose_buffer();
            frames.forward(&frames.start(), &mut poses);
            let mut colliding = Vec::new();
            // The broad phase's margin is never negative (it grows the boxes); the depth filter
            // comes after.
            collisions.near(&poses, 0.0, &mut broad, &mut colliding);
            colliding.retain(|d| d.distance < -PENETRATION);
            f(&StartScene { file: &problem.file, instance, frames, collisions, poses, colliding });
        }
    }
}

/// A length for messages: centimetres below a metre.
pub fn length(metres: f64) -> String {
    if metres.abs() < 1.0 {
        format!("{:.1} cm", metres * 100.0)
    } else {
        format!("{metres:.2} m")
    }
}
