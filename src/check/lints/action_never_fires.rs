//! W0103 `action-never-fires`: an action whose precondition no member can ever reach.
//!
//! ## What it does
//! Computes, for every member of the unit's problems, the facts reachable under the delete
//! relaxation (start from the initial state, apply every applicable action's adds, never delete,
//! until nothing changes) and reports an action that is applicable in none of them. Negative
//! preconditions and `forall` are treated optimistically, so a report is never a false alarm:
//! the action can fire in no state of any member. Without problems the lint is skipped.
//!
//! ## Why is this bad?
//! An action that never fires is dead code in the domain; usually its precondition tests a
//! predicate no action adds, or has its arguments swapped.
//!
//! ## Example
//! ```irs
//! action wash(o: item)
//!   pre dirty(o)           # no initial state holds `dirty` and no action adds it
//!   eff clean(o)
//! ```
//!
//! ## Use instead
//! Add the missing effect to another action, state the fact in the problems, or remove the action.

use std::collections::{BTreeSet, HashMap};

use crate::check::lints::budget::{Budget, LINT_BUDGET};
use crate::check::lints::LintCtx;
use crate::diag::{counted, thousands, Code, Diag, Severity};
use crate::ir::enumerate::{each_combination, Enumerated};
use crate::ir::{self, Action, Cond, Effect, Param, Term};
use crate::lower::eval::World;
use crate::model::Instance;
use crate::syntax::ast::Quantifier;

pub static ACTION_NEVER_FIRES: Code = Code {
    code: "W0103",
    name: "action-never-fires",
    severity: Severity::Warning,
    summary: "an action whose precondition is unreachable in every member of the unit's problems, even ignoring deletes",
    why: "an action that can never fire is dead code; usually its precondition needs a fact that nothing makes true",
    example: "domain d\ntype item\npredicate dirty(o: item)\npredicate clean(o: item)\naction wash(o: item)\n  pre dirty(o)\n  eff clean(o)",
    fix: "let another action add the missing fact, state it in the problems' initial states, or remove the action",
};

/// Conditions nested deeper than this count as satisfiable; the parser bounds nesting far below.
const MAX_DEPTH: usize = 128;

/// An action with more groundings than this in one member is assumed to fire there; an
/// `exists` or effect `forall` over more bindings than this ends the member's analysis with
/// every action assumed to fire (the lint then stays silent rather than guess).
const MAX_GROUNDINGS: usize = 200_000;

/// Reports every action that is applicable in no relaxed-reachable state of any member.
pub fn check(ctx: &LintCtx<'_>, diags: &mut Vec<Diag>) {
    let Some((file, _)) = &ctx.unit.domain else { return };
    let domain = &ctx.lowered.ir;
    let instances: Vec<&Instance> = ctx.lowered.problems.iter().flat_map(|p| p.built.values()).collect();
    if instances.is_empty() {
        return;
    }
    let actions: &[Action] = &domain.actions;
    let mut fired: Vec<bool> = vec![false; actions.len()];
    let mut ever_reached: BTreeSet<String> = BTreeSet::new();
    // The member at which the lint budget ran out, if it did: that member and the rest are
    // unexplored, so every action not yet seen firing is given the benefit of the doubt.
    let mut stopped_at: Option<usize> = None;
    let budget = Budget::new(ctx.lint_steps);
    for (index, instance) in instances.iter().enumerate() {
        if fired.iter().all(|f| *f) {
            break;
        }
        if budget.exhausted() {
            stopped_at = Some(index);
            break;
        }
        let world = World::new(instance, &domain.types);
        let mut reach = Reach {
            domain,
            world: &world,
            facts: BTreeSet::new(),
            by_pred: HashMap::new(),
            overflow: false,
            budget: &budget,
        };
        for atom in &instance.init {
            reach.insert(&atom.pred, &atom.args);
        }
        loop {
            let before = reach.len();
            for (action, fired) in actions.iter().zip(fired.iter_mut()) {
                let fires = reach.apply_action(action);
                *fired |= fires;
            }
            if reach.overflow {
                // Out of budget, the lint stops and reports what it did not reach; over a
                // member's grounding limit, nothing is known of that member's actions.
                if budget.exhausted() {
                    stopped_at = Some(index);
                } else {
                    fired.iter_mut().for_each(|f| *f = true);
                }
                break;
            }
            if reach.len() == before {
                break;
            }
        }
        ever_reached.extend(reach.by_pred_names());
        if stopped_at.is_some() {
            break;
        }
    }
    if let Some(index) = stopped_at {
        let unknown = actions.iter().zip(&fired).filter(|(_, fired)| !**fired).count();
        let at = actions.iter().zip(&fired).find(|(_, fired)| !**fired).map(|(action, _)| action.name_span);
        if let Some(span) = at {
            diags.push(
                Diag::new(
                    &LINT_BUDGET,
                    file,
                    span,
                    format!(
                        "`action-never-fires` explored {} of {}, then stopped",
                        thousands(index as u64),
                        counted(instances.len() as u64, "member")
                    ),
                    format!(
                        "the lint's budget of {} ran out: {} action{} not seen firing {} not reported",
                        counted(budget.total(), "evaluation step"),
                        thousands(unknown as u64),
                        if unknown == 1 { "" } else { "s" },
                        if unknown == 1 { "is" } else { "are" }
                    ),
                )
                .with_help(LINT_BUDGET.fix),
            );
        }
        fired.iter_mut().for_each(|f| *f = true);
    }
    let problems: Vec<String> = ctx.lowered.problems.iter().map(|p| format!("`{}`", p.name)).collect();
    let n_members: usize = instances.len();
    for (action, fired) in actions.iter().zip(&fired) {
        if *fired {
            continue;
        }
        let missing: Vec<&str> = action
            .pre
            .conjuncts()
            .filter_map(|c| match c {
                Cond::Atom(atom) if !ever_reached.contains(domain.pred_name(atom.pred)) => {
                    Some(domain.pred_name(atom.pred))
                }
                _ => None,
            })
            .collect();
        let help = match missing.first() {
            Some(pred) => format!("no initial state has a fact of `{pred}`, and no action that can fire adds one"),
            None => "even ignoring delete effects, no reachable state satisfies its precondition".to_string(),
        };
        diags.push(
            Diag::new(
                &ACTION_NEVER_FIRES,
                file,
                action.name_span,
                format!("action `{}` can never fire", action.name),
                format!(
                    "its precondition holds in no reachable state of problem{} {} ({} member{})",
                    if problems.len() == 1 { "" } else { "s" },
                    problems.join(", "),
                    n_members,
                    if n_members == 1 { "" } else { "s" }
                ),
            )
            .with_help(help),
        );
    }
}

