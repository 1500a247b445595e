//! Unit tests of the parser through one `check` helper per kind of input.
//!
//! ASTs are shown as compact s-expressions (spans are checked separately, by slicing the source).

use std::fmt::Write as _;
use std::sync::Arc;

use super::ast::*;
use super::*;
use crate::source::SourceFile;

fn term(t: &Term) -> String {
    match t {
        Term::Name(name) => name.name.clone(),
        Term::Wildcard(_) => "_".to_string(),
    }
}

fn terms(ts: &[Term]) -> String {
    ts.iter().map(term).collect::<Vec<_>>().join(" ")
}

fn atom(a: &Atom) -> String {
    let q = match a.qualifier {
        Some(Qualifier::Init) => "init ",
        Some(Qualifier::Goal) => "goal ",
        None => "",
    };
    format!("{q}{}({})", a.pred.name, terms(&a.args))
}

fn vars(vs: &[TypedVar]) -> String {
    vs.iter().map(|v| format!("{}:{}", v.name.name, v.ty.name)).collect::<Vec<_>>().join(" ")
}

fn filter(f: &Option<Box<Cond>>) -> String {
    f.as_ref().map_or(String::new(), |c| format!(" where {}", cond(c)))
}

fn num(n: &Number) -> String {
    if n.int {
        format!("{}", n.value)
    } else {
        format!("{:?}", n.value)
    }
}

fn num_expr(e: &NumExpr) -> String {
    match e {
        NumExpr::Number(n) => num(n),
        NumExpr::Count { vars: vs, filter: f, .. } => format!("(count {}{})", vars(vs), filter(f)),
        NumExpr::Distance { from, to, .. } => format!("(distance {} {})", term(from), term(to)),
        NumExpr::Misplaced(_) => "misplaced".to_string(),
    }
}

fn cond(c: &Cond) -> String {
    match c {
        Cond::True(_) => "true".to_string(),
        Cond::Atom(a) => atom(a),
        Cond::Equal { left, right, negated, .. } => {
            format!("({} {} {})", if *negated { "!=" } else { "=" }, term(left), term(right))
        }
        Cond::Compare { left, op, right, .. } => format!("({op:?} {} {})", num_expr(left), num_expr(right)),
        Cond::Not(inner, _) => format!("(not {})", cond(inner)),
        Cond::And(items, _) => format!("(and {})", items.iter().map(cond).collect::<Vec<_>>().join(" ")),
        Cond::Or(items, _) => format!("(or {})", items.iter().map(cond).collect::<Vec<_>>().join(" ")),
        Cond::Quant { quant, vars: vs, filter: f, body, .. } => {
            format!("({quant:?} {}{}: {})", vars(vs), filter(f), cond(body))
        }
    }
}

fn expr(e: &Expr) -> String {
    match e {
        Expr::Number(n) => num(n),
        Expr::Name(t) => template(t),
        Expr::Tuple(items, _) => format!("(tuple {})", items.iter().map(expr).collect::<Vec<_>>().join(" ")),
        Expr::Field(inner, n, _) => format!("(. {} {})", expr(inner), num(n)),
        Expr::Index(inner, i, _) => format!("([] {} {})", expr(inner), expr(i)),
        Expr::Call(f, args, _) => format!("(call {} {})", f.name, args.iter().map(expr).collect::<Vec<_>>().join(" ")),
        Expr::Neg(inner, _) => format!("(neg {})", expr(inner)),
        Expr::Binary(l, op, r, _) => format!("({op:?} {} {})", expr(l), expr(r)),
    }
}

fn template(t: &NameTemplate) -> String {
    t.parts
        .iter()
        .map(|p| match p {
            NamePart::Lit(s) => s.clone(),
            NamePart::Expr(e) => format!("{{{}}}", expr(e)),
        })
        .collect()
}

fn file(text: &str) -> Arc<SourceFile> {
    SourceFile::new("test", text)
}

