//! Integration tests: parse.
//!
//! `tests/fixtures/parse/ok/*` must parse without diagnostics (the snapshot is the AST);
//! `tests/fixtures/parse/err/*` start with `# expect: CODE`, which must be among the diagnostics
//! (the snapshot is the rendered diagnostics). The extension selects the language.

use std::path::Path;

use irs::diag::render::plain;
use irs::source::{FileKind, SourceFile};
use irs::syntax::{self, ast::AnyFile, Parsed};

fn parse_path(path: &Path) -> (std::sync::Arc<SourceFile>, Parsed<AnyFile>) {
    let text = std::fs::read_to_string(path).unwrap();
    let name = format!(
        "{}/{}",
        path.parent().unwrap().file_name().unwrap().to_str().unwrap(),
        path.file_name().unwrap().to_str().unwrap()
    );
    let kind = FileKind::from_path(&name).unwrap();
    let file = SourceFile::new(name, text);
    let parsed = syntax::parse(&file, kind);
    (file, parsed)
}

#[test]
fn ok_fixtures() {
    insta::glob!("../fixtures/parse", "ok/*.irs*", |path| {
        let (file, parsed) = parse_path(path);
        assert!(parsed.diags.is_empty(), "{}:\n{}", path.display(), plain(&parsed.diags));
        let ast = parsed.ast.expect("an ok fixture has an AST");
        check_spans(&file.text, &format!("{ast:?}"));
        insta::assert_snapshot!(format!("{ast:#?}"));
    });
}

#[test]
fn err_fixtures() {
    insta::glob!("../fixtures/parse", "err/*.irs*", |path| {
        let (file, parsed) = parse_path(path);
        let first_line = file.text.lines().next().unwrap_or("");
        let code = first_line
            .strip_prefix("# expect: ")
            .unwrap_or_else(|| panic!("{} lacks `# expect: CODE`", path.display()))
            .trim();
        assert!(
            parsed.diags.iter().any(|d| d.code.code == code),
            "{}: expected {code} among:\n{}",
            path.display(),
            plain(&parsed.diags)
        );
        insta::assert_snapshot!(plain(&parsed.diags));
    });
}

/// Every span in the AST's debug dump lies on character boundaries, starts and ends at a token
/// (no surrounding whitespace or comment), and every identifier's span is exactly its name.
fn check_spans(text: &str, dump: &str) {
    const SPAN: &str = "span: Span { start: ";
    for (at, _) in dump.match_indices(SPAN) {
        let rest = &dump[at + SPAN.len()..];
        let (start, rest) = rest.split_once(", end: ").unwrap();
        let end = rest.split_once(' ').unwrap().0;
        let (start, end): (usize, usize) = (start.parse().unwrap(), end.parse().unwrap());
        let slice = text.get(start..end).unwrap_or_else(|| panic!("span {start}..{end} not on char boundaries"));
        assert!(!slice.is_empty(), "empty span at {start}");
        assert_eq!(slice.trim(), slice, "span {start}..{end} has surrounding whitespace");
        assert!(
            !slice.lines().last().unwrap().contains('#') || slice.contains('"'),
            "span {start}..{end} ends in a comment: {slice:?}"
        );
        let before = &dump[..at];
        if let Some(name_at) = before.rfind("Ident { name: \"") {
            let name = before[name_at + 15..].split('"').next().unwrap();
            if before[name_at..].len() == 15 + name.len() + 3 {
                assert_eq!(slice, name, "identifier span");
            }
        }
    }
}

/// `n` rules in the style `irsc learn` emits, about 150 bytes each.
fn many_rules(n: usize) -> String {
    let mut text = String::from("rules generated for serving\n\n");
    for i in 0..n {
        text.push_str(&format!(
            "rule r{i}: use tray\n  when goal on(dining_table, _) and count(o: item where init on(kitchen_counter, o)) >= {}\n  confidence 0.9{}\n  support {i}\n\n",
            i % 7,
            i % 10
        ));
    }
    text
}

#[test]
fn ten_thousand_rules() {
    let text = many_rules(10_000);
    assert!(text.len() > 1_400_000, "{} bytes", text.len());
    let file = SourceFile::new("many.irs", text);
    // The best of three (release) runs is printed rather than asserted, so that a loaded test machine cannot
    // fail the suite; `cargo test --release --test it ten_thousand -- --nocapture` shows it.
    let mut best = std::time::Duration::MAX;
    let mut parsed = None;
    let runs = if cfg!(debug_assertions) { 1 } else { 3 };
    for _ in 0..runs {
        let started = std::time::Instant::now();
        parsed = Some(syntax::parse_rules(&file));
        best = best.min(started.elapsed());
    }
    let parsed = parsed.unwrap();
    println!("parsed {} bytes, 10000 rules in {best:?}", file.text.len());
    assert!(parsed.diags.is_empty());
    assert_eq!(parsed.ast.unwrap().rules.len(), 10_000);
}

#[test]
fn ten_megabyte_file_with_errors() {
    // 1,000 good rules among 6,000 rules with a lexical error and a long comment each: every
    // broken rule is one diagnostic, the good ones are kept. (Mostly broken, so that the test
    // stays fast in debug builds; the parser's speed on good rules is measured above.)
    let padding = format!("  # {}\n", "padding ".repeat(200));
    let mut text = String::from("rules huge for serving\n\n");
    for i in 0..7_000 {
        if i % 7 == 0 {
            text.push_str(&format!(
                "rule good{i}: use tray\n  when init on(a, b) and goal on(b, _)\n  confidence 0.5\n\n"
            ));
        } else {
            text.push_str(&format!("rule bad{i}: use tray\n  when init on(a, 1.2.3)\n{padding}\n"));
        }
    }
    assert!(text.len() > 10_000_000, "{} bytes", text.len());
    let file = SourceFile::new("huge.irs", text);
    let parsed = syntax::parse_rules(&file);
    assert_eq!(parsed.diags.len(), 6_000);
    assert!(parsed.diags.iter().all(|d| d.code.code == "E0005"));
    // Large files are parsed on several threads; the output must still be in file order.
    assert!(parsed.diags.windows(2).all(|w| w[0].primary.span.start < w[1].primary.span.start));
    let rules = parsed.ast.unwrap().rules;
    assert_eq!(rules.len(), 1_000);
    assert!(rules.windows(2).all(|w| w[0].span.start < w[1].span.start));
    assert_eq!(rules[999].name.name, "good6993");
}

#[test]
fn one_very_long_line() {
    // A single item on one 300 kB line: nothing in the parser may be quadratic in line length.
    let condition = vec!["init on(a, b)"; 20_000].join(" and ");
    let text = format!("rules long for serving\nrule r: use tray when {condition} confidence 1\n");
    let file = SourceFile::new("long.irs", text);
    let parsed = syntax::parse_rules(&file);
    assert!(parsed.diags.is_empty(), "{}", plain(&parsed.diags));
    let rules = parsed.ast.unwrap().rules;
    match &rules[0].when {
        irs::syntax::ast::Cond::And(parts, _) => assert_eq!(parts.len(), 20_000),
        other => panic!("expected one conjunction, got {other:?}"),
    }
}
