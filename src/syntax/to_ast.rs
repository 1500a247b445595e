//! pest parse trees to AST nodes, written once for the three languages against [`Kind`].
//!
//! The grammar guarantees the shape of every tree, so the conversion only fails if grammar and
//! converter disagree; it then returns [`Malformed`] instead of panicking, and the caller reports
//! the item as a syntax error.

use pest::iterators::Pair;

use crate::source::Span;
use crate::syntax::ast::*;
use crate::syntax::grammar::{Kind, Lang};
use crate::syntax::lex::MAX_NESTING;

/// A parse tree the converter did not expect (a grammar/converter mismatch), or one nested too
/// deeply for the converter's own bound. Carries the span of the offending node.
#[derive(Debug)]
pub struct Malformed(pub Span);

type Res<T> = Result<T, Malformed>;

/// Where a chunk sits in its file: spans of the chunk's pairs are shifted by `offset`.
#[derive(Clone, Copy)]
pub struct Cx {
    pub offset: usize,
}

/// The pair's span in the file, without trailing whitespace and comments.
pub fn span<L: Lang>(cx: Cx, pair: &Pair<'_, L>) -> Span {
    cx.span(pair)
}

impl Cx {
    fn span<L: Lang>(&self, pair: &Pair<'_, L>) -> Span {
        let span = pair.as_span();
        let end = trim_trivia_end(span.get_input(), span.start(), span.end());
        Span::new(span.start() + self.offset, end + self.offset)
    }
}

/// pest keeps the whitespace it skipped before a failed optional part (`cost 1` followed by an
/// absent `motion` clause) inside the rule's span, so spans are trimmed back to their last token.
fn trim_trivia_end(input: &str, start: usize, mut end: usize) -> usize {
    let bytes = input.as_bytes();
    let is_space = |b: Option<&u8>| matches!(b, Some(b' ' | b'\t' | b'\r' | b'\n'));
    // A span that ends in a token (the common case) is left alone without scanning; a trailing
    // comment is always followed by a newline, except at the very end of the input.
    if end <= start || (!is_space(bytes.get(end - 1)) && end != input.len()) {
        return end;
    }
    loop {
        while end > start && is_space(bytes.get(end - 1)) {
            end -= 1;
        }
        // Only the span's own text is searched, so that trimming stays linear in the span even
        // on a very long line.
        let line_start = input.get(start..end).and_then(|s| s.rfind('\n')).map_or(start, |i| start + i + 1);
        match input.get(line_start..end).and_then(comment_start) {
            Some(offset) => end = line_start + offset,
            None => return end,
        }
    }
}

/// Where a comment starts in one line of source, skipping `#` inside strings.
fn comment_start(line: &str) -> Option<usize> {
    let mut in_string = false;
    let mut escaped = false;
    for (i, b) in line.bytes().enumerate() {
        match b {
            _ if escaped => escaped = false,
            b'\\' if in_string => escaped = true,
            b'"' => in_string = !in_string,
            b'#' if !in_string => return Some(i),
            _ => {}
        }
    }
    None
}

fn kind<L: Lang>(pair: &Pair<'_, L>) -> Kind {
    pair.as_rule().kind()
}

/// The children of `pair` of the given kind.
fn children<'i, L: Lang>(pair: &Pair<'i, L>, wanted: Kind) -> impl Iterator<Item = Pair<'i, L>> {
    pair.clone().into_inner().filter(move |child| kind(child) == wanted)
}

fn first<'i, L: Lang>(cx: Cx, pair: &Pair<'i, L>, wanted: Kind) -> Res<Pair<'i, L>> {
    children(pair, wanted).next().ok_or_else(|| Malformed(cx.span(pair)))
}

fn has<L: Lang>(pair: &Pair<'_, L>, wanted: Kind) -> bool {
    children(pair, wanted).next().is_some()
}

fn deeper<L: Lang>(cx: Cx, pair: &Pair<'_, L>, depth: usize) -> Res<usize> {
    // The lexical pre-scan already bounds nesting; this is the converter's own guard, with
    // headroom for the several tree levels one source nesting level produces.
    if depth > MAX_NESTING * 8 {
        Err(Malformed(cx.span(pair)))
    } else {
        Ok(depth + 1)
    }
}

// ---------------------------------------------------------------------------------------------
// Shared pieces
// ---------------------------------------------------------------------------------------------

pub fn ident<L: Lang>(cx: Cx, pair: &Pair<'_, L>) -> Ident {
    Ident { name: pair.as_str().to_string(), span: cx.span(pair) }
}

fn idents<L: Lang>(cx: Cx, pair: &Pair<'_, L>) -> Vec<Ident> {
    children(pair, Kind::ident).map(|p| ident(cx, &p)).collect()
}

fn nth_ident<L: Lang>(cx: Cx, pair: &Pair<'_, L>, n: usize) -> Res<Ident> {
    children(pair, Kind::ident).nth(n).map(|p| ident(cx, &p)).ok_or_else(|| Malformed(cx.span(pair)))
}

