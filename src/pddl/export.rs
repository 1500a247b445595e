//! PDDL export: a lowered domain and its family members written as PDDL files that Fast
//! Downward, VAL and our own reader ([`super::parse_domain`], [`super::parse_problem`]) accept.
//!
//! The domain is written from its AST, with types, constants and predicate signatures taken from
//! the lowered [`Domain`]; a problem member from its [`Instance`]. Constructs PDDL lacks are
//! compiled away (docs/reference/pddl.md, "Export"):
//!
//! ```text
//! type tray: portable, surface     (:types tray - portable ...)  + (is-surface ?x - object)
//! eff not on(_, o)                 (forall (?w - object) (not (on ?w ?o)))
//! forall o: item where C: E        (forall (?o - item) (when C E))
//! ```
//!
//! Auxiliary declarations, motion and effort clauses have no PDDL counterpart and are dropped. Output is
//! deterministic: declaration order, then sorted.

pub mod codes;
mod names;
mod problem;

use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write as _;
use std::sync::Arc;

pub use names::{first_free, member_stem, Names};
pub use problem::{export_problem, ProblemExport};

use crate::diag::Diag;
use crate::ir::types::ROOT_TYPE;
use crate::lower::text::float_text;
use crate::lower::Domain;
use crate::source::{SourceFile, Span};
use crate::syntax::ast::{self, Cond, Effect, Quantifier, Term};

/// Conditions and effects nested deeper than this are not exported. The parsers bound nesting
/// well below it; the bound keeps the exporter's recursion finite on any AST.
const MAX_DEPTH: usize = 256;

/// The requirement flags in the order they are written.
const REQUIREMENT_ORDER: &[&str] = &[
    ":strips",
    ":typing",
    ":negative-preconditions",
    ":disjunctive-preconditions",
    ":equality",
    ":existential-preconditions",
    ":universal-preconditions",
    ":conditional-effects",
    ":action-costs",
];

/// An exported domain: its text, and what writing its problems needs.
#[derive(Clone, Debug)]
pub struct DomainExport {
    /// The PDDL name of the domain (what a problem's `(:domain NAME)` says).
    pub name: String,
    /// The text of `domain.pddl`.
    pub text: String,
    /// The PDDL names of the domain's types, constants, predicates and actions.
    pub names: Names,
    /// The requirements the domain declares, in [`REQUIREMENT_ORDER`].
    pub requirements: Vec<&'static str>,
    /// For each of our types, the type predicates its objects satisfy (see [`TypeMap`]).
    type_facts: BTreeMap<String, Vec<String>>,
    /// Domain constants in declaration order (their type facts go into every problem).
    constants: Vec<(String, String)>,
    /// Whether any action has a cost: then costs are written as `total-cost` increases.
    costs: bool,
    /// Whether `- type` annotations are written (the domain declares a type).
    typed: bool,
}

/// How our type DAG maps onto PDDL's type tree.
///
/// Every type keeps its first declared supertype as its PDDL parent. A type that some type
/// reaches only through a further supertype (`surface` for `type tray: portable, surface`) is
/// "split": it gets a unary type predicate (`is-surface`) that every object of a subtype
/// satisfies, its parameters and quantified variables are typed with the PDDL type closest to
/// the root that covers all its subtypes (usually `object`), and the type predicate is added to
/// the precondition, quantifier body or effect condition that binds them.
struct TypeMap {
    /// Our type → the PDDL type its variables are declared with.
    declared_as: BTreeMap<String, String>,
    /// Split type → its type predicate's PDDL name.
    predicate: BTreeMap<String, String>,
}

