//! Hostile inputs (issue 10): every input costs work bounded by its size, limits are stated
//! errors, and the mistakes a new user makes on the command line are usage errors that say so.

use crate::cli::Sandbox;

const SERVING_DOMAIN: &str = "domains/serving/domain.irsd";
const SERVING_PROBLEM: &str = "domains/serving/serving.irsp";

/// The serving task with its `param n in 1..5` line replaced.
fn serving_with(sandbox: &Sandbox, n_line: &str) {
    sandbox.copy(SERVING_DOMAIN);
    let problem = sandbox.copy(SERVING_PROBLEM);
    assert!(problem.contains("param n in 1..5"));
    sandbox.write(SERVING_PROBLEM, problem.replace("param n in 1..5", n_line));
}

#[test]
fn a_deep_type_chain_checks() {
    // Its subtype closure alone had 50 million entries; it is not stored any more.
    let sandbox = Sandbox::new("chain");
    let mut text = String::from("domain chain\ntype t0\n");
    for i in 1..10_000 {
        text.push_str(&format!("type t{i}: t{}\n", i - 1));
    }
    text.push_str("constant c: t9999\npredicate p(x: t0)\naction a(x: t0)\n  pre p(x)\n  eff not p(x)\n");
    sandbox.write("chain.irsd", text);
    let run = sandbox.run(&["check", "chain.irsd"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert!(run.stdout.contains("10000 types"), "{}", run.stdout);
    // Within 1 GiB of address space (the closure alone took 3.8 GB).
    #[cfg(unix)]
    {
        let script = format!("ulimit -v 1048576 && exec '{}' check chain.irsd", env!("CARGO_BIN_EXE_irsc"));
        let output = std::process::Command::new("sh")
            .args(["-c", &script])
            .current_dir(sandbox.path(""))
            .env("NO_COLOR", "1")
            .output()
            .unwrap();
        assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    }
}

#[test]
fn diagnostics_are_capped_per_file_with_a_closing_count() {
    let sandbox = Sandbox::new("cap");
    let broken = "predicate p(x: \n".repeat(5_000);
    sandbox.write("broken.irsd", format!("domain broken\n{broken}"));
    let run = sandbox.run(&["check", "broken.irsd"]);
    assert_eq!(run.code, 1);
    assert!(run.stderr.len() < 1 << 20, "{} bytes of diagnostics", run.stderr.len());
    assert_eq!(run.stderr.matches("E0001 syntax-error").count(), irs::diag::SHOWN_PER_FILE, "the first ones are shown");
    assert!(run.stderr.contains("E0408 diagnostics-omitted"), "{}", &run.stderr[run.stderr.len() - 2000..]);
    assert!(run.stderr.contains("and 4,800 more errors in this file"), "{}", &run.stderr[run.stderr.len() - 2000..]);
    // The summary still counts every error.
    assert!(run.stdout.contains("5000 errors") || run.stdout.contains("5,000 errors"), "{}", run.stdout);
    let json = sandbox.run(&["--format", "json", "check", "broken.irsd"]);
    let entries: Vec<serde_json::Value> = serde_json::from_str(&json.stdout).unwrap();
    assert_eq!(entries.len(), irs::diag::SHOWN_PER_FILE + 1);
    assert_eq!(entries.last().unwrap()["code"], "E0408");
}

#[test]
fn a_long_line_is_cut_around_the_span() {
    let sandbox = Sandbox::new("longline");
    let line = format!("type {} ! {}", "a".repeat(100_000), "b".repeat(100_000));
    sandbox.write("long.irsd", format!("domain long\n{line}\n"));
    let run = sandbox.run(&["check", "long.irsd"]);
    assert_eq!(run.code, 1, "{}", run.stderr);
    assert!(run.stderr.contains("E0001 syntax-error"), "{}", run.stderr);
    assert!(run.stderr.contains("[long.irsd:2:100007]"), "the real line and column: {}", run.stderr);
    assert!(run.stderr.len() < 2_000, "{} bytes for one diagnostic", run.stderr.len());
}

#[cfg(unix)]
#[test]
fn an_endless_file_is_read_up_to_the_size_limit() {
    let sandbox = Sandbox::new("zero");
    std::os::unix::fs::symlink("/dev/zero", sandbox.path("domain.irsd")).unwrap();
    let run = sandbox.run(&["check", "domain.irsd"]);
    assert_eq!(run.code, 1, "{}", run.stderr);
    assert!(run.stderr.contains("E0405 file-too-large"), "{}", run.stderr);
}

#[test]
fn a_file_over_the_size_limit_is_skipped_with_its_code() {
    let sandbox = Sandbox::new("large");
    let padding = "# padding\n".repeat(irs::driver::MAX_FILE_BYTES / 10 + 1);
    sandbox.write("big.irsd", format!("domain big\n{padding}"));
    sandbox.write("small.irsd", "domain small\ntype t\n");
    let run = sandbox.run(&["check", "big.irsd", "small.irsd"]);
    assert_eq!(run.code, 1);
    assert!(run.stderr.contains("E0405 file-too-large"), "{}", run.stderr);
    assert!(run.stdout.contains("domain `small`"), "the other file is checked: {}", run.stdout);
}

#[test]
fn domain_lookup_skips_siblings_for_other_domains() {
    // A sibling domain whose header names another domain is not parsed: its syntax error
    // (which parsing it whole would find and keep) is never seen, whatever follows it.
    let sandbox = Sandbox::new("sibling");
    serving_with(&sandbox, "param n in 1..2");
    sandbox.write("domains/serving/other.irsd", "domain other\ntype t\n@@@ broken\n");
    let run = sandbox.run(&["check", SERVING_PROBLEM]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert!(!run.stderr.contains("E0001"), "{}", run.stderr);
    // Its name is still known for the did-you-mean of a wrong domain name.
    sandbox.write("domains/serving/p.irsp", "problem p for othr\n");
    let run = sandbox.run(&["check", "domains/serving/p.irsp"]);
    assert!(run.stderr.contains("did you mean `other`?"), "{}", run.stderr);
}

#[test]
fn lone_carriage_returns_are_line_breaks() {
    let sandbox = Sandbox::new("cr");
    sandbox.write("d.irsd", "# a domain\rdomain d\rtype t\rconstant c: u\r");
    let run = sandbox.run(&["check", "d.irsd"]);
    assert_eq!(run.code, 1, "the unknown type is found: {}", run.stderr);
    assert!(run.stderr.contains("E0101") && run.stderr.contains("[d.irsd:4:13]"), "{}", run.stderr);
}

#[test]
fn a_problem_for_another_domain_is_one_error() {
    let sandbox = Sandbox::new("mismatch");
    sandbox.copy(SERVING_PROBLEM);
    sandbox.copy("domains/pouring/domain.irsd");
    let run = sandbox.run(&["plan", "domains/pouring/domain.irsd", SERVING_PROBLEM]);
    assert_eq!(run.code, 1, "{}", run.stderr);
    assert_eq!(run.stderr.matches("E0").count(), 1, "one diagnostic: {}", run.stderr);
    assert!(run.stderr.contains("E0403 domain-mismatch"), "{}", run.stderr);
    assert!(
        run.stderr.contains("file is for domain `serving` but the domain file declares `pouring`"),
        "{}",
        run.stderr
    );
}

#[test]
fn swapped_arguments_and_directories_are_usage_errors() {
    let sandbox = Sandbox::new("swapped");
    sandbox.copy(SERVING_DOMAIN);
    sandbox.copy(SERVING_PROBLEM);
    let run = sandbox.run(&["plan", SERVING_PROBLEM, SERVING_DOMAIN]);
    assert_eq!(run.code, 2, "{}", run.stdout);
    assert!(run.stderr.contains("E0407 arguments-swapped"), "{}", run.stderr);
    assert!(run.stderr.contains("help: the domain comes first"), "{}", run.stderr);
    let run = sandbox.run(&["cpg", SERVING_PROBLEM, SERVING_DOMAIN, "-o", "x.jsonl"]);
    assert_eq!(run.code, 2, "{}", run.stdout);
    assert!(run.stderr.contains("E0407 arguments-swapped"), "{}", run.stderr);
    let run = sandbox.run(&["plan", "domains/serving", SERVING_PROBLEM]);
    assert_eq!(run.code, 2, "{}", run.stdout);
    assert!(run.stderr.contains("E0406 not-a-file"), "{}", run.stderr);
    assert!(run.stderr.contains("help: name the file itself"), "{}", run.stderr);
    let run = sandbox.run(&["check", SERVING_PROBLEM, "--domain", "domains/serving"]);
    assert_eq!(run.code, 2, "{}", run.stdout);
    assert!(run.stderr.contains("E0406 not-a-file"), "{}", run.stderr);
}

#[test]
fn plan_scenario_selects_a_member_of_a_huge_family_directly() {
    // 5 × 1000 × 1000 × 9 × 3 × 3 = 405,000,000 members; the last one is planned.
    let sandbox = Sandbox::new("huge");
    serving_with(&sandbox, "param n in 1..5\nparam a in 1..1000\nparam b in 1..1000\nparam c in 1..9");
    let run = sandbox.run(&[
        "plan",
        SERVING_DOMAIN,
        SERVING_PROBLEM,
        "--scenario",
        "n=2,a=1000,b=1000,c=9,goal_at=dining,tray_at=dining",
    ]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert!(run.stdout.contains("member n=2,a=1000,b=1000,c=9,goal_at=dining,tray_at=dining"), "{}", run.stdout);
    // Enumerating it is an error that says how many members match, not a truncated list.
    let run = sandbox.run(&["pddl", "export", SERVING_DOMAIN, SERVING_PROBLEM, "--all-members", "--out-dir", "out"]);
    assert_eq!(run.code, 2, "{}", run.stdout);
    assert!(run.stderr.contains("405000000 members of problem `serving` match"), "{}", run.stderr);
    let run = sandbox.run(&["cpg", SERVING_DOMAIN, SERVING_PROBLEM, "-o", "x.jsonl"]);
    assert_eq!(run.code, 2, "{}", run.stdout);
}

#[test]
fn check_builds_members_within_a_budget() {
    // 9,000 members of up to 1,000 items: the check builds the first ones up to its budget and
    // says how many it checked, instead of gigabytes of members.
    let sandbox = Sandbox::new("budget");
    serving_with(&sandbox, "param n in 1..1000");
    let run = sandbox.run(&["check", SERVING_PROBLEM]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let note = run.stdout.lines().find(|line| line.starts_with("note: checked the first ")).unwrap_or_default();
    let checked: usize = note.split_whitespace().nth(4).and_then(|n| n.parse().ok()).unwrap_or(0);
    assert!(note.ends_with("of the 9000 members of problem `serving`"), "{}", run.stdout);
    assert!((100..9000).contains(&checked), "{note}");
}

#[test]
fn an_empty_parameter_range_is_a_warning() {
    let sandbox = Sandbox::new("empty");
    serving_with(&sandbox, "param n in 5..1");
    let run = sandbox.run(&["check", SERVING_PROBLEM]);
    assert!(run.stderr.contains("W0301 empty-parameter-range"), "{}", run.stderr);
    assert!(run.stderr.contains("help: write the lower bound first: `1..5`"), "{}", run.stderr);
}
