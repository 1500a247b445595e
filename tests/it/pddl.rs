//! Integration tests: pddl.
