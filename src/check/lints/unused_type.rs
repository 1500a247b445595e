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

use crate::check::lints::LintCtx;
use crate::diag::{Code, Diag, Severity};
use crate::kg::{NodeKind, Relation};
use crate::syntax::ast::DomainItem;

pub static UNUSED_TYPE: Code = Code {
    code: "W0102",
    name: "unused-type",
    severity: Severity::Warning,
    summary: "a type that no declaration, variable or object refers to",
    why: "a type nobody uses cannot type any object; it is usually a leftover or a misspelling of the intended type",
    example: "domain d\ntype item\ntype bowl\npredicate held(o: item)",
    fix: "remove the type, or use it as a supertype, parameter type or object type",
};

/// The relations by which something refers to a type in the unit's graph: a subtype's `is_a`,
/// a constant's, auxiliary's or object's `has_type`, a predicate's or action's parameter
/// (`argN`), a quantified variable (`binds`), a problem's `object` item (`declares_type`).
fn refers(relation: &Relation) -> bool {
    matches!(relation, Relation::IsA | Relation::HasType | Relation::Arg(_) | Relation::Binds | Relation::DeclaresType)
}

/// Reports every declared type the unit's graph has no reference to: a type node without an
/// incoming edge [`refers`] accepts.
pub fn check(ctx: &LintCtx<'_>, diags: &mut Vec<Diag>) {
    let Some((file, domain)) = &ctx.unit.domain else { return };
    for item in &domain.items {
        let DomainItem::Type(decl) = item else { continue };
        if ctx.kg.is_referred_to(NodeKind::Type, &decl.name.name, refers) {
            continue;
        }
        diags.push(
            Diag::new(
                &UNUSED_TYPE,
                file,
                decl.name.span,
                format!("type `{}` is never used", decl.name.name),
                "no supertype list, parameter, variable, constant or object refers to it",
            )
            .with_help("remove it, or use it as the type of a parameter or object"),
        );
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
