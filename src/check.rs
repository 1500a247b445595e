//! `irsc check`: lowering errors, the errors of the members it checks, and the lints (warnings)
//! over a lowered unit.
//!
//! Lowering builds no member; checking must, so it builds the first [`MEMBER_LIMIT`] members of
//! each family (every member of a smaller family), reports their errors, checks the rule files
//! against their objects and runs the lints on them. A larger family's other members are not
//! checked, and [`FamilyCheck`] says so (`irsc check` prints a note).
//!
//! Lints run even when lowering reported errors: each lint only looks at what resolved, so an
//! error elsewhere does not hide an unrelated warning.

pub mod lints;

use crate::diag::Diag;
use crate::kg::KnowledgeGraph;
use crate::lower::{Lowered, Unit};

/// How many members of each family `check` builds and checks: the first ones, in family order.
/// The bundled families have at most a few hundred members.
pub const MEMBER_LIMIT: usize = 10_000;

/// How much of one family was checked.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FamilyCheck {
    /// The problem's name.
    pub problem: String,
    /// The family's number of members.
    pub members: usize,
    /// How many of them, the first ones, were built and checked (at most [`MEMBER_LIMIT`]).
    pub checked: usize,
}

impl FamilyCheck {
    /// True when members beyond [`MEMBER_LIMIT`] were not checked.
    pub fn is_partial(&self) -> bool {
        self.checked < self.members
    }
}

/// A checked unit: what lowering produced (with the checked members built), its graph, every
/// diagnostic, and how much of each family was checked.
#[derive(Debug)]
pub struct Checked {
    pub lowered: Lowered,
    pub kg: KnowledgeGraph,
    /// Errors and warnings, sorted by file, position and code, without duplicates.
    pub diags: Vec<Diag>,
    /// One entry per problem, in unit order.
    pub families: Vec<FamilyCheck>,
}

/// Lowers a unit and runs every lint; returns the lowered unit and all diagnostics (errors and
/// warnings), sorted by file, position and code, without duplicates.
pub fn check_unit(unit: &Unit) -> (Lowered, Vec<Diag>) {
    let checked = check(unit);
    (checked.lowered, checked.diags)
}

/// Lowers a unit, builds and checks the first [`MEMBER_LIMIT`] members of each family, builds
/// the unit's graph and runs every lint.
pub fn check(unit: &Unit) -> Checked {
    check_with_lint_budget(unit, lints::budget::LINT_BUDGET_STEPS)
}

/// [`check`] with the lints' budget of evaluation steps given (W0107 reports a lint it stopped).
pub fn check_with_lint_budget(unit: &Unit, lint_steps: u64) -> Checked {
    let mut member_diags = Vec::new();
    let lowered = crate::lower::lower_unit_with(unit, |problems| {
        for problem in problems.iter_mut() {
            member_diags.extend(problem.check_first(MEMBER_LIMIT));
        }
        !problems.is_empty()
    });
    let families = lowered
        .problems
        .iter()
        .map(|p| FamilyCheck { problem: p.name.clone(), members: p.members, checked: p.built.len() })
        .collect();
    // The graph and the rule table are independent and each a large share of checking many
    // rules: built on two threads (the results do not depend on which finishes first).
    let (kg, rules) = rayon::join(|| crate::kg::build::unit(unit, &lowered), || lints::RuleTable::of(&lowered));
    let mut diags = lowered.diags.clone();
    diags.extend(member_diags);
    let ctx = lints::LintCtx { unit, lowered: &lowered, kg: &kg, rules, lint_steps };
    lints::run(&ctx, &mut diags);
    drop(ctx);
    crate::diag::sort_and_dedup(&mut diags);
    Checked { lowered, kg, diags, families }
}
