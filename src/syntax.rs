//! Parsing: source text to AST for the three languages, never panicking, never failing outright.
//!
//! Each entry point returns a [`Parsed`]: the AST it could build (items with syntax errors are
//! dropped, the others kept) and every diagnostic. See docs/reference/lexical.md for the item
//! splitting that makes this recovery possible.
//!
//! A file goes through four steps:
//!
//! 1. [`lex::split_items`] cuts it into the header and one chunk per item (an item keyword as the
//!    first token of a line).
//! 2. [`lex::check`] scans each chunk for lexical problems and excessive nesting, which get their
//!    own codes and keep pest away from input that could exhaust its stack.
//! 3. The language's pest parser parses the chunk with its item rule.
//! 4. [`to_ast`] converts the parse tree, shifting spans by the chunk's offset.
//!
//! ```irs
//! domain serving
//!
//! type item
//! predicate on(s: surface, o: item)    # an error here drops only this item
//! ```

pub mod ast;
pub mod codes;
mod errors;
pub mod grammar;
pub mod lex;
mod to_ast;

use std::sync::Arc;

use pest::iterators::Pair;
use pest::Parser;

use crate::diag::Diag;
use crate::source::{FileKind, SourceFile, Span};
use grammar::Lang;
use to_ast::{Cx, Malformed};

/// The result of parsing one file: what could be built, plus every diagnostic.
#[derive(Debug)]
pub struct Parsed<T> {
    /// `None` only when not even the header could be read.
    pub ast: Option<T>,
    pub diags: Vec<Diag>,
}

/// Parses a domain file.
pub fn parse_domain(file: &Arc<SourceFile>) -> Parsed<ast::DomainFile> {
    use grammar::domain::{DomainParser as P, Rule};
    let mut diags = Vec::new();
    let (header_end, chunks) = lex::split_items(&file.text, FileKind::Domain);
    let header = parse_header(
        file,
        FileKind::Domain,
        header_end,
        &mut diags,
        |text| P::parse(Rule::domain_header_only, text),
        |text| P::parse(Rule::domain_header_head, text),
    );
    let items = parse_items(
        file,
        FileKind::Domain,
        &chunks,
        &mut diags,
        |text| P::parse(Rule::domain_item_only, text),
        to_ast::domain_item,
    );
    let ast = header.and_then(|(header, cx)| {
        let name = to_ast::ident(cx, &first_ident(&header)?);
        let span = file_span(cx, &header, items.last().map(domain_item_span));
        Some(ast::DomainFile { name, items, span })
    });
    Parsed { ast, diags }
}

/// Parses a problem file.
pub fn parse_problem(file: &Arc<SourceFile>) -> Parsed<ast::ProblemFile> {
    use grammar::problem::{ProblemParser as P, Rule};
    let mut diags = Vec::new();
    let (header_end, chunks) = lex::split_items(&file.text, FileKind::Problem);
    let header = parse_header(
        file,
        FileKind::Problem,
        header_end,
        &mut diags,
        |text| P::parse(Rule::problem_header_only, text),
        |text| P::parse(Rule::problem_header_head, text),
    );
    let items = parse_items(
        file,
        FileKind::Problem,
        &chunks,
        &mut diags,
        |text| P::parse(Rule::problem_item_only, text),
        to_ast::problem_item,
    );
    let ast = header.and_then(|(header, cx)| {
        let (name, domain) = two_idents(cx, &header)?;
        let span = file_span(cx, &header, items.last().map(problem_item_span));
        Some(ast::ProblemFile { name, domain, items, span })
    });
    Parsed { ast, diags }
}

