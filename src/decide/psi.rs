//! The sub-goal sequence Ψ: each used auxiliary object's `prepare` condition grounded on the
//! member, its share of the goal, and the final goal.

use serde::Serialize;

use crate::lower::eval::World;
use crate::lower::Domain;
use crate::model::Instance;
use crate::syntax::ast::{self, Cond, Quantifier, Term};

/// Conditions nested deeper than this ground to false; the parser bounds nesting well below it.
const MAX_DEPTH: usize = 128;

/// Quantifiers expanding to more bindings than this stop early (a guard against runaway members).
const MAX_BINDINGS: usize = 100_000;

/// A ground literal of a sub-goal: `on(tray, obj0)` or, negated, `not on(tray, obj0)`.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize)]
pub struct Literal {
    pub positive: bool,
    pub pred: String,
    pub args: Vec<String>,
}

impl Literal {
    /// `on(tray, obj0)` / `not on(tray, obj0)`.
    pub fn text(&self) -> String {
        let atom = format!("{}({})", self.pred, self.args.join(", "));
        if self.positive {
            atom
        } else {
            format!("not {atom}")
        }
    }
}

/// A `prepare` condition with its quantifiers expanded over the member's objects and its
/// `init`/`goal` atoms, comparisons and equalities evaluated on the member.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "lowercase", tag = "kind", content = "of")]
pub enum GroundCond {
    True,
    False,
    Lit(Literal),
    And(Vec<GroundCond>),
    Or(Vec<GroundCond>),
}

impl GroundCond {
    /// The literals of a plain conjunction, or `None` when the condition has a disjunction (an
    /// `exists` or `or` over state facts) or is unsatisfiable.
    pub fn literals(&self) -> Option<Vec<Literal>> {
        match self {
            GroundCond::True => Some(Vec::new()),
            GroundCond::False | GroundCond::Or(_) => None,
            GroundCond::Lit(literal) => Some(vec![literal.clone()]),
            GroundCond::And(items) => {
                let mut out = Vec::new();
                for item in items {
                    out.extend(item.literals()?);
                }
                Some(out)
            }
        }
    }

    /// The condition as text: literals joined by `and`/`or`, disjunctions parenthesised.
    pub fn text(&self) -> String {
        match self {
            GroundCond::True => "true".to_string(),
            GroundCond::False => "false".to_string(),
            GroundCond::Lit(literal) => literal.text(),
            GroundCond::And(items) => items
                .iter()
                .map(|i| if matches!(i, GroundCond::Or(_)) { format!("({})", i.text()) } else { i.text() })
                .collect::<Vec<_>>()
                .join(", "),
            GroundCond::Or(items) => items.iter().map(GroundCond::text).collect::<Vec<_>>().join(" or "),
        }
    }

    fn and(items: Vec<GroundCond>) -> GroundCond {
        let mut out = Vec::new();
        for item in items {
            match item {
                GroundCond::True => {}
                GroundCond::False => return GroundCond::False,
                GroundCond::And(inner) => out.extend(inner),
                other => out.push(other),
            }
        }
        if out.len() <= 1 {
            out.pop().unwrap_or(GroundCond::True)
        } else {
            GroundCond::And(out)
        }
    }

    fn or(items: Vec<GroundCond>) -> GroundCond {
        let mut out = Vec::new();
        for item in items {
            match item {
                GroundCond::False => {}
                GroundCond::True => return GroundCond::True,
                GroundCond::Or(inner) => out.extend(inner),
                other => out.push(other),
            }
        }
        if out.len() <= 1 {
            out.pop().unwrap_or(GroundCond::False)
        } else {
            GroundCond::Or(out)
        }
    }

