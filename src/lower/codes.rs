//! Diagnostic codes of name and type resolution (E01xx domain, E02xx rules, E03xx problems).

use crate::diag::Code;

/// Every code this stage can report.
pub static ALL: &[&Code] = &[];
