//! AST to IR: resolves the names of a checked domain and its rule files into [`crate::ir`].
//!
//! This pass runs after the resolver (`lower::cond`) has reported every error, so it never
//! reports anything itself: a name the resolver rejected lowers to something that never holds
//! (an atom over an unknown predicate becomes an empty disjunction, an effect on one is dropped)
//! and the unit is not planned anyway, because it has errors.

use std::sync::Arc;

use crate::fmt::cond_text;
use crate::ir::types::ROOT_TYPE;
use crate::ir::{self, ActionId, Param};
use crate::lower::roles;
use crate::lower::vocab::Domain as Vocabulary;
use crate::source::SourceFile;
use crate::syntax::ast::{self, DomainItem, Quantifier};

/// Conditions and effects nested deeper than this lower to `false` (or are dropped); the parser
/// bounds nesting well below it.
const MAX_DEPTH: usize = 128;

/// Lowers a domain file whose vocabulary has been resolved.
pub fn domain_to_ir(ast: &ast::DomainFile, vocab: &Vocabulary) -> ir::Domain {
    let mut domain = ir::Domain::new(&ast.name.name);
    domain.types = vocab.types.clone();
    let mut names = Names::default();
    for item in &ast.items {
        match item {
            DomainItem::Predicate(decl) => {
                if domain.pred_id(&decl.name.name).is_none() {
                    let params = params_of(vocab.predicates.get(&decl.name.name), &decl.params, &mut names);
                    domain.declare_pred(&decl.name.name, params, decl.name.span);
                }
            }
            DomainItem::Constant(decl) => {
                if !domain.constants.iter().any(|(n, _)| *n == decl.name.name) {
                    let ty = vocab.constants.get(&decl.name.name).cloned().unwrap_or_else(|| ROOT_TYPE.to_string());
                    domain.constants.push((decl.name.name.clone(), ty));
                }
            }
            DomainItem::Type(_) | DomainItem::Action(_) | DomainItem::Auxiliary(_) => {}
        }
    }
    for item in &ast.items {
        if let DomainItem::Action(decl) = item {
            if domain.action_named(&decl.name.name).is_none() {
                let action = action_to_ir(decl, vocab, &domain);
                domain.actions.push(action);
            }
        }
    }
    for item in &ast.items {
        if let DomainItem::Auxiliary(decl) = item {
            if domain.auxiliary_named(&decl.name.name).is_none() {
                let auxiliary = auxiliary_to_ir(decl, vocab, &domain);
                domain.auxiliaries.push(auxiliary);
            }
        }
    }
    domain
}

/// Lowers a rule file against a lowered domain; rules about an unknown auxiliary are left out
/// (the resolver reported them).
pub fn rules_to_ir(file: &Arc<SourceFile>, ast: &ast::RuleFile, domain: &ir::Domain) -> ir::RuleSet {
    let mut rules = Vec::with_capacity(ast.rules.len());
    // One context for the whole file, so that its names are shared by every rule.
    let mut cx = Cx::new(domain, Vec::new());
    for rule in &ast.rules {
        let Some(aux_id) = domain.auxiliary_named(&rule.auxiliary.name) else { continue };
        let Some(auxiliary) = domain.auxiliary(aux_id) else { continue };
        cx.scope.clear();
        cx.scope.push(ir::Name::clone(&auxiliary.var.name));
        let when = cx.cond(&rule.when, 0);
        rules.push(ir::Rule {
            name: rule.name.name.clone(),
            verdict: rule.verdict,
            auxiliary: aux_id,
            conjuncts: ir::rule::ConjunctTexts::new(
                crate::lower::text::conjuncts(&rule.when).into_iter().map(cond_text),
            ),
            when,
            weight: rule.weight.as_ref().map(|w| w.value),
            confidence: rule.confidence.as_ref().map_or(1.0, |c| c.value),
            support: rule.support.as_ref().and_then(count),
            provenance: rule.source.as_ref().map(|p| {
                Box::new(ir::rule::Provenance {
                    learner: p.learner.name.clone(),
                    dataset: p.dataset.as_ref().map(|d| d.value.clone()),
                    hash: p.hash.as_ref().map(|h| h.value.clone()),
                    seed: p.seed.as_ref().and_then(count),
                    split: p.split.as_ref().map(|s| (s.train.value, s.validation.value)),
                })
            }),
            span: rule.span,
            name_span: rule.name.span,
        });
    }
    let mode = match &ast.mode {
        Some(ast::DecideMode::Vote { bias, .. }) => ir::rule::Mode::WeightedVote { bias: bias.value },
        Some(ast::DecideMode::Confidence(_)) | None => ir::rule::Mode::HighestConfidence,
    };
    ir::RuleSet { file: Arc::clone(file), name: ast.name.name.clone(), mode, rules }
}

