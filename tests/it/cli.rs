//! Integration tests of the `irsc` binary (run for real in temporary folders), the generated
//! diagnostics page, the code registry and the `//!` header rule.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicUsize, Ordering};

// ---------------------------------------------------------------------------------------------
// Helpers
// ---------------------------------------------------------------------------------------------

/// The repository root.
pub(crate) fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A fresh folder under the system temp dir, removed again when the test ends.
pub(crate) struct Sandbox {
    dir: PathBuf,
}

impl Sandbox {
    pub(crate) fn new(name: &str) -> Sandbox {
        static COUNTER: AtomicUsize = AtomicUsize::new(0);
        let unique = COUNTER.fetch_add(1, Ordering::Relaxed);
        let dir = std::env::temp_dir().join(format!("irsc-it-{name}-{}-{unique}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        Sandbox { dir }
    }

    pub(crate) fn write(&self, rel: &str, contents: impl AsRef<[u8]>) -> &Sandbox {
        let path = self.dir.join(rel);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(path, contents).unwrap();
        self
    }

    /// Copies a file of the repository into the sandbox at the same relative path.
    pub(crate) fn copy(&self, rel: &str) -> String {
        let text = std::fs::read_to_string(root().join(rel)).unwrap();
        self.write(rel, &text);
        text
    }

    /// The path of a file in the sandbox.
    pub(crate) fn path(&self, rel: &str) -> PathBuf {
        self.dir.join(rel)
    }

    pub(crate) fn read(&self, rel: &str) -> String {
        std::fs::read_to_string(self.dir.join(rel)).unwrap()
    }

    /// The sorted names of every entry of a folder in the sandbox.
    pub(crate) fn listing(&self, rel: &str) -> Vec<String> {
        let mut names: Vec<String> = std::fs::read_dir(self.dir.join(rel))
            .unwrap()
            .map(|entry| entry.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }

    pub(crate) fn run(&self, args: &[&str]) -> Run {
        run_in(&self.dir, args, &[])
    }

    fn run_env(&self, args: &[&str], env: &[(&str, &str)]) -> Run {
        run_in(&self.dir, args, env)
    }
}

impl Drop for Sandbox {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

/// What one run of the binary did.
pub(crate) struct Run {
    pub(crate) code: i32,
    pub(crate) stdout: String,
    pub(crate) stderr: String,
}

impl Run {
    /// Exit code, stdout and stderr in one text for a snapshot.
    pub(crate) fn snapshot(&self) -> String {
        format!("exit: {}\n----- stdout -----\n{}----- stderr -----\n{}", self.code, self.stdout, self.stderr)
    }

    fn json(&self) -> Vec<serde_json::Value> {
        let value: serde_json::Value = serde_json::from_str(&self.stdout)
            .unwrap_or_else(|err| panic!("stdout is not JSON ({err}):\n{}", self.stdout));
        value.as_array().unwrap_or_else(|| panic!("stdout is not a JSON array:\n{}", self.stdout)).clone()
    }
}

pub(crate) fn run_in(dir: &Path, args: &[&str], env: &[(&str, &str)]) -> Run {
    let mut command = Command::new(env!("CARGO_BIN_EXE_irsc"));
    command.args(args).current_dir(dir).env("NO_COLOR", "1").env_remove("IRSC_FORMAT").stdin(Stdio::null());
    for (key, value) in env {
        command.env(key, value);
    }
    let output = command.output().unwrap();
    Run {
        code: output.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&output.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&output.stderr).into_owned(),
    }
}

/// The keys every object of `--format json` output has.
pub(crate) const JSON_KEYS: &[&str] =
    &["code", "name", "severity", "file", "line", "column", "end_line", "end_column", "message", "help", "labels"];

fn assert_json_diag_shape(entry: &serde_json::Value) {
    for key in JSON_KEYS {
        assert!(entry.get(key).is_some(), "missing key `{key}` in {entry}");
    }
    let labels = entry["labels"].as_array().unwrap();
    assert!(!labels.is_empty(), "no labels in {entry}");
    for label in labels {
        for key in ["line", "column", "text"] {
            assert!(label.get(key).is_some(), "missing label key `{key}` in {label}");
        }
    }
}

/// A small domain that is clean under `irsc check`.
const TINY_DOMAIN: &str = "\
domain tiny

type item
type surface

predicate on(s: surface, o: item)
predicate holding(o: item)

action pick(o: item, s: surface)
  pre on(s, o)
  eff holding(o), not on(s, o)

action place(o: item, s: surface)
  pre holding(o)
  eff not holding(o), on(s, o)
";

// ---------------------------------------------------------------------------------------------
// irsc check
// ---------------------------------------------------------------------------------------------

#[test]
fn check_clean_file() {
    let sandbox = Sandbox::new("check-clean");
    sandbox.write("tiny.irsd", TINY_DOMAIN);
    let run = sandbox.run(&["check", "tiny.irsd"]);
    assert_eq!(run.code, 0, "{}", run.snapshot());
    assert!(run.stdout.ends_with("checked 1 file: 0 errors, 0 warnings\n"), "{}", run.snapshot());
    insta::assert_snapshot!("check_clean_file", run.snapshot());
}

#[test]
fn check_unknown_domain_is_an_error_with_did_you_mean() {
    let sandbox = Sandbox::new("check-unknown-domain");
    sandbox.write("tiny.irsd", TINY_DOMAIN);
    sandbox.write("starter.irs", "rules starter for tinyy\n");
    let run = sandbox.run(&["check", "."]);
    assert_eq!(run.code, 1, "{}", run.snapshot());
    assert!(run.stderr.contains("E0401 unknown-domain"), "{}", run.snapshot());
    assert!(run.stderr.contains("[./starter.irs:1:19]"), "{}", run.snapshot());
    assert!(run.stderr.contains("did you mean `tiny`?"), "{}", run.snapshot());
    insta::assert_snapshot!("check_unknown_domain", run.snapshot());
}

#[test]
fn check_finds_the_domain_in_the_same_folder_and_in_domains() {
    let sandbox = Sandbox::new("check-lookup");
    sandbox.write("tasks/tiny.irsd", TINY_DOMAIN);
    sandbox.write("tasks/starter.irs", "rules starter for tiny\n");
    sandbox.write("domains/tiny/domain.irsd", TINY_DOMAIN);
    sandbox.write("rules/other.irs", "rules other for tiny\n");
    // Same folder: the domain file is read although only the rule file was named.
    let run = sandbox.run(&["check", "tasks/starter.irs"]);
    assert_eq!(run.code, 0, "{}", run.snapshot());
    // The one warning is the rule file's: it declares no rule (W0206).
    assert!(run.stdout.ends_with("checked 2 files: 0 errors, 1 warning\n"), "{}", run.snapshot());
    // `domains/*/*.irsd` below an ancestor of the file's folder.
    let run = sandbox.run(&["check", "rules/other.irs"]);
    assert_eq!(run.code, 0, "{}", run.snapshot());
    assert!(run.stdout.starts_with("domain `tiny`"), "{}", run.snapshot());
    // `--domain` wins (and is counted), and a file for another domain is a mismatch.
    sandbox.write("elsewhere/d.irsd", TINY_DOMAIN.replace("domain tiny", "domain small"));
    sandbox.write("elsewhere/small.irs", "rules small for small\n");
    let run = sandbox.run(&["check", "--domain", "elsewhere/d.irsd", "elsewhere/small.irs"]);
    assert_eq!(run.code, 0, "{}", run.snapshot());
    assert!(run.stdout.ends_with("checked 2 files: 0 errors, 1 warning\n"), "{}", run.snapshot());
    let run = sandbox.run(&["check", "--domain", "elsewhere/d.irsd", "rules/other.irs"]);
    assert_eq!(run.code, 1, "{}", run.snapshot());
    assert!(run.stderr.contains("E0403 domain-mismatch"), "{}", run.snapshot());
}

/// A domain found by lookup is checked with the problems in its folder ("the folder's problems"),
/// so lints that need members see them; warnings about those context files are not reported.
#[test]
fn check_of_a_rule_file_alone_uses_the_problems_beside_its_domain() {
    let sandbox = Sandbox::new("check-context");
    for rel in ["domains/serving/domain.irsd", "domains/serving/serving.irsp", "rules/serving.irs"] {
        sandbox.copy(rel);
    }
    // The type `region` is only used by the problem file: without it as context, the domain
    // would get an `unused-type` warning the user did not ask about.
    let run = sandbox.run(&["check", "rules/serving.irs"]);
    assert_eq!(run.code, 0, "{}", run.snapshot());
    assert!(run.stdout.contains("problem `serving`: 45 members"), "{}", run.snapshot());
    assert!(run.stdout.ends_with("checked 2 files: 0 errors, 0 warnings\n"), "{}", run.snapshot());
    // The members are really used: a rule no member satisfies is reported in the rule file.
    sandbox.write("rules/serving.irs", "rules r for serving\n\nrule many: use tray\n  when count(o: item) > 10\n");
    let run = sandbox.run(&["check", "rules/serving.irs"]);
    assert_eq!(run.code, 0, "{}", run.snapshot());
    assert!(run.stderr.contains("W0105 rule-never-matches"), "{}", run.snapshot());
    assert!(run.stderr.contains("[rules/serving.irs:3:6]"), "{}", run.snapshot());
    // Errors in a context file are still reported: the check depends on it.
    let problem = sandbox.read("domains/serving/serving.irsp");
    sandbox.write("domains/serving/serving.irsp", problem.replace("object tray: tray", "object tray: trayy"));
    let run = sandbox.run(&["check", "rules/serving.irs"]);
    assert_eq!(run.code, 1, "{}", run.snapshot());
    assert!(run.stderr.contains("E0101 unknown-type"), "{}", run.snapshot());
}

#[test]
fn check_duplicate_domain_names_are_reported_once_per_extra_file() {
    let sandbox = Sandbox::new("check-duplicate");
    sandbox.write("a/tiny.irsd", TINY_DOMAIN);
    sandbox.write("b/tiny.irsd", TINY_DOMAIN);
    let run = sandbox.run(&["check", "a", "b"]);
    assert_eq!(run.code, 1, "{}", run.snapshot());
    assert_eq!(run.stderr.matches("E0404 duplicate-domain").count(), 1, "{}", run.snapshot());
    assert!(run.stderr.contains("[b/tiny.irsd:1:8]"), "{}", run.snapshot());
    assert!(run.stderr.contains("the domain in `a/tiny.irsd` is used"), "{}", run.snapshot());
}

#[test]
fn check_reports_syntax_errors_of_a_domain_found_by_lookup() {
    let sandbox = Sandbox::new("check-lookup-broken");
    sandbox.write("domains/tiny/domain.irsd", format!("{TINY_DOMAIN}\npredicate broken(o: item\n"));
    sandbox.write("rules/r.irs", "rules r for tiny\n");
    let run = sandbox.run(&["check", "rules/r.irs"]);
    assert_eq!(run.code, 1, "{}", run.snapshot());
    assert!(run.stderr.contains("[domains/tiny/domain.irsd:"), "{}", run.snapshot());
    // The warning is the rule file's: it declares no rule (W0206).
    assert!(run.stdout.ends_with("checked 2 files: 1 error, 1 warning\n"), "{}", run.snapshot());
}

#[test]
fn check_syntax_error_exits_1() {
    let sandbox = Sandbox::new("check-syntax");
    sandbox.write("broken.irsd", "domain broken\n\npredicate on(s: surface\n");
    let run = sandbox.run(&["check", "broken.irsd"]);
    assert_eq!(run.code, 1, "{}", run.snapshot());
    assert!(run.stderr.contains("E00"), "{}", run.snapshot());
    assert!(run.stderr.contains("broken.irsd:3:"), "{}", run.snapshot());
}

#[test]
fn check_deny_warnings_turns_warnings_into_exit_1() {
    let sandbox = Sandbox::new("check-deny");
    // `unused` is declared but no action, auxiliary or rule mentions it.
    sandbox.write("tiny.irsd", format!("{TINY_DOMAIN}\npredicate unused(o: item)\n"));
    let run = sandbox.run(&["check", "tiny.irsd"]);
    assert_eq!(run.code, 0, "{}", run.snapshot());
    assert!(run.stderr.contains("W01"), "{}", run.snapshot());
    assert!(run.stdout.contains("0 errors, 1 warning"), "{}", run.snapshot());
    let denied = sandbox.run(&["check", "--deny-warnings", "tiny.irsd"]);
    assert_eq!(denied.code, 1, "{}", denied.snapshot());
    assert_eq!(denied.stderr, run.stderr);
}

#[test]
fn check_json_is_one_array_with_the_documented_keys() {
    let sandbox = Sandbox::new("check-json");
    sandbox.write("tiny.irsd", TINY_DOMAIN);
    sandbox.write("starter.irs", "rules starter for tinyy\n");
    let run = sandbox.run(&["--format", "json", "check", "tiny.irsd", "starter.irs"]);
    assert_eq!(run.code, 1, "{}", run.snapshot());
    assert_eq!(run.stderr, "");
    let entries = run.json();
    assert_eq!(entries.len(), 1, "{}", run.stdout);
    let entry = &entries[0];
    assert_json_diag_shape(entry);
    assert_eq!(entry["code"], "E0401");
    assert_eq!(entry["name"], "unknown-domain");
    assert_eq!(entry["severity"], "error");
    assert_eq!(entry["file"], "starter.irs");
    assert_eq!((entry["line"].as_u64(), entry["column"].as_u64()), (Some(1), Some(19)));
    assert_eq!((entry["end_line"].as_u64(), entry["end_column"].as_u64()), (Some(1), Some(24)));
    assert_eq!(entry["help"], "did you mean `tiny`?");
    // The environment variable selects the format too, and a clean run is an empty array.
    let clean = sandbox.run_env(&["check", "tiny.irsd"], &[("IRSC_FORMAT", "json")]);
    assert_eq!(clean.code, 0, "{}", clean.snapshot());
    assert!(clean.json().is_empty());
}

#[test]
fn check_missing_file_exits_2() {
    let sandbox = Sandbox::new("check-missing");
    let run = sandbox.run(&["check", "nope.irs"]);
    assert_eq!(run.code, 2, "{}", run.snapshot());
    insta::assert_snapshot!("check_missing_file", run.snapshot());
}

#[test]
fn check_unknown_extension_exits_2() {
    let sandbox = Sandbox::new("check-extension");
    sandbox.write("notes.txt", "hello\n");
    let run = sandbox.run(&["check", "notes.txt"]);
    assert_eq!(run.code, 2, "{}", run.snapshot());
    assert!(run.stderr.contains("`notes.txt` is not a domain, problem or rule file"), "{}", run.snapshot());
}

#[test]
fn bad_flag_and_bad_format_are_usage_errors() {
    let sandbox = Sandbox::new("bad-flag");
    let run = sandbox.run(&["check", "--frobnicate"]);
    assert_eq!(run.code, 2, "{}", run.snapshot());
    assert!(run.stderr.contains("--frobnicate"), "{}", run.snapshot());
    assert_eq!(sandbox.run(&["--format", "xml", "check"]).code, 2);
    assert_eq!(sandbox.run_env(&["check"], &[("IRSC_FORMAT", "xml")]).code, 2);
    assert_eq!(sandbox.run(&[]).code, 2);
    assert_eq!(sandbox.run(&["fmt", "--check", "--write", "x.irs"]).code, 2);
    assert_eq!(sandbox.run(&["--help"]).code, 0);
}

#[test]
fn check_garbage_file_is_skipped_with_a_diagnostic() {
    let sandbox = Sandbox::new("check-garbage");
    let garbage: Vec<u8> = (0..512u32).map(|i| (i.wrapping_mul(2_654_435_761) >> 13) as u8).collect();
    sandbox.write("garbage.irsd", &garbage);
    let run = sandbox.run(&["check", "garbage.irsd"]);
    assert_eq!(run.code, 1, "{}", run.snapshot());
    assert!(run.stderr.contains("E0402 invalid-utf8"), "{}", run.snapshot());
    assert!(run.stdout.ends_with("checked 1 file: 1 error, 0 warnings\n"), "{}", run.snapshot());
    // Control characters and NUL bytes are valid UTF-8: the parser reports them, nothing panics.
    let control: Vec<u8> = (0..512u32).map(|i| (i % 32) as u8).collect();
    sandbox.write("control.irs", &control);
    let run = sandbox.run(&["check", "control.irs"]);
    assert_eq!(run.code, 1, "{}", run.snapshot());
    assert!(run.stderr.contains("E00"), "{}", run.snapshot());
    assert!(!run.stderr.contains("internal error"), "{}", run.snapshot());
}

#[test]
fn check_non_utf8_file_points_at_the_first_invalid_byte() {
    let sandbox = Sandbox::new("check-non-utf8");
    sandbox.write("latin1.irs", b"rules caf\xe9 for tiny\n".as_slice());
    let run = sandbox.run(&["check", "latin1.irs"]);
    assert_eq!(run.code, 1, "{}", run.snapshot());
    assert!(run.stderr.contains("E0402 invalid-utf8"), "{}", run.snapshot());
    assert!(run.stderr.contains("[latin1.irs:1:10]"), "{}", run.snapshot());
    insta::assert_snapshot!("check_non_utf8", run.snapshot());
    let json = sandbox.run(&["--format", "json", "check", "latin1.irs"]);
    let entries = json.json();
    assert_eq!(entries.len(), 1, "{}", json.stdout);
    assert_eq!(entries[0]["code"], "E0402");
    assert_eq!((entries[0]["line"].as_u64(), entries[0]["column"].as_u64()), (Some(1), Some(10)));
}

#[test]
fn check_empty_file_is_an_error() {
    let sandbox = Sandbox::new("check-empty");
    sandbox.write("empty.irs", "");
    let run = sandbox.run(&["check", "empty.irs"]);
    assert_eq!(run.code, 1, "{}", run.snapshot());
    assert!(run.stderr.contains("E00"), "{}", run.snapshot());
}

#[test]
fn check_without_paths_checks_the_embedded_tasks() {
    let sandbox = Sandbox::new("check-embedded");
    let run = sandbox.run(&["check"]);
    assert_eq!(run.code, 0, "{}", run.snapshot());
    assert!(run.stdout.ends_with("checked 9 files: 0 errors, 0 warnings\n"), "{}", run.snapshot());
    for task in ["handover", "pouring", "serving"] {
        assert!(run.stdout.contains(&format!("domain `{task}`")), "{}", run.snapshot());
    }
    insta::assert_snapshot!("check_embedded", run.snapshot());
}

#[test]
fn check_bundled_files_from_disk_match_the_embedded_check() {
    // The planner's rules (rules/handwritten/ holds the starters, which are not embedded).
    let from_disk =
        run_in(&root(), &["check", "domains", "rules/handover.irs", "rules/pouring.irs", "rules/serving.irs"], &[]);
    assert_eq!(from_disk.code, 0, "{}", from_disk.snapshot());
    let embedded = Sandbox::new("check-embedded-compare").run(&["check"]);
    assert_eq!(from_disk.stdout, embedded.stdout);
}

#[test]
fn every_bundled_file_is_embedded() {
    let mut on_disk = Vec::new();
    let mut stack = vec![root().join("domains"), root().join("rules")];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() && !path.ends_with("rules/handwritten") {
                stack.push(path);
            } else if irs::source::FileKind::from_path(&path.to_string_lossy()).is_some() {
                on_disk.push(path.strip_prefix(root()).unwrap().display().to_string());
            }
        }
    }
    on_disk.sort();
    let embedded: Vec<String> = irs::driver::embedded::FILES.iter().map(|(path, _)| path.to_string()).collect();
    assert_eq!(on_disk, embedded);
}

/// The key acceptance test: a misspelt predicate in a copy of the bundled serving rules.
#[test]
fn check_misspelt_predicate_in_serving_rules() {
    let sandbox = Sandbox::new("check-misspelt");
    sandbox.copy("domains/serving/domain.irsd");
    let rules = sandbox.copy("rules/serving.irs");
    // The first `init p(` or `goal p(` atom names a predicate; doubling its last letter gives a
    // name close enough for a suggestion and declared nowhere.
    let (offset, predicate) = first_qualified_predicate(&rules).expect("rules/serving.irs has no init/goal atom");
    let misspelt = format!("{predicate}{}", predicate.chars().last().unwrap());
    let mut broken = rules.clone();
    broken.replace_range(offset..offset + predicate.len(), &misspelt);
    sandbox.write("rules/serving.irs", &broken);
    let line = rules[..offset].matches('\n').count() + 1;
    let column = rules[..offset].rsplit('\n').next().unwrap().chars().count() + 1;

    let run = sandbox.run(&["check", "rules/serving.irs"]);
    assert_eq!(run.code, 1, "{}", run.snapshot());
    assert!(run.stderr.contains(&format!("`{misspelt}`")), "{}", run.snapshot());
    assert!(run.stderr.contains(&format!("[rules/serving.irs:{line}:{column}]")), "{}", run.snapshot());
    assert!(run.stderr.contains(&format!("did you mean `{predicate}`?")), "{}", run.snapshot());

    let json = sandbox.run(&["--format", "json", "check", "rules/serving.irs"]);
    assert_eq!(json.code, 1, "{}", json.snapshot());
    let entries = json.json();
    let entry = entries
        .iter()
        .find(|entry| entry["message"].as_str().is_some_and(|message| message.contains(&misspelt)))
        .unwrap_or_else(|| panic!("no diagnostic mentions `{misspelt}`:\n{}", json.stdout));
    assert_json_diag_shape(entry);
    assert!(entry["code"].as_str().unwrap().starts_with('E'), "{entry}");
    assert_eq!(entry["file"], "rules/serving.irs");
    assert_eq!((entry["line"].as_u64(), entry["column"].as_u64()), (Some(line as u64), Some(column as u64)));
    assert_eq!(entry["help"], format!("did you mean `{predicate}`?"));
}

/// The byte offset and name of the first predicate after `init ` or `goal ` followed by `(`.
fn first_qualified_predicate(text: &str) -> Option<(usize, String)> {
    let mut found = Vec::new();
    for keyword in ["init ", "goal "] {
        for (at, _) in text.match_indices(keyword) {
            let start = at + keyword.len();
            let name: String =
                text[start..].chars().take_while(|c| c.is_ascii_alphanumeric() || *c == '_' || *c == '-').collect();
            let is_atom = !name.is_empty() && text[start + name.len()..].starts_with('(');
            let in_comment = text[..at].rsplit('\n').next().is_some_and(|line| line.contains('#'));
            if is_atom && !in_comment {
                found.push((start, name));
            }
        }
    }
    found.into_iter().min()
}

// ---------------------------------------------------------------------------------------------
// irsc explain
// ---------------------------------------------------------------------------------------------

#[test]
fn explain_known_code_and_name() {
    let sandbox = Sandbox::new("explain");
    let run = sandbox.run(&["explain", "E0401"]);
    assert_eq!(run.code, 0, "{}", run.snapshot());
    insta::assert_snapshot!("explain_e0401", run.snapshot());
    let by_name = sandbox.run(&["explain", "unknown-domain"]);
    assert_eq!(by_name.stdout, run.stdout);
    let lowercase = sandbox.run(&["explain", "e0401"]);
    assert_eq!(lowercase.stdout, run.stdout);
    let json = sandbox.run(&["--format", "json", "explain", "E0401"]);
    let value: serde_json::Value = serde_json::from_str(&json.stdout).unwrap();
    assert_eq!(value["name"], "unknown-domain");
    for key in ["code", "name", "severity", "summary", "why", "example", "fix"] {
        assert!(value.get(key).is_some(), "missing `{key}`");
    }
}

#[test]
fn explain_unknown_code_exits_2_with_a_suggestion() {
    let sandbox = Sandbox::new("explain-unknown");
    let run = sandbox.run(&["explain", "unknown-domian"]);
    assert_eq!(run.code, 2, "{}", run.snapshot());
    assert!(run.stderr.contains("did you mean `unknown-domain`?"), "{}", run.snapshot());
    insta::assert_snapshot!("explain_unknown", run.snapshot());
    assert_eq!(sandbox.run(&["explain"]).code, 2);
}

#[test]
fn explain_all_lists_every_registered_code() {
    let sandbox = Sandbox::new("explain-all");
    let run = sandbox.run(&["explain", "--all"]);
    assert_eq!(run.code, 0, "{}", run.snapshot());
    let codes = irs::registry::all();
    assert_eq!(run.stdout.lines().count(), codes.len());
    for (line, code) in run.stdout.lines().zip(&codes) {
        assert!(line.starts_with(&format!("{}  {} ", code.code, code.name)), "{line}");
    }
}

// ---------------------------------------------------------------------------------------------
// irsc fmt
// ---------------------------------------------------------------------------------------------

/// The tiny domain with the spacing and indentation the formatter normalises.
const TINY_UNFORMATTED: &str = "\
domain   tiny
type item
type surface
predicate on( s : surface , o : item )
predicate holding(o: item)
action pick(o: item, s: surface)
    pre on(s,o)
    eff holding(o),not on(s, o)
action place(o: item, s: surface)
 pre holding(o)
 eff not holding(o), on(s, o)
";

#[test]
fn fmt_prints_formatted_text() {
    let sandbox = Sandbox::new("fmt-print");
    sandbox.write("tiny.irsd", TINY_UNFORMATTED);
    let run = sandbox.run(&["fmt", "tiny.irsd"]);
    assert_eq!(run.code, 0, "{}", run.snapshot());
    assert_ne!(run.stdout, TINY_UNFORMATTED, "the formatter changed nothing");
    assert!(run.stdout.starts_with("domain tiny\n"), "{}", run.snapshot());
    // Formatting is idempotent, and the file itself is untouched.
    sandbox.write("again.irsd", &run.stdout);
    assert_eq!(sandbox.run(&["fmt", "again.irsd"]).stdout, run.stdout);
    assert_eq!(sandbox.read("tiny.irsd"), TINY_UNFORMATTED);
    // Several files: each one preceded by a header line.
    let both = sandbox.run(&["fmt", "again.irsd", "tiny.irsd"]);
    assert_eq!(both.code, 0, "{}", both.snapshot());
    assert_eq!(both.stdout, format!("==> again.irsd <==\n{}\n==> tiny.irsd <==\n{}", run.stdout, run.stdout));
    insta::assert_snapshot!("fmt_print", run.snapshot());
}

#[test]
fn fmt_check_lists_files_that_would_change() {
    let sandbox = Sandbox::new("fmt-check");
    sandbox.write("tiny.irsd", TINY_UNFORMATTED);
    let formatted = sandbox.run(&["fmt", "tiny.irsd"]).stdout;
    sandbox.write("clean.irsd", &formatted);
    let run = sandbox.run(&["fmt", "--check", "."]);
    assert_eq!(run.code, 1, "{}", run.snapshot());
    assert!(run.stdout.contains("would reformat ./tiny.irsd"), "{}", run.snapshot());
    assert!(!run.stdout.contains("would reformat ./clean.irsd"), "{}", run.snapshot());
    assert_eq!(sandbox.read("tiny.irsd"), TINY_UNFORMATTED);
    insta::assert_snapshot!("fmt_check", run.snapshot());
    let clean = sandbox.run(&["fmt", "--check", "clean.irsd"]);
    assert_eq!(clean.code, 0, "{}", clean.snapshot());
}

#[test]
fn fmt_write_rewrites_only_changed_files_atomically() {
    let sandbox = Sandbox::new("fmt-write");
    sandbox.write("tiny.irsd", TINY_UNFORMATTED);
    let formatted = sandbox.run(&["fmt", "tiny.irsd"]).stdout;
    sandbox.write("clean.irsd", &formatted);
    let before = std::fs::metadata(sandbox.dir.join("clean.irsd")).unwrap().modified().unwrap();
    let run = sandbox.run(&["fmt", "--write", "tiny.irsd", "clean.irsd"]);
    assert_eq!(run.code, 0, "{}", run.snapshot());
    assert_eq!(sandbox.read("tiny.irsd"), formatted);
    assert_eq!(sandbox.read("clean.irsd"), formatted);
    let after = std::fs::metadata(sandbox.dir.join("clean.irsd")).unwrap().modified().unwrap();
    assert_eq!(before, after, "an already formatted file was rewritten");
    // No temporary file is left behind.
    assert_eq!(sandbox.listing("."), ["clean.irsd", "tiny.irsd"]);
    insta::assert_snapshot!("fmt_write", run.snapshot());
}

#[test]
fn fmt_syntax_error_writes_nothing() {
    let sandbox = Sandbox::new("fmt-syntax");
    sandbox.write("tiny.irsd", TINY_UNFORMATTED);
    sandbox.write("broken.irsd", "domain broken\n\npredicate on(s: surface\n");
    let run = sandbox.run(&["fmt", "--write", "tiny.irsd", "broken.irsd"]);
    assert_eq!(run.code, 1, "{}", run.snapshot());
    assert!(run.stderr.contains("E00"), "{}", run.snapshot());
    assert!(run.stderr.contains("nothing was written"), "{}", run.snapshot());
    assert_eq!(sandbox.read("tiny.irsd"), TINY_UNFORMATTED);
    assert_eq!(sandbox.listing("."), ["broken.irsd", "tiny.irsd"]);
}

// ---------------------------------------------------------------------------------------------
// irsc kg
// ---------------------------------------------------------------------------------------------

#[test]
fn kg_triples_are_tab_separated_and_sorted() {
    let sandbox = Sandbox::new("kg");
    sandbox.write("tiny.irsd", TINY_DOMAIN);
    let run = sandbox.run(&["kg", "--triples", "tiny.irsd"]);
    assert_eq!(run.code, 0, "{}", run.snapshot());
    let lines: Vec<&str> = run.stdout.lines().collect();
    assert!(!lines.is_empty(), "no triples");
    for line in &lines {
        assert_eq!(line.split('\t').count(), 3, "not a triple: {line:?}");
    }
    let mut sorted = lines.clone();
    sorted.sort();
    assert_eq!(lines, sorted);
    insta::assert_snapshot!("kg_triples", run.snapshot());
    // `-o` writes the same text to a file.
    let to_file = sandbox.run(&["kg", "--triples", "-o", "out.tsv", "tiny.irsd"]);
    assert_eq!(to_file.code, 0, "{}", to_file.snapshot());
    assert_eq!(to_file.stdout, "");
    assert_eq!(sandbox.read("out.tsv"), run.stdout);
    // The dump is the default.
    let dump = sandbox.run(&["kg", "tiny.irsd"]);
    assert_eq!(dump.code, 0, "{}", dump.snapshot());
    assert!(!dump.stdout.is_empty());
}

#[test]
fn kg_with_errors_prints_and_writes_nothing() {
    let sandbox = Sandbox::new("kg-errors");
    sandbox.write("tiny.irsd", format!("{TINY_DOMAIN}\naction broken(o: item)\n  pre nowhere(o)\n"));
    let run = sandbox.run(&["kg", "--triples", "-o", "out.tsv", "tiny.irsd"]);
    assert_eq!(run.code, 1, "{}", run.snapshot());
    assert_eq!(run.stdout, "");
    assert!(run.stderr.contains("unknown predicate `nowhere`"), "{}", run.snapshot());
    assert_eq!(sandbox.listing("."), ["tiny.irsd"]);
}

// ---------------------------------------------------------------------------------------------
// The registry and its generated page
// ---------------------------------------------------------------------------------------------

#[test]
fn diagnostics_page_is_up_to_date() {
    let path = root().join("docs/diagnostics.md");
    let expected = irs::registry::markdown();
    if std::env::var_os("IRS_UPDATE_DOCS").is_some() {
        std::fs::write(&path, &expected).unwrap();
        return;
    }
    let actual = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        actual == expected,
        "docs/diagnostics.md is stale; regenerate it with `IRS_UPDATE_DOCS=1 cargo test diagnostics_page`"
    );
}

