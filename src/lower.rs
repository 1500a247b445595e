//! Lowering: resolve names and types across a domain, its problems and rule files.
//!
//! A [`Unit`] is one domain with the problems and rule files that name it. Lowering resolves the
//! domain's vocabulary ([`domain::Domain`]) and its IR, lowers every problem to a lazy family
//! whose members are built on demand ([`problem`]; lowering builds none), and checks the rules
//! against the domain and, when a caller built members ([`lower_unit_with`]), their objects. It never stops at the first error: every item is
//! checked and every problem reported, once. The knowledge graph is built from the unit and its
//! [`Lowered`] result by `kg`, a layer above this one.
//!
//! ```irs
//! domain serving
//! type item
//! predicate held(o: item)
//! action drop(o: item)
//!   pre holdng(o)          # E0102 unknown predicate `holdng`, help: did you mean `held`?
//! ```

pub mod codes;
pub mod cond;
pub mod domain;
pub mod eval;
pub mod family;
pub mod instance;
pub mod problem;
pub mod roles;
pub mod rules;
pub mod scene;
pub mod text;
pub mod to_ir;
pub mod value;
pub mod vocab;

use std::collections::{BTreeMap, BTreeSet};
use std::sync::Arc;

use crate::diag::Diag;
use crate::source::SourceFile;
use crate::syntax::ast;

pub use family::{Family, Member};
pub use problem::ProblemInfo;
pub use vocab::Domain;

/// One domain with the problems and rule files naming it: the unit that is lowered and checked.
#[derive(Debug, Default)]
pub struct Unit {
    pub domain: Option<(Arc<SourceFile>, ast::DomainFile)>,
    pub problems: Vec<(Arc<SourceFile>, ast::ProblemFile)>,
    pub rules: Vec<(Arc<SourceFile>, ast::RuleFile)>,
}

/// The result of lowering a unit.
#[derive(Debug, Default)]
pub struct Lowered {
    /// Every lowering error, sorted and deduplicated.
    pub diags: Vec<Diag>,
    /// The domain's resolved vocabulary (empty, with `declared == false`, without a domain);
    /// shared with the problems, which build members from it.
    pub domain: Arc<Domain>,
    /// The unit's problems in order: lazy families, with the members the caller built.
    pub problems: Vec<ProblemInfo>,
    /// The domain in the IR: actions, auxiliaries and predicates with resolved names (empty
    /// without a domain file); shared with the problems like `domain`.
    pub ir: Arc<crate::ir::Domain>,
    /// The unit's rule files in the IR, in unit order.
    pub rules: Vec<crate::ir::RuleSet>,
}

/// Resolves names and types, building no member: rule files may name any object (they are
/// checked against the objects of members by [`lower_unit_with`], which `irsc check` uses).
pub fn lower_unit(unit: &Unit) -> Lowered {
    lower_unit_with(unit, |_| false)
}

/// Resolves names and types like [`lower_unit`]; `build` is handed the lazy families before the
/// rule files are resolved and may build members ([`ProblemInfo::build_first`]). When it returns
/// true, the rule files are checked against the objects of every member it built (with the
/// types each has); a name no built member has is then unknown.
pub fn lower_unit_with(unit: &Unit, build: impl FnOnce(&mut [ProblemInfo]) -> bool) -> Lowered {
    let mut diags = Vec::new();
    let domain = match &unit.domain {
        Some((file, ast)) => domain::lower_domain(file, ast, &mut diags),
        None => Domain::default(),
    };
    // The domain's IR comes first: members evaluate their goal filters with it.
    let ir = match &unit.domain {
        Some((_, ast)) => to_ir::domain_to_ir(ast, &domain),
        None => crate::ir::Domain::default(),
    };
    // Families build members on demand, so each problem shares the domain.
    let (domain, ir) = (Arc::new(domain), Arc::new(ir));
    let mut problems: Vec<ProblemInfo> =
        unit.problems.iter().map(|(file, ast)| problem::lower_problem(file, ast, &domain, &ir, &mut diags)).collect();
    let objects = build(&mut problems).then(|| problem_objects(&problems));
    // Resolving the rules (their diagnostics) and lowering them to the IR read the same syntax
    // tree and nothing of each other: with many rules they are the largest part of lowering,
    // so they run on two threads. Each half's output is in file order either way.
    let (rule_diags, rules) = rayon::join(
        || {
            let mut rule_diags = Vec::new();
            let mut seen = rules::SeenRules::new();
            for (file, ast) in &unit.rules {
                rules::lower_rules(file, ast, &domain, objects.as_ref(), &mut seen, &mut rule_diags);
            }
            rule_diags
        },
        || unit.rules.iter().map(|(file, ast)| to_ir::rules_to_ir(file, ast, &ir)).collect(),
    );
    diags.extend(rule_diags);
    crate::diag::sort_and_dedup(&mut diags);
    Lowered { diags, domain, problems, ir, rules }
}

/// Every object of every built member with the types it has.
fn problem_objects(problems: &[ProblemInfo]) -> BTreeMap<String, BTreeSet<String>> {
    let mut objects: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for instance in problems.iter().flat_map(|p| p.built.values()) {
        for (name, ty) in &instance.objects {
            if !objects.get(name).is_some_and(|types| types.contains(ty)) {
                objects.entry(name.clone()).or_default().insert(ty.clone());
            }
        }
    }
    objects
}
