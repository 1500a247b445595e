//! Diagnostic codes of the syntax stage (E00xx).

use crate::diag::Code;

/// Every code this stage can report.
pub static ALL: &[&Code] = &[];
