//! The IRS decision: evaluate a rule file on a problem member and decide each auxiliary object.
//!
//! See docs/reference/decision.md for the exact semantics (ties, the no-match default, Ψ).

pub mod psi;

use std::sync::Arc;

use serde::Serialize;

use crate::ir;
use crate::lower::eval::World;
use crate::model::{Instance, ObjectId};
use crate::source::SourceFile;
use crate::syntax::ast::Verdict;

pub use psi::{SubGoal, SubGoalKind};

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

    /// The auxiliary objects decided against: planning leaves out every ground action that
    /// binds one of them (see `plan::chain`).
    pub fn avoided(&self) -> Vec<ObjectId> {
        self.objects.iter().filter(|o| !o.used).map(|o| o.id).collect()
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
                if let Some(hash) = &source.hash {
                    line.push_str(&format!(" hash {hash:?}"));
                }
                if let Some(seed) = source.seed {
                    line.push_str(&format!(" seed {seed}"));
                }
                if let Some((train, validation)) = source.split {
                    line.push_str(&format!(" split {train:?}, {validation:?}"));
                }
            }
            out.push_str(&line);
            out.push('\n');
        }
        for condition in &self.conditions {
            let held = if condition.held { "held" } else { "did not hold" };
            out.push_str(&format!("    {}: {held}\n", condition.text));
        }
        if let Some(vote) = &self.vote {
            out.push_str(&format!("  vote: {}\n", vote.text()));
        }
        for passed in &self.passed_over {
            let verb = if passed.used { "use" } else { "avoid" };
            out.push_str(&format!(
                "  passed over: `{}` ({verb}, confidence {}): {} did not hold\n",
                passed.rule,
                crate::lower::text::float_text(passed.confidence),
                passed.failed.join(", ")
            ));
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
    /// The object's id in the member (not serialised: the name says it).
    #[serde(skip)]
    pub id: ObjectId,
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
    /// Under `decide by confidence`: the rules of the other verdict, of at least the deciding
    /// rule's confidence, that did not match — those that would have decided otherwise — in
    /// file order, each with the conjuncts that did not hold. Empty (and left out of JSON)
    /// otherwise.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub passed_over: Vec<PassedOver>,
    /// How the vote came out, for rule files that `decide by vote`; `None` otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub vote: Option<Vote>,
    /// Why the verdict is what it is, in one sentence.
    pub reason: String,
}

/// The weighted vote on one object: `score = bias + Σ weight` of the matching rules, summed in
/// file order; the object is used iff `score > 0`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Vote {
    pub bias: f64,
    /// The matching rules with their weights, in file order.
    pub rules: Vec<RuleVote>,
    pub score: f64,
}

/// One matching rule's vote.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RuleVote {
    pub file: String,
    pub rule: String,
    pub weight: f64,
}

impl Vote {
    /// `bias -0.25, +0.93 `far`, -0.4 `near` = 0.28 > 0`.
    pub fn text(&self) -> String {
        let float = crate::lower::text::float_text;
        let mut out = format!("bias {}", float(self.bias));
        for rule in &self.rules {
            let sign = if rule.weight >= 0.0 { "+" } else { "" };
            out.push_str(&format!(", {sign}{} `{}`", float(rule.weight), rule.rule));
        }
        let compare = if self.score > 0.0 { ">" } else { "<=" };
        out.push_str(&format!(" = {} {compare} 0", float(self.score)));
        out
    }
}

/// Where a rule came from: `source LEARNER dataset "..." hash "..." seed N split T, V`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Provenance {
    pub learner: String,
    pub dataset: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub hash: Option<String>,
    pub seed: Option<u64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub split: Option<(f64, f64)>,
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

/// A rule that did not match and would have outranked the deciding rule had it matched.
/// Fields in key order: the plan report's JSON keys are sorted at every depth.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PassedOver {
    pub confidence: f64,
    /// The top-level conjuncts of its `when` that did not hold.
    pub failed: Vec<String>,
    pub file: String,
    pub rule: String,
    #[serde(rename = "use")]
    pub used: bool,
}

/// A rule that matched, with where it sits, for choosing the deciding one.
struct Match<'a> {
    file: &'a Arc<SourceFile>,
    rule: &'a ir::Rule,
}

