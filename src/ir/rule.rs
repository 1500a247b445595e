//! Lowered rule files: the file's decision mode and each rule's resolved condition, verdict,
//! weight, confidence, support and source.

use std::sync::Arc;

use crate::ir::cond::Cond;
use crate::ir::AuxId;
use crate::source::{SourceFile, Span};
use crate::syntax::ast::Verdict;

/// Where a rule came from: `source LEARNER dataset "..." hash "..." seed N split T, V`.
#[derive(Clone, Debug, PartialEq)]
pub struct Provenance {
    pub learner: String,
    pub dataset: Option<String>,
    /// The content hash of the rows it was learnt from.
    pub hash: Option<String>,
    pub seed: Option<u64>,
    /// The fractions of training and validation rows.
    pub split: Option<(f64, f64)>,
}

/// How the rules of a file decide together: the decision's semantics and a learnt model's
/// (`learn::model::Model` holds the same type, so the two cannot drift apart).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Mode {
    /// The matching rule of highest confidence decides; among equals an `avoid` rule, then the
    /// first in file order; no match means avoid (`decide by confidence`, the default).
    HighestConfidence,
    /// Use iff `bias + Σ weight` over the matching rules, summed in file order starting from
    /// the bias, is > 0 (`decide by vote bias B`).
    WeightedVote { bias: f64 },
}

/// One rule: when `when` holds on a member, use (or avoid) the auxiliary object.
#[derive(Clone, Debug, PartialEq)]
pub struct Rule {
    pub name: String,
    pub verdict: Verdict,
    pub auxiliary: AuxId,
    /// Slot 0 is the auxiliary's variable, bound to the object decided on.
    pub when: Cond,
    /// The rule's `weight` (its vote under [`Mode::WeightedVote`]).
    pub weight: Option<f64>,
    /// The canonical one-line text of each top-level conjunct of `when`, for explanations.
    pub conjuncts: ConjunctTexts,
    /// 1 when the rule states none.
    pub confidence: f64,
    pub support: Option<u64>,
    /// Boxed: most hand-written rules have none, and the rule is stored 10,000 times over.
    pub provenance: Option<Box<Provenance>>,
    pub span: Span,
    /// The rule's name, where lints point.
    pub name_span: Span,
}

/// The one-line texts of a condition's conjuncts in one string, a line each: one allocation
/// per rule instead of one per conjunct (a one-line text never holds a line break).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ConjunctTexts(Box<str>);

impl ConjunctTexts {
    pub fn new<S: AsRef<str>>(texts: impl IntoIterator<Item = S>) -> ConjunctTexts {
        let mut joined = String::new();
        for (i, text) in texts.into_iter().enumerate() {
            if i > 0 {
                joined.push('\n');
            }
            joined.push_str(text.as_ref());
        }
        ConjunctTexts(joined.into_boxed_str())
    }

    /// The texts in the order of [`Cond::conjuncts`]; none for a condition without conjuncts.
    pub fn iter(&self) -> impl Iterator<Item = &str> + '_ {
        // `split` of an empty string would yield one empty text.
        (!self.0.is_empty()).then(|| self.0.split('\n')).into_iter().flatten()
    }
}

/// The rules of one file, in file order.
#[derive(Clone, Debug)]
pub struct RuleSet {
    pub file: Arc<SourceFile>,
    pub name: String,
    pub mode: Mode,
    pub rules: Vec<Rule>,
}

#[cfg(test)]
mod tests {
    use super::ConjunctTexts;

    #[test]
    fn conjunct_texts_keep_each_text_and_none_is_no_text() {
        let texts = ConjunctTexts::new(["init on(a, b)", "count(o: item) >= 3", ""]);
        assert_eq!(texts.iter().collect::<Vec<_>>(), vec!["init on(a, b)", "count(o: item) >= 3", ""]);
        assert_eq!(ConjunctTexts::new(Vec::<String>::new()).iter().count(), 0);
        assert_eq!(ConjunctTexts::new(["x"]).iter().collect::<Vec<_>>(), vec!["x"]);
    }
}
