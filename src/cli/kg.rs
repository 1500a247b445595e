//! `irsc kg`: print the knowledge graph of files, as a dump, as head/relation/tail triples or as
//! JSON; of each problem's default member, or of the member `--scenario` names.

use std::path::PathBuf;

use serde::Serialize;

use irs::driver::{self, task, Options, UnitReport};
use irs::kg::{build, GraphJson, KnowledgeGraph};
use irs::output::{self, Existing};

use crate::cli::{
    driver_error, err, error, findings, finish, internal, out, output_failure, usage, Ctx, ExitStatus, Format,
};

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Files or directories (walked recursively for *.irsd, *.irsp, *.irs).
    #[arg(value_name = "PATH", required = true)]
    pub paths: Vec<PathBuf>,

    /// The domain file every problem and rule file is checked against.
    #[arg(long, value_name = "PATH")]
    pub domain: Option<PathBuf>,

    /// Print tab-separated `head relation tail` lines instead of the dump.
    #[arg(long)]
    pub triples: bool,

    /// The graph of this member of the (one) problem, by parameter values:
    /// `n=3,goal_at=dining,tray_at=counter` (default: each problem's first member).
    #[arg(long, value_name = "NAME=VALUE,...")]
    pub scenario: Option<String>,

    /// Write to FILE (atomically) instead of stdout.
    #[arg(short = 'o', long = "output", value_name = "FILE")]
    pub output: Option<PathBuf>,

    /// Replace FILE if it exists.
    #[arg(long, requires = "output")]
    pub force: bool,
}

/// The JSON document of `irsc kg --format json`.
#[derive(Serialize)]
struct Document<'a> {
    units: Vec<UnitJson<'a>>,
    /// The warnings of the check, in the shape `irsc check --format json` prints them.
    diagnostics: Vec<serde_json::Value>,
}

/// One unit's graph in the JSON document.
#[derive(Serialize)]
struct UnitJson<'a> {
    domain: &'a str,
    /// The problem and member of `--scenario`; absent for the default members.
    #[serde(skip_serializing_if = "Option::is_none")]
    problem: Option<&'a str>,
    #[serde(skip_serializing_if = "Option::is_none")]
    member: Option<&'a str>,
    #[serde(flatten)]
    graph: GraphJson,
}

/// A graph to print, with the unit it belongs to and, for `--scenario`, its member.
struct Shown<'a> {
    unit: &'a UnitReport,
    member: Option<(&'a str, String)>,
    graph: KnowledgeGraph,
}

pub fn run(ctx: &Ctx, args: Args) -> ExitStatus {
    finish(run_inner(ctx, args))
}

fn run_inner(ctx: &Ctx, args: Args) -> Result<ExitStatus, ExitStatus> {
    if args.triples && ctx.format == Format::Json {
        return Err(usage(
            "`--triples` and `--format json` are two forms of the graph",
            "pick one: `--triples` for tab-separated lines, `--format json` for nodes and edges",
        ));
    }
    if let Some(path) = &args.output {
        let existing = if args.force { Existing::Overwrite } else { Existing::Refuse };
        output::check_file(path, existing, false).map_err(|failure| output_failure(&failure))?;
    }
    let options = Options { domain: args.domain, cwd: std::env::current_dir().ok() };
    let report = driver::check_paths(&args.paths, &options).map_err(|failure| driver_error(&failure))?;
    if report.errors() > 0 {
        return Ok(not_written(ctx, &report.diags));
    }
    // In human format the graph goes to stdout and the warnings to stderr; the JSON document
    // holds them under `diagnostics`.
    if !report.diags.is_empty() && ctx.format == Format::Human {
        err(&ctx.render_diags(&report.diags)?);
    }
    let shown = match &args.scenario {
        None => report
            .units
            .iter()
            .map(|unit| Shown {
                unit,
                member: None,
                graph: build::with_members(&unit.kg, &build::default_members(&unit.problems)),
            })
            .collect(),
        Some(scenario) => vec![scenario_graph(ctx, &report.units, scenario)?],
    };
    let text = match ctx.format {
        Format::Json => json(&shown, &report.diags)?,
        Format::Human => text(&shown, args.triples),
    };
    match &args.output {
        Some(path) => output::create_parent(path)
            .and_then(|()| output::write_atomically(path, text.as_bytes()))
            .map_err(|failure| output_failure(&failure))?,
        None => out(&text)?,
    }
    Ok(ExitStatus::Clean)
}

