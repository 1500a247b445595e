//! Lowering rule files: auxiliaries, conditions, the decision mode and weights, confidence,
//! support and unique names.

use std::collections::{BTreeMap, BTreeSet};
use std::sync::Arc;

use crate::diag::{did_you_mean, Diag};
use crate::lower::codes;
use crate::lower::cond::{Place, Resolver};
use crate::lower::vocab::Domain;
use crate::source::{SourceFile, Span};
use crate::syntax::ast::{DecideMode, RuleFile, Verdict};

/// What the unit's earlier rule files declared: where each rule name was first declared, to
/// report duplicates across files, and the first file's decision mode, to report mixed modes.
#[derive(Default)]
pub struct SeenRules<'a> {
    names: BTreeMap<&'a str, (&'a Arc<SourceFile>, Span)>,
    mode: Option<(&'a Arc<SourceFile>, bool)>,
}

impl<'a> SeenRules<'a> {
    pub fn new() -> SeenRules<'a> {
        SeenRules::default()
    }

    fn get(&self, name: &str) -> Option<&(&'a Arc<SourceFile>, Span)> {
        self.names.get(name)
    }

    fn insert(&mut self, name: &'a str, at: (&'a Arc<SourceFile>, Span)) {
        self.names.insert(name, at);
    }
}

/// Reports the file's decision mode against the first file's, and each rule's weight against
/// the mode and its verdict.
fn check_mode<'a>(file: &'a Arc<SourceFile>, ast: &'a RuleFile, seen: &mut SeenRules<'a>, diags: &mut Vec<Diag>) {
    let vote = matches!(ast.mode, Some(DecideMode::Vote { .. }));
    let mode_span = match &ast.mode {
        Some(DecideMode::Vote { span, .. } | DecideMode::Confidence(span)) => *span,
        None => ast.name.span,
    };
    let words = |vote: bool| if vote { "by vote" } else { "by confidence" };
    match seen.mode {
        None => seen.mode = Some((file, vote)),
        Some((first, first_vote)) if first_vote != vote => diags.push(
            Diag::new(
                &codes::MIXED_DECISION_MODES,
                file,
                mode_span,
                format!(
                    "rule file `{}` decides {} but `{}` decides {}",
                    ast.name.name,
                    words(vote),
                    first.path,
                    words(first_vote)
                ),
                format!("this file decides {}", words(vote)),
            )
            .with_help("pass rule files of one mode together, or state the same `decide by` in each"),
        ),
        Some(_) => {}
    }
    for rule in &ast.rules {
        let in_rule = || format!("in rule `{}`", rule.name.name);
        match (&rule.weight, vote) {
            (Some(weight), false) => diags.push(
                Diag::new(
                    &codes::WEIGHT_WITHOUT_VOTE,
                    file,
                    weight.span,
                    format!("rule `{}` states a weight but its file decides by confidence", rule.name.name),
                    "only `decide by vote` adds weights up".to_string(),
                )
                .with_label(rule.name.span, in_rule())
                .with_help("add `decide by vote bias 0` below the header, or remove the weight"),
            ),
            (None, true) => diags.push(
                Diag::new(
                    &codes::MISSING_WEIGHT,
                    file,
                    rule.name.span,
                    format!("rule `{}` states no weight but its file decides by vote", rule.name.name),
                    "this rule would match and change nothing".to_string(),
                )
                .with_help("give the rule a weight: above 0 for `use`, below 0 for `avoid`"),
            ),
            (Some(weight), true) => {
                let agrees = match rule.verdict {
                    Verdict::Use => weight.value > 0.0,
                    Verdict::Avoid => weight.value < 0.0,
                };
                if !agrees {
                    let (verb, side) = match rule.verdict {
                        Verdict::Use => ("use", "above"),
                        Verdict::Avoid => ("avoid", "below"),
                    };
                    diags.push(
                        Diag::new(
                            &codes::WEIGHT_AGAINST_VERDICT,
                            file,
                            weight.span,
                            format!(
                                "rule `{}` says {verb} but its weight `{}` is not {side} 0",
                                rule.name.name,
                                crate::fmt::number_text(weight)
                            ),
                            format!("a `{verb}` rule votes {side} 0"),
                        )
                        .with_label(rule.name.span, in_rule())
                        .with_help(
                            "flip the verdict or the weight's sign; remove a rule of weight 0, which decides nothing",
                        ),
                    );
                }
            }
            (None, false) => {}
        }
    }
}

