//! W0105 `rule-never-matches`: a rule whose condition is never true.
//!
//! ## What it does
//! Reports a rule whose condition is statically unsatisfiable (a numeric feature bounded to an
//! empty range, such as `count(o: item) < 0` or `misplaced > 2 and misplaced < 1`, or a
//! comparison of two numbers that is false), or, when the unit has problems, a rule that matches
//! no member of any of them. Each rule is evaluated once per member, stopping at the first match.
//!
//! ## Why is this bad?
//! A rule that never matches never decides anything; it usually names an object or a constant
//! the problems do not have, or asks for a count no member reaches.
//!
//! ## Example
//! ```irs
//! rule many: use tray
//!   when count(o: item) > 10       # the family has at most 5 items
//! ```
//!
//! ## Use instead
//! Fix the names or the numbers of the condition, or remove the rule.

use std::collections::BTreeMap;

use crate::check::lints::budget::{Budget, LINT_BUDGET};
use crate::check::lints::LintCtx;
use crate::diag::{counted, thousands, Code, Diag, Severity};
use crate::ir::{self, AuxId};
use crate::lower::eval::World;
use crate::syntax::ast::{CmpOp, Qualifier};

pub static RULE_NEVER_MATCHES: Code = Code {
    code: "W0105",
    name: "rule-never-matches",
    severity: Severity::Warning,
    summary: "a rule whose condition is unsatisfiable, or false on every member of the unit's problems",
    why: "a rule that never matches never decides anything; it usually names something the problems lack or asks for an impossible count",
    example: "rules r for serving\nrule many: use tray\n  when count(o: item) > 10",
    fix: "fix the names or numbers in the condition, or remove the rule",
};

/// Memo tables larger than this many (conjunct, member) cells are not built; rules are then
/// evaluated directly on each member.
const MAX_MEMO_CELLS: usize = 1 << 24;

