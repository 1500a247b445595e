//! Integration tests: check.
//!
//! Fixtures live in tests/fixtures/check/{ok,err,warn}/*.irstest. Each is one text file holding
//! several source files: an optional first line `# expect: CODE` (required in err/ and warn/),
//! then sections that each start with a line `#- FILENAME.irsd|irsp|irs`. The harness parses the
//! sections as files named `CASE/FILENAME`, builds the unit, runs `check_unit`, asserts the
//! expected code (or, in ok/, that there is no diagnostic at all) and snapshots the plain
//! rendering of every diagnostic.

use std::path::Path;
use std::sync::Arc;

use crate::common::Built;
use irs::diag::Diag;
use irs::lower::Unit;
use irs::source::{FileKind, SourceFile, Span};

/// The sections of a fixture: `(file name, text)`.
fn sections(text: &str) -> Vec<(String, String)> {
    let mut out: Vec<(String, String)> = Vec::new();
    for line in text.split_inclusive('\n') {
        if let Some(name) = line.strip_prefix("#- ") {
            out.push((name.trim().to_string(), String::new()));
        } else if let Some((_, body)) = out.last_mut() {
            body.push_str(line);
        }
    }
    out
}

/// Parses the sections into a unit; returns it with every parse diagnostic.
pub fn unit_from(case: &str, text: &str) -> (Unit, Vec<Diag>) {
    let mut unit = Unit::default();
    let mut diags = Vec::new();
    for (name, body) in sections(text) {
        let file: Arc<SourceFile> = SourceFile::new(format!("{case}/{name}"), body);
        match FileKind::from_path(&name) {
            Some(FileKind::Domain) => {
                let parsed = irs::syntax::parse_domain(&file);
                diags.extend(parsed.diags);
                if let Some(ast) = parsed.ast {
                    unit.domain = Some((file, ast));
                }
            }
            Some(FileKind::Problem) => {
                let parsed = irs::syntax::parse_problem(&file);
                diags.extend(parsed.diags);
                if let Some(ast) = parsed.ast {
                    unit.problems.push((file, ast));
                }
            }
            Some(FileKind::Rules) => {
                let parsed = irs::syntax::parse_rules(&file);
                diags.extend(parsed.diags);
                if let Some(ast) = parsed.ast {
                    unit.rules.push((file, ast));
                }
            }
            None => panic!("fixture section `{name}` has no .irsd, .irsp or .irs extension"),
        }
    }
    (unit, diags)
}

fn run_fixture(path: &Path) -> String {
    let text = std::fs::read_to_string(path).unwrap();
    let case = path.file_stem().unwrap().to_str().unwrap();
    let outcome = path.parent().unwrap().file_name().unwrap().to_str().unwrap();
    let expect = text.lines().next().and_then(|l| l.strip_prefix("# expect: ")).map(str::trim);
    let (unit, parse_diags) = unit_from(case, &text);
    assert!(parse_diags.is_empty(), "{case}: the fixture does not parse:\n{}", irs::diag::render::plain(&parse_diags));
    // `# lint-steps: N` (a line of the header) gives the lints a budget of N evaluation steps, so
    // that a small fixture can show what a large input does to the default budget (W0107).
    let lint_steps = text
        .lines()
        .take_while(|l| l.starts_with("# "))
        .find_map(|l| l.strip_prefix("# lint-steps: "))
        .map_or(irs::check::lints::budget::LINT_BUDGET_STEPS, |n| n.trim().parse().unwrap());
    let diags = irs::check::check_with_lint_budget(&unit, lint_steps).diags;
    let rendered = irs::diag::render::plain(&diags);
    match outcome {
        "ok" => {
            assert!(expect.is_none(), "{case}: ok fixtures carry no `# expect:` line");
            assert!(diags.is_empty(), "{case}: expected no diagnostics, got:\n{rendered}");
        }
        "err" | "warn" => {
            let code = expect.unwrap_or_else(|| panic!("{case}: missing `# expect: CODE` first line"));
            assert!(diags.iter().any(|d| d.code.code == code), "{case}: expected {code}, got:\n{rendered}");
            if outcome == "err" {
                assert!(code.starts_with('E'), "{case}: err fixtures expect an error code");
            } else {
                assert!(code.starts_with('W'), "{case}: warn fixtures expect a lint code");
            }
        }
        other => panic!("unexpected fixture folder `{other}`"),
    }
    rendered
}

#[test]
fn check_fixtures() {
    insta::glob!("../fixtures/check", "**/*.irstest", |path| {
        let rendered = run_fixture(path);
        insta::assert_snapshot!(rendered);
    });
}

