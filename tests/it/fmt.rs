//! Integration tests: the formatter (snapshots, idempotence, round trips, comment preservation).

#![allow(clippy::panic, reason = "a test reports failure by panicking")]

use std::path::{Path, PathBuf};
use std::sync::Arc;

use irs::fmt::{format_source, FmtError};
use irs::source::{FileKind, SourceFile};
use irs::syntax;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// Reads a fixture as the formatter sees it, with its path relative to the crate root.
fn load(path: &Path) -> (Arc<SourceFile>, FileKind) {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    let shown = path.strip_prefix(root()).unwrap_or(path).display().to_string();
    let kind = FileKind::from_path(&shown).unwrap_or_else(|| panic!("{shown}: not an irs file"));
    (SourceFile::new(shown, text), kind)
}

fn format_ok(file: &Arc<SourceFile>, kind: FileKind) -> String {
    match format_source(file, kind) {
        Ok(text) => text,
        Err(FmtError::Syntax(diags)) => {
            panic!("{}: unexpected syntax errors:\n{}", file.path, irs::diag::render::plain(&diags))
        }
        Err(FmtError::Unsound { formatted, detail }) => {
            panic!("{}: unsound formatting: {detail}\n---\n{formatted}", file.path)
        }
    }
}

/// Every `.irsd`, `.irsp` and `.irs` file under `dir` (recursively), sorted; none if it is missing.
fn irs_files(dir: &Path) -> Vec<PathBuf> {
    let mut found = Vec::new();
    let mut pending = vec![dir.to_path_buf()];
    while let Some(current) = pending.pop() {
        let Ok(entries) = std::fs::read_dir(&current) else { continue };
        for entry in entries.flatten() {
            let path = entry.path();
            if path.is_dir() {
                pending.push(path);
            } else if FileKind::from_path(&path.to_string_lossy()).is_some() {
                found.push(path);
            }
        }
    }
    found.sort();
    found
}

fn reformat(text: &str, path: &str, kind: FileKind) -> String {
    format_ok(&SourceFile::new(path, text), kind)
}

#[test]
fn ok_fixtures() {
    insta::glob!("../fixtures/fmt/ok", "*.irs*", |path| {
        let (file, kind) = load(path);
        let formatted = format_ok(&file, kind);
        assert_eq!(reformat(&formatted, &file.path, kind), formatted, "{}: not idempotent", file.path);
        insta::assert_snapshot!(formatted);
    });
}

#[test]
fn err_fixtures() {
    insta::glob!("../fixtures/fmt/err", "*.irs*", |path| {
        let (file, kind) = load(path);
        let first = file.text.lines().next().unwrap_or("");
        let code = first
            .strip_prefix("# expect: ")
            .unwrap_or_else(|| panic!("{}: first line must be `# expect: CODE`", file.path))
            .trim()
            .to_string();
        match format_source(&file, kind) {
            Err(FmtError::Syntax(diags)) => {
                assert!(
                    diags.iter().any(|d| d.code.code == code),
                    "{}: expected {code}, got {:?}",
                    file.path,
                    diags.iter().map(|d| d.code.code).collect::<Vec<_>>()
                );
                insta::assert_snapshot!(irs::diag::render::plain(&diags));
            }
            Err(FmtError::Unsound { detail, .. }) => {
                panic!("{}: unsound instead of a syntax error: {detail}", file.path)
            }
            Ok(text) => panic!("{}: formatted although it has a syntax error:\n{text}", file.path),
        }
    });
}

/// Formats every clean file the repository has and checks parse → fmt → parse gives the same AST
/// and that the output is a fixed point. Returns how many files were checked.
fn round_trip_dir(dir: &str) -> usize {
    let files = irs_files(&root().join(dir));
    for path in &files {
        let (file, kind) = load(path);
        let before = syntax::parse(&file, kind);
        assert!(before.diags.is_empty(), "{}: fixture has diagnostics", file.path);
        let formatted = format_ok(&file, kind);
        let after = syntax::parse(&SourceFile::new(file.path.clone(), formatted.as_str()), kind);
        assert!(after.diags.is_empty(), "{}: formatted text has diagnostics", file.path);
        assert!(before.ast.is_some(), "{}: no AST", file.path);
        assert_eq!(before.ast, after.ast, "{}: the AST changed", file.path);
        assert_eq!(reformat(&formatted, &file.path, kind), formatted, "{}: not idempotent", file.path);
    }
    files.len()
}

