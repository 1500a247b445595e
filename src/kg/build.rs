//! Building the knowledge graph of a lowered unit.

use crate::ir::types::ROOT_TYPE;
use crate::kg::{KnowledgeGraph, NodeId, NodeKind, Relation};
use crate::lower::domain::Domain;
use crate::lower::problem::ProblemInfo;
use crate::lower::Unit;
use crate::syntax::ast::{Cond, DomainItem, Effect, NumExpr, Term, Verdict};

/// Conditions nested deeper than this are not walked; the parser bounds nesting well below it.
const MAX_DEPTH: usize = 128;

/// Builds the graph: the domain's vocabulary, each problem's default member and the rules.
pub fn build(unit: &Unit, domain: &Domain, problems: &[ProblemInfo]) -> KnowledgeGraph {
    let mut kg = KnowledgeGraph::default();
    let mut summary = Vec::new();
    for ty in domain.types.names() {
        let node = kg.add_node(NodeKind::Type, ty);
        let supers = domain.types.direct_supers(ty);
        if supers.is_empty() && ty != ROOT_TYPE {
            let root = kg.add_node(NodeKind::Type, ROOT_TYPE);
            kg.add_edge(node, Relation::IsA, root);
        }
        for sup in supers {
            let target = kg.add_node(NodeKind::Type, sup);
            kg.add_edge(node, Relation::IsA, target);
        }
    }
    for (name, ty) in &domain.constants {
        let node = kg.add_node(NodeKind::Constant, name);
        let target = kg.add_node(NodeKind::Type, ty);
        kg.add_edge(node, Relation::HasType, target);
    }
    for name in domain.predicates.keys() {
        kg.add_node(NodeKind::Predicate, name);
    }
    if let Some((_, ast)) = &unit.domain {
        for item in &ast.items {
            match item {
                DomainItem::Action(action) => {
                    let node = kg.add_node(NodeKind::Action, &action.name.name);
                    let mut preds = Vec::new();
                    if let Some(pre) = &action.pre {
                        cond_preds(pre, &mut preds, 0);
                    }
                    let (mut adds, mut deletes) = (Vec::new(), Vec::new());
                    effect_preds(&action.effects, &mut adds, &mut deletes, &mut preds, 0);
                    link_preds(&mut kg, domain, node, Relation::Pre, &preds);
                    link_preds(&mut kg, domain, node, Relation::Adds, &adds);
                    link_preds(&mut kg, domain, node, Relation::Deletes, &deletes);
                }
                DomainItem::Auxiliary(aux) => {
                    let node = kg.add_node(NodeKind::Auxiliary, &aux.name.name);
                    if let Some(ty) = domain.auxiliaries.get(&aux.name.name) {
                        let target = kg.add_node(NodeKind::Type, ty);
                        kg.add_edge(node, Relation::HasType, target);
                    }
                    for (relation, actions) in [(Relation::Uses, &aux.using), (Relation::Shares, &aux.share)] {
                        for action in actions.iter().filter(|a| domain.actions.contains_key(&a.name)) {
                            let target = kg.add_node(NodeKind::Action, &action.name);
                            kg.add_edge(node, relation.clone(), target);
                        }
                    }
                    let mut preds = Vec::new();
                    cond_preds(&aux.prepare, &mut preds, 0);
                    link_preds(&mut kg, domain, node, Relation::Prepares, &preds);
                }
                DomainItem::Type(_) | DomainItem::Constant(_) | DomainItem::Predicate(_) => {}
            }
        }
        summary.push(format!(
            "domain `{}`: {}, {}, {}, {}",
            domain.name,
            plural(domain.types.names().filter(|t| *t != ROOT_TYPE).count(), "type", "types"),
            plural(domain.predicates.len(), "predicate", "predicates"),
            plural(domain.actions.len(), "action", "actions"),
            plural(domain.auxiliaries.len(), "auxiliary", "auxiliaries"),
        ));
    }
    for problem in problems {
        let node = kg.add_node(NodeKind::Problem, &problem.name);
        summary.push(format!("problem `{}`: {}", problem.name, plural(problem.members, "member", "members")));
        let Some(instance) = problem.instances.first() else { continue };
        for (name, ty) in &instance.objects {
            if domain.constants.contains_key(name) {
                continue;
            }
            let object = kg.add_node(NodeKind::Object, name);
            let target = kg.add_node(NodeKind::Type, ty);
            kg.add_edge(object, Relation::HasType, target);
            kg.add_edge(node, Relation::Declares, object);
        }
        // Aliases of bodies that are neither objects nor constants have no node to start from;
        // the graph holds no bodies.
        for (name, alias) in &instance.aliases {
            let source = if domain.constants.contains_key(name) {
                kg.node(NodeKind::Constant, name)
            } else {
                kg.node(NodeKind::Object, name)
            };
            if let Some(source) = source {
                let target = kg.add_node(NodeKind::Alias, alias);
                kg.add_edge(source, Relation::AliasedAs, target);
            }
        }
        let init = instance.init.iter().map(|atom| (Relation::Init(atom.pred.clone()), "init", atom));
        let goal = instance.goal.iter().map(|literal| {
            if literal.positive {
                (Relation::Goal(literal.atom.pred.clone()), "goal", &literal.atom)
            } else {
                (Relation::GoalNot(literal.atom.pred.clone()), "goal_not", &literal.atom)
            }
        });
        let facts: Vec<_> = init.chain(goal).collect();
        for (relation, section, atom) in facts {
            let pred = kg.add_node(NodeKind::Predicate, &atom.pred);
            match atom.args.as_slice() {
                [] => {
                    kg.add_edge(node, relation, pred);
                }
                [arg] => {
                    let arg = entity(&mut kg, domain, arg);
                    kg.add_edge(arg, relation, pred);
                }
                [a, b] => {
                    let a = entity(&mut kg, domain, a);
                    let b = entity(&mut kg, domain, b);
                    kg.add_edge(a, relation, b);
                }
                args => {
                    let fact = kg.add_node(NodeKind::Fact, &format!("{}/{section}/{}", problem.name, atom.text()));
                    kg.add_edge(fact, relation, pred);
                    for (position, arg) in args.iter().enumerate() {
                        let arg = entity(&mut kg, domain, arg);
                        kg.add_edge(fact, Relation::Arg(position + 1), arg);
                    }
                }
            }
        }
    }
    for (_, file) in &unit.rules {
        summary.push(format!("rules `{}`: {}", file.name.name, plural(file.rules.len(), "rule", "rules")));
        for rule in &file.rules {
            let node = kg.add_node(NodeKind::Rule, &rule.name.name);
            if domain.auxiliaries.contains_key(&rule.auxiliary.name) {
                let aux = kg.add_node(NodeKind::Auxiliary, &rule.auxiliary.name);
                let verdict = match rule.verdict {
                    Verdict::Use => "use",
                    Verdict::Avoid => "avoid",
                };
                kg.add_edge(node, Relation::Decides(verdict), aux);
            }
            let mut preds = Vec::new();
            let mut names = Vec::new();
            cond_mentions(&rule.when, &mut preds, &mut names, 0);
            link_preds(&mut kg, domain, node, Relation::Mentions, &preds);
            names.sort_unstable();
            names.dedup();
            for name in names {
                let target = if domain.constants.contains_key(name) {
                    kg.node(NodeKind::Constant, name)
                } else {
                    kg.node(NodeKind::Object, name)
                };
                if let Some(target) = target {
                    kg.add_edge(node, Relation::Mentions, target);
                }
            }
        }
    }
    kg.set_summary(summary);
    kg
}

