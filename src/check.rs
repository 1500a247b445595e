//! `irsc check`: lowering errors plus the lints (warnings) over a lowered unit.
//!
//! Lints run even when lowering reported errors: each lint only looks at what resolved, so an
//! error elsewhere does not hide an unrelated warning.

pub mod lints;

use crate::diag::Diag;
use crate::lower::Unit;

/// Lowers a unit and runs every lint; returns the lowered unit and all diagnostics (errors and
/// warnings), sorted by file, position and code, without duplicates.
pub fn check_unit(unit: &Unit) -> (crate::lower::Lowered, Vec<Diag>) {
    let lowered = crate::lower::lower_unit(unit);
    let kg = crate::kg::build::unit(unit, &lowered);
    let diags = check_lowered(unit, &lowered, &kg);
    (lowered, diags)
}

/// The diagnostics of a unit already lowered, with its graph (see [`check_unit`]): the lowering
/// errors and every lint, sorted by file, position and code, without duplicates.
pub fn check_lowered(unit: &Unit, lowered: &crate::lower::Lowered, kg: &crate::kg::KnowledgeGraph) -> Vec<Diag> {
    let mut diags = lowered.diags.clone();
    let ctx = lints::LintCtx::new(unit, lowered, kg);
    lints::run(&ctx, &mut diags);
    crate::diag::sort_and_dedup(&mut diags);
    diags
}
