//! The command line's contract across commands (issue 10 §4): JSON on stdout for every command
//! and outcome, every code explainable, help texts with examples and exit statuses, warnings
//! where nothing happens, and one style of IO error.

use std::collections::BTreeSet;

use crate::cli::{root, run_in, Run, Sandbox, JSON_KEYS};

const DOMAIN: &str = "domains/serving/domain.irsd";
const PROBLEM: &str = "domains/serving/serving.irsp";

/// A sandbox holding the bundled serving task.
fn serving(name: &str) -> Sandbox {
    let sandbox = Sandbox::new(name);
    sandbox.copy(DOMAIN);
    sandbox.copy(PROBLEM);
    sandbox.copy("rules/serving.irs");
    sandbox
}

fn show(run: &Run) -> String {
    format!("exit {}\n--- stdout\n{}--- stderr\n{}", run.code, run.stdout, run.stderr)
}

/// stdout parsed as one JSON document.
fn json(run: &Run) -> serde_json::Value {
    serde_json::from_str(&run.stdout).unwrap_or_else(|failure| panic!("stdout is not JSON ({failure}):\n{}", show(run)))
}

/// A diagnostic object, placed or not (src/diag/render.rs), has every key and a registered code.
fn assert_diag(entry: &serde_json::Value) {
    for key in JSON_KEYS {
        assert!(entry.get(key).is_some(), "missing key `{key}` in {entry}");
    }
    let code = entry["code"].as_str().unwrap();
    assert!(irs::registry::lookup(code).is_some(), "unregistered code {code} in {entry}");
}

/// A failure under `--format json`: the document `{"exit": N, "diagnostics": [...]}` on stdout,
/// with the status it reports equal to the process's.
fn assert_failure_document(run: &Run, status: i32, code: &str) -> serde_json::Value {
    assert_eq!(run.code, status, "{}", show(run));
    let document = json(run);
    assert_eq!(document["exit"], status, "{}", show(run));
    let diagnostics = document["diagnostics"].as_array().unwrap_or_else(|| panic!("no diagnostics: {}", show(run)));
    assert!(!diagnostics.is_empty(), "{}", show(run));
    diagnostics.iter().for_each(assert_diag);
    assert_eq!(diagnostics[0]["code"], code, "{}", show(run));
    document
}