    fn negate(self) -> GroundCond {
        match self {
            GroundCond::True => GroundCond::False,
            GroundCond::False => GroundCond::True,
            GroundCond::Lit(literal) => GroundCond::Lit(Literal { positive: !literal.positive, ..literal }),
            GroundCond::And(items) => GroundCond::or(items.into_iter().map(GroundCond::negate).collect()),
            GroundCond::Or(items) => GroundCond::and(items.into_iter().map(GroundCond::negate).collect()),
        }
    }
}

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
    pub cond: GroundCond,
    /// The ground literals when the sub-goal is a plain conjunction.
    pub literals: Option<Vec<Literal>>,
    /// The action subset; `None` means every action of the domain.
    pub actions: Option<Vec<String>>,
}

/// Ψ for the used objects, in order: `prepare_i` then `share_i` per object, where `share_i` is
/// the final-goal literals naming an object of `prepare_i` and the last `share` is the whole goal.
pub fn sub_goals(
    used: &[(&ast::AuxiliaryDecl, String)],
    domain: &Domain,
    instance: &Instance,
    world: &World<'_>,
) -> Vec<SubGoal> {
    let goal: Vec<Literal> = instance
        .goal
        .iter()
        .map(|l| Literal { positive: l.positive, pred: l.atom.pred.clone(), args: l.atom.args.clone() })
        .collect();
    let mut out = Vec::new();
    if used.is_empty() {
        out.push(literal_goal(SubGoalKind::Goal, None, None, goal));
        return out;
    }
    for (index, (decl, object)) in used.iter().enumerate() {
        let mut bindings = vec![(decl.var.name.name.clone(), object.clone())];
        let mut budget = MAX_BINDINGS;
        let cond = ground(&decl.prepare, &mut bindings, domain, world, &mut budget, 0);
        let actions =
            if decl.using.is_empty() { None } else { Some(decl.using.iter().map(|a| a.name.clone()).collect()) };
        let literals = cond.literals();
        let names: Vec<String> = literals
            .iter()
            .flatten()
            .flat_map(|l| l.args.iter().cloned())
            .filter(|a| a != object && !domain.constants.contains_key(a))
            .collect();
        out.push(SubGoal {
            kind: SubGoalKind::Prepare,
            auxiliary: Some(decl.name.name.clone()),
            object: Some(object.clone()),
            text: cond.text(),
            cond,
            literals,
            actions,
        });
        let share = if index + 1 == used.len() {
            goal.clone()
        } else {
            goal.iter().filter(|l| l.args.iter().any(|a| names.contains(a))).cloned().collect()
        };
        out.push(literal_goal(SubGoalKind::Share, Some(decl.name.name.clone()), Some(object.clone()), share));
    }
    out
}

fn literal_goal(
    kind: SubGoalKind,
    auxiliary: Option<String>,
    object: Option<String>,
    literals: Vec<Literal>,
) -> SubGoal {
    let cond = GroundCond::and(literals.iter().cloned().map(GroundCond::Lit).collect());
    SubGoal { kind, auxiliary, object, text: cond.text(), cond, literals: Some(literals), actions: None }
}

/// The name a term stands for under the bindings (innermost last); `None` for `_`.
fn resolve(term: &Term, bindings: &[(String, String)]) -> Option<String> {
    match term {
        Term::Name(ident) => Some(
            bindings
                .iter()
                .rev()
                .find(|(v, _)| *v == ident.name)
                .map_or_else(|| ident.name.clone(), |(_, o)| o.clone()),
        ),
        Term::Wildcard(_) => None,
    }
}