/// Parses a rule file.
pub fn parse_rules(file: &Arc<SourceFile>) -> Parsed<ast::RuleFile> {
    use grammar::rules::{Rule, RulesParser as P};
    let mut diags = Vec::new();
    let (header_end, chunks) = lex::split_items(&file.text, FileKind::Rules);
    let header = parse_header(
        file,
        FileKind::Rules,
        header_end,
        &mut diags,
        |text| P::parse(Rule::rules_header_only, text),
        |text| P::parse(Rule::rules_header_head, text),
    );
    let rules = parse_items(
        file,
        FileKind::Rules,
        &chunks,
        &mut diags,
        |text| P::parse(Rule::rules_item_only, text),
        to_ast::rule_decl,
    );
    let ast = header.and_then(|(header, cx)| {
        let (name, domain) = two_idents(cx, &header)?;
        let mode = header
            .clone()
            .into_inner()
            .find(|p| p.as_rule().kind() == grammar::Kind::decide_clause)
            .and_then(|clause| to_ast::decide_mode(cx, &clause).ok());
        let span = file_span(cx, &header, rules.last().map(|rule| rule.span));
        Some(ast::RuleFile { name, domain, mode, rules, span })
    });
    Parsed { ast, diags }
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

type PestResult<'i, L> = Result<pest::iterators::Pairs<'i, L>, pest::error::Error<L>>;

/// Parses the header chunk `0..header_end`; returns the header pair when the header itself could
/// be read (even if stray text follows it, which is reported).
fn parse_header<'i, L: Lang>(
    file: &'i Arc<SourceFile>,
    kind: FileKind,
    header_end: usize,
    diags: &mut Vec<Diag>,
    whole: impl Fn(&'i str) -> PestResult<'i, L>,
    head: impl Fn(&'i str) -> PestResult<'i, L>,
) -> Option<(Pair<'i, L>, Cx)> {
    let text = file.text.get(..header_end).unwrap_or("");
    let cx = Cx { offset: 0 };
    if let Some(error) = lex::check(text) {
        let context = errors::Context { file, kind, start: 0, end: header_end, keyword: None };
        diags.push(errors::from_lex(context, &error));
        return None;
    }
    if let Ok(mut pairs) = whole(text) {
        return pairs.next().map(|pair| (pair, cx));
    }
    match head(text) {
        Ok(mut pairs) => {
            let pair = pairs.next()?;
            let after = pair.as_span().end();
            diags.push(errors::text_before_first_item(file, kind, after, header_end));
            Some((pair, cx))
        }
        Err(error) => {
            if errors::starts_with_header_keyword(text, kind) {
                let context = errors::Context { file, kind, start: 0, end: header_end, keyword: None };
                diags.push(errors::invalid_header(context, &error));
            } else {
                diags.push(errors::missing_header(file, kind));
            }
            None
        }
    }
}

/// Files at least this large have their items parsed on several threads.
const PARALLEL_MIN_BYTES: usize = 256 * 1024;

/// The stack of each parsing thread. The nesting bound is sized for 2 MiB; this leaves headroom.
const THREAD_STACK_BYTES: usize = 8 << 20;

/// Parses every item chunk on its own; broken items are reported and dropped.
///
/// Items are independent, so a large file's chunks are split into one contiguous group per core
/// and parsed in parallel; the results are concatenated in chunk order, so the output is exactly
/// that of a sequential parse.
fn parse_items<'i, L: Lang, T: Send>(
    file: &'i Arc<SourceFile>,
    kind: FileKind,
    chunks: &[lex::Chunk],
    diags: &mut Vec<Diag>,
    parse: impl Fn(&'i str) -> PestResult<'i, L> + Sync,
    convert: impl Fn(Cx, &Pair<'i, L>) -> Result<T, Malformed> + Sync,
) -> Vec<T> {
    // Each group gives its items and its diagnostics separately, and the groups are appended
    // in chunk order: no list of both is held beside the result (that doubled the peak memory
    // of a file of many items).
    let parse_group = |group: &[lex::Chunk]| -> (Vec<T>, Vec<Diag>) {
        let mut items = Vec::with_capacity(group.len());
        let mut diags = Vec::new();
        for chunk in group {
            match parse_chunk(file, kind, chunk, &parse, &convert) {
                Ok(item) => items.push(item),
                Err(diag) => diags.push(*diag),
            }
        }
        (items, diags)
    };
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get()).min(8);
    if !(file.text.len() >= PARALLEL_MIN_BYTES && threads > 1 && chunks.len() > 1) {
        let (items, group_diags) = parse_group(chunks);
        diags.extend(group_diags);
        return items;
    }
    let group_len = chunks.len().div_ceil(threads);
    std::thread::scope(|scope| {
        let spawned: Vec<_> = chunks
            .chunks(group_len)
            .map(|group| {
                let handle = std::thread::Builder::new()
                    .stack_size(THREAD_STACK_BYTES)
                    .spawn_scoped(scope, move || parse_group(group));
                (group, handle)
            })
            .collect();
        let mut items = Vec::new();
        for (group, handle) in spawned {
            // A thread that could not be started (or, which cannot happen, panicked) leaves its
            // group to this thread.
            let (group_items, group_diags) = match handle.map_err(|_| ()).and_then(|h| h.join().map_err(|_| ())) {
                Ok(parsed) => parsed,
                Err(()) => parse_group(group),
            };
            if items.is_empty() {
                items = group_items;
                items.reserve(chunks.len().saturating_sub(items.len()));
            } else {
                items.extend(group_items);
            }
            diags.extend(group_diags);
        }
        items
    })
}

/// Parses one item chunk: the item, or the one diagnostic that drops it.
fn parse_chunk<'i, L: Lang, T>(
    file: &'i Arc<SourceFile>,
    kind: FileKind,
    chunk: &lex::Chunk,
    parse: &impl Fn(&'i str) -> PestResult<'i, L>,
    convert: &impl Fn(Cx, &Pair<'i, L>) -> Result<T, Malformed>,
) -> Result<T, Box<Diag>> {
    if let Some(foreign) = chunk.foreign {
        return Err(Box::new(errors::foreign_item(file, kind, chunk.keyword, foreign, chunk.start)));
    }
    let context = errors::Context { file, kind, start: chunk.start, end: chunk.end, keyword: Some(chunk.keyword) };
    let text = file.text.get(chunk.start..chunk.end).unwrap_or("");
    if let Some(error) = lex::check(text) {
        return Err(Box::new(errors::from_lex(context, &error)));
    }
    let cx = Cx { offset: chunk.start };
    match parse(text) {
        Ok(mut pairs) => match pairs.next().map(|pair| convert(cx, &pair)) {
            Some(Ok(item)) => Ok(item),
            Some(Err(Malformed(span))) => Err(Box::new(errors::malformed(context, span))),
            None => Err(Box::new(errors::malformed(context, Span::new(chunk.start, chunk.start)))),
        },
        Err(error) => {
            let retried = errors::clause_before(text, errors::error_pos(&error)).and_then(|(line_start, clause)| {
                let cut = parse(text.get(..line_start)?).err()?;
                Some(errors::from_pest(context, &cut, Some(clause)))
            });
            Err(Box::new(retried.unwrap_or_else(|| errors::from_pest(context, &error, None))))
        }
    }
}

/// From the header to the end of the last item that was kept.
fn file_span<L: Lang>(cx: Cx, header: &Pair<'_, L>, last_item: Option<Span>) -> Span {
    let header = to_ast::span(cx, header);
    last_item.map_or(header, |item| header.join(item))
}

fn domain_item_span(item: &ast::DomainItem) -> Span {
    match item {
        ast::DomainItem::Type(decl) => decl.span,
        ast::DomainItem::Constant(decl) => decl.span,
        ast::DomainItem::Predicate(decl) => decl.span,
        ast::DomainItem::Action(decl) => decl.span,
        ast::DomainItem::Auxiliary(decl) => decl.span,
    }
}

fn problem_item_span(item: &ast::ProblemItem) -> Span {
    match item {
        ast::ProblemItem::Param(decl) => decl.span,
        ast::ProblemItem::Object(decl) => decl.span,
        ast::ProblemItem::Init(decl) | ast::ProblemItem::Goal(decl) => decl.span,
        ast::ProblemItem::Body(decl) => decl.span,
        ast::ProblemItem::Robot(decl) => decl.span,
        ast::ProblemItem::Alias(decl) => decl.span,
        ast::ProblemItem::Abstract(decl) => decl.span,
    }
}

fn first_ident<'i, L: Lang>(pair: &Pair<'i, L>) -> Option<Pair<'i, L>> {
    pair.clone().into_inner().find(|p| p.as_rule().kind() == grammar::Kind::ident)
}

fn two_idents<L: Lang>(cx: Cx, pair: &Pair<'_, L>) -> Option<(ast::Ident, ast::Ident)> {
    let mut idents = pair.clone().into_inner().filter(|p| p.as_rule().kind() == grammar::Kind::ident);
    let name = idents.next()?;
    let domain = idents.next()?;
    Some((to_ast::ident(cx, &name), to_ast::ident(cx, &domain)))
}

#[cfg(test)]
mod tests;
