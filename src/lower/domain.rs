//! Lowering a domain file: the type DAG, constants, predicates, actions and auxiliaries.

use std::collections::{BTreeMap, BTreeSet};
use std::sync::Arc;

use crate::diag::{did_you_mean, Diag};
use crate::ir::types::{TypeTable, ROOT_TYPE};
use crate::ir::MotionKind;
use crate::lower::codes;
use crate::lower::cond::{Place, Resolver};
use crate::lower::roles;
use crate::lower::vocab::Domain;
use crate::source::{SourceFile, Span};
use crate::syntax::ast::{ActionDecl, AuxiliaryDecl, DomainFile, DomainItem, Ident, Term, TypedVar};

/// Lowers a domain file into its vocabulary, reporting every resolution error.
pub fn lower_domain(file: &Arc<SourceFile>, ast: &DomainFile, diags: &mut Vec<Diag>) -> Domain {
    let mut domain = Domain { name: ast.name.name.clone(), declared: true, ..Domain::default() };
    let mut first_seen: BTreeMap<(&'static str, String), Span> = BTreeMap::new();
    let mut duplicate = |diags: &mut Vec<Diag>, kind: &'static str, ident: &Ident| -> bool {
        let key = (kind, ident.name.clone());
        if let Some(first) = first_seen.get(&key) {
            diags.push(
                Diag::new(
                    &codes::DUPLICATE_DECLARATION,
                    file,
                    ident.span,
                    format!("duplicate {kind} `{}`", ident.name),
                    "declared again here".to_string(),
                )
                .with_label(*first, "first declared here".to_string())
                .with_help(format!("rename or remove one of the two declarations of `{}`", ident.name)),
            );
            return true;
        }
        first_seen.insert(key, ident.span);
        false
    };

    // Types first: every later item refers to them.
    let mut declared_types: Vec<(String, Vec<String>)> = Vec::new();
    let mut type_spans: BTreeMap<String, Span> = BTreeMap::new();
    for item in &ast.items {
        if let DomainItem::Type(decl) = item {
            if decl.name.name == ROOT_TYPE {
                diags.push(
                    Diag::new(
                        &codes::DUPLICATE_DECLARATION,
                        file,
                        decl.name.span,
                        format!("duplicate type `{ROOT_TYPE}`"),
                        "the root type is built in".to_string(),
                    )
                    .with_help(format!("every type is already a subtype of `{ROOT_TYPE}`; remove this declaration")),
                );
                continue;
            }
            if !duplicate(diags, "type", &decl.name) {
                declared_types.push((decl.name.name.clone(), Vec::new()));
                type_spans.insert(decl.name.name.clone(), decl.name.span);
            }
        }
    }
    let known: BTreeSet<String> = declared_types.iter().map(|(n, _)| n.clone()).collect();
    // Positions by name: a linear search per type made 100,000 types quadratic.
    let position: BTreeMap<String, usize> =
        declared_types.iter().enumerate().map(|(at, (n, _))| (n.clone(), at)).collect();
    for item in &ast.items {
        let DomainItem::Type(decl) = item else { continue };
        if type_spans.get(&decl.name.name) != Some(&decl.name.span) || decl.name.name == ROOT_TYPE {
            continue;
        }
        let mut supers = Vec::new();
        for sup in &decl.supertypes {
            if known.contains(&sup.name) || sup.name == ROOT_TYPE {
                supers.push(sup.name.clone());
            } else {
                let help =
                    did_you_mean(&sup.name, known.iter().map(String::as_str)).map(|n| format!("did you mean `{n}`?"));
                let mut diag = Diag::new(
                    &codes::UNKNOWN_TYPE,
                    file,
                    sup.span,
                    format!("unknown type `{}`", sup.name),
                    format!("not declared in domain `{}`", domain.name),
                )
                .with_label(decl.name.span, format!("in type `{}`", decl.name.name));
                if let Some(help) = help {
                    diag = diag.with_help(help);
                }
                diags.push(diag);
            }
        }
        if let Some(entry) = position.get(&decl.name.name).and_then(|at| declared_types.get_mut(*at)) {
            entry.1 = supers;
        }
    }
    let (types, cyclic) = TypeTable::new(&declared_types);
    let mut reported: BTreeSet<String> = BTreeSet::new();
    for name in &cyclic {
        if reported.contains(name) {
            continue;
        }
        // The cycle through `name` is every type that is both its ancestor and its descendant.
        let members: Vec<String> = cyclic
            .iter()
            .filter(|other| types.is_subtype(name, other) && types.is_subtype(other, name))
            .cloned()
            .collect();
        reported.extend(members.iter().cloned());
        let span = type_spans.get(name).copied().unwrap_or_default();
        diags.push(
            Diag::new(
                &codes::TYPE_CYCLE,
                file,
                span,
                format!("type `{name}` is its own supertype"),
                format!(
                    "the cycle goes through {}",
                    members.iter().map(|m| format!("`{m}`")).collect::<Vec<_>>().join(", ")
                ),
            )
            .with_help("types form a DAG: remove one supertype edge of the cycle"),
        );
    }
    domain.types = types;

    // Constants and predicates are declared before actions and auxiliaries refer to them, but a
    // domain may declare them in any order, so collect them in a first pass.
    for item in &ast.items {
        match item {
            DomainItem::Constant(decl) => {
                if duplicate(diags, "constant", &decl.name) {
                    continue;
                }
                let ty = check_type_name(file, &domain, &decl.ty, &decl.name, "constant", diags);
                domain.constants.insert(decl.name.name.clone(), ty.unwrap_or_else(|| ROOT_TYPE.to_string()));
            }
            DomainItem::Predicate(decl) => {
                if duplicate(diags, "predicate", &decl.name) {
                    continue;
                }
                let params = typed_params(file, &domain, &decl.params, &decl.name, "predicate", diags);
                domain.predicates.insert(decl.name.name.clone(), params);
            }
            DomainItem::Action(decl) => {
                if duplicate(diags, "action", &decl.name) {
                    continue;
                }
                let params = typed_params(file, &domain, &decl.params, &decl.name, "action", diags);
                domain.actions.insert(decl.name.name.clone(), params);
                roles::check_role(file, decl, diags);
            }
            DomainItem::Auxiliary(decl) => {
                if duplicate(diags, "auxiliary", &decl.name) {
                    continue;
                }
                let ty = check_type_name(file, &domain, &decl.var.ty, &decl.name, "auxiliary", diags);
                domain.auxiliaries.insert(decl.name.name.clone(), ty.unwrap_or_else(|| ROOT_TYPE.to_string()));
            }
            DomainItem::Type(_) => {}
        }
    }
    for item in &ast.items {
        match item {
            DomainItem::Action(decl) => lower_action(file, &domain, decl, diags),
            DomainItem::Auxiliary(decl) => lower_auxiliary(file, &domain, decl, diags),
            DomainItem::Type(_) | DomainItem::Constant(_) | DomainItem::Predicate(_) => {}
        }
    }
    domain
}

