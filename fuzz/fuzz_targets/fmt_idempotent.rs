//! Fuzz target: whenever the formatter accepts an input, its output is a fixed point that parses
//! to the same AST, and the formatter never reports itself unsound.

#![no_main]

use irs::fmt::{format_source, FmtError};
use irs::source::{FileKind, SourceFile};
use irs::syntax;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let file = SourceFile::new("fuzz", String::from_utf8_lossy(data).into_owned());
    for kind in [FileKind::Domain, FileKind::Problem, FileKind::Rules] {
        match format_source(&file, kind) {
            Ok(formatted) => {
                let again = SourceFile::new("fuzz", formatted.as_str());
                match format_source(&again, kind) {
                    Ok(twice) => assert_eq!(twice, formatted, "formatting is not idempotent"),
                    Err(err) => panic!("formatted text does not format again: {err:?}"),
                }
                assert_eq!(syntax::parse(&file, kind).ast, syntax::parse(&again, kind).ast);
            }
            Err(FmtError::Syntax(_)) => {}
            Err(FmtError::Unsound { detail, .. }) => panic!("unsound formatting: {detail}"),
        }
    }
});