/// Parses `src` as an action precondition and compares the condition's s-expression.
#[track_caller]
fn check_cond(src: &str, expect: &str) {
    let text = format!("domain d\naction a()\n  pre {src}\n");
    let parsed = parse_domain(&file(&text));
    assert!(parsed.diags.is_empty(), "{}", crate::diag::render::plain(&parsed.diags));
    let domain = parsed.ast.expect("header parsed");
    match domain.items.first() {
        Some(DomainItem::Action(action)) if action.pre.is_some() => {
            let Some(pre) = &action.pre else { unreachable!() };
            assert_eq!(cond(pre), expect)
        }
        other => panic!("expected an action, got {other:?}"),
    }
}

/// Parses `src` as a body position and compares the expression's s-expression.
#[track_caller]
fn check_expr(src: &str, expect: &str) {
    let text = format!("problem p for d\nbody b: sphere(1) at {src}\n");
    let parsed = parse_problem(&file(&text));
    assert!(parsed.diags.is_empty(), "{}", crate::diag::render::plain(&parsed.diags));
    match parsed.ast.expect("header parsed").items.first() {
        Some(ProblemItem::Body(body)) => assert_eq!(expr(&body.at), expect),
        other => panic!("expected a body, got {other:?}"),
    }
}

/// Parses `src` as a file of `kind` and compares the diagnostics as `CODE `snippet` message`.
#[track_caller]
fn check_err(kind: FileKind, src: &str, expect: &[&str]) {
    let source = file(src);
    let parsed = parse(&source, kind);
    let got: Vec<String> = parsed
        .diags
        .iter()
        .map(|d| format!("{} `{}` {}", d.code.code, source.slice(d.primary.span), d.message))
        .collect();
    assert_eq!(got, expect);
}

#[test]
fn condition_precedence() {
    check_cond("a() or b() and c()", "(or a() (and b() c()))");
    check_cond("not a() and b()", "(and (not a()) b())");
    check_cond("not (a() and b())", "(not (and a() b()))");
    check_cond("a() and b() and c()", "(and a() b() c())");
    check_cond("(a() and b()) and (c() and d())", "(and a() b() c() d())");
    check_cond("(a() or b()) and c()", "(and (or a() b()) c())");
    check_cond("a() or (b() or c())", "(or a() b() c())");
    check_cond("((a()))", "a()");
    check_cond("true", "true");
}

#[test]
fn quantifier_body_is_one_unary() {
    check_cond("forall x: t: a(x) and b(x)", "(and (Forall x:t: a(x)) b(x))");
    check_cond("forall x: t: (a(x) and b(x))", "(Forall x:t: (and a(x) b(x)))");
    check_cond(
        "exists x: t, y: u where a(x) or b(y): not c(x, y)",
        "(Exists x:t y:u where (or a(x) b(y)): (not c(x y)))",
    );
    check_cond("forall x: t: forall y: t: a(x, y)", "(Forall x:t: (Forall y:t: a(x y)))");
}

#[test]
fn atoms_terms_and_comparisons() {
    check_cond("init on(_, x) and goal on(x, _)", "(and init on(_ x) goal on(x _))");
    check_cond("x != y and x = _", "(and (!= x y) (= x _))");
    check_cond("count(o: item where init on(t, o)) >= 2", "(Ge (count o:item where init on(t o)) 2)");
    check_cond("distance(a, b) < 1.5 or misplaced != 0", "(or (Lt (distance a b) 1.5) (Ne misplaced 0))");
    check_cond("2 <= count(o: item, s: surface)", "(Le 2 (count o:item s:surface))");
    check_cond("rest-on(a, b)", "rest-on(a b)");
    check_cond("pressed(x) and notable(y) and order(z)", "(and pressed(x) notable(y) order(z))");
}