/// Every registered lowering and lint code has an err or warn fixture that expects it.
#[test]
fn every_code_has_a_fixture() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/check");
    let mut expected = std::collections::BTreeSet::new();
    for folder in ["err", "warn"] {
        for entry in std::fs::read_dir(root.join(folder)).unwrap() {
            let text = std::fs::read_to_string(entry.unwrap().path()).unwrap_or_default();
            if let Some(code) = text.lines().next().and_then(|l| l.strip_prefix("# expect: ")) {
                expected.insert(code.trim().to_string());
            }
        }
    }
    let missing: Vec<&str> = irs::lower::codes::ALL
        .iter()
        .chain(irs::check::lints::ALL.iter())
        .map(|c| c.code)
        .filter(|c| !expected.contains(*c))
        .collect();
    assert!(missing.is_empty(), "codes without a fixture: {missing:?}");
}

fn fixture_unit(name: &str) -> Unit {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/check/ok").join(format!("{name}.irstest"));
    let text = std::fs::read_to_string(path).unwrap();
    let (unit, parse_diags) = unit_from(name, &text);
    assert!(parse_diags.is_empty());
    unit
}

#[test]
fn kg_dump_of_a_small_unit() {
    let unit = fixture_unit("kg_small");
    let lowered = irs::lower::lower_unit(&unit);
    let kg = irs::kg::build::with_members(
        &irs::kg::build::unit(&unit, &lowered),
        &irs::kg::build::default_members(&lowered.problems),
    );
    insta::assert_snapshot!(format!("{}\n{}", kg.summary(), kg.dump()));
}

#[test]
fn kg_triples_cover_every_edge_kind() {
    let unit = fixture_unit("kg_small");
    let lowered = irs::lower::lower_unit(&unit);
    let kg = irs::kg::build::with_members(
        &irs::kg::build::unit(&unit, &lowered),
        &irs::kg::build::default_members(&lowered.problems),
    );
    let triples = kg.triples();
    let has = |h: &str, r: &str, t: &str| triples.iter().any(|(a, b, c)| a == h && b == r && c == t);
    assert!(has("type:tray", "is_a", "type:item"));
    assert!(has("type:tray", "is_a", "type:surface"));
    assert!(has("type:item", "is_a", "type:object"));
    assert!(has("const:counter", "has_type", "type:table"));
    assert!(has("object:cup0", "has_type", "type:item"));
    assert!(has("problem:small", "declares", "object:cup0"));
    // Binary facts are edges between their arguments, unary facts point at the predicate,
    // ternary facts go through a reified fact node.
    assert!(has("const:counter", "init:on", "object:cup0"));
    assert!(has("const:table1", "goal:on", "object:cup0"));
    assert!(has("const:robot", "init:free", "pred:free"));
    assert!(has("fact:small/init/between(counter, cup0, table1)", "init:between", "pred:between"));
    assert!(has("fact:small/init/between(counter, cup0, table1)", "arg2", "object:cup0"));
    assert!(has("action:pick", "pre", "pred:on"));
    assert!(has("action:pick", "adds", "pred:holding"));
    assert!(has("action:pick", "deletes", "pred:on"));
    assert!(has("aux:tray", "shares", "action:carry"));
    assert!(has("aux:tray", "uses", "action:pick"));
    assert!(has("aux:tray", "prepares", "pred:on"));
    assert!(has("rule:many", "decides:use", "aux:tray"));
    assert!(has("rule:many", "mentions", "pred:on"));
    assert!(has("rule:many", "mentions", "const:counter"));
    assert!(has("const:counter", "aliased_as", "alias:table_south"));
    assert!(has("object:cup0", "aliased_as", "alias:obj0"));
    let mut sorted = triples.clone();
    sorted.sort();
    assert_eq!(sorted, triples, "triples are sorted");
    // The default member is the first one: `n=1` has only `cup0`.
    assert!(!triples.iter().any(|(a, _, _)| a == "object:cup1"));
    assert_eq!(kg.summary(), "domain `small`: 5 types, 4 predicates, 3 actions, 1 auxiliary\nproblem `small`: 2 members\nrules `small_rules`: 1 rule");
}

