//! The formatter: one canonical style for the three languages, comments kept.
//!
//! The output is re-parsed and compared with the input's AST before it is returned; a mismatch is
//! an internal error and nothing is written. The style is documented in
//! docs/reference/formatting.md; in short:
//!
//! ```irs
//! domain serving
//!
//! type surface
//! type item
//!
//! # Comments stay where they were written.
//! action pick(g: gripper, o: item, s: surface)
//!   pre on(s, o) and not busy(g)  # trailing comments too
//!   eff holding(g, o), not on(s, o)
//! ```
//!
//! The work is split in three: [`trivia`] finds the comments the parser skips, `printer` turns
//! the AST into indented lines tagged with source ranges, and `layout` joins the lines with blank
//! lines and puts every comment back next to the line it belongs to.

mod layout;
mod printer;
pub mod trivia;

use std::sync::Arc;

use crate::diag::Diag;
use crate::source::{FileKind, SourceFile};
use crate::syntax::{self, ast};

/// Why a file could not be formatted.
#[derive(Debug)]
pub enum FmtError {
    /// The input has syntax errors; formatting needs a clean parse.
    Syntax(Vec<Diag>),
    /// The formatted text did not re-parse to the same AST (a formatter bug).
    Unsound { formatted: String, detail: String },
}

/// Formats a whole file in the canonical style.
///
/// Fails with [`FmtError::Syntax`] when the file has syntax errors, and with
/// [`FmtError::Unsound`] when the output would not parse back to the same AST or would lose a
/// comment; neither happens silently.
pub fn format_source(file: &Arc<SourceFile>, kind: FileKind) -> Result<String, FmtError> {
    let parsed = syntax::parse(file, kind);
    let syntax_errors: Vec<Diag> = parsed.diags.iter().filter(|d| d.is_error()).cloned().collect();
    let ast = match parsed.ast {
        Some(ast) if syntax_errors.is_empty() => ast,
        _ => return Err(FmtError::Syntax(parsed.diags)),
    };
    let comments = trivia::comments(&file.text);
    let formatted = render(&ast, &comments, &file.text).ok_or_else(|| FmtError::Unsound {
        formatted: String::new(),
        detail: "the file is nested too deeply to format".to_string(),
    })?;
    verify(file, kind, &ast, &formatted)?;
    Ok(formatted)
}

/// Prints a domain in the canonical style, without comments (for generated files).
pub fn print_domain(file: &ast::DomainFile) -> String {
    render(&ast::AnyFile::Domain(file.clone()), &[], "").unwrap_or_default()
}

/// Prints a problem in the canonical style, without comments (for generated files).
pub fn print_problem(file: &ast::ProblemFile) -> String {
    render(&ast::AnyFile::Problem(file.clone()), &[], "").unwrap_or_default()
}

/// Prints a rule file in the canonical style, without comments. The learners write their rules
/// through this, so emitted rule files are fmt-clean by construction.
pub fn print_rules(file: &ast::RuleFile) -> String {
    render(&ast::AnyFile::Rules(file.clone()), &[], "").unwrap_or_default()
}

/// The canonical one-line text of a condition, used in messages, as the conjunct texts of rules
/// and as comparison keys: the printer in its one-line mode (`printer::Mode::Line`). Numbers
/// print as the formatter writes them (`3`, `3.0`, `0.5`); conditions nested deeper than 128
/// print as `...`.
pub fn cond_text(cond: &ast::Cond) -> String {
    printer::Printer::one_line().cond(cond, 0)
}

/// The one-line text of a numeric expression: `count(o: item where ...)`, `misplaced`, `2.5`.
pub fn num_text(num: &ast::NumExpr) -> String {
    printer::Printer::one_line().num_expr(num, 0)
}

/// `init on(a, _)`.
pub fn atom_text(atom: &ast::Atom) -> String {
    printer::atom(atom)
}

/// The text of a term: the name, or `_`.
pub fn term_text(term: &ast::Term) -> String {
    printer::term(term)
}

/// A number as written: integers (`3`) without a fraction, other numbers (`3.0`, `0.5`) in the
/// shortest form that reads back the same.
pub fn number_text(number: &ast::Number) -> String {
    printer::number(number)
}

/// Prints `ast` with `comments` (taken from `source`) put back; `None` if nesting is too deep.
fn render(ast: &ast::AnyFile, comments: &[trivia::Comment], source: &str) -> Option<String> {
    let mut printer = printer::Printer::new(source, comments);
    let blocks = match ast {
        ast::AnyFile::Domain(file) => printer.domain(file),
        ast::AnyFile::Problem(file) => printer.problem(file),
        ast::AnyFile::Rules(file) => printer.rules(file),
    };
    if printer.too_deep {
        return None;
    }
    Some(layout::assemble(&blocks, comments, source))
}

/// The soundness check: the output parses cleanly, to the same AST, with the same comments.
fn verify(file: &Arc<SourceFile>, kind: FileKind, ast: &ast::AnyFile, formatted: &str) -> Result<(), FmtError> {
    let unsound = |detail: String| FmtError::Unsound { formatted: formatted.to_string(), detail };
    let reparsed_file = SourceFile::new(file.path.clone(), formatted);
    let reparsed = syntax::parse(&reparsed_file, kind);
    if let Some(diag) = reparsed.diags.iter().find(|d| d.is_error()) {
        let (line, column) = diag.line_col();
        return Err(unsound(format!("the formatted text does not parse: {} at {line}:{column}", diag.message)));
    }
    match &reparsed.ast {
        Some(again) if again == ast => {}
        Some(_) => return Err(unsound("the formatted text parses to a different syntax tree".to_string())),
        None => return Err(unsound("the formatted text has no header".to_string())),
    }
    if trivia::comment_texts(formatted) != trivia::comment_texts(&file.text) {
        return Err(unsound("the formatted text does not keep every comment".to_string()));
    }
    Ok(())
}
