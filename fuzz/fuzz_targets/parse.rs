//! Fuzz target: the three parsers never panic, hang or overflow the stack on any input.

#![no_main]

use irs::source::SourceFile;
use irs::syntax;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let file = SourceFile::new("fuzz", String::from_utf8_lossy(data).into_owned());
    let _ = syntax::parse_domain(&file);
    let _ = syntax::parse_problem(&file);
    let _ = syntax::parse_rules(&file);
});