#[test]
fn members_are_named_and_ordered_last_fastest() {
    let text =
        "#- p.irsp\nproblem p for d\nparam n in 1..2\nparam target in [dining = dining_table, kitchen_table, (a, 1)]\n";
    let (unit, parse_diags) = unit_from("members", text);
    assert!(parse_diags.is_empty(), "{}", irs::diag::render::plain(&parse_diags));
    let (file, problem) = unit.problems.first().unwrap();
    let family = irs::lower::family::members(file, problem);
    assert_eq!(family.len(), 6);
    let names: Vec<String> = family.members().map(|m| m.name).collect();
    assert_eq!(
        names,
        vec![
            "n=1,target=dining",
            "n=1,target=kitchen_table",
            "n=1,target=2",
            "n=2,target=dining",
            "n=2,target=kitchen_table",
            "n=2,target=2",
        ]
    );
    assert_eq!(family.member(4).unwrap().name, "n=2,target=kitchen_table");
    assert!(family.member(6).is_none());
}

#[test]
fn instances_hold_objects_facts_bodies_and_robots() {
    let unit = fixture_unit("serving_family");
    let lowered = irs::lower::lower_unit(&unit);
    let problem = lowered.problems.first().unwrap();
    assert_eq!(problem.members, 12);
    let instance = &problem.instances().into_iter().find(|i| i.member == "n=3,goal_at=dining,tray_at=kitchen").unwrap();
    assert_eq!(
        instance.params,
        vec![("n".into(), "3".into()), ("goal_at".into(), "dining".into()), ("tray_at".into(), "kitchen".into())]
    );
    assert_eq!(instance.objects.get("obj2").map(String::as_str), Some("item"));
    assert_eq!(instance.objects.get("kitchen_counter").map(String::as_str), Some("table"));
    assert!(instance.init.iter().any(|a| a.text() == "on(kitchen_table, tray)"));
    let goals: Vec<String> = instance.goal.iter().map(|g| g.atom.text()).collect();
    assert_eq!(goals, vec!["on(dining_table, obj0)", "on(dining_table, obj1)", "on(dining_table, obj2)"]);
    let tray = instance.bodies.iter().find(|b| b.name == "tray").unwrap();
    assert_eq!(tray.position, [1.9, 1.9, 0.67]);
    assert_eq!(tray.on.as_deref(), Some("kitchen_table"));
    let obj2 = instance.bodies.iter().find(|b| b.name == "obj2").unwrap();
    assert!((obj2.position[1] - (0.4 + 0.19 * 2.0)).abs() < 1e-9);
    let robot = instance.robots.first().unwrap();
    assert_eq!(robot.base.kind, irs::model::BaseKind::Planar);
    assert_eq!(robot.joints.first().map(|j| j.name.as_str()), Some("torso_lift"));
    assert_eq!(robot.joints.first().and_then(|j| j.limits), Some((0.0, 0.31)));
    assert_eq!(robot.grippers.first().map(|g| g.link.as_str()), Some("torso_lift"));
    assert_eq!(robot.start, vec![("torso_lift".to_string(), 0.1)]);
}

/// A generated rule file of 10,000 rules against a small domain and a 45-member family:
/// `check_unit` must stay fast (the release-mode budget is 200 ms; debug builds get 20x).
#[test]
fn check_scales_to_ten_thousand_rules() {
    let text = generated_unit(10_000);
    let (unit, parse_diags) = unit_from("perf", &text);
    assert!(parse_diags.is_empty(), "{}", irs::diag::render::plain(&parse_diags));
    assert_eq!(unit.rules.first().map(|(_, r)| r.rules.len()), Some(10_000));
    // The best of a few runs: the machine is shared, and scheduling noise only ever adds time.
    let mut best = std::time::Duration::MAX;
    let mut diags = Vec::new();
    for _ in 0..5 {
        let start = std::time::Instant::now();
        diags = irs::check::check_unit(&unit).1;
        best = best.min(start.elapsed());
    }
    let elapsed = best;
    let budget_ms = if cfg!(debug_assertions) { 4_000 } else { 200 };
    eprintln!("check_unit on 10,000 rules: best of 5 {elapsed:?}, {} diagnostics", diags.len());
    assert!(elapsed.as_millis() < budget_ms, "check_unit took {elapsed:?}");
    let errors: Vec<Diag> = diags.iter().filter(|d| d.is_error() && d.code.code != "E0111").take(5).cloned().collect();
    assert!(errors.is_empty(), "{}", irs::diag::render::plain(&errors));
}

