//! Integration tests: the tutorial's files and the outputs it shows are what `irsc` really does.

use std::path::Path;
use std::process::{Command, Stdio};

const TUTORIAL: &str = "docs/tutorial/01-first-domain.md";

fn tutorial() -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join(TUTORIAL)).unwrap()
}

/// The fenced blocks with the given info string, in order.
fn blocks<'t>(markdown: &'t str, info: &str) -> Vec<&'t str> {
    let fence = format!("```{info}\n");
    let mut found = Vec::new();
    let mut rest = markdown;
    while let Some(start) = rest.find(&fence) {
        let body = &rest[start + fence.len()..];
        let end = body.find("```").unwrap();
        found.push(&body[..end]);
        rest = &body[end..];
    }
    found
}

/// The files the tutorial asks to save: "Save this as `PATH`:" followed by an `irs` block.
fn saved_files(markdown: &str) -> Vec<(String, String)> {
    let mut files = Vec::new();
    for (index, _) in markdown.match_indices("Save this as `") {
        let rest = &markdown[index + "Save this as `".len()..];
        let path = &rest[..rest.find('`').unwrap()];
        let body = blocks(rest, "irs")[0];
        files.push((path.to_string(), body.to_string()));
    }
    files
}

/// Runs irsc in `dir`; returns the exit code and what a terminal shows (stderr, then stdout).
fn irsc(dir: &Path, args: &[&str]) -> (i32, String) {
    let output = Command::new(env!("CARGO_BIN_EXE_irsc"))
        .args(args)
        .current_dir(dir)
        .env("NO_COLOR", "1")
        .env_remove("IRSC_FORMAT")
        .stdin(Stdio::null())
        .output()
        .unwrap();
    let shown = format!("{}{}", String::from_utf8_lossy(&output.stderr), String::from_utf8_lossy(&output.stdout));
    (output.status.code().unwrap_or(-1), shown)
}

