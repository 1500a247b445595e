//! Rendering diagnostics: plain text for snapshots, human text through miette, and the JSON
//! array of `--format json`.

use crate::diag::Diag;

/// One diagnostic a line, deterministic and colour-free, for tests and logs:
/// `path:line:col: error[E0101] unknown-predicate: message (help: ...)`, followed by the
/// offending source line and a caret line under the primary span.
pub fn plain(diags: &[Diag]) -> String {
    let mut out = String::new();
    for diag in diags {
        let (line, column) = diag.line_col();
        let severity = match diag.severity() {
            crate::diag::Severity::Error => "error",
            crate::diag::Severity::Warning => "warning",
        };
        out.push_str(&format!(
            "{}:{}:{}: {}[{}] {}: {}\n",
            diag.file.path, line, column, severity, diag.code.code, diag.code.name, diag.message
        ));
        let text = &diag.file.text;
        let start = diag.primary.span.start.min(text.len());
        let line_start = text.get(..start).and_then(|s| s.rfind('\n')).map_or(0, |i| i + 1);
        let line_end = text.get(start..).and_then(|s| s.find('\n')).map_or(text.len(), |i| start + i);
        let source_line = text.get(line_start..line_end).unwrap_or("");
        out.push_str(&format!("  | {source_line}\n"));
        let pad = text.get(line_start..start).map_or(0, |s| s.chars().count());
        let width = text
            .get(start..diag.primary.span.end.min(line_end).max(start))
            .map_or(1, |s| s.chars().count().max(1));
        out.push_str(&format!("  | {}{} {}\n", " ".repeat(pad), "^".repeat(width), diag.primary.text));
        for label in &diag.secondary {
            let (l, c) = diag.file.line_col(label.span.start);
            out.push_str(&format!("  = note: {}:{}:{}: {}\n", diag.file.path, l, c, label.text));
        }
        if let Some(help) = &diag.help {
            out.push_str(&format!("  = help: {help}\n"));
        }
    }
    out
}
