//! The registry of every diagnostic code: the source of `irsc explain` and docs/diagnostics.md.

use crate::diag::Code;

/// Every registered code, sorted by code.
pub fn all() -> Vec<&'static Code> {
    let mut codes: Vec<&'static Code> = Vec::new();
    codes.extend_from_slice(crate::syntax::codes::ALL);
    codes.extend_from_slice(crate::lower::codes::ALL);
    codes.extend_from_slice(crate::check::lints::ALL);
    codes.extend_from_slice(crate::driver::codes::ALL);
    codes.sort_by_key(|code| code.code);
    codes
}

/// Looks a code up by its code (`E0101`, case-insensitive) or its name (`unknown-predicate`).
pub fn lookup(code_or_name: &str) -> Option<&'static Code> {
    all().into_iter().find(|code| {
        code.code.eq_ignore_ascii_case(code_or_name) || code.name == code_or_name
    })
}
