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

use crate::check::lints::LintCtx;
use crate::diag::{Code, Diag, Severity};
use crate::lower::eval::World;
use crate::lower::eval::{advance, each_binding, resolve};
use crate::model::Instance;
use crate::syntax::ast::{ActionDecl, Cond, DomainItem, Effect, Quantifier, Term, TypedVar};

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

/// An action with more groundings than this in one member is assumed to fire there.
const MAX_GROUNDINGS: usize = 200_000;

/// Reports every action that is applicable in no relaxed-reachable state of any member.
pub fn check(ctx: &LintCtx<'_>, diags: &mut Vec<Diag>) {
    let Some((file, domain_ast)) = &ctx.unit.domain else { return };
    let domain = &ctx.lowered.domain;
    let instances: Vec<&Instance> = ctx.lowered.problems.iter().flat_map(|p| p.instances.iter()).collect();
    if instances.is_empty() {
        return;
    }
    let actions: Vec<&ActionDecl> = domain_ast
        .items
        .iter()
        .filter_map(|item| match item {
            DomainItem::Action(action) if domain.actions.contains_key(&action.name.name) => Some(action),
            _ => None,
        })
        .collect();
    let mut fired: Vec<bool> = vec![false; actions.len()];
    let mut ever_reached: BTreeSet<String> = BTreeSet::new();
    for instance in instances.iter() {
        if fired.iter().all(|f| *f) {
            break;
        }
        let world = World::new(instance, &domain.types);
        let mut reach = Reach::default();
        for atom in &instance.init {
            reach.insert(&atom.pred, &atom.args);
        }
        loop {
            let before = reach.len();
            for (action, fired) in actions.iter().zip(fired.iter_mut()) {
                let fires = reach.apply_action(&world, action, &action.params);
                *fired |= fires;
            }
            if reach.len() == before {
                break;
            }
        }
        ever_reached.extend(reach.by_pred_names());
    }
    let problems: Vec<String> = ctx.lowered.problems.iter().map(|p| format!("`{}`", p.name)).collect();
    let n_members: usize = instances.len();
    for (action, fired) in actions.iter().zip(&fired) {
        if *fired {
            continue;
        }
        let missing: Vec<String> = action
            .pre
            .as_ref()
            .map(|pre| crate::lower::text::conjuncts(pre))
            .unwrap_or_default()
            .into_iter()
            .filter_map(|c| match c {
                Cond::Atom(atom) if !ever_reached.contains(&atom.pred.name) => Some(atom.pred.name.clone()),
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
                action.name.span,
                format!("action `{}` can never fire", action.name.name),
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

/// The relaxed-reachable facts of one member, indexed by predicate.
#[derive(Default)]
struct Reach {
    facts: BTreeSet<(String, Vec<String>)>,
    by_pred: HashMap<String, Vec<Vec<String>>>,
}

impl Reach {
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

    /// Applies every grounding of an action whose relaxed precondition holds; true if any does.
    fn apply_action(&mut self, world: &World<'_>, action: &ActionDecl, params: &[TypedVar]) -> bool {
        let domains: Vec<Vec<String>> =
            params.iter().map(|p| world.objects_of(&p.ty.name).iter().map(|o| o.to_string()).collect()).collect();
        if domains.iter().any(Vec::is_empty) {
            return false;
        }
        let total = domains.iter().fold(1usize, |acc, d| acc.saturating_mul(d.len()));
        if total > MAX_GROUNDINGS {
            return true;
        }
        let mut fires = false;
        let mut odometer = vec![0usize; params.len()];
        loop {
            let mut bindings: Vec<(String, String)> = params
                .iter()
                .zip(&domains)
                .zip(&odometer)
                .map(|((p, d), i)| (p.name.name.clone(), d.get(*i).cloned().unwrap_or_default()))
                .collect();
            let holds = action.pre.as_ref().map_or(true, |pre| self.holds(world, pre, &mut bindings, 0));
            if holds {
                fires = true;
                let mut adds = Vec::new();
                self.adds(world, &action.effects, &mut bindings, &mut adds, 0);
                for (pred, args) in adds {
                    self.insert(&pred, &args);
                }
            }
            if !advance(&mut odometer, &domains) {
                break;
            }
        }
        fires
    }

    /// The delete-relaxed truth of a condition: optimistic wherever the relaxation loses
    /// information (negations of atoms, `forall`, numeric comparisons).
    fn holds(&self, world: &World<'_>, cond: &Cond, bindings: &mut Vec<(String, String)>, depth: usize) -> bool {
        if depth > MAX_DEPTH {
            return true;
        }
        match cond {
            Cond::True(_) | Cond::Compare { .. } => true,
            Cond::Atom(atom) => {
                let Some(facts) = self.by_pred.get(&atom.pred.name) else { return false };
                let pattern: Vec<Option<&str>> = atom.args.iter().map(|t| resolve(t, bindings)).collect();
                facts.iter().any(|args| {
                    args.len() == pattern.len() && args.iter().zip(&pattern).all(|(a, p)| p.map_or(true, |p| p == a))
                })
            }
            Cond::Equal { left, right, negated, .. } => equal(left, right, bindings) != *negated,
            Cond::Not(inner, _) => match inner.as_ref() {
                Cond::Equal { left, right, negated, .. } => equal(left, right, bindings) == *negated,
                _ => true,
            },
            Cond::And(items, _) => items.iter().all(|item| self.holds(world, item, bindings, depth + 1)),
            Cond::Or(items, _) => items.iter().any(|item| self.holds(world, item, bindings, depth + 1)),
            Cond::Quant { quant: Quantifier::Forall, .. } => true,
            Cond::Quant { quant: Quantifier::Exists, vars, filter, body, .. } => {
                let mut found = false;
                each_binding(world, vars, bindings, MAX_GROUNDINGS, &mut |bindings| {
                    let passes = filter.as_ref().map_or(true, |f| self.holds(world, f, bindings, depth + 1));
                    found = passes && self.holds(world, body, bindings, depth + 1);
                    !found
                });
                found
            }
        }
    }

    /// The facts the effects add under `bindings` (conditional effects where their filter holds).
    fn adds(
        &self,
        world: &World<'_>,
        effects: &[Effect],
        bindings: &mut Vec<(String, String)>,
        out: &mut Vec<(String, Vec<String>)>,
        depth: usize,
    ) {
        if depth > MAX_DEPTH {
            return;
        }
        for effect in effects {
            match effect {
                Effect::Add(atom) => {
                    let args: Option<Vec<String>> =
                        atom.args.iter().map(|t| resolve(t, bindings).map(str::to_string)).collect();
                    if let Some(args) = args {
                        out.push((atom.pred.name.clone(), args));
                    }
                }
                Effect::Delete(_) => {}
                Effect::Forall { vars, filter, body, .. } => {
                    each_binding(world, vars, bindings, MAX_GROUNDINGS, &mut |bindings| {
                        if filter.as_ref().map_or(true, |f| self.holds(world, f, bindings, depth + 1)) {
                            self.adds(world, body, bindings, out, depth + 1);
                        }
                        true
                    });
                }
            }
        }
    }
}

fn equal(left: &Term, right: &Term, bindings: &[(String, String)]) -> bool {
    match (resolve(left, bindings), resolve(right, bindings)) {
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
