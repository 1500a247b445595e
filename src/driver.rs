//! The pipeline driver shared by the CLI and the tests: load files, group them by domain, parse,
//! lower and check. No terminal IO here; the CLI prints.

pub mod codes;
