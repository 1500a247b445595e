//! W0111 `start-in-collision`: a robot's start configuration is in collision.
//!
//! ## What it does
//! Reports every pair the collision model checks that involves a robot (the robot and a body,
//! two robots, two of a robot's own shapes that are not adjacent) and penetrates deeper than
//! 1 mm at the start configuration. Every built member is checked; a pair of declarations is
//! reported once.
//!
//! ## Why is this bad?
//! The robot cannot start inside a table or inside itself: a motion planner begins infeasible,
//! and the start poses the effort is measured from are not ones the robot can take.
//!
//! ## Example
//! ```irs
//! body table: box(1, 1, 0.1) at (0, 0, 0.6)
//! robot r
//!   base planar at (0, 0, 0) link box(0.6, 0.6, 0.8) at (0, 0, 0.4)   # reaches into the table
//! ```
//!
//! ## Use instead
//! Move the robot's base, or change its start configuration.

use std::collections::BTreeSet;

use crate::check::lints::start_scene::{self, length};
use crate::check::lints::LintCtx;
use crate::diag::{Code, Diag, Severity};
use crate::geom::frames::FrameKind;

pub static START_IN_COLLISION: Code = Code {
    code: "W0111",
    name: "start-in-collision",
    severity: Severity::Warning,
    summary: "a robot's start configuration is in collision",
    why: "the robot cannot start inside a body or inside itself: a motion planner would begin infeasible, and the start poses would be ones the robot cannot take",
    example: "problem p for d\nbody table: box(1, 1, 0.1) at (0, 0, 0.6)\nrobot r\n  base planar at (0, 0, 0) link box(0.6, 0.6, 0.8) at (0, 0, 0.4)",
    fix: "move the base clear of the table: `base planar at (2, 0, 0) link box(0.6, 0.6, 0.8) at (0, 0, 0.4)`",
};

/// Reports, once per pair of frames, every robot pair in collision at the start.
pub fn check(ctx: &LintCtx<'_>, diags: &mut Vec<Diag>) {
    let mut reported = BTreeSet::new();
    start_scene::each(ctx, |scene| {
        let robot_of = |collider: usize| {
            let frame = scene.frames.frames.get(scene.collisions.colliders.get(collider)?.frame)?;
            match frame.kind {
                FrameKind::Base { robot } | FrameKind::Link { robot } | FrameKind::Gripper { robot } => {
                    scene.instance.robots.get(robot)
                }
                FrameKind::Body { .. } => None,
            }
        };
        for d in &scene.colliding {
            let (ra, rb) = (robot_of(d.a), robot_of(d.b));
            let Some(robot) = ra.or(rb) else { continue };
            let (a, b) = (scene.name(d.a).to_string(), scene.name(d.b).to_string());
            if !reported.insert((robot.span.start, a.clone(), b.clone())) {
                continue;
            }
            let mut diag = Diag::new(
                &START_IN_COLLISION,
                scene.file,
                robot.span,
                format!(
                    "robot `{}` starts in collision: `{a}` and `{b}` overlap by {}",
                    robot.name,
                    length(-d.distance)
                ),
                "at this robot's start configuration".to_string(),
            )
            .with_help("move the robot's base or change its `start` configuration");
            // The body it hits, when it is one.
            if let (Some(_), None) | (None, Some(_)) = (ra, rb) {
                let body = if ra.is_some() { &b } else { &a };
                if let Some(found) = scene.instance.bodies.iter().find(|x| &x.name == body) {
                    diag = diag.with_label(found.span, format!("`{body}` is here"));
                }
            }
            diags.push(diag);
        }
    });
}

#[cfg(test)]
mod tests {
    use crate::check::lints::test_support::messages;

    const DOMAIN: &str = "domain d\ntype item\npredicate held(o: item)\n";

    fn found(base: &str) -> Vec<String> {
        let problem = format!("problem p for d\nbody table: box(1, 1, 0.1) at (0, 0, 0.6)\nrobot r\n  base planar at {base} link box(0.6, 0.6, 0.8) at (0, 0, 0.4)\n  joint arm: revolute parent base at (0, 0, 1) axis (0, 1, 0) link capsule(0.05, 0.2) at (0, 0, -0.1)\n");
        messages(&[("d.irsd", DOMAIN), ("p.irsp", &problem)], "W0111")
    }

    #[test]
    fn reports_a_robot_inside_a_table() {
        // The base box (0..0.8 high) stands in the table (0.55..0.65), the nearest way out is
        // 25 cm down; the arm's capsule hangs 5 cm into the base, but the two are adjacent.
        assert_eq!(found("(0, 0, 0)"), ["robot `r` starts in collision: `table` and `r.base` overlap by 25.0 cm"]);
    }

    #[test]
    fn a_robot_clear_of_everything_passes() {
        assert!(found("(2, 0, 0)").is_empty());
    }
}