fn plural(count: usize, one: &str, many: &str) -> String {
    format!("{count} {}", if count == 1 { one } else { many })
}

/// The node of a fact argument: a constant, else an object.
fn entity(kg: &mut KnowledgeGraph, domain: &Domain, name: &str) -> NodeId {
    if domain.constants.contains_key(name) {
        kg.add_node(NodeKind::Constant, name)
    } else {
        kg.add_node(NodeKind::Object, name)
    }
}

fn link_preds(kg: &mut KnowledgeGraph, domain: &Domain, from: NodeId, relation: Relation, preds: &[&str]) {
    let mut preds = preds.to_vec();
    preds.sort_unstable();
    preds.dedup();
    for pred in preds.into_iter().filter(|p| domain.predicates.contains_key(*p)) {
        let target = kg.add_node(NodeKind::Predicate, pred);
        kg.add_edge(from, relation.clone(), target);
    }
}

/// Every predicate a condition mentions.
pub fn cond_preds<'a>(cond: &'a Cond, out: &mut Vec<&'a str>, depth: usize) {
    let mut names = Vec::new();
    cond_mentions(cond, out, &mut names, depth);
}

/// Every predicate and every argument name (variables included) a condition mentions.
pub fn cond_mentions<'a>(cond: &'a Cond, preds: &mut Vec<&'a str>, names: &mut Vec<&'a str>, depth: usize) {
    if depth > MAX_DEPTH {
        return;
    }
    let term = |term: &'a Term, names: &mut Vec<&'a str>| {
        if let Term::Name(ident) = term {
            names.push(ident.name.as_str());
        }
    };
    match cond {
        Cond::True(_) => {}
        Cond::Atom(atom) => {
            preds.push(atom.pred.name.as_str());
            for arg in &atom.args {
                term(arg, names);
            }
        }
        Cond::Equal { left, right, .. } => {
            term(left, names);
            term(right, names);
        }
        Cond::Compare { left, right, .. } => {
            for side in [left, right] {
                match side {
                    NumExpr::Count { filter: Some(filter), .. } => cond_mentions(filter, preds, names, depth + 1),
                    NumExpr::Distance { from, to, .. } => {
                        term(from, names);
                        term(to, names);
                    }
                    NumExpr::Count { filter: None, .. } | NumExpr::Number(_) | NumExpr::Misplaced(_) => {}
                }
            }
        }
        Cond::Not(inner, _) => cond_mentions(inner, preds, names, depth + 1),
        Cond::And(items, _) | Cond::Or(items, _) => {
            for item in items {
                cond_mentions(item, preds, names, depth + 1);
            }
        }
        Cond::Quant { filter, body, .. } => {
            if let Some(filter) = filter {
                cond_mentions(filter, preds, names, depth + 1);
            }
            cond_mentions(body, preds, names, depth + 1);
        }
    }
}

/// The predicates effects add and delete; effect filters count as preconditions.
pub fn effect_preds<'a>(
    effects: &'a [Effect],
    adds: &mut Vec<&'a str>,
    deletes: &mut Vec<&'a str>,
    pre: &mut Vec<&'a str>,
    depth: usize,
) {
    if depth > MAX_DEPTH {
        return;
    }
    for effect in effects {
        match effect {
            Effect::Add(atom) => adds.push(atom.pred.name.as_str()),
            Effect::Delete(atom) => deletes.push(atom.pred.name.as_str()),
            Effect::Forall { filter, body, .. } => {
                if let Some(filter) = filter {
                    cond_preds(filter, pre, depth + 1);
                }
                effect_preds(body, adds, deletes, pre, depth + 1);
            }
        }
    }
}
