//! Lowering problem files into lazy families: the parameters are evaluated once and members
//! are built on demand, each with its own errors.
//!
//! A family may have any number of members (a product of parameter ranges grows fast); nothing
//! here enumerates them, and lowering builds none. A command that needs members builds them
//! ([`ProblemInfo::build`], [`ProblemInfo::materialize`], [`ProblemInfo::build_first`]); one that
//! must enumerate a whole family states its own limit (`irsc check` checks the first
//! `check::MEMBER_LIMIT` members, `irsc cpg` refuses a family larger than `cpg::job::MAX_MEMBERS`).

use std::borrow::Cow;
use std::collections::{BTreeMap, BTreeSet};
use std::sync::Arc;

use crate::diag::Diag;
use crate::lower::family::{Family, Member, ParamSpace};
use crate::lower::vocab::Domain;
use crate::model::Instance;
use crate::source::SourceFile;
use crate::syntax::ast::ProblemFile;

/// How large the members [`ProblemInfo::check_first`] keeps may be in all: objects, initial
/// facts, goal literals and bodies summed over the members. The bundled families hold a few
/// thousand.
pub const BUILD_BUDGET: usize = 1_000_000;

/// A member's size as [`BUILD_BUDGET`] counts it.
fn member_size(instance: &Instance) -> usize {
    instance.objects.len() + instance.init.len() + instance.goal.len() + instance.bodies.len()
}

/// A lowered problem file: a lazy family, with the members a command built.
#[derive(Clone, Debug)]
pub struct ProblemInfo {
    pub name: String,
    pub file: Arc<SourceFile>,
    /// The number of members of the family (any size).
    pub members: usize,
    /// The parameters, evaluated once: members are decoded from their index.
    pub params: Vec<ParamSpace>,
    /// The members a command built and kept ([`ProblemInfo::materialize`],
    /// [`ProblemInfo::build_first`]), by index; empty after lowering.
    pub built: BTreeMap<usize, Instance>,
    ast: ProblemFile,
    domain: Arc<Domain>,
    ir: Arc<crate::ir::Domain>,
}

/// Lowers a problem file: evaluates its parameters (their errors go to `diags`) and builds no
/// member.
pub fn lower_problem(
    file: &Arc<SourceFile>,
    ast: &ProblemFile,
    domain: &Arc<Domain>,
    ir: &Arc<crate::ir::Domain>,
    diags: &mut Vec<Diag>,
) -> ProblemInfo {
    let family = Family::new(file, ast);
    diags.extend(family.diags.iter().cloned());
    ProblemInfo {
        name: ast.name.name.clone(),
        file: Arc::clone(file),
        members: family.len(),
        params: family.params.clone(),
        built: BTreeMap::new(),
        ast: ast.clone(),
        domain: Arc::clone(domain),
        ir: Arc::clone(ir),
    }
}

impl ProblemInfo {
    fn family(&self) -> Family<'_> {
        Family { file: &self.file, problem: &self.ast, params: self.params.clone(), diags: Vec::new() }
    }

    /// The member with this index (its name and parameter values), without instantiating it.
    pub fn member(&self, index: usize) -> Option<Member> {
        self.family().member(index)
    }

    /// Instantiates any member, with the errors of that member.
    pub fn build(&self, index: usize) -> Option<(Instance, Vec<Diag>)> {
        let family = self.family();
        let member = family.member(index)?;
        let (instance, mut diags) = family.instantiate(&self.domain, &self.ir, &member);
        crate::diag::sort_and_dedup(&mut diags);
        Some((instance, diags))
    }

    /// The member with this index if a command built and kept it.
    pub fn instance(&self, index: usize) -> Option<&Instance> {
        self.built.get(&index)
    }

    /// The member with this index, borrowed when it is built, else built now: `Err` with the
    /// member's errors when it has any, `None` when there is no such member.
    pub fn instance_or_build(&self, index: usize) -> Option<Result<Cow<'_, Instance>, Vec<Diag>>> {
        if let Some(instance) = self.instance(index) {
            return Some(Ok(Cow::Borrowed(instance)));
        }
        let (instance, diags) = self.build(index)?;
        Some(if diags.iter().any(Diag::is_error) { Err(diags) } else { Ok(Cow::Owned(instance)) })
    }

    /// Makes [`ProblemInfo::instance`] answer for this member, building it if it is not built
    /// yet. A member with errors is not kept: its errors are returned. `Ok(false)`: no such
    /// member.
    pub fn materialize(&mut self, index: usize) -> Result<bool, Vec<Diag>> {
        if self.instance(index).is_some() {
            return Ok(true);
        }
        let Some((instance, diags)) = self.build(index) else { return Ok(false) };
        if diags.iter().any(Diag::is_error) {
            return Err(diags);
        }
        self.built.insert(index, instance);
        Ok(true)
    }

    /// Builds and keeps the first `limit` members (every member of a family no larger), in
    /// order, each kept with or without errors, so a check sees what did resolve. Returns their
    /// errors and warnings, each distinct one (by span and code) once, in the order found.
    pub fn build_first(&mut self, limit: usize) -> Vec<Diag> {
        self.build_first_within(limit, usize::MAX)
    }

    /// [`ProblemInfo::build_first`] for `irsc check`, which also stops once the kept members
    /// hold [`BUILD_BUDGET`] objects, facts, goals and bodies in all: a family of large members
    /// (`param n in 1..1000` with `n` objects each) then costs memory and checking time bounded
    /// by the budget, not by the family. The members not built are reported as not checked.
    pub fn check_first(&mut self, limit: usize) -> Vec<Diag> {
        self.build_first_within(limit, BUILD_BUDGET)
    }

    fn build_first_within(&mut self, limit: usize, budget: usize) -> Vec<Diag> {
        let family = self.family();
        let mut seen: BTreeSet<(usize, usize, &'static str)> = BTreeSet::new();
        let mut diags = Vec::new();
        let mut built = Vec::new();
        let mut size = 0usize;
        for member in family.members().take(limit) {
            if size >= budget {
                break;
            }
            let (instance, member_diags) = family.instantiate(&self.domain, &self.ir, &member);
            size = size.saturating_add(member_size(&instance));
            for diag in member_diags {
                if seen.insert((diag.primary.span.start, diag.primary.span.end, diag.code.code)) {
                    diags.push(diag);
                }
            }
            built.push((member.index, instance));
        }
        self.built.extend(built);
        diags
    }
}
