//! The registry of every diagnostic code: the source of `irsc explain` and docs/diagnostics.md.
//!
//! It sits above every stage because it collects each stage's codes file; `diag` itself depends
//! only on `source`, so any stage can report diagnostics without depending on the others.

use crate::diag::{Code, Severity};

/// Every registered code, sorted by code.
pub fn all() -> Vec<&'static Code> {
    let mut codes: Vec<&'static Code> = Vec::new();
    codes.extend_from_slice(crate::syntax::codes::ALL);
    codes.extend_from_slice(crate::lower::codes::ALL);
    codes.extend_from_slice(crate::check::lints::ALL);
    codes.extend_from_slice(crate::driver::codes::ALL);
    codes.extend_from_slice(crate::diag::ALL);
    codes.extend_from_slice(crate::pddl::codes::ALL);
    codes.extend_from_slice(crate::pddl::export::codes::ALL);
    codes.extend_from_slice(crate::cpg::codes::ALL);
    codes.extend_from_slice(crate::plan::codes::ALL);
    codes.extend_from_slice(crate::geom::codes::ALL);
    codes.extend_from_slice(crate::output::codes::ALL);
    codes.extend_from_slice(crate::learn::codes::ALL);
    codes.extend_from_slice(crate::motion::codes::ALL);
    codes.extend_from_slice(crate::lgp::codes::ALL);
    codes.sort_by_key(|code| code.code);
    codes
}

/// Looks a code up by its code (`E0101`, case-insensitive) or its name (`unknown-predicate`).
pub fn lookup(code_or_name: &str) -> Option<&'static Code> {
    all().into_iter().find(|code| code.code.eq_ignore_ascii_case(code_or_name) || code.name == code_or_name)
}

/// The text of docs/diagnostics.md: an index table, then a section per code with its severity,
/// summary, why, an example and the fix. A test keeps the file equal to this.
pub fn markdown() -> String {
    let codes = all();
    let mut out = String::new();
    out.push_str("# Diagnostics\n\n");
    out.push_str(
        "<!-- Generated from the code registry by `irs::registry::markdown()`; do not edit.\n     \
         Regenerate with `IRS_UPDATE_DOCS=1 cargo test`. -->\n\n",
    );
    out.push_str(
        "Every diagnostic `irsc` reports has a stable code and a kebab-case name.\n\
         Codes are never reused.\n\
         `irsc explain CODE` (or `irsc explain NAME`) prints the same entry; `irsc explain --all` lists them.\n\n\
         Ranges: E00xx syntax, E01xx domain resolution, E02xx rule files, E03xx problem files, \
         families and scenes, E04xx the driver (files, domain lookup), E05xx PDDL import, E06xx dataset files, \
         E07xx planning (internal plan failures, the reference effort), E08xx geometry (kinematic chains), E09xx output files, E11xx motion problems, E12xx LGP skeletons, \
         W01xx lints.\n\n",
    );
    if codes.is_empty() {
        out.push_str("No codes are registered yet.\n");
        return out;
    }
    out.push_str("| code | name | severity | summary |\n|---|---|---|---|\n");
    for code in &codes {
        out.push_str(&format!(
            "| [{}](#{}-{}) | `{}` | {} | {} |\n",
            code.code,
            code.code.to_ascii_lowercase(),
            code.name,
            code.name,
            severity_word(code),
            code.summary.replace('|', "\\|")
        ));
    }
    for code in &codes {
        out.push_str(&format!("\n## {} {}\n\n", code.code, code.name));
        out.push_str(&format!("Severity: {}.\n\n", severity_word(code)));
        out.push_str(&format!("{}\n\n", sentence(code.summary)));
        out.push_str(&format!("### Why\n\n{}\n\n", sentence(code.why)));
        out.push_str(&format!("### Example\n\n```irs\n{}\n```\n", code.example.trim_end()));
        if !code.fix.is_empty() {
            out.push_str(&format!("\n### Fix\n\n```irs\n{}\n```\n", code.fix.trim_end()));
        }
    }
    out
}

/// `error` or `warning`.
pub fn severity_word(code: &Code) -> &'static str {
    match code.severity {
        Severity::Error => "error",
        Severity::Warning => "warning",
    }
}

/// Prose for a paragraph: summaries (and some explanations) are written like messages, lowercase
/// and without a final period; as a paragraph they start with a capital and end with a period.
pub fn sentence(text: &str) -> String {
    let text = text.trim();
    let mut chars = text.chars();
    let mut out: String = match chars.next() {
        Some(first) => first.to_uppercase().chain(chars).collect(),
        None => return String::new(),
    };
    if !out.ends_with(['.', '!', '?', ':']) {
        out.push('.');
    }
    out
}
