//! The pretty-printer proper: AST to blocks of indented lines, each line tagged with the source
//! range it prints so that comments can be put back next to it (see `layout`).
//!
//! Parentheses are written only where the parser would otherwise build a different tree; the
//! grammar has no parenthesis node, so parentheses the printer adds never change the AST.

use super::trivia::{comment_inside, tighten, Comment};
use crate::source::{FileKind, Span};
use crate::syntax::ast::*;
use crate::syntax::lex::item_keywords;

/// Lines longer than this are wrapped where the style allows it (condition chains, effects).
pub const MAX_WIDTH: usize = 100;

/// Nesting beyond this depth is not printed; the parser bounds nesting far below it.
const MAX_DEPTH: usize = 512;

/// In the one-line mode, conditions nested deeper than this print as `...`.
const MAX_LINE_DEPTH: usize = 128;

/// What the printer writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// Source files: the output re-parses to the same tree, chains wrap, comments stay.
    File,
    /// The canonical one-line text of a condition, for messages, the conjunct texts of rules and
    /// comparison keys: parentheses around every `or` inside `and`, around `and` inside `or`,
    /// around a negated or quantified comparison, none that only guard a quantifier's open end.
    /// Nested `and`s print flat, so the text names the conjunction, not how it was grouped.
    Line,
}

/// One output line: indentation, text and the source range of what it prints.
#[derive(Clone, Debug)]
pub struct Line {
    pub indent: usize,
    pub text: String,
    pub span: Span,
}

/// One top-level item (or the header) as lines.
#[derive(Clone, Debug)]
pub struct Block {
    /// The item keyword for items that may stand in a group without blank lines between them
    /// (`type`, `constant`, `predicate`, `param`, `object`, `init`, `goal`, `body`, `alias`,
    /// `abstract`),
    /// when the item fits on one line; `None` for every other block.
    pub group: Option<&'static str>,
    pub lines: Vec<Line>,
}

/// Converts AST nodes to text. A condition chain or an effects list with a comment inside it is
/// wrapped one operand a line, so that the comment keeps a line of its own next to the operand it
/// was written at; `source` and `comments` are what that decision looks at.
pub struct Printer<'a> {
    source: &'a str,
    comments: &'a [Comment],
    mode: Mode,
    /// Set when the AST was nested deeper than [`MAX_DEPTH`]; the output is then incomplete.
    pub too_deep: bool,
}

fn line(indent: usize, text: String, span: Span) -> Line {
    Line { indent, text, span }
}

fn join_spans(first: Span, last: Span) -> Span {
    Span { start: first.start, end: last.end.max(first.start) }
}

/// The range from an item's keyword to the end of what its first line prints.
fn head_span(item: Span, end: Span) -> Span {
    Span { start: item.start.min(end.start), end: end.end }
}

fn effect_span(effect: &Effect) -> Span {
    match effect {
        Effect::Add(atom) | Effect::Delete(atom) => atom.span,
        Effect::Forall { span, .. } => *span,
    }
}

/// The span from the first to the last element of a list, or `fallback` for an empty one.
fn list_span<T>(items: &[T], fallback: Span, span_of: impl Fn(&T) -> Span) -> Span {
    match (items.first(), items.last()) {
        (Some(first), Some(last)) => join_spans(span_of(first), span_of(last)),
        _ => fallback,
    }
}

/// Formats a number: integers as integers, other values in Rust's shortest round-trip form.
pub fn number(num: &Number) -> String {
    let value = num.value;
    if value.is_infinite() {
        // An overflowing literal parses to infinity; print one that overflows again.
        return if value < 0.0 { "-1e999".to_string() } else { "1e999".to_string() };
    }
    if num.int && value.fract() == 0.0 {
        format!("{value:.0}")
    } else {
        format!("{value:?}")
    }
}

/// Writes a string literal with `"` and `\` escaped.
pub fn string(lit: &StrLit) -> String {
    let mut out = String::with_capacity(lit.value.len() + 2);
    out.push('"');
    for ch in lit.value.chars() {
        if ch == '"' || ch == '\\' {
            out.push('\\');
        }
        out.push(ch);
    }
    out.push('"');
    out
}

fn typed_vars(vars: &[TypedVar]) -> String {
    vars.iter().map(|v| format!("{}: {}", v.name.name, v.ty.name)).collect::<Vec<_>>().join(", ")
}

fn idents(names: &[Ident]) -> String {
    names.iter().map(|n| n.name.as_str()).collect::<Vec<_>>().join(", ")
}

/// `obj0`, or `_`.
pub fn term(term: &Term) -> String {
    match term {
        Term::Name(ident) => ident.name.clone(),
        Term::Wildcard(_) => "_".to_string(),
    }
}

fn terms(args: &[Term]) -> String {
    let mut out = String::new();
    push_terms(&mut out, args);
    out
}

/// Appends `a, _, b`; atoms are printed for every message and rule conjunct, so this writes
/// into one buffer instead of joining a vector of strings.
fn push_terms(out: &mut String, args: &[Term]) {
    for (index, arg) in args.iter().enumerate() {
        if index > 0 {
            out.push_str(", ");
        }
        match arg {
            Term::Name(ident) => out.push_str(&ident.name),
            Term::Wildcard(_) => out.push('_'),
        }
    }
}