pub fn number<L: Lang>(cx: Cx, pair: &Pair<'_, L>) -> Res<Number> {
    let text = pair.as_str();
    let value: f64 = text.parse().map_err(|_| Malformed(cx.span(pair)))?;
    let int = !text.contains(['.', 'e', 'E']);
    Ok(Number { value, int, span: cx.span(pair) })
}

fn string<L: Lang>(cx: Cx, pair: &Pair<'_, L>) -> StrLit {
    let raw = pair.as_str();
    let inner = raw.strip_prefix('"').and_then(|s| s.strip_suffix('"')).unwrap_or(raw);
    let mut value = String::with_capacity(inner.len());
    let mut chars = inner.chars();
    while let Some(c) = chars.next() {
        if c == '\\' {
            if let Some(escaped) = chars.next() {
                value.push(escaped);
            }
        } else {
            value.push(c);
        }
    }
    StrLit { value, span: cx.span(pair) }
}

fn typed_var<L: Lang>(cx: Cx, pair: &Pair<'_, L>) -> Res<TypedVar> {
    let mut names = children(pair, Kind::ident);
    match (names.next(), names.next()) {
        (Some(name), Some(ty)) => Ok(TypedVar { name: ident(cx, &name), ty: ident(cx, &ty), span: cx.span(pair) }),
        _ => Err(Malformed(cx.span(pair))),
    }
}

fn typed_vars<L: Lang>(cx: Cx, pair: &Pair<'_, L>) -> Res<Vec<TypedVar>> {
    let mut vars: Vec<TypedVar> = children(pair, Kind::typed_var).map(|p| typed_var(cx, &p)).collect::<Res<_>>()?;
    // Collecting from a filter starts at four slots; most lists hold one or two variables, and a
    // domain of 700,000 one-parameter predicates kept 200 MB of empty slots.
    vars.shrink_to_fit();
    Ok(vars)
}

fn term<L: Lang>(cx: Cx, pair: &Pair<'_, L>) -> Res<Term> {
    match kind(pair) {
        Kind::ident => Ok(Term::Name(ident(cx, pair))),
        Kind::wildcard => Ok(Term::Wildcard(cx.span(pair))),
        _ => Err(Malformed(cx.span(pair))),
    }
}

fn terms<L: Lang>(cx: Cx, pair: &Pair<'_, L>) -> Res<Vec<Term>> {
    pair.clone()
        .into_inner()
        .filter(|p| matches!(kind(p), Kind::ident | Kind::wildcard))
        .map(|p| term(cx, &p))
        .collect()
}

/// `[init|goal] pred(args)`: the first identifier is the predicate, the rest are arguments.
fn atom<L: Lang>(cx: Cx, pair: &Pair<'_, L>) -> Res<Atom> {
    let mut qualifier = None;
    let mut pred = None;
    let mut args = Vec::new();
    for child in pair.clone().into_inner() {
        match kind(&child) {
            Kind::kw_init => qualifier = Some(Qualifier::Init),
            Kind::kw_goal => qualifier = Some(Qualifier::Goal),
            Kind::ident if pred.is_none() => pred = Some(ident(cx, &child)),
            Kind::ident => args.push(Term::Name(ident(cx, &child))),
            Kind::wildcard => args.push(Term::Wildcard(cx.span(&child))),
            _ => {}
        }
    }
    let pred = pred.ok_or_else(|| Malformed(cx.span(pair)))?;
    Ok(Atom { qualifier, pred, args, span: cx.span(pair) })
}

fn filter<L: Lang>(cx: Cx, pair: &Pair<'_, L>, depth: usize) -> Res<Option<Box<Cond>>> {
    match children(pair, Kind::cond).next() {
        Some(c) => Ok(Some(Box::new(cond(cx, &c, depth)?))),
        None => Ok(None),
    }
}

// ---------------------------------------------------------------------------------------------
// Conditions
// ---------------------------------------------------------------------------------------------

/// A `cond` pair: an `or` chain of `and` chains, flattened (nested `and` in `and` and `or` in
/// `or` become one chain; a one-operand chain is just the operand).
pub fn cond<L: Lang>(cx: Cx, pair: &Pair<'_, L>, depth: usize) -> Res<Cond> {
    let depth = deeper(cx, pair, depth)?;
    let mut operands = Operands::None;
    for conj_pair in children(pair, Kind::conj) {
        match conj(cx, &conj_pair, depth)? {
            Cond::Or(inner, _) => inner.into_iter().for_each(|c| operands.push(c)),
            other => operands.push(other),
        }
    }
    operands.finish(cx.span(pair), Cond::Or)
}

fn conj<L: Lang>(cx: Cx, pair: &Pair<'_, L>, depth: usize) -> Res<Cond> {
    let depth = deeper(cx, pair, depth)?;
    let mut operands = Operands::None;
    for unary_pair in children(pair, Kind::unary) {
        match unary(cx, &unary_pair, depth)? {
            Cond::And(inner, _) => inner.into_iter().for_each(|c| operands.push(c)),
            other => operands.push(other),
        }
    }
    operands.finish(cx.span(pair), Cond::And)
}

