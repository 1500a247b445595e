//! Error codes of planning (E07xx): internal plan failures (E0701–E0709) and the reference effort
//! (E0711–E0719).
//!
//! These errors happen at run time, after checking, on a plan the search found; they have no span
//! because a found plan has no source text. `irsc explain` and docs/diagnostics.md document them
//! like every other code.

use crate::diag::{Code, Severity};

pub static PLAN_DOES_NOT_REPLAY: Code = Code {
    code: "E0701",
    name: "plan-does-not-replay",
    severity: Severity::Error,
    summary: "a plan the search found for a sub-goal does not replay on the ground task",
    why: "Each sub-goal's plan is replayed from the state the previous sub-goals left, to compute \
          the next sub-goal's start. A plan the search found that does not replay is a bug in the \
          grounder or the search, never a property of the input, so irs stops instead of printing \
          a plan it cannot trust.",
    example: "# irsc plan domain.irsd problem.irsp\n# error: internal error[E0701]: the plan found for the sub-goal `...` does not replay: ...",
    fix: "# report the bug with the domain and problem files that produced it",
};

pub static PLAN_DOES_NOT_VALIDATE: Code = Code {
    code: "E0702",
    name: "plan-does-not-validate",
    severity: Severity::Error,
    summary: "a plan the search found is rejected by the independent validator",
    why: "Every printed plan is replayed by a validator that reads the lifted domain, independently \
          of the grounder and the search. A plan it rejects means the two disagree about the \
          domain's semantics: a bug in irs, so the plan is not printed.",
    example: "# irsc plan domain.irsd problem.irsp\n# error: internal error[E0702]: the plan found does not validate: step 3 `(place pr2R obj0 tray)`: ...",
    fix: "# report the bug with the domain and problem files that produced it",
};

pub static EFFORT_NO_SCENE: Code = Code {
    code: "E0711",
    name: "effort-no-scene",
    severity: Severity::Error,
    summary: "the problem has no scene, so a plan has no reference effort",
    why: "The reference effort measures distances between the bodies and grippers of the member's \
          initial scene (docs/reference/effort.md). A problem without `body` and `robot` items, \
          which every PDDL problem is, has nothing to measure; `irsc plan` then prints no effort \
          line and reports the effort as `null`.",
    example: "problem p for serving\nobject mug: item\ninit on(kitchen_counter, mug)\ngoal on(dining_table, mug)",
    fix: "# add the scene: the `body` items of the objects and a `robot` item",
};

pub static EFFORT_NO_ROBOT: Code = Code {
    code: "E0712",
    name: "effort-no-robot",
    severity: Severity::Error,
    summary: "the scene has bodies but no robot, so a plan has no reference effort",
    why: "The gripper travel of the reference effort starts at the first robot's first gripper; \
          without a robot there is no start to measure from.",
    example: "problem p for serving\nobject mug: item\nbody mug: cylinder(0.04, 0.1) at (0, 0, 0.8)",
    fix: "# declare the robot: `robot pr2` with its `base`, `joint`, `gripper` and `start` lines",
};

pub static EFFORT_NO_GRIPPER: Code = Code {
    code: "E0713",
    name: "effort-no-gripper",
    severity: Severity::Error,
    summary: "the first robot has no gripper, so a plan has no reference effort",
    why: "The gripper travel of the reference effort starts at the first robot's first gripper at \
          its start configuration; a robot without a `gripper` line gives no start.",
    example: "problem p for serving\nrobot pr2\n  base planar at (0, 0, 0)",
    fix: "problem p for serving\nrobot pr2\n  base planar at (0, 0, 0)\n  gripper pr2R on base at (0.5, 0, 1)",
};

pub static EFFORT_NO_BODY: Code = Code {
    code: "E0714",
    name: "effort-no-body",
    severity: Severity::Error,
    summary: "a plan step names an object that has no body in the scene",
    why: "The reference effort charges a step by the initial positions of the objects it names \
          (by its action's `effort` role); an object without a `body` item has no position.",
    example: "problem p for serving\nobject mug: item\n# no `body mug: ...` item",
    fix: "problem p for serving\nobject mug: item\nbody mug: cylinder(0.04, 0.1) at (0, 0, 0.8)",
};

pub static EFFORT_MISSING_ARGUMENT: Code = Code {
    code: "E0715",
    name: "effort-missing-argument",
    severity: Severity::Error,
    summary: "a plan step has fewer arguments than its action's effort role reads",
    why: "Each effort role reads fixed argument positions (a `place` the object at 2 and the target \
          at 3, docs/reference/effort.md); an action with fewer parameters cannot be charged by \
          that role.",
    example: "domain d\ntype gripper\ntype item\naction place(g: gripper, o: item)\n  effort place",
    fix:
        "domain d\ntype gripper\ntype item\ntype surface\naction place(g: gripper, o: item, s: surface)\n  effort place",
};

/// Every code this stage can report.
pub static ALL: &[&Code] = &[
    &PLAN_DOES_NOT_REPLAY,
    &PLAN_DOES_NOT_VALIDATE,
    &EFFORT_NO_SCENE,
    &EFFORT_NO_ROBOT,
    &EFFORT_NO_GRIPPER,
    &EFFORT_NO_BODY,
    &EFFORT_MISSING_ARGUMENT,
];
