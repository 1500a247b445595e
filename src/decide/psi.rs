//! The sub-goal sequence Ψ: each used auxiliary object's `prepare` condition grounded on the
//! member, its share of the goal, and the final goal.

use serde::Serialize;

use crate::ir;
use crate::ir::enumerate::{each_combination, Enumerated, Overflow};
use crate::lower::eval::{slot_value, Env, World};
use crate::model::{Formula, GroundAtom, Instance, Literal};
use crate::syntax::ast::Quantifier;

/// Conditions nested deeper than this ground to false; the parser bounds nesting well below it.
const MAX_DEPTH: usize = 128;

/// A `prepare` condition grounding to more literals and bindings than this is an overflow.
const MAX_BINDINGS: usize = 100_000;

/// Which part of Ψ a sub-goal is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum SubGoalKind {
    /// Bring the auxiliary object into its prepared state (`prepare`), with the `using` actions.
    Prepare,
    /// Deliver through the auxiliary object (the `share` phase), with every action.
    Share,
    /// The member's goal when no auxiliary object is used.
    Goal,
}

impl SubGoalKind {
    /// `prepare`, `share` or `goal`.
    pub fn as_str(self) -> &'static str {
        match self {
            SubGoalKind::Prepare => "prepare",
            SubGoalKind::Share => "share",
            SubGoalKind::Goal => "goal",
        }
    }
}

/// One sub-goal of Ψ.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SubGoal {
    pub kind: SubGoalKind,
    /// The auxiliary declaration and object this sub-goal belongs to (`None` for the plain goal).
    pub auxiliary: Option<String>,
    pub object: Option<String>,
    /// The sub-goal as text, e.g. `on(tray, obj0), on(tray, obj1)`.
    pub text: String,
    /// The sub-goal's formula: literals under `and`/`or`, negation kept in the literals.
    pub cond: Formula<Literal>,
    /// The ground literals when the sub-goal is a plain conjunction.
    pub literals: Option<Vec<Literal>>,
    /// The action subset; `None` means every action of the domain.
    pub actions: Option<Vec<String>>,
}

/// Ψ for the used objects, in order: `prepare_i` then `share_i` per object, where `share_i` is
/// the final-goal literals naming an object of `prepare_i` and the last `share` is the whole goal.
pub fn sub_goals(
    used: &[(&ir::Auxiliary, String)],
    domain: &ir::Domain,
    instance: &Instance,
    world: &World<'_>,
) -> Vec<SubGoal> {
    let goal: Vec<Literal> = instance.goal.iter().map(|l| l.literal.clone()).collect();
    let mut out = Vec::new();
    if used.is_empty() {
        out.push(literal_goal(SubGoalKind::Goal, None, None, goal));
        return out;
    }
    for (index, (auxiliary, object)) in used.iter().enumerate() {
        let mut env: Env<'_> = vec![object.as_str()];
        let mut budget = MAX_BINDINGS;
        // A sub-goal too large to ground is unreachable, and says so in its text, rather than
        // being planned as a part of itself.
        let (cond, text) = match ground(&auxiliary.prepare, &mut env, domain, world, &mut budget, 0) {
            Ok(cond) => {
                let text = cond.text();
                (cond, text)
            }
            Err(overflow) => {
                (Formula::False, format!("false (the sub-goal grounds to more than {} literals)", overflow.limit))
            }
        };
        let actions = auxiliary
            .using
            .as_ref()
            .map(|ids| ids.iter().filter_map(|id| domain.action(*id).map(|a| a.name.clone())).collect::<Vec<String>>());
        let literals = cond.literals();
        let names: Vec<String> = literals
            .iter()
            .flatten()
            .flat_map(|l| l.atom.args.iter().cloned())
            .filter(|a| a != object && !domain.constants.iter().any(|(c, _)| c == a))
            .collect();
        out.push(SubGoal {
            kind: SubGoalKind::Prepare,
            auxiliary: Some(auxiliary.name.clone()),
            object: Some(object.clone()),
            text,
            cond,
            literals,
            actions,
        });
        let share = if index + 1 == used.len() {
            goal.clone()
        } else {
            goal.iter().filter(|l| l.atom.args.iter().any(|a| names.contains(a))).cloned().collect()
        };
        out.push(literal_goal(SubGoalKind::Share, Some(auxiliary.name.clone()), Some(object.clone()), share));
    }
    out
}

fn literal_goal(
    kind: SubGoalKind,
    auxiliary: Option<String>,
    object: Option<String>,
    literals: Vec<Literal>,
) -> SubGoal {
    let cond = Formula::and(literals.iter().cloned().map(Formula::Atom).collect());
    SubGoal { kind, auxiliary, object, text: cond.text(), cond, literals: Some(literals), actions: None }
}