#[test]
fn round_trip_fixtures() {
    assert!(round_trip_dir("tests/fixtures/fmt/ok") > 0, "no formatter fixtures found");
    assert!(round_trip_dir("tests/fixtures/parse/ok") == irs_files(&root().join("tests/fixtures/parse/ok")).len());
}

#[test]
fn round_trip_bundled_domains_and_rules() {
    for dir in ["domains", "rules"] {
        let present = irs_files(&root().join(dir)).len();
        assert!(present > 0, "{dir}: no bundled files found");
        assert_eq!(round_trip_dir(dir), present, "{dir}: not every file was checked");
    }
}

/// The bundled files are the canonical examples: they must already be in the formatter's style
/// (what `irsc fmt --check domains rules` enforces from the command line).
#[test]
fn bundled_domains_and_rules_are_fmt_clean() {
    for dir in ["domains", "rules"] {
        for path in irs_files(&root().join(dir)) {
            let (file, kind) = load(&path);
            let formatted = format_ok(&file, kind);
            assert!(formatted == *file.text, "{}: not formatted; run `irsc fmt --write {dir}`", file.path);
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Unit-style checks through one helper: input, expected output.
// ---------------------------------------------------------------------------------------------

fn check(kind: FileKind, input: &str, expect: &str) {
    let path = match kind {
        FileKind::Domain => "test.irsd",
        FileKind::Problem => "test.irsp",
        FileKind::Rules => "test.irs",
    };
    let formatted = reformat(input, path, kind);
    assert_eq!(formatted, expect, "formatted:\n{formatted}");
    assert_eq!(reformat(&formatted, path, kind), formatted, "not idempotent");
}

#[test]
fn header_only_file() {
    check(FileKind::Domain, "domain   d", "domain d\n");
    check(FileKind::Rules, "rules r for d # c\n", "rules r for d  # c\n");
}

#[test]
fn blank_lines_collapse_and_groups_stay() {
    check(
        FileKind::Domain,
        "domain d\ntype a\ntype b\n\n\n\ntype c\npredicate p()\npredicate q()\n",
        "domain d\n\ntype a\ntype b\n\ntype c\n\npredicate p()\npredicate q()\n",
    );
}

#[test]
fn multi_line_items_are_separated() {
    check(
        FileKind::Domain,
        "domain d\ntype t\naction a(x: t) pre p(x) eff q(x)\naction b(x: t)\n  eff not q(x)\n",
        "domain d\n\ntype t\n\naction a(x: t)\n  pre p(x)\n  eff q(x)\n\naction b(x: t)\n  eff not q(x)\n",
    );
}

#[test]
fn comment_before_item_keeps_its_group() {
    check(
        FileKind::Problem,
        "problem p for d\nobject a: t\n# b is special\nobject b: t\n",
        "problem p for d\n\nobject a: t\n# b is special\nobject b: t\n",
    );
}

#[test]
fn several_trailing_comments_on_one_line() {
    // Both comments end up on the same printed line; only one can trail it.
    check(FileKind::Domain, "domain d\ntype a: b,  # one\n  c  # two\n", "domain d\n\n# one\ntype a: b, c  # two\n");
}

#[test]
fn hash_in_string_is_not_a_comment() {
    check(
        FileKind::Rules,
        "rules r for d\nrule x: use t when init p(a)\n  source hand dataset \"#1\"\n",
        "rules r for d\n\nrule x: use t\n  when init p(a)\n  source hand dataset \"#1\"\n",
    );
}

#[test]
fn syntax_errors_are_reported_not_formatted() {
    let file = SourceFile::new("bad.irsd", "domain d\ntype\n");
    match format_source(&file, FileKind::Domain) {
        Err(FmtError::Syntax(diags)) => assert!(!diags.is_empty()),
        other => panic!("expected a syntax error, got {other:?}"),
    }
}

#[test]
fn deeply_nested_input_is_an_error_not_a_crash() {
    let text = format!("rules r for d\nrule x: use t when {}init p(a){}\n", "(".repeat(100_000), ")".repeat(100_000));
    let file = SourceFile::new("deep.irs", text);
    assert!(matches!(format_source(&file, FileKind::Rules), Err(FmtError::Syntax(_))));
}

#[test]
fn generated_rules_print_canonically() {
    let file = SourceFile::new("gen.irs", "rules g for d\nrule a: use t when   init p(x)  confidence 0.5\n");
    let parsed = syntax::parse_rules(&file);
    let ast = parsed.ast.unwrap_or_else(|| panic!("no AST: {:?}", parsed.diags));
    assert_eq!(irs::fmt::print_rules(&ast), "rules g for d\n\nrule a: use t\n  when init p(x)\n  confidence 0.5\n");
}

/// The `irs` code blocks of a markdown file.
fn irs_blocks(markdown: &str) -> Vec<String> {
    let mut blocks = Vec::new();
    let mut current: Option<String> = None;
    for line in markdown.lines() {
        match current.as_mut() {
            None if line.trim() == "```irs" => current = Some(String::new()),
            None => {}
            Some(_) if line.trim() == "```" => blocks.extend(current.take()),
            Some(block) => {
                block.push_str(line);
                block.push('\n');
            }
        }
    }
    blocks
}

/// The kind of a complete example from its header keyword.
fn kind_of(text: &str) -> Option<FileKind> {
    let first = text.lines().map(str::trim).find(|l| !l.is_empty() && !l.starts_with('#'))?;
    match first.split_whitespace().next()? {
        "domain" => Some(FileKind::Domain),
        "problem" => Some(FileKind::Problem),
        "rules" => Some(FileKind::Rules),
        _ => None,
    }
}

#[test]
fn formatting_reference_examples_are_canonical() {
    let path = root().join("docs/reference/formatting.md");
    let markdown = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    let blocks = irs_blocks(&markdown);
    assert!(blocks.len() >= 4, "expected the reference's examples, found {}", blocks.len());
    for block in blocks {
        let kind = kind_of(&block).unwrap_or_else(|| panic!("example without a header:\n{block}"));
        assert_eq!(reformat(&block, "formatting.md", kind), block, "example is not in the canonical style");
    }
}

/// The `when` condition of each rule of a rule file, in order.
fn rule_conditions(text: &str) -> Vec<syntax::ast::Cond> {
    let file = SourceFile::new("t.irs", text);
    let parsed = syntax::parse_rules(&file);
    assert!(parsed.diags.is_empty(), "{:?}", parsed.diags);
    parsed.ast.unwrap().rules.into_iter().map(|rule| rule.when).collect()
}

#[test]
fn one_line_mode_prints_the_canonical_condition_text() {
    let conditions = [
        // An `and` inside an `or` is parenthesised on one line; files rely on precedence.
        ("init a(x) or init b(x) and init c(x)", "init a(x) or (init b(x) and init c(x))"),
        ("(init a(x) or init b(x)) and init c(x)", "(init a(x) or init b(x)) and init c(x)"),
        // A negated or quantified comparison is parenthesised.
        ("not (x = y)", "not (x = y)"),
        ("forall o: item: (count(p: item) > 1)", "forall o: item: (count(p: item) > 1)"),
        ("not init a(x)", "not init a(x)"),
        // A quantifier before further operands is not guarded either.
        ("(forall o: item: init a(o)) and init b(x)", "forall o: item: init a(o) and init b(x)"),
        // A quantifier in a filter needs no guard on one line.
        (
            "exists o: item where (exists p: item: init on(p, o)): goal on(o, x)",
            "exists o: item where exists p: item: init on(p, o): goal on(o, x)",
        ),
        // Numbers keep their kind: `2.0` was written with a fraction, `3` without.
        (
            "count(o: item where init on(_, o)) >= 2.0 and count(o: item) < 3",
            "count(o: item where init on(_, o)) >= 2.0 and count(o: item) < 3",
        ),
        ("distance(x, y) <= 0.25 and misplaced > 1e-7", "distance(x, y) <= 0.25 and misplaced > 1e-7"),
    ];
    let mut text = String::from("rules r for serving\n");
    for (index, (written, _)) in conditions.iter().enumerate() {
        text.push_str(&format!("rule r{index}: use tray\n  when {written}\n"));
    }
    let parsed = rule_conditions(&text);
    assert_eq!(parsed.len(), conditions.len());
    for (cond, (written, expected)) in parsed.iter().zip(conditions) {
        assert_eq!(irs::fmt::cond_text(cond), expected, "{written}");
    }
    // The file mode of the same printer differs where the one-line mode says it does: the `and`
    // inside an `or` stands bare.
    let file = SourceFile::new("t.irs", text.clone());
    let formatted = format_ok(&file, FileKind::Rules);
    assert!(formatted.contains("when init a(x) or init b(x) and init c(x)\n"), "{formatted}");
    assert!(formatted.contains(">= 2.0 and count(o: item) < 3\n"), "{formatted}");
    assert!(formatted.contains("when not x = y\n"), "{formatted}");
    assert!(formatted.contains("when (forall o: item: init a(o)) and init b(x)\n"), "{formatted}");
}