/// The relaxed-reachable facts of one member, indexed by predicate name.
struct Reach<'r, 'w> {
    domain: &'r ir::Domain,
    world: &'r World<'w>,
    facts: BTreeSet<(String, Vec<String>)>,
    by_pred: HashMap<String, Vec<Vec<String>>>,
    /// An enumeration hit [`MAX_GROUNDINGS`], or the lint budget ran out: the member's
    /// reachable set is not known.
    overflow: bool,
    budget: &'r Budget,
}

impl<'r, 'w> Reach<'r, 'w> {
    /// Spends lint budget; once it is gone the member counts as overflowing.
    fn spend(&mut self, steps: usize) {
        self.budget.spend(steps as u64);
        if self.budget.exhausted() {
            self.overflow = true;
        }
    }

    fn len(&self) -> usize {
        self.facts.len()
    }

    fn insert(&mut self, pred: &str, args: &[String]) -> bool {
        let key = (pred.to_string(), args.to_vec());
        if self.facts.contains(&key) {
            return false;
        }
        self.facts.insert(key);
        self.by_pred.entry(pred.to_string()).or_default().push(args.to_vec());
        true
    }

    fn by_pred_names(&self) -> BTreeSet<String> {
        self.facts.iter().map(|(p, _)| p.clone()).collect()
    }