#[test]
fn registry_codes_are_unique_well_formed_and_documented() {
    let codes = irs::registry::all();
    let mut seen_codes = std::collections::BTreeSet::new();
    let mut seen_names = std::collections::BTreeSet::new();
    for code in &codes {
        assert!(seen_codes.insert(code.code), "code {} is registered twice", code.code);
        assert!(seen_names.insert(code.name), "name {} is registered twice", code.name);
        let bytes = code.code.as_bytes();
        assert!(
            bytes.len() == 5 && matches!(bytes[0], b'E' | b'W') && bytes[1..].iter().all(u8::is_ascii_digit),
            "code {} does not match ^[EW][0-9]{{4}}$",
            code.code
        );
        let prefix = match code.severity {
            irs::diag::Severity::Error => b'E',
            irs::diag::Severity::Warning => b'W',
        };
        assert_eq!(bytes[0], prefix, "code {} has the wrong letter for its severity", code.code);
        let kebab = !code.name.is_empty()
            && !code.name.starts_with('-')
            && !code.name.ends_with('-')
            && !code.name.contains("--")
            && code.name.chars().all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '-');
        assert!(kebab, "name `{}` of {} is not kebab-case", code.name, code.code);
        for (field, text) in
            [("summary", code.summary), ("why", code.why), ("example", code.example), ("fix", code.fix)]
        {
            assert!(!text.trim().is_empty(), "{} has an empty `{field}`", code.code);
        }
        assert!(irs::registry::lookup(code.code).is_some_and(|found| std::ptr::eq(found, *code)));
        assert!(irs::registry::lookup(code.name).is_some_and(|found| std::ptr::eq(found, *code)));
    }
    let mut sorted = codes.iter().map(|code| code.code).collect::<Vec<_>>();
    sorted.sort();
    assert_eq!(sorted, codes.iter().map(|code| code.code).collect::<Vec<_>>());
}

