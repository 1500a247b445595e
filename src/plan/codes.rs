//! Error codes of planning (E07xx): internal plan failures (E0701–E0709), the reference effort
//! (E0711–E0719), grounding (E0721–E0729) and plan validation (E0731–E0739).
//!
//! These errors happen at run time, after checking. Plan and effort failures have no span because
//! a found plan has no source text; grounding errors point at the action's node that cannot be
//! grounded. `irsc explain` and docs/diagnostics.md document them like every other code.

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
    example: "problem p for serving\nobject mug: item\nbody of mug: cylinder(0.04, 0.1) at (0, 0, 0.8)",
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
    fix: "problem p for serving\nrobot pr2\n  base planar at (0, 0, 0)\n  gripper of pr2R on base at (0.5, 0, 1)",
};

pub static EFFORT_NO_BODY: Code = Code {
    code: "E0714",
    name: "effort-no-body",
    severity: Severity::Error,
    summary: "a plan step names an object that has no body in the scene",
    why: "The reference effort charges a step by the initial positions of the objects it names \
          (by its action's `effort` role); an object that no `body` item is declared `of` has no \
          position.",
    example: "problem p for serving\nobject mug: item\n# no `body of mug: ...` item",
    fix: "problem p for serving\nobject mug: item\nbody of mug: cylinder(0.04, 0.1) at (0, 0, 0.8)",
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

pub static GROUND_UNKNOWN_NAME: Code = Code {
    code: "E0721",
    name: "ground-unknown-name",
    severity: Severity::Error,
    summary: "an action names something that is no object of the member being planned",
    why: "Grounding replaces an action's variables by objects of the member and looks up every \
          named object. Lowering reports names that resolve to nothing (E0103), so checked input \
          does not reach this error; a domain built without lowering's checks can.",
    example: "# irsc plan domain.irsd problem.irsp\n# error[E0721]: unknown name `yard` in grounding",
    fix: "# declare the name as a `constant` of the domain, or use a parameter",
};

pub static GROUND_NUMERIC_COMPARISON: Code = Code {
    code: "E0722",
    name: "ground-numeric-comparison",
    severity: Severity::Error,
    summary: "an action's precondition or effect filter compares numbers, which the planner cannot ground",
    why: "The planner's states are sets of facts; `count`, `distance` and `misplaced` are \
          features of a member's initial scene for rules, not conditions on a state the search \
          can track, so an action that compares them cannot be planned with.",
    example: "domain d\ntype block\npredicate marked(b: block)\naction paint(b: block)\n  pre count(x: block where marked(x)) >= 2\n  eff marked(b)",
    fix: "domain d\ntype block\npredicate marked(b: block)\naction paint(b: block)\n  pre not marked(b)\n  eff marked(b)",
};

pub static GROUND_WILDCARD_ADD: Code = Code {
    code: "E0723",
    name: "ground-wildcard-add",
    severity: Severity::Error,
    summary: "an add effect has a `_` argument, which names no fact",
    why: "An add effect makes one fact true, so every argument must be an object. Lowering \
          reports this first (E0110), so checked input does not reach this error; a domain built \
          without lowering's checks can.",
    example: "action wild(b: block)\n  eff at(_, home)",
    fix: "action wild(b: block)\n  eff at(b, home)",
};

pub static GROUND_TOO_DEEP: Code = Code {
    code: "E0724",
    name: "ground-too-deep",
    severity: Severity::Error,
    summary: "an action's condition or effect is nested too deeply to ground",
    why: "The grounder walks conditions and effects recursively and bounds the depth so that no \
          input can overflow its stack. The parsers bound nesting below this limit, so text does \
          not reach it; a domain built in code can.",
    example: "# a precondition of more than 128 nested `not`s",
    fix: "# flatten the condition: `not not p` is `p`",
};

pub static GROUND_TOO_MANY_PARAMETERS: Code = Code {
    code: "E0725",
    name: "ground-too-many-parameters",
    severity: Severity::Error,
    summary: "an action has more parameters than the grounder binds",
    why: "The grounder binds an action's parameters one at a time, recursing once per parameter; \
          the recursion is bounded at 128 parameters so that no input can overflow its stack.",
    example: "action huge(p1: block, p2: block, ..., p129: block)",
    fix: "# split the action into actions with fewer parameters",
};

pub static GROUND_TOO_LARGE: Code = Code {
    code: "E0726",
    name: "ground-too-large",
    severity: Severity::Error,
    summary: "an action has more groundings than the grounder allows",
    why: "Grounding enumerates the bindings of an action's parameters, its quantified variables \
          and the `_` arguments of its atoms. Beyond 5,000,000 of them (ground actions, bindings \
          of one quantifier or matches of one atom) the task would not fit in memory, so \
          grounding stops with this error instead of a partial task.",
    example: "action spread(a: block, b: block, c: block, d: block)\n  eff marked(a)",
    fix: "action spread(a: block, b: block, c: block, d: block)\n  pre linked(a, b), linked(b, c), linked(c, d)\n  eff marked(a)",
};

/// Every code this stage can report.
pub static PLAN_NAME_AMBIGUOUS: Code = Code {
    code: "E0731",
    name: "plan-name-ambiguous",
    severity: Severity::Error,
    summary: "a plan step names an action or object that several declarations equal only ignoring case",
    why: "`irsc validate` matches a plan's names exactly first, and falls back to ignoring case only \
          when exactly one declaration matches that way (IPC plans are often lowercased). When the \
          task declares both `A` and `a` and the plan writes neither spelling, which one it means is \
          not decided, so the plan is not accepted (docs/reference/validation.md).",
    example: "# objects `Box` and `box`; the plan says:\n(pick BOX)",
    fix: "(pick Box)",
};

/// A plan file line that is not a step.
pub static PLAN_LINE_MALFORMED: Code = Code {
    code: "E0732",
    name: "plan-line-malformed",
    severity: Severity::Error,
    summary: "a line of a plan file is not a step `(action arg ...)`",
    why: "`irsc validate` reads plans in the IPC format VAL reads: one `(action arg ...)` a line, \
          `;` comments, an optional `N:` index and `[D]` duration. A line that is none of these \
          cannot be replayed, so the plan is rejected at that line (exit status 1) rather than \
          validated without it.",
    example: "(pick pr2R obj0)\npick pr2R obj1",
    fix: "(pick pr2R obj0)\n(pick pr2R obj1)",
};

pub static ALL: &[&Code] = &[
    &PLAN_DOES_NOT_REPLAY,
    &PLAN_DOES_NOT_VALIDATE,
    &EFFORT_NO_SCENE,
    &EFFORT_NO_ROBOT,
    &EFFORT_NO_GRIPPER,
    &EFFORT_NO_BODY,
    &EFFORT_MISSING_ARGUMENT,
    &GROUND_UNKNOWN_NAME,
    &GROUND_NUMERIC_COMPARISON,
    &GROUND_WILDCARD_ADD,
    &GROUND_TOO_DEEP,
    &GROUND_TOO_MANY_PARAMETERS,
    &GROUND_TOO_LARGE,
    &PLAN_NAME_AMBIGUOUS,
    &PLAN_LINE_MALFORMED,
];
