//! Building knowledge graphs: a unit's graph from its lowered vocabulary and IR (and, for what
//! lowering does not keep, the rule files' and problems' syntax trees), and a member's graph from
//! a lowered member.
//!
//! ```text
//!  Unit + Lowered                ─► unit(..)   ─► types, constants, predicates, actions,
//!                                                 auxiliaries, rules, problems
//!  unit graph + Instance         ─► member(..) ─► + the member's objects, facts, bodies, aliases
//! ```

use crate::ir;
use crate::ir::types::ROOT_TYPE;
use crate::kg::{KnowledgeGraph, NodeId, NodeKind, Relation, Verdict};
use crate::lower::problem::ProblemInfo;
use crate::lower::vocab::Domain;
use crate::lower::{Lowered, Unit};
use crate::model::Instance;
use crate::syntax::ast::{self, Cond, Fact, NumExpr, ProblemFile, ProblemItem, Term};

/// Conditions nested deeper than this are not walked; the parser bounds nesting well below it.
const MAX_DEPTH: usize = 128;

/// The graph of a unit: the domain's vocabulary, the actions, auxiliaries and rules, and the
/// problems (what their `object` items and facts refer to in any member). It holds no member;
/// [`member`] adds one.
pub fn unit(unit: &Unit, lowered: &Lowered) -> KnowledgeGraph {
    let (domain, problems) = (&lowered.domain, lowered.problems.as_slice());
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
    if unit.domain.is_some() {
        let ir = &lowered.ir;
        for action in &ir.actions {
            let node = kg.add_node(NodeKind::Action, &action.name);
            if let Some(params) = domain.actions.get(&action.name) {
                link_params(&mut kg, domain, node, params);
            }
            let body = action_body(ir, action);
            link_preds(&mut kg, domain, node, Relation::Pre, &body.pre.preds);
            link_preds(&mut kg, domain, node, Relation::Adds, &body.adds);
            link_preds(&mut kg, domain, node, Relation::Deletes, &body.deletes);
            link_types(&mut kg, domain, node, Relation::Binds, &body.pre.types);
        }
        for aux in &ir.auxiliaries {
            let node = kg.add_node(NodeKind::Auxiliary, &aux.name);
            if let Some(ty) = domain.auxiliaries.get(&aux.name) {
                let target = kg.add_node(NodeKind::Type, ty);
                kg.add_edge(node, Relation::HasType, target);
            }
            let using = aux.using.as_deref().unwrap_or(&[]);
            for (relation, actions) in [(Relation::Uses, using), (Relation::Shares, aux.share.as_slice())] {
                for action in actions.iter().filter_map(|id| ir.action(*id)) {
                    let target = kg.add_node(NodeKind::Action, &action.name);
                    kg.add_edge(node, relation.clone(), target);
                }
            }
            let mut prepare = IrMentions::new(ir);
            prepare.cond(&aux.prepare, 0);
            link_preds(&mut kg, domain, node, Relation::Prepares, &prepare.preds);
            link_types(&mut kg, domain, node, Relation::Binds, &prepare.types);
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

/// The default (first) member of every problem, in the problems' order, built on demand (with
/// or without errors: the graph shows what resolved).
pub fn default_members(problems: &[ProblemInfo]) -> Vec<Instance> {
    problems.iter().filter_map(|problem| problem.build(0).map(|(instance, _)| instance)).collect()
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
        if let Some(owner) = body.object.as_deref().and_then(|object| named(kg, object)) {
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
struct ActionBody<'a> {
    /// The precondition and effect filters: their predicates and quantified variables' types.
    pre: IrMentions<'a>,
    adds: Vec<&'a str>,
    deletes: Vec<&'a str>,
}

/// What a lowered action's precondition and effects mention.
fn action_body<'a>(ir: &'a ir::Domain, action: &'a ir::Action) -> ActionBody<'a> {
    let mut body = ActionBody { pre: IrMentions::new(ir), adds: Vec::new(), deletes: Vec::new() };
    body.pre.cond(&action.pre, 0);
    body.pre.effects(&action.effects, &mut body.adds, &mut body.deletes, 0);
    body
}

/// The predicates and quantified variables' types a lowered condition or effect list mentions.
struct IrMentions<'a> {
    ir: &'a ir::Domain,
    preds: Vec<&'a str>,
    types: Vec<&'a str>,
}

impl<'a> IrMentions<'a> {
    fn new(ir: &'a ir::Domain) -> IrMentions<'a> {
        IrMentions { ir, preds: Vec::new(), types: Vec::new() }
    }

    fn cond(&mut self, cond: &'a ir::Cond, depth: usize) {
        if depth > MAX_DEPTH {
            return;
        }
        match cond {
            ir::Cond::True(_) | ir::Cond::Equal { .. } => {}
            ir::Cond::Atom(atom) => self.preds.push(self.ir.pred_name(atom.pred)),
            ir::Cond::Compare { left, right, .. } => {
                for side in [left, right] {
                    if let ir::Num::Count { vars, filter, .. } = &**side {
                        self.types.extend(vars.iter().map(|v| &*v.ty));
                        if let Some(filter) = filter {
                            self.cond(filter, depth + 1);
                        }
                    }
                }
            }
            ir::Cond::Not(inner, _) => self.cond(inner, depth + 1),
            ir::Cond::And(items, _) | ir::Cond::Or(items, _) => {
                for item in items {
                    self.cond(item, depth + 1);
                }
            }
            ir::Cond::Quant { vars, filter, body, .. } => {
                self.types.extend(vars.iter().map(|v| &*v.ty));
                if let Some(filter) = filter {
                    self.cond(filter, depth + 1);
                }
                self.cond(body, depth + 1);
            }
        }
    }

    /// The predicates effects add and delete; effect filters and `forall` variables count as
    /// the precondition's.
    fn effects(
        &mut self,
        effects: &'a [ir::Effect],
        adds: &mut Vec<&'a str>,
        deletes: &mut Vec<&'a str>,
        depth: usize,
    ) {
        if depth > MAX_DEPTH {
            return;
        }
        for effect in effects {
            match effect {
                ir::Effect::Add(atom) => adds.push(self.ir.pred_name(atom.pred)),
                ir::Effect::Delete(atom) => deletes.push(self.ir.pred_name(atom.pred)),
                ir::Effect::Forall { vars, filter, body, .. } => {
                    self.types.extend(vars.iter().map(|v| &*v.ty));
                    if let Some(filter) = filter {
                        self.cond(filter, depth + 1);
                    }
                    self.effects(body, adds, deletes, depth + 1);
                }
            }
        }
    }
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
            ProblemItem::Param(_)
            | ProblemItem::Body(_)
            | ProblemItem::Robot(_)
            | ProblemItem::Alias(_)
            | ProblemItem::Abstract(_) => {}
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
}