/// Reports every rule that can never match, saying whether statically or on the members.
///
/// A rule's condition is judged on the member alone, as written: the auxiliary's variable
/// (slot 0) stands for an object of its own name, so a conjunct about the member holds or not
/// whatever object the decision later binds. A condition too large to evaluate (see
/// `World::truth`) counts as matching, so the lint never claims what it could not compute.
pub fn check(ctx: &LintCtx<'_>, diags: &mut Vec<Diag>) {
    let domain = &ctx.lowered.ir;
    let types = &domain.types;
    let instances: Vec<_> = ctx.lowered.problems.iter().flat_map(|p| p.built.values()).collect();
    let worlds: Vec<World<'_>> = instances.iter().map(|i| World::new(i, types)).collect();
    let problems: Vec<String> = ctx.lowered.problems.iter().map(|p| format!("`{}`", p.name)).collect();
    let budget = Budget::new(ctx.lint_steps);
    // Set when the budget ran out inside an evaluation: that rule's result is not known.
    let cut = std::cell::Cell::new(false);
    // Every evaluation draws on the lint's budget; one cut short by it counts as
    // matching, like any evaluation without a defined result.
    let holds = |world: &World<'_>, aux: AuxId, cond: &ir::Cond| {
        let var = domain.auxiliary(aux).map_or("", |a| &*a.var.name);
        let before = budget.left();
        world.limit_steps(before);
        let value = world.truth(domain, cond, &mut vec![var]);
        budget.spend(before.saturating_sub(world.steps_left()));
        if value.is_err() && budget.exhausted() {
            cut.set(true);
        }
        value.unwrap_or(true)
    };
    let mut skipped: Vec<&crate::check::lints::RuleEntry<'_>> = Vec::new();
    // Rules share most of their conjuncts, so each (conjunct, member) truth value is computed
    // once: 0 = not yet known, 1 = false, 2 = true.
    let n_cells = ctx.rules.conjuncts.len().saturating_mul(worlds.len());
    let mut memo: Vec<u8> = if n_cells <= MAX_MEMO_CELLS { vec![0; n_cells] } else { Vec::new() };
    for entry in &ctx.rules.rules {
        let (file, rule) = (entry.file, entry.rule);
        if has_contradiction(&rule.when) {
            // Already an error (E0111); a warning would say the same thing again.
            continue;
        }
        if let Some(reason) = unsatisfiable(rule) {
            diags.push(
                Diag::new(
                    &RULE_NEVER_MATCHES,
                    file,
                    rule.name_span,
                    format!("rule `{}` can never match", rule.name),
                    format!("its condition is unsatisfiable: {reason}"),
                )
                .with_help("fix the numbers in the condition, or remove the rule"),
            );
            continue;
        }
        if worlds.is_empty() {
            continue;
        }
        if budget.exhausted() {
            skipped.push(entry);
            continue;
        }
        let matches_some = worlds.iter().enumerate().any(|(member, world)| {
            if memo.is_empty() {
                return holds(world, rule.auxiliary, &rule.when);
            }
            entry.conjuncts.iter().all(|id| {
                let cell = id * worlds.len() + member;
                match memo.get(cell).copied() {
                    Some(1) => false,
                    Some(2) => true,
                    _ => {
                        let value = ctx.rules.conjuncts.get(*id).is_some_and(|(aux, c)| holds(world, *aux, c));
                        if let Some(slot) = memo.get_mut(cell) {
                            *slot = if value { 2 } else { 1 };
                        }
                        value
                    }
                }
            })
        });
        if cut.get() {
            skipped.push(entry);
            continue;
        }
        if matches_some {
            continue;
        }
        diags.push(
            Diag::new(
                &RULE_NEVER_MATCHES,
                file,
                rule.name_span,
                format!(
                    "rule `{}` matches no member of problem{} {}",
                    rule.name,
                    if problems.len() == 1 { "" } else { "s" },
                    problems.join(", ")
                ),
                if worlds.len() == 1 {
                    "its condition is false on the only member".to_string()
                } else {
                    format!("its condition is false on all {} members", worlds.len())
                },
            )
            .with_help("check the objects, constants and numbers the condition mentions, or remove the rule"),
        );
    }
    if let Some(first) = skipped.first() {
        let evaluated = ctx.rules.rules.len() - skipped.len();
        diags.push(
            Diag::new(
                &LINT_BUDGET,
                first.file,
                first.rule.name_span,
                format!(
                    "`rule-never-matches` checked {} of {} on the members, then stopped",
                    thousands(evaluated as u64),
                    counted(ctx.rules.rules.len() as u64, "rule")
                ),
                format!(
                    "the lint's budget of {} ran out: this rule and {} more were not evaluated on the {}",
                    counted(budget.total(), "evaluation step"),
                    thousands(skipped.len() as u64 - 1),
                    counted(worlds.len() as u64, "member")
                ),
            )
            .with_help(LINT_BUDGET.fix),
        );
    }
}

/// A term as a comparable key: variables by slot, objects by name.
#[derive(Clone, PartialEq, Eq, PartialOrd, Ord)]
enum TermKey {
    Var(u32),
    Object(String),
    Wildcard,
}

impl TermKey {
    fn of(term: &ir::Term) -> TermKey {
        match term {
            ir::Term::Var(var, _) => TermKey::Var(var.slot),
            ir::Term::Object(name, _) => TermKey::Object(name.to_string()),
            ir::Term::Wildcard(_) => TermKey::Wildcard,
        }
    }
}

/// What a literal conjunct says, without its polarity: an atom, or an (in)equality whose
/// sides are sorted so `x = y` and `y = x` share a key.
#[derive(PartialEq, Eq, PartialOrd, Ord)]
enum LiteralKey {
    Atom { qualifier: u8, pred: ir::PredId, args: Vec<TermKey> },
    Equal(TermKey, TermKey),
}

fn atom_key(atom: &ir::Atom) -> LiteralKey {
    let qualifier = match atom.qualifier {
        None => 0,
        Some(Qualifier::Init) => 1,
        Some(Qualifier::Goal) => 2,
    };
    LiteralKey::Atom { qualifier, pred: atom.pred, args: atom.args.iter().map(TermKey::of).collect() }
}

fn equal_key(left: &ir::Term, right: &ir::Term) -> LiteralKey {
    let (a, b) = (TermKey::of(left), TermKey::of(right));
    if a <= b {
        LiteralKey::Equal(a, b)
    } else {
        LiteralKey::Equal(b, a)
    }
}

