//! W0102 `unused-type`: a type that nothing refers to.
//!
//! ## What it does
//! Reports a declared type whose name appears nowhere else: not as a supertype, a parameter or
//! variable type, a constant's or an object's type.
//!
//! ## Why is this bad?
//! A type nobody uses cannot type any object; it is usually a leftover or a misspelling of the
//! type that was meant.
//!
//! ## Example
//! ```irs
//! domain d
//! type item
//! type bowl            # never used
//! predicate held(o: item)
//! ```
//!
//! ## Use instead
//! Remove the type, or use it (`object b: bowl`, `type bowl: item`).

use std::collections::BTreeSet;

use crate::check::lints::LintCtx;
use crate::diag::{Code, Diag, Severity};
use crate::syntax::ast::{Cond, DomainItem, Effect, Fact, NumExpr, ProblemItem, TypedVar};

pub static UNUSED_TYPE: Code = Code {
    code: "W0102",
    name: "unused-type",
    severity: Severity::Warning,
    summary: "a type that no declaration, variable or object refers to",
    why: "a type nobody uses cannot type any object; it is usually a leftover or a misspelling of the intended type",
    example: "domain d\ntype item\ntype bowl\npredicate held(o: item)",
    fix: "remove the type, or use it as a supertype, parameter type or object type",
};

/// Conditions nested deeper than this are not walked; the parser bounds nesting well below it.
const MAX_DEPTH: usize = 128;

/// Reports every declared type whose name is used nowhere else in the unit.
pub fn check(ctx: &LintCtx<'_>, diags: &mut Vec<Diag>) {
    let Some((file, domain)) = &ctx.unit.domain else { return };
    let used = used_types(ctx);
    for item in &domain.items {
        let DomainItem::Type(decl) = item else { continue };
        if used.contains(decl.name.name.as_str()) {
            continue;
        }
        diags.push(
            Diag::new(
                &UNUSED_TYPE,
                file,
                decl.name.span,
                format!("type `{}` is never used", decl.name.name),
                "no supertype list, parameter, variable, constant or object refers to it".to_string(),
            )
            .with_help("remove it, or use it as the type of a parameter or object"),
        );
    }
}

fn used_types<'a>(ctx: &LintCtx<'a>) -> BTreeSet<&'a str> {
    let mut used = BTreeSet::new();
    let vars = |vars: &'a [TypedVar], used: &mut BTreeSet<&'a str>| {
        used.extend(vars.iter().map(|v| v.ty.name.as_str()));
    };
    if let Some((_, domain)) = &ctx.unit.domain {
        for item in &domain.items {
            match item {
                DomainItem::Type(decl) => used.extend(decl.supertypes.iter().map(|s| s.name.as_str())),
                DomainItem::Constant(decl) => {
                    used.insert(decl.ty.name.as_str());
                }
                DomainItem::Predicate(decl) => vars(&decl.params, &mut used),
                DomainItem::Action(action) => {
                    vars(&action.params, &mut used);
                    if let Some(pre) = &action.pre {
                        cond_types(pre, &mut used, 0);
                    }
                    effect_types(&action.effects, &mut used, 0);
                }
                DomainItem::Auxiliary(aux) => {
                    used.insert(aux.var.ty.name.as_str());
                    cond_types(&aux.prepare, &mut used, 0);
                }
            }
        }
    }
    for (_, rules) in &ctx.unit.rules {
        for rule in &rules.rules {
            cond_types(&rule.when, &mut used, 0);
        }
    }
    for (_, problem) in &ctx.unit.problems {
        for item in &problem.items {
            match item {
                ProblemItem::Object(decl) => {
                    used.insert(decl.ty.name.as_str());
                }
                ProblemItem::Init(decl) | ProblemItem::Goal(decl) => {
                    for fact in &decl.facts {
                        if let Fact::Forall { vars: bound, filter, .. } = fact {
                            vars(bound, &mut used);
                            if let Some(filter) = filter {
                                cond_types(filter, &mut used, 0);
                            }
                        }
                    }
                }
                ProblemItem::Param(_) | ProblemItem::Body(_) | ProblemItem::Robot(_) | ProblemItem::Alias(_) => {}
            }
        }
    }
    used
}

fn cond_types<'a>(cond: &'a Cond, used: &mut BTreeSet<&'a str>, depth: usize) {
    if depth > MAX_DEPTH {
        return;
    }
    match cond {
        Cond::True(_) | Cond::Atom(_) | Cond::Equal { .. } => {}
        Cond::Compare { left, right, .. } => {
            for side in [left, right] {
                if let NumExpr::Count { vars, filter, .. } = side {
                    used.extend(vars.iter().map(|v| v.ty.name.as_str()));
                    if let Some(filter) = filter {
                        cond_types(filter, used, depth + 1);
                    }
                }
            }
        }
        Cond::Not(inner, _) => cond_types(inner, used, depth + 1),
        Cond::And(items, _) | Cond::Or(items, _) => {
            for item in items {
                cond_types(item, used, depth + 1);
            }
        }
        Cond::Quant { vars, filter, body, .. } => {
            used.extend(vars.iter().map(|v| v.ty.name.as_str()));
            if let Some(filter) = filter {
                cond_types(filter, used, depth + 1);
            }
            cond_types(body, used, depth + 1);
        }
    }
}

fn effect_types<'a>(effects: &'a [Effect], used: &mut BTreeSet<&'a str>, depth: usize) {
    if depth > MAX_DEPTH {
        return;
    }
    for effect in effects {
        if let Effect::Forall { vars, filter, body, .. } = effect {
            used.extend(vars.iter().map(|v| v.ty.name.as_str()));
            if let Some(filter) = filter {
                cond_types(filter, used, depth + 1);
            }
            effect_types(body, used, depth + 1);
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::check::lints::test_support::{check, codes};

    #[test]
    fn reports_a_type_nothing_refers_to() {
        let diags = check(&[(
            "d.irsd",
            "domain d\ntype item\ntype bowl\npredicate held(o: item)\naction pick(o: item)\n  eff held(o)\n",
        )]);
        assert_eq!(codes(&diags), vec!["W0102"]);
        assert!(diags.iter().any(|d| d.message.contains("`bowl`")));
    }

    #[test]
    fn supertypes_quantifiers_and_objects_count_as_uses() {
        let domain = "domain d\ntype item\ntype surface\ntype cup: item\npredicate held(o: item)\naction pick(o: item)\n  pre not exists s: surface: held(o)\n  eff held(o)\n";
        let problem = "problem p for d\nobject c: cup\ninit held(c)\ngoal held(c)\n";
        assert!(!codes(&check(&[("d.irsd", domain), ("p.irsp", problem)])).contains(&"W0102"));
        // Without the problem, `cup` is only declared.
        assert!(codes(&check(&[("d.irsd", domain)])).contains(&"W0102"));
    }
}