/// Decides every auxiliary object of a member under a strategy and derives Ψ.
pub fn decide(rules: &[ir::RuleSet], domain: &ir::Domain, instance: &Instance, strategy: Strategy) -> Decision {
    let world = World::new(instance, &domain.types);
    let mut objects = Vec::new();
    let mut used_aux: Vec<(&ir::Auxiliary, String)> = Vec::new();
    for (index, auxiliary) in domain.auxiliaries.iter().enumerate() {
        let id = ir::AuxId(index as u32);
        // `Instance.objects` is a map sorted by name: it keeps no declaration order, so objects
        // are decided in name order.
        for ((object, ty), (_, object_id)) in instance.objects.iter().zip(instance.object_ids()) {
            if !domain.types.is_subtype(ty, &auxiliary.var.ty) {
                continue;
            }
            let decision = decide_object(rules, domain, id, auxiliary, (object, object_id), &world, strategy);
            if decision.used {
                used_aux.push((auxiliary, object.clone()));
            }
            objects.push(decision);
        }
    }
    let psi = psi::sub_goals(&used_aux, domain, instance, &world);
    Decision { strategy, problem: instance.problem.clone(), member: instance.member.clone(), objects, psi }
}

/// Whether a rule condition holds with the auxiliary's variable (slot 0) bound to `object`. A
/// condition too large to evaluate (see `World::truth`) does not hold: the rule does not match.
fn rule_holds(world: &World<'_>, domain: &ir::Domain, cond: &ir::Cond, object: &str) -> bool {
    world.truth(domain, cond, &mut vec![object]).unwrap_or(false)
}

/// Each top-level conjunct of a rule's `when`, as canonical text, and whether it holds.
fn conjunct_checks(world: &World<'_>, domain: &ir::Domain, rule: &ir::Rule, object: &str) -> Vec<ConditionCheck> {
    rule.when
        .conjuncts()
        .zip(rule.conjuncts.iter())
        .map(|(c, text)| ConditionCheck { text: text.to_string(), held: rule_holds(world, domain, c, object) })
        .collect()
}

