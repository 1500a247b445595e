//! `irsc fmt`: print, check or rewrite files in the canonical style.

use std::path::PathBuf;

use irs::driver;
use irs::fmt::{format_source, FmtError};

use crate::cli::{driver_error, err, finish, internal, json_document, out, Ctx, ExitStatus, Format};

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Files or directories (walked recursively for *.irsd, *.irsp, *.irs).
    #[arg(value_name = "PATH", required = true)]
    pub paths: Vec<PathBuf>,

    /// Print nothing formatted; exit with status 1 and list the files that would change.
    #[arg(long, conflicts_with = "write")]
    pub check: bool,

    /// Rewrite the files that are not formatted (atomically; formatted files are not touched).
    #[arg(long)]
    pub write: bool,
}

pub fn run(ctx: &Ctx, args: Args) -> ExitStatus {
    finish(run_inner(ctx, args))
}

/// One file and its formatted text.
struct Formatted {
    input: driver::Input,
    text: String,
}

impl Formatted {
    fn changed(&self) -> bool {
        *self.input.file.text != *self.text
    }
}

fn run_inner(ctx: &Ctx, args: Args) -> Result<ExitStatus, ExitStatus> {
    let loaded = driver::load(&args.paths).map_err(|failure| driver_error(&failure))?;
    let mut diags = loaded.diags;
    let mut unsound = Vec::new();
    let mut formatted = Vec::new();
    for input in loaded.inputs {
        match format_source(&input.file, input.kind) {
            Ok(text) => formatted.push(Formatted { input, text }),
            Err(FmtError::Syntax(found)) => diags.extend(found),
            Err(FmtError::Unsound { detail, .. }) => unsound.push((input.file.path.clone(), detail)),
        }
    }
    // Nothing is written or printed unless every file formatted cleanly: a half-applied
    // `--write` over a tree is harder to reason about than none.
    if !unsound.is_empty() {
        let reasons: Vec<String> = unsound
            .iter()
            .map(|(path, detail)| {
                format!("formatting `{path}` would change its meaning ({detail}); this is a bug in irsc")
            })
            .collect();
        if ctx.format == Format::Human {
            err(&format!("internal error: {}\nnothing was written\n", reasons.join("\ninternal error: ")));
            return Ok(ExitStatus::Error);
        }
        return Ok(internal(&reasons.join("; ")));
    }
    if !diags.is_empty() {
        irs::diag::sort_and_dedup(&mut diags);
        let rendered = ctx.render_diags(&diags)?;
        match ctx.format {
            Format::Human => err(&rendered),
            Format::Json => out(&rendered)?,
        }
        if args.write {
            err("nothing was written\n");
        }
        return Ok(ExitStatus::Findings);
    }
    let status = if args.check {
        check(ctx, &formatted)
    } else if args.write {
        write(ctx, &formatted)
    } else {
        print(ctx, &formatted)
    }?;
    if ctx.format == Format::Json {
        let mode = if args.check {
            "check"
        } else if args.write {
            "write"
        } else {
            "print"
        };
        let files: Vec<serde_json::Value> = formatted
            .iter()
            .map(|file| {
                let (path, changed) = (&file.input.file.path, file.changed());
                if mode == "print" {
                    serde_json::json!({ "file": path, "changed": changed, "formatted": &*file.text })
                } else {
                    serde_json::json!({ "file": path, "changed": changed })
                }
            })
            .collect();
        json_document(&serde_json::json!({ "mode": mode, "files": files }))?;
    }
    Ok(status)
}

fn print(ctx: &Ctx, formatted: &[Formatted]) -> Result<ExitStatus, ExitStatus> {
    let mut text = String::new();
    if let [only] = formatted {
        text.push_str(&only.text);
    } else {
        for (index, file) in formatted.iter().enumerate() {
            if index > 0 {
                text.push('\n');
            }
            text.push_str(&format!("==> {} <==\n", file.input.file.path));
            text.push_str(&file.text);
        }
    }
    human(ctx, &text)?;
    Ok(ExitStatus::Clean)
}

/// The human summary on stdout; in json format the document replaces it.
fn human(ctx: &Ctx, text: &str) -> Result<(), ExitStatus> {
    match ctx.format {
        Format::Human => out(text),
        Format::Json => Ok(()),
    }
}

fn check(ctx: &Ctx, formatted: &[Formatted]) -> Result<ExitStatus, ExitStatus> {
    let mut text = String::new();
    let mut changed = 0;
    for file in formatted.iter().filter(|file| file.changed()) {
        changed += 1;
        text.push_str(&format!("would reformat {}\n", file.input.file.path));
        text.push_str(&first_difference(&file.input.file.path, &file.input.file.text, &file.text));
    }
    if changed == 0 {
        text.push_str(&format!("{} already formatted\n", driver::plural(formatted.len(), "file")));
        human(ctx, &text)?;
        return Ok(ExitStatus::Clean);
    }
    text.push_str(&format!(
        "{} would be reformatted, {} already formatted\n",
        driver::plural(changed, "file"),
        formatted.len() - changed
    ));
    human(ctx, &text)?;
    Ok(ExitStatus::Findings)
}

fn write(ctx: &Ctx, formatted: &[Formatted]) -> Result<ExitStatus, ExitStatus> {
    let mut text = String::new();
    let mut changed = 0;
    for file in formatted.iter().filter(|file| file.changed()) {
        let Some(disk) = &file.input.disk else {
            continue;
        };
        driver::write_atomically(disk, file.text.as_bytes()).map_err(|failure| driver_error(&failure))?;
        changed += 1;
        text.push_str(&format!("reformatted {}\n", file.input.file.path));
    }
    text.push_str(&format!(
        "{} reformatted, {} already formatted\n",
        driver::plural(changed, "file"),
        formatted.len() - changed
    ));
    human(ctx, &text)?;
    Ok(ExitStatus::Clean)
}

/// A unified-diff-like excerpt: the first line where the file and its formatted text differ.
fn first_difference(path: &str, old: &str, new: &str) -> String {
    let old_lines: Vec<&str> = old.split_inclusive('\n').collect();
    let new_lines: Vec<&str> = new.split_inclusive('\n').collect();
    let at = old_lines.iter().zip(&new_lines).take_while(|(a, b)| a == b).count();
    let show = |line: Option<&&str>| match line {
        Some(line) if line.ends_with('\n') => line.trim_end_matches('\n').to_string(),
        Some(line) => format!("{line}\n\\ no newline at end of file"),
        None => "\\ end of file".to_string(),
    };
    format!(
        "--- {path}\n+++ {path} (formatted)\n@@ line {} @@\n-{}\n+{}\n",
        at + 1,
        show(old_lines.get(at)),
        show(new_lines.get(at))
    )
}