/// Grounds a `prepare` condition: bare atoms become literals to achieve, everything the member
/// decides (`init`/`goal` atoms, comparisons, equalities, quantifier filters) is evaluated.
/// `budget` bounds the literals and bindings built over the whole condition.
fn ground<'e>(
    cond: &'e ir::Cond,
    env: &mut Env<'e>,
    domain: &ir::Domain,
    world: &World<'e>,
    budget: &mut usize,
    depth: usize,
) -> Result<Formula<Literal>, Overflow> {
    if depth > MAX_DEPTH {
        return Ok(Formula::False);
    }
    let static_value = |env: &mut Env<'e>| -> Result<Formula<Literal>, Overflow> {
        Ok(if world.truth(domain, cond, env)? { Formula::True } else { Formula::False })
    };
    Ok(match cond {
        ir::Cond::True(_) => Formula::True,
        ir::Cond::Atom(atom) if atom.qualifier.is_some() => static_value(env)?,
        ir::Cond::Atom(atom) => {
            // A `_` argument of a fact to achieve stands for any object of the parameter's type.
            let params = domain.predicate(atom.pred).map(|p| p.params.as_slice()).unwrap_or_default();
            let mut choices: Vec<Vec<&'e str>> = Vec::new();
            for (position, term) in atom.args.iter().enumerate() {
                match slot_value(term, env) {
                    Some(name) => choices.push(vec![name]),
                    None => {
                        let ty = params.get(position).map_or(ir::ROOT_TYPE, |p| &*p.ty);
                        choices.push(world.objects_of(ty).to_vec());
                    }
                }
            }
            let domains: Vec<&[&'e str]> = choices.iter().map(Vec::as_slice).collect();
            let pred = domain.pred_name(atom.pred).to_string();
            let mut alternatives = Vec::new();
            let end = each_combination(&domains, *budget, &mut |picked| {
                let args = picked.iter().map(|name| name.to_string()).collect();
                alternatives
                    .push(Formula::Atom(Literal { positive: true, atom: GroundAtom { pred: pred.clone(), args } }));
                true
            });
            spend(budget, alternatives.len(), end)?;
            Formula::or(alternatives)
        }
        ir::Cond::Equal { .. } | ir::Cond::Compare { .. } => static_value(env)?,
        ir::Cond::Not(inner, _) => ground(inner, env, domain, world, budget, depth + 1)?.negate(),
        ir::Cond::And(items, _) => {
            let mut parts = Vec::new();
            for item in items {
                parts.push(ground(item, env, domain, world, budget, depth + 1)?);
            }
            Formula::and(parts)
        }
        ir::Cond::Or(items, _) => {
            let mut parts = Vec::new();
            for item in items {
                parts.push(ground(item, env, domain, world, budget, depth + 1)?);
            }
            Formula::or(parts)
        }
        ir::Cond::Quant { quant, vars, first_slot, filter, body, .. } => {
            let domains: Vec<&[&'e str]> = vars.iter().map(|v| world.objects_of(&v.ty)).collect();
            let base = *first_slot as usize;
            let mut parts = Vec::new();
            let mut failure = None;
            let mut visited = 0usize;
            let end = each_combination(&domains, *budget, &mut |objects| {
                visited += 1;
                env.truncate(base);
                env.extend(objects.iter().copied());
                // The filter selects bindings on the member (its `init`/`goal` atoms), so it is
                // evaluated, not grounded.
                let step = (|| {
                    let passes = match filter {
                        Some(f) => world.truth(domain, f, env)?,
                        None => true,
                    };
                    if passes {
                        parts.push(ground(body, env, domain, world, budget, depth + 1)?);
                    }
                    Ok(())
                })();
                match step {
                    Ok(()) => true,
                    Err(overflow) => {
                        failure = Some(overflow);
                        false
                    }
                }
            });
            env.truncate(base);
            if let Some(overflow) = failure {
                return Err(overflow);
            }
            spend(budget, visited, end)?;
            match quant {
                Quantifier::Forall => Formula::and(parts),
                Quantifier::Exists => Formula::or(parts),
            }
        }
    })
}

/// Takes `used` off the budget; an enumeration that hit the budget is an overflow.
fn spend(budget: &mut usize, used: usize, end: Enumerated) -> Result<(), Overflow> {
    if end == Enumerated::Overflow {
        return Err(Overflow { limit: MAX_BINDINGS });
    }
    *budget = budget.saturating_sub(used);
    Ok(())
}
