//! W0101 `unused-predicate`: a predicate that nothing mentions.
//!
//! ## What it does
//! Reports a predicate of the domain that no action, auxiliary, rule or problem fact mentions.
//!
//! ## Why is this bad?
//! An unused predicate is dead vocabulary: usually a leftover of a renamed predicate, or a sign
//! that an action forgot to add or test it.
//!
//! ## Example
//! ```irs
//! domain d
//! type item
//! predicate held(o: item)
//! predicate broken(o: item)      # never used
//! action pick(o: item)
//!   eff held(o)
//! ```
//!
//! ## Use instead
//! Remove the predicate, or use it in an action's precondition or effects.

use crate::check::lints::LintCtx;
use crate::diag::{Code, Diag, Severity};
use crate::kg::{NodeKind, Relation};
use crate::syntax::ast::DomainItem;

pub static UNUSED_PREDICATE: Code = Code {
    code: "W0101",
    name: "unused-predicate",
    severity: Severity::Warning,
    summary: "a predicate that no action, auxiliary, rule or problem mentions",
    why: "an unused predicate is dead vocabulary, usually left over from a rename or forgotten in an action's effects",
    example:
        "domain d\ntype item\npredicate held(o: item)\npredicate broken(o: item)\naction pick(o: item)\n  eff held(o)",
    fix: "remove the predicate, or use it in an action's precondition or effects",
};

/// The relations by which something mentions a predicate in the unit's graph: an action's
/// precondition (`pre`) or effects (`adds`, `deletes`), an auxiliary's preparing sub-goal
/// (`prepares`), a rule's condition or a problem's facts (`mentions`).
fn mentions(relation: &Relation) -> bool {
    matches!(relation, Relation::Pre | Relation::Adds | Relation::Deletes | Relation::Prepares | Relation::Mentions)
}

/// Reports every declared predicate the unit's graph has no mention of: a predicate node
/// without an incoming edge [`mentions`] accepts.
pub fn check(ctx: &LintCtx<'_>, diags: &mut Vec<Diag>) {
    let Some((file, domain)) = &ctx.unit.domain else { return };
    for item in &domain.items {
        let DomainItem::Predicate(decl) = item else { continue };
        if ctx.kg.is_referred_to(NodeKind::Predicate, &decl.name.name, mentions) {
            continue;
        }
        diags.push(
            Diag::new(
                &UNUSED_PREDICATE,
                file,
                decl.name.span,
                format!("predicate `{}` is never used", decl.name.name),
                "no action, auxiliary, rule or problem mentions it",
            )
            .with_help("remove it, or use it in an action's precondition or effects"),
        );
    }
}

#[cfg(test)]
mod tests {
    use crate::check::lints::test_support::{check, codes};

    const FAIL: &str = "domain d\ntype item\npredicate held(o: item)\npredicate broken(o: item)\naction pick(o: item)\n  eff held(o)\n";
    const PASS_ACTION: &str = "domain d\ntype item\npredicate held(o: item)\naction pick(o: item)\n  eff held(o)\n";
    const PASS_RULE: &str = "domain d\ntype item\ntype tray\npredicate held(o: item)\npredicate loaded(t: tray)\naction pick(o: item)\n  eff held(o)\nauxiliary tray(t: tray)\n  prepare loaded(t)\n  share pick\n";

    #[test]
    fn reports_a_predicate_nothing_mentions() {
        let diags = check(&[("d.irsd", FAIL)]);
        assert_eq!(codes(&diags), vec!["W0101"]);
        assert!(diags.iter().any(|d| d.message.contains("`broken`")));
    }

    #[test]
    fn predicates_used_by_actions_auxiliaries_or_rules_pass() {
        assert!(!codes(&check(&[("d.irsd", PASS_ACTION)])).contains(&"W0101"));
        assert!(!codes(&check(&[("d.irsd", PASS_RULE)])).contains(&"W0101"));
        let rules = "rules r for d\nrule a: use tray\n  when init held(_)\n";
        let with_rule = "domain d\ntype item\ntype tray\npredicate held(o: item)\npredicate loaded(t: tray)\naction load(t: tray)\n  eff loaded(t)\nauxiliary tray(t: tray)\n  prepare loaded(t)\n  share load\n";
        assert!(!codes(&check(&[("d.irsd", with_rule), ("r.irs", rules)])).contains(&"W0101"));
        assert!(codes(&check(&[("d.irsd", with_rule)])).contains(&"W0101"));
    }
}
