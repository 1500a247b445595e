//! W0106 `unreachable-goal`: a goal fact no action can make true.
//!
//! ## What it does
//! Reports a positive goal fact of a problem member that does not hold initially and whose
//! predicate no action adds (directly or in a conditional `forall` effect). Every member is
//! checked; a goal line that is unreachable in several members is reported once.
//!
//! ## Why is this bad?
//! Such a goal can never be achieved: the planner will search the whole space and fail.
//!
//! ## Example
//! ```irs
//! goal clean(mug)      # no action of the domain adds `clean`
//! ```
//!
//! ## Use instead
//! Add an action that adds the predicate, state the fact initially, or drop the goal.

use std::collections::BTreeSet;

use crate::check::lints::LintCtx;
use crate::diag::{Code, Diag, Severity};
use crate::ir::action::each_effect_atom;

pub static UNREACHABLE_GOAL: Code = Code {
    code: "W0106",
    name: "unreachable-goal",
    severity: Severity::Warning,
    summary: "a goal fact that does not hold initially and whose predicate no action adds",
    why: "such a goal can never be achieved, so planning the problem is bound to fail",
    example: "problem p for d\nobject mug: item\ngoal clean(mug)",
    fix: "add an action that adds the predicate, state the fact in the initial state, or drop the goal",
};

/// Reports, once per goal fact, every positive goal no action can achieve.
pub fn check(ctx: &LintCtx<'_>, diags: &mut Vec<Diag>) {
    if ctx.unit.domain.is_none() {
        return;
    }
    let domain = &ctx.lowered.ir;
    let mut added: BTreeSet<&str> = BTreeSet::new();
    for action in &domain.actions {
        each_effect_atom(&action.effects, &mut |atom, add| {
            if add {
                added.insert(domain.pred_name(atom.pred));
            }
        });
    }
    let mut reported: BTreeSet<(usize, usize)> = BTreeSet::new();
    for problem in &ctx.lowered.problems {
        for instance in problem.built.values() {
            for literal in instance.goal.iter().filter(|l| l.positive) {
                let key = (literal.span.start, literal.span.end);
                if added.contains(literal.atom.pred.as_str())
                    || reported.contains(&key)
                    || instance.init.contains(&literal.atom)
                {
                    continue;
                }
                reported.insert(key);
                let member =
                    if instance.member.is_empty() { String::new() } else { format!(" (member `{}`)", instance.member) };
                diags.push(
                    Diag::new(
                        &UNREACHABLE_GOAL,
                        &problem.file,
                        literal.span,
                        format!("goal `{}` can never be achieved", literal.atom.text()),
                        format!("not in the initial state{member}, and no action adds `{}`", literal.atom.pred),
                    )
                    .with_help(format!(
                        "add an action whose effects include `{}`, state the fact initially, or drop the goal",
                        literal.atom.pred
                    )),
                );
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::check::lints::test_support::{check, codes};

    const DOMAIN: &str = "domain d\ntype item\npredicate held(o: item)\npredicate clean(o: item)\naction pick(o: item)\n  pre not held(o) and not clean(o)\n  eff held(o)\n";

    #[test]
    fn reports_a_goal_no_action_adds_once() {
        let problem =
            "problem p for d\nparam n in 1..3\nobject o{i}: item for i in 1..n\ngoal clean(o{i}) for i in 1..n\n";
        let diags = check(&[("d.irsd", DOMAIN), ("p.irsp", problem)]);
        let found: Vec<_> = diags.iter().filter(|d| d.code.code == "W0106").collect();
        assert_eq!(found.len(), 1, "{diags:?}");
        assert!(found.iter().all(|d| d.message == "goal `clean(o1)` can never be achieved"));
    }

    #[test]
    fn goals_added_by_actions_or_true_initially_pass() {
        let problem = "problem p for d\nobject o: item\ninit clean(o)\ngoal held(o), clean(o)\n";
        assert!(!codes(&check(&[("d.irsd", DOMAIN), ("p.irsp", problem)])).contains(&"W0106"));
    }
}