// ---------------------------------------------------------------------------------------------
// Tidy
// ---------------------------------------------------------------------------------------------

#[test]
fn every_rust_file_starts_with_a_module_doc_line() {
    let mut offenders = Vec::new();
    for path in crate::common::rust_files(&[root().join("src"), root().join("tests")]) {
        let text = std::fs::read_to_string(&path).unwrap();
        if !text.starts_with("//!") {
            offenders.push(path.strip_prefix(root()).unwrap().display().to_string());
        }
    }
    offenders.sort();
    assert!(offenders.is_empty(), "these files do not start with a `//!` line: {offenders:?}");
}

#[test]
fn validate_accepts_a_valid_plan_and_names_the_failing_step_of_an_invalid_one() {
    let sandbox = Sandbox::new("validate");
    sandbox.copy("domains/serving/domain.irsd");
    sandbox.copy("domains/serving/serving.irsp");
    let args = |plan: &'static str| {
        [
            "validate",
            "domains/serving/domain.irsd",
            "domains/serving/serving.irsp",
            plan,
            "--scenario",
            "n=2,goal_at=dining",
        ]
    };
    // The reference's tray plan for two items: load both, pick the tray up, carry it.
    sandbox.write(
        "tray.plan",
        "; the tray plan\n(pick pr2R obj0)\n(place pr2R obj0 tray)\n(pick pr2R obj1)\n(place pr2R obj1 tray)\n\
         (pick pr2R tray)\n(carry pr2R tray dining_goal)\n",
    );
    let run = sandbox.run(&args("tray.plan"));
    assert_eq!(run.code, 0, "{}", run.snapshot());
    assert_eq!(run.stdout, "plan valid for `n=2,goal_at=dining,tray_at=counter`: 6 steps, cost 6\n");
    // Placing an item the gripper does not hold fails at that step, naming the false conjunct.
    sandbox.write("bad.plan", "(pick pr2R obj0)\n(place pr2R obj1 dining_goal)\n");
    let run = sandbox.run(&args("bad.plan"));
    assert_eq!(run.code, 1, "{}", run.snapshot());
    assert!(run.stdout.contains("step 2 `(place pr2R obj1 dining_goal)`: precondition `holding(pr2R, obj1)` is false"));
    let run = sandbox.run(&[&["--format", "json"][..], &args("bad.plan")[..]].concat());
    assert_eq!(run.code, 1, "{}", run.snapshot());
    let value: serde_json::Value = serde_json::from_str(&run.stdout).unwrap();
    assert_eq!((value["valid"].as_bool(), value["step"].as_u64()), (Some(false), Some(2)));
    // A plan that never reaches the goal, a member that does not exist, a missing plan file.
    sandbox.write("short.plan", "(pick pr2R obj0)\n");
    assert_eq!(sandbox.run(&args("short.plan")).code, 1);
    let run = sandbox.run(&[
        "validate",
        "domains/serving/domain.irsd",
        "domains/serving/serving.irsp",
        "tray.plan",
        "--scenario",
        "n=9",
    ]);
    assert_eq!(run.code, 2, "{}", run.snapshot());
    assert_eq!(sandbox.run(&args("missing.plan")).code, 2);
}