/// Lowers a condition with the given variables in scope (slots `0..scope.len()`), as problem
/// goal filters and hand-written queries need.
pub fn cond_to_ir(cond: &ast::Cond, domain: &ir::Domain, scope: Vec<String>) -> ir::Cond {
    Cx::new(domain, scope).cond(cond, 0)
}

/// A support or seed as the whole number it must be; the rule lints report any other value.
fn count(number: &ast::Number) -> Option<u64> {
    (number.value >= 0.0 && number.value.fract() == 0.0 && number.value < 1e15).then_some(number.value as u64)
}

/// Typed parameters with their resolved types (the root type where the resolver found none).
fn params_of(resolved: Option<&Vec<(String, String)>>, written: &[ast::TypedVar], names: &mut Names) -> Vec<Param> {
    written
        .iter()
        .map(|var| {
            let ty = resolved
                .and_then(|params| params.iter().find(|(n, _)| *n == var.name.name))
                .map_or(var.ty.name.as_str(), |(_, t)| t.as_str());
            Param { name: names.get(&var.name.name), ty: names.get(ty), span: var.span }
        })
        .collect()
}

/// Interned names: every name the IR repeats (variables, objects, types) is one shared string.
#[derive(Default)]
struct Names(crate::hash::Map<Box<str>, ir::Name>);

impl Names {
    fn get(&mut self, name: &str) -> ir::Name {
        if let Some(shared) = self.0.get(name) {
            return ir::Name::clone(shared);
        }
        let shared: ir::Name = ir::Name::from(name);
        self.0.insert(Box::from(name), ir::Name::clone(&shared));
        shared
    }
}

fn action_to_ir(decl: &ast::ActionDecl, vocab: &Vocabulary, domain: &ir::Domain) -> ir::Action {
    // A duplicate parameter name keeps its first declaration in scope (as the resolver does),
    // but every written parameter keeps its slot, so slots equal parameter positions.
    let mut cx = Cx::new(domain, Vec::new());
    let params = params_of(vocab.actions.get(&decl.name.name), &decl.params, &mut cx.names);
    for param in &params {
        let name =
            if cx.scope.iter().any(|n| **n == *param.name) { cx.names.get("") } else { ir::Name::clone(&param.name) };
        cx.scope.push(name);
    }
    let pre = match &decl.pre {
        Some(pre) => cx.cond(pre, 0),
        None => ir::Cond::True(decl.name.span),
    };
    let effects = cx.effects(&decl.effects, 0);
    let terms = cost_terms(&pre);
    let cost = ir::Cost {
        constant: decl.cost.as_ref().map_or(1.0, |c| c.value),
        terms,
        span: decl.cost.as_ref().map(|c| c.span),
    };
    let motion = decl
        .motion
        .iter()
        .filter_map(|m| {
            let kind = ir::MotionKind::from_name(&m.kind.name)?;
            let args = m
                .args
                .iter()
                .map(|arg| match arg {
                    ast::Term::Name(ident) => decl.params.iter().position(|p| p.name.name == ident.name),
                    ast::Term::Wildcard(_) => None,
                })
                .collect::<Option<Vec<usize>>>()?;
            (args.len() == kind.arity()).then_some(ir::Motion { kind, args, span: m.span })
        })
        .collect();
    let effort = roles::declared_role(decl);
    ir::Action {
        name: decl.name.name.clone(),
        params,
        pre,
        effects,
        cost,
        motion,
        effort,
        span: decl.span,
        name_span: decl.name.span,
    }
}

