//! Error codes of Logic-Geometric Programming (E12xx): a plan whose skeleton cannot be built.
//! They have no span: the plan is built by the planner, not parsed.

use crate::diag::{Code, Severity};

pub static UNKNOWN_ACTION: Code = Code {
    code: "E1201",
    name: "lgp-unknown-action",
    severity: Severity::Error,
    summary: "a plan step names an action, or binds a motion argument, the domain does not have",
    why: "A skeleton reads each step's motion constraints from its action in the domain; a step \
          of another domain, or one with fewer arguments than its action's parameters, has none.",
    example: "# lgp::skeleton(&domain, &member, &[Step { action: \"teleport\".into(), args: vec![] }])",
    fix: "# plan the member with the same domain, then build its skeleton",
};

pub static NO_FRAME: Code = Code {
    code: "E1202",
    name: "lgp-no-frame",
    severity: Severity::Error,
    summary: "a motion constraint names an object that has no body or gripper in the scene",
    why: "Every argument of a motion constraint becomes a frame of the member's frame tree; an \
          object declared without a `body of` line (or a gripper without one) has no pose.",
    example:
        "object cup: item          # no `body of cup: ...` line\naction pick(g: gripper, o: item)\n  motion grasp(g, o)",
    fix: "object cup: item\nbody of cup: box(0.08, 0.08, 0.15) at (2.65, 0.4, 0.725) on kitchen_counter",
};

pub static UNSUPPORTED: Code = Code {
    code: "E1203",
    name: "lgp-unsupported-constraint",
    severity: Severity::Error,
    summary: "a motion constraint has no keyframe terms yet",
    why: "`hand-over(g, h, o)` needs both robots' grippers on the object at one switch, which the \
          skeleton does not model yet (docs/dev/lgp.md, \"Not covered\"); the bundled handover \
          task hands over through the helper's table with grasp, release and rest-on instead.",
    example: "action give(g: gripper, h: gripper, o: item)\n  motion hand-over(g, h, o)",
    fix: "action put(g: gripper, o: item, z: zone)\n  motion release(g, o), rest-on(o, z)",
};

/// Every code this stage can report.
pub static ALL: &[&Code] = &[&UNKNOWN_ACTION, &NO_FRAME, &UNSUPPORTED];
