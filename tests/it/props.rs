//! Property tests: the parsers and the formatter never panic, and formatting is sound and

#![allow(clippy::panic, reason = "a test reports failure by panicking")]
//! idempotent, on random bytes, token soups, mutated fixtures and randomly generated ASTs.

use std::path::{Path, PathBuf};
use std::sync::{Arc, OnceLock};

use irs::fmt::{format_source, print_domain, print_problem, print_rules, FmtError};
use irs::source::{FileKind, SourceFile, Span};
use irs::syntax::{self, ast::*};
use proptest::prelude::*;
use proptest::sample::{select, Index};

const KINDS: [FileKind; 3] = [FileKind::Domain, FileKind::Problem, FileKind::Rules];

/// 256 cases a property by default, so the suite stays fast; `PROPTEST_CASES` raises it for a
/// longer hunt.
fn config() -> ProptestConfig {
    let cases = std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(256);
    ProptestConfig { cases, failure_persistence: None, ..ProptestConfig::default() }
}

/// Runs every parser and the formatter on `text`; whenever formatting succeeds its output must be
/// a fixed point that parses to the same AST. Formatting must never report itself unsound.
fn exercise(text: &str) -> Result<(), TestCaseError> {
    let file = SourceFile::new("prop", text);
    let _ = syntax::parse_domain(&file);
    let _ = syntax::parse_problem(&file);
    let _ = syntax::parse_rules(&file);
    for kind in KINDS {
        match format_source(&file, kind) {
            Ok(formatted) => {
                let again = SourceFile::new("prop", formatted.as_str());
                match format_source(&again, kind) {
                    Ok(twice) => prop_assert_eq!(&twice, &formatted, "not idempotent; input:\n{}", text),
                    Err(err) => return Err(TestCaseError::fail(format!("formatted text fails to format: {err:?}"))),
                }
                let before = syntax::parse(&file, kind).ast;
                let after = syntax::parse(&again, kind).ast;
                prop_assert_eq!(before, after, "the AST changed");
            }
            Err(FmtError::Syntax(_)) => {}
            Err(FmtError::Unsound { formatted, detail }) => {
                return Err(TestCaseError::fail(format!(
                    "unsound: {detail}\n--- input\n{text}\n--- output\n{formatted}"
                )));
            }
        }
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// (a) Random bytes and token soups.
// ---------------------------------------------------------------------------------------------

const TOKENS: &[&str] = &[
    "domain",
    "problem",
    "rules",
    "for",
    "type",
    "constant",
    "predicate",
    "action",
    "pre",
    "eff",
    "cost",
    "motion",
    "auxiliary",
    "prepare",
    "using",
    "share",
    "param",
    "object",
    "init",
    "goal",
    "body",
    "robot",
    "base",
    "joint",
    "gripper",
    "start",
    "at",
    "yaw",
    "on",
    "rpy",
    "axis",
    "limits",
    "link",
    "parent",
    "box",
    "cylinder",
    "sphere",
    "rule",
    "use",
    "avoid",
    "when",
    "confidence",
    "support",
    "source",
    "dataset",
    "seed",
    "and",
    "or",
    "not",
    "forall",
    "exists",
    "where",
    "true",
    "count",
    "distance",
    "misplaced",
    "in",
    "x",
    "obj",
    "tray",
    "item",
    "rest-on",
    "_",
    "(",
    ")",
    "[",
    "]",
    "{",
    "}",
    ",",
    ":",
    ".",
    "=",
    "!=",
    "<",
    "<=",
    ">",
    ">=",
    "+",
    "-",
    "*",
    "/",
    "..",
    "0",
    "1",
    "2.5",
    "-0.6",
    ".6",
    "1e3",
    "\"s\"",
    "\"a#b\"",
    "\n",
    "\n\n",
    "# note\n",
    "  ",
];

fn soup() -> impl Strategy<Value = String> {
    let header = select(&["", "domain d\n", "problem p for d\n", "rules r for d\n"][..]);
    let body = prop::collection::vec((select(TOKENS), select(&[" ", "", "\n", "  "][..])), 0..80);
    (header, body).prop_map(|(header, tokens)| {
        let mut text = header.to_string();
        for (token, sep) in tokens {
            text.push_str(token);
            text.push_str(sep);
        }
        text
    })
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn random_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..300)) {
        exercise(&String::from_utf8_lossy(&bytes))?;
    }

    #[test]
    fn token_soups_never_panic(text in soup()) {
        exercise(&text)?;
    }
}

