//! `irsc validate DOMAIN PROBLEM PLAN`: replay a plan file against a domain and a problem member.

use std::path::PathBuf;

use irs::plan::codes::PLAN_LINE_MALFORMED;
use irs::plan::validate::{self, cost_text};

use crate::cli::{driver_error, err, finish, internal, load_member, out, Ctx, ExitStatus, Format, MemberArgs};

#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub member: MemberArgs,

    /// The plan: one `(action arg ...)` a line, `;` comments (the IPC format VAL reads).
    #[arg(value_name = "PLAN")]
    pub plan: PathBuf,
}

pub fn run(ctx: &Ctx, args: Args) -> ExitStatus {
    finish(run_inner(ctx, args))
}

fn run_inner(ctx: &Ctx, args: Args) -> Result<ExitStatus, ExitStatus> {
    let task = load_member(ctx, &args.member, "validate against")?;
    let instance = task.instance().ok_or(ExitStatus::Error)?;
    let plan_path = args.plan.display().to_string();
    let plan_text = std::fs::read_to_string(&args.plan).map_err(|failure| {
        driver_error(&irs::driver::Error::Read { path: plan_path.clone(), reason: irs::output::describe(&failure) })
    })?;
    let plan_file = irs::source::SourceFile::new(plan_path, plan_text.as_str());
    let member = task.member_name();
    let (steps, spans): (Vec<_>, Vec<_>) = match validate::parse_plan_located(&plan_text) {
        Ok(located) => located.iter().map(|(step, span)| (task.input_step(step), *span)).unzip(),
        Err(failure) => return malformed(ctx, &plan_file, &member, &failure).map(|()| ExitStatus::Findings),
    };
    let result = validate::validate(&task.lowered.ir, instance, &steps);
    // A failure with a code (an ambiguous name) is also a finding on the plan file's text.
    let diag = result.as_ref().err().and_then(|failure| failure.diag(&plan_file, &spans));
    if let (Some(diag), Format::Human) = (&diag, ctx.format) {
        err(&ctx.render_diags(std::slice::from_ref(diag))?);
    }
    match ctx.format {
        Format::Human => match &result {
            Ok(valid) => out(&format!(
                "plan valid for `{member}`: {}, cost {}\n",
                irs::driver::plural(valid.steps, "step"),
                cost_text(valid.cost)
            ))?,
            Err(failure) => out(&format!("plan invalid for `{member}`: {failure}\n"))?,
        },
        Format::Json => {
            let value = match &result {
                Ok(valid) => serde_json::json!({
                    "valid": true, "member": member, "steps": valid.steps, "cost": valid.cost, "diagnostics": [],
                }),
                Err(failure) => serde_json::json!({
                    "valid": false, "member": member, "step": failure.step, "action": failure.action,
                    "message": failure.to_string(), "code": failure.code().map(|code| code.code),
                    "diagnostics": json_diags(diag.as_slice())?,
                }),
            };
            out(&format!("{value}\n"))?;
        }
    }
    Ok(if result.is_ok() { ExitStatus::Clean } else { ExitStatus::Findings })
}

/// Reports a plan line that is not a step: a diagnostic at that line of the plan file (status 1
/// follows), and in json format the validation object with it.
fn malformed(
    ctx: &Ctx,
    plan_file: &std::sync::Arc<irs::source::SourceFile>,
    member: &str,
    failure: &validate::PlanParseError,
) -> Result<(), ExitStatus> {
    let span = line_span(&plan_file.text, failure.line);
    let diag = irs::diag::Diag::new(&PLAN_LINE_MALFORMED, plan_file, span, failure.message.clone(), "not a step")
        .with_help("a plan has one `(action arg ...)` a line; `;` starts a comment");
    match ctx.format {
        Format::Human => {
            err(&ctx.render_diags(std::slice::from_ref(&diag))?);
            out(&format!("plan invalid for `{member}`: {}:{failure}\n", plan_file.path))
        }
        Format::Json => {
            let value = serde_json::json!({
                "valid": false, "member": member, "step": null, "action": null,
                "message": format!("{}:{failure}", plan_file.path), "code": PLAN_LINE_MALFORMED.code,
                "diagnostics": json_diags(std::slice::from_ref(&diag))?,
            });
            out(&format!("{value}\n"))
        }
    }
}

/// The span of 1-based line `line` of `text`, without its line break.
fn line_span(text: &str, line: usize) -> irs::source::Span {
    let mut start = 0;
    for (index, raw) in text.split_inclusive('\n').enumerate() {
        if index + 1 == line {
            let content = raw.trim_end_matches(['\n', '\r']);
            return irs::source::Span::new(start, start + content.len());
        }
        start += raw.len();
    }
    irs::source::Span::new(text.len(), text.len())
}

fn json_diags(diags: &[irs::diag::Diag]) -> Result<Vec<serde_json::Value>, ExitStatus> {
    irs::diag::render::json_values(diags)
        .map_err(|failure| internal(&format!("cannot serialise diagnostics: {failure}")))
}