// ---------------------------------------------------------------------------------------------
// PDDL files: check, validate, export
// ---------------------------------------------------------------------------------------------

/// A PDDL domain and problem in the IPC style (untyped gripper with one ball).
const PDDL_DOMAIN: &str = "(define (domain Mini)
  (:requirements :strips)
  (:predicates (room ?r) (ball ?b) (at ?b ?r) (at-robby ?r) (carry ?b))
  (:action move :parameters (?from ?to)
    :precondition (and (room ?from) (room ?to) (at-robby ?from))
    :effect (and (at-robby ?to) (not (at-robby ?from))))
  (:action pick :parameters (?b ?r)
    :precondition (and (ball ?b) (at ?b ?r) (at-robby ?r))
    :effect (and (carry ?b) (not (at ?b ?r))))
  (:action drop :parameters (?b ?r)
    :precondition (and (carry ?b) (at-robby ?r))
    :effect (and (at ?b ?r) (not (carry ?b)))))
";

const PDDL_PROBLEM: &str = "(define (problem mini-1) (:domain mini)
  (:objects a b ball1)
  (:init (room a) (room b) (ball ball1) (at ball1 a) (at-robby a))
  (:goal (and (at ball1 b))))
";

#[test]
fn check_accepts_a_valid_pddl_pair_and_finds_the_domain_beside_a_problem() {
    let sandbox = Sandbox::new("pddl-check");
    sandbox.write("mini/domain.pddl", PDDL_DOMAIN).write("mini/p1.pddl", PDDL_PROBLEM);
    let run = sandbox.run(&["check", "mini/domain.pddl", "mini/p1.pddl"]);
    assert_eq!(run.code, 0, "{}", run.snapshot());
    assert!(run.stdout.contains("problem `mini_1`: 1 member"), "{}", run.snapshot());
    assert!(run.stdout.ends_with("checked 2 files: 0 errors, 0 warnings\n"), "{}", run.snapshot());
    // The problem alone: its domain is `domain.pddl` in the same folder.
    let run = sandbox.run(&["check", "mini/p1.pddl"]);
    assert_eq!(run.code, 0, "{}", run.snapshot());
    assert!(run.stdout.ends_with("checked 2 files: 0 errors, 0 warnings\n"), "{}", run.snapshot());
    // Without it, the domain is unknown and the help says where it was looked for.
    sandbox.write("lone/p1.pddl", PDDL_PROBLEM);
    let run = sandbox.run(&["check", "lone/p1.pddl"]);
    assert_eq!(run.code, 1, "{}", run.snapshot());
    assert!(run.stderr.contains("E0401") && run.stderr.contains("`domain.pddl`"), "{}", run.snapshot());
    // A real IPC pair, when the benchmarks are present.
    let ipc = root().join("../shared/benchmarks/ipc/gripper");
    let ipc = if ipc.is_dir() { ipc } else { root().join("../../shared/benchmarks/ipc/gripper") };
    if ipc.is_dir() {
        let domain = ipc.join("domain.pddl").display().to_string();
        let problem = ipc.join("prob01.pddl").display().to_string();
        let run = sandbox.run(&["check", &domain, &problem]);
        assert_eq!(run.code, 0, "{}", run.snapshot());
    }
}