/// The operands of an `and` or `or` chain. Most chains have one operand (every `where` filter
/// and every parenthesised atom goes through both levels), so no vector is allocated for them.
enum Operands {
    None,
    One(Cond),
    Many(Vec<Cond>),
}

impl Operands {
    fn push(&mut self, operand: Cond) {
        *self = match std::mem::replace(self, Operands::None) {
            Operands::None => Operands::One(operand),
            Operands::One(first) => Operands::Many(vec![first, operand]),
            Operands::Many(mut all) => {
                all.push(operand);
                Operands::Many(all)
            }
        };
    }

    fn finish(self, span: Span, make: fn(Vec<Cond>, Span) -> Cond) -> Res<Cond> {
        match self {
            Operands::None => Err(Malformed(span)),
            Operands::One(only) => Ok(only),
            Operands::Many(all) => Ok(make(all, span)),
        }
    }
}

fn unary<L: Lang>(cx: Cx, pair: &Pair<'_, L>, depth: usize) -> Res<Cond> {
    let depth = deeper(cx, pair, depth)?;
    // A parenthesised condition's brackets are tokens of their own; the condition is between.
    let inner = pair
        .clone()
        .into_inner()
        .find(|child| !matches!(kind(child), Kind::lparen | Kind::rparen))
        .ok_or_else(|| Malformed(cx.span(pair)))?;
    let span = cx.span(&inner);
    match kind(&inner) {
        Kind::not_cond => {
            let operand = first(cx, &inner, Kind::unary)?;
            Ok(Cond::Not(Box::new(unary(cx, &operand, depth)?), span))
        }
        Kind::quant => {
            let mut quant = Quantifier::Exists;
            let mut vars = Vec::new();
            let mut filter = None;
            let mut body = None;
            for child in inner.clone().into_inner() {
                match kind(&child) {
                    Kind::kw_forall => quant = Quantifier::Forall,
                    Kind::typed_var => vars.push(typed_var(cx, &child)?),
                    Kind::cond => filter = Some(Box::new(cond(cx, &child, depth)?)),
                    Kind::unary => body = Some(Box::new(unary(cx, &child, depth)?)),
                    _ => {}
                }
            }
            let body = body.ok_or(Malformed(span))?;
            Ok(Cond::Quant { quant, vars, filter, body, span })
        }
        Kind::kw_true => Ok(Cond::True(span)),
        Kind::cond => cond(cx, &inner, depth),
        Kind::compare => compare(cx, &inner, depth),
        Kind::equality => {
            let sides = terms(cx, &inner)?;
            let mut sides = sides.into_iter();
            match (sides.next(), sides.next()) {
                (Some(left), Some(right)) => Ok(Cond::Equal { left, right, negated: has(&inner, Kind::ne), span }),
                _ => Err(Malformed(span)),
            }
        }
        Kind::atom => Ok(Cond::Atom(atom(cx, &inner)?)),
        _ => Err(Malformed(span)),
    }
}

fn compare<L: Lang>(cx: Cx, pair: &Pair<'_, L>, depth: usize) -> Res<Cond> {
    let span = cx.span(pair);
    let mut left = None;
    let mut right = None;
    let mut op = None;
    for child in pair.clone().into_inner() {
        let found_op = match kind(&child) {
            Kind::lt => Some(CmpOp::Lt),
            Kind::le => Some(CmpOp::Le),
            Kind::gt => Some(CmpOp::Gt),
            Kind::ge => Some(CmpOp::Ge),
            Kind::eq => Some(CmpOp::Eq),
            Kind::ne => Some(CmpOp::Ne),
            _ => None,
        };
        if found_op.is_some() {
            op = found_op;
            continue;
        }
        let value = num_expr(cx, &child, depth)?;
        if left.is_none() {
            left = Some(value);
        } else {
            right = Some(value);
        }
    }
    match (left, op, right) {
        (Some(left), Some(op), Some(right)) => Ok(Cond::Compare { left, op, right, span }),
        _ => Err(Malformed(span)),
    }
}

fn num_expr<L: Lang>(cx: Cx, pair: &Pair<'_, L>, depth: usize) -> Res<NumExpr> {
    let span = cx.span(pair);
    match kind(pair) {
        Kind::number => Ok(NumExpr::Number(number(cx, pair)?)),
        Kind::count_expr => {
            let mut vars = Vec::new();
            let mut filter = None;
            for child in pair.clone().into_inner() {
                match kind(&child) {
                    Kind::typed_var => vars.push(typed_var(cx, &child)?),
                    Kind::cond => filter = Some(Box::new(cond(cx, &child, depth)?)),
                    _ => {}
                }
            }
            Ok(NumExpr::Count { vars, filter, span })
        }
        Kind::distance_expr => {
            let mut sides = terms(cx, pair)?.into_iter();
            match (sides.next(), sides.next()) {
                (Some(from), Some(to)) => Ok(NumExpr::Distance { from, to, span }),
                _ => Err(Malformed(span)),
            }
        }
        Kind::kw_misplaced => Ok(NumExpr::Misplaced(span)),
        _ => Err(Malformed(span)),
    }
}