fn ground(
    cond: &Cond,
    bindings: &mut Vec<(String, String)>,
    domain: &Domain,
    world: &World<'_>,
    budget: &mut usize,
    depth: usize,
) -> GroundCond {
    if depth > MAX_DEPTH {
        return GroundCond::False;
    }
    let static_value = |bindings: &mut Vec<(String, String)>| {
        if world.holds(cond, bindings) {
            GroundCond::True
        } else {
            GroundCond::False
        }
    };
    match cond {
        Cond::True(_) => GroundCond::True,
        Cond::Atom(atom) if atom.qualifier.is_some() => static_value(bindings),
        Cond::Atom(atom) => {
            // A `_` argument of a fact to achieve stands for any object of the parameter's type.
            let params = domain.predicates.get(&atom.pred.name);
            let mut choices: Vec<Vec<String>> = Vec::new();
            for (position, term) in atom.args.iter().enumerate() {
                match resolve(term, bindings) {
                    Some(name) => choices.push(vec![name]),
                    None => {
                        let ty = params.and_then(|p| p.get(position)).map_or("object", |(_, t)| t.as_str());
                        choices.push(world.objects_of(ty).iter().map(|o| o.to_string()).collect());
                    }
                }
            }
            let mut alternatives = Vec::new();
            for args in product(&choices, budget) {
                alternatives.push(GroundCond::Lit(Literal { positive: true, pred: atom.pred.name.clone(), args }));
            }
            GroundCond::or(alternatives)
        }
        Cond::Equal { .. } | Cond::Compare { .. } => static_value(bindings),
        Cond::Not(inner, _) => ground(inner, bindings, domain, world, budget, depth + 1).negate(),
        Cond::And(items, _) => {
            GroundCond::and(items.iter().map(|i| ground(i, bindings, domain, world, budget, depth + 1)).collect())
        }
        Cond::Or(items, _) => {
            GroundCond::or(items.iter().map(|i| ground(i, bindings, domain, world, budget, depth + 1)).collect())
        }
        Cond::Quant { quant, vars, filter, body, .. } => {
            let choices: Vec<Vec<String>> =
                vars.iter().map(|v| world.objects_of(&v.ty.name).iter().map(|o| o.to_string()).collect()).collect();
            let mut parts = Vec::new();
            for values in product(&choices, budget) {
                let before = bindings.len();
                bindings.extend(vars.iter().map(|v| v.name.name.clone()).zip(values));
                // The filter selects bindings on the member (its `init`/`goal` atoms), so it is
                // evaluated, not grounded.
                let passes = filter.as_ref().map_or(true, |f| world.holds(f, bindings));
                if passes {
                    parts.push(ground(body, bindings, domain, world, budget, depth + 1));
                }
                bindings.truncate(before);
            }
            match quant {
                Quantifier::Forall => GroundCond::and(parts),
                Quantifier::Exists => GroundCond::or(parts),
            }
        }
    }
}

/// Every combination of one choice per position, in order, while `budget` lasts (each partial
/// combination built costs one); only complete combinations are returned.
fn product(choices: &[Vec<String>], budget: &mut usize) -> Vec<Vec<String>> {
    let mut out: Vec<Vec<String>> = vec![Vec::new()];
    for (level, options) in choices.iter().enumerate() {
        let mut next = Vec::new();
        for prefix in &out {
            for option in options {
                if *budget == 0 {
                    return if level + 1 == choices.len() { next } else { Vec::new() };
                }
                *budget -= 1;
                let mut combination = prefix.clone();
                combination.push(option.clone());
                next.push(combination);
            }
        }
        out = next;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::product;

    fn names(list: &[&str]) -> Vec<String> {
        list.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn product_enumerates_in_order_and_never_returns_partial_combinations() {
        let choices = vec![names(&["a", "b"]), names(&["x", "y"])];
        let mut budget = 100;
        let all = product(&choices, &mut budget);
        assert_eq!(all, vec![names(&["a", "x"]), names(&["a", "y"]), names(&["b", "x"]), names(&["b", "y"])]);
        // Two partial combinations exhaust the budget on the first level: nothing complete is built.
        let mut budget = 2;
        assert!(product(&choices, &mut budget).is_empty());
        // On the last level the complete combinations built so far are kept.
        let mut budget = 5;
        assert_eq!(product(&choices, &mut budget), vec![names(&["a", "x"]), names(&["a", "y"]), names(&["b", "x"])]);
    }
}