#[test]
fn check_reports_unsupported_pddl_requirements_and_syntax_errors_with_spans() {
    let sandbox = Sandbox::new("pddl-errors");
    sandbox.write("fluents.pddl", "(define (domain d)\n  (:requirements :strips :fluents)\n  (:predicates (p)))\n");
    let run = sandbox.run(&["check", "fluents.pddl"]);
    assert_eq!(run.code, 1, "{}", run.snapshot());
    assert!(run.stderr.contains("E0502 pddl-unsupported-requirement"), "{}", run.snapshot());
    assert!(run.stderr.contains("unsupported PDDL requirement `:fluents`"), "{}", run.snapshot());
    assert!(run.stderr.contains("[fluents.pddl:2:26]"), "{}", run.snapshot());
    assert!(run.stderr.contains("help: supported requirements:"), "{}", run.snapshot());
    let run = sandbox.run(&["--format", "json", "check", "fluents.pddl"]);
    let diags = run.json();
    let error = diags.iter().find(|d| d["code"] == "E0502").unwrap();
    assert_json_diag_shape(error);
    assert_eq!((error["line"].as_u64(), error["column"].as_u64()), (Some(2), Some(26)));

    sandbox.write("broken.pddl", "(define (domain d)\n  (:predicates (p))\n  (:action a :parameters () :effect (p))\n");
    let run = sandbox.run(&["check", "broken.pddl"]);
    assert_eq!(run.code, 1, "{}", run.snapshot());
    assert!(run.stderr.contains("E0501 pddl-syntax-error"), "{}", run.snapshot());
    assert!(run.stderr.contains("unclosed `(`") && run.stderr.contains("[broken.pddl:1:1]"), "{}", run.snapshot());
}