/// `init on(a, _)`.
pub fn atom(atom: &Atom) -> String {
    let qualifier = match atom.qualifier {
        None => "",
        Some(Qualifier::Init) => "init ",
        Some(Qualifier::Goal) => "goal ",
    };
    let mut out = String::with_capacity(qualifier.len() + atom.pred.name.len() + 2 + 8 * atom.args.len());
    out.push_str(qualifier);
    out.push_str(&atom.pred.name);
    out.push('(');
    push_terms(&mut out, &atom.args);
    out.push(')');
    out
}

/// Binding strength of a condition: `or` 0, `and` 1, `not`/quantifier 2, everything else 3.
fn cond_prec(cond: &Cond) -> u8 {
    match cond {
        Cond::Or(..) => 0,
        Cond::And(..) => 1,
        Cond::Not(..) | Cond::Quant { .. } => 2,
        Cond::True(_) | Cond::Atom(_) | Cond::Equal { .. } | Cond::Compare { .. } => 3,
    }
}

/// True when the printed condition ends in a quantifier whose body is not closed by a
/// parenthesis. Its body binds tightly, so `forall x: t: a(x) and b` already means
/// `(forall x: t: a(x)) and b`, but a reader easily takes it the other way: such an operand is
/// parenthesised unless it is the last one.
fn ends_open(cond: &Cond) -> bool {
    let mut current = cond;
    // The loop follows only the last operand or the negated condition; it ends because the AST
    // is finite, and it does not recurse.
    loop {
        match current {
            Cond::Quant { .. } => return true,
            Cond::Not(inner, _) if cond_prec(inner) >= 2 => current = inner,
            Cond::And(ops, _) | Cond::Or(ops, _) => match ops.last() {
                Some(last) if cond_prec(last) > cond_prec(current) => current = last,
                _ => return false,
            },
            _ => return false,
        }
    }
}

/// Binding strength of an expression: `+ -` 0, `* /` 1, unary minus 2, postfix and atoms 3.
fn expr_prec(expr: &Expr) -> u8 {
    match expr {
        Expr::Binary(_, BinOp::Add | BinOp::Sub, _, _) => 0,
        Expr::Binary(_, BinOp::Mul | BinOp::Div, _, _) => 1,
        Expr::Neg(..) => 2,
        Expr::Number(num) if num.value.is_sign_negative() => 2,
        _ => 3,
    }
}

fn bin_op(op: BinOp) -> &'static str {
    match op {
        BinOp::Add => "+",
        BinOp::Sub => "-",
        BinOp::Mul => "*",
        BinOp::Div => "/",
    }
}

