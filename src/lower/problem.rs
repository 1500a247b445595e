//! Lowering problem files: every member of the family is instantiated and checked, and each
//! distinct error is reported once.

use std::collections::BTreeMap;
use std::sync::Arc;

use crate::diag::Diag;
use crate::lower::domain::Domain;
use crate::lower::family::Family;
use crate::model::Instance;
use crate::source::SourceFile;
use crate::syntax::ast::ProblemFile;

/// Members beyond this many are neither instantiated nor checked (nor seen by the lints); the
/// bundled families have at most a few hundred members.
pub const MEMBER_LIMIT: usize = 10_000;

/// A lowered problem file: its family size and its instantiated members.
#[derive(Clone, Debug)]
pub struct ProblemInfo {
    pub name: String,
    pub file: Arc<SourceFile>,
    /// The number of members of the family (may exceed `instances.len()`, see [`MEMBER_LIMIT`]).
    pub members: usize,
    /// The first [`MEMBER_LIMIT`] members, in order; the first is the default member.
    pub instances: Vec<Instance>,
}

/// Instantiates every member of a problem file, reporting each error once (by span and code).
pub fn lower_problem(
    file: &Arc<SourceFile>,
    ast: &ProblemFile,
    domain: &Domain,
    ir: &crate::ir::Domain,
    diags: &mut Vec<Diag>,
) -> ProblemInfo {
    let family = Family::new(file, ast);
    diags.extend(family.diags.iter().cloned());
    let mut seen: BTreeMap<(usize, usize, &'static str), ()> = BTreeMap::new();
    let mut instances = Vec::new();
    for member in family.members().take(MEMBER_LIMIT) {
        let (instance, member_diags) = family.instantiate(domain, ir, &member);
        for diag in member_diags {
            let key = (diag.primary.span.start, diag.primary.span.end, diag.code.code);
            if seen.insert(key, ()).is_none() {
                diags.push(diag);
            }
        }
        instances.push(instance);
    }
    ProblemInfo { name: ast.name.name.clone(), file: Arc::clone(file), members: family.len(), instances }
}