impl TypeMap {
    fn new(ast: &ast::DomainFile, domain: &Domain, names: &mut Names) -> (TypeMap, Vec<(String, String)>) {
        let declared: Vec<&str> = type_decls(ast).into_iter().filter(|name| domain.types.contains(name)).collect();
        let parent = |ty: &str| -> String {
            domain.types.direct_supers(ty).first().cloned().unwrap_or_else(|| ROOT_TYPE.to_string())
        };
        // The chain of tree ancestors of each type, itself first, `object` last; cycles (already
        // reported by lowering) are cut by the length bound.
        let chain = |ty: &str| -> Vec<String> {
            let mut out = vec![ty.to_string()];
            while let Some(last) = out.last().cloned() {
                if last == ROOT_TYPE || out.len() > declared.len() + 1 {
                    break;
                }
                let up = parent(&last);
                if out.contains(&up) {
                    break;
                }
                out.push(up);
            }
            if out.last().map(String::as_str) != Some(ROOT_TYPE) {
                out.push(ROOT_TYPE.to_string());
            }
            out
        };
        let mut declared_as = BTreeMap::new();
        let mut predicate = BTreeMap::new();
        for ty in &declared {
            let subs: Vec<&str> =
                declared.iter().copied().filter(|sub| domain.types.is_subtype(sub, ty) && sub != ty).collect();
            let split = subs.iter().any(|sub| !chain(sub).iter().any(|anc| anc == ty));
            if !split {
                continue;
            }
            // The deepest tree ancestor shared by the type and every one of its subtypes.
            let own = chain(ty);
            let cover = own
                .iter()
                .find(|anc| subs.iter().all(|sub| chain(sub).contains(anc)))
                .cloned()
                .unwrap_or_else(|| ROOT_TYPE.to_string());
            declared_as.insert(ty.to_string(), cover);
            let pred = names.fresh(&format!("is-{}", names.pddl(ty)));
            predicate.insert(ty.to_string(), pred);
        }
        let tree = declared.iter().map(|ty| (ty.to_string(), parent(ty))).collect();
        (TypeMap { declared_as, predicate }, tree)
    }

    /// The PDDL type a variable of our type `ty` is declared with (our name; map it for output).
    fn var_type<'a>(&'a self, ty: &'a str) -> &'a str {
        self.declared_as.get(ty).map_or(ty, String::as_str)
    }
}

/// The declared type names in declaration order, each once.
fn type_decls(ast: &ast::DomainFile) -> Vec<&str> {
    let mut out: Vec<&str> = Vec::new();
    for item in &ast.items {
        if let ast::DomainItem::Type(decl) = item {
            if decl.name.name != ROOT_TYPE && !out.contains(&decl.name.name.as_str()) {
                out.push(&decl.name.name);
            }
        }
    }
    out
}