/// The fixture text of a unit with `n_rules` generated rules (a deterministic LCG, no deps).
pub fn generated_unit(n_rules: usize) -> String {
    let mut text = String::from(concat!(
        "#- domain.irsd\n",
        "domain gen\n",
        "type surface\ntype item\ntype gripper\ntype table: surface\ntype tray: item, surface\n",
        "constant kitchen_counter: table\nconstant kitchen_table: table\nconstant dining_table: table\nconstant hand: gripper\n",
        "predicate on(s: surface, o: item)\npredicate holding(g: gripper, o: item)\npredicate busy(g: gripper)\n",
        "action pick(g: gripper, o: item, s: surface)\n  pre on(s, o) and not busy(g)\n  eff holding(g, o), busy(g), not on(s, o)\n",
        "action place(g: gripper, o: item, s: surface)\n  pre holding(g, o) and o != s\n  eff not holding(g, o), not busy(g), on(s, o)\n",
        "action carry(g: gripper, t: tray, s: surface)\n  pre holding(g, t) and t != s\n  eff not holding(g, t), not busy(g), on(s, t), forall o: item where on(t, o): on(s, o)\n",
        "auxiliary tray(t: tray)\n  prepare forall o: item where goal on(_, o): on(t, o)\n  using pick, place\n  share carry\n",
        "#- problem.irsp\n",
        "problem gen for gen\n",
        "param n in 1..5\nparam goal_at in [counter = kitchen_counter, kitchen = kitchen_table, dining = dining_table]\n",
        "param tray_at in [counter = kitchen_counter, kitchen = kitchen_table, dining = dining_table]\n",
        "object obj{i}: item for i in 0..n - 1\nobject tray: tray\n",
        "init on(kitchen_counter, obj{i}) for i in 0..n - 1\ninit on(tray_at, tray)\n",
        "goal on(goal_at, obj{i}) for i in 0..n - 1\n",
        // Only the furniture is in the scene: the items and the hand have no pose here.
        "abstract item, gripper\n",
        "body of kitchen_counter: box(1, 3, 0.1) at (3, 0, 0.6)\nbody of kitchen_table: box(1, 1, 0.1) at (2, 2, 0.6)\nbody of dining_table: box(1, 1, 0.1) at (-2, 3, 0.6)\n",
        "#- rules.irs\n",
        "rules generated for gen\n",
    ));
    let names = ["kitchen_counter", "kitchen_table", "dining_table", "_"];
    let mut state: u64 = 0x2545_f491_4f6c_dd1d;
    let mut next = |bound: u64| {
        state = state.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        (state >> 33) % bound
    };
    for index in 0..n_rules {
        let mut conjuncts = Vec::new();
        for _ in 0..(1 + next(4)) {
            let kind = next(10);
            let conjunct = if kind < 6 {
                let a = names[next(4) as usize];
                let b = if next(2) == 0 { "_" } else { "tray" };
                let qualifier = if next(2) == 0 { "init" } else { "goal" };
                let literal = format!("{qualifier} on({a}, {b})");
                if next(5) == 0 {
                    format!("not {literal}")
                } else {
                    literal
                }
            } else if kind < 8 {
                format!("count(o: item) >= {}", 1 + next(5))
            } else if kind < 9 {
                format!("distance(kitchen_counter, dining_table) < {}.{}", next(6), next(10))
            } else {
                format!("misplaced > {}", next(5))
            };
            conjuncts.push(conjunct);
        }
        let verdict = if next(2) == 0 { "use" } else { "avoid" };
        text.push_str(&format!(
            "rule r{index}: {verdict} tray\n  when {}\n  confidence 0.{:03}\n  support {}\n  source bench dataset \"generated\" seed 0\n",
            conjuncts.join(" and "),
            1 + next(999),
            next(200)
        ));
    }
    text
}

/// The bundled task `task`: domains/TASK/*.irsd|irsp plus rules/TASK.irs, as one unit.
fn bundled_unit(task: &str) -> Unit {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut text = String::new();
    let mut paths: Vec<std::path::PathBuf> =
        std::fs::read_dir(root.join("domains").join(task)).unwrap().map(|e| e.unwrap().path()).collect();
    // The hand-written rules, whose support counts the members they match (a learnt file's
    // counts its training rows).
    paths.push(root.join("rules/handwritten").join(format!("{task}.irs")));
    paths.sort();
    for path in paths {
        let name = path.file_name().unwrap().to_str().unwrap().to_string();
        if FileKind::from_path(&name).is_some() {
            text.push_str(&format!("#- {name}\n{}", std::fs::read_to_string(&path).unwrap()));
        }
    }
    let (unit, parse_diags) = unit_from(task, &text);
    assert!(parse_diags.is_empty(), "{}", irs::diag::render::plain(&parse_diags));
    assert!(unit.domain.is_some() && !unit.problems.is_empty() && !unit.rules.is_empty(), "{task}: incomplete");
    unit
}