/// The cost terms of a precondition: every top-level conjunct `exists v: fn-value: f(args, v)`
/// (how the PDDL reader writes `(increase (total-cost) (f args))`), as `f` and `args`.
fn cost_terms(pre: &ir::Cond) -> Vec<ir::CostTerm> {
    let mut out = Vec::new();
    for conjunct in pre.conjuncts() {
        let ir::Cond::Quant { quant: Quantifier::Exists, vars, first_slot, filter: None, body, .. } = conjunct else {
            continue;
        };
        let ([var], ir::Cond::Atom(atom)) = (vars.as_slice(), body.as_ref()) else { continue };
        if &*var.ty != crate::numeric::VALUE_TYPE {
            continue;
        }
        if let Some((ir::Term::Var(last, _), args)) = atom.args.split_last() {
            if last.slot == *first_slot {
                out.push(ir::CostTerm { function: atom.pred, args: args.to_vec() });
            }
        }
    }
    out
}

fn auxiliary_to_ir(decl: &ast::AuxiliaryDecl, vocab: &Vocabulary, domain: &ir::Domain) -> ir::Auxiliary {
    let ty = vocab.auxiliaries.get(&decl.name.name).map_or(decl.var.ty.name.as_str(), String::as_str);
    let mut cx = Cx::new(domain, vec![decl.var.name.name.clone()]);
    let var = Param { name: cx.names.get(&decl.var.name.name), ty: cx.names.get(ty), span: decl.var.span };
    let prepare = cx.cond(&decl.prepare, 0);
    let ids = |names: &[ast::Ident]| -> Vec<ActionId> {
        names.iter().filter_map(|n| domain.action_named(&n.name).map(|(id, _)| id)).collect()
    };
    ir::Auxiliary {
        name: decl.name.name.clone(),
        var,
        prepare,
        using: (!decl.using.is_empty()).then(|| ids(&decl.using)),
        share: ids(&decl.share),
        span: decl.span,
    }
}

/// The lowering state of one item: the domain and the variables in scope, slot order.
struct Cx<'d> {
    domain: &'d ir::Domain,
    /// Slot → variable name; an empty name is a slot no name reaches (a shadowed duplicate).
    /// Shared names, so that binding a variable allocates nothing.
    scope: Vec<ir::Name>,
    names: Names,
}