/// Writes a lowered domain as PDDL. Fails with `E0520` diagnostics when an action uses a
/// construct PDDL cannot express (numeric conditions, `init`/`goal` qualifiers).
pub fn export_domain(
    file: &Arc<SourceFile>,
    ast: &ast::DomainFile,
    domain: &Domain,
) -> Result<DomainExport, Vec<Diag>> {
    let mut names = Names::default();
    // The domain's name lives in a namespace of its own: it may equal a type or predicate name.
    let name = names::base_name(&ast.name.name);
    // Types, constants, predicates and actions claim their names first, in that order, so a
    // clash renames the later, less central name.
    for ty in type_decls(ast) {
        names.insert(ty);
    }
    let mut constants: Vec<(String, String)> = Vec::new();
    for item in &ast.items {
        match item {
            ast::DomainItem::Constant(decl) if !constants.iter().any(|(c, _)| *c == decl.name.name) => {
                names.insert(&decl.name.name);
                let ty = domain.constants.get(&decl.name.name).cloned().unwrap_or_else(|| ROOT_TYPE.to_string());
                constants.push((decl.name.name.clone(), ty));
            }
            _ => {}
        }
    }
    for item in &ast.items {
        match item {
            ast::DomainItem::Predicate(decl) => {
                names.insert(&decl.name.name);
            }
            ast::DomainItem::Action(decl) => {
                names.insert(&decl.name.name);
            }
            _ => {}
        }
    }
    let (types, tree) = TypeMap::new(ast, domain, &mut names);
    let typed = !tree.is_empty();
    let costs = ast.items.iter().any(|item| matches!(item, ast::DomainItem::Action(a) if a.cost.is_some()));

    let mut req = BTreeSet::from([":strips"]);
    if typed {
        req.insert(":typing");
    }
    if costs {
        req.insert(":action-costs");
    }
    let mut diags = Vec::new();
    let mut actions = String::new();
    let mut dropped_motion = false;
    let mut dropped_effort = false;
    let mut dropped_aux = false;
    for item in &ast.items {
        match item {
            ast::DomainItem::Action(action) => {
                dropped_motion |= !action.motion.is_empty();
                dropped_effort |= action.effort.is_some();
                let mut writer = Writer {
                    file,
                    domain,
                    names: &names,
                    types: &types,
                    typed,
                    req: &mut req,
                    diags: &mut diags,
                    scope: Vec::new(),
                };
                if let Some(text) = writer.action(action, costs) {
                    actions.push_str(&text);
                }
            }
            ast::DomainItem::Auxiliary(_) => dropped_aux = true,
            _ => {}
        }
    }
    if !diags.is_empty() {
        return Err(diags);
    }
    let requirements: Vec<&'static str> = REQUIREMENT_ORDER.iter().copied().filter(|r| req.contains(r)).collect();

    let mut out = String::new();
    let _ = writeln!(out, "; Exported by irsc from domain `{}`.", ast.name.name);
    let dropped: Vec<&str> = [
        (dropped_aux, "auxiliary declarations"),
        (dropped_motion, "motion clauses"),
        (dropped_effort, "effort clauses"),
    ]
    .into_iter()
    .filter_map(|(dropped, what)| dropped.then_some(what))
    .collect();
    if let Some((last, rest)) = dropped.split_last() {
        let what = if rest.is_empty() { (*last).to_string() } else { format!("{} and {last}", rest.join(", ")) };
        let mut chars = what.chars();
        let what: String = chars.next().map(|c| c.to_ascii_uppercase()).into_iter().chain(chars).collect();
        let _ = writeln!(out, "; {what} have no PDDL counterpart and are dropped.");
    }
    for (ty, pred) in &types.predicate {
        let _ = writeln!(
            out,
            "; `{ty}` has subtypes outside its PDDL subtree: its objects satisfy `({pred} ?x)`, its variables are typed `{}`.",
            pddl_type(&names, types.var_type(ty))
        );
    }
    let _ = writeln!(out, "(define (domain {name})");
    let _ = writeln!(out, "  (:requirements {})", requirements.join(" "));
    if typed {
        out.push_str("  (:types");
        for (ty, parent) in &tree {
            let _ = write!(out, "\n    {} - {}", names.pddl(ty), pddl_type(&names, parent));
        }
        out.push_str(")\n");
    }
    if !constants.is_empty() {
        out.push_str("  (:constants");
        for (constant, ty) in &constants {
            let _ = write!(out, "\n    {}", names.pddl(constant));
            if typed {
                let _ = write!(out, " - {}", pddl_type(&names, ty));
            }
        }
        out.push_str(")\n");
    }
    out.push_str("  (:predicates");
    for item in &ast.items {
        let ast::DomainItem::Predicate(decl) = item else { continue };
        let _ = write!(out, "\n    ({}", names.pddl(&decl.name.name));
        let params = domain.predicates.get(&decl.name.name).cloned().unwrap_or_default();
        let mut used: Vec<String> = Vec::new();
        for (param, ty) in &params {
            let var = names::first_free(&names::var_base(param), "_", |name| used.iter().any(|u| u == name));
            used.push(var.clone());
            let _ = write!(out, " ?{var}");
            if typed {
                let _ = write!(out, " - {}", pddl_type(&names, types.var_type(ty)));
            }
        }
        out.push(')');
    }
    for pred in types.predicate.values() {
        let _ = write!(out, "\n    ({pred} ?x");
        if typed {
            out.push_str(" - object");
        }
        out.push(')');
    }
    out.push_str(")\n");
    if costs {
        out.push_str("  (:functions (total-cost) - number)\n");
    }
    out.push_str(&actions);
    out.push_str(")\n");

    let mut type_facts: BTreeMap<String, Vec<String>> = BTreeMap::new();
    for ty in domain.types.names() {
        let preds: Vec<String> = types
            .predicate
            .iter()
            .filter(|(split, _)| domain.types.is_subtype(ty, split))
            .map(|(_, pred)| pred.clone())
            .collect();
        type_facts.insert(ty.to_string(), preds);
    }
    Ok(DomainExport { name, text: out, names, requirements, type_facts, constants, costs, typed })
}

/// A type's PDDL name; `object` is PDDL's root too.
fn pddl_type(names: &Names, ty: &str) -> String {
    if ty == ROOT_TYPE {
        ROOT_TYPE.to_string()
    } else {
        names.pddl(ty)
    }
}

/// One primitive effect in its context: the variables of the enclosing `forall`s and the
/// conditions (their filters and type predicates) under which it applies.
struct Flat {
    vars: Vec<String>,
    conds: Vec<String>,
    literals: Vec<String>,
}