#[test]
fn bundled_tasks_check_clean() {
    for task in ["serving", "pouring", "handover"] {
        let (_, diags) = irs::check::check_unit(&bundled_unit(task));
        assert!(diags.is_empty(), "{task}:\n{}", irs::diag::render::plain(&diags));
    }
}

/// The bundled rule files document `support` as the number of members a rule matches (for
/// some object of its auxiliary's type, as the decision binds it); the rule evaluator must agree
/// on every rule of every task.
#[test]
fn bundled_rule_support_is_the_number_of_matching_members() {
    for task in ["serving", "pouring", "handover"] {
        let unit = bundled_unit(task);
        let lowered = irs::lower::lower_unit(&unit);
        let instances: Vec<_> = lowered.problems.iter().flat_map(|p| p.instances()).collect();
        let worlds: Vec<irs::lower::eval::World<'_>> =
            instances.iter().map(|i| irs::lower::eval::World::new(i, &lowered.ir.types)).collect();
        let rules: Vec<&irs::ir::Rule> = lowered.rules.iter().flat_map(|set| set.rules.iter()).collect();
        assert_eq!(rules.len(), unit.rules.iter().map(|(_, file)| file.rules.len()).sum::<usize>(), "{task}");
        for (rule, written) in rules.iter().zip(unit.rules.iter().flat_map(|(_, file)| file.rules.iter())) {
            let ty = &lowered.ir.auxiliary(rule.auxiliary).unwrap().var.ty;
            let matching = worlds
                .iter()
                .filter(|w| w.objects_of(ty).iter().any(|o| w.truth(&lowered.ir, &rule.when, &mut vec![*o]).unwrap()))
                .count();
            let support = written.support.as_ref().map(|s| s.value as usize);
            assert_eq!(Some(matching), support, "{task}: rule `{}`", rule.name);
        }
    }
}

#[test]
fn empty_parameter_ranges_give_no_members_and_comprehensions_nest() {
    let text = "#- p.irsp\nproblem p for d\nparam n in 3..2\n";
    let (unit, parse_diags) = unit_from("empty", text);
    assert!(parse_diags.is_empty(), "{}", irs::diag::render::plain(&parse_diags));
    let (file, problem) = unit.problems.first().unwrap();
    assert_eq!(irs::lower::family::members(file, problem).len(), 0);

    let text = "#- d.irsd\ndomain d\ntype item\npredicate near(a: item, b: item)\n#- p.irsp\nproblem p for d\nparam k in [2]\nobject o{i}_{j}: item for i in 1..k for j in i..k\ninit near(o{i}_{i}, o{i}_{k}) for i in 1..k\n";
    let (unit, parse_diags) = unit_from("nested", text);
    assert!(parse_diags.is_empty(), "{}", irs::diag::render::plain(&parse_diags));
    let lowered = irs::lower::lower_unit(&unit);
    assert!(lowered.diags.is_empty(), "{}", irs::diag::render::plain(&lowered.diags));
    let instance = &lowered.problems.first().unwrap().instances().into_iter().next().unwrap();
    assert_eq!(instance.member, "k=2");
    let objects: Vec<&str> = instance.objects.keys().map(String::as_str).collect();
    assert_eq!(objects, vec!["o1_1", "o1_2", "o2_2"]);
    let init: Vec<String> = instance.init.iter().map(|a| a.text()).collect();
    assert_eq!(init, vec!["near(o1_1, o1_2)", "near(o2_2, o2_2)"]);
}

#[test]
fn member_errors_are_reported_once_with_did_you_mean() {
    let text = "#- d.irsd\ndomain d\ntype item\npredicate held(o: item)\n#- p.irsp\nproblem p for d\nparam total in 1..20\nobject o{i}: item for i in 1..totl\n";
    let (unit, parse_diags) = unit_from("once", text);
    assert!(parse_diags.is_empty(), "{}", irs::diag::render::plain(&parse_diags));
    // Member errors are found by the check, which builds the members.
    let (_, diags) = irs::check::check_unit(&unit);
    let found: Vec<&irs::diag::Diag> = diags.iter().filter(|d| d.code.code == "E0301").collect();
    assert_eq!(found.len(), 1, "{}", irs::diag::render::plain(&diags));
    assert_eq!(found[0].help.as_deref(), Some("did you mean `total`?"));
}