impl<'d> Cx<'d> {
    fn new(domain: &'d ir::Domain, scope: Vec<String>) -> Cx<'d> {
        let mut names = Names::default();
        let scope = scope.iter().map(|name| names.get(name)).collect();
        Cx { domain, scope, names }
    }

    fn term(&mut self, term: &ast::Term) -> ir::Term {
        match term {
            ast::Term::Wildcard(span) => ir::Term::Wildcard(*span),
            ast::Term::Name(ident) => match self.scope.iter().rposition(|n| **n == *ident.name) {
                Some(slot) => {
                    ir::Term::Var(ir::Var { slot: slot as u32, name: self.names.get(&ident.name) }, ident.span)
                }
                None => ir::Term::Object(self.names.get(&ident.name), ident.span),
            },
        }
    }

    fn atom(&mut self, atom: &ast::Atom) -> Option<ir::Atom> {
        let pred = self.domain.pred_id(&atom.pred.name)?;
        Some(ir::Atom {
            qualifier: atom.qualifier,
            pred,
            args: atom.args.iter().map(|t| self.term(t)).collect(),
            span: atom.span,
        })
    }

    fn bind(&mut self, vars: &[ast::TypedVar]) -> (Vec<Param>, u32) {
        let first = self.scope.len() as u32;
        let params = vars
            .iter()
            .map(|v| {
                let name = self.names.get(&v.name.name);
                self.scope.push(ir::Name::clone(&name));
                Param { name, ty: self.names.get(&v.ty.name), span: v.span }
            })
            .collect();
        (params, first)
    }

    fn cond(&mut self, cond: &ast::Cond, depth: usize) -> ir::Cond {
        let never = |span| ir::Cond::Or(Vec::new(), span);
        if depth > MAX_DEPTH {
            return never(cond.span());
        }
        match cond {
            ast::Cond::True(span) => ir::Cond::True(*span),
            ast::Cond::Atom(atom) => self.atom(atom).map_or_else(|| never(atom.span), ir::Cond::Atom),
            ast::Cond::Equal { left, right, negated, span } => ir::Cond::Equal {
                left: Box::new(self.term(left)),
                right: Box::new(self.term(right)),
                negated: *negated,
                span: *span,
            },
            ast::Cond::Compare { left, op, right, span } => ir::Cond::Compare {
                left: Box::new(self.num(left, depth)),
                op: *op,
                right: Box::new(self.num(right, depth)),
                span: *span,
            },
            ast::Cond::Not(inner, span) => ir::Cond::Not(Box::new(self.cond(inner, depth + 1)), *span),
            ast::Cond::And(items, span) => {
                ir::Cond::And(items.iter().map(|i| self.cond(i, depth + 1)).collect(), *span)
            }
            ast::Cond::Or(items, span) => ir::Cond::Or(items.iter().map(|i| self.cond(i, depth + 1)).collect(), *span),
            ast::Cond::Quant { quant, vars, filter, body, span } => {
                let base = self.scope.len();
                let (vars, first_slot) = self.bind(vars);
                let filter = filter.as_ref().map(|f| Box::new(self.cond(f, depth + 1)));
                let body = Box::new(self.cond(body, depth + 1));
                self.scope.truncate(base);
                ir::Cond::Quant { quant: *quant, vars, first_slot, filter, body, span: *span }
            }
        }
    }

    fn num(&mut self, num: &ast::NumExpr, depth: usize) -> ir::Num {
        match num {
            ast::NumExpr::Number(number) => ir::Num::Number(number.value, number.span),
            ast::NumExpr::Misplaced(span) => ir::Num::Misplaced(*span),
            ast::NumExpr::Distance { from, to, span } => {
                ir::Num::Distance { from: self.term(from), to: self.term(to), span: *span }
            }
            ast::NumExpr::Count { vars, filter, span } => {
                let base = self.scope.len();
                let (vars, first_slot) = self.bind(vars);
                let filter = filter.as_ref().map(|f| Box::new(self.cond(f, depth + 1)));
                self.scope.truncate(base);
                ir::Num::Count { vars, first_slot, filter, span: *span }
            }
        }
    }

    fn effects(&mut self, effects: &[ast::Effect], depth: usize) -> Vec<ir::Effect> {
        if depth > MAX_DEPTH {
            return Vec::new();
        }
        let mut out = Vec::new();
        for effect in effects {
            match effect {
                ast::Effect::Add(atom) => out.extend(self.atom(atom).map(ir::Effect::Add)),
                ast::Effect::Delete(atom) => out.extend(self.atom(atom).map(ir::Effect::Delete)),
                ast::Effect::Forall { vars, filter, body, span } => {
                    let base = self.scope.len();
                    let (vars, first_slot) = self.bind(vars);
                    let filter = filter.as_ref().map(|f| Box::new(self.cond(f, depth + 1)));
                    let body = self.effects(body, depth + 1);
                    self.scope.truncate(base);
                    out.push(ir::Effect::Forall { vars, first_slot, filter, body, span: *span });
                }
            }
        }
        out
    }
}
