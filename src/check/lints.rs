//! The lint registry: one file per lint under `lints/`.
//!
//! Every lint is a function `check(ctx, diags)` over a [`LintCtx`] (the unit, what lowering
//! resolved and its IR) next to its registered [`Code`] and its pass/fail tests.

pub mod action_never_fires;
pub mod bodies_interpenetrate;
pub mod budget;
pub mod not_resting_on_support;
pub mod rule_never_matches;
pub mod start_in_collision;
pub mod start_outside_limits;
pub mod start_scene;
pub mod subsumed_rule;
pub mod unreachable_goal;
pub mod unused_predicate;
pub mod unused_type;

use std::collections::BTreeMap;
use std::sync::Arc;

use crate::diag::{Code, Diag};
use crate::ir::{AuxId, Cond, Rule, RuleSet};
use crate::kg::KnowledgeGraph;
use crate::lower::{Lowered, Unit};
use crate::source::SourceFile;

/// Every lint code.
pub static ALL: &[&Code] = &[
    &unused_predicate::UNUSED_PREDICATE,
    &unused_type::UNUSED_TYPE,
    &action_never_fires::ACTION_NEVER_FIRES,
    &subsumed_rule::SUBSUMED_RULE,
    &rule_never_matches::RULE_NEVER_MATCHES,
    &unreachable_goal::UNREACHABLE_GOAL,
    &budget::LINT_BUDGET,
    &bodies_interpenetrate::BODIES_INTERPENETRATE,
    &not_resting_on_support::NOT_RESTING_ON_SUPPORT,
    &start_outside_limits::START_OUTSIDE_LIMITS,
    &start_in_collision::START_IN_COLLISION,
];

/// What a lint sees: the unit as parsed, the unit as lowered, its knowledge graph, and the
/// rules' conjuncts.
pub struct LintCtx<'a> {
    pub unit: &'a Unit,
    pub lowered: &'a Lowered,
    /// The unit's graph (no member): the lints that are graph questions query it.
    pub kg: &'a KnowledgeGraph,
    pub rules: RuleTable<'a>,
    /// The evaluation steps each lint whose work grows with rules × members may take.
    pub lint_steps: u64,
}

