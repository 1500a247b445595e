//! The lint registry: one file per lint under `lints/`.

use crate::diag::Code;

/// Every lint code.
pub static ALL: &[&Code] = &[];
