//! A learnt model as a `.irs` file: every literal becomes its feature's own rule condition, the
//! file is printed by the formatter, re-parsed, lowered and checked against its task, rules a
//! lint would flag are pruned, and the text returned decides exactly as the model predicts.
//!
//! ```text
//!  Model ─► literals folded per task ─► text ─► parse ─► print_rules ─► check (unit) ─┐
//!                                                  ▲    prune W0104 / W0105 rules ◄────┘
//!                                                  └──── until clean; fmt --check ─► text
//! ```
//!
//! A literal whose condition is no valid condition of the target task (a fact over a predicate
//! or an object the task's domain and problems lack, a count of a type it does not declare, a
//! distance to a body it does not have: possible with `--pool`, where one model is learnt over
//! several tasks' columns) is folded to the constant the training table gives every row of that
//! task: a binary feature the row does not record is 0 (`Holds` false, `Fails` true), a numeric
//! one is NaN (every threshold false). The decision evaluates the remaining literals on the
//! member as the table recorded them, so the file and `Model::predict` agree on every row.

use std::collections::{BTreeMap, BTreeSet};
use std::sync::Arc;

use crate::diag::Diag;
use crate::learn::model::{Body, LearnedRule, Literal, Mode, Model, Test};
use crate::learn::table::{ColumnKind, Table};
use crate::lower::Unit;
use crate::source::{FileKind, SourceFile, Span};
use crate::syntax::ast::{self, Verdict};

/// What the provenance clause of every emitted rule says.
#[derive(Clone, Debug, PartialEq)]
pub struct Source {
    /// The dataset's name as given (the file names, joined by `, `).
    pub dataset: String,
    /// The content hash of the rows learnt from ([`content_hash`]).
    pub hash: String,
    pub seed: u64,
    /// The fractions of training and validation rows.
    pub split: (f64, f64),
}

/// The task a file is emitted for: its domain and problems, which the file is checked against.
pub struct Target<'a> {
    pub domain: &'a (Arc<SourceFile>, ast::DomainFile),
    pub problems: &'a [(Arc<SourceFile>, ast::ProblemFile)],
    /// The task's name, as the rows' `task` and the file name `rules <learner>_<task>` write it.
    pub task: &'a str,
    /// The path the file will have (in diagnostics of the emitted file).
    pub path: &'a str,
    /// The task's rows in the table: pruning a rule must leave their predictions unchanged.
    pub rows: &'a [usize],
}

/// The verified file and what it holds.
#[derive(Clone, Debug, PartialEq)]
pub struct Emitted {
    pub text: String,
    /// The rules the file holds.
    pub rules: usize,
    /// Their literals (conditions), after folding and merging.
    pub conditions: usize,
    /// The model's rules left out: never matching (statically, or on every checked member),
    /// subsumed (highest confidence only) or of weight 0 (vote only).
    pub pruned: usize,
}

#[derive(Debug)]
pub enum EmitError {
    /// A rule decides one auxiliary object of one domain: the domain must declare exactly one.
    Auxiliary { domain: String, count: usize },
    /// A highest-confidence model's rule has a confidence outside [0, 1], which no rule file
    /// may state (E0202).
    Confidence { rule: usize, value: f64 },
    /// The emitted file has syntax or lowering errors, or is not fmt-clean: a bug here.
    Invalid { text: String, diags: Vec<Diag>, detail: String },
}

impl std::fmt::Display for EmitError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            EmitError::Auxiliary { domain, count } => {
                write!(f, "domain `{domain}` declares {count} auxiliaries; a learnt rule file decides exactly one")
            }
            EmitError::Confidence { rule, value } => {
                write!(f, "rule {rule} of the model has confidence {value}, outside [0, 1]")
            }
            EmitError::Invalid { detail, .. } => write!(f, "the emitted rule file is invalid: {detail}"),
        }
    }
}

