//! Lowered rule files: each rule's resolved condition, verdict, confidence, support and source.

use std::sync::Arc;

use crate::ir::cond::Cond;
use crate::ir::AuxId;
use crate::source::{SourceFile, Span};
use crate::syntax::ast::Verdict;

/// Where a rule came from: `source LEARNER dataset "..." seed N`.
#[derive(Clone, Debug, PartialEq)]
pub struct Provenance {
    pub learner: String,
    pub dataset: Option<String>,
    pub seed: Option<u64>,
}

/// One rule: when `when` holds on a member, use (or avoid) the auxiliary object.
#[derive(Clone, Debug, PartialEq)]
pub struct Rule {
    pub name: String,
    pub verdict: Verdict,
    pub auxiliary: AuxId,
    /// Slot 0 is the auxiliary's variable, bound to the object decided on.
    pub when: Cond,
    /// The canonical one-line text of each top-level conjunct of `when`, for explanations.
    pub conjuncts: Vec<String>,
    /// 1 when the rule states none.
    pub confidence: f64,
    pub support: Option<u64>,
    pub provenance: Option<Provenance>,
    pub span: Span,
    /// The rule's name, where lints point.
    pub name_span: Span,
}

/// The rules of one file, in file order.
#[derive(Clone, Debug)]
pub struct RuleSet {
    pub file: Arc<SourceFile>,
    pub name: String,
    pub rules: Vec<Rule>,
}
