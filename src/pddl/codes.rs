//! Diagnostic codes of the PDDL reader (E05xx).

use crate::diag::{Code, Severity};

/// Every code the PDDL reader can report.
pub static ALL: &[&Code] = &[
    &PDDL_SYNTAX_ERROR,
    &PDDL_UNSUPPORTED_REQUIREMENT,
    &PDDL_UNSUPPORTED_CONSTRUCT,
    &PDDL_NESTING_TOO_DEEP,
    &PDDL_NUMERIC_FLUENT,
];

pub static PDDL_SYNTAX_ERROR: Code = Code {
    code: "E0501",
    name: "pddl-syntax-error",
    severity: Severity::Error,
    summary: "the PDDL text is not a well-formed domain or problem",
    why: "unbalanced parentheses, a missing `define` or a malformed section leave the reader unable \
          to tell what the file declares; the offending section is skipped",
    example: "(define (domain d)\n  (:predicates (p ?x))\n",
    fix: "(define (domain d)\n  (:predicates (p ?x)))\n",
};

pub static PDDL_UNSUPPORTED_REQUIREMENT: Code = Code {
    code: "E0502",
    name: "pddl-unsupported-requirement",
    severity: Severity::Error,
    summary: "a PDDL requirement outside the supported subset",
    why: "irs reads only :strips, :typing, :negative-preconditions, :equality, \
          :conditional-effects, :action-costs and the precondition flags :disjunctive-preconditions, \
          :existential-preconditions, :universal-preconditions, :quantified-preconditions and :adl; \
          other requirements (numeric fluents, durative actions, derived predicates) change the \
          semantics in ways the planner does not implement",
    example: "(define (domain d)\n  (:requirements :strips :durative-actions))\n",
    fix: "(define (domain d)\n  (:requirements :strips))\n",
};

pub static PDDL_UNSUPPORTED_CONSTRUCT: Code = Code {
    code: "E0503",
    name: "pddl-unsupported-construct",
    severity: Severity::Error,
    summary: "a PDDL section, keyword or expression the reader does not support",
    why: "the construct has no counterpart in the irs domain or problem language (for example \
          `either` in a parameter type, a derived predicate or a disjunctive goal), so the file \
          cannot be translated faithfully",
    example: "(define (domain d)\n  (:derived (p ?x) (q ?x)))\n",
    fix: "(define (domain d)\n  (:predicates (p ?x) (q ?x)))\n",
};

pub static PDDL_NESTING_TOO_DEEP: Code = Code {
    code: "E0504",
    name: "pddl-nesting-too-deep",
    severity: Severity::Error,
    summary: "parentheses nested more than 100 levels deep",
    why: "no real domain nests that deep; the limit keeps the reader's stack bounded on hostile input",
    example: "(define (domain d) (((((((( ... ))))))))\n",
    fix: "(define (domain d) (:predicates (p)))\n",
};

pub static PDDL_NUMERIC_FLUENT: Code = Code {
    code: "E0505",
    name: "pddl-numeric-fluent",
    severity: Severity::Error,
    summary: "a numeric expression beyond static action costs",
    why: "irs supports action costs as constants (`(increase (total-cost) 3)`) and as static \
          functions of the parameters (`(increase (total-cost) (distance ?a ?b))` with the values in \
          `:init`); numeric conditions, arithmetic and functions that actions change need numeric \
          planning, which irs does not do",
    example: "(:action move :parameters (?a ?b)\n  :effect (increase (total-cost) (+ (distance ?a ?b) 1)))\n",
    fix: "(:action move :parameters (?a ?b)\n  :effect (increase (total-cost) (distance ?a ?b)))\n",
};
