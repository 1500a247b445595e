//! The one integration-test binary: every stage's tests are modules of it.

mod check;
mod cli;
mod fmt;
mod parse;
mod props;