/// The graph of the member `--scenario` names, selected as `irsc plan --scenario` selects it
/// (the same syntax, the same errors); the files must hold exactly one problem.
fn scenario_graph<'a>(ctx: &Ctx, units: &'a [UnitReport], scenario: &str) -> Result<Shown<'a>, ExitStatus> {
    let problems: Vec<(&UnitReport, &irs::lower::ProblemInfo)> =
        units.iter().flat_map(|unit| unit.problems.iter().map(move |problem| (unit, problem))).collect();
    let (unit, problem) = match problems.as_slice() {
        [one] => *one,
        [] => {
            return Err(usage(
                "`--scenario` names a member of a problem, but the paths hold no problem file",
                "add the problem file (`.irsp`) to the paths",
            ))
        }
        several => {
            let names: Vec<String> = several.iter().map(|(_, problem)| format!("`{}`", problem.name)).collect();
            return Err(usage(
                &format!("`--scenario` needs exactly one problem, but the paths hold {}", names.join(", ")),
                "give only the problem file whose member you want (its domain is found as `irsc check` finds it)",
            ));
        }
    };
    let instance = task::matching_members(problem, Some(scenario))
        .map_err(|message| error_status(&message))?
        .first()
        .and_then(|&index| problem.instance_or_build(index))
        .ok_or_else(|| error_status(&format!("problem `{}` has no members", problem.name)))?;
    // The member is built here (unless the check built it), with its own errors.
    let instance = match instance {
        Ok(instance) => instance,
        Err(diags) => return Err(not_written(ctx, &diags)),
    };
    Ok(Shown {
        unit,
        member: Some((problem.name.as_str(), instance.member.clone())),
        graph: build::member(&unit.kg, &instance),
    })
}

/// The dump (preceded by `# domain NAME` when there are several graphs) or the triples.
fn text(shown: &[Shown<'_>], triples: bool) -> String {
    let mut text = String::new();
    for one in shown {
        if triples {
            for (head, relation, tail) in one.graph.triples() {
                text.push_str(&format!("{head}\t{relation}\t{tail}\n"));
            }
        } else {
            if shown.len() > 1 {
                text.push_str(&format!("# domain {}\n", one.unit.domain));
            }
            text.push_str(&one.graph.dump());
            if !text.ends_with('\n') && !text.is_empty() {
                text.push('\n');
            }
        }
    }
    text
}

/// `{"units": [{"domain", ["problem", "member",] "nodes", "edges"}, …]}` and a newline.
fn json(shown: &[Shown<'_>], diags: &[irs::diag::Diag]) -> Result<String, ExitStatus> {
    let units: Vec<UnitJson<'_>> = shown
        .iter()
        .map(|one| UnitJson {
            domain: &one.unit.domain,
            problem: one.member.as_ref().map(|(problem, _)| *problem),
            member: one.member.as_ref().map(|(_, member)| member.as_str()),
            graph: one.graph.json(),
        })
        .collect();
    let serialise = |failure: serde_json::Error| internal(&format!("cannot write the graph as JSON: {failure}"));
    let diagnostics = irs::diag::render::json_values(diags).map_err(serialise)?;
    let mut text = serde_json::to_string(&Document { units, diagnostics }).map_err(serialise)?;
    text.push('\n');
    Ok(text)
}

/// Reports the errors that keep the graph from being printed (status 1).
fn not_written(ctx: &Ctx, diags: &[irs::diag::Diag]) -> ExitStatus {
    let status = findings(ctx, diags);
    if ctx.format == Format::Human {
        err("the knowledge graph was not written because of the errors above\n");
    }
    status
}

fn error_status(message: &str) -> ExitStatus {
    error(message);
    ExitStatus::Error
}
