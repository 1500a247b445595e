//! Diagnostic codes of the PDDL exporter (E052x).

use crate::diag::{Code, Severity};

/// Every code the PDDL exporter can report.
pub static ALL: &[&Code] = &[&PDDL_EXPORT_UNSUPPORTED];

pub static PDDL_EXPORT_UNSUPPORTED: Code = Code {
    code: "E0520",
    name: "pddl-export-unsupported",
    severity: Severity::Error,
    summary: "an action uses a construct that `irsc pddl export` cannot write as PDDL",
    why: "PDDL has no counterpart for numeric features such as `count(...)`, `distance(a, b)` or \
          `misplaced` in a precondition, nor for the `init`/`goal` qualifiers of rule conditions; \
          translating them approximately would change which plans exist, so the domain is not \
          exported",
    example: "action tidy(g: gripper)\n  pre count(o: item where holding(g, o)) >= 2\n  eff not busy(g)",
    fix:
        "action tidy(g: gripper, a: item, b: item)\n  pre holding(g, a) and holding(g, b) and a != b\n  eff not busy(g)",
};