#[test]
fn expression_precedence() {
    check_expr("1 + 2 * 3 - 4", "(Sub (Add 1 (Mul 2 3)) 4)");
    check_expr("-1", "-1");
    check_expr("- 1", "(neg 1)");
    check_expr("-x.0", "(neg (. x 0))");
    check_expr("(1, -.5, 2e3)", "(tuple 1 -0.5 2000.0)");
    check_expr("t.0.1", "(. (. t 0) 1)");
    check_expr("xs[i + 1][0]", "([] ([] xs (Add i 1)) 0)");
    check_expr("len(xs) - 1", "(Sub (call len xs) 1)");
    check_expr("n - -1", "(Sub n -1)");
    check_expr("obj{i}_top{j + 1}", "obj{i}_top{(Add j 1)}");
    check_expr("{goal_at.0}", "{(. goal_at 0)}");
    check_expr("{goal.0}_{init}", "{(. goal 0)}_{init}");
    check_expr("(((1)))", "1");
}

#[test]
fn numbers_record_how_they_were_written() {
    check_expr("(5, 5.0, 1e2, .5)", "(tuple 5 5.0 100.0 0.5)");
}

#[test]
fn spans_cover_the_source_text() {
    let text = "domain d\naction pick(g: gripper)\n  pre on(g, _) and not busy(g)\n  cost 2\n";
    let source = file(text);
    let parsed = parse_domain(&source);
    let domain = parsed.ast.expect("parsed");
    assert_eq!(source.slice(domain.name.span), "d");
    let Some(DomainItem::Action(action)) = domain.items.first() else { panic!("no action") };
    assert_eq!(source.slice(action.span), "action pick(g: gripper)\n  pre on(g, _) and not busy(g)\n  cost 2");
    assert_eq!(source.slice(action.params.first().map(|p| p.span).unwrap_or_default()), "g: gripper");
    let Some(pre) = &action.pre else { panic!("no pre") };
    assert_eq!(source.slice(pre.span()), "on(g, _) and not busy(g)");
    let Cond::And(parts, _) = pre else { panic!("not an and") };
    let spans: Vec<&str> = parts.iter().map(|p| source.slice(p.span())).collect();
    assert_eq!(spans, ["on(g, _)", "not busy(g)"]);
    assert_eq!(source.slice(action.cost.as_ref().map(|c| c.span).unwrap_or_default()), "2");
}

#[test]
fn recovery_keeps_good_items() {
    let text = "domain d\ntype a\ntype b:\npredicate p(x: a)\naction q(\ntype c\n";
    let parsed = parse_domain(&file(text));
    assert_eq!(parsed.diags.len(), 2);
    let names: Vec<String> = parsed
        .ast
        .expect("parsed")
        .items
        .iter()
        .map(|item| match item {
            DomainItem::Type(t) => t.name.name.clone(),
            DomainItem::Predicate(p) => p.name.name.clone(),
            other => format!("{other:?}"),
        })
        .collect();
    assert_eq!(names, ["a", "p", "c"]);
}

#[test]
fn errors_point_at_the_offending_token() {
    check_err(FileKind::Domain, "domain d\npredicate p(x: t y: t)\n", &["E0001 `y` expected `)` or `,`, found `y`"]);
    check_err(FileKind::Domain, "domain d\ntype for\n", &["E0001 `for` expected identifier, found `for`"]);
    check_err(
        FileKind::Rules,
        "rules r for d\nrule x: use t\n  when init a(b) and\n  support 3\n",
        &["E0001 `support` expected condition, found `support`"],
    );
    check_err(FileKind::Problem, "problem p for d\nobject o{i: t\n", &["E0001 `:` expected `}`, found `:`"]);
    check_err(FileKind::Domain, "", &["E0002 `` expected `domain NAME`, found end of file"]);
    check_err(FileKind::Rules, "rules r\n", &["E0002 `` invalid header: unexpected end of file, expected `for`"]);
    check_err(FileKind::Domain, "domain d x\ntype t\n", &["E0003 `x` unexpected `x` before the first item"]);
    check_err(FileKind::Problem, "problem p for d\nparam n in 0..n-1\n", &["E0006 `n-1` `n-1` is not a subtraction"]);
    check_err(
        FileKind::Problem,
        "problem p for d\nbody b: sphere(2x) at (0, 0, 0)\n",
        &["E0005 `2x` invalid number `2x`"],
    );
    check_err(
        FileKind::Problem,
        "problem p for d\nrule r: use t when true\n",
        &["E0008 `rule` `rule` item in a problem file"],
    );
}