/// Every lowering and lint code's documented example parses in its language and, checked with
/// the bundled `serving` task as context where it needs a domain, reports that code.
#[test]
fn code_examples_report_their_code() {
    // These two need a domain and a problem of their own, which one example cannot hold.
    // W0107 needs more work than the lints' budget allows, which no example holds (its
    // tests in src/check/lints/budget.rs give the lints a small budget instead).
    let needs_own_problem = ["W0103", "W0106", "W0107"];
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let serving = |name: &str| std::fs::read_to_string(root.join("domains/serving").join(name)).unwrap();
    for code in irs::lower::codes::ALL.iter().chain(irs::check::lints::ALL.iter()) {
        let example = code.example;
        let (name, context) = if example.starts_with("domain") {
            ("example.irsd", String::new())
        } else if example.starts_with("problem") {
            ("example.irsp", format!("#- domain.irsd\n{}", serving("domain.irsd")))
        } else if example.starts_with("rules") {
            (
                "example.irs",
                format!("#- domain.irsd\n{}#- serving.irsp\n{}", serving("domain.irsd"), serving("serving.irsp")),
            )
        } else {
            panic!("{}: the example starts with no header", code.code);
        };
        let text = format!("{context}#- {name}\n{example}\n");
        let (unit, parse_diags) = unit_from(code.code, &text);
        assert!(parse_diags.is_empty(), "{}: {}", code.code, irs::diag::render::plain(&parse_diags));
        if needs_own_problem.contains(&code.code) {
            continue;
        }
        let (_, diags) = irs::check::check_unit(&unit);
        assert!(
            diags.iter().any(|d| d.code.code == code.code),
            "{}: example reports\n{}",
            code.code,
            irs::diag::render::plain(&diags)
        );
    }
}

/// The bundled scenes name their objects and tables in the reference dataset's vocabulary through
/// `alias` items, expanded per member.
#[test]
fn bundled_members_carry_the_dataset_aliases() {
    let aliases = |task: &str, member: &str| -> Vec<(String, String)> {
        let task = crate::common::bundled(task);
        let problem = task.lowered.problems.first().unwrap();
        let instance = &problem.instances().into_iter().find(|i| i.member == member).unwrap();
        instance.aliases.iter().map(|(n, a)| (n.clone(), a.clone())).collect()
    };
    let pairs = |list: &[(&str, &str)]| -> Vec<(String, String)> {
        list.iter().map(|(n, a)| (n.to_string(), a.to_string())).collect()
    };
    assert_eq!(
        aliases("pouring", "glasses_at=t123,jug_at=t2"),
        pairs(&[
            ("glass0", "obj0"),
            ("glass1", "obj1"),
            ("glass2", "obj2"),
            ("pitcher", "jug"),
            ("table_1", "table_south"),
            ("table_2", "table_north"),
            ("table_3", "table_west"),
            ("water_source", "table_watersource"),
        ])
    );
    // One glass fewer, one alias fewer: the comprehension follows the member.
    assert_eq!(aliases("pouring", "glasses_at=t1,jug_at=t3").iter().filter(|(n, _)| n.starts_with("glass")).count(), 1);
    assert_eq!(
        aliases("serving", "n=2,goal_at=dining,tray_at=counter"),
        pairs(&[("dining_table", "table_north"), ("kitchen_counter", "table_south"), ("kitchen_table", "table_east")])
    );
    // The handover tables already carry the dataset's compass names; only the roles are renamed.
    assert_eq!(
        aliases("handover", &crate::common::bundled("handover").member_name()),
        pairs(&[("table_obs", "table_obstacle"), ("table_panda", "table_handover")])
    );
}

/// Parses a multi-file text that must parse cleanly and lowers it.
fn lowered_from(case: &str, text: &str) -> irs::lower::Lowered {
    let (unit, parse_diags) = unit_from(case, text);
    assert!(parse_diags.is_empty(), "{}", irs::diag::render::plain(&parse_diags));
    irs::lower::lower_unit(&unit)
}

