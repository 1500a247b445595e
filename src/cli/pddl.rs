//! `irsc pddl export DOMAIN [PROBLEM] --out-dir DIR`: write a domain and problem members as PDDL files.

use std::borrow::Cow;
use std::path::{Path, PathBuf};

use irs::driver;
use irs::driver::task;
use irs::lower;
use irs::model::Instance;
use irs::output::{self, OutputError};
use irs::pddl::export::{self, member_stem};
use irs::source::FileKind;

use crate::cli::{driver_error, error, findings, finish, load_failure, out, output_failure, Ctx, ExitStatus, Format};

#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, clap::Subcommand)]
pub enum Command {
    /// Write DIR/domain.pddl and one DIR/PROBLEM[-MEMBER].pddl per exported member.
    #[command(
        after_help = "Example:\n  irsc pddl export domains/serving/domain.irsd domains/serving/serving.irsp --all-members --out-dir out/\n\nExit status: 0 written, 1 errors in the input or a construct PDDL cannot express, 2 usage or IO error."
    )]
    Export(ExportArgs),
}

#[derive(Debug, clap::Args)]
pub struct ExportArgs {
    /// The domain file (`.irsd` or `.pddl`).
    #[arg(value_name = "DOMAIN")]
    pub domain: PathBuf,

    /// The problem file (`.irsp` or `.pddl`); without it only the domain is written.
    #[arg(value_name = "PROBLEM")]
    pub problem: Option<PathBuf>,

    /// The family member, by parameter values: `n=2,goal_at=dining` (the first matching member;
    /// with `--all-members`, every matching member).
    #[arg(long, value_name = "NAME=VALUE,...")]
    pub scenario: Option<String>,

    /// Export every member of the family (that matches `--scenario`), not only the first.
    #[arg(long)]
    pub all_members: bool,

    /// The folder to write the files into (created if missing; files of the same names in it
    /// are replaced).
    #[arg(long = "out-dir", value_name = "DIR", required_unless_present = "output")]
    pub out_dir: Option<PathBuf>,

    /// Refused with a pointer to `--out-dir`: `-o` names one file, and this writes several.
    #[arg(short = 'o', long = "output", value_name = "FILE", hide = true, conflicts_with = "out_dir")]
    pub output: Option<PathBuf>,
}

pub fn run(ctx: &Ctx, args: Args) -> ExitStatus {
    match args.command {
        Command::Export(args) => finish(export_inner(ctx, args)),
    }
}

fn export_inner(ctx: &Ctx, args: ExportArgs) -> Result<ExitStatus, ExitStatus> {
    let io_error = |failure: driver::Error| driver_error(&failure);
    let dir = match (&args.out_dir, &args.output) {
        (Some(dir), _) => dir.clone(),
        (None, file) => {
            let path = file.clone().unwrap_or_default();
            return Err(output_failure(&OutputError::SeveralFiles {
                path,
                what: "`irsc pddl export` writes several files (the domain and each member)".into(),
            }));
        }
    };
    output::check_dir(&dir).map_err(|failure| output_failure(&failure))?;
    let mut paths = vec![args.domain.clone()];
    paths.extend(args.problem.clone());
    let loaded = driver::load(&paths).map_err(io_error)?;
    if let Some(rules) = loaded.inputs.iter().find(|input| input.kind == FileKind::Rules) {
        error(&format!("`{}` is a rule file; export takes a domain and a problem", rules.file.path));
        return Err(ExitStatus::Error);
    }
    let inputs = task::lower_inputs(loaded, None).map_err(|failure| load_failure(ctx, failure))?;
    let (domain_file, domain_ast, lowered) = (&inputs.domain_file, &inputs.domain_ast, &inputs.lowered);
    if args.problem.is_some() && lowered.problems.is_empty() {
        error("the second argument must be a problem file (`.irsp` or `.pddl`)");
        return Err(ExitStatus::Error);
    }
    let members = select(ctx, lowered, args.scenario.as_deref(), args.all_members)?;
    let exported = match export::export_domain(domain_file, domain_ast, &lowered.domain) {
        Ok(exported) => exported,
        Err(export_diags) => {
            return Ok(findings(ctx, &export_diags));
        }
    };

    output::prepare_dir(&dir).map_err(|failure| output_failure(&failure))?;
    let mut written: Vec<(String, PathBuf)> = Vec::new();
    let domain_path = dir.join("domain.pddl");
    output::write_atomically(&domain_path, exported.text.as_bytes()).map_err(|failure| output_failure(&failure))?;
    written.push((String::new(), domain_path));
    let mut stems: Vec<String> = Vec::new();
    for instance in &members {
        let stem = unique(&mut stems, file_stem(instance));
        let problem = export::export_problem(&exported, instance, &stem);
        let path = dir.join(format!("{stem}.pddl"));
        output::write_atomically(&path, problem.text.as_bytes()).map_err(|failure| output_failure(&failure))?;
        written.push((instance.member.clone(), path));
    }
    match ctx.format {
        Format::Human => {
            let mut text = String::new();
            for (_, path) in &written {
                text.push_str(&format!("wrote {}\n", path.display()));
            }
            out(&text)?;
        }
        Format::Json => {
            let problems: Vec<serde_json::Value> = written
                .iter()
                .skip(1)
                .map(|(member, path)| serde_json::json!({ "member": member, "file": display(path) }))
                .collect();
            let domain = written.first().map(|(_, path)| display(path)).unwrap_or_default();
            let value = serde_json::json!({
                "domain": domain,
                "problems": problems,
                "requirements": exported.requirements,
            });
            out(&format!("{value}\n"))?;
        }
    }
    Ok(ExitStatus::Clean)
}

/// The members to export: the first that matches `--scenario`, or every match with
/// `--all-members`. No problem file: none.
/// Each member is built here (lowering builds none); one with errors stops the export.
fn select<'l>(
    ctx: &Ctx,
    lowered: &'l lower::Lowered,
    scenario: Option<&str>,
    all: bool,
) -> Result<Vec<Cow<'l, Instance>>, ExitStatus> {
    let Some(problem) = lowered.problems.first() else {
        return Ok(Vec::new());
    };
    let matching = irs::driver::task::matching_members(problem, scenario).map_err(|message| {
        error(&message);
        ExitStatus::Error
    })?;
    let take = if all { matching.len() } else { 1 };
    let mut chosen = Vec::new();
    for index in matching.iter().take(take) {
        match problem.instance_or_build(*index) {
            Some(Ok(instance)) => chosen.push(instance),
            Some(Err(diags)) => {
                return Err(findings(ctx, &diags));
            }
            None => {}
        }
    }
    Ok(chosen)
}

/// `serving-n3-goal_at-dining-tray_at-counter`, or the problem's name for a problem without
/// parameters.
fn file_stem(instance: &Instance) -> String {
    let member = member_stem(&instance.member);
    if member.is_empty() {
        instance.problem.clone()
    } else {
        format!("{}-{member}", instance.problem)
    }
}

/// `stem`, or `stem-2`, `stem-3`, ... if an earlier member took it.
fn unique(taken: &mut Vec<String>, stem: String) -> String {
    let name = export::first_free(&stem, "-", |name| taken.iter().any(|t| t == name));
    taken.push(name.clone());
    name
}

fn display(path: &Path) -> String {
    path.display().to_string()
}
