//! `irsc`: the command-line front end of irs.
//!
//! Thin on purpose: argument parsing and printing live in [`cli`], the pipeline in the library's
//! `driver`. A panic is a bug; it is caught here so the user sees one `internal error` line and
//! exit status 2 instead of a Rust backtrace.

mod cli;

use std::process::ExitCode;

fn main() -> ExitCode {
    std::panic::set_hook(Box::new(|info| {
        let payload = info.payload();
        let message = payload
            .downcast_ref::<&str>()
            .map(|text| (*text).to_string())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown panic".to_string());
        let location = info.location().map(|at| format!(" at {}:{}", at.file(), at.line())).unwrap_or_default();
        eprintln!("internal error: {message}{location}");
        eprintln!("this is a bug in irsc; please report it with the input that caused it");
    }));
    match std::panic::catch_unwind(cli::main) {
        Ok(status) => status.into(),
        Err(_) => cli::ExitStatus::Error.into(),
    }
}