/// The FNV-1a 64-bit hash of the given byte strings in order, each followed by a newline, as
/// `fnv1a64:` and 16 hex digits: the dataset's content hash in the provenance clause. Not a
/// cryptographic hash; it tells datasets apart, which is all provenance asks of it.
pub fn content_hash<'a>(parts: impl IntoIterator<Item = &'a [u8]>) -> String {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    let mut eat = |byte: u8| {
        hash ^= u64::from(byte);
        hash = hash.wrapping_mul(0x0000_0100_0000_01b3);
    };
    for part in parts {
        part.iter().for_each(|&b| eat(b));
        eat(b'\n');
    }
    format!("fnv1a64:{hash:016x}")
}

/// The shortest text that reads back as exactly `value` (the rule language's number syntax).
fn number(value: f64) -> String {
    format!("{value:?}")
}

/// One literal after folding: a condition to print, or a constant.
#[derive(Clone, Debug, PartialEq)]
enum Lit {
    Const(bool),
    /// A binary column: its fact holds (`true`) or fails.
    Fact {
        column: usize,
        holds: bool,
    },
    AtMost {
        column: usize,
        t: f64,
    },
    Above {
        column: usize,
        t: f64,
    },
    /// A numeric column compared for equality (a learner's `Holds`/`Fails` on a count).
    Equals {
        column: usize,
        v: f64,
    },
}

/// Folds a literal to its form on the target: constants for invalid columns (the table's value
/// for every row of the task) and for tests that no value, or every value, passes.
fn fold(literal: &Literal, table: &Table, valid: &BTreeSet<usize>) -> Lit {
    let Some(column) = table.columns.get(literal.column) else { return Lit::Const(false) };
    let c = literal.column;
    if !valid.contains(&c) {
        let value = match column.kind {
            ColumnKind::Binary => 0.0,
            ColumnKind::Numeric => f64::NAN,
        };
        return Lit::Const(literal.test.holds(value));
    }
    match (column.kind, literal.test) {
        (ColumnKind::Binary, Test::Holds) => Lit::Fact { column: c, holds: true },
        (ColumnKind::Binary, Test::Fails) => Lit::Fact { column: c, holds: false },
        // A binary column holds 0 or 1 only.
        (ColumnKind::Binary, Test::AtMost(t)) => match (t >= 1.0, t >= 0.0) {
            (true, _) => Lit::Const(true),
            (false, true) => Lit::Fact { column: c, holds: false },
            (false, false) => Lit::Const(false),
        },
        (ColumnKind::Binary, Test::Above(t)) => match (t >= 1.0, t >= 0.0) {
            (true, _) => Lit::Const(false),
            (false, true) => Lit::Fact { column: c, holds: true },
            // `t` is below 0 or NaN: every 0/1 value is above a negative `t`, none above NaN.
            (false, false) => Lit::Const(!t.is_nan()),
        },
        (ColumnKind::Numeric, Test::Holds) => Lit::Equals { column: c, v: 1.0 },
        (ColumnKind::Numeric, Test::Fails) => Lit::Equals { column: c, v: 0.0 },
        (ColumnKind::Numeric, Test::AtMost(t)) if t.is_nan() || t == f64::NEG_INFINITY => Lit::Const(false),
        (ColumnKind::Numeric, Test::Above(t)) if t.is_nan() || t == f64::INFINITY => Lit::Const(false),
        // `v <= +inf` is `v <= f64::MAX` for every finite v; the features are finite.
        (ColumnKind::Numeric, Test::AtMost(t)) => Lit::AtMost { column: c, t: t.min(f64::MAX) },
        (ColumnKind::Numeric, Test::Above(t)) => Lit::Above { column: c, t: t.max(f64::MIN) },
    }
}

/// A rule's body as the file states it: the conjunction (`all`) or disjunction of the
/// literals; an empty conjunction is `true`.
#[derive(Clone, Debug, PartialEq)]
struct Cond {
    all: bool,
    lits: Vec<Lit>,
}

