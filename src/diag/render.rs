//! Rendering diagnostics: human text through miette, and the JSON array of `--format json`.