#[test]
fn tutorial_one_shows_what_irsc_prints() {
    let markdown = tutorial();
    let files = saved_files(&markdown);
    assert_eq!(files.len(), 3, "the tutorial saves a domain, a problem and a rule file");
    let outputs = blocks(&markdown, "text");
    assert!(outputs.len() >= 5, "expected the check, misspelt check, hurried, formatted and fmt --check blocks");

    let dir = std::env::temp_dir().join(format!("irsc-it-tutorial-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    for (path, text) in &files {
        let path = dir.join(path);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(path, text).unwrap();
    }

    // The clean check.
    let (code, shown) = irsc(&dir, &["check", "toy"]);
    assert_eq!((code, shown.as_str()), (0, outputs[0]), "first `irsc check toy` output");

    // The misspelt constant in the second rule.
    let rules = std::fs::read_to_string(dir.join("toy/toy.irs")).unwrap();
    assert!(rules.contains("init on(shelf, o)"), "the tutorial misspells `shelf` in `init on(shelf, o)`");
    std::fs::write(dir.join("toy/toy.irs"), rules.replacen("init on(shelf, o)", "init on(shelv, o)", 1)).unwrap();
    let (code, shown) = irsc(&dir, &["check", "toy"]);
    assert_eq!((code, shown.as_str()), (1, outputs[1]), "`irsc check toy` output with `shelv`");
    std::fs::write(dir.join("toy/toy.irs"), rules).unwrap();

    // The hurried `pick` action, formatted.
    let domain = std::fs::read_to_string(dir.join("toy/domain.irsd")).unwrap();
    let canonical = outputs[3];
    assert!(domain.contains(canonical), "the domain holds the canonical `pick` action");
    std::fs::write(dir.join("toy/domain.irsd"), domain.replacen(canonical, outputs[2], 1)).unwrap();
    let (code, shown) = irsc(&dir, &["fmt", "toy/domain.irsd"]);
    assert_eq!((code, shown), (0, domain.clone()), "`irsc fmt` restores the canonical domain");
    let (code, shown) = irsc(&dir, &["fmt", "--check", "toy"]);
    assert_eq!((code, shown.as_str()), (1, outputs[4]), "`irsc fmt --check toy` output");

    let _ = std::fs::remove_dir_all(&dir);
}

/// Runs the `irsc` commands of a `sh` block in `dir` (each must succeed) and returns what the
/// last one printed, each line passed through `normalise` (run times differ from run to run).
fn run_block(dir: &Path, block: &str, normalise: impl Fn(&str) -> String) -> String {
    let mut shown = String::new();
    for line in block.lines() {
        let args: Vec<&str> = line.split_whitespace().collect();
        assert_eq!(args[0], "irsc", "{line}");
        let (code, output) = irsc(dir, &args[1..]);
        assert_eq!(code, 0, "`{line}`: {output}");
        shown = output.lines().map(|line| normalise(line) + "\n").collect();
    }
    shown
}

/// Tutorial 2's commands, run on tutorial 1's files: each `sh` block's last command prints what
/// the `text` block after it shows (a block starting at `plan for` shows the end of the output).
/// Search times differ from run to run, so `generated, T s` is compared as `generated, 0.000 s`.
#[test]
fn tutorial_two_shows_what_irsc_prints() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let markdown = std::fs::read_to_string(root.join("docs/tutorial/02-planning.md")).unwrap();
    let commands = blocks(&markdown, "sh");
    let outputs = blocks(&markdown, "text");
    assert_eq!((commands.len(), outputs.len()), (5, 5), "five commands, each with its output");

    let dir = std::env::temp_dir().join(format!("irsc-it-tutorial2-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    for (path, text) in saved_files(&tutorial()) {
        let path = dir.join(path);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(path, text).unwrap();
    }
    let seconds = |line: &str| match line.rfind("generated, ") {
        Some(at) if line.ends_with(" s") => format!("{}generated, 0.000 s", &line[..at]),
        _ => line.to_string(),
    };
    for (block, expected) in commands.iter().zip(&outputs) {
        let shown = run_block(&dir, block, seconds);
        if expected.starts_with("plan for") {
            assert!(shown.ends_with(expected), "`{block}` shows:\n{shown}\nnot:\n{expected}");
        } else {
            assert_eq!(shown, *expected, "`{block}`");
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// Tutorial 3's commands, run on copies of the bundled serving files: each `sh` block's commands
/// succeed and the last one prints what the `text` block after it shows (run times compared as
/// `in 0.00 s`), the row excerpt agrees with the generated row field by field, and the merged
/// shards equal the whole file. The first `sh` block (copying the files) is done by the test.
#[test]
fn tutorial_three_shows_what_irsc_prints() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let markdown = std::fs::read_to_string(root.join("docs/tutorial/03-dataset.md")).unwrap();
    let commands = blocks(&markdown, "sh");
    let outputs = blocks(&markdown, "text");
    assert_eq!((commands.len(), outputs.len()), (5, 4), "a copy, then four commands with outputs");

    let dir = std::env::temp_dir().join(format!("irsc-it-tutorial3-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("serving")).unwrap();
    for file in ["domain.irsd", "serving.irsp"] {
        std::fs::copy(root.join("domains/serving").join(file), dir.join("serving").join(file)).unwrap();
    }
    let seconds = |line: &str| match (line.find(" in "), line.find(" s")) {
        (Some(at), Some(end)) if line.starts_with("wrote ") && end > at => {
            format!("{} in 0.00 s{}", &line[..at], &line[end + 2..])
        }
        _ => line.to_string(),
    };
    for (block, expected) in commands[1..].iter().zip(&outputs) {
        let shown = run_block(&dir, block, seconds);
        let expected: String = expected.lines().map(|line| seconds(line) + "\n").collect();
        assert_eq!(shown, expected, "`{block}`");
    }
    let whole = std::fs::read_to_string(dir.join("serving.jsonl")).unwrap();
    assert_eq!(std::fs::read_to_string(dir.join("merged.jsonl")).unwrap(), whole, "merged shards");

    let excerpt: serde_json::Value = serde_json::from_str(blocks(&markdown, "json")[0]).unwrap();
    let id = excerpt["id"].as_str().unwrap();
    let row: serde_json::Value = whole
        .lines()
        .map(|line| serde_json::from_str::<serde_json::Value>(line).unwrap())
        .find(|row| row["id"] == id)
        .unwrap();
    for (key, value) in excerpt.as_object().unwrap() {
        if key == "features" {
            for (name, value) in value.as_object().unwrap() {
                assert_eq!(&row["features"][name], value, "feature `{name}`");
            }
        } else {
            assert_eq!(&row[key], value, "`{key}`");
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}