#[test]
fn hostile_input_never_panics() {
    let deep = format!("domain d\naction a()\n  pre {}a(){}\n", "(".repeat(100_000), ")".repeat(100_000));
    let parsed = parse_domain(&file(&deep));
    assert_eq!(parsed.diags.iter().map(|d| d.code.code).collect::<Vec<_>>(), ["E0007"]);
    let nots = format!("domain d\naction a()\n  pre {}a()\n", "not ".repeat(100_000));
    assert_eq!(parse_domain(&file(&nots)).diags.len(), 1);
    let quants = format!("domain d\naction a()\n  pre {}a()\n", "forall x: t where a() and b(): ".repeat(50_000));
    assert_eq!(parse_domain(&file(&quants)).diags.len(), 1);
    let negs = format!("problem p for d\nbody b: sphere({}1) at (0, 0, 0)\n", "- ".repeat(100_000));
    assert_eq!(parse_problem(&file(&negs)).diags.len(), 1);
    let braces = format!("problem p for d\nobject {}x{}: t\n", "{".repeat(100_000), "}".repeat(100_000));
    assert_eq!(parse_problem(&file(&braces)).diags.len(), 1);
    let effects = format!("domain d\naction a()\n  eff {}a()\n", "forall x: t: ".repeat(100_000));
    assert_eq!(parse_domain(&file(&effects)).diags.len(), 1);
    // Operator and postfix chains are iterative in the grammar but build left-nested trees,
    // which every later recursive walk (and `Drop`) would descend.
    for chain in [" + 1".repeat(100_000), ".0".repeat(100_000), "[0]".repeat(100_000), " * 2 - 1".repeat(50_000)] {
        let text = format!("problem p for d\nbody b: sphere(x{chain}) at (0, 0, 0)\n");
        let codes: Vec<_> = parse_problem(&file(&text)).diags.iter().map(|d| d.code.code).collect();
        assert_eq!(codes, ["E0007"]);
    }
    let fine = format!("problem p for d\nbody b: sphere(x{}) at (0, 0, 0)\n", " + 1".repeat(lex::MAX_NESTING - 1));
    assert!(parse_problem(&file(&fine)).diags.is_empty());
}

#[test]
fn failures_deep_inside_nesting_do_not_backtrack_exponentially() {
    // Each shape nests just below the bound and fails at the innermost point; with exponential
    // backtracking any of them would run for years.
    let depth = lex::MAX_NESTING / 2 - 1;
    let shapes = [
        (FileKind::Domain, format!("domain d\naction a()\n  pre {}a() and{}\n", "(".repeat(depth), ")".repeat(depth))),
        (
            FileKind::Rules,
            format!(
                "rules r for d\nrule x: use t\n  when {}init a(b) and{}\n",
                "count(o: t where ".repeat(depth),
                ") >= 1".repeat(depth)
            ),
        ),
        (
            FileKind::Rules,
            format!(
                "rules r for d\nrule x: use t\n  when {}init a(b) or{}\n",
                "not (".repeat(depth / 2),
                ")".repeat(depth / 2)
            ),
        ),
        (
            FileKind::Problem,
            format!(
                "problem p for d\nbody b: sphere({}1 +{}) at (0, 0, 0)\n",
                "f((".repeat(depth / 2),
                "))".repeat(depth / 2)
            ),
        ),
        (FileKind::Problem, format!("problem p for d\nobject {}x +{}: t\n", "a{".repeat(depth), "}".repeat(depth))),
    ];
    for (kind, text) in shapes {
        let parsed = parse(&file(&text), kind);
        assert_eq!(parsed.diags.len(), 1, "{text}");
    }
}

