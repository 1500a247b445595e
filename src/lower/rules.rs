//! Lowering rule files: auxiliaries, conditions, confidence, support and unique names.

use std::collections::{BTreeMap, BTreeSet};
use std::sync::Arc;

use crate::diag::{did_you_mean, Diag};
use crate::lower::codes;
use crate::lower::cond::{Place, Resolver};
use crate::lower::vocab::Domain;
use crate::source::{SourceFile, Span};
use crate::syntax::ast::RuleFile;

/// Where each rule name of the unit was first declared, to report duplicates across files.
pub type SeenRules<'a> = BTreeMap<&'a str, (&'a Arc<SourceFile>, Span)>;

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