// ---------------------------------------------------------------------------------------------
// Domain items
// ---------------------------------------------------------------------------------------------

pub fn domain_item<L: Lang>(cx: Cx, pair: &Pair<'_, L>) -> Res<DomainItem> {
    let span = cx.span(pair);
    match kind(pair) {
        Kind::type_decl => {
            let mut names = idents(cx, pair).into_iter();
            let name = names.next().ok_or(Malformed(span))?;
            Ok(DomainItem::Type(TypeDecl { name, supertypes: names.collect(), span }))
        }
        Kind::constant_decl => {
            Ok(DomainItem::Constant(ConstantDecl { name: nth_ident(cx, pair, 0)?, ty: nth_ident(cx, pair, 1)?, span }))
        }
        Kind::predicate_decl => Ok(DomainItem::Predicate(PredicateDecl {
            name: nth_ident(cx, pair, 0)?,
            params: typed_vars(cx, &first(cx, pair, Kind::params)?)?,
            span,
        })),
        Kind::action_decl => action(cx, pair).map(|decl| DomainItem::Action(Box::new(decl))),
        Kind::auxiliary_decl => auxiliary(cx, pair).map(|decl| DomainItem::Auxiliary(Box::new(decl))),
        _ => Err(Malformed(span)),
    }
}

fn action<L: Lang>(cx: Cx, pair: &Pair<'_, L>) -> Res<ActionDecl> {
    let mut decl = ActionDecl {
        name: nth_ident(cx, pair, 0)?,
        params: typed_vars(cx, &first(cx, pair, Kind::params)?)?,
        pre: None,
        effects: Vec::new(),
        cost: None,
        motion: Vec::new(),
        effort: None,
        span: cx.span(pair),
    };
    for clause in pair.clone().into_inner() {
        match kind(&clause) {
            Kind::pre_clause => decl.pre = Some(cond(cx, &first(cx, &clause, Kind::cond)?, 0)?),
            Kind::eff_clause => decl.effects = effects(cx, &clause, 0)?,
            Kind::cost_clause => decl.cost = Some(number(cx, &first(cx, &clause, Kind::number)?)?),
            Kind::motion_clause => {
                decl.motion = children(&clause, Kind::motion_atom)
                    .map(|m| {
                        let mut all = terms(cx, &m)?.into_iter();
                        match all.next() {
                            Some(Term::Name(kind)) => Ok(MotionAtom { kind, args: all.collect(), span: cx.span(&m) }),
                            _ => Err(Malformed(cx.span(&m))),
                        }
                    })
                    .collect::<Res<_>>()?;
            }
            Kind::effort_clause => decl.effort = Some(nth_ident(cx, &clause, 0)?),
            _ => {}
        }
    }
    Ok(decl)
}

/// The `effect` children of `pair`.
fn effects<L: Lang>(cx: Cx, pair: &Pair<'_, L>, depth: usize) -> Res<Vec<Effect>> {
    children(pair, Kind::effect).map(|e| effect(cx, &e, depth)).collect()
}

fn effect<L: Lang>(cx: Cx, pair: &Pair<'_, L>, depth: usize) -> Res<Effect> {
    let depth = deeper(cx, pair, depth)?;
    let inner = pair.clone().into_inner().next().ok_or_else(|| Malformed(cx.span(pair)))?;
    match kind(&inner) {
        Kind::atom => Ok(Effect::Add(atom(cx, &inner)?)),
        Kind::delete_effect => Ok(Effect::Delete(atom(cx, &first(cx, &inner, Kind::atom)?)?)),
        Kind::forall_effect => Ok(Effect::Forall {
            vars: typed_vars(cx, &inner)?,
            filter: filter(cx, &inner, depth)?,
            body: effects(cx, &inner, depth)?,
            span: cx.span(&inner),
        }),
        _ => Err(Malformed(cx.span(&inner))),
    }
}

fn auxiliary<L: Lang>(cx: Cx, pair: &Pair<'_, L>) -> Res<AuxiliaryDecl> {
    let prepare = first(cx, pair, Kind::prepare_clause)?;
    let using = children(pair, Kind::using_clause).next().map(|c| idents(cx, &c)).unwrap_or_default();
    Ok(AuxiliaryDecl {
        name: nth_ident(cx, pair, 0)?,
        var: typed_var(cx, &first(cx, pair, Kind::typed_var)?)?,
        prepare: cond(cx, &first(cx, &prepare, Kind::cond)?, 0)?,
        using,
        share: idents(cx, &first(cx, pair, Kind::share_clause)?),
        span: cx.span(pair),
    })
}

// ---------------------------------------------------------------------------------------------
// Problem items
// ---------------------------------------------------------------------------------------------

