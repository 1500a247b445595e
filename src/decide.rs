//! The IRS decision: evaluate a rule file on a problem member and decide each auxiliary object.
//!
//! See docs/reference/decision.md for the exact semantics (ties, the no-match default, Ψ).

pub mod psi;

use std::sync::Arc;

use serde::Serialize;

use crate::lower::eval::World;
use crate::lower::text::{cond_text, conjuncts};
use crate::lower::Domain;
use crate::model::Instance;
use crate::source::SourceFile;
use crate::syntax::ast::{self, DomainItem, Verdict};

pub use psi::{GroundCond, Literal, SubGoal, SubGoalKind};

/// How auxiliary objects are chosen.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Strategy {
    /// Follow the rules (the IRS planner).
    Irs,
    /// Use no auxiliary object (the plain LGP baseline).
    Never,
    /// Use every auxiliary object (the Control baseline).
    Always,
}

impl Strategy {
    /// The strategy's name as the command line writes it.
    pub fn as_str(self) -> &'static str {
        match self {
            Strategy::Irs => "irs",
            Strategy::Never => "never",
            Strategy::Always => "always",
        }
    }
}

/// The decision for one problem member: a verdict per auxiliary object and the sub-goal sequence Ψ.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Decision {
    pub strategy: Strategy,
    pub problem: String,
    pub member: String,
    /// One entry per auxiliary object, auxiliary declarations in domain order, objects by name.
    pub objects: Vec<ObjectDecision>,
    /// The ordered sub-goals: `prepare` and `share` for each object in use, or only the final
    /// goal when none is used.
    pub psi: Vec<SubGoal>,
}

impl Decision {
    /// The auxiliary objects in use, in decision order.
    pub fn used(&self) -> impl Iterator<Item = &ObjectDecision> {
        self.objects.iter().filter(|o| o.used)
    }

    /// The names of the auxiliary objects decided against: planning leaves out every ground
    /// action that names one of them (see `plan::chain`).
    pub fn avoided(&self) -> Vec<String> {
        self.objects.iter().filter(|o| !o.used).map(|o| o.object.clone()).collect()
    }

    /// The decision as plain text: each object's verdict with its explanation, then Ψ.
    pub fn text(&self) -> String {
        let mut out = format!("member {} of `{}` (strategy {})\n", self.member, self.problem, self.strategy.as_str());
        for object in &self.objects {
            out.push_str(&object.text());
        }
        out.push_str("sub-goals:\n");
        for (index, goal) in self.psi.iter().enumerate() {
            let kind = goal.kind.as_str();
            let about = goal.object.as_ref().map(|o| format!(" `{o}`")).unwrap_or_default();
            let actions = goal.actions.as_ref().map_or_else(|| "all actions".to_string(), |a| a.join(", "));
            out.push_str(&format!("  {}. {kind}{about} with {actions}: {}\n", index + 1, goal.text));
        }
        out
    }
}

impl ObjectDecision {
    /// The verdict and its explanation as indented plain text.
    pub fn text(&self) -> String {
        let verb = if self.used { "use" } else { "avoid" };
        let mut out = format!("{} `{}`: {verb}\n", self.auxiliary, self.object);
        if let Some(rule) = &self.rule {
            let mut line = format!("  rule `{rule}`");
            if let Some(file) = &self.file {
                line.push_str(&format!(" in {file}"));
            }
            if let Some(confidence) = self.confidence {
                line.push_str(&format!(", confidence {}", crate::lower::text::float_text(confidence)));
            }
            if let Some(support) = self.support {
                line.push_str(&format!(", support {support}"));
            }
            if let Some(source) = &self.provenance {
                line.push_str(&format!(", source {}", source.learner));
                if let Some(dataset) = &source.dataset {
                    line.push_str(&format!(" dataset {dataset:?}"));
                }
                if let Some(seed) = source.seed {
                    line.push_str(&format!(" seed {seed}"));
                }
            }
            out.push_str(&line);
            out.push('\n');
        }
        for condition in &self.conditions {
            let held = if condition.held { "held" } else { "did not hold" };
            out.push_str(&format!("    {}: {held}\n", condition.text));
        }
        for other in &self.others {
            let verb = if other.used { "use" } else { "avoid" };
            out.push_str(&format!(
                "  also matched: `{}` ({verb}, confidence {})\n",
                other.rule,
                crate::lower::text::float_text(other.confidence)
            ));
        }
        out.push_str(&format!("  reason: {}\n", self.reason));
        out
    }
}

/// The verdict on one auxiliary object with its explanation.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ObjectDecision {
    /// The `auxiliary` declaration, e.g. `tray`.
    pub auxiliary: String,
    /// The object, e.g. `tray`.
    pub object: String,
    #[serde(rename = "use")]
    pub used: bool,
    /// The deciding rule; `None` when no rule matched or the strategy overrode the rules.
    pub rule: Option<String>,
    /// The path of the file holding the deciding rule.
    pub file: Option<String>,
    /// The deciding rule's confidence (1 when the rule states none).
    pub confidence: Option<f64>,
    pub support: Option<u64>,
    pub provenance: Option<Provenance>,
    /// Each top-level conjunct of the deciding rule's `when` and whether it held.
    pub conditions: Vec<ConditionCheck>,
    /// The other rules about this auxiliary that matched, in file order.
    pub others: Vec<OtherRule>,
    /// Why the verdict is what it is, in one sentence.
    pub reason: String,
}

/// Where a rule came from: `source LEARNER dataset "..." seed N`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Provenance {
    pub learner: String,
    pub dataset: Option<String>,
    pub seed: Option<u64>,
}