fn decide_object(
    rules: &[ir::RuleSet],
    domain: &ir::Domain,
    id: ir::AuxId,
    auxiliary: &ir::Auxiliary,
    (object, object_id): (&str, ObjectId),
    world: &World<'_>,
    strategy: Strategy,
) -> ObjectDecision {
    let mut decision = ObjectDecision {
        auxiliary: auxiliary.name.clone(),
        object: object.to_string(),
        id: object_id,
        used: false,
        rule: None,
        file: None,
        confidence: None,
        support: None,
        provenance: None,
        conditions: Vec::new(),
        others: Vec::new(),
        passed_over: Vec::new(),
        vote: None,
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
    let mut matches: Vec<Match<'_>> = Vec::new();
    for set in rules {
        for rule in set.rules.iter().filter(|r| r.auxiliary == id) {
            if rule_holds(world, domain, &rule.when, object) {
                matches.push(Match { file: &set.file, rule });
            }
        }
    }
    // The first file's mode is the unit's: files of one unit that state different modes are an
    // error (E0210 mixed-decision-modes), so this only chooses for unchecked input.
    let mode = rules.first().map_or(ir::rule::Mode::HighestConfidence, |set| set.mode);
    let best = match mode {
        ir::rule::Mode::HighestConfidence => best_match(&matches),
        ir::rule::Mode::WeightedVote { .. } => {
            let vote = weighted_vote(rules, &matches);
            decision.used = vote.score > 0.0;
            let verb = if decision.used { "use" } else { "avoid" };
            let above = if decision.used { "above" } else { "not above" };
            decision.reason = match vote.rules.len() {
                0 => format!("no rule about `{}` matched and the bias alone is {above} 0: {verb}", auxiliary.name),
                n => format!(
                    "the bias and the weights of {} sum to {}, {above} 0: {verb}",
                    crate::diag::counted(n as u64, "matching rule"),
                    crate::lower::text::float_text(vote.score)
                ),
            };
            decision.vote = Some(vote);
            strongest_voter(&matches, decision.used)
        }
    };
    let Some(best) = best else {
        if decision.vote.is_none() {
            decision.reason = format!("no rule about `{}` matched: the plain plan avoids it", auxiliary.name);
        }
        return decision;
    };
    let rule = best.rule;
    let voted = decision.vote.is_some();
    decision.used = if voted { decision.used } else { rule.verdict == Verdict::Use };
    decision.rule = Some(rule.name.clone());
    decision.file = Some(best.file.path.clone());
    decision.confidence = Some(rule.confidence);
    decision.support = rule.support;
    decision.provenance = rule.provenance.as_ref().map(|p| Provenance {
        learner: p.learner.clone(),
        dataset: p.dataset.clone(),
        hash: p.hash.clone(),
        seed: p.seed,
        split: p.split,
    });
    decision.conditions = conjunct_checks(world, domain, rule, object);
    decision.others = matches
        .iter()
        .filter(|m| !std::ptr::eq(m.rule, rule))
        .map(|m| OtherRule {
            rule: m.rule.name.clone(),
            file: m.file.path.clone(),
            used: m.rule.verdict == Verdict::Use,
            confidence: m.rule.confidence,
        })
        .collect();
    if voted {
        return decision;
    }
    decision.passed_over = passed_over(rules, domain, id, rule, world, object);
    let verb = if decision.used { "use" } else { "avoid" };
    decision.reason = if matches.len() == 1 {
        format!("rule `{}` is the only matching rule and says {verb}", rule.name)
    } else {
        format!("rule `{}` has the highest confidence of {} matching rules and says {verb}", rule.name, matches.len())
    };
    decision
}

/// The rules about the auxiliary with the other verdict and at least the deciding rule's
/// confidence that did not match: had one held, it would have decided instead (at equal
/// confidence an `avoid` rule outranks a `use` rule, and a `use` rule outranks an `avoid` rule
/// only at higher confidence).
fn passed_over(
    rules: &[ir::RuleSet],
    domain: &ir::Domain,
    id: ir::AuxId,
    decider: &ir::Rule,
    world: &World<'_>,
    object: &str,
) -> Vec<PassedOver> {
    let outranks = |rule: &ir::Rule| match rule.verdict {
        Verdict::Avoid => rule.confidence >= decider.confidence,
        Verdict::Use => rule.confidence > decider.confidence,
    };
    let mut out = Vec::new();
    for set in rules {
        for rule in set.rules.iter().filter(|r| r.auxiliary == id && r.verdict != decider.verdict && outranks(r)) {
            if rule_holds(world, domain, &rule.when, object) {
                continue;
            }
            let failed =
                conjunct_checks(world, domain, rule, object).into_iter().filter(|c| !c.held).map(|c| c.text).collect();
            out.push(PassedOver {
                rule: rule.name.clone(),
                file: set.file.path.clone(),
                used: rule.verdict == Verdict::Use,
                confidence: rule.confidence,
                failed,
            });
        }
    }
    out
}

/// The deciding match: highest confidence; on equal confidence `avoid` beats `use`, then the
/// first in file order wins.
fn best_match<'m, 'a>(matches: &'m [Match<'a>]) -> Option<&'m Match<'a>> {
    let mut best: Option<&Match<'a>> = None;
    for candidate in matches {
        let better = match best {
            None => true,
            Some(current) => {
                candidate.rule.confidence > current.rule.confidence
                    || (candidate.rule.confidence == current.rule.confidence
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

/// The vote of the matching rules: every file's bias in file order (a file that decides by
/// confidence has none), then, in file order, the weight of each matching rule (a rule without
/// one votes 0). For one file this is exactly `learn::model::Model::predict`'s sum: the same
/// numbers added in the same order.
fn weighted_vote(rules: &[ir::RuleSet], matches: &[Match<'_>]) -> Vote {
    let mut score = 0.0;
    let mut bias = 0.0;
    for set in rules {
        if let ir::rule::Mode::WeightedVote { bias: b } = set.mode {
            score += b;
            bias += b;
        }
    }
    let mut votes = Vec::with_capacity(matches.len());
    for m in matches {
        let weight = m.rule.weight.unwrap_or(0.0);
        score += weight;
        votes.push(RuleVote { file: m.file.path.clone(), rule: m.rule.name.clone(), weight });
    }
    Vote { bias, rules: votes, score }
}

/// The rule an explanation names for a vote: the matching rule that pushed hardest towards the
/// verdict (largest weight for `use`, most negative for `avoid`), the first among equals; `None`
/// when no matching rule voted for the verdict (the bias decided).
fn strongest_voter<'m, 'a>(matches: &'m [Match<'a>], used: bool) -> Option<&'m Match<'a>> {
    let pull = |m: &Match<'_>| {
        let weight = m.rule.weight.unwrap_or(0.0);
        if used {
            weight
        } else {
            -weight
        }
    };
    let mut best: Option<&Match<'a>> = None;
    for candidate in matches.iter().filter(|m| pull(m) > 0.0) {
        if best.is_none_or(|b| pull(candidate) > pull(b)) {
            best = Some(candidate);
        }
    }
    best
}
