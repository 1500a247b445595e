//! Reading plan files in the IPC format: one `(action arg ...)` per line.

use std::fmt;

use crate::model::Step;
use crate::source::Span;

/// A line of a plan file that is not a step, a comment or blank.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PlanParseError {
    /// 1-based line number.
    pub line: usize,
    pub message: String,
}

impl fmt::Display for PlanParseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "line {}: {}", self.line, self.message)
    }
}

impl std::error::Error for PlanParseError {}

/// Parses a plan: one `(action arg ...)` per line; `;` starts a comment (so the IPC's trailing
/// `; cost = N (unit cost)` line is ignored); blank lines are skipped; names are kept as written
/// (the validator matches them exactly first, then ignoring case). A leading `N:` step index and a
/// trailing `[D]` duration, as temporal planners write them, are accepted and ignored.
pub fn parse_plan(text: &str) -> Result<Vec<Step>, PlanParseError> {
    Ok(parse_plan_located(text)?.into_iter().map(|(step, _)| step).collect())
}

/// [`parse_plan`], with each step's span in `text` (its `(...)`), so that a finding about a step
/// can point at it.
pub fn parse_plan_located(text: &str) -> Result<Vec<(Step, Span)>, PlanParseError> {
    let mut steps = Vec::new();
    let mut line_start = 0;
    for (index, raw) in text.split_inclusive('\n').enumerate() {
        let line = index + 1;
        let start = line_start;
        line_start += raw.len();
        let err = |message: String| PlanParseError { line, message };
        let code = raw.split(';').next().unwrap_or_default().trim();
        if code.is_empty() {
            continue;
        }
        let code = strip_index(code);
        let code = strip_duration(code);
        let Some(inner) = code.strip_prefix('(').and_then(|rest| rest.strip_suffix(')')) else {
            return Err(err(format!("expected a step like `(pick pr2R obj0)`, found `{code}`")));
        };
        if inner.contains(['(', ')']) {
            return Err(err(format!("a step is one flat `(action arg ...)`, found `{code}`")));
        }
        let mut words = inner.split_whitespace().map(str::to_string);
        let Some(action) = words.next() else {
            return Err(err("empty step `()`".to_string()));
        };
        // `code` is a slice of `raw`, so its offset in the line is the distance of the pointers.
        let offset = start + (code.as_ptr() as usize).saturating_sub(raw.as_ptr() as usize);
        steps.push((Step { action, args: words.collect() }, Span::new(offset, offset + code.len())));
    }
    Ok(steps)
}

/// `0.001: (pick a b)` → `(pick a b)`; a line without a numeric `N:` prefix is returned as is.
fn strip_index(code: &str) -> &str {
    match code.split_once(':') {
        Some((prefix, rest))
            if !prefix.trim().is_empty() && prefix.trim().chars().all(|c| c.is_ascii_digit() || c == '.') =>
        {
            rest.trim()
        }
        _ => code,
    }
}

/// `(pick a b) [1]` → `(pick a b)`.
fn strip_duration(code: &str) -> &str {
    match code.rfind('[') {
        Some(at) if code.ends_with(']') => code.get(..at).unwrap_or(code).trim_end(),
        _ => code,
    }
}

/// The plan in the IPC format: one step a line, then the cost as a comment, as VAL and Fast
/// Downward write it. `unit` says whether every action costs 1.
pub fn plan_text(plan: &[Step], cost: f64, unit: bool) -> String {
    let mut text: String = plan.iter().map(|step| format!("{}\n", step.text())).collect();
    let kind = if unit { "unit" } else { "general" };
    text.push_str(&format!("; cost = {} ({kind} cost)\n", crate::plan::validate::cost_text(cost)));
    text
}