#[test]
fn validate_and_plan_read_pddl_files() {
    let sandbox = Sandbox::new("pddl-validate");
    sandbox.write("domain.pddl", PDDL_DOMAIN).write("p1.pddl", PDDL_PROBLEM);
    sandbox.write("good.plan", "(pick ball1 a)\n(move a b)\n(drop ball1 b)\n");
    let run = sandbox.run(&["validate", "domain.pddl", "p1.pddl", "good.plan"]);
    assert_eq!(run.code, 0, "{}", run.snapshot());
    // Names are shown as the PDDL file spells them.
    assert_eq!(run.stdout, "plan valid for `mini-1`: 3 steps, cost 3\n");
    sandbox.write("bad.plan", "(move a b)\n(pick ball1 a)\n");
    let run = sandbox.run(&["validate", "domain.pddl", "p1.pddl", "bad.plan"]);
    assert_eq!(run.code, 1, "{}", run.snapshot());
    // `plan` reads the same files; its plan file validates.
    let run = sandbox.run(&["plan", "domain.pddl", "p1.pddl", "--plan-out", "found.plan"]);
    assert_eq!(run.code, 0, "{}", run.snapshot());
    assert!(run.stdout.contains("(pick ball1 a)"), "{}", run.snapshot());
    let run = sandbox.run(&["validate", "domain.pddl", "p1.pddl", "found.plan"]);
    assert_eq!(run.code, 0, "{}", run.snapshot());
}

