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
//! Rules of a file that decides by vote are not compared: each matching rule adds its weight,
//! so a more specific rule changes the score wherever it matches.
//!
//! Rules are grouped by auxiliary and verdict and indexed by their exact conjunct set; a rule is
//! compared only with the strongest rule of each subset of its own conjuncts, so 10,000 rules
//! take a few milliseconds instead of 10^8 comparisons.

use std::collections::BTreeMap;
use std::sync::Arc;

use crate::check::lints::LintCtx;
use crate::diag::{Code, Diag, Severity};
use crate::ir::AuxId;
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
    conjuncts: &'a [usize],
    confidence: f64,
}

/// Rules with more conjuncts than this are compared by scanning the group instead of by
/// enumerating the subsets of their conjuncts.
const MAX_SUBSET_BITS: usize = 10;

/// Reports every rule subsumed by another rule of the unit.
pub fn check(ctx: &LintCtx<'_>, diags: &mut Vec<Diag>) {
    let mut groups: BTreeMap<(AuxId, bool), Vec<RuleFacts<'_>>> = BTreeMap::new();
    // Under `decide by vote` every matching rule adds its weight, so a rule that matches only
    // where another does still changes the score: subsumption means nothing there.
    let votes = |file: &Arc<SourceFile>| {
        ctx.lowered
            .rules
            .iter()
            .any(|set| Arc::ptr_eq(&set.file, file) && matches!(set.mode, crate::ir::rule::Mode::WeightedVote { .. }))
    };
    for entry in ctx.rules.rules.iter().filter(|entry| !votes(entry.file)) {
        let rule = entry.rule;
        let key = (rule.auxiliary, matches!(rule.verdict, Verdict::Use));
        groups.entry(key).or_default().push(RuleFacts {
            file: entry.file,
            name: &rule.name,
            span: rule.name_span,
            conjuncts: &entry.conjuncts,
            confidence: rule.confidence,
        });
    }
    for rules in groups.values() {
        check_group(rules, diags);
    }
}

/// The two strongest rules of each exact conjunct set: highest confidence, then earliest.
#[derive(Default)]
struct Best {
    first: Option<usize>,
    second: Option<usize>,
}

fn stronger(rules: &[RuleFacts<'_>], a: usize, b: usize) -> bool {
    let (ca, cb) = (rules.get(a).map_or(0.0, |r| r.confidence), rules.get(b).map_or(0.0, |r| r.confidence));
    ca > cb || (ca == cb && a < b)
}

fn check_group(rules: &[RuleFacts<'_>], diags: &mut Vec<Diag>) {
    // Rule `g` subsumes `s` only if g's conjunct set is a subset of s's, so it is enough to look
    // at the best rules of each subset of s's conjuncts. Exact sets are looked up, never
    // iterated, so hash order cannot leak into the output.
    let mut by_set: crate::hash::Map<&[usize], Best> = crate::hash::Map::default();
    for (position, rule) in rules.iter().enumerate() {
        let best = by_set.entry(rule.conjuncts).or_default();
        match best.first {
            Some(first) if !stronger(rules, position, first) => {
                if best.second.is_none_or_weaker(rules, position) {
                    best.second = Some(position);
                }
            }
            _ => {
                best.second = best.first;
                best.first = Some(position);
            }
        }
    }
    for (position, rule) in rules.iter().enumerate() {
        let mut found: Option<usize> = None;
        let consider = |candidate: usize, found: &mut Option<usize>| {
            let Some(general) = rules.get(candidate) else { return };
            if candidate != position
                && subsumes(general, candidate, rule, position)
                && found.is_none_or_weaker(rules, candidate)
            {
                *found = Some(candidate);
            }
        };
        if rule.conjuncts.len() <= MAX_SUBSET_BITS {
            let mut subset: Vec<usize> = Vec::with_capacity(rule.conjuncts.len());
            for mask in 0u32..(1u32 << rule.conjuncts.len()) {
                subset.clear();
                subset.extend(
                    rule.conjuncts.iter().enumerate().filter(|(bit, _)| mask & (1 << bit) != 0).map(|(_, id)| *id),
                );
                let Some(best) = by_set.get(subset.as_slice()) else { continue };
                match best.first {
                    Some(first) if first == position => {
                        if let Some(second) = best.second {
                            consider(second, &mut found);
                        }
                    }
                    Some(first) => consider(first, &mut found),
                    None => {}
                }
            }
        } else {
            for candidate in 0..rules.len() {
                consider(candidate, &mut found);
            }
        }
        let Some(other) = found.and_then(|b| rules.get(b)) else { continue };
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

/// `None`, or a rule weaker than `candidate` (lower confidence, or equal and later).
trait WeakerThan {
    fn is_none_or_weaker(&self, rules: &[RuleFacts<'_>], candidate: usize) -> bool;
}

impl WeakerThan for Option<usize> {
    fn is_none_or_weaker(&self, rules: &[RuleFacts<'_>], candidate: usize) -> bool {
        self.is_none_or(|current| stronger(rules, candidate, current))
    }
}

/// True if `general` subsumes `specific`: its conjuncts are a subset and its confidence is at
/// least as high; of two identical rules only the earlier subsumes the later.
fn subsumes(general: &RuleFacts<'_>, general_pos: usize, specific: &RuleFacts<'_>, specific_pos: usize) -> bool {
    if specific.confidence > general.confidence || !is_subset(general.conjuncts, specific.conjuncts) {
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