pub fn problem_item<L: Lang>(cx: Cx, pair: &Pair<'_, L>) -> Res<ProblemItem> {
    let span = cx.span(pair);
    match kind(pair) {
        Kind::param_decl => {
            let values = if let Some(range) = children(pair, Kind::range).next() {
                let (lo, hi) = two_exprs(cx, &range)?;
                ParamValues::Range { lo, hi, span: cx.span(&range) }
            } else {
                let list = first(cx, pair, Kind::param_list)?;
                let values = children(&list, Kind::param_value)
                    .map(|v| {
                        Ok(ParamValue {
                            label: children(&v, Kind::ident).next().map(|l| ident(cx, &l)),
                            value: expr(cx, &first(cx, &v, Kind::expr)?, 0)?,
                            span: cx.span(&v),
                        })
                    })
                    .collect::<Res<_>>()?;
                ParamValues::List(values, cx.span(&list))
            };
            Ok(ProblemItem::Param(ParamDecl { name: nth_ident(cx, pair, 0)?, values, span }))
        }
        Kind::object_decl => Ok(ProblemItem::Object(ObjectDecl {
            name: name(cx, &first(cx, pair, Kind::name)?, 0)?,
            ty: nth_ident(cx, pair, 0)?,
            comps: comprehensions(cx, pair)?,
            span,
        })),
        Kind::init_decl => Ok(ProblemItem::Init(facts(cx, pair)?)),
        Kind::goal_decl => Ok(ProblemItem::Goal(facts(cx, pair)?)),
        Kind::body_decl => body(cx, pair).map(|decl| ProblemItem::Body(Box::new(decl))),
        Kind::robot_decl => robot(cx, pair).map(ProblemItem::Robot),
        Kind::alias_decl => {
            let mut names = children(pair, Kind::name);
            let (Some(own), Some(alias)) = (names.next(), names.next()) else {
                return Err(Malformed(span));
            };
            Ok(ProblemItem::Alias(AliasDecl {
                name: name(cx, &own, 0)?,
                alias: name(cx, &alias, 0)?,
                comps: comprehensions(cx, pair)?,
                span,
            }))
        }
        Kind::abstract_decl => Ok(ProblemItem::Abstract(AbstractDecl { types: idents(cx, pair), span })),
        _ => Err(Malformed(span)),
    }
}

fn two_exprs<L: Lang>(cx: Cx, pair: &Pair<'_, L>) -> Res<(Expr, Expr)> {
    let mut exprs = children(pair, Kind::expr);
    match (exprs.next(), exprs.next()) {
        (Some(lo), Some(hi)) => Ok((expr(cx, &lo, 0)?, expr(cx, &hi, 0)?)),
        _ => Err(Malformed(cx.span(pair))),
    }
}

fn comprehensions<L: Lang>(cx: Cx, pair: &Pair<'_, L>) -> Res<Vec<Comprehension>> {
    children(pair, Kind::comprehension)
        .map(|c| {
            let (lo, hi) = two_exprs(cx, &c)?;
            Ok(Comprehension { var: nth_ident(cx, &c, 0)?, lo, hi, span: cx.span(&c) })
        })
        .collect()
}

fn facts<L: Lang>(cx: Cx, pair: &Pair<'_, L>) -> Res<FactsDecl> {
    let facts = children(pair, Kind::fact)
        .map(|f| {
            let inner = f.clone().into_inner().next().ok_or_else(|| Malformed(cx.span(&f)))?;
            match kind(&inner) {
                Kind::fact_atom => Ok(Fact::Atom(fact_atom(cx, &inner)?)),
                Kind::fact_forall => Ok(Fact::Forall {
                    vars: typed_vars(cx, &inner)?,
                    filter: filter(cx, &inner, 0)?,
                    body: Box::new(fact_atom(cx, &first(cx, &inner, Kind::fact_atom)?)?),
                    span: cx.span(&inner),
                }),
                _ => Err(Malformed(cx.span(&inner))),
            }
        })
        .collect::<Res<_>>()?;
    Ok(FactsDecl { facts, comps: comprehensions(cx, pair)?, span: cx.span(pair) })
}

fn fact_atom<L: Lang>(cx: Cx, pair: &Pair<'_, L>) -> Res<FactAtom> {
    Ok(FactAtom {
        negated: has(pair, Kind::kw_not),
        pred: nth_ident(cx, pair, 0)?,
        args: exprs(cx, pair, 0)?,
        span: cx.span(pair),
    })
}

fn exprs<L: Lang>(cx: Cx, pair: &Pair<'_, L>, depth: usize) -> Res<Vec<Expr>> {
    children(pair, Kind::expr).map(|e| expr(cx, &e, depth)).collect()
}

fn shape<L: Lang>(cx: Cx, pair: &Pair<'_, L>) -> Res<Shape> {
    let kind = if has(pair, Kind::kw_box) {
        ShapeKind::Box
    } else if has(pair, Kind::kw_cylinder) {
        ShapeKind::Cylinder
    } else if has(pair, Kind::kw_capsule) {
        ShapeKind::Capsule
    } else {
        ShapeKind::Sphere
    };
    Ok(Shape { kind, dims: exprs(cx, pair, 0)?, span: cx.span(pair) })
}