/// Folds and merges a body: constants decided, duplicate literals dropped, bounds on one column
/// merged (the tightest of a conjunction, the loosest of a disjunction), contradictions found.
/// Every step keeps the body's truth on every row, NaN included.
fn simplify(body: &Body, table: &Table, valid: &BTreeSet<usize>) -> Option<Cond> {
    let all = matches!(body, Body::All(_));
    let mut facts: BTreeMap<usize, bool> = BTreeMap::new();
    let mut at_most: BTreeMap<usize, f64> = BTreeMap::new();
    let mut above: BTreeMap<usize, f64> = BTreeMap::new();
    let mut lits: Vec<Lit> = Vec::new();
    for literal in body.literals() {
        let lit = fold(literal, table, valid);
        match lit {
            // A constant that decides the body: false in a conjunction, true in a disjunction.
            Lit::Const(value) if value != all => {
                return if all { None } else { Some(Cond { all: true, lits: Vec::new() }) };
            }
            Lit::Const(_) => continue,
            Lit::Fact { column, holds } => match facts.get(&column) {
                Some(&seen) if seen == holds => continue,
                // `F and not F` never holds; `F or not F` always does (a fact is 0 or 1).
                Some(_) => return if all { None } else { Some(Cond { all: true, lits: Vec::new() }) },
                None => {
                    facts.insert(column, holds);
                }
            },
            Lit::AtMost { column, t } => {
                let merged = at_most.get(&column).map_or(t, |&old| if all { old.min(t) } else { old.max(t) });
                at_most.insert(column, merged);
                continue;
            }
            Lit::Above { column, t } => {
                let merged = above.get(&column).map_or(t, |&old| if all { old.max(t) } else { old.min(t) });
                above.insert(column, merged);
                continue;
            }
            Lit::Equals { .. } => {
                if lits.contains(&lit) {
                    continue;
                }
            }
        }
        lits.push(lit);
    }
    // Bounds go after the facts, in column order, which no prediction depends on.
    let columns: BTreeSet<usize> = at_most.keys().chain(above.keys()).copied().collect();
    for column in columns {
        let (low, high) = (above.get(&column).copied(), at_most.get(&column).copied());
        if let (true, Some(low), Some(high)) = (all, low, high) {
            // `v > low and v <= high` holds for no v when high <= low.
            if high <= low {
                return None;
            }
        }
        if let Some(t) = low {
            lits.push(Lit::Above { column, t });
        }
        if let Some(t) = high {
            lits.push(Lit::AtMost { column, t });
        }
    }
    if !all && lits.is_empty() {
        return None;
    }
    Some(Cond { all, lits })
}

fn lit_text(lit: &Lit, table: &Table) -> String {
    let key = |column: usize| table.columns.get(column).map(|c| c.key.to_string()).unwrap_or_default();
    match lit {
        Lit::Const(true) => "true".to_string(),
        // Never printed: `simplify` removes constants; `false` has no keyword of its own.
        Lit::Const(false) => "not true".to_string(),
        Lit::Fact { column, holds: true } => key(*column),
        Lit::Fact { column, holds: false } => format!("not {}", key(*column)),
        Lit::AtMost { column, t } => format!("{} <= {}", key(*column), number(*t)),
        Lit::Above { column, t } => format!("{} > {}", key(*column), number(*t)),
        Lit::Equals { column, v } => format!("{} = {}", key(*column), number(*v)),
    }
}

fn cond_text(cond: &Cond, table: &Table) -> String {
    if cond.lits.is_empty() {
        return "true".to_string();
    }
    let texts: Vec<String> = cond.lits.iter().map(|lit| lit_text(lit, table)).collect();
    texts.join(if cond.all { " and " } else { " or " })
}

/// A rule as the file states it, with its index in the model.
struct Planned<'m> {
    index: usize,
    rule: &'m LearnedRule,
    verdict: Verdict,
    cond: Cond,
}