/// One conjunct of a rule condition and its value on the member.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ConditionCheck {
    pub text: String,
    pub held: bool,
}

/// A matching rule that did not decide.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct OtherRule {
    pub rule: String,
    pub file: String,
    #[serde(rename = "use")]
    pub used: bool,
    pub confidence: f64,
}

/// A rule that matched, with where it sits, for choosing the deciding one.
struct Match<'a> {
    file: &'a Arc<SourceFile>,
    rule: &'a ast::RuleDecl,
    confidence: f64,
}

/// Decides every auxiliary object of a member under a strategy and derives Ψ.
pub fn decide(
    rules: &[(Arc<SourceFile>, ast::RuleFile)],
    domain_ast: &ast::DomainFile,
    domain: &Domain,
    instance: &Instance,
    strategy: Strategy,
) -> Decision {
    let world = World::new(instance, &domain.types);
    let mut objects = Vec::new();
    let mut used_aux: Vec<(&ast::AuxiliaryDecl, String)> = Vec::new();
    for item in &domain_ast.items {
        let DomainItem::Auxiliary(decl) = item else { continue };
        // `Instance.objects` is a map sorted by name: it keeps no declaration order, so objects
        // are decided in name order.
        for (object, ty) in &instance.objects {
            if !domain.types.is_subtype(ty, &decl.var.ty.name) {
                continue;
            }
            let decision = decide_object(rules, decl, object, &world, strategy);
            if decision.used {
                used_aux.push((decl, object.clone()));
            }
            objects.push(decision);
        }
    }
    let psi = psi::sub_goals(&used_aux, domain, instance, &world);
    Decision { strategy, problem: instance.problem.clone(), member: instance.member.clone(), objects, psi }
}

fn decide_object(
    rules: &[(Arc<SourceFile>, ast::RuleFile)],
    decl: &ast::AuxiliaryDecl,
    object: &str,
    world: &World<'_>,
    strategy: Strategy,
) -> ObjectDecision {
    let mut decision = ObjectDecision {
        auxiliary: decl.name.name.clone(),
        object: object.to_string(),
        used: false,
        rule: None,
        file: None,
        confidence: None,
        support: None,
        provenance: None,
        conditions: Vec::new(),
        others: Vec::new(),
        reason: String::new(),
    };
    match strategy {
        Strategy::Never => {
            decision.reason = "strategy `never` uses no auxiliary object".to_string();
            return decision;
        }
        Strategy::Always => {
            decision.used = true;
            decision.reason = "strategy `always` uses every auxiliary object".to_string();
            return decision;
        }
        Strategy::Irs => {}
    }
    // The auxiliary's variable is bound to the object, so a rule may name it (`init on(_, t)`).
    let mut bindings = vec![(decl.var.name.name.clone(), object.to_string())];
    let mut matches: Vec<Match<'_>> = Vec::new();
    for (file, rule_file) in rules {
        for rule in rule_file.rules.iter().filter(|r| r.auxiliary.name == decl.name.name) {
            if world.holds(&rule.when, &mut bindings) {
                let confidence = rule.confidence.as_ref().map_or(1.0, |c| c.value);
                matches.push(Match { file, rule, confidence });
            }
        }
    }
    let Some(best) = best_match(&matches) else {
        decision.reason = format!("no rule about `{}` matched: the plain plan avoids it", decl.name.name);
        return decision;
    };
    let rule = best.rule;
    decision.used = rule.verdict == Verdict::Use;
    decision.rule = Some(rule.name.name.clone());
    decision.file = Some(best.file.path.clone());
    decision.confidence = Some(best.confidence);
    decision.support = rule.support.as_ref().and_then(count);
    decision.provenance = rule.source.as_ref().map(|p| Provenance {
        learner: p.learner.name.clone(),
        dataset: p.dataset.as_ref().map(|d| d.value.clone()),
        seed: p.seed.as_ref().and_then(count),
    });
    decision.conditions = conjuncts(&rule.when)
        .into_iter()
        .map(|c| ConditionCheck { text: cond_text(c), held: world.holds(c, &mut bindings) })
        .collect();
    decision.others = matches
        .iter()
        .filter(|m| !std::ptr::eq(m.rule, rule))
        .map(|m| OtherRule {
            rule: m.rule.name.name.clone(),
            file: m.file.path.clone(),
            used: m.rule.verdict == Verdict::Use,
            confidence: m.confidence,
        })
        .collect();
    let verb = if decision.used { "use" } else { "avoid" };
    decision.reason = if matches.len() == 1 {
        format!("rule `{}` is the only matching rule and says {verb}", rule.name.name)
    } else {
        format!(
            "rule `{}` has the highest confidence of {} matching rules and says {verb}",
            rule.name.name,
            matches.len()
        )
    };
    decision
}

/// A support or seed as the whole number it must be; the rule lints report any other value.
fn count(number: &ast::Number) -> Option<u64> {
    (number.value >= 0.0 && number.value.fract() == 0.0 && number.value < 1e15).then_some(number.value as u64)
}

/// The deciding match: highest confidence; on equal confidence `avoid` beats `use`, then the
/// first in file order wins.
fn best_match<'m, 'a>(matches: &'m [Match<'a>]) -> Option<&'m Match<'a>> {
    let mut best: Option<&Match<'a>> = None;
    for candidate in matches {
        let better = match best {
            None => true,
            Some(current) => {
                candidate.confidence > current.confidence
                    || (candidate.confidence == current.confidence
                        && candidate.rule.verdict == Verdict::Avoid
                        && current.rule.verdict == Verdict::Use)
            }
        };
        if better {
            best = Some(candidate);
        }
    }
    best
}
