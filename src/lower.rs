//! Lowering: resolve names and types across a domain, its problems and rule files, and build the
//! knowledge graph.

pub mod codes;

use std::sync::Arc;

use crate::diag::Diag;
use crate::kg::KnowledgeGraph;
use crate::source::SourceFile;
use crate::syntax::ast;

/// One domain with the problems and rule files that name it: the unit that is lowered and checked.
#[derive(Debug, Default)]
pub struct Unit {
    pub domain: Option<(Arc<SourceFile>, ast::DomainFile)>,
    pub problems: Vec<(Arc<SourceFile>, ast::ProblemFile)>,
    pub rules: Vec<(Arc<SourceFile>, ast::RuleFile)>,
}

/// The result of lowering a unit.
#[derive(Debug, Default)]
pub struct Lowered {
    pub kg: KnowledgeGraph,
    pub diags: Vec<Diag>,
}

/// Resolves names and types and builds the knowledge graph.
pub fn lower_unit(unit: &Unit) -> Lowered {
    let _ = unit;
    Lowered::default()
}
