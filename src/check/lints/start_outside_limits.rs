//! W0110 `start-outside-limits`: a robot's start configuration puts a joint outside its limits.
//!
//! ## What it does
//! Reports every `start` value of a joint with `limits` that lies outside them. Every built
//! member is checked; a robot's joint is reported once.
//!
//! ## Why is this bad?
//! The robot cannot be in that configuration: a trajectory optimiser starts infeasible, and
//! forward kinematics puts the gripper where the real robot never is.
//!
//! ## Example
//! ```irs
//! joint torso_lift: prismatic parent base limits (0, 0.31)
//! start torso_lift = 0.5
//! ```
//!
//! ## Use instead
//! A value within the limits (`start torso_lift = 0.3`), or the right limits.

use std::collections::BTreeSet;

use crate::check::lints::start_scene;
use crate::check::lints::LintCtx;
use crate::diag::{Code, Diag, Severity};

pub static START_OUTSIDE_LIMITS: Code = Code {
    code: "W0110",
    name: "start-outside-limits",
    severity: Severity::Warning,
    summary: "a robot starts with a joint outside its limits",
    why: "the robot cannot be in that configuration: a trajectory optimiser would start infeasible and the start poses would be ones the robot never reaches",
    example: "problem p for d\nrobot r\n  base fixed at (0, 0, 0)\n  joint lift: prismatic parent base limits (0, 0.31)\n  start lift = 0.5",
    fix: "start within the limits: `start lift = 0.3`",
};

/// Reports, once per robot and joint, every start value outside its joint's limits.
pub fn check(ctx: &LintCtx<'_>, diags: &mut Vec<Diag>) {
    let mut reported = BTreeSet::new();
    start_scene::each(ctx, |scene| {
        let start = scene.frames.start();
        for (variable, value) in scene.frames.variables.iter().zip(&start) {
            let Some((lo, hi)) = variable.limits else { continue };
            if (lo..=hi).contains(value) {
                continue;
            }
            let Some((robot_name, joint)) = variable.name.split_once('.') else { continue };
            let Some(robot) = scene.instance.robots.iter().find(|r| r.name == robot_name) else { continue };
            if !reported.insert((robot.span.start, variable.name.clone())) {
                continue;
            }
            diags.push(
                Diag::new(
                    &START_OUTSIDE_LIMITS,
                    scene.file,
                    robot.span,
                    format!("robot `{robot_name}` starts with `{joint}` = {value}, outside its limits [{lo}, {hi}]"),
                    "in this robot's `start`".to_string(),
                )
                .with_help(format!("start `{joint}` within [{lo}, {hi}], or correct its limits")),
            );
        }
    });
}

#[cfg(test)]
mod tests {
    use crate::check::lints::test_support::messages;

    const DOMAIN: &str = "domain d\ntype item\npredicate held(o: item)\n";

    fn found(start: &str) -> Vec<String> {
        let problem = format!("problem p for d\nrobot r\n  base fixed at (0, 0, 0)\n  joint lift: prismatic parent base limits (0, 0.31)\n  joint spin: continuous parent lift\n  start {start}\n");
        messages(&[("d.irsd", DOMAIN), ("p.irsp", &problem)], "W0110")
    }

    #[test]
    fn reports_a_start_outside_the_limits() {
        assert_eq!(found("lift = 0.5"), ["robot `r` starts with `lift` = 0.5, outside its limits [0, 0.31]"]);
    }

    #[test]
    fn starts_within_limits_or_unlimited_pass() {
        assert!(found("lift = 0.31, spin = 100").is_empty());
    }
}