fn placed_shape<L: Lang>(cx: Cx, pair: &Pair<'_, L>) -> Res<PlacedShape> {
    let mut placed =
        PlacedShape { shape: shape(cx, &first(cx, pair, Kind::shape)?)?, at: None, rpy: None, span: cx.span(pair) };
    for (keyword, child) in after_keyword(pair) {
        match keyword {
            Kind::kw_at => placed.at = Some(expr(cx, &child, 0)?),
            Kind::kw_rpy => placed.rpy = Some(expr(cx, &child, 0)?),
            _ => {}
        }
    }
    Ok(placed)
}

/// Which keyword an expression child of a clause follows (`at`, `yaw`, `on`, ...).
fn after_keyword<'i, L: Lang>(pair: &Pair<'i, L>) -> Vec<(Kind, Pair<'i, L>)> {
    let mut last = Kind::EOI;
    let mut out = Vec::new();
    for child in pair.clone().into_inner() {
        match kind(&child) {
            Kind::expr | Kind::shape | Kind::placed_shape => out.push((last, child)),
            other => last = other,
        }
    }
    out
}

fn body<L: Lang>(cx: Cx, pair: &Pair<'_, L>) -> Res<BodyDecl> {
    let mut at = None;
    let mut yaw = None;
    let mut rpy = None;
    let mut reference = None;
    let mut on = None;
    // `reference at` ends in `at` like the body's own `at`, which comes before it.
    let mut after_reference = false;
    let mut last = Kind::EOI;
    for child in pair.clone().into_inner() {
        let keyword = match kind(&child) {
            Kind::expr => last,
            Kind::kw_reference => {
                after_reference = true;
                continue;
            }
            other => {
                last = other;
                continue;
            }
        };
        let slot = match keyword {
            Kind::kw_at if after_reference => &mut reference,
            Kind::kw_at => &mut at,
            Kind::kw_yaw => &mut yaw,
            Kind::kw_rpy => &mut rpy,
            Kind::kw_on => &mut on,
            _ => continue,
        };
        *slot = Some(expr(cx, &child, 0)?);
    }
    // `body of OBJECT` starts with `of`; `body NAME of OBJECT` has a second name.
    let own = pair.clone().into_inner().nth(1).is_some_and(|p| kind(&p) == Kind::kw_of);
    let mut names = children(pair, Kind::name);
    let first_name = name(cx, &names.next().ok_or_else(|| Malformed(cx.span(pair)))?, 0)?;
    let of = match (own, names.next()) {
        (true, _) => Tie::Own,
        (false, Some(object)) => Tie::Object(name(cx, &object, 0)?),
        (false, None) => Tie::None,
    };
    Ok(BodyDecl {
        name: first_name,
        of,
        shape: shape(cx, &first(cx, pair, Kind::shape)?)?,
        at: at.ok_or_else(|| Malformed(cx.span(pair)))?,
        yaw,
        rpy,
        reference,
        on,
        comps: comprehensions(cx, pair)?,
        span: cx.span(pair),
    })
}

fn robot<L: Lang>(cx: Cx, pair: &Pair<'_, L>) -> Res<RobotDecl> {
    let mut clauses = Vec::new();
    for clause in pair.clone().into_inner() {
        let span = cx.span(&clause);
        match kind(&clause) {
            Kind::base_clause => {
                let mut at = None;
                let mut yaw = None;
                let mut link = None;
                for (keyword, child) in after_keyword(&clause) {
                    match keyword {
                        Kind::kw_at => at = Some(expr(cx, &child, 0)?),
                        Kind::kw_yaw => yaw = Some(expr(cx, &child, 0)?),
                        Kind::kw_link => link = Some(placed_shape(cx, &child)?),
                        _ => {}
                    }
                }
                clauses.push(RobotClause::Base {
                    kind: nth_ident(cx, &clause, 0)?,
                    at: at.ok_or(Malformed(span))?,
                    yaw,
                    link,
                    span,
                });
            }
            Kind::joint_clause => clauses.push(RobotClause::Joint(Box::new(joint(cx, &clause)?))),
            Kind::gripper_clause => {
                let mut at = None;
                let mut rpy = None;
                let mut shape = None;
                for (keyword, child) in after_keyword(&clause) {
                    match keyword {
                        Kind::kw_at => at = Some(expr(cx, &child, 0)?),
                        Kind::kw_rpy => rpy = Some(expr(cx, &child, 0)?),
                        Kind::kw_shape => shape = Some(placed_shape(cx, &child)?),
                        _ => {}
                    }
                }
                // `gripper of OBJECT on LINK` or `gripper NAME [of OBJECT] on LINK`.
                let own = clause.clone().into_inner().nth(1).is_some_and(|p| kind(&p) == Kind::kw_of);
                let named = !own && has(&clause, Kind::kw_of);
                let of = match (own, named) {
                    (true, _) => Tie::Own,
                    (false, true) => Tie::Object(nth_ident(cx, &clause, 1)?),
                    (false, false) => Tie::None,
                };
                clauses.push(RobotClause::Gripper {
                    name: nth_ident(cx, &clause, 0)?,
                    of,
                    link: nth_ident(cx, &clause, if named { 2 } else { 1 })?,
                    at,
                    rpy,
                    shape,
                    span,
                });
            }
            Kind::start_clause => {
                let entries = children(&clause, Kind::start_entry)
                    .map(|e| Ok((nth_ident(cx, &e, 0)?, expr(cx, &first(cx, &e, Kind::expr)?, 0)?)))
                    .collect::<Res<_>>()?;
                clauses.push(RobotClause::Start(entries, span));
            }
            _ => {}
        }
    }
    Ok(RobotDecl { name: nth_ident(cx, pair, 0)?, clauses, span: cx.span(pair) })
}

