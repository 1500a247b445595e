//! Building knowledge graphs: a unit's graph from its lowered vocabulary (and, for what lowering
//! does not keep yet, its syntax tree), and a member's graph from a lowered member.
//!
//! ```text
//!  Unit + Domain + [ProblemInfo] ─► unit(..)   ─► types, constants, predicates, actions,
//!                                                 auxiliaries, rules, problems
//!  unit graph + Instance         ─► member(..) ─► + the member's objects, facts, bodies, aliases
//! ```

use crate::ir::types::ROOT_TYPE;
use crate::kg::{KnowledgeGraph, NodeId, NodeKind, Relation, Verdict};
use crate::lower::domain::Domain;
use crate::lower::problem::ProblemInfo;
use crate::lower::Unit;
use crate::model::Instance;
use crate::syntax::ast::{self, ActionDecl, Cond, DomainItem, Effect, Fact, NumExpr, ProblemFile, ProblemItem, Term};

/// Conditions nested deeper than this are not walked; the parser bounds nesting well below it.
const MAX_DEPTH: usize = 128;

/// The graph of a unit: the domain's vocabulary, the actions, auxiliaries and rules, and the
/// problems (what their `object` items and facts refer to in any member). It holds no member;
/// [`member`] adds one.
pub fn unit(unit: &Unit, domain: &Domain, problems: &[ProblemInfo]) -> KnowledgeGraph {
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
    for (name, params) in &domain.predicates {
        let node = kg.add_node(NodeKind::Predicate, name);
        link_params(&mut kg, domain, node, params);
    }
    if let Some((_, ast)) = &unit.domain {
        for item in &ast.items {
            match item {
                DomainItem::Action(action) => {
                    let node = kg.add_node(NodeKind::Action, &action.name.name);
                    if let Some(params) = domain.actions.get(&action.name.name) {
                        link_params(&mut kg, domain, node, params);
                    }
                    let body = action_body(action);
                    link_preds(&mut kg, domain, node, Relation::Pre, &body.pre.preds);
                    link_preds(&mut kg, domain, node, Relation::Adds, &body.adds);
                    link_preds(&mut kg, domain, node, Relation::Deletes, &body.deletes);
                    link_types(&mut kg, domain, node, Relation::Binds, &body.pre.types);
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
                    let mut prepare = Mentions::default();
                    prepare.cond(&aux.prepare, 0);
                    link_preds(&mut kg, domain, node, Relation::Prepares, &prepare.preds);
                    link_types(&mut kg, domain, node, Relation::Binds, &prepare.types);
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
        kg.add_node(NodeKind::Problem, &problem.name);
        summary.push(format!("problem `{}`: {}", problem.name, plural(problem.members, "member", "members")));
    }
    for (_, ast) in &unit.problems {
        let node = kg.add_node(NodeKind::Problem, &ast.name.name);
        let (mentions, declared) = problem_vocabulary(ast);
        link_preds(&mut kg, domain, node, Relation::Mentions, &mentions.preds);
        link_types(&mut kg, domain, node, Relation::Binds, &mentions.types);
        link_types(&mut kg, domain, node, Relation::DeclaresType, &declared);
    }
    for (_, file) in &unit.rules {
        summary.push(format!("rules `{}`: {}", file.name.name, plural(file.rules.len(), "rule", "rules")));
        for rule in &file.rules {
            let node = kg.add_node(NodeKind::Rule, &rule.name.name);
            if domain.auxiliaries.contains_key(&rule.auxiliary.name) {
                let aux = kg.add_node(NodeKind::Auxiliary, &rule.auxiliary.name);
                let verdict = match rule.verdict {
                    ast::Verdict::Use => Verdict::Use,
                    ast::Verdict::Avoid => Verdict::Avoid,
                };
                kg.add_edge(node, Relation::Decides(verdict), aux);
            }
            let mut when = Mentions::default();
            when.cond(&rule.when, 0);
            link_preds(&mut kg, domain, node, Relation::Mentions, &when.preds);
            link_types(&mut kg, domain, node, Relation::Binds, &when.types);
            let mut names = when.names;
            names.sort_unstable();
            names.dedup();
            for name in names {
                if let Some(target) = kg.node(NodeKind::Constant, name) {
                    kg.add_edge(node, Relation::Mentions, target);
                } else {
                    // Whether the name is an object depends on the member: `member` links it.
                    kg.rule_names.push((node, name.to_string()));
                }
            }
        }
    }
    kg.set_summary(summary);
    kg
}

/// The unit's graph with one member added: its objects, facts, bodies and aliases.
pub fn member(unit: &KnowledgeGraph, instance: &Instance) -> KnowledgeGraph {
    with_members(unit, [instance])
}

/// The unit's graph with several members added (`irsc kg` without `--scenario` adds each
/// problem's default member, see [`default_members`]). Members of one problem share its
/// `problem:` node; objects of the same name are one node.
pub fn with_members<'a>(unit: &KnowledgeGraph, members: impl IntoIterator<Item = &'a Instance>) -> KnowledgeGraph {
    let mut kg = unit.clone();
    for instance in members {
        add_member(&mut kg, instance);
    }
    kg
}

/// The default (first) member of every problem, in the problems' order.
pub fn default_members(problems: &[ProblemInfo]) -> impl Iterator<Item = &Instance> {
    problems.iter().filter_map(|problem| problem.instances.first())
}

fn add_member(kg: &mut KnowledgeGraph, instance: &Instance) {
    let problem = kg.add_node(NodeKind::Problem, &instance.problem);
    for (name, ty) in &instance.objects {
        if kg.node(NodeKind::Constant, name).is_some() {
            continue;
        }
        let object = kg.add_node(NodeKind::Object, name);
        let target = kg.add_node(NodeKind::Type, ty);
        kg.add_edge(object, Relation::HasType, target);
        kg.add_edge(problem, Relation::Declares, object);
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
                kg.add_edge(problem, relation, pred);
            }
            [arg] => {
                let arg = entity(kg, arg);
                kg.add_edge(arg, relation, pred);
            }
            [a, b] => {
                let a = entity(kg, a);
                let b = entity(kg, b);
                kg.add_edge(a, relation, b);
            }
            args => {
                let fact = kg.add_node(NodeKind::Fact, &format!("{}/{section}/{}", instance.problem, atom.text()));
                kg.add_edge(fact, relation, pred);
                for (position, arg) in args.iter().enumerate() {
                    let arg = entity(kg, arg);
                    kg.add_edge(fact, Relation::Arg(position + 1), arg);
                }
            }
        }
    }
    for body in &instance.bodies {
        let node = kg.add_node(NodeKind::Body, &body.name);
        if let Some(owner) = named(kg, &body.name) {
            kg.add_edge(owner, Relation::HasBody, node);
        }
        if let Some(below) = &body.on {
            let below = kg.add_node(NodeKind::Body, below);
            kg.add_edge(node, Relation::RestsOn, below);
        }
    }
    for (name, alias) in &instance.aliases {
        let source = named(kg, name).or_else(|| kg.node(NodeKind::Body, name));
        if let Some(source) = source {
            let target = kg.add_node(NodeKind::Alias, alias);
            kg.add_edge(source, Relation::AliasedAs, target);
        }
    }
    let pending: Vec<(NodeId, String)> = kg.rule_names.clone();
    for (rule, name) in pending {
        if let Some(target) = kg.node(NodeKind::Object, &name) {
            kg.add_edge(rule, Relation::Mentions, target);
        }
    }
}

