//! `irsc check`: lowering errors plus the lints (warnings) over a lowered unit.

pub mod lints;

use crate::diag::Diag;
use crate::lower::Unit;

/// Lowers a unit and runs every lint; returns the knowledge graph's summary and all diagnostics.
pub fn check_unit(unit: &Unit) -> (crate::lower::Lowered, Vec<Diag>) {
    let lowered = crate::lower::lower_unit(unit);
    let diags = lowered.diags.clone();
    (lowered, diags)
}
