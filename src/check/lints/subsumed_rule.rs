//! W0104 `subsumed-rule`: a rule another rule makes redundant.
//!
//! ## What it does
//! Reports rule `b` when another rule `a` decides the same auxiliary the same way (`use` or
//! `avoid`), every conjunct of `a`'s condition is also a conjunct of `b`'s (so `b` matches only
//! where `a` matches), and `b`'s confidence is not higher than `a`'s. Conjuncts are compared
//! syntactically after flattening nested `and`s. Of two identical rules the later is reported.
//!
//! ## Why is this bad?
//! The decision takes the matching rule with the highest confidence, so `b` can never change a
//! decision: wherever it matches, `a` matches too and is at least as confident.
//!
//! ## Example
//! ```irs
//! rule a: use tray
//!   when count(o: item) >= 2
//!   confidence 0.9
//! rule b: use tray
//!   when count(o: item) >= 2 and goal on(dining_table, _)
//!   confidence 0.8
//! ```
//!
//! ## Use instead
//! Remove `b`, or give it a higher confidence than `a` if it is the more specific, better rule.
//!
//! Rules are indexed by auxiliary and verdict, and each rule by its rarest conjunct, so the lint
//! compares a rule only with rules whose rarest conjunct it contains (10,000 rules in a few ms).

use std::collections::BTreeMap;
use std::sync::Arc;

use crate::check::lints::LintCtx;
use crate::diag::{Code, Diag, Severity};
use crate::lower::text::{cond_text, conjuncts};
use crate::source::{SourceFile, Span};
use crate::syntax::ast::Verdict;

pub static SUBSUMED_RULE: Code = Code {
    code: "W0104",
    name: "subsumed-rule",
    severity: Severity::Warning,
    summary: "a rule that a more general rule with the same decision and at least its confidence makes redundant",
    why: "the matching rule with the highest confidence decides, so a subsumed rule can never change a decision",
    example: "rules r for serving\nrule a: use tray\n  when count(o: item) >= 2\n  confidence 0.9\nrule b: use tray\n  when count(o: item) >= 2 and goal on(dining_goal, _)\n  confidence 0.8",
    fix: "remove the subsumed rule, or give it a higher confidence than the rule that subsumes it",
};

struct RuleFacts<'a> {
    file: &'a Arc<SourceFile>,
    name: &'a str,
    span: Span,
    /// Sorted, deduplicated conjunct ids.
    conjuncts: Vec<usize>,
    confidence: f64,
}

/// Reports every rule subsumed by another rule of the unit.
pub fn check(ctx: &LintCtx<'_>, diags: &mut Vec<Diag>) {
    let mut ids: BTreeMap<String, usize> = BTreeMap::new();
    let mut groups: BTreeMap<(&str, bool), Vec<RuleFacts<'_>>> = BTreeMap::new();
    for (file, rules) in &ctx.unit.rules {
        for rule in &rules.rules {
            let mut set: Vec<usize> = conjuncts(&rule.when)
                .into_iter()
                .map(|c| {
                    let next = ids.len();
                    *ids.entry(cond_text(c)).or_insert(next)
                })
                .collect();
            set.sort_unstable();
            set.dedup();
            let key = (rule.auxiliary.name.as_str(), matches!(rule.verdict, Verdict::Use));
            groups.entry(key).or_default().push(RuleFacts {
                file,
                name: &rule.name.name,
                span: rule.name.span,
                conjuncts: set,
                confidence: rule.confidence.as_ref().map_or(1.0, |c| c.value),
            });
        }
    }
    for rules in groups.values() {
        check_group(rules, diags);
    }
}

