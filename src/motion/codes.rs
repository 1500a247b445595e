//! Error codes of motion optimisation (E11xx): a trajectory problem that cannot be built as a
//! library caller asked. They have no span: problems are built in code, not parsed.

use crate::diag::{Code, Severity};

pub static UNKNOWN_FRAME: Code = Code {
    code: "E1101",
    name: "motion-unknown-frame",
    severity: Severity::Error,
    summary: "a motion term or switch names a frame the scene does not have",
    why: "Features are evaluated on the member's frame tree (bodies, `ROBOT.base`, the joints' \
          links and the grippers); a name that is none of them has no pose.",
    example: "# Problem::frame(\"gripper\") on the serving scene, whose gripper is `pr2R`",
    fix: "# use a name `irsc scene` lists, e.g. Problem::frame(\"pr2R\")",
};

pub static UNKNOWN_VARIABLE: Code = Code {
    code: "E1102",
    name: "motion-unknown-variable",
    severity: Severity::Error,
    summary: "the active variables name a configuration variable the scene does not have",
    why: "Only the scene's configuration variables (`ROBOT.JOINT`, `ROBOT.base_x`, `ROBOT.base_y`, \
          `ROBOT.base_theta`) can be optimised; a fixed joint or a misspelt name has no column.",
    example: "# Problem::activate(&[\"pr2.shoulder\"])",
    fix: "# Problem::activate(&[\"pr2.r_shoulder_pan\"])",
};

pub static SLICE_OUT_OF_RANGE: Code = Code {
    code: "E1103",
    name: "motion-slice-out-of-range",
    severity: Severity::Error,
    summary: "a motion term or switch covers slices the problem does not have",
    why: "A problem of T slices has slices 0 to T − 1; a term starting after the last slice, or \
          ending before it starts, would constrain nothing, which is always a mistake.",
    example: "# Term::new(\"grasp\", feature, Kind::Equal).at(2) on a problem of 2 slices",
    fix: "# Term::new(\"grasp\", feature, Kind::Equal).at(1)",
};

pub static TARGET_LENGTH: Code = Code {
    code: "E1104",
    name: "motion-target-length",
    severity: Severity::Error,
    summary: "a motion term's target has a different number of values than its feature",
    why: "The target is subtracted from the feature's value component by component, so it has \
          one value per component (3 for a position, 4 for a quaternion) or none (all zero).",
    example: "# Term::new(\"reach\", Feature::Position { .. }, Kind::Equal).target(&[1.0, 2.0])",
    fix: "# Term::new(\"reach\", Feature::Position { .. }, Kind::Equal).target(&[1.0, 2.0, 0.8])",
};

pub static NO_SHAPE: Code = Code {
    code: "E1105",
    name: "motion-no-shape",
    severity: Severity::Error,
    summary: "a distance term names a frame without a collision shape",
    why: "A signed distance is measured between two collision shapes; a frame without one (a bare \
          joint link, a marker) has nothing to measure.",
    example: "# Problem::collider(\"r_wrist_roll\")",
    fix: "# Problem::collider(\"pr2R\"), the gripper's box",
};

pub static BAD_ORDER: Code = Code {
    code: "E1106",
    name: "motion-bad-order",
    severity: Severity::Error,
    summary: "a motion term has an order other than 0, 1 or 2",
    why: "A term's order says which finite difference of its feature it constrains: 0 the value, \
          1 the velocity, 2 the acceleration; higher orders are not supported.",
    example: "# Term::new(\"jerk\", Feature::Joints, Kind::Squares).order(3)",
    fix: "# Term::new(\"smooth\", Feature::Joints, Kind::Squares).order(2)",
};

pub static NOT_FINITE: Code = Code {
    code: "E1107",
    name: "motion-not-finite",
    severity: Severity::Error,
    summary: "a motion term's scale or target is not a finite number",
    why: "An infinite or NaN scale or target makes every value of the term NaN or infinite, so \
          the optimiser could not compare two trajectories.",
    example: "# Term::new(\"reach\", feature, Kind::Equal).scale(f64::INFINITY)",
    fix: "# Term::new(\"reach\", feature, Kind::Equal).scale(1e2)",
};

pub static CYCLIC_SWITCH: Code = Code {
    code: "E1108",
    name: "motion-cyclic-switch",
    severity: Severity::Error,
    summary: "a mode switch would attach a frame to itself or to one of its descendants",
    why: "A switch makes the child ride on the parent; if the parent already rides on the child \
          (a gripper attached to the object it holds) the frame tree would have a cycle.",
    example: "# Problem::switch(1, \"pr2.base\", \"pr2R\", pose)",
    fix: "# Problem::switch(1, \"obj0\", \"pr2R\", pose)",
};

pub static BAD_SPEC: Code = Code {
    code: "E1109",
    name: "motion-bad-spec",
    severity: Severity::Error,
    summary: "a JSON problem description is not valid JSON or not of the described shape",
    why: "A problem description (docs/dev/motion.md, \"Problem descriptions\") has `slices`, `tau` \
          and `terms`, each term a `name`, a `feature` with its `type` and a `kind` (`sos`, `eq` \
          or `ineq`); an unknown field is refused rather than ignored, since a misspelt `scale` \
          would silently be 1.",
    example: "{ \"slices\": 1, \"tau\": 1, \"terms\": [{ \"name\": \"r\", \"feature\": { \"type\": \"joints\" }, \"kind\": \"sos\", \"scael\": 2 }] }",
    fix: "{ \"slices\": 1, \"tau\": 1, \"terms\": [{ \"name\": \"r\", \"feature\": { \"type\": \"joints\" }, \"kind\": \"sos\", \"scale\": 2 }] }",
};

/// Every code this stage can report.
pub static ALL: &[&Code] = &[
    &UNKNOWN_FRAME,
    &UNKNOWN_VARIABLE,
    &SLICE_OUT_OF_RANGE,
    &TARGET_LENGTH,
    &NO_SHAPE,
    &BAD_ORDER,
    &NOT_FINITE,
    &CYCLIC_SWITCH,
    &BAD_SPEC,
];
