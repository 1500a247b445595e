//! The one integration-test binary: every stage's tests are modules of it.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::indexing_slicing,
    reason = "a failing test should fail loudly at the spot"
)]

mod check;
mod cli;
mod cli_contract;
mod common;
mod cpg;
mod cpg_export;
mod decide;
mod docs;
mod effort;
mod export;
mod fmt;
mod geom;
mod hostile;
mod kg;
mod layers;
mod learn;
mod learn_carl;
mod learn_ors;
mod lgp;
mod lmcut;
mod motion;
mod outputs;
mod parse;
mod pddl;
mod pddl_lex;
mod pddl_roundtrip;
mod picture;
mod plan;
mod plan_cli;
mod plan_motion;
mod plan_props;
mod props;
mod validate;