/// The model's file for one task, verified; see the module documentation.
pub fn emit(model: &Model, table: &Table, target: &Target<'_>, source: &Source) -> Result<Emitted, EmitError> {
    let (_, domain) = target.domain;
    let auxiliaries: Vec<&ast::AuxiliaryDecl> = domain
        .items
        .iter()
        .filter_map(|item| match item {
            ast::DomainItem::Auxiliary(decl) => Some(&**decl),
            _ => None,
        })
        .collect();
    let [auxiliary] = auxiliaries.as_slice() else {
        return Err(EmitError::Auxiliary { domain: domain.name.name.clone(), count: auxiliaries.len() });
    };
    let auxiliary = auxiliary.name.name.as_str();
    let used: BTreeSet<usize> =
        model.rules.iter().flat_map(|rule| rule.body.literals().iter().map(|l| l.column)).collect();
    let valid = valid_columns(table, &used, target, auxiliary);
    let mut planned: Vec<Planned<'_>> = Vec::new();
    let mut pruned = 0usize;
    for (index, rule) in model.rules.iter().enumerate() {
        let verdict = match model.mode {
            Mode::HighestConfidence => {
                if !(0.0..=1.0).contains(&rule.confidence) {
                    return Err(EmitError::Confidence { rule: index, value: rule.confidence });
                }
                rule.verdict
            }
            // The vote is the weight's: a rule of weight 0 changes no sum (x + 0 = x), and the
            // verdict a file states is the weight's sign (E0209).
            Mode::WeightedVote { .. } if rule.weight > 0.0 => Verdict::Use,
            Mode::WeightedVote { .. } if rule.weight < 0.0 => Verdict::Avoid,
            Mode::WeightedVote { .. } => {
                pruned += 1;
                continue;
            }
        };
        match simplify(&rule.body, table, &valid) {
            Some(cond) => planned.push(Planned { index, rule, verdict, cond }),
            None => pruned += 1,
        }
    }
    let header = format!("rules {}_{} for {}", model.learner, target.task, domain.name.name);
    let planned_at_first = planned.len();
    let unit_for = |file: Arc<SourceFile>, ast: ast::RuleFile| Unit {
        domain: Some(target.domain.clone()),
        problems: target.problems.to_vec(),
        rules: vec![(file, ast)],
    };
    // Each round prunes the rules the lints flag whose removal changes no prediction of the
    // task's rows; a round that prunes nothing ends it, so it runs at most once per rule.
    loop {
        let text = file_text(&header, model, &planned, table, source, auxiliary);
        let (canonical, ast) = print_verified(&text, target.path)?;
        let file = SourceFile::new(target.path, canonical.as_str());
        let (_, diags) = crate::check::check_unit(&unit_for(Arc::clone(&file), ast));
        let own: Vec<&Diag> = diags.iter().filter(|d| d.file.path == file.path).collect();
        if own.iter().any(|d| d.is_error()) {
            return Err(EmitError::Invalid {
                text: canonical.clone(),
                diags: own.into_iter().cloned().collect(),
                detail: "it has errors".to_string(),
            });
        }
        let flagged: BTreeSet<String> = own
            .iter()
            .filter(|d| {
                d.code.code == crate::check::lints::subsumed_rule::SUBSUMED_RULE.code
                    || d.code.code == crate::check::lints::rule_never_matches::RULE_NEVER_MATCHES.code
            })
            .filter_map(|d| rule_named_at(&file, d.primary.span))
            .collect();
        let before = planned.len();
        for name in &flagged {
            let Some(position) = planned.iter().position(|p| rule_name(p.index) == *name) else { continue };
            let kept: Vec<&LearnedRule> =
                planned.iter().enumerate().filter(|(i, _)| *i != position).map(|(_, p)| p.rule).collect();
            if predictions_kept(model, table, target.rows, &kept) {
                planned.remove(position);
            }
        }
        if planned.len() == before {
            return Ok(Emitted {
                rules: planned.len().max(1),
                conditions: planned.iter().map(|p| p.cond.lits.len()).sum(),
                pruned: pruned + (planned_at_first - planned.len()),
                text: canonical,
            });
        }
    }
}