// ---------------------------------------------------------------------------------------------
// (b) Mutated fixtures.
// ---------------------------------------------------------------------------------------------

fn corpus() -> &'static [String] {
    static CORPUS: OnceLock<Vec<String>> = OnceLock::new();
    CORPUS.get_or_init(|| {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let mut files = Vec::new();
        let mut pending: Vec<PathBuf> =
            ["tests/fixtures/parse", "tests/fixtures/fmt", "domains", "rules"].iter().map(|d| root.join(d)).collect();
        while let Some(dir) = pending.pop() {
            let Ok(entries) = std::fs::read_dir(&dir) else { continue };
            for entry in entries.flatten() {
                let path = entry.path();
                if path.is_dir() {
                    pending.push(path);
                } else if FileKind::from_path(&path.to_string_lossy()).is_some() {
                    files.push(path);
                }
            }
        }
        files.sort();
        let mut texts: Vec<String> = files.iter().filter_map(|p| std::fs::read_to_string(p).ok()).collect();
        // Keep the property meaningful before any fixture exists.
        texts.push("domain d\ntype t\npredicate p(x: t)\naction a(x: t)\n  pre p(x)\n  eff not p(x)\n".to_string());
        texts
    })
}

/// Splits text into alternating runs of blanks and non-blanks, so that tokens can be moved.
fn pieces(text: &str) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    let mut last_blank: Option<bool> = None;
    for ch in text.chars() {
        let blank = ch.is_whitespace();
        match out.last_mut() {
            Some(piece) if last_blank == Some(blank) => piece.push(ch),
            _ => out.push(ch.to_string()),
        }
        last_blank = Some(blank);
    }
    out
}