/// Resolves a declared type name, reporting E0101 with the enclosing item as context.
fn check_type_name(
    file: &Arc<SourceFile>,
    domain: &Domain,
    ty: &Ident,
    owner: &Ident,
    kind: &'static str,
    diags: &mut Vec<Diag>,
) -> Option<String> {
    let mut resolver = Resolver {
        domain,
        file,
        diags,
        context: Some((owner.span, kind, &owner.name)),
        place: Place::Action,
        objects: None,
        scope: Vec::new(),
    };
    resolver.check_type(&ty.name, ty.span).map(str::to_string)
}

/// The parameters of a predicate or action, with duplicates and unknown types reported.
fn typed_params(
    file: &Arc<SourceFile>,
    domain: &Domain,
    params: &[TypedVar],
    owner: &Ident,
    kind: &'static str,
    diags: &mut Vec<Diag>,
) -> Vec<(String, String)> {
    // Sized once: pushing from empty reserves four slots, and a domain holds one list per predicate.
    let mut out: Vec<(String, String)> = Vec::with_capacity(params.len());
    let mut seen: BTreeMap<&str, Span> = BTreeMap::new();
    for param in params {
        if let Some(first) = seen.get(param.name.name.as_str()) {
            diags.push(
                Diag::new(
                    &codes::DUPLICATE_DECLARATION,
                    file,
                    param.name.span,
                    format!("duplicate parameter `{}`", param.name.name),
                    "declared again here".to_string(),
                )
                .with_label(*first, "first declared here".to_string())
                .with_label(owner.span, format!("in {kind} `{}`", owner.name))
                .with_help("give every parameter its own name"),
            );
            // The first declaration stays in scope, so uses are checked against it only.
            continue;
        }
        seen.insert(&param.name.name, param.name.span);
        let ty = check_type_name(file, domain, &param.ty, owner, kind, diags);
        out.push((param.name.name.clone(), ty.unwrap_or_else(|| ROOT_TYPE.to_string())));
    }
    out
}

