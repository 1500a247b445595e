//! Lowering problem files into lazy families: the parameters are evaluated once, members are
//! built on demand, and lowering checks a bounded sample of them, reporting each distinct error
//! once.
//!
//! A family may have any number of members (a product of parameter ranges grows fast); nothing
//! here enumerates all of them. Lowering instantiates and checks the first [`CHECK_SAMPLE`]
//! members (every member of a family no larger than that); any other member is built when a
//! command asks for it ([`ProblemInfo::build`], [`ProblemInfo::materialize`]), with its own
//! errors. A command that must enumerate a whole family states its own limit.

use std::borrow::Cow;
use std::collections::{BTreeMap, BTreeSet};
use std::sync::Arc;

use crate::diag::Diag;
use crate::lower::family::{Family, Member, ParamSpace};
use crate::lower::vocab::Domain;
use crate::model::Instance;
use crate::source::SourceFile;
use crate::syntax::ast::ProblemFile;

/// How many members of each family lowering instantiates and checks (and the lints see): the
/// first ones, in family order. The bundled families have at most a few hundred members.
pub const CHECK_SAMPLE: usize = 10_000;

/// A lowered problem file: a lazy family with its checked sample.
#[derive(Clone, Debug)]
pub struct ProblemInfo {
    pub name: String,
    pub file: Arc<SourceFile>,
    /// The number of members of the family (any size; may exceed `instances.len()`).
    pub members: usize,
    /// The first [`CHECK_SAMPLE`] members, instantiated and checked, in order; the first is the
    /// default member. A family of at most [`CHECK_SAMPLE`] members has all of them here.
    pub instances: Vec<Instance>,
    /// The parameters, evaluated once: members are decoded from their index.
    pub params: Vec<ParamSpace>,
    /// Members beyond the sample that a command built ([`ProblemInfo::materialize`]), by index.
    pub built: BTreeMap<usize, Instance>,
    ast: ProblemFile,
    domain: Arc<Domain>,
    ir: Arc<crate::ir::Domain>,
}

/// Lowers a problem file: evaluates its parameters and instantiates the sample, reporting each
/// error once (by span and code).
pub fn lower_problem(
    file: &Arc<SourceFile>,
    ast: &ProblemFile,
    domain: &Arc<Domain>,
    ir: &Arc<crate::ir::Domain>,
    diags: &mut Vec<Diag>,
) -> ProblemInfo {
    let family = Family::new(file, ast);
    diags.extend(family.diags.iter().cloned());
    let mut seen: BTreeSet<(usize, usize, &'static str)> = BTreeSet::new();
    let mut instances = Vec::new();
    for member in family.members().take(CHECK_SAMPLE) {
        let (instance, member_diags) = family.instantiate(domain, ir, &member);
        for diag in member_diags {
            if seen.insert((diag.primary.span.start, diag.primary.span.end, diag.code.code)) {
                diags.push(diag);
            }
        }
        instances.push(instance);
    }
    ProblemInfo {
        name: ast.name.name.clone(),
        file: Arc::clone(file),
        members: family.len(),
        instances,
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

    /// Instantiates any member, with the errors of that member (the sample's were reported by
    /// lowering, a later member's only here).
    pub fn build(&self, index: usize) -> Option<(Instance, Vec<Diag>)> {
        let family = self.family();
        let member = family.member(index)?;
        let (instance, mut diags) = family.instantiate(&self.domain, &self.ir, &member);
        crate::diag::sort_and_dedup(&mut diags);
        Some((instance, diags))
    }

    /// The member with this index if it is built: in the sample, or materialized.
    pub fn instance(&self, index: usize) -> Option<&Instance> {
        self.instances.get(index).or_else(|| self.built.get(&index))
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

    /// Makes [`ProblemInfo::instance`] answer for this member, building it if it is beyond the
    /// sample. A member with errors is not kept: its errors are returned. `Ok(false)`: no such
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
}