#[derive(Clone, Debug)]
enum Mutation {
    DeleteChar(Index),
    InsertChar(Index, char),
    SwapChars(Index, Index),
    DeleteToken(Index),
    InsertToken(Index, &'static str),
    SwapTokens(Index, Index),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    let chars = select(
        &['(', ')', '[', ']', '{', '}', ',', ':', '.', '=', '!', '<', '-', '#', '"', '\n', ' ', '_', 'a', '1'][..],
    );
    prop_oneof![
        any::<Index>().prop_map(Mutation::DeleteChar),
        (any::<Index>(), chars).prop_map(|(i, c)| Mutation::InsertChar(i, c)),
        (any::<Index>(), any::<Index>()).prop_map(|(i, j)| Mutation::SwapChars(i, j)),
        any::<Index>().prop_map(Mutation::DeleteToken),
        (any::<Index>(), select(TOKENS)).prop_map(|(i, t)| Mutation::InsertToken(i, t)),
        (any::<Index>(), any::<Index>()).prop_map(|(i, j)| Mutation::SwapTokens(i, j)),
    ]
}

fn mutate(text: &str, mutation: &Mutation) -> String {
    let mut chars: Vec<char> = text.chars().collect();
    let mut tokens = pieces(text);
    match mutation {
        Mutation::DeleteChar(i) if !chars.is_empty() => {
            chars.remove(i.index(chars.len()));
        }
        Mutation::InsertChar(i, c) => chars.insert(i.index(chars.len() + 1), *c),
        Mutation::SwapChars(i, j) if !chars.is_empty() => {
            let len = chars.len();
            chars.swap(i.index(len), j.index(len));
        }
        Mutation::DeleteToken(i) if !tokens.is_empty() => {
            tokens.remove(i.index(tokens.len()));
            return tokens.concat();
        }
        Mutation::InsertToken(i, t) => {
            tokens.insert(i.index(tokens.len() + 1), format!(" {t} "));
            return tokens.concat();
        }
        Mutation::SwapTokens(i, j) if !tokens.is_empty() => {
            let len = tokens.len();
            tokens.swap(i.index(len), j.index(len));
            return tokens.concat();
        }
        _ => {}
    }
    chars.into_iter().collect()
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn mutated_fixtures_never_panic(file in any::<Index>(), mutations in prop::collection::vec(mutation(), 1..4)) {
        let texts = corpus();
        let mut text = texts.get(file.index(texts.len())).cloned().unwrap_or_default();
        for m in &mutations {
            text = mutate(&text, m);
        }
        exercise(&text)?;
    }
}

/// Inserts comments at blank positions of `text`: trailing (`  # cN` before a newline) or on a
/// line of their own.
fn with_comments(text: &str, places: &[(Index, bool)]) -> String {
    let mut tokens = pieces(text);
    for (number, (place, own_line)) in places.iter().enumerate() {
        let blanks: Vec<usize> =
            tokens.iter().enumerate().filter(|(_, t)| t.starts_with(char::is_whitespace)).map(|(i, _)| i).collect();
        let Some(&at) = blanks.get(place.index(blanks.len().max(1))) else { break };
        let comment = if *own_line { format!("\n# c{number}\n") } else { format!("  # c{number}\n") };
        if let Some(token) = tokens.get_mut(at) {
            token.insert_str(0, &comment);
        }
    }
    tokens.concat()
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn comments_anywhere_are_kept(file in any::<Index>(), places in prop::collection::vec((any::<Index>(), any::<bool>()), 1..6)) {
        let texts = corpus();
        let text = texts.get(file.index(texts.len())).cloned().unwrap_or_default();
        let text = with_comments(&text, &places);
        exercise(&text)?;
        // Formatting must keep every inserted comment, whatever kind the file is.
        for kind in KINDS {
            if let Ok(formatted) = format_source(&SourceFile::new("prop", text.as_str()), kind) {
                for number in 0..places.len() {
                    let comment = format!("# c{number}");
                    prop_assert_eq!(formatted.matches(&comment).count(), text.matches(&comment).count());
                }
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// (c) Random ASTs: printing then parsing gives the AST back, and the print is a fixed point.
// ---------------------------------------------------------------------------------------------

fn sp() -> Span {
    Span::default()
}

fn ident(name: &str) -> Ident {
    Ident { name: name.to_string(), span: sp() }
}

fn num(value: f64, int: bool) -> Number {
    Number { value, int, span: sp() }
}

fn number() -> impl Strategy<Value = Number> {
    select(
        &[
            (0.0, true),
            (1.0, true),
            (41.0, true),
            (-3.0, true),
            (0.5, false),
            (1.0, false),
            (-0.25, false),
            (2.5e-7, false),
            (1e21, false),
            (0.6, false),
        ][..],
    )
    .prop_map(|(v, i)| num(v, i))
}

fn name() -> impl Strategy<Value = Ident> {
    select(&["a", "b", "x", "obj", "rest-on", "type", "on", "at", "yaw", "pre", "when", "link", "object", "alias", "as"][..])
        .prop_map(ident)
}

fn term() -> impl Strategy<Value = Term> {
    prop_oneof![4 => name().prop_map(Term::Name), 1 => Just(Term::Wildcard(sp()))]
}

fn typed_vars() -> impl Strategy<Value = Vec<TypedVar>> {
    prop::collection::vec((name(), name()).prop_map(|(n, t)| TypedVar { name: n, ty: t, span: sp() }), 1..3)
}

fn atom(qualified: bool) -> impl Strategy<Value = Atom> {
    let qualifier = if qualified {
        prop_oneof![Just(Some(Qualifier::Init)), Just(Some(Qualifier::Goal))].boxed()
    } else {
        Just(None).boxed()
    };
    (qualifier, name(), prop::collection::vec(term(), 0..3)).prop_map(|(qualifier, pred, args)| Atom {
        qualifier,
        pred,
        args,
        span: sp(),
    })
}

fn cmp_op() -> impl Strategy<Value = CmpOp> {
    select(&[CmpOp::Lt, CmpOp::Le, CmpOp::Gt, CmpOp::Ge, CmpOp::Eq, CmpOp::Ne][..])
}

/// Conditions of rule files (`rules`) or domain preconditions.
fn cond(rules: bool) -> impl Strategy<Value = Cond> {
    let leaf = if rules {
        prop_oneof![
            4 => atom(true).prop_map(Cond::Atom),
            1 => Just(Cond::True(sp())),
            1 => (term(), term(), any::<bool>()).prop_map(|(left, right, negated)| Cond::Equal { left, right, negated, span: sp() }),
            2 => (num_leaf(), cmp_op(), num_leaf()).prop_map(|(left, op, right)| Cond::Compare { left, op, right, span: sp() }),
        ]
        .boxed()
    } else {
        prop_oneof![
            4 => atom(false).prop_map(Cond::Atom),
            1 => Just(Cond::True(sp())),
            1 => (term(), term(), any::<bool>()).prop_map(|(left, right, negated)| Cond::Equal { left, right, negated, span: sp() }),
        ]
        .boxed()
    };
    leaf.prop_recursive(4, 24, 3, move |inner| {
        let quant = (
            select(&[Quantifier::Forall, Quantifier::Exists][..]),
            typed_vars(),
            prop::option::of(inner.clone()),
            inner.clone(),
        )
            .prop_map(|(quant, vars, filter, body)| Cond::Quant {
                quant,
                vars,
                filter: filter.map(Box::new),
                body: Box::new(body),
                span: sp(),
            });
        let count = (typed_vars(), inner.clone(), cmp_op(), number()).prop_map(|(vars, filter, op, n)| Cond::Compare {
            left: NumExpr::Count { vars, filter: Some(Box::new(filter)), span: sp() },
            op,
            right: NumExpr::Number(n),
            span: sp(),
        });
        let base = prop_oneof![
            inner.clone().prop_map(|c| Cond::Not(Box::new(c), sp())),
            prop::collection::vec(inner.clone(), 2..4).prop_map(|ops| Cond::And(ops, sp())),
            prop::collection::vec(inner.clone(), 2..4).prop_map(|ops| Cond::Or(ops, sp())),
            quant,
        ];
        if rules {
            prop_oneof![3 => base, 1 => count].boxed()
        } else {
            base.boxed()
        }
    })
    .prop_map(normalize)
}

fn num_leaf() -> impl Strategy<Value = NumExpr> {
    prop_oneof![
        number().prop_map(NumExpr::Number),
        typed_vars().prop_map(|vars| NumExpr::Count { vars, filter: None, span: sp() }),
        (term(), term()).prop_map(|(from, to)| NumExpr::Distance { from, to, span: sp() }),
        Just(NumExpr::Misplaced(sp())),
    ]
}

/// Flattens `and` inside `and` and `or` inside `or`, as the parser does.
fn normalize(cond: Cond) -> Cond {
    match cond {
        Cond::And(ops, span) => Cond::And(flatten(ops, true), span),
        Cond::Or(ops, span) => Cond::Or(flatten(ops, false), span),
        Cond::Not(inner, span) => Cond::Not(Box::new(normalize(*inner)), span),
        Cond::Quant { quant, vars, filter, body, span } => Cond::Quant {
            quant,
            vars,
            filter: filter.map(|f| Box::new(normalize(*f))),
            body: Box::new(normalize(*body)),
            span,
        },
        Cond::Compare { left: NumExpr::Count { vars, filter, span: count_span }, op, right, span } => Cond::Compare {
            left: NumExpr::Count { vars, filter: filter.map(|f| Box::new(normalize(*f))), span: count_span },
            op,
            right,
            span,
        },
        other => other,
    }
}

fn flatten(ops: Vec<Cond>, and: bool) -> Vec<Cond> {
    let mut out = Vec::new();
    for op in ops.into_iter().map(normalize) {
        match op {
            Cond::And(inner, _) if and => out.extend(inner),
            Cond::Or(inner, _) if !and => out.extend(inner),
            other => out.push(other),
        }
    }
    out
}

fn dataset() -> impl Strategy<Value = Option<StrLit>> {
    prop::option::of(select(&["plain", "a \"quoted\" name", "back\\slash", "# not a comment"][..]))
        .prop_map(|s| s.map(|value| StrLit { value: value.to_string(), span: sp() }))
}

fn rule() -> impl Strategy<Value = RuleDecl> {
    let split = prop::option::of((number(), number()))
        .prop_map(|s| s.map(|(train, validation)| Split { train, validation, span: sp() }));
    let source = prop::option::of((name(), dataset(), dataset(), prop::option::of(number()), split)).prop_map(|s| {
        s.map(|(learner, dataset, hash, seed, split)| Provenance { learner, dataset, hash, seed, split, span: sp() })
    });
    let clauses = (prop::option::of(number()), prop::option::of(number()), prop::option::of(number()), source);
    (name(), any::<bool>(), name(), cond(true), clauses).prop_map(
        |(name, use_it, auxiliary, when, (weight, confidence, support, source))| RuleDecl {
            name,
            verdict: if use_it { Verdict::Use } else { Verdict::Avoid },
            auxiliary,
            when,
            weight,
            confidence,
            support,
            source,
            span: sp(),
        },
    )
}

fn decide_mode() -> impl Strategy<Value = Option<DecideMode>> {
    prop_oneof![
        Just(None),
        Just(Some(DecideMode::Confidence(sp()))),
        number().prop_map(|bias| Some(DecideMode::Vote { bias, span: sp() })),
    ]
}

fn effect() -> impl Strategy<Value = Effect> {
    let leaf = prop_oneof![atom(false).prop_map(Effect::Add), atom(false).prop_map(Effect::Delete)];
    leaf.prop_recursive(3, 12, 3, |inner| {
        (typed_vars(), prop::option::of(cond(false)), prop::collection::vec(inner, 1..3))
            .prop_map(|(vars, filter, body)| Effect::Forall { vars, filter: filter.map(Box::new), body, span: sp() })
    })
}

fn expr() -> impl Strategy<Value = Expr> {
    let leaf = prop_oneof![
        number().prop_map(Expr::Number),
        name().prop_map(|n| Expr::Name(NameTemplate { parts: vec![NamePart::Lit(n.name)], span: sp() })),
    ];
    leaf.prop_recursive(4, 24, 3, |inner| {
        prop_oneof![
            inner.clone().prop_map(|e| Expr::Neg(Box::new(e), sp())),
            (inner.clone(), select(&[BinOp::Add, BinOp::Sub, BinOp::Mul, BinOp::Div][..]), inner.clone())
                .prop_map(|(l, op, r)| Expr::Binary(Box::new(l), op, Box::new(r), sp())),
            prop::collection::vec(inner.clone(), 2..4).prop_map(|items| Expr::Tuple(items, sp())),
            (inner.clone(), 0..3u8).prop_map(|(e, i)| Expr::Field(Box::new(e), num(f64::from(i), true), sp())),
            (inner.clone(), inner.clone()).prop_map(|(e, i)| Expr::Index(Box::new(e), Box::new(i), sp())),
            inner.clone().prop_map(|e| Expr::Call(ident("len"), vec![e], sp())),
            inner.clone().prop_map(|e| Expr::Name(NameTemplate {
                parts: vec![NamePart::Lit("obj".to_string()), NamePart::Expr(e)],
                span: sp()
            })),
            inner.prop_map(|e| Expr::Name(NameTemplate {
                parts: vec![NamePart::Expr(e), NamePart::Lit("_top".to_string())],
                span: sp()
            })),
        ]
    })
}

fn template() -> impl Strategy<Value = NameTemplate> {
    prop_oneof![
        name().prop_map(|n| NameTemplate { parts: vec![NamePart::Lit(n.name)], span: sp() }),
        expr()
            .prop_map(|e| NameTemplate { parts: vec![NamePart::Lit("b".to_string()), NamePart::Expr(e)], span: sp() }),
        expr().prop_map(|e| NameTemplate {
            parts: vec![NamePart::Expr(e), NamePart::Lit("_top".to_string())],
            span: sp()
        }),
    ]
}

fn comps() -> impl Strategy<Value = Vec<Comprehension>> {
    prop::collection::vec(
        (name(), expr(), expr()).prop_map(|(var, lo, hi)| Comprehension { var, lo, hi, span: sp() }),
        0..3,
    )
}

fn shape() -> impl Strategy<Value = Shape> {
    prop_oneof![
        prop::collection::vec(expr(), 3).prop_map(|dims| Shape { kind: ShapeKind::Box, dims, span: sp() }),
        prop::collection::vec(expr(), 2).prop_map(|dims| Shape { kind: ShapeKind::Cylinder, dims, span: sp() }),
        prop::collection::vec(expr(), 1).prop_map(|dims| Shape { kind: ShapeKind::Sphere, dims, span: sp() }),
        prop::collection::vec(expr(), 2).prop_map(|dims| Shape { kind: ShapeKind::Capsule, dims, span: sp() }),
    ]
}

fn placed_shape() -> impl Strategy<Value = PlacedShape> {
    (shape(), prop::option::of(expr()), prop::option::of(expr())).prop_map(|(shape, at, rpy)| PlacedShape {
        shape,
        at,
        rpy,
        span: sp(),
    })
}

fn fact_atom() -> impl Strategy<Value = FactAtom> {
    (any::<bool>(), name(), prop::collection::vec(expr(), 0..3)).prop_map(|(negated, pred, args)| FactAtom {
        negated,
        pred,
        args,
        span: sp(),
    })
}

fn fact() -> impl Strategy<Value = Fact> {
    prop_oneof![
        3 => fact_atom().prop_map(Fact::Atom),
        1 => (typed_vars(), prop::option::of(cond(false)), fact_atom()).prop_map(|(vars, filter, body)| Fact::Forall {
            vars,
            filter: filter.map(Box::new),
            body: Box::new(body),
            span: sp(),
        }),
    ]
}

fn robot_clause() -> impl Strategy<Value = RobotClause> {
    let opt = || prop::option::of(expr());
    prop_oneof![
        (name(), expr(), opt(), prop::option::of(placed_shape())).prop_map(|(kind, at, yaw, link)| RobotClause::Base {
            kind,
            at,
            yaw,
            link,
            span: sp()
        }),
        (
            name(),
            name(),
            name(),
            opt(),
            opt(),
            opt(),
            prop::option::of((expr(), expr())),
            prop::option::of(placed_shape())
        )
            .prop_map(|(name, kind, parent, at, rpy, axis, limits, link)| RobotClause::Joint(Box::new(
                JointDecl { name, kind, parent, at, rpy, axis, limits, link, span: sp() }
            ))),
        (name(), tie(name()), name(), opt(), opt(), prop::option::of(placed_shape())).prop_map(
            |(name, of, link, at, rpy, shape)| RobotClause::Gripper { name, of, link, at, rpy, shape, span: sp() }
        ),
        prop::collection::vec((name(), expr()), 1..3).prop_map(|values| RobotClause::Start(values, sp())),
    ]
}

/// Which object a body or gripper is: none, its own name's, or another's.
fn tie<N: Clone + std::fmt::Debug>(names: impl Strategy<Value = N>) -> impl Strategy<Value = Tie<N>> {
    prop_oneof![Just(Tie::None), Just(Tie::Own), names.prop_map(Tie::Object)]
}

fn problem_item() -> impl Strategy<Value = ProblemItem> {
    let param_value =
        (prop::option::of(name()), expr()).prop_map(|(label, value)| ParamValue { label, value, span: sp() });
    prop_oneof![
        (name(), expr(), expr()).prop_map(|(name, lo, hi)| ProblemItem::Param(ParamDecl {
            name,
            values: ParamValues::Range { lo, hi, span: sp() },
            span: sp()
        })),
        (name(), prop::collection::vec(param_value, 0..6)).prop_map(|(name, values)| ProblemItem::Param(ParamDecl {
            name,
            values: ParamValues::List(values, sp()),
            span: sp()
        })),
        (template(), name(), comps()).prop_map(|(name, ty, comps)| ProblemItem::Object(ObjectDecl {
            name,
            ty,
            comps,
            span: sp()
        })),
        (prop::collection::vec(fact(), 1..3), comps()).prop_map(|(facts, comps)| ProblemItem::Init(FactsDecl {
            facts,
            comps,
            span: sp()
        })),
        (prop::collection::vec(fact(), 1..3), comps()).prop_map(|(facts, comps)| ProblemItem::Goal(FactsDecl {
            facts,
            comps,
            span: sp()
        })),
        (
            (template(), tie(template())),
            shape(),
            expr(),
            // `yaw` and `rpy` exclude each other.
            prop::option::of((any::<bool>(), expr())),
            prop::option::of(expr()),
            prop::option::of(expr()),
            comps()
        )
            .prop_map(|((name, of), shape, at, turn, reference, on, comps)| ProblemItem::Body(Box::new(
                BodyDecl {
                    name,
                    of,
                    shape,
                    at,
                    yaw: turn.clone().filter(|(yaw, _)| *yaw).map(|(_, e)| e),
                    rpy: turn.filter(|(yaw, _)| !*yaw).map(|(_, e)| e),
                    reference,
                    on,
                    comps,
                    span: sp()
                }
            ))),
        (name(), prop::collection::vec(robot_clause(), 0..4))
            .prop_map(|(name, clauses)| ProblemItem::Robot(RobotDecl { name, clauses, span: sp() })),
        (template(), template(), comps()).prop_map(|(name, alias, comps)| ProblemItem::Alias(AliasDecl {
            name,
            alias,
            comps,
            span: sp()
        })),
        prop::collection::vec(name(), 1..3).prop_map(|types| ProblemItem::Abstract(AbstractDecl { types, span: sp() })),
    ]
}

fn domain_item() -> impl Strategy<Value = DomainItem> {
    let motion = prop::collection::vec(
        (name(), prop::collection::vec(term(), 0..3)).prop_map(|(kind, args)| MotionAtom { kind, args, span: sp() }),
        0..3,
    );
    let action = (
        name(),
        typed_vars(),
        prop::option::of(cond(false)),
        prop::collection::vec(effect(), 0..4),
        prop::option::of(number()),
        motion,
        prop::option::of(name()),
    )
        .prop_map(|(name, params, pre, effects, cost, motion, effort)| {
            DomainItem::Action(Box::new(ActionDecl { name, params, pre, effects, cost, motion, effort, span: sp() }))
        });
    let var = (name(), name()).prop_map(|(name, ty)| TypedVar { name, ty, span: sp() });
    let auxiliary =
        (name(), var, cond(false), prop::collection::vec(name(), 0..3), prop::collection::vec(name(), 1..3)).prop_map(
            |(name, var, prepare, using, share)| {
                DomainItem::Auxiliary(Box::new(AuxiliaryDecl { name, var, prepare, using, share, span: sp() }))
            },
        );
    prop_oneof![
        1 => (name(), prop::collection::vec(name(), 0..3)).prop_map(|(name, supertypes)| DomainItem::Type(TypeDecl { name, supertypes, span: sp() })),
        1 => (name(), name()).prop_map(|(name, ty)| DomainItem::Constant(ConstantDecl { name, ty, span: sp() })),
        1 => (name(), prop::collection::vec((name(), name()).prop_map(|(name, ty)| TypedVar { name, ty, span: sp() }), 0..3))
            .prop_map(|(name, params)| DomainItem::Predicate(PredicateDecl { name, params, span: sp() })),
        3 => action,
        1 => auxiliary,
    ]
}

/// Prints `text` as `kind`, parses it back and compares; then formats it and checks the fixed point.
fn round_trip(text: &str, kind: FileKind, expected: &AnyFile) -> Result<(), TestCaseError> {
    let file = SourceFile::new("generated", text);
    let parsed = syntax::parse(&file, kind);
    prop_assert!(parsed.diags.is_empty(), "diagnostics on\n{}\n{}", text, irs::diag::render::plain(&parsed.diags));
    prop_assert_eq!(parsed.ast.as_ref(), Some(expected), "printed as\n{}", text);
    match format_source(&file, kind) {
        Ok(formatted) => prop_assert_eq!(formatted.as_str(), text, "the printer's output is not canonical"),
        Err(err) => return Err(TestCaseError::fail(format!("{err:?}"))),
    }
    Ok(())
}

fn file_with(text: &str) -> Arc<SourceFile> {
    SourceFile::new("generated", text)
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn generated_rule_files_round_trip(mode in decide_mode(), rules in prop::collection::vec(rule(), 1..4)) {
        let file = RuleFile { name: ident("r"), domain: ident("d"), mode, rules, span: sp() };
        let text = print_rules(&file);
        round_trip(&text, FileKind::Rules, &AnyFile::Rules(file))?;
    }

    #[test]
    fn generated_domains_round_trip(items in prop::collection::vec(domain_item(), 1..6)) {
        let file = DomainFile { name: ident("d"), items, span: sp() };
        let text = print_domain(&file);
        round_trip(&text, FileKind::Domain, &AnyFile::Domain(file))?;
    }

    #[test]
    fn generated_problems_round_trip(items in prop::collection::vec(problem_item(), 1..6)) {
        let file = ProblemFile { name: ident("p"), domain: ident("d"), items, span: sp() };
        let text = print_problem(&file);
        round_trip(&text, FileKind::Problem, &AnyFile::Problem(file))?;
    }
}

#[test]
fn deeply_nested_parentheses_give_a_diagnostic() {
    for (kind, header) in [
        (FileKind::Domain, "domain d\naction a()\n  pre "),
        (FileKind::Problem, "problem p for d\nbody b: sphere("),
        (FileKind::Rules, "rules r for d\nrule x: use t when "),
    ] {
        let text = format!("{header}{}", "(".repeat(100_000));
        let file = file_with(&text);
        let parsed = syntax::parse(&file, kind);
        assert!(parsed.diags.iter().any(|d| d.is_error()), "{kind:?}: no diagnostic for deep nesting");
        assert!(matches!(format_source(&file, kind), Err(FmtError::Syntax(_))));
    }
    // A long `not` chain may be rejected or accepted, but must not crash either stage.
    let file = file_with(&format!("rules r for d\nrule x: use t when {}init p(a)\n", "not ".repeat(100_000)));
    let parsed = syntax::parse(&file, FileKind::Rules);
    if parsed.diags.is_empty() {
        assert!(format_source(&file, FileKind::Rules).is_ok() || parsed.ast.is_some());
    }
}