impl<'a> LintCtx<'a> {
    /// Builds the context, interning every rule's conjuncts once for the rule lints.
    pub fn new(unit: &'a Unit, lowered: &'a Lowered, kg: &'a KnowledgeGraph) -> LintCtx<'a> {
        LintCtx { unit, lowered, kg, rules: RuleTable::of(lowered), lint_steps: budget::LINT_BUDGET_STEPS }
    }
}

impl<'a> RuleTable<'a> {
    /// The lowered rules without those that have an error, their conjuncts interned. Needs no
    /// graph, so [`crate::check::check`] builds it while the unit's graph is built.
    pub fn of(lowered: &'a Lowered) -> RuleTable<'a> {
        // A rule with an error (an unknown predicate, a bad confidence) is left out of the rule
        // lints: "never matches" or "subsumed" would only restate the error in other words.
        // Error spans per file path, sorted, so each rule costs one binary search.
        let mut errors: BTreeMap<&str, Vec<(usize, usize)>> = BTreeMap::new();
        for diag in lowered.diags.iter().filter(|diag| diag.is_error()) {
            errors.entry(diag.file.path.as_str()).or_default().push((diag.primary.span.start, diag.primary.span.end));
        }
        for spans in errors.values_mut() {
            spans.sort_unstable();
        }
        let erroneous = |file: &Arc<SourceFile>, rule: &Rule| {
            let Some(spans) = errors.get(file.path.as_str()) else {
                return false;
            };
            let first = spans.partition_point(|(start, _)| *start < rule.span.start);
            spans
                .get(first..)
                .unwrap_or(&[])
                .iter()
                .take_while(|(start, _)| *start <= rule.span.end)
                .any(|(_, end)| *end <= rule.span.end)
        };
        RuleTable::new(&lowered.rules, erroneous)
    }
}

/// Every lowered rule of the unit with its top-level conjuncts interned: two conjuncts of rules
/// about the same auxiliary with the same canonical text share an id, so the rule lints compare
/// and evaluate each distinct conjunct once.
pub struct RuleTable<'a> {
    pub rules: Vec<RuleEntry<'a>>,
    /// One representative condition per conjunct id, with the auxiliary its slot 0 stands for.
    pub conjuncts: Vec<(AuxId, &'a Cond)>,
}

/// One rule and its conjunct ids (sorted, without duplicates).
pub struct RuleEntry<'a> {
    pub file: &'a Arc<SourceFile>,
    pub rule: &'a Rule,
    pub conjuncts: Vec<usize>,
}

impl<'a> RuleTable<'a> {
    fn new(sets: &'a [RuleSet], erroneous: impl Fn(&Arc<SourceFile>, &Rule) -> bool) -> RuleTable<'a> {
        // Only looked up, never iterated, so hash order cannot leak into the output. The
        // auxiliary is part of the key: slot 0 is its variable, so the same text about two
        // auxiliaries is two conditions.
        let mut ids: crate::hash::Map<(AuxId, &'a str), usize> = crate::hash::Map::default();
        let mut table = RuleTable { rules: Vec::new(), conjuncts: Vec::new() };
        for set in sets {
            for rule in set.rules.iter().filter(|rule| !erroneous(&set.file, rule)) {
                let mut ids_of_rule: Vec<usize> = rule
                    .when
                    .conjuncts()
                    .zip(rule.conjuncts.iter())
                    .map(|(conjunct, text)| {
                        let next = table.conjuncts.len();
                        let id = *ids.entry((rule.auxiliary, text)).or_insert(next);
                        if id == next {
                            table.conjuncts.push((rule.auxiliary, conjunct));
                        }
                        id
                    })
                    .collect();
                ids_of_rule.sort_unstable();
                ids_of_rule.dedup();
                table.rules.push(RuleEntry { file: &set.file, rule, conjuncts: ids_of_rule });
            }
        }
        table
    }
}

/// Runs every lint, appending its warnings.
pub fn run(ctx: &LintCtx<'_>, diags: &mut Vec<Diag>) {
    unused_predicate::check(ctx, diags);
    unused_type::check(ctx, diags);
    action_never_fires::check(ctx, diags);
    subsumed_rule::check(ctx, diags);
    rule_never_matches::check(ctx, diags);
    unreachable_goal::check(ctx, diags);
    bodies_interpenetrate::check(ctx, diags);
    not_resting_on_support::check(ctx, diags);
    start_outside_limits::check(ctx, diags);
    start_in_collision::check(ctx, diags);
}

#[cfg(test)]
pub(crate) mod test_support {
    //! Building units from source text once the parser is available.

    use crate::lower::Unit;
    use crate::source::SourceFile;

    /// Parses `(path, text)` pairs into a unit (by extension) and runs `check_unit`.
    pub fn check(files: &[(&str, &str)]) -> Vec<crate::diag::Diag> {
        check_with_budget(files, super::budget::LINT_BUDGET_STEPS)
    }

    /// The messages of the diagnostics of `code` that [`check`] gives on `files`.
    pub fn messages(files: &[(&str, &str)], code: &str) -> Vec<String> {
        check(files).into_iter().filter(|d| d.code.code == code).map(|d| d.message).collect()
    }

    /// [`check`] with the lints' budget of evaluation steps given.
    pub fn check_with_budget(files: &[(&str, &str)], lint_steps: u64) -> Vec<crate::diag::Diag> {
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
        crate::check::check_with_lint_budget(&unit, lint_steps).diags
    }

    /// The codes of the diagnostics, in order.
    pub fn codes(diags: &[crate::diag::Diag]) -> Vec<&'static str> {
        diags.iter().map(|d| d.code.code).collect()
    }
}
