//! Task-level planning: grounding, search and plan validation (work in progress for the planning issue).

pub mod chain;
pub mod codes;
pub mod effort;
pub mod ground;
pub mod member;
pub mod report;
pub mod search;
pub mod validate;