#[test]
fn diagnostics_of_random_input_stay_inside_the_file() {
    for seed in 1..100u64 {
        let bytes = pseudo_random_bytes(seed * 7919, 200);
        let mut text = String::from_utf8_lossy(&bytes).into_owned();
        text.insert_str(0, "domain d\ntype ");
        let source = file(&text);
        for diag in parse(&source, FileKind::Domain).diags {
            let span = diag.primary.span;
            assert!(span.end <= text.len() && text.is_char_boundary(span.start) && text.is_char_boundary(span.end));
        }
    }
}

#[test]
fn nesting_within_the_bound_parses() {
    let depth = lex::MAX_NESTING - 1;
    let text = format!("domain d\naction a()\n  pre {}a(){}\n", "(".repeat(depth), ")".repeat(depth));
    assert!(parse_domain(&file(&text)).diags.is_empty());
    let text = format!("domain d\naction a()\n  pre {}a()\n", "not ".repeat(depth));
    assert!(parse_domain(&file(&text)).diags.is_empty());
}

/// A small deterministic generator (xorshift), so the test needs no dependency and cannot flake.
fn pseudo_random_bytes(seed: u64, len: usize) -> Vec<u8> {
    let mut state = seed.max(1);
    (0..len)
        .map(|_| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state & 0xff) as u8
        })
        .collect()
}

#[test]
fn random_bytes_and_truncations_never_panic() {
    for seed in 1..200u64 {
        let bytes = pseudo_random_bytes(seed, 300);
        let text = String::from_utf8_lossy(&bytes).into_owned();
        for kind in [FileKind::Domain, FileKind::Problem, FileKind::Rules] {
            let _ = parse(&file(&text), kind);
        }
    }
    // Every prefix of a valid file of each language, and the same text with tokens shuffled in.
    let samples = [
        (FileKind::Domain, include_str!("../../tests/fixtures/parse/ok/effects.irsd")),
        (FileKind::Problem, include_str!("../../tests/fixtures/parse/ok/robot.irsp")),
        (FileKind::Rules, include_str!("../../tests/fixtures/parse/ok/rules_all.irs")),
    ];
    for (kind, text) in samples {
        for end in (0..text.len()).filter(|i| text.is_char_boundary(*i)) {
            let parsed = parse(&file(&text[..end]), kind);
            for diag in &parsed.diags {
                assert!(diag.primary.span.end <= end, "span out of range");
            }
        }
        let mut line = String::new();
        for (i, b) in pseudo_random_bytes(7, text.len()).into_iter().enumerate() {
            let c = text.as_bytes()[i];
            let _ = write!(line, "{}", if b % 17 == 0 { ' ' } else { c as char });
        }
        let _ = parse(&file(&line), kind);
    }
}

#[test]
fn empty_and_comment_only_files() {
    for text in ["", "\n\n", "# only a comment", "# one\n   # two\n"] {
        for kind in [FileKind::Domain, FileKind::Problem, FileKind::Rules] {
            let parsed = parse(&file(text), kind);
            assert!(parsed.ast.is_none());
            assert_eq!(parsed.diags.iter().map(|d| d.code.code).collect::<Vec<_>>(), ["E0002"]);
        }
    }
}

#[test]
fn every_code_is_documented() {
    for code in codes::ALL {
        assert!(code.code.starts_with("E00"), "{}", code.code);
        for field in [code.name, code.summary, code.why, code.example, code.fix] {
            assert!(!field.is_empty(), "{} has an empty doc field", code.code);
        }
    }
}