fn plural(count: usize, one: &str, many: &str) -> String {
    format!("{count} {}", if count == 1 { one } else { many })
}

/// The constant, else the object, of this name if the graph has one.
fn named(kg: &KnowledgeGraph, name: &str) -> Option<NodeId> {
    kg.node(NodeKind::Constant, name).or_else(|| kg.node(NodeKind::Object, name))
}

/// The node of a fact argument: a constant, else an object.
fn entity(kg: &mut KnowledgeGraph, name: &str) -> NodeId {
    match kg.node(NodeKind::Constant, name) {
        Some(constant) => constant,
        None => kg.add_node(NodeKind::Object, name),
    }
}

/// `argN` edges from a predicate or action to the types of its parameters.
fn link_params(kg: &mut KnowledgeGraph, domain: &Domain, from: NodeId, params: &[(String, String)]) {
    for (position, (_, ty)) in params.iter().enumerate() {
        if domain.types.contains(ty) {
            let target = kg.add_node(NodeKind::Type, ty);
            kg.add_edge(from, Relation::Arg(position + 1), target);
        }
    }
}

/// Edges to the declared predicates among `preds`; unknown names get none (lowering reports them).
fn link_preds(kg: &mut KnowledgeGraph, domain: &Domain, from: NodeId, relation: Relation, preds: &[&str]) {
    let mut preds = preds.to_vec();
    preds.sort_unstable();
    preds.dedup();
    for pred in preds.into_iter().filter(|p| domain.predicates.contains_key(*p)) {
        let target = kg.add_node(NodeKind::Predicate, pred);
        kg.add_edge(from, relation.clone(), target);
    }
}

/// Edges to the declared types among `types`; unknown names get none (lowering reports them).
fn link_types(kg: &mut KnowledgeGraph, domain: &Domain, from: NodeId, relation: Relation, types: &[&str]) {
    let mut types = types.to_vec();
    types.sort_unstable();
    types.dedup();
    for ty in types.into_iter().filter(|t| domain.types.contains(t)) {
        let target = kg.add_node(NodeKind::Type, ty);
        kg.add_edge(from, relation.clone(), target);
    }
}

/// What an action's body refers to.
#[derive(Default)]
struct ActionBody<'a> {
    /// The precondition and effect filters: their predicates and quantified variables' types.
    pre: Mentions<'a>,
    adds: Vec<&'a str>,
    deletes: Vec<&'a str>,
}