#[test]
fn every_command_prints_json_for_every_outcome() {
    let sandbox = serving("contract-json");
    sandbox.write("broken.irs", "rules broken for serving\nrule r: use\n");
    sandbox.write("bad.plan", "(pick pr2R obj0)\npick pr2R obj1\n");
    let json_run = |args: &[&str]| {
        let mut all = vec!["--format", "json"];
        all.extend_from_slice(args);
        sandbox.run(&all)
    };

    // check: the array of diagnostics, or the failure document.
    let run = json_run(&["check", DOMAIN]);
    assert_eq!(run.code, 0, "{}", show(&run));
    assert!(json(&run).is_array());
    assert_failure_document(&json_run(&["check", "missing.irs"]), 2, "E0410");
    assert_failure_document(&json_run(&["check", "--frobnicate"]), 2, "E0412");

    // fmt: a document of the files, the array of syntax errors, the failure document.
    let run = json_run(&["fmt", "rules/serving.irs"]);
    assert_eq!(run.code, 0, "{}", show(&run));
    assert_eq!(json(&run)["files"][0]["file"], "rules/serving.irs", "{}", show(&run));
    let run = json_run(&["fmt", "broken.irs"]);
    assert_eq!(run.code, 1, "{}", show(&run));
    json(&run).as_array().unwrap().iter().for_each(assert_diag);
    assert_failure_document(&json_run(&["fmt", "missing.irs"]), 2, "E0410");

    // explain: the entry, or the failure document.
    assert_eq!(json(&json_run(&["explain", "E0401"]))["name"], "unknown-domain");
    assert_failure_document(&json_run(&["explain", "E9999"]), 2, "E0412");

    // kg: the graph with its warnings, or the failure document with the errors.
    let run = json_run(&["kg", DOMAIN]);
    assert_eq!(run.code, 0, "{}", show(&run));
    let document = json(&run);
    assert!(document["units"].is_array() && document["diagnostics"].is_array(), "{}", show(&run));
    // (The file's only rule does not parse: its syntax error, and no `empty-rule-file` beside it.)
    let document = assert_failure_document(&json_run(&["kg", "broken.irs", "--domain", DOMAIN]), 1, "E0001");
    assert!(!document["diagnostics"].as_array().unwrap().iter().any(|diag| diag["code"] == "W0206"));
    assert_failure_document(&json_run(&["kg", "missing.irsd"]), 2, "E0410");

    // validate: a plan line that is not a step is a validation object with its diagnostic.
    let run = json_run(&["validate", DOMAIN, PROBLEM, "bad.plan"]);
    assert_eq!(run.code, 1, "{}", show(&run));
    let document = json(&run);
    assert_eq!(document["valid"], false, "{}", show(&run));
    assert_eq!(document["code"], "E0732", "{}", show(&run));
    let diag = &document["diagnostics"][0];
    assert_diag(diag);
    assert_eq!((diag["file"].as_str(), diag["line"].as_u64()), (Some("bad.plan"), Some(2)), "{}", show(&run));
    assert_failure_document(&json_run(&["validate", DOMAIN, PROBLEM, "missing.plan"]), 2, "E0410");
    assert_failure_document(&json_run(&["validate", "domains/serving", PROBLEM, "bad.plan"]), 2, "E0406");

    // pddl export: the files written, or the failure document.
    let run = json_run(&["pddl", "export", DOMAIN, "--out-dir", "out"]);
    assert_eq!(run.code, 0, "{}", show(&run));
    assert_eq!(json(&run)["domain"], "out/domain.pddl", "{}", show(&run));
    assert_failure_document(&json_run(&["pddl", "export", "missing.irsd", "--out-dir", "out"]), 2, "E0410");
    assert_failure_document(&json_run(&["pddl", "export", DOMAIN, "-o", "x.pddl"]), 2, "E0904");

    // cpg and its subcommands.
    assert_failure_document(&json_run(&["cpg", "missing.irsd", PROBLEM, "-o", "d.jsonl"]), 2, "E0410");
    assert_failure_document(&json_run(&["cpg", "export", "missing.jsonl", "--to", "csv", "-o", "d.csv"]), 2, "E0410");
    assert_failure_document(&json_run(&["cpg", "merge", "missing.jsonl", "-o", "m.jsonl"]), 2, "E0410");
    sandbox.write("rows.jsonl", "not a row\n");
    let run = json_run(&["cpg", "export", "rows.jsonl", "--to", "csv", "-o", "d.csv"]);
    assert_failure_document(&run, 1, "E0601");

    // A command line clap rejects, with the format from the environment.
    let run = run_in(&sandbox.path(""), &["cpg", "--jobs", "many"], &[("IRSC_FORMAT", "json")]);
    assert_failure_document(&run, 2, "E0412");
    let run = run_in(&sandbox.path(""), &["frobnicate"], &[("IRSC_FORMAT", "json")]);
    assert_failure_document(&run, 2, "E0412");
}

/// Every `code: "…"` of a `Code` static under src/, with the name beside it.
fn declared_codes() -> Vec<(String, String)> {
    let mut codes = Vec::new();
    for path in crate::common::rust_files(&[root().join("src")]) {
        let text = std::fs::read_to_string(&path).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        for (index, line) in lines.iter().enumerate() {
            let Some(code) = line.trim().strip_prefix("code: \"").and_then(|rest| rest.strip_suffix("\",")) else {
                continue;
            };
            let name = lines
                .get(index + 1)
                .and_then(|next| next.trim().strip_prefix("name: \""))
                .and_then(|rest| rest.strip_suffix("\","))
                .unwrap_or_else(|| panic!("{}: `code: \"{code}\"` without a name after it", path.display()));
            codes.push((code.to_owned(), name.to_owned()));
        }
    }
    codes
}

#[test]
fn every_code_is_explainable_by_code_and_by_name() {
    let codes = declared_codes();
    // The registry's own tests declare a test code; every other declaration is a real code.
    let real: Vec<&(String, String)> = codes.iter().filter(|(code, _)| code != "E0999").collect();
    assert!(real.len() > 80, "only {} codes found", real.len());
    let sandbox = Sandbox::new("contract-explain");
    for (code, name) in real {
        for wanted in [code, name] {
            let run = sandbox.run(&["explain", wanted]);
            assert_eq!(run.code, 0, "irsc explain {wanted}: {}", show(&run));
            assert!(run.stdout.starts_with(&format!("{code} {name} ")), "irsc explain {wanted}: {}", show(&run));
        }
    }
}

