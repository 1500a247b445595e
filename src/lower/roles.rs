//! Effort roles: what an action's `effort ROLE` clause says it does, for the reference effort.
//!
//! The reference implementation decides how a step is charged by the first letters of its action's
//! name. The domain says it instead, because the motion constraints alone cannot: `fill` and
//! `place` are both `release, rest-on`, `handover_pick` and `pick` are both `grasp`, and each pair
//! is charged differently. docs/reference/effort.md gives each role's formula.

use std::fmt;
use std::sync::Arc;

use serde::Serialize;

use crate::diag::{did_you_mean, Diag};
use crate::lower::codes;
use crate::source::SourceFile;
use crate::syntax::ast::ActionDecl;

/// An action's role in the reference effort; the names are the reference's action prefixes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum EffortRole {
    /// Moves an object (argument 2) to a target (argument 3), e.g. a loaded tray.
    Carry,
    /// Puts an object (argument 2) down on a target (argument 3).
    Place,
    /// Hands an object (argument 2) over at a target (argument 3); charged like `place`.
    Give,
    /// Moves the hand to an object (argument 2) and takes it.
    Pick,
    /// Moves the hand to an object (argument 2) without taking it.
    Reach,
    /// Moves the hand to a source (argument 3) to fill what it holds.
    Fill,
    /// Pours; the reference charges nothing.
    Pour,
    /// A helper takes an object over; the reference charges nothing.
    Hand,
}

impl EffortRole {
    /// Every role, in the order the reference lists its prefixes.
    pub const ALL: [EffortRole; 8] = [
        EffortRole::Carry,
        EffortRole::Place,
        EffortRole::Reach,
        EffortRole::Pick,
        EffortRole::Fill,
        EffortRole::Pour,
        EffortRole::Give,
        EffortRole::Hand,
    ];

    /// The role's word in the domain language.
    pub fn as_str(self) -> &'static str {
        match self {
            EffortRole::Carry => "carry",
            EffortRole::Place => "place",
            EffortRole::Give => "give",
            EffortRole::Pick => "pick",
            EffortRole::Reach => "reach",
            EffortRole::Fill => "fill",
            EffortRole::Pour => "pour",
            EffortRole::Hand => "hand",
        }
    }

    /// The role a word names, if any.
    pub fn from_name(name: &str) -> Option<EffortRole> {
        EffortRole::ALL.into_iter().find(|role| role.as_str() == name)
    }
}

impl fmt::Display for EffortRole {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// The role of an action's `effort` clause; an unknown role is reported (E0113) and dropped, so
/// the action charges nothing, like an action without the clause.
pub fn lower_role(file: &Arc<SourceFile>, decl: &ActionDecl, diags: &mut Vec<Diag>) -> Option<EffortRole> {
    let role = decl.effort.as_ref()?;
    if let Some(known) = EffortRole::from_name(&role.name) {
        return Some(known);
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
    None
}
