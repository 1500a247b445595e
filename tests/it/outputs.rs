//! Integration tests: the one rule for outputs (docs/reference/cli.md, "Outputs") across every
//! command that writes files: `-o FILE` is a file (a directory there is refused, with or
//! without `--force`; an existing file is replaced only with `--force`), `--out-dir DIR` is a
//! folder (a file there is refused), and `-o` on a command that writes several files points to
//! `--out-dir`. Every refusal exits 2 with its code and a help line and changes nothing. `irsc
//! learn` follows it too; `irsc rules diff` only prints.

use crate::cli::{root, Run, Sandbox};

/// The sandbox's entries with their contents (folders as `NAME/`), to see that nothing changed.
fn state(sandbox: &Sandbox) -> Vec<(String, String)> {
    sandbox
        .listing(".")
        .into_iter()
        .map(|name| {
            let path = sandbox.path(&name);
            if path.is_dir() {
                (format!("{name}/"), sandbox.listing(&name).join(","))
            } else {
                let text = sandbox.read(&name);
                (name, text)
            }
        })
        .collect()
}

fn assert_refused(sandbox: &Sandbox, args: &[&str], code: &str) -> Run {
    let before = state(sandbox);
    let run = sandbox.run(args);
    assert_eq!(run.code, 2, "{args:?}: {}", run.stderr);
    assert!(run.stderr.starts_with(&format!("error[{code} ")), "{args:?}: {}", run.stderr);
    assert!(run.stderr.contains("\nhelp: "), "{args:?}: {}", run.stderr);
    assert_eq!(state(sandbox), before, "{args:?} changed files");
    run
}

/// Every command's `-o FILE` (and `plan --plan-out FILE`): a directory is refused even with
/// `--force`, an existing file without it; with it the file is replaced.
#[test]
fn every_file_output_follows_the_rule() {
    let sandbox = Sandbox::new("outputs-files");
    let domain = root().join("domains/handover/domain.irsd").display().to_string();
    let problem = root().join("domains/handover/handover.irsp").display().to_string();
    let data = root().join("domains/handover/data/handover.jsonl").display().to_string();
    let scenario = "objects_at=nse";
    let commands: Vec<(&str, Vec<&str>, bool)> = vec![
        ("cpg", vec!["cpg", &domain, &problem, "--scenario", scenario, "-o"], true),
        ("merge", vec!["cpg", "merge", &data, "-o"], false),
        ("export", vec!["cpg", "export", &data, "--to", "csv", "-o"], false),
        ("kg", vec!["kg", &domain, "-o"], false),
        ("plan", vec!["plan", &domain, &problem, "--scenario", scenario, "--plan-out"], false),
        ("learn", vec!["learn", &data, "--learner", "rrl", "-o"], false),
    ];
    sandbox.write("dir/keep", "keep");
    for (name, args, resumable) in &commands {
        for force in [&[][..], &["--force"]] {
            let run = assert_refused(&sandbox, &[&args[..], &["dir"], force].concat(), "E0901");
            assert!(run.stderr.contains("`dir` is a directory, not a file"), "{name}: {}", run.stderr);
        }
        let file = format!("{name}.out");
        sandbox.write(&file, "old\n");
        let run = assert_refused(&sandbox, &[&args[..], &[file.as_str()]].concat(), "E0902");
        assert!(run.stderr.contains(&format!("`{file}` already exists")), "{name}: {}", run.stderr);
        assert_eq!(run.stderr.contains("--resume"), *resumable, "{name}: {}", run.stderr);
        let run = sandbox.run(&[&args[..], &[file.as_str(), "--force"]].concat());
        assert_eq!(run.code, 0, "{name}: {}", run.stderr);
        assert_ne!(sandbox.read(&file), "old\n", "{name}: replaced");
        // A new file needs no flag, and missing folders on its path are made.
        let fresh = format!("new-{name}/{name}.out");
        let run = sandbox.run(&[&args[..], &[fresh.as_str()]].concat());
        assert!(run.code == 0 && sandbox.path(&fresh).is_file(), "{name}: {}", run.stderr);
    }
}

