//! `irsc rules diff OLD.irs NEW.irs --data DATA.jsonl`: the members of the dataset whose
//! decision flips between two rule files, with the rules that decided each (the review tool
//! for changes of learnt rule files).

use std::path::PathBuf;
use std::sync::Arc;

use serde_json::json;

use irs::decide::{decide, ObjectDecision, Strategy};
use irs::lower::{Lowered, Unit};
use irs::source::SourceFile;

use crate::cli::learn::{read_rows, task_files};
use crate::cli::{fail, findings, json_document, out, Ctx, ExitStatus, Format};

#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, clap::Subcommand)]
pub enum Command {
    /// List the members of DATA whose decision differs between OLD and NEW.
    Diff(DiffArgs),
}

#[derive(Debug, clap::Args)]
pub struct DiffArgs {
    #[arg(value_name = "OLD.irs")]
    pub old: PathBuf,
    #[arg(value_name = "NEW.irs")]
    pub new: PathBuf,
    /// The dataset whose rows' members are decided (its task's files are found beside it, as
    /// `irsc learn` finds them).
    #[arg(long, value_name = "DATA.jsonl", required = true)]
    pub data: Vec<PathBuf>,
}

pub fn run(ctx: &Ctx, args: Args) -> ExitStatus {
    match args.command {
        Command::Diff(args) => match diff(ctx, &args) {
            Ok(status) | Err(status) => status,
        },
    }
}

/// One side of a flip: the verdict and what decided it.
fn side(decision: &ObjectDecision) -> serde_json::Value {
    json!({
        "use": decision.used,
        "rule": decision.rule,
        "file": decision.file,
        "score": decision.vote.as_ref().map(|v| v.score),
        "reason": decision.reason,
    })
}

fn side_text(decision: &ObjectDecision) -> String {
    let verb = if decision.used { "use" } else { "avoid" };
    match &decision.rule {
        Some(rule) => format!("{verb} by rule `{rule}` ({})", decision.reason),
        None => format!("{verb} ({})", decision.reason),
    }
}

fn read_rules(ctx: &Ctx, path: &PathBuf) -> Result<(Arc<SourceFile>, irs::syntax::ast::RuleFile), ExitStatus> {
    let shown = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|failure| {
        fail(
            &irs::driver::codes::CANNOT_READ,
            Some(&shown),
            &format!("cannot read `{shown}`: {}", irs::output::describe(&failure)),
            None,
        )
    })?;
    let file = SourceFile::new(shown, text);
    let parsed = irs::syntax::parse_rules(&file);
    match parsed.ast {
        Some(ast) if !parsed.diags.iter().any(|d| d.is_error()) => Ok((file, ast)),
        _ => Err(findings(ctx, &parsed.diags)),
    }
}

fn diff(ctx: &Ctx, args: &DiffArgs) -> Result<ExitStatus, ExitStatus> {
    let old = read_rules(ctx, &args.old)?;
    let new = read_rules(ctx, &args.new)?;
    let domain = old.1.domain.name.clone();
    if new.1.domain.name != domain {
        return Err(fail(
            &irs::driver::codes::USAGE,
            None,
            &format!("`{}` is for domain `{domain}` but `{}` for `{}`", old.0.path, new.0.path, new.1.domain.name),
            Some("compare two rule files of one domain"),
        ));
    }
    let (rows, _) = read_rows(ctx, &args.data)?;
    let rows: Vec<_> = rows.into_iter().filter(|row| row.task == domain).collect();
    let data = args.data.first().cloned().unwrap_or_default();
    let files = task_files(&data, &domain)?;
    let lower = |rules: (Arc<SourceFile>, irs::syntax::ast::RuleFile)| -> Result<Lowered, ExitStatus> {
        let unit = Unit { domain: Some(files.domain.clone()), problems: files.problems.clone(), rules: vec![rules] };
        let lowered = irs::lower::lower_unit(&unit);
        let errors: Vec<_> = lowered.diags.iter().filter(|d| d.is_error()).cloned().collect();
        if errors.is_empty() {
            Ok(lowered)
        } else {
            Err(findings(ctx, &errors))
        }
    };
    let mut lowered_old = lower(old)?;
    let lowered_new = lower(new)?;
    let mut flips: Vec<(String, ObjectDecision, ObjectDecision)> = Vec::new();
    let mut members = 0usize;
    for row in &rows {
        let Some(position) = lowered_old.problems.iter().position(|p| p.name == row.problem) else { continue };
        let scenario: Vec<String> = row.params.0.iter().map(|(name, value)| format!("{name}={value}")).collect();
        let Some(problem) = lowered_old.problems.get_mut(position) else { continue };
        let index = if scenario.is_empty() {
            Ok(0)
        } else {
            irs::driver::task::first_matching(problem, Some(&scenario.join(",")))
        };
        let Ok(index) = index else { continue };
        if !matches!(problem.materialize(index), Ok(true)) {
            continue;
        }
        let Some(instance) = problem.instance(index) else { continue };
        members += 1;
        let before = decide(&lowered_old.rules, &lowered_old.ir, instance, Strategy::Irs);
        let after = decide(&lowered_new.rules, &lowered_new.ir, instance, Strategy::Irs);
        for (a, b) in before.objects.into_iter().zip(after.objects) {
            if a.used != b.used {
                flips.push((row.id.clone(), a, b));
            }
        }
    }
    match ctx.format {
        Format::Json => {
            let entries: Vec<serde_json::Value> = flips
                .iter()
                .map(|(id, a, b)| json!({"id": id, "auxiliary": a.auxiliary, "object": a.object, "old": side(a), "new": side(b)}))
                .collect();
            json_document(&json!({"members": members, "flips": entries}))?;
        }
        Format::Human => {
            let mut text = String::new();
            for (id, a, b) in &flips {
                text.push_str(&format!("{id}: `{}`\n  old: {}\n  new: {}\n", a.object, side_text(a), side_text(b)));
            }
            text.push_str(&format!(
                "{} of {} flip\n",
                irs::diag::counted(flips.len() as u64, "decision"),
                irs::diag::counted(members as u64, "member")
            ));
            out(&text)?;
        }
    }
    Ok(if flips.is_empty() { ExitStatus::Clean } else { ExitStatus::Findings })
}
