//! Fuzz target: any bytes, read as (lossy) UTF-8, parsed as each of the three languages.
//!
//! The parser must never panic, hang or overflow its stack, and every diagnostic must point
//! inside the file.
#![no_main]

use irs::source::{FileKind, SourceFile};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data).into_owned();
    let file = SourceFile::new("fuzz", text);
    for kind in [FileKind::Domain, FileKind::Problem, FileKind::Rules] {
        let parsed = irs::syntax::parse(&file, kind);
        for diag in &parsed.diags {
            let span = diag.primary.span;
            assert!(span.end <= file.text.len());
            assert!(file.text.is_char_boundary(span.start) && file.text.is_char_boundary(span.end));
        }
    }
});