/// `r<index in the model>`: names that stay the model's even when rules before them are pruned.
fn rule_name(index: usize) -> String {
    format!("r{index}")
}

/// The name of the rule whose name a lint points at (`rule NAME:` in the text).
fn rule_named_at(file: &SourceFile, span: Span) -> Option<String> {
    file.text.get(span.start..span.end).map(str::to_string)
}

/// True when the model with only `kept` of its rules predicts every given row as the whole
/// model does.
fn predictions_kept(model: &Model, table: &Table, rows: &[usize], kept: &[&LearnedRule]) -> bool {
    let smaller =
        Model { learner: model.learner.clone(), mode: model.mode, rules: kept.iter().map(|r| (*r).clone()).collect() };
    rows.iter().all(|&row| smaller.predict(table.row(row)) == model.predict(table.row(row)))
}

fn file_text(
    header: &str,
    model: &Model,
    planned: &[Planned<'_>],
    table: &Table,
    source: &Source,
    auxiliary: &str,
) -> String {
    let mut text = header.to_string();
    match model.mode {
        Mode::HighestConfidence => text.push_str("\n  decide by confidence\n"),
        Mode::WeightedVote { bias } => text.push_str(&format!("\n  decide by vote bias {}\n", number(bias))),
    }
    let provenance = format!(
        "source {} dataset {} hash {} seed {} split {}, {}",
        model.learner,
        quoted(&source.dataset),
        quoted(&source.hash),
        source.seed,
        number(source.split.0),
        number(source.split.1)
    );
    for p in planned {
        let verb = match p.verdict {
            Verdict::Use => "use",
            Verdict::Avoid => "avoid",
        };
        text.push_str(&format!("\nrule {}: {verb} {auxiliary}\n", rule_name(p.index)));
        text.push_str(&format!("  when {}\n", cond_text(&p.cond, table)));
        if matches!(model.mode, Mode::WeightedVote { .. }) {
            text.push_str(&format!("  weight {}\n", number(p.rule.weight)));
        }
        if (0.0..=1.0).contains(&p.rule.confidence) {
            text.push_str(&format!("  confidence {}\n", number(p.rule.confidence)));
        }
        text.push_str(&format!("  support {}\n  {provenance}\n", p.rule.support));
    }
    if planned.is_empty() {
        // Every rule was pruned: the model decides every member alike. A file without rules
        // would say so less plainly (and draw W0206 empty-rule-file), so one rule that always
        // matches states the model's constant decision: under a vote it keeps the score's
        // sign (a positive bias plus itself stays above 0; 0 or less minus 1 stays at most 0),
        // under confidence it is the no-match default, avoid.
        let (verb, weight) = match model.mode {
            Mode::WeightedVote { bias } if bias > 0.0 => ("use", Some(bias)),
            Mode::WeightedVote { .. } => ("avoid", Some(-1.0)),
            Mode::HighestConfidence => ("avoid", None),
        };
        text.push_str(&format!("\nrule {OTHERWISE}: {verb} {auxiliary}\n  when true\n"));
        if let Some(weight) = weight {
            text.push_str(&format!("  weight {}\n", number(weight)));
        }
        text.push_str(&format!("  support 0\n  {provenance}\n"));
    }
    text
}

/// The name of the one rule of a model whose rules were all pruned.
pub const OTHERWISE: &str = "otherwise";

/// A string literal: `"` and `\` escaped, the rule language's only escapes.
fn quoted(text: &str) -> String {
    let mut out = String::with_capacity(text.len() + 2);
    out.push('"');
    for ch in text.chars().filter(|c| *c != '\n') {
        if ch == '"' || ch == '\\' {
            out.push('\\');
        }
        out.push(ch);
    }
    out.push('"');
    out
}

/// Parses the text, prints it with the formatter's printer, and checks that the printed text
/// parses to the same tree and is what `irsc fmt --check` accepts.
fn print_verified(text: &str, path: &str) -> Result<(String, ast::RuleFile), EmitError> {
    let invalid = |text: &str, diags: Vec<Diag>, detail: &str| EmitError::Invalid {
        text: text.to_string(),
        diags,
        detail: detail.to_string(),
    };
    let parsed = crate::syntax::parse_rules(&SourceFile::new(path, text));
    let Some(ast) = parsed.ast.filter(|_| parsed.diags.is_empty()) else {
        return Err(invalid(text, parsed.diags, "it does not parse"));
    };
    let printed = crate::fmt::print_rules(&ast);
    let again = crate::syntax::parse_rules(&SourceFile::new(path, printed.as_str()));
    let Some(reparsed) = again.ast.filter(|_| again.diags.is_empty()) else {
        return Err(invalid(&printed, again.diags, "the printed file does not parse"));
    };
    if reparsed != ast {
        return Err(invalid(&printed, Vec::new(), "the printed file parses to another tree"));
    }
    match crate::fmt::format_source(&SourceFile::new(path, printed.as_str()), FileKind::Rules) {
        Ok(formatted) if formatted == printed => Ok((printed, reparsed)),
        Ok(_) => Err(invalid(&printed, Vec::new(), "it is not in the canonical format")),
        Err(_) => Err(invalid(&printed, Vec::new(), "the formatter rejects it")),
    }
}

/// The columns whose condition is valid on the target task: a probe file with one rule per
/// column is checked against the task, and the columns of rules with errors are invalid.
fn valid_columns(table: &Table, used: &BTreeSet<usize>, target: &Target<'_>, auxiliary: &str) -> BTreeSet<usize> {
    let (_, domain) = target.domain;
    let mut text = format!("rules probe for {}\n", domain.name.name);
    let mut order: Vec<usize> = Vec::new();
    for &column in used {
        let Some(c) = table.columns.get(column) else { continue };
        let when = match c.kind {
            ColumnKind::Binary => c.key.to_string(),
            ColumnKind::Numeric => format!("{} >= 0", c.key),
        };
        text.push_str(&format!("rule c{column}: use {auxiliary}\n  when {when}\n"));
        order.push(column);
    }
    let file = SourceFile::new(format!("{}.probe", target.path), text.as_str());
    let parsed = crate::syntax::parse_rules(&file);
    let Some(ast) = parsed.ast else { return BTreeSet::new() };
    let spans: Vec<(Span, usize)> = ast.rules.iter().map(|r| r.span).zip(order.iter().copied()).collect();
    let mut valid: BTreeSet<usize> = order.iter().copied().collect();
    // A rule that did not parse is missing from `ast.rules`: its column is invalid.
    let parsed_names: BTreeSet<&str> = ast.rules.iter().map(|r| r.name.name.as_str()).collect();
    valid.retain(|column| parsed_names.contains(format!("c{column}").as_str()));
    let unit = Unit {
        domain: Some(target.domain.clone()),
        problems: target.problems.to_vec(),
        rules: vec![(Arc::clone(&file), ast)],
    };
    let lowered = crate::lower::lower_unit_with(&unit, |problems| {
        for problem in problems.iter_mut() {
            // The members' objects are what object names are checked against.
            let _ = problem.check_first(crate::check::MEMBER_LIMIT);
        }
        !problems.is_empty()
    });
    for diag in lowered.diags.iter().filter(|d| d.is_error() && d.file.path == file.path) {
        let at = diag.primary.span.start;
        if let Some((_, column)) = spans.iter().find(|(span, _)| span.start <= at && at <= span.end) {
            valid.remove(column);
        }
    }
    valid
}
