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
    let name = format!("{}/{}", path.parent().unwrap().file_name().unwrap().to_str().unwrap(), path.file_name().unwrap().to_str().unwrap());
    let kind = FileKind::from_path(&name).unwrap();
    let file = SourceFile::new(name, text);
    let parsed = syntax::parse(&file, kind);
    (file, parsed)
}

#[test]
fn ok_fixtures() {
    insta::glob!("../fixtures/parse", "ok/*.irs*", |path| {
        let (_, parsed) = parse_path(path);
        assert!(parsed.diags.is_empty(), "{}:\n{}", path.display(), plain(&parsed.diags));
        let ast = parsed.ast.expect("an ok fixture has an AST");
        insta::assert_snapshot!(format!("{ast:#?}"));
    });
}

#[test]
fn err_fixtures() {
    insta::glob!("../fixtures/parse", "err/*.irs*", |path| {
        let (file, parsed) = parse_path(path);
        let first_line = file.text.lines().next().unwrap_or("");
        let code = first_line.strip_prefix("# expect: ").unwrap_or_else(|| panic!("{} lacks `# expect: CODE`", path.display())).trim();
        assert!(
            parsed.diags.iter().any(|d| d.code.code == code),
            "{}: expected {code} among:\n{}",
            path.display(),
            plain(&parsed.diags)
        );
        insta::assert_snapshot!(plain(&parsed.diags));
    });
}