/// The key and polarity of a literal conjunct: atoms, negated atoms and (in)equalities.
fn literal_key(cond: &ir::Cond) -> Option<(LiteralKey, bool)> {
    match cond {
        ir::Cond::Atom(atom) => Some((atom_key(atom), true)),
        ir::Cond::Equal { left, right, negated, .. } => Some((equal_key(left, right), !negated)),
        ir::Cond::Not(inner, _) => match inner.as_ref() {
            ir::Cond::Atom(atom) => Some((atom_key(atom), false)),
            ir::Cond::Equal { left, right, negated, .. } => Some((equal_key(left, right), *negated)),
            _ => None,
        },
        _ => None,
    }
}

fn has_contradiction(cond: &ir::Cond) -> bool {
    let all = cond.conjuncts();
    let negative = |c: &ir::Cond| matches!(c, ir::Cond::Not(..) | ir::Cond::Equal { negated: true, .. });
    if all.clone().nth(1).is_none() || !all.clone().any(negative) {
        return false;
    }
    let mut seen: BTreeMap<LiteralKey, bool> = BTreeMap::new();
    for conjunct in all {
        if let Some((key, positive)) = literal_key(conjunct) {
            if seen.get(&key).is_some_and(|p| *p != positive) {
                return true;
            }
            seen.insert(key, positive);
        }
    }
    false
}

/// The bounds a conjunction puts on one numeric feature.
struct Range<'c> {
    integer: bool,
    lo: f64,
    lo_strict: bool,
    hi: f64,
    hi_strict: bool,
    excluded: Vec<f64>,
    text: Vec<&'c str>,
}

impl Range<'_> {
    fn new(integer: bool) -> Self {
        Range {
            integer,
            lo: 0.0,
            lo_strict: false,
            hi: f64::INFINITY,
            hi_strict: false,
            excluded: Vec::new(),
            text: Vec::new(),
        }
    }

    /// Adds `feature op value`.
    fn constrain(&mut self, op: CmpOp, value: f64) {
        match op {
            CmpOp::Lt => self.upper(value, true),
            CmpOp::Le => self.upper(value, false),
            CmpOp::Gt => self.lower(value, true),
            CmpOp::Ge => self.lower(value, false),
            CmpOp::Eq => {
                self.lower(value, false);
                self.upper(value, false);
            }
            CmpOp::Ne => self.excluded.push(value),
        }
    }

    fn lower(&mut self, value: f64, strict: bool) {
        if value > self.lo || (value == self.lo && strict) {
            self.lo = value;
            self.lo_strict = strict;
        }
    }

    fn upper(&mut self, value: f64, strict: bool) {
        if value < self.hi || (value == self.hi && strict) {
            self.hi = value;
            self.hi_strict = strict;
        }
    }

    fn is_empty(&self) -> bool {
        let (lo, hi) = if self.integer {
            let lo = if self.lo_strict { self.lo.floor() + 1.0 } else { self.lo.ceil() };
            let hi = if self.hi_strict { self.hi.ceil() - 1.0 } else { self.hi.floor() };
            if lo > hi {
                return true;
            }
            (lo, hi)
        } else {
            if self.lo > self.hi || (self.lo == self.hi && (self.lo_strict || self.hi_strict)) {
                return true;
            }
            (self.lo, self.hi)
        };
        lo == hi && self.excluded.contains(&lo)
    }
}

fn flip(op: CmpOp) -> CmpOp {
    match op {
        CmpOp::Lt => CmpOp::Gt,
        CmpOp::Le => CmpOp::Ge,
        CmpOp::Gt => CmpOp::Lt,
        CmpOp::Ge => CmpOp::Le,
        CmpOp::Eq => CmpOp::Eq,
        CmpOp::Ne => CmpOp::Ne,
    }
}

