//! `irsc validate DOMAIN PROBLEM PLAN`: replay a plan file against a domain and a problem member.

use std::path::PathBuf;

use irs::driver;
use irs::lower::{self, Unit};
use irs::plan::validate::{self, cost_text};
use irs::source::FileKind;
use irs::syntax::ast;

use crate::cli::{err, error, finish, out, Ctx, ExitStatus, Format};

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
    let io_error = |failure: driver::Error| {
        error(&failure.to_string());
        ExitStatus::Error
    };
    let loaded = driver::load(&[args.domain.clone(), args.problem.clone()]).map_err(io_error)?;
    let mut diags = loaded.diags;
    let mut unit = Unit::default();
    for input in loaded.inputs {
        let parsed = driver::parse(&input);
        diags.extend(parsed.diags);
        match (input.kind, parsed.ast) {
            (FileKind::Domain, Some(ast::AnyFile::Domain(domain))) if unit.domain.is_none() => {
                unit.domain = Some((input.file, domain));
            }
            (FileKind::Problem, Some(ast::AnyFile::Problem(problem))) => unit.problems.push((input.file, problem)),
            (FileKind::Rules, _) => {
                error(&format!("`{}` is a rule file; validate takes a domain, a problem and a plan", input.file.path));
                return Err(ExitStatus::Error);
            }
            _ => {}
        }
    }
    let lowered = lower::lower_unit(&unit);
    diags.extend(lowered.diags.iter().filter(|diag| diag.is_error()).cloned());
    irs::diag::sort_and_dedup(&mut diags);
    if diags.iter().any(|diag| diag.is_error()) {
        err(&ctx.render_diags(&diags)?);
        return Ok(ExitStatus::Findings);
    }
    let (Some((_, domain_ast)), Some(problem)) = (&unit.domain, lowered.problems.first()) else {
        error("validate needs a domain file (`.irsd`) and a problem file (`.irsp`)");
        return Err(ExitStatus::Error);
    };
    let wanted: Vec<(&str, &str)> = match &args.scenario {
        None => Vec::new(),
        Some(text) => text
            .split(',')
            .filter(|pair| !pair.trim().is_empty())
            .map(|pair| pair.split_once('=').map(|(k, v)| (k.trim(), v.trim())).ok_or(pair))
            .collect::<Result<_, _>>()
            .map_err(|pair| {
                error(&format!("`{pair}` is not of the form NAME=VALUE in `--scenario`"));
                ExitStatus::Error
            })?,
    };
    let instance = problem.instances.iter().find(|instance| {
        wanted.iter().all(|(name, value)| instance.params.iter().any(|(p, label)| p == name && label == value))
    });
    let Some(instance) = instance else {
        error(&format!("no member of problem `{}` matches `{}`", problem.name, args.scenario.as_deref().unwrap_or("")));
        return Err(ExitStatus::Error);
    };
    let plan_text = std::fs::read_to_string(&args.plan).map_err(|failure| {
        error(&format!("cannot read `{}`: {failure}", args.plan.display()));
        ExitStatus::Error
    })?;
    let steps = match validate::parse_plan(&plan_text) {
        Ok(steps) => steps,
        Err(failure) => {
            error(&format!("{}:{failure}", args.plan.display()));
            return Ok(ExitStatus::Findings);
        }
    };
    let result = validate::validate(domain_ast, &lowered.domain, instance, &steps);
    let member = if instance.member.is_empty() { problem.name.clone() } else { instance.member.clone() };
    match ctx.format {
        Format::Human => match &result {
            Ok(valid) => {
                out(&format!("plan valid for `{member}`: {} steps, cost {}\n", valid.steps, cost_text(valid.cost)))?
            }
            Err(failure) => out(&format!("plan invalid for `{member}`: {failure}\n"))?,
        },
        Format::Json => {
            let value = match &result {
                Ok(valid) => serde_json::json!({
                    "valid": true, "member": member, "steps": valid.steps, "cost": valid.cost,
                }),
                Err(failure) => serde_json::json!({
                    "valid": false, "member": member, "step": failure.step, "action": failure.action,
                    "message": failure.to_string(),
                }),
            };
            out(&format!("{value}\n"))?;
        }
    }
    Ok(if result.is_ok() { ExitStatus::Clean } else { ExitStatus::Findings })
}
