//! Integration tests: decide.