/// What an action's precondition and effects mention. This walks the syntax tree because
/// lowering keeps only the action's parameters today; the typed IR of actions (resolved
/// preconditions and effects) replaces this function, and nothing else here reads an action's
/// body.
fn action_body(action: &ActionDecl) -> ActionBody<'_> {
    let mut body = ActionBody::default();
    if let Some(pre) = &action.pre {
        body.pre.cond(pre, 0);
    }
    body.pre.effects(&action.effects, &mut body.adds, &mut body.deletes, 0);
    body
}

/// What a problem's items refer to in any member: the predicates of its facts (`forall` bodies
/// and filters included) and the types its variables quantify over, then the types its `object`
/// items declare. Read from the syntax tree because a lowered member holds only its own
/// expansion, and a fact or object a member does not expand still refers to its predicate or type.
fn problem_vocabulary(ast: &ProblemFile) -> (Mentions<'_>, Vec<&str>) {
    let mut mentions = Mentions::default();
    let mut declared = Vec::new();
    for item in &ast.items {
        match item {
            ProblemItem::Object(decl) => declared.push(decl.ty.name.as_str()),
            ProblemItem::Init(decl) | ProblemItem::Goal(decl) => {
                for fact in &decl.facts {
                    match fact {
                        Fact::Atom(atom) => mentions.preds.push(atom.pred.name.as_str()),
                        Fact::Forall { vars, filter, body, .. } => {
                            mentions.preds.push(body.pred.name.as_str());
                            mentions.types.extend(vars.iter().map(|v| v.ty.name.as_str()));
                            if let Some(filter) = filter {
                                mentions.cond(filter, 0);
                            }
                        }
                    }
                }
            }
            ProblemItem::Param(_) | ProblemItem::Body(_) | ProblemItem::Robot(_) | ProblemItem::Alias(_) => {}
        }
    }
    (mentions, declared)
}

/// The predicates, argument names (variables included) and quantified variables' types a
/// condition mentions.
#[derive(Default)]
struct Mentions<'a> {
    preds: Vec<&'a str>,
    names: Vec<&'a str>,
    types: Vec<&'a str>,
}

impl<'a> Mentions<'a> {
    fn term(&mut self, term: &'a Term) {
        if let Term::Name(ident) = term {
            self.names.push(ident.name.as_str());
        }
    }

    fn cond(&mut self, cond: &'a Cond, depth: usize) {
        if depth > MAX_DEPTH {
            return;
        }
        match cond {
            Cond::True(_) => {}
            Cond::Atom(atom) => {
                self.preds.push(atom.pred.name.as_str());
                for arg in &atom.args {
                    self.term(arg);
                }
            }
            Cond::Equal { left, right, .. } => {
                self.term(left);
                self.term(right);
            }
            Cond::Compare { left, right, .. } => {
                for side in [left, right] {
                    match side {
                        NumExpr::Count { vars, filter, .. } => {
                            self.types.extend(vars.iter().map(|v| v.ty.name.as_str()));
                            if let Some(filter) = filter {
                                self.cond(filter, depth + 1);
                            }
                        }
                        NumExpr::Distance { from, to, .. } => {
                            self.term(from);
                            self.term(to);
                        }
                        NumExpr::Number(_) | NumExpr::Misplaced(_) => {}
                    }
                }
            }
            Cond::Not(inner, _) => self.cond(inner, depth + 1),
            Cond::And(items, _) | Cond::Or(items, _) => {
                for item in items {
                    self.cond(item, depth + 1);
                }
            }
            Cond::Quant { vars, filter, body, .. } => {
                self.types.extend(vars.iter().map(|v| v.ty.name.as_str()));
                if let Some(filter) = filter {
                    self.cond(filter, depth + 1);
                }
                self.cond(body, depth + 1);
            }
        }
    }

    /// The predicates effects add and delete; effect filters and `forall` variables count as
    /// the precondition's.
    fn effects(&mut self, effects: &'a [Effect], adds: &mut Vec<&'a str>, deletes: &mut Vec<&'a str>, depth: usize) {
        if depth > MAX_DEPTH {
            return;
        }
        for effect in effects {
            match effect {
                Effect::Add(atom) => adds.push(atom.pred.name.as_str()),
                Effect::Delete(atom) => deletes.push(atom.pred.name.as_str()),
                Effect::Forall { vars, filter, body, .. } => {
                    self.types.extend(vars.iter().map(|v| v.ty.name.as_str()));
                    if let Some(filter) = filter {
                        self.cond(filter, depth + 1);
                    }
                    self.effects(body, adds, deletes, depth + 1);
                }
            }
        }
    }
}

/// The predicates effects add and delete; the predicates of effect filters go to `pre`.
pub fn effect_preds<'a>(
    effects: &'a [Effect],
    adds: &mut Vec<&'a str>,
    deletes: &mut Vec<&'a str>,
    pre: &mut Vec<&'a str>,
    depth: usize,
) {
    let mut mentions = Mentions::default();
    mentions.effects(effects, adds, deletes, depth);
    pre.extend(mentions.preds);
}