fn joint<L: Lang>(cx: Cx, pair: &Pair<'_, L>) -> Res<JointDecl> {
    let mut decl = JointDecl {
        name: nth_ident(cx, pair, 0)?,
        kind: nth_ident(cx, pair, 1)?,
        parent: nth_ident(cx, pair, 2)?,
        at: None,
        rpy: None,
        axis: None,
        limits: None,
        link: None,
        span: cx.span(pair),
    };
    let mut limits = Vec::new();
    for (keyword, child) in after_keyword(pair) {
        match keyword {
            Kind::kw_at => decl.at = Some(expr(cx, &child, 0)?),
            Kind::kw_rpy => decl.rpy = Some(expr(cx, &child, 0)?),
            Kind::kw_axis => decl.axis = Some(expr(cx, &child, 0)?),
            // The limits' two expressions follow `limits (` and `,`.
            Kind::lparen | Kind::comma => limits.push(expr(cx, &child, 0)?),
            Kind::kw_link => decl.link = Some(placed_shape(cx, &child)?),
            _ => {}
        }
    }
    let mut limits = limits.into_iter();
    if let (Some(lo), Some(hi)) = (limits.next(), limits.next()) {
        decl.limits = Some((lo, hi));
    }
    Ok(decl)
}

// ---------------------------------------------------------------------------------------------
// Expressions
// ---------------------------------------------------------------------------------------------

/// An `expr` pair: a left-associative chain of `+`/`-` over products.
pub fn expr<L: Lang>(cx: Cx, pair: &Pair<'_, L>, depth: usize) -> Res<Expr> {
    let depth = deeper(cx, pair, depth)?;
    binary_chain(cx, pair, depth, Kind::product)
}

fn binary_chain<L: Lang>(cx: Cx, pair: &Pair<'_, L>, depth: usize, operand: Kind) -> Res<Expr> {
    let mut result: Option<Expr> = None;
    let mut op = None;
    for child in pair.clone().into_inner() {
        let child_kind = kind(&child);
        let next_op = match child_kind {
            Kind::plus => Some(BinOp::Add),
            Kind::minus => Some(BinOp::Sub),
            Kind::star => Some(BinOp::Mul),
            Kind::slash => Some(BinOp::Div),
            _ => None,
        };
        if next_op.is_some() {
            op = next_op;
            continue;
        }
        let value = if child_kind == operand && operand == Kind::product {
            binary_chain(cx, &child, depth, Kind::postfix)?
        } else {
            unary_expr(cx, &child, depth)?
        };
        result = Some(match (result, op.take()) {
            (Some(left), Some(op)) => {
                let span = left.span().join(value.span());
                Expr::Binary(Box::new(left), op, Box::new(value), span)
            }
            (None, _) => value,
            (Some(_), None) => return Err(Malformed(cx.span(&child))),
        });
    }
    result.ok_or_else(|| Malformed(cx.span(pair)))
}

fn unary_expr<L: Lang>(cx: Cx, pair: &Pair<'_, L>, depth: usize) -> Res<Expr> {
    let depth = deeper(cx, pair, depth)?;
    let span = cx.span(pair);
    match kind(pair) {
        Kind::neg => {
            let operand = pair
                .clone()
                .into_inner()
                .find(|c| matches!(kind(c), Kind::neg | Kind::postfix))
                .ok_or(Malformed(span))?;
            Ok(Expr::Neg(Box::new(unary_expr(cx, &operand, depth)?), span))
        }
        Kind::postfix => {
            let mut inner = pair.clone().into_inner();
            let head = inner.next().ok_or(Malformed(span))?;
            let mut value = expr_atom(cx, &head, depth)?;
            for suffix in inner {
                let whole = value.span().join(cx.span(&suffix));
                value = match kind(&suffix) {
                    Kind::field => {
                        let index = number(cx, &first(cx, &suffix, Kind::field_index)?)?;
                        Expr::Field(Box::new(value), index, whole)
                    }
                    Kind::index => {
                        let index = expr(cx, &first(cx, &suffix, Kind::expr)?, depth)?;
                        Expr::Index(Box::new(value), Box::new(index), whole)
                    }
                    _ => return Err(Malformed(cx.span(&suffix))),
                };
            }
            Ok(value)
        }
        _ => Err(Malformed(span)),
    }
}