/// `goal forall` filters are evaluated by the IR evaluator: a name-valued parameter is in scope
/// and bare atoms ask the member's initial state.
#[test]
fn goal_filters_see_parameters_and_the_initial_state() {
    let text = "#- d.irsd\ndomain d\ntype item\ntype place\npredicate on(s: place, o: item)\npredicate dirty(o: item)\npredicate clean(o: item)\n#- p.irsp\nproblem p for d\nparam to in [a, b]\nobject a: place\nobject b: place\nobject o{i}: item for i in 1..4\ninit dirty(o{i}) for i in 1..2\ninit on(a, o4)\ngoal clean(o3)\ngoal forall o: item where dirty(o): clean(o)\ngoal forall o: item where not dirty(o) and not on(to, o): on(to, o)\n";
    let lowered = lowered_from("filters", text);
    assert!(lowered.diags.is_empty(), "{}", irs::diag::render::plain(&lowered.diags));
    let problem = lowered.problems.first().unwrap();
    let goals =
        |member: usize| -> Vec<String> { problem.instances()[member].goal.iter().map(|g| g.atom.text()).collect() };
    assert_eq!(goals(0), ["clean(o3)", "clean(o1)", "clean(o2)", "on(a, o3)"]);
    assert_eq!(goals(1), ["clean(o3)", "clean(o1)", "clean(o2)", "on(b, o3)", "on(b, o4)"]);
}

/// A `forall` fact over more bindings than lowering expands is an error, not a silently partial
/// goal.
#[test]
fn a_forall_fact_too_large_to_expand_is_an_error() {
    let text = "#- d.irsd\ndomain d\ntype item\npredicate near(a: item, b: item)\n#- p.irsp\nproblem p for d\nobject o{i}: item for i in 1..400\ngoal forall a: item, b: item where a != b: near(a, b)\n";
    let lowered = lowered_from("forall_overflow", text);
    assert!(lowered.diags.is_empty(), "lowering builds no member: {}", irs::diag::render::plain(&lowered.diags));
    let (unit, _) = unit_from("forall_overflow", text);
    let (_, diags) = irs::check::check_unit(&unit);
    let messages: Vec<(&str, &str)> =
        diags.iter().filter(|d| d.is_error()).map(|d| (d.code.code, d.message.as_str())).collect();
    assert_eq!(messages, [("E0315", "`forall` expands to more than 100000 bindings")]);
    assert!(lowered.problems[0].instances()[0].goal.is_empty());
}

/// A family of 10^6 members: lowering builds no member, `irsc check` checks the first
/// `check::MEMBER_LIMIT` members and says so, `irsc plan --scenario` and `irsc kg --scenario`
/// build the member they name, however late, and a late member's own errors are reported when it
/// is built.
#[test]
fn a_million_member_family_checks_its_first_members_and_plans_any_member() {
    let domain =
        "domain d\ntype item\npredicate held(o: item)\naction pick(o: item)\n  pre not held(o)\n  eff held(o)\n";
    let problem =
        "problem p for d\nparam a in 1..1000\nparam b in 1..1000\nobject o{i}: item for i in 1..a\ngoal held(o{a})\n";
    let late_error = "problem q for d\nparam a in 1..1000\nparam b in 1..1000\nobject o{i}: item for i in 1..a\ngoal held(o{(1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11)[a - 1]})\n";
    let (unit, _) = unit_from("million", &format!("#- d.irsd\n{domain}#- p.irsp\n{problem}"));
    let lowered = irs::lower::lower_unit(&unit);
    let family = &lowered.problems[0];
    assert_eq!((family.members, family.built.len()), (1_000_000, 0));
    assert_eq!(family.member(999_999).unwrap().name, "a=1000,b=1000");
    let checked = irs::check::check(&unit);
    let limit = irs::check::MEMBER_LIMIT;
    assert_eq!(checked.families, [irs::check::FamilyCheck { problem: "p".into(), members: 1_000_000, checked: limit }]);
    assert_eq!(checked.lowered.problems[0].built.keys().copied().collect::<Vec<_>>(), (0..limit).collect::<Vec<_>>());

    let sandbox = crate::cli::Sandbox::new("million");
    sandbox.write("d.irsd", domain).write("p.irsp", problem).write("q.irsp", late_error);
    let check = sandbox.run(&["check", "d.irsd", "p.irsp", "q.irsp"]);
    assert_eq!(check.code, 0, "{}{}", check.stdout, check.stderr);
    // The first 10,000 members are `a` = 1 to 10, so `q`'s error at `a=12` is not among them.
    for name in ["p", "q"] {
        let note = format!("note: checked the first 10000 of the 1000000 members of problem `{name}`\n");
        assert!(check.stdout.contains(&note), "{}", check.stdout);
    }
    assert!(check.stdout.ends_with("checked 3 files: 0 errors, 0 warnings\n"), "{}", check.stdout);
    let plan = sandbox.run(&["plan", "d.irsd", "p.irsp", "--scenario", "a=1000,b=1000"]);
    assert_eq!(plan.code, 0, "{}{}", plan.stdout, plan.stderr);
    assert!(plan.stdout.contains("(pick o1000)"), "{}", plan.stdout);
    let kg = sandbox.run(&["kg", "d.irsd", "p.irsp", "--scenario", "a=999,b=3"]);
    assert_eq!(kg.code, 0, "{}{}", kg.stdout, kg.stderr);
    assert!(kg.stdout.contains("object:o999") && !kg.stdout.contains("object:o1000"), "{}", kg.stdout);
    // Members up to `a=11` are fine; `a=12` indexes past the tuple, an error of that member only.
    let fine = sandbox.run(&["plan", "d.irsd", "q.irsp", "--scenario", "a=11,b=1"]);
    assert_eq!(fine.code, 0, "{}{}", fine.stdout, fine.stderr);
    let late = sandbox.run(&["plan", "d.irsd", "q.irsp", "--scenario", "a=12,b=1"]);
    assert_eq!(late.code, 1, "{}{}", late.stdout, late.stderr);
    assert!(late.stderr.contains("E0311"), "{}", late.stderr);
}

