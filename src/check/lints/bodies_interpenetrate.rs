//! W0108 `bodies-interpenetrate`: two bodies of a member's start scene overlap.
//!
//! ## What it does
//! Reports every pair of bodies the collision model checks (an object and the furniture, two
//! objects) that penetrate deeper than 1 mm at the start. A body and its support touch and are
//! not checked. Every built member is checked; a pair of declarations is reported once.
//!
//! ## Why is this bad?
//! Two solid things cannot be in the same place: a motion planner starts in collision and fails
//! or pushes them apart, and the picture of the scene is wrong.
//!
//! ## Example
//! ```irs
//! body mug: box(0.1, 0.1, 0.1) at (0, 0, 0.7) on table
//! body cup: box(0.1, 0.1, 0.1) at (0.05, 0, 0.7) on table
//! ```
//!
//! ## Use instead
//! Move one of them, or make it smaller.

use std::collections::BTreeSet;

use crate::check::lints::start_scene::{self, length};
use crate::check::lints::LintCtx;
use crate::diag::{Code, Diag, Severity};
use crate::geom::frames::FrameKind;

pub static BODIES_INTERPENETRATE: Code = Code {
    code: "W0108",
    name: "bodies-interpenetrate",
    severity: Severity::Warning,
    summary: "two bodies of the start scene overlap",
    why: "two solid bodies cannot be in the same place; a motion planner would start in collision",
    example: "problem p for d\nbody table: box(1, 1, 0.1) at (0, 0, 0.6)\nbody mug: box(0.1, 0.1, 0.1) at (0, 0, 0.7) on table\nbody cup: box(0.1, 0.1, 0.1) at (0.05, 0, 0.7) on table",
    fix: "move one of them: `body cup: box(0.1, 0.1, 0.1) at (0.2, 0, 0.7) on table`",
};

/// Reports, once per pair of declarations, every two bodies that overlap at the start.
pub fn check(ctx: &LintCtx<'_>, diags: &mut Vec<Diag>) {
    let mut reported = BTreeSet::new();
    start_scene::each(ctx, |scene| {
        for d in &scene.colliding {
            let body = |collider: usize| {
                let frame = scene.collisions.colliders.get(collider)?.frame;
                let f = scene.frames.frames.get(frame)?;
                matches!(f.kind, FrameKind::Body { .. })
                    .then(|| scene.instance.bodies.iter().find(|b| b.name == f.name))?
            };
            let (Some(a), Some(b)) = (body(d.a), body(d.b)) else { continue };
            if !reported.insert((a.span.start, b.span.start)) {
                continue;
            }
            diags.push(
                Diag::new(
                    &BODIES_INTERPENETRATE,
                    scene.file,
                    a.span,
                    format!("bodies `{}` and `{}` overlap by {} at the start", a.name, b.name, length(-d.distance)),
                    "this body".to_string(),
                )
                .with_label(b.span, format!("overlaps `{}`", a.name))
                .with_help("move one of them, or make it smaller"),
            );
        }
    });
}

#[cfg(test)]
mod tests {
    use crate::check::lints::test_support::{check, codes};

    const DOMAIN: &str =
        "domain d\ntype item\ntype surface\nconstant table: surface\npredicate on(s: surface, o: item)\n";

    #[test]
    fn reports_overlapping_bodies_once() {
        let problem = "problem p for d\nparam n in 1..2\nobject mug: item\nobject cup: item\nbody of table: box(1, 1, 0.1) at (0, 0, 0.6)\nbody of mug: box(0.1, 0.1, 0.1) at (0, 0, 0.7) on table\nbody of cup: box(0.1, 0.1, 0.1) at (0.05, 0, 0.7) on table\n";
        let diags = check(&[("d.irsd", DOMAIN), ("p.irsp", problem)]);
        let found: Vec<_> = diags.iter().filter(|d| d.code.code == "W0108").collect();
        assert_eq!(found.len(), 1, "{diags:?}");
        assert_eq!(found[0].message, "bodies `mug` and `cup` overlap by 5.0 cm at the start");
    }

    #[test]
    fn bodies_apart_or_on_their_support_pass() {
        let problem = "problem p for d\nobject mug: item\nobject cup: item\nbody of table: box(1, 1, 0.1) at (0, 0, 0.6)\nbody of mug: box(0.1, 0.1, 0.1) at (0, 0, 0.7) on table\nbody of cup: box(0.1, 0.1, 0.1) at (0.2, 0, 0.7) on table\n";
        assert!(!codes(&check(&[("d.irsd", DOMAIN), ("p.irsp", problem)])).contains(&"W0108"));
    }
}