    /// The objects each variable ranges over in the member.
    fn domains(&self, vars: &[Param]) -> Vec<&'r [&'w str]> {
        vars.iter().map(|v| self.world.objects_of(&v.ty)).collect()
    }

    /// Applies every grounding of an action whose relaxed precondition holds; true if any does.
    fn apply_action(&mut self, action: &Action) -> bool {
        let domains = self.domains(&action.params);
        if domains.iter().any(|d| d.is_empty()) {
            return false;
        }
        let total = domains.iter().fold(1usize, |acc, d| acc.saturating_mul(d.len()));
        if total > MAX_GROUNDINGS {
            return true;
        }
        let mut fires = false;
        let mut adds = Vec::new();
        each_combination(&domains, MAX_GROUNDINGS, &mut |objects| {
            self.spend(1);
            if self.overflow {
                return false;
            }
            let mut env: Vec<&str> = objects.to_vec();
            if self.holds(&action.pre, &mut env, 0) {
                fires = true;
                self.adds(&action.effects, &mut env, &mut adds, 0);
            }
            true
        });
        for (pred, args) in adds {
            self.insert(&pred, &args);
        }
        fires
    }

    /// Calls `visit` with `env` extended by every binding of `vars` from `first_slot`, until it
    /// returns false; `env` is restored afterwards. An overflow marks the member.
    fn each_env(
        &mut self,
        vars: &[Param],
        first_slot: u32,
        env: &mut Vec<&'w str>,
        visit: &mut dyn FnMut(&mut Self, &mut Vec<&'w str>) -> bool,
    ) {
        let domains = self.domains(vars);
        let base = first_slot as usize;
        let saved: Vec<&'w str> = env.get(base..).map(<[&str]>::to_vec).unwrap_or_default();
        let end = each_combination(&domains, MAX_GROUNDINGS, &mut |objects| {
            self.spend(1);
            if self.overflow {
                return false;
            }
            env.truncate(base);
            env.extend_from_slice(objects);
            visit(self, env)
        });
        env.truncate(base);
        env.extend(saved);
        if end == Enumerated::Overflow {
            self.overflow = true;
        }
    }

    /// The delete-relaxed truth of a condition: optimistic wherever the relaxation loses
    /// information (negations of atoms, `forall`, numeric comparisons).
    fn holds(&mut self, cond: &Cond, env: &mut Vec<&'w str>, depth: usize) -> bool {
        if depth > MAX_DEPTH {
            return true;
        }
        match cond {
            Cond::True(_) | Cond::Compare { .. } => true,
            Cond::Atom(atom) => {
                let Some(facts) = self.by_pred.get(self.domain.pred_name(atom.pred)) else { return false };
                let pattern: Vec<Option<&str>> = atom.args.iter().map(|t| value(t, env)).collect();
                let found = facts.iter().position(|args| {
                    args.len() == pattern.len() && args.iter().zip(&pattern).all(|(a, p)| p.is_none_or(|p| p == a))
                });
                self.spend(found.map_or(facts.len(), |at| at + 1));
                found.is_some()
            }
            Cond::Equal { left, right, negated, .. } => equal(left, right, env) != *negated,
            Cond::Not(inner, _) => match inner.as_ref() {
                Cond::Equal { left, right, negated, .. } => equal(left, right, env) == *negated,
                _ => true,
            },
            Cond::And(items, _) => items.iter().all(|item| self.holds(item, env, depth + 1)),
            Cond::Or(items, _) => items.iter().any(|item| self.holds(item, env, depth + 1)),
            Cond::Quant { quant: Quantifier::Forall, .. } => true,
            Cond::Quant { quant: Quantifier::Exists, vars, first_slot, filter, body, .. } => {
                let mut found = false;
                self.each_env(vars, *first_slot, env, &mut |reach, env| {
                    let passes = filter.as_ref().is_none_or(|f| reach.holds(f, env, depth + 1));
                    found = passes && reach.holds(body, env, depth + 1);
                    !found
                });
                // Over the limit nothing is known; the member's analysis is given up (see
                // `overflow`), and optimism keeps this evaluation consistent with that.
                found || self.overflow
            }
        }
    }

    /// The facts the effects add under `env` (conditional effects where their filter holds).
    fn adds(&mut self, effects: &[Effect], env: &mut Vec<&'w str>, out: &mut Vec<(String, Vec<String>)>, depth: usize) {
        if depth > MAX_DEPTH {
            return;
        }
        for effect in effects {
            match effect {
                Effect::Add(atom) => {
                    let args: Option<Vec<String>> =
                        atom.args.iter().map(|t| value(t, env).map(str::to_string)).collect();
                    if let Some(args) = args {
                        out.push((self.domain.pred_name(atom.pred).to_string(), args));
                    }
                }
                Effect::Delete(_) => {}
                Effect::Forall { vars, first_slot, filter, body, .. } => {
                    self.each_env(vars, *first_slot, env, &mut |reach, env| {
                        if filter.as_ref().is_none_or(|f| reach.holds(f, env, depth + 1)) {
                            reach.adds(body, env, out, depth + 1);
                        }
                        true
                    });
                }
            }
        }
    }
}

/// A term's object: a slot's object or the named object; `None` for `_`.
fn value<'e>(term: &'e Term, env: &[&'e str]) -> Option<&'e str> {
    match term {
        Term::Var(var, _) => env.get(var.slot as usize).copied(),
        Term::Object(name, _) => Some(&**name),
        Term::Wildcard(_) => None,
    }
}

fn equal(left: &Term, right: &Term, env: &[&str]) -> bool {
    match (value(left, env), value(right, env)) {
        (Some(a), Some(b)) => a == b,
        _ => true,
    }
}

#[cfg(test)]
mod tests {
    use crate::check::lints::test_support::{check, codes};

    const DOMAIN: &str = "domain d\ntype item\npredicate dirty(o: item)\npredicate clean(o: item)\npredicate held(o: item)\naction pick(o: item)\n  pre not held(o)\n  eff held(o)\naction wash(o: item)\n  pre dirty(o) and held(o)\n  eff clean(o), not dirty(o)\n";

    #[test]
    fn reports_an_action_no_member_can_fire() {
        let problem = "problem p for d\nparam n in 1..2\nobject o{i}: item for i in 1..n\ngoal held(o1)\n";
        let diags = check(&[("d.irsd", DOMAIN), ("p.irsp", problem)]);
        let found: Vec<_> = diags.iter().filter(|d| d.code.code == "W0103").collect();
        assert_eq!(found.len(), 1, "{diags:?}");
        assert!(found.iter().all(|d| d.message.contains("`wash`")));
    }

    #[test]
    fn an_action_reachable_in_one_member_passes() {
        let problem = "problem p for d\nparam dirty in [yes = 1, no = 0]\nobject o: item\ninit dirty(o) for i in 1..dirty\ngoal clean(o)\n";
        assert!(!codes(&check(&[("d.irsd", DOMAIN), ("p.irsp", problem)])).contains(&"W0103"));
    }

    #[test]
    fn skipped_without_problems() {
        assert!(!codes(&check(&[("d.irsd", DOMAIN)])).contains(&"W0103"));
    }
}
