//! The bundled domains, problems and rule files, compiled into the binary so that `irsc check`
//! without paths has something real to check.

use std::sync::Arc;

use crate::driver::{Input, Loaded};
use crate::source::{FileKind, SourceFile};

/// The prefix of every embedded file's pseudo-path.
pub const PREFIX: &str = "<embedded>";

/// The bundled files as (path relative to the repository root, text).
pub static FILES: &[(&str, &str)] = &[
    ("domains/handover/domain.irsd", include_str!("../../domains/handover/domain.irsd")),
    ("domains/handover/handover.irsp", include_str!("../../domains/handover/handover.irsp")),
    ("domains/pouring/domain.irsd", include_str!("../../domains/pouring/domain.irsd")),
    ("domains/pouring/pouring.irsp", include_str!("../../domains/pouring/pouring.irsp")),
    ("domains/serving/domain.irsd", include_str!("../../domains/serving/domain.irsd")),
    ("domains/serving/serving.irsp", include_str!("../../domains/serving/serving.irsp")),
    ("rules/handover.irs", include_str!("../../rules/handover.irs")),
    ("rules/pouring.irs", include_str!("../../rules/pouring.irs")),
    ("rules/serving.irs", include_str!("../../rules/serving.irs")),
];

/// The embedded files as driver inputs, with paths such as `<embedded>/rules/serving.irs`.
pub fn inputs() -> Vec<Input> {
    FILES
        .iter()
        .filter_map(|(path, text)| {
            let kind = FileKind::from_path(path)?;
            let file = SourceFile::new(format!("{PREFIX}/{path}"), Arc::<str>::from(*text));
            Some(Input { file, kind, disk: None })
        })
        .collect()
}

/// The embedded files as if loaded from disk.
pub fn loaded() -> Loaded {
    let inputs = inputs();
    let paths = inputs.iter().map(|input| input.file.path.clone()).collect();
    Loaded { inputs, diags: Vec::new(), paths, empty_dirs: Vec::new() }
}
