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
    let mut diags = lowered.diags.clone();
    let ctx = lints::LintCtx::new(unit, &lowered);
    lints::run(&ctx, &mut diags);
    // A first sort on a borrowed key: `sort_and_dedup` builds an owned key per comparison, and
    // on sorted input its stable sort makes only a linear number of comparisons.
    diags.sort_by(|a, b| {
        (a.file.path.as_str(), a.primary.span.start, a.primary.span.end, a.code.code).cmp(&(
            b.file.path.as_str(),
            b.primary.span.start,
            b.primary.span.end,
            b.code.code,
        ))
    });
    crate::diag::sort_and_dedup(&mut diags);
    (lowered, diags)
}
