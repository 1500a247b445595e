//! `irsc explain`: print the documentation of a diagnostic code.

use irs::diag::{did_you_mean, Code};
use irs::registry::{self, severity_word};

use crate::cli::{finish, internal, out, usage, Ctx, ExitStatus, Format};

#[derive(Debug, clap::Args)]
pub struct Args {
    /// A code such as `E0401` or a name such as `unknown-domain`.
    #[arg(value_name = "CODE|NAME", required_unless_present = "all", conflicts_with = "all")]
    pub code: Option<String>,

    /// List every code.
    #[arg(long)]
    pub all: bool,
}

pub fn run(ctx: &Ctx, args: Args) -> ExitStatus {
    finish(run_inner(ctx, args))
}

fn run_inner(ctx: &Ctx, args: Args) -> Result<ExitStatus, ExitStatus> {
    let codes = registry::all();
    let Some(wanted) = args.code.filter(|_| !args.all) else {
        let text = match ctx.format {
            Format::Human => list(&codes),
            Format::Json => json(&serde_json::Value::Array(codes.iter().map(|code| entry(code)).collect()))?,
        };
        out(&text)?;
        return Ok(ExitStatus::Clean);
    };
    let Some(code) = registry::lookup(&wanted) else {
        let candidates = codes.iter().flat_map(|code| [code.code, code.name]);
        let upper = wanted.to_ascii_uppercase();
        let suggestion = did_you_mean(&upper, candidates.clone()).or_else(|| did_you_mean(&wanted, candidates));
        let help = match suggestion {
            Some(suggestion) => format!("did you mean `{suggestion}`?"),
            None => "`irsc explain --all` lists every code".to_owned(),
        };
        return Ok(usage(&format!("unknown diagnostic code `{wanted}`"), &help));
    };
    let text = match ctx.format {
        Format::Human => describe(code),
        Format::Json => json(&entry(code))?,
    };
    out(&text)?;
    Ok(ExitStatus::Clean)
}

/// The human entry: header, summary, then the why, example and fix sections.
fn describe(code: &Code) -> String {
    let mut text = format!("{} {} ({})\n\n{}\n", code.code, code.name, severity_word(code), code.summary);
    text.push_str(&format!("\nwhy:\n{}\n", indent(&wrap(&registry::sentence(code.why), 76))));
    text.push_str(&format!("\nexample:\n{}\n", indent(code.example)));
    if !code.fix.is_empty() {
        text.push_str(&format!("\nfix:\n{}\n", indent(code.fix)));
    }
    text
}

/// One line per code: code, name, severity and summary in aligned columns.
fn list(codes: &[&Code]) -> String {
    let width = codes.iter().map(|code| code.name.len()).max().unwrap_or(0);
    let mut text = String::new();
    for code in codes {
        text.push_str(&format!("{}  {:width$}  {:7}  {}\n", code.code, code.name, severity_word(code), code.summary));
    }
    text
}

fn entry(code: &Code) -> serde_json::Value {
    serde_json::json!({
        "code": code.code,
        "name": code.name,
        "severity": severity_word(code),
        "summary": code.summary,
        "why": code.why,
        "example": code.example,
        "fix": code.fix,
    })
}

fn json(value: &serde_json::Value) -> Result<String, ExitStatus> {
    serde_json::to_string_pretty(value)
        .map(|text| text + "\n")
        .map_err(|failure| internal(&format!("cannot serialise the entry: {failure}")))
}

fn indent(text: &str) -> String {
    text.trim_end()
        .lines()
        .map(|line| if line.is_empty() { String::new() } else { format!("    {line}") })
        .collect::<Vec<_>>()
        .join("\n")
}

/// Greedy word wrap of prose to `width` columns.
fn wrap(text: &str, width: usize) -> String {
    let mut lines: Vec<String> = Vec::new();
    let mut line = String::new();
    for word in text.split_whitespace() {
        if !line.is_empty() && line.chars().count() + 1 + word.chars().count() > width {
            lines.push(std::mem::take(&mut line));
        }
        if !line.is_empty() {
            line.push(' ');
        }
        line.push_str(word);
    }
    if !line.is_empty() {
        lines.push(line);
    }
    lines.join("\n")
}
