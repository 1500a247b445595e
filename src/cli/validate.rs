//! `irsc validate DOMAIN PROBLEM PLAN`: replay a plan file against a domain and a problem member.

use std::path::PathBuf;

use irs::driver::task::Request;
use irs::plan::validate::steps_text;
use irs::plan::validate::{self, cost_text};

use crate::cli::{err, error, finish, load_task, out, Ctx, ExitStatus, Format};

#[derive(Debug, clap::Args)]
pub struct Args {
    /// The domain file (`.irsd`).
    #[arg(value_name = "DOMAIN")]
    pub domain: PathBuf,

    /// The problem file (`.irsp`); a family's first member unless `--scenario` picks another.
    #[arg(value_name = "PROBLEM")]
    pub problem: PathBuf,

    /// The plan: one `(action arg ...)` a line, `;` comments (the IPC format VAL reads).
    #[arg(value_name = "PLAN")]
    pub plan: PathBuf,

    /// The family member, by parameter values: `n=2,goal_at=dining` (unnamed parameters may be
    /// anything; the first matching member is used).
    #[arg(long, value_name = "NAME=VALUE,...")]
    pub scenario: Option<String>,
}

pub fn run(ctx: &Ctx, args: Args) -> ExitStatus {
    finish(run_inner(ctx, args))
}

fn run_inner(ctx: &Ctx, args: Args) -> Result<ExitStatus, ExitStatus> {
    let request = Request {
        files: Some((args.domain.clone(), args.problem.clone())),
        rules: Vec::new(),
        scenario: args.scenario.clone(),
        no_rules: true,
    };
    let task = load_task(ctx, &request)?;
    let Some(instance) = task.instance() else {
        error("the problem has no member to validate against");
        return Err(ExitStatus::Error);
    };
    let plan_text = std::fs::read_to_string(&args.plan).map_err(|failure| {
        error(&format!("cannot read `{}`: {failure}", args.plan.display()));
        ExitStatus::Error
    })?;
    let (steps, spans): (Vec<_>, Vec<_>) = match validate::parse_plan_located(&plan_text) {
        Ok(located) => located.iter().map(|(step, span)| (task.input_step(step), *span)).unzip(),
        Err(failure) => {
            error(&format!("{}:{failure}", args.plan.display()));
            return Ok(ExitStatus::Findings);
        }
    };
    let result = validate::validate(&task.lowered.ir, instance, &steps);
    let member = task.member_name();
    // A failure with a code (an ambiguous name) is also a finding on the plan file's text.
    let plan_file = irs::source::SourceFile::new(args.plan.display().to_string(), plan_text.as_str());
    let diag = result.as_ref().err().and_then(|failure| failure.diag(&plan_file, &spans));
    if let (Some(diag), Format::Human) = (&diag, ctx.format) {
        err(&ctx.render_diags(std::slice::from_ref(diag))?);
    }
    match ctx.format {
        Format::Human => match &result {
            Ok(valid) => out(&format!(
                "plan valid for `{member}`: {}, cost {}\n",
                steps_text(valid.steps),
                cost_text(valid.cost)
            ))?,
            Err(failure) => out(&format!("plan invalid for `{member}`: {failure}\n"))?,
        },
        Format::Json => {
            let value = match &result {
                Ok(valid) => serde_json::json!({
                    "valid": true, "member": member, "steps": valid.steps, "cost": valid.cost,
                }),
                Err(failure) => serde_json::json!({
                    "valid": false, "member": member, "step": failure.step, "action": failure.action,
                    "message": failure.to_string(), "code": failure.code().map(|code| code.code),
                }),
            };
            out(&format!("{value}\n"))?;
        }
    }
    Ok(if result.is_ok() { ExitStatus::Clean } else { ExitStatus::Findings })
}