fn lower_action(file: &Arc<SourceFile>, domain: &Domain, decl: &ActionDecl, diags: &mut Vec<Diag>) {
    let params = domain.actions.get(&decl.name.name).cloned().unwrap_or_default();
    let mut resolver = Resolver {
        domain,
        file,
        diags,
        context: Some((decl.name.span, "action", &decl.name.name)),
        place: Place::Action,
        objects: None,
        scope: params.iter().map(|(n, t)| (n.as_str(), Some(t.as_str()))).collect(),
    };
    if let Some(pre) = &decl.pre {
        resolver.cond(pre);
    }
    resolver.effects(&decl.effects);
    for motion in &decl.motion {
        let Some(arity) = MotionKind::from_name(&motion.kind.name).map(MotionKind::arity) else {
            let help = did_you_mean(&motion.kind.name, MotionKind::ALL.iter().map(|k| k.as_str()))
                .map(|n| format!("did you mean `{n}`?"))
                .unwrap_or_else(|| {
                    "the motion constraints are `grasp`, `release`, `rest-on`, `reach`, `pour` and `hand-over`"
                        .to_string()
                });
            resolver.report(
                &codes::INVALID_MOTION_CONSTRAINT,
                motion.kind.span,
                format!("unknown motion constraint `{}`", motion.kind.name),
                "not one the motion planner implements".to_string(),
                Some(help),
            );
            continue;
        };
        if motion.args.len() != arity {
            resolver.report(
                &codes::ARITY_MISMATCH,
                motion.span,
                format!("`{}` takes {arity} arguments, found {}", motion.kind.name, motion.args.len()),
                "wrong number of arguments".to_string(),
                None,
            );
            continue;
        }
        for arg in &motion.args {
            let (name, span) = match arg {
                Term::Name(ident) => (ident.name.as_str(), ident.span),
                Term::Wildcard(span) => ("_", *span),
            };
            if !params.iter().any(|(p, _)| p == name) {
                let help = did_you_mean(name, params.iter().map(|(p, _)| p.as_str()))
                    .map(|n| format!("did you mean `{n}`?"))
                    .unwrap_or_else(|| "motion constraints range over the action's parameters".to_string());
                resolver.report(
                    &codes::INVALID_MOTION_CONSTRAINT,
                    span,
                    format!("`{name}` is not a parameter of action `{}`", decl.name.name),
                    format!("argument of `{}`", motion.kind.name),
                    Some(help),
                );
            }
        }
    }
}

fn lower_auxiliary(file: &Arc<SourceFile>, domain: &Domain, decl: &AuxiliaryDecl, diags: &mut Vec<Diag>) {
    let var_ty = domain.auxiliaries.get(&decl.name.name).cloned();
    let mut resolver = Resolver {
        domain,
        file,
        diags,
        context: Some((decl.name.span, "auxiliary", &decl.name.name)),
        place: Place::Prepare,
        objects: None,
        scope: vec![(decl.var.name.name.as_str(), var_ty.as_deref())],
    };
    resolver.cond(&decl.prepare);
    for (clause, actions) in [("using", &decl.using), ("share", &decl.share)] {
        for action in actions {
            if domain.actions.contains_key(&action.name) {
                continue;
            }
            let help = did_you_mean(&action.name, domain.actions.keys().map(String::as_str))
                .map(|n| format!("did you mean `{n}`?"));
            resolver.report(
                &codes::UNKNOWN_ACTION,
                action.span,
                format!("unknown action `{}`", action.name),
                format!("in the `{clause}` clause; not declared in domain `{}`", domain.name),
                help,
            );
        }
    }
}