impl<'a> Printer<'a> {
    pub fn new(source: &'a str, comments: &'a [Comment]) -> Printer<'a> {
        Printer { source, comments, mode: Mode::File, too_deep: false }
    }

    /// A printer in the one-line mode ([`Mode::Line`]); it has no comments to keep.
    pub fn one_line() -> Printer<'static> {
        Printer { source: "", comments: &[], mode: Mode::Line, too_deep: false }
    }

    fn deep(&mut self, depth: usize) -> bool {
        let limit = match self.mode {
            Mode::File => MAX_DEPTH,
            Mode::Line => MAX_LINE_DEPTH,
        };
        if depth > limit {
            self.too_deep = true;
        }
        self.too_deep
    }

    /// True when the operand of a `not` or the body of a quantifier prints without parentheses.
    fn binds_tightly(&self, operand: &Cond) -> bool {
        match self.mode {
            Mode::File => cond_prec(operand) >= 2,
            Mode::Line => cond_prec(operand) >= 2 && !matches!(operand, Cond::Equal { .. } | Cond::Compare { .. }),
        }
    }

    /// True when a chain printed one part a line (parts spanning `parts`) would hold a comment
    /// between its lines. Only then is wrapping forced: a comment that would end up before the
    /// first line or after the last one does not need it, and forcing it would not be idempotent,
    /// since the next run would find that comment outside the chain.
    fn comment_between_parts(&self, parts: &[Span]) -> bool {
        let spans: Vec<Span> = parts.iter().map(|s| tighten(self.source, self.comments, *s)).collect();
        let (Some(first), Some(last)) = (spans.first(), spans.last()) else {
            return false;
        };
        let range = Span { start: first.start, end: last.end };
        if !comment_inside(self.comments, range) {
            return false;
        }
        let from = self.comments.partition_point(|c| c.start <= range.start);
        let to = self.comments.partition_point(|c| c.start < range.end);
        let inside = self.comments.get(from..to).unwrap_or(&[]);
        inside.iter().any(|comment| {
            let at = comment.start;
            let containing = spans.iter().rposition(|s| s.start <= at && at < s.end);
            if comment.trailing {
                let line = containing.or_else(|| spans.iter().rposition(|s| s.end <= at));
                line.is_some_and(|line| line + 1 < spans.len())
            } else {
                let line = containing.or_else(|| spans.iter().position(|s| s.start >= at));
                line.is_some_and(|line| line >= 1)
            }
        })
    }

    // -----------------------------------------------------------------------------------------
    // Conditions
    // -----------------------------------------------------------------------------------------

    pub fn cond(&mut self, cond: &Cond, depth: usize) -> String {
        if self.deep(depth) {
            return match self.mode {
                Mode::File => String::new(),
                Mode::Line => "...".to_string(),
            };
        }
        match cond {
            Cond::True(_) => "true".to_string(),
            Cond::Atom(a) => atom(a),
            Cond::Equal { left, right, negated, .. } => {
                format!("{} {} {}", term(left), if *negated { "!=" } else { "=" }, term(right))
            }
            Cond::Compare { left, op, right, .. } => {
                format!("{} {} {}", self.num_expr(left, depth + 1), op.as_str(), self.num_expr(right, depth + 1))
            }
            Cond::Not(inner, _) => {
                let text = self.cond(inner, depth + 1);
                if self.binds_tightly(inner) {
                    format!("not {text}")
                } else {
                    format!("not ({text})")
                }
            }
            Cond::And(ops, _) => self.chain_operands(ops, 1, depth).join(" and "),
            Cond::Or(ops, _) => self.chain_operands(ops, 0, depth).join(" or "),
            Cond::Quant { quant, vars, filter, body, .. } => {
                let keyword = match quant {
                    Quantifier::Forall => "forall",
                    Quantifier::Exists => "exists",
                };
                let filter = self.filter(filter.as_deref(), depth);
                let body_text = self.cond(body, depth + 1);
                let body_text = if self.binds_tightly(body) { body_text } else { format!("({body_text})") };
                format!("{keyword} {}{filter}: {body_text}", typed_vars(vars))
            }
        }
    }

    /// The operands of an `and` (`level` 1) or `or` (`level` 0) chain, parenthesised as needed.
    fn chain_operands(&mut self, ops: &[Cond], level: u8, depth: usize) -> Vec<String> {
        let count = ops.len();
        ops.iter()
            .enumerate()
            .map(|(index, op)| {
                let text = self.cond(op, depth + 1);
                let is_last = index + 1 == count;
                let parenthesised = match self.mode {
                    Mode::File => cond_prec(op) <= level || (!is_last && ends_open(op)),
                    // `or` operands in any chain, `and` operands in an `or` chain.
                    Mode::Line => cond_prec(op) + level <= 1,
                };
                if parenthesised {
                    format!("({text})")
                } else {
                    text
                }
            })
            .collect()
    }

    /// ` where FILTER`, or nothing.
    fn filter(&mut self, filter: Option<&Cond>, depth: usize) -> String {
        match filter {
            None => String::new(),
            Some(cond) => {
                let text = self.cond(cond, depth + 1);
                // The filter is followed by `:`; a quantifier at its end would read as if the
                // `:` belonged to it.
                if self.mode == Mode::File && ends_open(cond) {
                    format!(" where ({text})")
                } else {
                    format!(" where {text}")
                }
            }
        }
    }

    pub fn num_expr(&mut self, num: &NumExpr, depth: usize) -> String {
        match num {
            NumExpr::Number(n) => number(n),
            NumExpr::Count { vars, filter, .. } => {
                let filter = match filter {
                    None => String::new(),
                    Some(cond) => format!(" where {}", self.cond(cond, depth + 1)),
                };
                format!("count({}{filter})", typed_vars(vars))
            }
            NumExpr::Distance { from, to, .. } => format!("distance({}, {})", term(from), term(to)),
            NumExpr::Misplaced(_) => "misplaced".to_string(),
        }
    }

    /// A condition clause (`pre`, `prepare`, `when`) at `indent`: one line, or a top-level chain
    /// wrapped one operand a line with the operator leading when it is too long or holds a
    /// comment.
    fn cond_clause(&mut self, keyword: &str, cond: &Cond, indent: usize) -> Vec<Line> {
        let span = cond.span();
        let text = format!("{keyword} {}", self.cond(cond, 1));
        let (ops, operator, level) = match cond {
            Cond::And(ops, _) => (ops, "and", 1),
            Cond::Or(ops, _) => (ops, "or", 0),
            _ => return vec![line(indent, text, span)],
        };
        let parts: Vec<Span> = ops.iter().map(Cond::span).collect();
        if indent + text.chars().count() <= MAX_WIDTH && !self.comment_between_parts(&parts) {
            return vec![line(indent, text, span)];
        }
        let texts = self.chain_operands(ops, level, 1);
        let mut lines = Vec::with_capacity(texts.len());
        for (index, (op, op_text)) in ops.iter().zip(texts).enumerate() {
            if index == 0 {
                lines.push(line(indent, format!("{keyword} {op_text}"), op.span()));
            } else {
                lines.push(line(indent + 2, format!("{operator} {op_text}"), op.span()));
            }
        }
        lines
    }

    // -----------------------------------------------------------------------------------------
    // Effects
    // -----------------------------------------------------------------------------------------

    fn effect(&mut self, effect: &Effect, depth: usize) -> String {
        if self.deep(depth) {
            return String::new();
        }
        match effect {
            Effect::Add(a) => atom(a),
            Effect::Delete(a) => format!("not {}", atom(a)),
            Effect::Forall { vars, filter, body, .. } => {
                let filter = self.filter(filter.as_deref(), depth);
                let body_text = match body.as_slice() {
                    [single] => self.effect(single, depth + 1),
                    many => {
                        let parts: Vec<String> = many.iter().map(|e| self.effect(e, depth + 1)).collect();
                        format!("({})", parts.join(", "))
                    }
                };
                format!("forall {}{filter}: {body_text}", typed_vars(vars))
            }
        }
    }

    fn effects_clause(&mut self, effects: &[Effect], fallback: Span, indent: usize) -> Vec<Line> {
        let span = list_span(effects, fallback, effect_span);
        let texts: Vec<String> = effects.iter().map(|e| self.effect(e, 1)).collect();
        let text = format!("eff {}", texts.join(", "));
        let parts: Vec<Span> = effects.iter().map(effect_span).collect();
        if indent + text.chars().count() <= MAX_WIDTH && !self.comment_between_parts(&parts) {
            return vec![line(indent, text, span)];
        }
        let count = texts.len();
        effects
            .iter()
            .zip(texts)
            .enumerate()
            .map(|(index, (effect, effect_text))| {
                let comma = if index + 1 < count { "," } else { "" };
                if index == 0 {
                    line(indent, format!("eff {effect_text}{comma}"), effect_span(effect))
                } else {
                    line(indent + 2, format!("{effect_text}{comma}"), effect_span(effect))
                }
            })
            .collect()
    }

    // -----------------------------------------------------------------------------------------
    // Expressions (problem files)
    // -----------------------------------------------------------------------------------------

    pub fn expr(&mut self, expr: &Expr, depth: usize) -> String {
        if self.deep(depth) {
            return String::new();
        }
        match expr {
            Expr::Number(n) => number(n),
            Expr::Name(name) => self.template(name, depth + 1),
            Expr::Tuple(items, _) => format!("({})", self.exprs(items, depth)),
            Expr::Field(base, field, _) => format!("{}.{}", self.postfix_base(base, depth), number(field)),
            Expr::Index(base, index, _) => {
                format!("{}[{}]", self.postfix_base(base, depth), self.expr(index, depth + 1))
            }
            Expr::Call(func, args, _) => format!("{}({})", func.name, self.exprs(args, depth)),
            Expr::Neg(inner, _) => {
                let text = self.expr(inner, depth + 1);
                // A minus directly before a number would be read as part of the literal.
                let bare = expr_prec(inner) >= 2 && !matches!(**inner, Expr::Number(_) | Expr::Neg(..));
                if bare {
                    format!("-{text}")
                } else {
                    format!("-({text})")
                }
            }
            Expr::Binary(left, op, right, _) => {
                let level = expr_prec(expr);
                let left_text = self.expr(left, depth + 1);
                let right_text = self.expr(right, depth + 1);
                let left_text = if expr_prec(left) < level { format!("({left_text})") } else { left_text };
                let right_text = if expr_prec(right) <= level { format!("({right_text})") } else { right_text };
                format!("{left_text} {} {right_text}", bin_op(*op))
            }
        }
    }

    fn exprs(&mut self, items: &[Expr], depth: usize) -> String {
        items.iter().map(|e| self.expr(e, depth + 1)).collect::<Vec<_>>().join(", ")
    }

    /// The operand of `.N` or `[i]`: numbers and operators need parentheses (`(1).0`).
    fn postfix_base(&mut self, base: &Expr, depth: usize) -> String {
        let text = self.expr(base, depth + 1);
        if expr_prec(base) < 3 || matches!(base, Expr::Number(_)) {
            format!("({text})")
        } else {
            text
        }
    }

    fn template(&mut self, name: &NameTemplate, depth: usize) -> String {
        let mut out = String::new();
        for part in &name.parts {
            match part {
                NamePart::Lit(text) => out.push_str(text),
                NamePart::Expr(expr) => {
                    out.push('{');
                    out.push_str(&self.expr(expr, depth + 1));
                    out.push('}');
                }
            }
        }
        out
    }

    fn comps(&mut self, comps: &[Comprehension]) -> String {
        let mut out = String::new();
        for comp in comps {
            out.push_str(&format!(" for {} in {}..{}", comp.var.name, self.expr(&comp.lo, 1), self.expr(&comp.hi, 1)));
        }
        out
    }

    fn shape(&mut self, shape: &Shape) -> String {
        let kind = match shape.kind {
            ShapeKind::Box => "box",
            ShapeKind::Cylinder => "cylinder",
            ShapeKind::Sphere => "sphere",
            ShapeKind::Capsule => "capsule",
        };
        format!("{kind}({})", self.exprs(&shape.dims, 0))
    }

    /// A shape on a robot frame with its offset and orientation; `end` moves to its last part.
    fn placed_shape(&mut self, placed: &PlacedShape, end: &mut Span) -> String {
        let mut text = self.shape(&placed.shape);
        *end = placed.shape.span;
        for (keyword, value) in [("at", &placed.at), ("rpy", &placed.rpy)] {
            if let Some(value) = value {
                text.push_str(&format!(" {keyword} {}", self.expr(value, 1)));
                *end = value.span();
            }
        }
        text
    }

    fn fact_atom(&mut self, fact: &FactAtom) -> String {
        let not = if fact.negated { "not " } else { "" };
        format!("{not}{}({})", fact.pred.name, self.exprs(&fact.args, 0))
    }

    fn fact(&mut self, fact: &Fact) -> String {
        match fact {
            Fact::Atom(a) => self.fact_atom(a),
            Fact::Forall { vars, filter, body, .. } => {
                let filter = self.filter(filter.as_deref(), 0);
                format!("forall {}{filter}: {}", typed_vars(vars), self.fact_atom(body))
            }
        }
    }

    // -----------------------------------------------------------------------------------------
    // Files
    // -----------------------------------------------------------------------------------------

    /// The header block and one block per item of a domain file.
    pub fn domain(&mut self, file: &DomainFile) -> Vec<Block> {
        let header = Span { start: 0, end: file.name.span.end };
        let mut blocks =
            vec![Block { group: None, lines: vec![line(0, format!("domain {}", file.name.name), header)] }];
        for item in &file.items {
            blocks.push(self.domain_item(item));
        }
        blocks
    }

    fn domain_item(&mut self, item: &DomainItem) -> Block {
        match item {
            DomainItem::Type(decl) => {
                let mut text = format!("type {}", decl.name.name);
                if !decl.supertypes.is_empty() {
                    text.push_str(&format!(": {}", idents(&decl.supertypes)));
                }
                let last = list_span(&decl.supertypes, decl.name.span, |i| i.span);
                one_line("type", text, head_span(decl.span, last))
            }
            DomainItem::Constant(decl) => one_line(
                "constant",
                format!("constant {}: {}", decl.name.name, decl.ty.name),
                head_span(decl.span, decl.ty.span),
            ),
            DomainItem::Predicate(decl) => {
                let last = list_span(&decl.params, decl.name.span, |v| v.span);
                one_line(
                    "predicate",
                    format!("predicate {}({})", decl.name.name, typed_vars(&decl.params)),
                    head_span(decl.span, last),
                )
            }
            DomainItem::Action(decl) => {
                let last = list_span(&decl.params, decl.name.span, |v| v.span);
                let mut lines = vec![line(
                    0,
                    format!("action {}({})", decl.name.name, typed_vars(&decl.params)),
                    head_span(decl.span, last),
                )];
                if let Some(pre) = &decl.pre {
                    lines.extend(self.cond_clause("pre", pre, 2));
                }
                if !decl.effects.is_empty() {
                    lines.extend(self.effects_clause(&decl.effects, decl.span, 2));
                }
                if let Some(cost) = &decl.cost {
                    lines.push(line(2, format!("cost {}", number(cost)), cost.span));
                }
                if !decl.motion.is_empty() {
                    let texts: Vec<String> =
                        decl.motion.iter().map(|m| format!("{}({})", m.kind.name, terms(&m.args))).collect();
                    let span = list_span(&decl.motion, decl.span, |m| m.span);
                    lines.push(line(2, format!("motion {}", texts.join(", ")), span));
                }
                if let Some(role) = &decl.effort {
                    lines.push(line(2, format!("effort {}", role.name), role.span));
                }
                Block { group: None, lines }
            }
            DomainItem::Auxiliary(decl) => {
                let mut lines = vec![line(
                    0,
                    format!("auxiliary {}({}: {})", decl.name.name, decl.var.name.name, decl.var.ty.name),
                    head_span(decl.span, decl.var.span),
                )];
                lines.extend(self.cond_clause("prepare", &decl.prepare, 2));
                if !decl.using.is_empty() {
                    let span = list_span(&decl.using, decl.span, |i| i.span);
                    lines.push(line(2, format!("using {}", idents(&decl.using)), span));
                }
                if !decl.share.is_empty() {
                    let span = list_span(&decl.share, decl.span, |i| i.span);
                    lines.push(line(2, format!("share {}", idents(&decl.share)), span));
                }
                Block { group: None, lines }
            }
        }
    }

    /// The header block and one block per item of a problem file.
    pub fn problem(&mut self, file: &ProblemFile) -> Vec<Block> {
        let header = Span { start: 0, end: file.domain.span.end.max(file.name.span.end) };
        let text = format!("problem {} for {}", file.name.name, file.domain.name);
        let mut blocks = vec![Block { group: None, lines: vec![line(0, text, header)] }];
        for item in &file.items {
            blocks.push(self.problem_item(item));
        }
        blocks
    }

    fn problem_item(&mut self, item: &ProblemItem) -> Block {
        match item {
            ProblemItem::Param(decl) => self.param(decl),
            ProblemItem::Object(decl) => {
                let text =
                    format!("object {}: {}{}", self.template(&decl.name, 1), decl.ty.name, self.comps(&decl.comps));
                let end = decl.comps.last().map_or(decl.ty.span, |c| c.span);
                one_line("object", text, head_span(decl.span, end))
            }
            ProblemItem::Init(decl) => self.facts("init", decl),
            ProblemItem::Goal(decl) => self.facts("goal", decl),
            ProblemItem::Body(decl) => {
                let head = match &decl.of {
                    Tie::None => self.template(&decl.name, 1),
                    Tie::Own => format!("of {}", self.template(&decl.name, 1)),
                    Tie::Object(object) => {
                        format!("{} of {}", self.template(&decl.name, 1), self.template(object, 1))
                    }
                };
                let mut text = format!("body {head}: {} at {}", self.shape(&decl.shape), self.expr(&decl.at, 1));
                let mut end = decl.at.span();
                for (keyword, value) in [("yaw", &decl.yaw), ("rpy", &decl.rpy), ("reference at", &decl.reference)] {
                    if let Some(value) = value {
                        text.push_str(&format!(" {keyword} {}", self.expr(value, 1)));
                        end = value.span();
                    }
                }
                if let Some(on) = &decl.on {
                    text.push_str(&format!(" on {}", self.expr(on, 1)));
                    end = on.span();
                }
                text.push_str(&self.comps(&decl.comps));
                if let Some(comp) = decl.comps.last() {
                    end = comp.span;
                }
                one_line("body", text, head_span(decl.span, end))
            }
            ProblemItem::Alias(decl) => {
                let text = format!(
                    "alias {} as {}{}",
                    self.template(&decl.name, 1),
                    self.template(&decl.alias, 1),
                    self.comps(&decl.comps)
                );
                let end = decl.comps.last().map_or(decl.alias.span, |c| c.span);
                one_line("alias", text, head_span(decl.span, end))
            }
            ProblemItem::Abstract(decl) => {
                let end = decl.types.last().map_or(decl.span, |t| t.span);
                one_line("abstract", format!("abstract {}", idents(&decl.types)), head_span(decl.span, end))
            }
            ProblemItem::Robot(decl) => {
                let mut lines =
                    vec![line(0, format!("robot {}", decl.name.name), head_span(decl.span, decl.name.span))];
                for clause in &decl.clauses {
                    lines.push(self.robot_clause(clause));
                }
                Block { group: None, lines }
            }
        }
    }

    /// `param NAME in LO..HI` or `param NAME in [VALUE, ...]`; a list too long for one line (or
    /// with comments between its values) goes one value a line between `[` and `]`.
    fn param(&mut self, decl: &ParamDecl) -> Block {
        let head = format!("param {} in ", decl.name.name);
        let (values, list_span) = match &decl.values {
            ParamValues::Range { lo, hi, span } => {
                let text = format!("{head}{}..{}", self.expr(lo, 1), self.expr(hi, 1));
                return one_line("param", text, head_span(decl.span, *span));
            }
            ParamValues::List(values, span) => (values, *span),
        };
        let texts: Vec<String> = values
            .iter()
            .map(|v| {
                let value = self.expr(&v.value, 1);
                match &v.label {
                    Some(label) => format!("{} = {value}", label.name),
                    None => value,
                }
            })
            .collect();
        let text = format!("{head}[{}]", texts.join(", "));
        let close = Span { start: list_span.end.saturating_sub(1), end: list_span.end };
        let mut parts: Vec<Span> = values.iter().map(|v| v.span).collect();
        parts.push(close);
        let too_long = text.chars().count() > MAX_WIDTH || self.comment_between_parts(&parts);
        if !too_long || texts.is_empty() || texts.iter().any(|t| starts_with_item_keyword(t)) {
            return one_line("param", text, head_span(decl.span, list_span));
        }
        let mut lines = vec![line(0, format!("{head}["), head_span(decl.span, decl.name.span))];
        let count = texts.len();
        for (index, (value, value_text)) in values.iter().zip(texts).enumerate() {
            let comma = if index + 1 < count { "," } else { "" };
            lines.push(line(2, format!("{value_text}{comma}"), value.span));
        }
        lines.push(line(0, "]".to_string(), close));
        Block { group: None, lines }
    }

    fn facts(&mut self, keyword: &'static str, decl: &FactsDecl) -> Block {
        let texts: Vec<String> = decl.facts.iter().map(|f| self.fact(f)).collect();
        let text = format!("{keyword} {}{}", texts.join(", "), self.comps(&decl.comps));
        let end = match (decl.comps.last(), decl.facts.last()) {
            (Some(comp), _) => comp.span,
            (None, Some(Fact::Atom(a))) => a.span,
            (None, Some(Fact::Forall { span, .. })) => *span,
            (None, None) => decl.span,
        };
        one_line(keyword, text, head_span(decl.span, end))
    }

    fn robot_clause(&mut self, clause: &RobotClause) -> Line {
        match clause {
            RobotClause::Base { kind, at, yaw, link, .. } => {
                let mut text = format!("base {} at {}", kind.name, self.expr(at, 1));
                let mut end = at.span();
                if let Some(yaw) = yaw {
                    text.push_str(&format!(" yaw {}", self.expr(yaw, 1)));
                    end = yaw.span();
                }
                if let Some(link) = link {
                    let shape = self.placed_shape(link, &mut end);
                    text.push_str(&format!(" link {shape}"));
                }
                line(2, text, join_spans(kind.span, end))
            }
            RobotClause::Joint(joint) => {
                let mut text = format!("joint {}: {} parent {}", joint.name.name, joint.kind.name, joint.parent.name);
                let mut end = joint.parent.span;
                for (keyword, value) in [("at", &joint.at), ("rpy", &joint.rpy), ("axis", &joint.axis)] {
                    if let Some(value) = value {
                        text.push_str(&format!(" {keyword} {}", self.expr(value, 1)));
                        end = value.span();
                    }
                }
                if let Some((lo, hi)) = &joint.limits {
                    text.push_str(&format!(" limits ({}, {})", self.expr(lo, 1), self.expr(hi, 1)));
                    end = hi.span();
                }
                if let Some(link) = &joint.link {
                    let shape = self.placed_shape(link, &mut end);
                    text.push_str(&format!(" link {shape}"));
                }
                line(2, text, join_spans(joint.name.span, end))
            }
            RobotClause::Gripper { name, of, link, at, rpy, shape, .. } => {
                let head = match of {
                    Tie::None => name.name.clone(),
                    Tie::Own => format!("of {}", name.name),
                    Tie::Object(object) => format!("{} of {}", name.name, object.name),
                };
                let mut text = format!("gripper {head} on {}", link.name);
                let mut end = link.span;
                for (keyword, value) in [("at", at), ("rpy", rpy)] {
                    if let Some(value) = value {
                        text.push_str(&format!(" {keyword} {}", self.expr(value, 1)));
                        end = value.span();
                    }
                }
                if let Some(shape) = shape {
                    let shape = self.placed_shape(shape, &mut end);
                    text.push_str(&format!(" shape {shape}"));
                }
                line(2, text, join_spans(name.span, end))
            }
            RobotClause::Start(values, span) => {
                let texts: Vec<String> =
                    values.iter().map(|(joint, value)| format!("{} = {}", joint.name, self.expr(value, 1))).collect();
                let range = match (values.first(), values.last()) {
                    (Some((first, _)), Some((_, last))) => join_spans(first.span, last.span()),
                    _ => *span,
                };
                line(2, format!("start {}", texts.join(", ")), range)
            }
        }
    }

    /// The header block and one block per rule of a rule file.
    pub fn rules(&mut self, file: &RuleFile) -> Vec<Block> {
        let header = Span { start: 0, end: file.domain.span.end.max(file.name.span.end) };
        let text = format!("rules {} for {}", file.name.name, file.domain.name);
        let mut lines = vec![line(0, text, header)];
        match &file.mode {
            Some(DecideMode::Confidence(span)) => lines.push(line(2, "decide by confidence".to_string(), *span)),
            Some(DecideMode::Vote { bias, span }) => {
                lines.push(line(2, format!("decide by vote bias {}", number(bias)), *span));
            }
            None => {}
        }
        let mut blocks = vec![Block { group: None, lines }];
        for rule in &file.rules {
            blocks.push(self.rule(rule));
        }
        blocks
    }

    fn rule(&mut self, rule: &RuleDecl) -> Block {
        let verdict = match rule.verdict {
            Verdict::Use => "use",
            Verdict::Avoid => "avoid",
        };
        let mut lines = vec![line(
            0,
            format!("rule {}: {verdict} {}", rule.name.name, rule.auxiliary.name),
            head_span(rule.span, rule.auxiliary.span),
        )];
        lines.extend(self.cond_clause("when", &rule.when, 2));
        if let Some(weight) = &rule.weight {
            lines.push(line(2, format!("weight {}", number(weight)), weight.span));
        }
        if let Some(confidence) = &rule.confidence {
            lines.push(line(2, format!("confidence {}", number(confidence)), confidence.span));
        }
        if let Some(support) = &rule.support {
            lines.push(line(2, format!("support {}", number(support)), support.span));
        }
        if let Some(source) = &rule.source {
            let mut text = format!("source {}", source.learner.name);
            let mut end = source.learner.span;
            if let Some(dataset) = &source.dataset {
                text.push_str(&format!(" dataset {}", string(dataset)));
                end = dataset.span;
            }
            if let Some(hash) = &source.hash {
                text.push_str(&format!(" hash {}", string(hash)));
                end = hash.span;
            }
            if let Some(seed) = &source.seed {
                text.push_str(&format!(" seed {}", number(seed)));
                end = seed.span;
            }
            if let Some(split) = &source.split {
                text.push_str(&format!(" split {}, {}", number(&split.train), number(&split.validation)));
                end = split.span;
            }
            lines.push(line(2, text, join_spans(source.learner.span, end)));
        }
        Block { group: None, lines }
    }
}

