//! Effort roles: what an action's `effort ROLE` clause says it does, for the reference effort.
//!
//! The reference implementation decides how a step is charged by the first letters of its action's
//! name. The domain says it instead, because the motion constraints alone cannot: `fill` and
//! `place` are both `release, rest-on`, `handover_pick` and `pick` are both `grasp`, and each pair
//! is charged differently. docs/reference/effort.md gives each role's formula.

use std::sync::Arc;

use crate::diag::{did_you_mean, Diag};
use crate::ir::EffortRole;
use crate::lower::codes;
use crate::source::SourceFile;
use crate::syntax::ast::ActionDecl;

/// The role an action's `effort` clause names; `None` without the clause or for an unknown role,
/// which [`check_role`] reports, so the action charges nothing, like one without the clause.
/// `lower::to_ir` puts it on `ir::Action::effort`.
pub fn declared_role(decl: &ActionDecl) -> Option<EffortRole> {
    decl.effort.as_ref().and_then(|role| EffortRole::from_name(&role.name))
}

/// Reports an `effort` clause naming no role (E0113).
pub fn check_role(file: &Arc<SourceFile>, decl: &ActionDecl, diags: &mut Vec<Diag>) {
    let Some(role) = decl.effort.as_ref() else { return };
    if EffortRole::from_name(&role.name).is_some() {
        return;
    }
    let words: Vec<&str> = EffortRole::ALL.iter().map(|r| r.as_str()).collect();
    let help = match did_you_mean(&role.name, words.iter().copied()) {
        Some(close) => format!("did you mean `{close}`?"),
        None => {
            format!("the effort roles are {}", words.iter().map(|w| format!("`{w}`")).collect::<Vec<_>>().join(", "))
        }
    };
    diags.push(
        Diag::new(
            &codes::UNKNOWN_EFFORT_ROLE,
            file,
            role.span,
            format!("unknown effort role `{}`", role.name),
            "not a role the reference effort knows".to_string(),
        )
        .with_label(decl.name.span, format!("in action `{}`", decl.name.name))
        .with_help(help),
    );
}
