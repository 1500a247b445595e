//! Parsing: source text to AST for the three languages, never panicking, never failing outright.
//!
//! Each entry point returns a [`Parsed`]: the AST it could build (items with syntax errors are
//! dropped, the others kept) and every diagnostic. See docs/reference/lexical.md for the item
//! splitting that makes this recovery possible.

pub mod ast;
pub mod codes;

use std::sync::Arc;

use crate::diag::Diag;
use crate::source::{FileKind, SourceFile};

/// The result of parsing one file: what could be built, plus every diagnostic.
#[derive(Debug)]
pub struct Parsed<T> {
    /// `None` only when not even the header could be read.
    pub ast: Option<T>,
    pub diags: Vec<Diag>,
}

/// Parses a domain file.
pub fn parse_domain(file: &Arc<SourceFile>) -> Parsed<ast::DomainFile> {
    let _ = file;
    Parsed { ast: None, diags: Vec::new() }
}

/// Parses a problem file.
pub fn parse_problem(file: &Arc<SourceFile>) -> Parsed<ast::ProblemFile> {
    let _ = file;
    Parsed { ast: None, diags: Vec::new() }
}

/// Parses a rule file.
pub fn parse_rules(file: &Arc<SourceFile>) -> Parsed<ast::RuleFile> {
    let _ = file;
    Parsed { ast: None, diags: Vec::new() }
}

/// Parses a file of the given kind.
pub fn parse(file: &Arc<SourceFile>, kind: FileKind) -> Parsed<ast::AnyFile> {
    match kind {
        FileKind::Domain => map(parse_domain(file), ast::AnyFile::Domain),
        FileKind::Problem => map(parse_problem(file), ast::AnyFile::Problem),
        FileKind::Rules => map(parse_rules(file), ast::AnyFile::Rules),
    }
}

fn map<T, U>(parsed: Parsed<T>, f: impl FnOnce(T) -> U) -> Parsed<U> {
    Parsed { ast: parsed.ast.map(f), diags: parsed.diags }
}