/// Checks one rule file. `objects` are the objects of the unit's problems with their types
/// (`None` when the unit has no problems, so object names cannot be checked).
pub fn lower_rules<'a>(
    file: &'a Arc<SourceFile>,
    ast: &'a RuleFile,
    domain: &'a Domain,
    objects: Option<&'a BTreeMap<String, BTreeSet<String>>>,
    seen: &mut SeenRules<'a>,
    diags: &mut Vec<Diag>,
) {
    check_mode(file, ast, seen, diags);
    if ast.rules.is_empty() {
        diags.push(
            Diag::new(
                &codes::EMPTY_RULE_FILE,
                file,
                ast.name.span,
                format!("rule file `{}` declares no rule", ast.name.name),
                "no rule follows this header",
            )
            .with_help("add a `rule NAME: use|avoid OBJECT when ...`, or do not pass the file"),
        );
    }
    for rule in &ast.rules {
        let in_rule = || format!("in rule `{}`", rule.name.name);
        let lazy_context = (rule.name.span, "rule", rule.name.name.as_str());
        if let Some((first_file, first_span)) = seen.get(rule.name.name.as_str()) {
            let mut diag = Diag::new(
                &codes::DUPLICATE_RULE,
                file,
                rule.name.span,
                format!("duplicate rule `{}`", rule.name.name),
                "declared again here".to_string(),
            );
            if Arc::ptr_eq(first_file, file) || first_file.path == file.path {
                diag = diag
                    .with_label(*first_span, "first declared here".to_string())
                    .with_help("rename one of the two rules");
            } else {
                let (line, column) = first_file.line_col(first_span.start);
                diag = diag.with_help(format!(
                    "the first rule of this name is in `{}` at {line}:{column}; rename one of the two",
                    first_file.path
                ));
            }
            diags.push(diag);
        } else {
            seen.insert(&rule.name.name, (file, rule.name.span));
        }
        if domain.declared && !domain.auxiliaries.contains_key(&rule.auxiliary.name) {
            let help = did_you_mean(&rule.auxiliary.name, domain.auxiliaries.keys().map(String::as_str))
                .map(|n| format!("did you mean `{n}`?"))
                .unwrap_or_else(|| {
                    if domain.auxiliaries.is_empty() {
                        format!("domain `{}` declares no auxiliary", domain.name)
                    } else {
                        format!(
                            "the auxiliaries of domain `{}` are {}",
                            domain.name,
                            domain.auxiliaries.keys().map(|a| format!("`{a}`")).collect::<Vec<_>>().join(", ")
                        )
                    }
                });
            diags.push(
                Diag::new(
                    &codes::UNKNOWN_AUXILIARY,
                    file,
                    rule.auxiliary.span,
                    format!("unknown auxiliary `{}`", rule.auxiliary.name),
                    format!("not declared in domain `{}`", domain.name),
                )
                .with_label(rule.name.span, in_rule())
                .with_help(help),
            );
        }
        let mut resolver = Resolver {
            domain,
            file,
            diags,
            context: Some(lazy_context),
            place: Place::Rule,
            objects,
            scope: Vec::new(),
        };
        resolver.cond(&rule.when);
        if let Some(confidence) = &rule.confidence {
            if !(0.0..=1.0).contains(&confidence.value) {
                diags.push(
                    Diag::new(
                        &codes::CONFIDENCE_OUT_OF_RANGE,
                        file,
                        confidence.span,
                        format!("confidence `{}` is outside [0, 1]", crate::fmt::number_text(confidence)),
                        "a confidence is a probability".to_string(),
                    )
                    .with_label(rule.name.span, in_rule())
                    .with_help("write a confidence between 0 and 1"),
                );
            }
        }
        if let Some(support) = &rule.support {
            if support.value < 0.0 || support.value.fract() != 0.0 || !support.value.is_finite() {
                diags.push(
                    Diag::new(
                        &codes::INVALID_SUPPORT,
                        file,
                        support.span,
                        format!("support `{}` is not a non-negative integer", crate::fmt::number_text(support)),
                        "support counts training rows".to_string(),
                    )
                    .with_label(rule.name.span, in_rule())
                    .with_help("write a whole number such as `support 41`"),
                );
            }
        }
    }
}