#[test]
fn pddl_export_writes_the_domain_and_every_member() {
    let sandbox = Sandbox::new("pddl-export");
    sandbox.copy("domains/serving/domain.irsd");
    sandbox.copy("domains/serving/serving.irsp");
    let (domain, problem) = ("domains/serving/domain.irsd", "domains/serving/serving.irsp");
    let run = sandbox.run(&["pddl", "export", domain, problem, "--scenario", "n=2,goal_at=dining", "--out-dir", "out"]);
    assert_eq!(run.code, 0, "{}", run.snapshot());
    assert_eq!(run.stdout, "wrote out/domain.pddl\nwrote out/serving-n2-goal_at-dining-tray_at-counter.pddl\n");
    assert_eq!(sandbox.listing("out"), ["domain.pddl", "serving-n2-goal_at-dining-tray_at-counter.pddl"]);
    // What was written reads back cleanly, and the reference's tray plan is valid on it.
    let member = "out/serving-n2-goal_at-dining-tray_at-counter.pddl";
    let run = sandbox.run(&["check", "out/domain.pddl", member]);
    assert_eq!(run.code, 0, "{}", run.snapshot());
    sandbox.write(
        "tray.plan",
        "(pick pr2r obj0)\n(place pr2r obj0 tray)\n(pick pr2r obj1)\n(place pr2r obj1 tray)\n\
         (pick pr2r tray)\n(carry pr2r tray dining_goal)\n",
    );
    let run = sandbox.run(&["validate", "out/domain.pddl", member, "tray.plan"]);
    assert_eq!(run.code, 0, "{}", run.snapshot());

    // Every member matching `n=1`, listed in JSON; the same export twice gives the same bytes.
    let first = sandbox.read("out/domain.pddl");
    let run = sandbox.run(&[
        "--format",
        "json",
        "pddl",
        "export",
        domain,
        problem,
        "--scenario",
        "n=1",
        "--all-members",
        "--out-dir",
        "out",
    ]);
    assert_eq!(run.code, 0, "{}", run.snapshot());
    let value: serde_json::Value = serde_json::from_str(&run.stdout).unwrap();
    assert_eq!(value["domain"], "out/domain.pddl");
    let problems = value["problems"].as_array().unwrap();
    assert_eq!(problems.len(), 9, "{}", run.stdout);
    assert_eq!(problems[0]["member"], "n=1,goal_at=counter,tray_at=counter");
    assert_eq!(problems[0]["file"], "out/serving-n1-goal_at-counter-tray_at-counter.pddl");
    assert_eq!(sandbox.read("out/domain.pddl"), first);
    assert_eq!(sandbox.listing("out").len(), 11);

    // The domain alone.
    let run = sandbox.run(&["pddl", "export", domain, "--out-dir", "only"]);
    assert_eq!(run.code, 0, "{}", run.snapshot());
    assert_eq!(sandbox.listing("only"), ["domain.pddl"]);

    // PDDL in, PDDL out: a problem without parameters is written under its own name.
    sandbox.write("mini/domain.pddl", PDDL_DOMAIN).write("mini/p1.pddl", PDDL_PROBLEM);
    let run = sandbox.run(&["pddl", "export", "mini/domain.pddl", "mini/p1.pddl", "--out-dir", "again"]);
    assert_eq!(run.code, 0, "{}", run.snapshot());
    assert_eq!(sandbox.listing("again"), ["domain.pddl", "mini_1.pddl"]);
    let run = sandbox.run(&["check", "again/domain.pddl", "again/mini_1.pddl"]);
    assert_eq!(run.code, 0, "{}", run.snapshot());
}