/// Codes written inside the text of messages and help lines (`see E0401`, `warning W0301`).
#[test]
fn codes_named_in_texts_exist() {
    let mut named = BTreeSet::new();
    for path in crate::common::rust_files(&[root().join("src")]) {
        let text = std::fs::read_to_string(&path).unwrap();
        let bytes = text.as_bytes();
        for (at, window) in bytes.windows(5).enumerate() {
            let letter = window[0];
            let digits = &window[1..];
            let before = at.checked_sub(1).and_then(|i| bytes.get(i)).copied().unwrap_or(b' ');
            let after = bytes.get(at + 5).copied().unwrap_or(b' ');
            // `E0701–E0709` names a range, whose end need not be a code.
            let range_end = text.get(..at).is_some_and(|head| head.ends_with('–') || head.ends_with('-'));
            if (letter == b'E' || letter == b'W')
                && !range_end
                && digits.iter().all(u8::is_ascii_digit)
                && !before.is_ascii_alphanumeric()
                && !after.is_ascii_alphanumeric()
            {
                named.insert(String::from_utf8_lossy(window).into_owned());
            }
        }
    }
    let unknown: Vec<&String> =
        named.iter().filter(|code| *code != "E0999" && irs::registry::lookup(code).is_none()).collect();
    assert!(unknown.is_empty(), "codes named in src/ but not registered: {unknown:?}");
}

#[test]
fn help_describes_the_tool_and_every_command_has_an_example_and_exit_statuses() {
    let sandbox = Sandbox::new("contract-help");
    let run = sandbox.run(&["--help"]);
    assert_eq!(run.code, 0);
    for word in ["plans", "validates", "PDDL", "dataset"] {
        assert!(run.stdout.contains(word), "`irsc --help` does not mention {word}: {}", run.stdout);
    }
    for help in [&["help"][..], &["help", "check"], &["help", "cpg", "export"]] {
        let run = sandbox.run(help);
        assert_eq!(run.code, 0, "irsc {help:?}: {}", show(&run));
        assert!(run.stdout.contains("Usage:"), "{}", show(&run));
    }
    let commands: &[&[&str]] = &[
        &["check"],
        &["fmt"],
        &["explain"],
        &["kg"],
        &["validate"],
        &["pddl", "export"],
        &["cpg"],
        &["cpg", "export"],
        &["cpg", "merge"],
    ];
    for command in commands {
        let mut args = command.to_vec();
        args.push("--help");
        let run = sandbox.run(&args);
        assert_eq!(run.code, 0, "{}", show(&run));
        assert!(run.stdout.contains("Example:\n  irsc "), "irsc {command:?} --help has no example:\n{}", run.stdout);
        assert!(
            run.stdout.contains("Exit status: 0 "),
            "irsc {command:?} --help has no exit statuses:\n{}",
            run.stdout
        );
    }
    for command in ["check", "validate", "pddl"] {
        let run = sandbox.run(&[command, "--help"]);
        assert!(run.stdout.contains(".pddl"), "irsc {command} --help does not name `.pddl` inputs:\n{}", run.stdout);
    }
}

#[test]
fn a_folder_without_files_and_a_rule_file_without_rules_are_warnings() {
    let sandbox = serving("contract-nothing");
    std::fs::create_dir_all(sandbox.path("empty")).unwrap();
    let run = sandbox.run(&["check", "empty"]);
    assert_eq!(run.code, 0, "{}", show(&run));
    assert!(run.stderr.contains("W0414 no-files-to-check"), "{}", show(&run));
    assert!(run.stderr.contains("no files to check in `empty`"), "{}", show(&run));
    assert!(run.stderr.contains("help: "), "{}", show(&run));
    assert_eq!(sandbox.run(&["check", "empty", "--deny-warnings"]).code, 1);

    sandbox.write("rules/none.irs", "rules none for serving\n");
    let run = sandbox.run(&["--format", "json", "check", "rules/none.irs"]);
    assert_eq!(run.code, 0, "{}", show(&run));
    let diags = json(&run);
    let warning = diags.as_array().unwrap().iter().find(|diag| diag["code"] == "W0206");
    let warning = warning.unwrap_or_else(|| panic!("no W0206: {}", show(&run)));
    assert_eq!((warning["file"].as_str(), warning["line"].as_u64()), (Some("rules/none.irs"), Some(1)));
    assert!(warning["help"].is_string());

    // A file whose only rule does not parse has its syntax error, not also "no rules".
    sandbox.write("rules/broken.irs", "rules broken for serving\n\nrule r: use tray\n  when init on(\n");
    let run = sandbox.run(&["--format", "json", "check", "rules/broken.irs"]);
    assert_eq!(run.code, 1, "{}", show(&run));
    let codes: Vec<String> =
        json(&run).as_array().unwrap().iter().map(|diag| diag["code"].as_str().unwrap_or("").to_string()).collect();
    assert!(codes.iter().any(|code| code.starts_with('E')), "{codes:?}");
    assert!(!codes.iter().any(|code| code == "W0206"), "{codes:?}");
}