/// Why a rule's condition is statically unsatisfiable, if it is: a false comparison of two
/// numbers, or a numeric feature (`count`, `misplaced`: non-negative integers; `distance`:
/// non-negative) bounded to an empty range by the conjunction. Features are compared as lowered
/// (spans aside), conjuncts shown by their canonical text.
fn unsatisfiable(rule: &ir::Rule) -> Option<String> {
    // Few features per rule: a linear search keeps the IR free of an ordering on conditions.
    let mut ranges: Vec<(&ir::Num, Range<'_>)> = Vec::new();
    for (conjunct, text) in rule.when.conjuncts().zip(rule.conjuncts.iter()) {
        let ir::Cond::Compare { left, op, right, .. } = conjunct else { continue };
        let (feature, op, value) = match (left.as_ref(), right.as_ref()) {
            (ir::Num::Number(a, _), ir::Num::Number(b, _)) => {
                if !crate::lower::eval::compare(*a, *op, *b) {
                    return Some(format!("`{text}` is false"));
                }
                continue;
            }
            (feature, ir::Num::Number(b, _)) => (feature, *op, *b),
            (ir::Num::Number(a, _), feature) => (feature, flip(*op), *a),
            _ => continue,
        };
        let position = match ranges.iter().position(|(f, _)| *f == feature) {
            Some(position) => position,
            None => {
                ranges.push((feature, Range::new(!matches!(feature, ir::Num::Distance { .. }))));
                ranges.len() - 1
            }
        };
        let Some((_, range)) = ranges.get_mut(position) else { continue };
        range.constrain(op, value);
        range.text.push(text);
        if range.is_empty() {
            let what = if range.text.len() == 1 { "can never hold" } else { "cannot all hold" };
            let shown: Vec<String> = range.text.iter().map(|c| format!("`{c}`")).collect();
            return Some(format!("{} {what}", shown.join(" and ")));
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use crate::check::lints::test_support::{check, codes};

    const DOMAIN: &str = "domain d\ntype item\ntype tray\ntype table\nconstant dining: table\npredicate on(s: table, o: item)\npredicate loaded(t: tray)\naction load(t: tray)\n  eff loaded(t)\naction put(s: table, o: item)\n  eff on(s, o)\nauxiliary tray(t: tray)\n  prepare loaded(t)\n  share load\n";
    const PROBLEM: &str = "problem p for d\nparam n in 1..3\nobject o{i}: item for i in 1..n\nobject t: tray\ngoal on(dining, o{i}) for i in 1..n\n";

    fn warnings(rule: &str, with_problem: bool) -> Vec<String> {
        let rules = format!("rules r for d\nrule a: use tray\n  when {rule}\n");
        let mut files = vec![("d.irsd", DOMAIN), ("r.irs", rules.as_str())];
        if with_problem {
            files.push(("p.irsp", PROBLEM));
        }
        check(&files).into_iter().filter(|d| d.code.code == "W0105").map(|d| d.primary.text.into_owned()).collect()
    }

    #[test]
    fn statically_unsatisfiable_conditions_are_reported() {
        for rule in [
            "count(o: item) < 0",
            "misplaced > 2 and misplaced < 3",
            "1 > 2",
            "distance(dining, dining) < 0",
            "count(o: item) = 1 and count(o: item) != 1",
        ] {
            let found = warnings(rule, false);
            assert_eq!(found.len(), 1, "{rule}: {found:?}");
            assert!(found.iter().all(|l| l.starts_with("its condition is unsatisfiable")), "{rule}: {found:?}");
        }
    }

    #[test]
    fn rules_matching_no_member_are_reported() {
        let found = warnings("count(o: item) > 3", true);
        assert_eq!(found, vec!["its condition is false on all 3 members".to_string()]);
        // An object no member declares is an error; the rule then matches nothing, but saying so
        // again as a warning would only restate the error, so the rule lints skip it.
        let unknown = codes(&check(&[
            ("d.irsd", DOMAIN),
            ("p.irsp", PROBLEM),
            ("r.irs", "rules r for d\nrule a: use tray\n  when goal on(dining, o9)\n"),
        ]));
        assert!(unknown.contains(&"E0103") && !unknown.contains(&"W0105"), "{unknown:?}");
    }

    #[test]
    fn satisfiable_rules_pass() {
        for rule in [
            "count(o: item) >= 3",
            "goal on(dining, o2)",
            "misplaced >= 1 and misplaced <= 3",
            "not init on(dining, _)",
        ] {
            assert!(warnings(rule, true).is_empty(), "{rule}");
        }
        assert!(warnings("count(o: item) > 3", false).is_empty());
    }
}
