//! The lint registry: one file per lint under `lints/`.
//!
//! Every lint is a function `check(ctx, diags)` over a [`LintCtx`] (the unit's ASTs and what
//! lowering resolved) next to its registered [`Code`] and its pass/fail tests.

pub mod action_never_fires;
pub mod rule_never_matches;
pub mod subsumed_rule;
pub mod unreachable_goal;
pub mod unused_predicate;
pub mod unused_type;

use crate::diag::{Code, Diag};
use crate::lower::{Lowered, Unit};

/// Every lint code.
pub static ALL: &[&Code] = &[
    &unused_predicate::UNUSED_PREDICATE,
    &unused_type::UNUSED_TYPE,
    &action_never_fires::ACTION_NEVER_FIRES,
    &subsumed_rule::SUBSUMED_RULE,
    &rule_never_matches::RULE_NEVER_MATCHES,
    &unreachable_goal::UNREACHABLE_GOAL,
];

/// What a lint sees: the unit as parsed and the unit as lowered.
pub struct LintCtx<'a> {
    pub unit: &'a Unit,
    pub lowered: &'a Lowered,
}

/// Runs every lint, appending its warnings.
pub fn run(ctx: &LintCtx<'_>, diags: &mut Vec<Diag>) {
    unused_predicate::check(ctx, diags);
    unused_type::check(ctx, diags);
    action_never_fires::check(ctx, diags);
    subsumed_rule::check(ctx, diags);
    rule_never_matches::check(ctx, diags);
    unreachable_goal::check(ctx, diags);
}

#[cfg(test)]
pub(crate) mod test_support {
    //! Building units from source text once the parser is available.

    use crate::lower::Unit;
    use crate::source::SourceFile;

    /// Parses `(path, text)` pairs into a unit (by extension) and runs `check_unit`.
    pub fn check(files: &[(&str, &str)]) -> Vec<crate::diag::Diag> {
        let mut unit = Unit::default();
        for (path, text) in files {
            let file = SourceFile::new(*path, *text);
            match crate::source::FileKind::from_path(path) {
                Some(crate::source::FileKind::Domain) => {
                    if let Some(ast) = crate::syntax::parse_domain(&file).ast {
                        unit.domain = Some((file, ast));
                    }
                }
                Some(crate::source::FileKind::Problem) => {
                    if let Some(ast) = crate::syntax::parse_problem(&file).ast {
                        unit.problems.push((file, ast));
                    }
                }
                Some(crate::source::FileKind::Rules) => {
                    if let Some(ast) = crate::syntax::parse_rules(&file).ast {
                        unit.rules.push((file, ast));
                    }
                }
                None => {}
            }
        }
        crate::check::check_unit(&unit).1
    }

    /// The codes of the diagnostics, in order.
    pub fn codes(diags: &[crate::diag::Diag]) -> Vec<&'static str> {
        diags.iter().map(|d| d.code.code).collect()
    }
}
