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
    summary: "a motion constraint has no keyframe terms in its step",
    why: "A `release(g, o)` lets go of the object, and only a `rest-on(o, s)` in the same step \
          says where it stays from then on; without one its pose after the switch is not defined.",
    example: "action drop(g: gripper, o: item)\n  motion release(g, o)",
    fix: "action put(g: gripper, o: item, s: surface)\n  motion release(g, o), rest-on(o, s)",
};

pub static NOT_HELD: Code = Code {
    code: "E1204",
    name: "lgp-not-held",
    severity: Severity::Error,
    summary: "a release or hand-over lets go of an object its gripper does not hold at that step",
    why: "The object's pose at a `release(g, o)` or `hand-over(g, h, o)` is the grasp it rides on \
          `g` at, chosen where `g` took it (a `grasp` or an earlier hand-over to `g`); a plan whose \
          domain lets `g` let go of an object it never took has no such pose.",
    example: "action give(g: gripper, h: gripper, o: item)\n  pre not holding(g, o)\n  motion hand-over(g, h, o)",
    fix: "action give(g: gripper, h: gripper, o: item)\n  pre holding(g, o)\n  eff not holding(g, o), holding(h, o)\n  motion hand-over(g, h, o)",
};

/// Every code this stage can report.
pub static ALL: &[&Code] = &[&UNKNOWN_ACTION, &NO_FRAME, &UNSUPPORTED, &NOT_HELD];