/// The state of writing one action.
struct Writer<'a> {
    file: &'a Arc<SourceFile>,
    domain: &'a Domain,
    names: &'a Names,
    types: &'a TypeMap,
    typed: bool,
    req: &'a mut BTreeSet<&'static str>,
    diags: &'a mut Vec<Diag>,
    /// Variables in scope, innermost last: (our name, PDDL name without `?`).
    scope: Vec<(String, String)>,
}

impl Writer<'_> {
    fn unsupported(&mut self, span: Span, what: &str, help: &str) {
        self.diags.push(
            Diag::new(
                &codes::PDDL_EXPORT_UNSUPPORTED,
                self.file,
                span,
                format!("{what} cannot be exported to PDDL"),
                "no PDDL counterpart",
            )
            .with_help(help.to_string()),
        );
    }

    /// Binds a variable of our type `ty`; returns its `?v - T` declaration and, for a split
    /// type, the type-predicate condition on it.
    fn bind(&mut self, ours: &str, ty: &str) -> (String, Option<String>) {
        let var = self.fresh_var(ours, &[]);
        self.scope.push((ours.to_string(), var.clone()));
        let decl = if self.typed {
            format!("?{var} - {}", pddl_type(self.names, self.types.var_type(ty)))
        } else {
            format!("?{var}")
        };
        let check = self.types.predicate.get(ty).map(|pred| format!("({pred} ?{var})"));
        (decl, check)
    }

    /// A PDDL variable name (without the `?`) for our `ours` that no variable in scope has, nor
    /// any of `also`, so that it never shadows. Only the scope counts, not the whole action: a
    /// name is free again once its quantifier closes, so two sibling `forall`s over `?o` keep
    /// `?o` and re-exporting an exported domain gives it back unchanged.
    fn fresh_var(&self, ours: &str, also: &[String]) -> String {
        names::first_free(&names::var_base(ours), "_", |name| {
            self.scope.iter().any(|(_, var)| var == name) || also.iter().any(|var| var == name)
        })
    }

    fn unbind(&mut self, count: usize) {
        self.scope.truncate(self.scope.len().saturating_sub(count));
    }

    fn term(&self, term: &Term) -> Option<String> {
        match term {
            Term::Name(ident) => Some(match self.scope.iter().rev().find(|(ours, _)| *ours == ident.name) {
                Some((_, var)) => format!("?{var}"),
                None => self.names.pddl(&ident.name),
            }),
            Term::Wildcard(_) => None,
        }
    }

    /// The type of parameter `index` of predicate `pred` (`object` if unknown).
    fn param_type(&self, pred: &str, index: usize) -> String {
        self.domain
            .predicates
            .get(pred)
            .and_then(|params| params.get(index))
            .map_or_else(|| ROOT_TYPE.to_string(), |(_, ty)| ty.clone())
    }

    /// An atom with its wildcards replaced by fresh variables; returns the atom's text and the
    /// declarations of the fresh variables (the caller quantifies over them).
    fn atom(&mut self, atom: &ast::Atom) -> (String, Vec<String>) {
        let mut text = format!("({}", self.names.pddl(&atom.pred.name));
        let mut fresh = Vec::new();
        let mut fresh_names = Vec::new();
        for (index, arg) in atom.args.iter().enumerate() {
            match self.term(arg) {
                Some(arg) => {
                    text.push(' ');
                    text.push_str(&arg);
                }
                None => {
                    let var = self.fresh_var("w", &fresh_names);
                    fresh_names.push(var.clone());
                    let ty = self.param_type(&atom.pred.name, index);
                    let _ = write!(text, " ?{var}");
                    fresh.push(if self.typed {
                        format!("?{var} - {}", pddl_type(self.names, self.types.var_type(&ty)))
                    } else {
                        format!("?{var}")
                    });
                }
            }
        }
        text.push(')');
        (text, fresh)
    }

    fn action(&mut self, action: &ast::ActionDecl, costs: bool) -> Option<String> {
        let mut params = Vec::new();
        let mut pre = Vec::new();
        let params_ty = self.domain.actions.get(&action.name.name).cloned().unwrap_or_default();
        for param in &action.params {
            let ty = params_ty.iter().find(|(p, _)| *p == param.name.name).map_or(param.ty.name.as_str(), |(_, t)| t);
            let (decl, check) = self.bind(&param.name.name, ty);
            params.push(decl);
            pre.extend(check);
        }
        // Top-level conjuncts stay top-level, so the grounder's static pruning sees them.
        match &action.pre {
            Some(Cond::And(items, _)) => {
                for item in items {
                    pre.push(self.cond(item, 0)?);
                }
            }
            Some(Cond::True(_)) | None => {}
            Some(other) => pre.push(self.cond(other, 0)?),
        }
        let mut flat = Vec::new();
        let mut top = Flat { vars: Vec::new(), conds: Vec::new(), literals: Vec::new() };
        for effect in &action.effects {
            self.effect(effect, &mut top, &mut flat, 0)?;
        }
        let mut effects = top.literals;
        for group in flat {
            effects.push(self.group(group));
        }
        if costs {
            let cost = action.cost.as_ref().map_or(1.0, |number| number.value);
            effects.push(format!("(increase (total-cost) {})", float_text(cost)));
        }
        self.unbind(action.params.len());

        let mut out =
            format!("  (:action {}\n    :parameters ({})\n", self.names.pddl(&action.name.name), params.join(" "));
        if !pre.is_empty() {
            let _ = writeln!(out, "    :precondition {}", conjunction(&pre));
        }
        let _ = writeln!(out, "    :effect {})", conjunction(&effects));
        Some(out)
    }

    /// A group of effects sharing one context, as `(forall (...) (when C E))`.
    fn group(&mut self, group: Flat) -> String {
        let mut body = conjunction(&group.literals);
        if !group.conds.is_empty() {
            body = format!("(when {} {body})", conjunction(&group.conds));
        }
        if !group.vars.is_empty() {
            body = format!("(forall ({}) {body})", group.vars.join(" "));
        }
        body
    }

    /// Flattens one effect: plain literals of the context `here` go into it, nested `forall`s
    /// (and wildcard deletes) open new contexts in `out`. PDDL allows only literals inside a
    /// `when`, so every `forall` and `when` is moved outward, which changes nothing: the fresh
    /// variables do not occur in the conditions they are moved across.
    fn effect(&mut self, effect: &Effect, here: &mut Flat, out: &mut Vec<Flat>, depth: usize) -> Option<()> {
        if depth > MAX_DEPTH {
            self.unsupported(here_span(effect), "an effect nested this deeply", "flatten the effect");
            return None;
        }
        match effect {
            Effect::Add(atom) | Effect::Delete(atom) => {
                let add = matches!(effect, Effect::Add(_));
                if atom.qualifier.is_some() {
                    self.unsupported(atom.span, "an `init`/`goal` qualifier", "effects name plain facts");
                    return None;
                }
                let (text, fresh) = self.atom(atom);
                let literal = if add { text } else { format!("(not {text})") };
                if fresh.is_empty() {
                    here.literals.push(literal);
                } else {
                    // `not p(_, o)` deletes every matching fact: a `forall` over the wildcard.
                    self.req.insert(":conditional-effects");
                    let mut vars = here.vars.clone();
                    vars.extend(fresh);
                    out.push(Flat { vars, conds: here.conds.clone(), literals: vec![literal] });
                }
            }
            Effect::Forall { vars, filter, body, span: _ } => {
                self.req.insert(":conditional-effects");
                let mut inner = Flat { vars: here.vars.clone(), conds: here.conds.clone(), literals: Vec::new() };
                for var in vars {
                    let (decl, check) = self.bind(&var.name.name, &var.ty.name);
                    inner.vars.push(decl);
                    inner.conds.extend(check);
                }
                if let Some(filter) = filter {
                    match filter.as_ref() {
                        Cond::And(items, _) => {
                            for item in items {
                                let text = self.cond(item, depth + 1)?;
                                inner.conds.push(text);
                            }
                        }
                        Cond::True(_) => {}
                        other => {
                            let text = self.cond(other, depth + 1)?;
                            inner.conds.push(text);
                        }
                    }
                }
                let mut nested = Vec::new();
                for effect in body {
                    self.effect(effect, &mut inner, &mut nested, depth + 1)?;
                }
                self.unbind(vars.len());
                if !inner.literals.is_empty() {
                    out.push(inner);
                }
                out.extend(nested);
            }
        }
        Some(())
    }

    /// A condition. Records the requirements it needs.
    fn cond(&mut self, cond: &Cond, depth: usize) -> Option<String> {
        if depth > MAX_DEPTH {
            self.unsupported(cond.span(), "a condition nested this deeply", "flatten the condition");
            return None;
        }
        Some(match cond {
            Cond::True(_) => "(and)".to_string(),
            Cond::Atom(atom) => {
                if atom.qualifier.is_some() {
                    self.unsupported(
                        atom.span,
                        "an `init`/`goal` qualifier",
                        "qualifiers belong in rule conditions and sub-goals, not in action preconditions",
                    );
                    return None;
                }
                let (text, fresh) = self.atom(atom);
                if fresh.is_empty() {
                    text
                } else {
                    // `_` in a precondition means "some object".
                    self.req.insert(":existential-preconditions");
                    format!("(exists ({}) {text})", fresh.join(" "))
                }
            }
            Cond::Equal { left, right, negated, span } => {
                let (Some(left), Some(right)) = (self.term(left), self.term(right)) else {
                    self.unsupported(*span, "`_` in a comparison", "compare named variables or constants");
                    return None;
                };
                self.req.insert(":equality");
                let eq = format!("(= {left} {right})");
                if *negated {
                    self.req.insert(":negative-preconditions");
                    format!("(not {eq})")
                } else {
                    eq
                }
            }
            Cond::Compare { span, .. } => {
                self.unsupported(
                    *span,
                    "a numeric condition",
                    "PDDL export supports only propositional preconditions: replace `count`, `distance` and `misplaced` by facts",
                );
                return None;
            }
            Cond::Not(inner, _) => {
                let text = self.cond(inner, depth + 1)?;
                let literal = matches!(inner.as_ref(), Cond::Atom(_) | Cond::Equal { .. });
                self.req.insert(if literal { ":negative-preconditions" } else { ":disjunctive-preconditions" });
                format!("(not {text})")
            }
            Cond::And(items, _) => {
                let parts = items.iter().map(|item| self.cond(item, depth + 1)).collect::<Option<Vec<_>>>()?;
                form("and", &parts)
            }
            Cond::Or(items, _) => {
                self.req.insert(":disjunctive-preconditions");
                let parts = items.iter().map(|item| self.cond(item, depth + 1)).collect::<Option<Vec<_>>>()?;
                form("or", &parts)
            }
            Cond::Quant { quant, vars, filter, body, span: _ } => {
                let mut decls = Vec::new();
                let mut guards = Vec::new();
                for var in vars {
                    let (decl, check) = self.bind(&var.name.name, &var.ty.name);
                    decls.push(decl);
                    guards.extend(check);
                }
                let result = (|| {
                    if let Some(filter) = filter {
                        guards.push(self.cond(filter, depth + 1)?);
                    }
                    let body = self.cond(body, depth + 1)?;
                    Some(match quant {
                        Quantifier::Exists => {
                            self.req.insert(":existential-preconditions");
                            guards.push(body);
                            format!("(exists ({}) {})", decls.join(" "), conjunction(&guards))
                        }
                        Quantifier::Forall => {
                            self.req.insert(":universal-preconditions");
                            if guards.is_empty() {
                                format!("(forall ({}) {body})", decls.join(" "))
                            } else {
                                self.req.insert(":disjunctive-preconditions");
                                format!("(forall ({}) (imply {} {body}))", decls.join(" "), conjunction(&guards))
                            }
                        }
                    })
                })();
                self.unbind(vars.len());
                result?
            }
        })
    }
}

/// An effect's span, for the depth diagnostic.
fn here_span(effect: &Effect) -> Span {
    match effect {
        Effect::Add(atom) | Effect::Delete(atom) => atom.span,
        Effect::Forall { span, .. } => *span,
    }
}

/// `(head a b ...)`, or `(head)` without parts.
fn form(head: &str, parts: &[String]) -> String {
    if parts.is_empty() {
        format!("({head})")
    } else {
        format!("({head} {})", parts.join(" "))
    }
}

/// `(and a b)`, or `a` alone, or `(and)` for nothing.
fn conjunction(parts: &[String]) -> String {
    match parts {
        [] => "(and)".to_string(),
        [one] => one.clone(),
        _ => format!("(and {})", parts.join(" ")),
    }
}