#[test]
fn plan_file_errors_carry_the_plan_file_and_line() {
    let sandbox = serving("contract-plan-line");
    sandbox.write("bad.plan", "; a comment\n(pick pr2R obj0)\npick pr2R obj1\n");
    let run = sandbox.run(&["validate", DOMAIN, PROBLEM, "bad.plan"]);
    assert_eq!(run.code, 1, "{}", show(&run));
    assert!(run.stderr.contains("E0732 plan-line-malformed"), "{}", show(&run));
    assert!(run.stderr.contains("[bad.plan:3:1]"), "{}", show(&run));
    assert!(run.stdout.starts_with("plan invalid for `"), "{}", show(&run));
    assert!(run.stdout.contains("bad.plan:line 3:"), "{}", show(&run));
}

#[test]
fn io_errors_have_one_style_with_a_code() {
    let sandbox = serving("contract-io");
    sandbox.write("bad.plan", "(pick pr2R obj0)\n");
    let runs = [
        sandbox.run(&["check", "missing.irs"]),
        sandbox.run(&["fmt", "missing.irs"]),
        sandbox.run(&["kg", "missing.irs"]),
        sandbox.run(&["validate", DOMAIN, PROBLEM, "missing.plan"]),
        sandbox.run(&["validate", "missing.irsd", PROBLEM, "bad.plan"]),
        sandbox.run(&["pddl", "export", "missing.irsd", "--out-dir", "out"]),
        sandbox.run(&["cpg", "merge", "missing.jsonl", "-o", "m.jsonl"]),
    ];
    for run in &runs {
        assert_eq!(run.code, 2, "{}", show(run));
        assert!(run.stderr.starts_with("error[E0410 cannot-read]: cannot "), "{}", show(run));
        assert!(run.stderr.contains("`missing."), "{}", show(run));
        assert!(!run.stderr.contains("os error"), "{}", show(run));
    }
}

/// One run per documented status of each command whose statuses need no long search.
#[test]
fn the_documented_exit_statuses_happen() {
    let sandbox = serving("contract-status");
    sandbox.write("broken.irs", "rules broken for serving\nrule r: use\n");
    sandbox
        .write("ugly.irs", "rules ugly for serving\nrule r : use tray\n  when   count(item) >= 3\n  confidence 0.9\n");
    sandbox.write("bad.plan", "(frobnicate)\n");
    let cases: &[(&[&str], i32)] = &[
        (&["check", DOMAIN], 0),
        (&["check", "broken.irs", "--domain", DOMAIN], 1),
        (&["check", "missing.irs"], 2),
        (&["fmt", "rules/serving.irs"], 0),
        (&["fmt", "--check", "ugly.irs"], 1),
        (&["fmt", "--check", "--write", "ugly.irs"], 2),
        (&["explain", "E0401"], 0),
        (&["explain", "nothing-like-it"], 2),
        (&["kg", DOMAIN], 0),
        (&["kg", "broken.irs", "--domain", DOMAIN], 1),
        (&["kg", DOMAIN, "--triples", "--format", "json"], 2),
        (&["validate", DOMAIN, PROBLEM, "bad.plan"], 1),
        (&["validate", DOMAIN, PROBLEM, "bad.plan", "--scenario", "n=99999"], 2),
        (&["pddl", "export", DOMAIN, "--out-dir", "out"], 0),
        (&["pddl", "export", DOMAIN, PROBLEM, "-o", "x"], 2),
        (&["cpg", "merge", "missing.jsonl", "-o", "m.jsonl"], 2),
        (&["help"], 0),
        (&["--version"], 0),
        (&[], 2),
    ];
    for (args, status) in cases {
        let run = sandbox.run(args);
        assert_eq!(run.code, *status, "irsc {args:?}: {}", show(&run));
    }
}
