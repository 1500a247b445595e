//! Diagnostic codes of the driver (E04xx): file discovery and domain lookup.

use crate::diag::Code;

/// Every code this stage can report.
pub static ALL: &[&Code] = &[];