fn expr_atom<L: Lang>(cx: Cx, pair: &Pair<'_, L>, depth: usize) -> Res<Expr> {
    let span = cx.span(pair);
    match kind(pair) {
        Kind::number => Ok(Expr::Number(number(cx, pair)?)),
        Kind::call => Ok(Expr::Call(nth_ident(cx, pair, 0)?, exprs(cx, pair, depth)?, span)),
        Kind::name => Ok(Expr::Name(name(cx, pair, depth)?)),
        Kind::paren_expr => {
            let mut items = exprs(cx, pair, depth)?;
            if items.len() == 1 {
                items.pop().ok_or(Malformed(span))
            } else {
                Ok(Expr::Tuple(items, span))
            }
        }
        _ => Err(Malformed(span)),
    }
}

fn name<L: Lang>(cx: Cx, pair: &Pair<'_, L>, depth: usize) -> Res<NameTemplate> {
    let mut parts = Vec::new();
    for part in pair.clone().into_inner() {
        match kind(&part) {
            Kind::ident | Kind::name_tail => parts.push(NamePart::Lit(part.as_str().to_string())),
            Kind::template => parts.push(NamePart::Expr(expr(cx, &first(cx, &part, Kind::expr)?, depth)?)),
            _ => {}
        }
    }
    Ok(NameTemplate { parts, span: cx.span(pair) })
}

// ---------------------------------------------------------------------------------------------
// Rule items
// ---------------------------------------------------------------------------------------------

pub fn rule_decl<L: Lang>(cx: Cx, pair: &Pair<'_, L>) -> Res<RuleDecl> {
    let span = cx.span(pair);
    let mut name = None;
    let mut verdict = Verdict::Use;
    let mut auxiliary = None;
    let mut when = None;
    let mut weight = None;
    let mut confidence = None;
    let mut support = None;
    let mut source = None;
    for clause in pair.clone().into_inner() {
        match kind(&clause) {
            Kind::ident if name.is_none() => name = Some(ident(cx, &clause)),
            Kind::ident => auxiliary = Some(ident(cx, &clause)),
            Kind::kw_avoid => verdict = Verdict::Avoid,
            Kind::cond => when = Some(cond(cx, &clause, 0)?),
            Kind::weight_clause => weight = Some(number(cx, &first(cx, &clause, Kind::number)?)?),
            Kind::confidence_clause => confidence = Some(number(cx, &first(cx, &clause, Kind::number)?)?),
            Kind::support_clause => support = Some(number(cx, &first(cx, &clause, Kind::number)?)?),
            Kind::source_clause => source = Some(provenance(cx, &clause)?),
            _ => {}
        }
    }
    match (name, auxiliary, when) {
        (Some(name), Some(auxiliary), Some(when)) => {
            Ok(RuleDecl { name, verdict, auxiliary, when, weight, confidence, support, source, span })
        }
        _ => Err(Malformed(span)),
    }
}

/// `source LEARNER [dataset "..."] [hash "..."] [seed N] [split T, V]`: the two strings are told
/// apart by their keywords, the seed from the split's numbers by being outside `split_part`.
fn provenance<L: Lang>(cx: Cx, clause: &Pair<'_, L>) -> Res<Provenance> {
    let mut dataset = None;
    let mut hash = None;
    let mut seed = None;
    let mut split = None;
    let mut after: Option<Kind> = None;
    for part in clause.clone().into_inner() {
        match (kind(&part), after) {
            (Kind::string, Some(Kind::kw_dataset)) => dataset = Some(string(cx, &part)),
            (Kind::string, Some(Kind::kw_hash)) => hash = Some(string(cx, &part)),
            (Kind::number, Some(Kind::kw_seed)) => seed = Some(number(cx, &part)?),
            (Kind::split_part, _) => {
                let mut numbers = children(&part, Kind::number);
                match (numbers.next(), numbers.next()) {
                    (Some(train), Some(validation)) => {
                        split = Some(Split {
                            train: number(cx, &train)?,
                            validation: number(cx, &validation)?,
                            span: cx.span(&part),
                        });
                    }
                    _ => return Err(Malformed(cx.span(&part))),
                }
            }
            (other, _) => after = Some(other),
        }
    }
    Ok(Provenance { learner: nth_ident(cx, clause, 0)?, dataset, hash, seed, split, span: cx.span(clause) })
}

/// The `decide by ...` clause of a rule file's header.
pub fn decide_mode<L: Lang>(cx: Cx, clause: &Pair<'_, L>) -> Res<DecideMode> {
    let span = cx.span(clause);
    match children(clause, Kind::vote_mode).next() {
        Some(vote) => Ok(DecideMode::Vote { bias: number(cx, &first(cx, &vote, Kind::number)?)?, span }),
        None => Ok(DecideMode::Confidence(span)),
    }
}