#[test]
fn alias_items_parse_with_templates_and_comprehensions() {
    let text = "problem p for d\nalias kitchen_counter as table_south\nalias glass{i} as obj{i} for i in 0..n - 1\n\
                alias as as alias\n";
    let source = file(text);
    let parsed = parse_problem(&source);
    assert!(parsed.diags.is_empty(), "{}", crate::diag::render::plain(&parsed.diags));
    let items = parsed.ast.expect("parsed").items;
    let got: Vec<String> = items
        .iter()
        .map(|item| match item {
            ProblemItem::Alias(decl) => {
                let comps: Vec<String> =
                    decl.comps.iter().map(|c| format!(" {} {} {}", c.var.name, expr(&c.lo), expr(&c.hi))).collect();
                format!("{} -> {}{}", template(&decl.name), template(&decl.alias), comps.concat())
            }
            other => format!("{other:?}"),
        })
        .collect();
    // `alias` and `as` are contextual keywords: both still work as names.
    assert_eq!(got, ["kitchen_counter -> table_south", "glass{i} -> obj{i} i 0 (Sub n 1)", "as -> alias"]);
    let Some(ProblemItem::Alias(decl)) = items.get(1) else { panic!("no alias") };
    assert_eq!(source.slice(decl.span), "alias glass{i} as obj{i} for i in 0..n - 1");
    assert_eq!(source.slice(decl.name.span), "glass{i}");
    assert_eq!(source.slice(decl.alias.span), "obj{i}");
}

#[test]
fn broken_alias_items_are_reported_and_skipped() {
    check_err(
        FileKind::Problem,
        "problem p for d\nalias a table_south\nobject o: t\n",
        &["E0001 `table_south` expected `as`, found `table_south`"],
    );
    check_err(FileKind::Problem, "problem p for d\nalias a as\n", &["E0001 `` unexpected end of file, expected name"]);
}

#[test]
fn ties_and_abstract_items_parse_with_of_usable_as_a_name() {
    let text = [
        "problem p for d",
        "abstract room, human",
        "body of obj{i}: box(1, 1, 1) at (0, 0, 0) for i in 0..2",
        "body top of counter: box(1, 1, 1) at (0, 0, 0)",
        "body wall: box(1, 1, 1) at (0, 0, 0)",
        "body of: sphere(1) at (0, 0, 0)",
        "body of of: sphere(1) at (0, 0, 0)",
        "robot r",
        "  base fixed at (0, 0, 0)",
        "  gripper of hand on base",
        "  gripper tip of arm on base",
        "  gripper pad on base",
        "  gripper of on base",
        "",
    ]
    .join("\n");
    let text = text.as_str();
    let source = file(text);
    let parsed = parse_problem(&source);
    assert!(parsed.diags.is_empty(), "{}", crate::diag::render::plain(&parsed.diags));
    let tie = |name: String, of: &Tie<String>| match of {
        Tie::None => name,
        Tie::Own => format!("of {name}"),
        Tie::Object(object) => format!("{name} of {object}"),
    };
    let mut got = Vec::new();
    for item in parsed.ast.expect("parsed").items {
        match item {
            ProblemItem::Abstract(decl) => got
                .push(format!("abstract {}", decl.types.iter().map(|t| t.name.as_str()).collect::<Vec<_>>().join(" "))),
            ProblemItem::Body(decl) => {
                let of = match &decl.of {
                    Tie::None => Tie::None,
                    Tie::Own => Tie::Own,
                    Tie::Object(object) => Tie::Object(template(object)),
                };
                got.push(format!("body {}", tie(template(&decl.name), &of)));
            }
            ProblemItem::Robot(decl) => {
                for clause in &decl.clauses {
                    if let RobotClause::Gripper { name, of, link, .. } = clause {
                        let of = match of {
                            Tie::None => Tie::None,
                            Tie::Own => Tie::Own,
                            Tie::Object(object) => Tie::Object(object.name.clone()),
                        };
                        got.push(format!("gripper {} on {}", tie(name.name.clone(), &of), link.name));
                    }
                }
            }
            other => got.push(format!("{other:?}")),
        }
    }
    assert_eq!(
        got,
        [
            "abstract room human",
            "body of obj{i}",
            "body top of counter",
            "body wall",
            "body of",
            "body of of",
            "gripper of hand on base",
            "gripper tip of arm on base",
            "gripper pad on base",
            "gripper of on base",
        ]
    );
}
