//! `irsc`: the command-line front end of irs.

fn main() -> std::process::ExitCode {
    std::process::ExitCode::SUCCESS
}