/// True when a continuation line with this text would be taken for the start of a problem item:
/// the parser splits a file at lines that start with an item keyword not followed by `(`.
fn starts_with_item_keyword(text: &str) -> bool {
    let word_len = text.find(|c: char| !(c.is_ascii_alphanumeric() || c == '_' || c == '-')).unwrap_or(text.len());
    let (word, rest) = text.split_at(word_len);
    item_keywords(FileKind::Problem).contains(&word) && !rest.trim_start().starts_with('(')
}

fn one_line(group: &'static str, text: String, span: Span) -> Block {
    Block { group: Some(group), lines: vec![line(0, text, span)] }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sp() -> Span {
        Span::default()
    }

    fn id(name: &str) -> Ident {
        Ident { name: name.to_string(), span: sp() }
    }

    fn at(pred: &str, args: &[&str]) -> Cond {
        Cond::Atom(Atom {
            qualifier: None,
            pred: id(pred),
            args: args.iter().map(|a| if *a == "_" { Term::Wildcard(sp()) } else { Term::Name(id(a)) }).collect(),
            span: sp(),
        })
    }

    fn forall(body: Cond) -> Cond {
        Cond::Quant {
            quant: Quantifier::Forall,
            vars: vec![TypedVar { name: id("o"), ty: id("item"), span: sp() }],
            filter: None,
            body: Box::new(body),
            span: sp(),
        }
    }

    fn show(cond: &Cond) -> String {
        Printer::new("", &[]).cond(cond, 0)
    }

    fn num(value: f64, int: bool) -> String {
        number(&Number { value, int, span: sp() })
    }

    #[test]
    fn numbers_keep_their_kind() {
        assert_eq!(num(5.0, true), "5");
        assert_eq!(num(1.0, false), "1.0");
        assert_eq!(num(0.6, false), "0.6");
        assert_eq!(num(-0.25, false), "-0.25");
        assert_eq!(num(1e30, true), "1000000000000000019884624838656");
        assert_eq!(num(f64::INFINITY, false), "1e999");
    }

    #[test]
    fn strings_are_reescaped() {
        assert_eq!(string(&StrLit { value: "a \"b\" \\ c".to_string(), span: sp() }), r#""a \"b\" \\ c""#);
    }

    #[test]
    fn or_inside_and_is_parenthesised() {
        let cond = Cond::And(vec![Cond::Or(vec![at("a", &[]), at("b", &[])], sp()), at("c", &["x", "_"])], sp());
        assert_eq!(show(&cond), "(a() or b()) and c(x, _)");
        let cond = Cond::Or(vec![Cond::And(vec![at("a", &[]), at("b", &[])], sp()), at("c", &[])], sp());
        assert_eq!(show(&cond), "a() and b() or c()");
    }

    #[test]
    fn quantifier_bodies_and_operands() {
        let body = Cond::And(vec![at("a", &["o"]), at("b", &["o"])], sp());
        assert_eq!(show(&forall(body)), "forall o: item: (a(o) and b(o))");
        let cond = Cond::And(vec![forall(at("a", &["o"])), at("c", &[])], sp());
        assert_eq!(show(&cond), "(forall o: item: a(o)) and c()");
        let cond = Cond::And(vec![at("c", &[]), forall(at("a", &["o"]))], sp());
        assert_eq!(show(&cond), "c() and forall o: item: a(o)");
        let cond = Cond::Not(Box::new(Cond::And(vec![at("a", &[]), at("b", &[])], sp())), sp());
        assert_eq!(show(&cond), "not (a() and b())");
        let cond = Cond::Or(vec![Cond::Not(Box::new(forall(at("a", &["o"]))), sp()), at("b", &[])], sp());
        assert_eq!(show(&cond), "(not forall o: item: a(o)) or b()");
    }

    fn n(value: f64) -> Expr {
        Expr::Number(Number { value, int: value.fract() == 0.0, span: sp() })
    }

    fn name(text: &str) -> Expr {
        Expr::Name(NameTemplate { parts: vec![NamePart::Lit(text.to_string())], span: sp() })
    }

    fn bin(l: Expr, op: BinOp, r: Expr) -> Expr {
        Expr::Binary(Box::new(l), op, Box::new(r), sp())
    }

    #[test]
    fn expressions_parenthesise_by_precedence() {
        let mut printer = Printer::new("", &[]);
        let e = bin(bin(name("a"), BinOp::Sub, n(1.0)), BinOp::Sub, bin(name("b"), BinOp::Add, n(2.0)));
        assert_eq!(printer.expr(&e, 0), "a - 1 - (b + 2)");
        let e = bin(bin(name("a"), BinOp::Add, n(1.0)), BinOp::Mul, name("b"));
        assert_eq!(printer.expr(&e, 0), "(a + 1) * b");
        let e = Expr::Field(Box::new(name("t")), Number { value: 0.0, int: true, span: sp() }, sp());
        assert_eq!(printer.expr(&e, 0), "t.0");
        let e = Expr::Neg(Box::new(n(0.5)), sp());
        assert_eq!(printer.expr(&e, 0), "-(0.5)");
        let e = Expr::Neg(Box::new(name("x")), sp());
        assert_eq!(printer.expr(&e, 0), "-x");
        let e = Expr::Name(NameTemplate {
            parts: vec![NamePart::Expr(name("g")), NamePart::Lit("_top".to_string())],
            span: sp(),
        });
        assert_eq!(printer.expr(&e, 0), "{g}_top");
    }

    #[test]
    fn long_chains_wrap_with_leading_operators() {
        let ops: Vec<Cond> = (0..8).map(|i| at(&format!("predicate_number_{i}"), &["x", "y"])).collect();
        let cond = Cond::And(ops, sp());
        let lines = Printer::new("", &[]).cond_clause("pre", &cond, 2);
        assert_eq!(lines.len(), 8);
        let texts: Vec<(usize, &str)> = lines.iter().map(|l| (l.indent, l.text.as_str())).collect();
        assert_eq!(texts.first(), Some(&(2, "pre predicate_number_0(x, y)")));
        assert_eq!(texts.get(1), Some(&(4, "and predicate_number_1(x, y)")));
    }

    #[test]
    fn depth_is_bounded() {
        let mut cond = at("a", &[]);
        for _ in 0..(MAX_DEPTH + 10) {
            cond = Cond::Not(Box::new(cond), sp());
        }
        let mut printer = Printer::new("", &[]);
        printer.cond(&cond, 0);
        assert!(printer.too_deep);
        // Dropping a deeply nested Box chain recurses too; unwind it iteratively.
        let mut current = cond;
        while let Cond::Not(inner, _) = current {
            current = *inner;
        }
    }
}