/// `--out-dir DIR` names a folder: created when missing, refused when a file; `-o` on an export
/// that writes several files points to it. `-o FILE.csv` is a file, not a folder of that name.
#[test]
fn several_files_go_to_an_out_dir() {
    let sandbox = Sandbox::new("outputs-dirs");
    let domain = root().join("domains/handover/domain.irsd").display().to_string();
    let data = root().join("domains/handover/data/handover.jsonl").display().to_string();
    sandbox.write("file", "keep");
    for to in ["rrl", "kg"] {
        let run = assert_refused(&sandbox, &["cpg", "export", &data, "--to", to, "-o", "x.data"], "E0904");
        assert!(run.stderr.contains(&format!("`--to {to}` writes several files")), "{}", run.stderr);
        assert!(run.stderr.contains("--out-dir x.data"), "{}", run.stderr);
        assert_refused(&sandbox, &["cpg", "export", &data, "--to", to, "--out-dir", "file"], "E0903");
        let run = sandbox.run(&["cpg", "export", &data, "--to", to, "--out-dir", &format!("a/{to}")]);
        assert_eq!(run.code, 0, "{}", run.stderr);
        assert!(sandbox.listing(&format!("a/{to}")).len() > 1);
    }
    assert_refused(&sandbox, &["pddl", "export", &domain, "-o", "d.pddl"], "E0904");
    assert_refused(&sandbox, &["pddl", "export", &domain, "--out-dir", "file"], "E0903");
    let run = sandbox.run(&["cpg", "export", &data, "--to", "csv", "-o", "h.csv"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert!(sandbox.path("h.csv").is_file(), "`-o FILE.csv` writes the file");
    assert!(sandbox.read("h.csv").starts_with("id,task,"));
    // An out-dir is refreshed: the files of the same names are replaced, others left.
    sandbox.write("pddl/notes.txt", "mine");
    for _ in 0..2 {
        let run = sandbox.run(&["pddl", "export", &domain, "--out-dir", "pddl"]);
        assert_eq!(run.code, 0, "{}", run.stderr);
    }
    assert_eq!(sandbox.listing("pddl"), ["domain.pddl", "notes.txt"]);
}

/// `irsc learn` on the data of two tasks writes a rule file each, so only to an `--out-dir`; a
/// file of the same name already there stops the run before anything is written, unless
/// `--force`.
#[test]
fn learn_writes_one_file_per_task_to_an_out_dir_all_or_nothing() {
    let sandbox = Sandbox::new("outputs-learn");
    let handover = root().join("domains/handover/data/handover.jsonl").display().to_string();
    let serving = root().join("domains/serving/data/serving.jsonl").display().to_string();
    let learn = ["learn", handover.as_str(), serving.as_str(), "--learner", "rrl"];
    sandbox.write("file", "keep");
    let run = assert_refused(&sandbox, &[&learn[..], &["-o", "x.irs"]].concat(), "E0904");
    assert!(run.stderr.contains("`handover`, `serving`"), "{}", run.stderr);
    assert!(run.stderr.contains("--out-dir x.irs"), "{}", run.stderr);
    assert_refused(&sandbox, &[&learn[..], &["--out-dir", "file"]].concat(), "E0903");
    sandbox.write("rules/serving.irs", "mine\n");
    let run = assert_refused(&sandbox, &[&learn[..], &["--out-dir", "rules"]].concat(), "E0902");
    assert!(run.stderr.contains("serving.irs"), "{}", run.stderr);
    assert_eq!(sandbox.listing("rules"), ["serving.irs"], "nothing written beside the refused file");
    let run = sandbox.run(&[&learn[..], &["--out-dir", "rules", "--force"]].concat());
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert_eq!(sandbox.listing("rules"), ["handover.irs", "serving.irs"]);
    for task in ["handover", "serving"] {
        let text = sandbox.read(&format!("rules/{task}.irs"));
        assert!(text.starts_with(&format!("rules rrl_{task} for ")), "{task}: {text}");
    }
}