fn check_group(rules: &[RuleFacts<'_>], diags: &mut Vec<Diag>) {
    let mut frequency: BTreeMap<usize, usize> = BTreeMap::new();
    for rule in rules {
        for id in &rule.conjuncts {
            *frequency.entry(*id).or_default() += 1;
        }
    }
    // Each rule is filed under its rarest conjunct (or under `None` for an empty condition);
    // a rule that subsumes `b` has all its conjuncts in `b`, its rarest one included.
    let mut index: BTreeMap<Option<usize>, Vec<usize>> = BTreeMap::new();
    for (position, rule) in rules.iter().enumerate() {
        let rarest = rule.conjuncts.iter().min_by_key(|id| (frequency.get(id).copied().unwrap_or(0), **id)).copied();
        index.entry(rarest).or_default().push(position);
    }
    for (position, rule) in rules.iter().enumerate() {
        let mut best: Option<usize> = None;
        let keys = std::iter::once(None).chain(rule.conjuncts.iter().map(|id| Some(*id)));
        for key in keys {
            for &other_position in index.get(&key).map_or(&[][..], Vec::as_slice) {
                if other_position == position || best.is_some_and(|b| b <= other_position) {
                    continue;
                }
                let Some(other) = rules.get(other_position) else { continue };
                if subsumes(other, other_position, rule, position) {
                    best = Some(other_position);
                }
            }
        }
        let Some(other) = best.and_then(|b| rules.get(b)) else { continue };
        let mut diag = Diag::new(
            &SUBSUMED_RULE,
            rule.file,
            rule.span,
            format!("rule `{}` is subsumed by rule `{}`", rule.name, other.name),
            format!("every conjunct of `{}` is also in this rule, with the same decision", other.name),
        )
        .with_help(format!(
            "`{}` matches wherever this rule does and is at least as confident ({} >= {}); remove this rule or raise its confidence",
            other.name,
            crate::lower::text::float_text(other.confidence),
            crate::lower::text::float_text(rule.confidence)
        ));
        if Arc::ptr_eq(other.file, rule.file) {
            diag = diag.with_label(other.span, format!("`{}` declared here", other.name));
        }
        diags.push(diag);
    }
}

/// True if `general` subsumes `specific`: its conjuncts are a subset and its confidence is at
/// least as high; of two identical rules only the earlier subsumes the later.
fn subsumes(general: &RuleFacts<'_>, general_pos: usize, specific: &RuleFacts<'_>, specific_pos: usize) -> bool {
    if specific.confidence > general.confidence || !is_subset(&general.conjuncts, &specific.conjuncts) {
        return false;
    }
    let identical = general.conjuncts == specific.conjuncts && general.confidence == specific.confidence;
    !identical || general_pos < specific_pos
}

/// Subset test of two sorted, deduplicated id lists.
fn is_subset(small: &[usize], big: &[usize]) -> bool {
    let mut big_iter = big.iter();
    small.iter().all(|id| big_iter.any(|b| b == id))
}

#[cfg(test)]
mod tests {
    use super::is_subset;
    use crate::check::lints::test_support::{check, codes};

    const DOMAIN: &str = "domain d\ntype item\ntype tray\ntype table\nconstant dining: table\npredicate on(s: table, o: item)\npredicate loaded(t: tray)\naction load(t: tray)\n  eff loaded(t)\naction put(s: table, o: item)\n  eff on(s, o)\nauxiliary tray(t: tray)\n  prepare loaded(t)\n  share load\n";

    fn rules(b_conf: &str, b_verdict: &str) -> String {
        format!(
            "rules r for d\nrule a: use tray\n  when count(o: item) >= 2\n  confidence 0.9\nrule b: {b_verdict} tray\n  when count(o: item) >= 2 and goal on(dining, _)\n  confidence {b_conf}\n"
        )
    }

    #[test]
    fn reports_a_more_specific_less_confident_rule() {
        let diags = check(&[("d.irsd", DOMAIN), ("r.irs", &rules("0.8", "use"))]);
        let found: Vec<_> = diags.iter().filter(|d| d.code.code == "W0104").collect();
        assert_eq!(found.len(), 1, "{diags:?}");
        assert!(found.iter().all(|d| d.message == "rule `b` is subsumed by rule `a`"));
    }

    #[test]
    fn a_more_confident_or_opposite_rule_passes() {
        assert!(!codes(&check(&[("d.irsd", DOMAIN), ("r.irs", &rules("0.95", "use"))])).contains(&"W0104"));
        assert!(!codes(&check(&[("d.irsd", DOMAIN), ("r.irs", &rules("0.8", "avoid"))])).contains(&"W0104"));
    }

    #[test]
    fn of_two_identical_rules_the_later_is_reported() {
        let text = "rules r for d\nrule a: use tray\n  when count(o: item) >= 2\nrule b: use tray\n  when count(o: item) >= 2\n";
        let diags = check(&[("d.irsd", DOMAIN), ("r.irs", text)]);
        let found: Vec<_> = diags.iter().filter(|d| d.code.code == "W0104").map(|d| d.message.clone()).collect();
        assert_eq!(found, vec!["rule `b` is subsumed by rule `a`".to_string()]);
    }

    #[test]
    fn subset_of_sorted_lists() {
        assert!(is_subset(&[1, 3], &[0, 1, 2, 3]));
        assert!(is_subset(&[], &[0]));
        assert!(!is_subset(&[1, 4], &[0, 1, 2, 3]));
    }
}
