//! W0109 `not-resting-on-support`: a body is not on the support its `on` clause names.
//!
//! ## What it does
//! Reports a body declared `on` another whose bottom is more than 1 mm above or below the
//! support's top, or whose centre is not over the support, at the start. Every built member is
//! checked; a declaration is reported once.
//!
//! ## Why is this bad?
//! `on` says where the body stands (the initial facts the bundled problems state are the same
//! relation); a body that floats, sinks in or stands beside its support makes the scene a
//! motion planner starts from disagree with the facts the task planner starts from.
//!
//! ## Example
//! ```irs
//! body table: box(1, 1, 0.1) at (0, 0, 0.6)
//! body mug: box(0.1, 0.1, 0.1) at (0, 0, 0.75) on table   # floats 5 cm above the top
//! ```
//!
//! ## Use instead
//! Put the centre half the body's height above the support's top: `at (0, 0, 0.7)`.

use std::collections::BTreeSet;

use parry3d_f64::bounding_volume::Aabb;

use crate::check::lints::start_scene::{self, length, StartScene};
use crate::check::lints::LintCtx;
use crate::diag::{Code, Diag, Severity};

pub static NOT_RESTING_ON_SUPPORT: Code = Code {
    code: "W0109",
    name: "not-resting-on-support",
    severity: Severity::Warning,
    summary: "a body is not resting on the body its `on` clause names",
    why: "`on` says where the body stands, as the initial facts do; a body that floats above, sinks into or stands beside its support gives the motion planner a scene that disagrees with the facts",
    example: "problem p for d\nbody table: box(1, 1, 0.1) at (0, 0, 0.6)\nbody mug: box(0.1, 0.1, 0.1) at (0, 0, 0.75) on table",
    fix: "put its centre half its height above the support's top: `body mug: box(0.1, 0.1, 0.1) at (0, 0, 0.7) on table`",
};

/// How far (metres) a bottom may be from its support's top and still rest on it.
const TOLERANCE: f64 = 1e-3;

/// The world bounding box of a body's shape at the start.
fn aabb(scene: &StartScene<'_>, name: &str) -> Option<Aabb> {
    let frame = scene.frames.frame_index(name)?;
    let collider = scene.collisions.colliders.iter().position(|c| c.frame == frame)?;
    let shape = &scene.collisions.colliders.get(collider)?.shape;
    Some(shape.compute_aabb(&scene.collisions.pose(&scene.poses, collider)))
}

/// Reports, once per declaration, every body not resting on its support at the start.
pub fn check(ctx: &LintCtx<'_>, diags: &mut Vec<Diag>) {
    let mut reported = BTreeSet::new();
    start_scene::each(ctx, |scene| {
        for body in &scene.instance.bodies {
            let Some(support) = &body.on else { continue };
            let (Some(own), Some(under)) = (aabb(scene, &body.name), aabb(scene, support)) else { continue };
            let gap = own.mins.z - under.maxs.z;
            let centre = own.center();
            let over =
                (under.mins.x..=under.maxs.x).contains(&centre.x) && (under.mins.y..=under.maxs.y).contains(&centre.y);
            let how = if !over {
                format!("its centre is not over `{support}`")
            } else if gap > TOLERANCE {
                format!("it floats {} above the top of `{support}`", length(gap))
            } else if gap < -TOLERANCE {
                format!("it sinks {} into `{support}`", length(-gap))
            } else {
                continue;
            };
            if !reported.insert(body.span.start) {
                continue;
            }
            let help = if over {
                format!(
                    "put its centre at z = {:.4}, half its height above the top",
                    under.maxs.z + (own.maxs.z - own.mins.z) / 2.0
                )
            } else {
                format!("move it over `{support}`, or name the body it stands on")
            };
            diags.push(
                Diag::new(
                    &NOT_RESTING_ON_SUPPORT,
                    scene.file,
                    body.span,
                    format!("body `{}` is declared on `{support}`, but {how}", body.name),
                    "this body".to_string(),
                )
                .with_help(help),
            );
        }
    });
}

#[cfg(test)]
mod tests {
    use crate::check::lints::test_support::{check, codes, messages};

    const DOMAIN: &str =
        "domain d\ntype item\ntype surface\nconstant table: surface\npredicate on(s: surface, o: item)\n";

    fn found(body: &str) -> Vec<String> {
        let problem =
            format!("problem p for d\nobject mug: item\nbody of table: box(1, 1, 0.1) at (0, 0, 0.6)\n{body}\n");
        messages(&[("d.irsd", DOMAIN), ("p.irsp", &problem)], "W0109")
    }

    #[test]
    fn reports_floating_sunken_and_misplaced_bodies() {
        assert_eq!(
            found("body of mug: box(0.1, 0.1, 0.1) at (0, 0, 0.75) on table"),
            ["body `mug` is declared on `table`, but it floats 5.0 cm above the top of `table`"]
        );
        assert_eq!(
            found("body of mug: box(0.1, 0.1, 0.1) at (0, 0, 0.68) on table"),
            ["body `mug` is declared on `table`, but it sinks 2.0 cm into `table`"]
        );
        assert_eq!(
            found("body of mug: box(0.1, 0.1, 0.1) at (2, 0, 0.7) on table"),
            ["body `mug` is declared on `table`, but its centre is not over `table`"]
        );
    }

    #[test]
    fn a_body_on_its_support_passes() {
        assert!(found("body of mug: box(0.1, 0.1, 0.1) at (0.3, -0.2, 0.7) on table").is_empty());
        let problem = "problem p for d\nbody of table: box(1, 1, 0.1) at (0, 0, 0.6)\nbody ball: sphere(0.05) at (0, 0, 0.7) on table\n";
        assert!(!codes(&check(&[("d.irsd", DOMAIN), ("p.irsp", problem)])).contains(&"W0109"));
    }
}