/// Objects are tied to frames by `of`, not by names: a body named otherwise is the object's, a
/// body of the object's name without `of` is not, abstract types need none, and `distance`
/// measures an object at the body tied to it.
#[test]
fn bodies_and_grippers_are_their_objects_by_declaration() {
    let text = "#- d.irsd\ndomain d\ntype item\ntype surface\ntype room\ntype hand\nconstant counter: surface\n\
                predicate on(s: surface, o: item)\n#- p.irsp\nproblem p for d\nabstract room\nobject mug: item\n\
                object kitchen: room\nobject claw: hand\ninit on(counter, mug)\n\
                body top of counter: box(1, 1, 0.1) at (5, 0, 0.6)\nbody of mug: box(0.1, 0.1, 0.1) at (5, 0, 0.7) on top\n\
                body counter: box(1, 1, 1) at (-5, 0, 0.5)\nrobot r\n  base fixed at (0, 0, 0)\n  gripper hand of claw on base\n";
    let (unit, parse_diags) = unit_from("ties", text);
    assert!(parse_diags.is_empty(), "{}", irs::diag::render::plain(&parse_diags));
    let (lowered, diags) = irs::check::check_unit(&unit);
    let errors: Vec<Diag> = diags.into_iter().filter(Diag::is_error).collect();
    assert!(errors.is_empty(), "{}", irs::diag::render::plain(&errors));
    let instance = lowered.problems.first().unwrap().instances().remove(0);
    assert_eq!(instance.body_of("counter").map(|b| b.name.as_str()), Some("top"));
    assert_eq!(instance.body_of("mug").map(|b| b.name.as_str()), Some("mug"));
    assert!(instance.body_of("kitchen").is_none());
    let scenery = instance.bodies.iter().find(|b| b.name == "counter").unwrap();
    assert_eq!(scenery.object, None);
    assert_eq!(instance.robots[0].grippers[0].object.as_deref(), Some("claw"));
    // `distance(counter, mug)` reads the tied body `top` at x = 5 (0.1 from the mug), not the
    // scenery `counter` at x = -5.
    let world = irs::lower::eval::World::new(&instance, &lowered.ir.types);
    let object = |name: &str| irs::ir::Term::Object(name.into(), Span::default());
    let distance = irs::ir::Num::Distance { from: object("counter"), to: object("mug"), span: Span::default() };
    let found = world.value(&lowered.ir, &distance, &mut Vec::new()).unwrap().unwrap();
    assert!((found - 0.1).abs() < 1e-12, "{found}");
}

/// A type in `abstract` that the domain does not declare is `unknown-type` at its name, and it
/// exempts nothing: the object of the misspelt type's intended one still needs a body.
#[test]
fn an_unknown_abstract_type_is_reported_and_exempts_nothing() {
    let text = "#- d.irsd\ndomain d\ntype room\n#- p.irsp\nproblem p for d\nabstract rooom\nobject kitchen: room\n\
                body wall: box(1, 1, 1) at (0, 0, 0.5)\n";
    let (unit, parse_diags) = unit_from("abstract", text);
    assert!(parse_diags.is_empty(), "{}", irs::diag::render::plain(&parse_diags));
    let (_, diags) = irs::check::check_unit(&unit);
    let codes: Vec<&str> = diags.iter().filter(|d| d.is_error()).map(|d| d.code.code).collect();
    assert_eq!(codes, ["E0101", "E0322"], "{}", irs::diag::render::plain(&diags));
    assert!(irs::diag::render::plain(&diags).contains("rooom"));
}