#[test]
fn pddl_export_exit_codes() {
    let sandbox = Sandbox::new("pddl-export-codes");
    // A numeric precondition has no PDDL counterpart: a finding, nothing written.
    sandbox.write(
        "count.irsd",
        "domain d\ntype item\npredicate held(o: item)\naction drop(o: item)\n  pre count(x: item where held(x)) >= 2\n  eff not held(o)\n",
    );
    let run = sandbox.run(&["pddl", "export", "count.irsd", "--out-dir", "out"]);
    assert_eq!(run.code, 1, "{}", run.snapshot());
    assert!(run.stderr.contains("E0520 pddl-export-unsupported"), "{}", run.snapshot());
    assert!(!sandbox.dir.join("out").exists());
    // An input with errors is a finding too.
    sandbox.write("bad.irsd", "domain d\npredicate p(x: nosuchtype)\n");
    assert_eq!(sandbox.run(&["pddl", "export", "bad.irsd", "--out-dir", "out"]).code, 1);
    // The output folder cannot be created: an IO error.
    sandbox.write("tiny.irsd", TINY_DOMAIN).write("file", "");
    let run = sandbox.run(&["pddl", "export", "tiny.irsd", "--out-dir", "file/sub"]);
    assert_eq!(run.code, 2, "{}", run.snapshot());
    assert!(run.stderr.starts_with("error[E0411 cannot-write]: cannot create `file/sub`"), "{}", run.snapshot());
    // `-o` names one file, and an export writes several; `--out-dir` names no file.
    let run = sandbox.run(&["pddl", "export", "tiny.irsd", "-o", "out.pddl"]);
    assert_eq!(run.code, 2, "{}", run.snapshot());
    assert!(run.stderr.starts_with("error[E0904 output-several-files]:"), "{}", run.snapshot());
    assert!(
        run.stderr.contains("help: name the folder to write them into with `--out-dir out.pddl`"),
        "{}",
        run.snapshot()
    );
    let run = sandbox.run(&["pddl", "export", "tiny.irsd", "--out-dir", "tiny.irsd"]);
    assert_eq!(run.code, 2, "{}", run.snapshot());
    assert!(run.stderr.contains("E0903 output-dir-is-file"), "{}", run.snapshot());
    assert_eq!(sandbox.read("tiny.irsd"), TINY_DOMAIN);
    // A missing input, a member that does not exist.
    assert_eq!(sandbox.run(&["pddl", "export", "missing.irsd", "--out-dir", "out"]).code, 2);
    sandbox.copy("domains/serving/domain.irsd");
    sandbox.copy("domains/serving/serving.irsp");
    let run = sandbox.run(&[
        "pddl",
        "export",
        "domains/serving/domain.irsd",
        "domains/serving/serving.irsp",
        "--scenario",
        "n=9",
        "--out-dir",
        "out",
    ]);
    assert_eq!(run.code, 2, "{}", run.snapshot());
}
