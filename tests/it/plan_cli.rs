//! Integration tests: `irsc plan` and Ψ chaining on the bundled tasks and on small hand-made
//! domains (outcomes, exit codes, output formats, the IRS fallback).

use irs::decide::{self, Strategy};
use irs::driver::task::Task;
use irs::plan::chain::{chain, Chained, End};
use irs::plan::ground::ground;
use irs::plan::member::plan_member;
use irs::plan::search::{Algorithm, Heuristic, Options};
use irs::plan::validate::{parse_plan, validate};

use crate::cli::{root, run_in, Sandbox};
use crate::common::Built;
use crate::common::{bundled, ROOMS};

const TASKS: &[(&str, &str)] = &[("serving", "tray"), ("pouring", "pitcher"), ("handover", "panda_gripper")];

fn bfs() -> Options {
    Options {
        algorithm: Algorithm::Bfs,
        heuristic: Heuristic::Blind,
        budget_nodes: Some(1_000_000),
        budget_time: None,
        budget_memory: None,
    }
}

/// Greedy best-first with h_FF: every member in seconds even in a debug build, where
/// breadth-first search over the five-glass pouring members takes minutes.
fn gbfs() -> Options {
    Options { algorithm: Algorithm::Gbfs, heuristic: Heuristic::Hff, ..bfs() }
}

/// Plans every member of `task` with at most `max_goals` goal literals under `strategy` and hands
/// each validated chain to `check`.
fn plan_members(
    task: &Task,
    strategy: Strategy,
    options: &Options,
    max_goals: usize,
    mut check: impl FnMut(&str, &Chained),
) {
    let problem = &task.lowered.problems[0];
    for instance in problem.instances().iter().filter(|i| i.goal.len() <= max_goals) {
        let planned = plan_member(&task.lowered.ir, &task.lowered.rules, instance, strategy, options)
            .unwrap_or_else(|failure| panic!("{} {strategy:?}: {failure}", instance.member));
        let chained = planned.chained;
        assert_eq!(chained.end, End::Found, "{} {:?}: {:?}", instance.member, strategy, chained.phases);
        assert_eq!(planned.fallback, None, "{}", instance.member);
        // plan_member validated the plan; the validator's cost must be the search's.
        let valid = validate(&task.lowered.ir, instance, &chained.plan).unwrap();
        assert_eq!(valid.cost, chained.cost, "{}", instance.member);
        check(&instance.member, &chained);
    }
}

fn mentions(chained: &Chained, object: &str) -> bool {
    chained.plan.iter().any(|step| step.args.iter().any(|arg| arg == object))
}

#[test]
fn every_bundled_member_plans_and_validates_under_every_strategy() {
    for (name, auxiliary) in TASKS {
        let task = bundled(name);
        let members = task.lowered.problems[0].instances().len();
        let mut counts = [0usize; 3];
        plan_members(&task, Strategy::Always, &gbfs(), usize::MAX, |member, chained| {
            assert!(mentions(chained, auxiliary), "{name} {member}: always does not use `{auxiliary}`");
            assert_eq!(chained.phases.len(), 2, "{name} {member}: prepare then share");
            counts[0] += 1;
        });
        plan_members(&task, Strategy::Never, &gbfs(), usize::MAX, |member, chained| {
            assert!(!mentions(chained, auxiliary), "{name} {member}: never uses `{auxiliary}`: {:?}", chained.plan);
            assert_eq!(chained.phases.len(), 1);
            counts[1] += 1;
        });
        plan_members(&task, Strategy::Irs, &gbfs(), usize::MAX, |_, _| counts[2] += 1);
        assert_eq!(counts, [members; 3], "{name}");
    }
}

/// Breadth-first search reproduces the reference's plan shapes (reference-implementation.md
/// §3.4): items one by one without the tray, and all picks and places onto the tray, then one
/// pick and one carry with it.
#[test]
fn bfs_reproduces_the_reference_serving_plans() {
    let task = bundled("serving");
    let problem = &task.lowered.problems[0];
    let instance = &problem
        .instances()
        .into_iter()
        .find(|i| i.member == "n=3,goal_at=dining,tray_at=counter")
        .expect("member exists");
    let ground_task = ground(&task.lowered.ir, instance).unwrap();
    let texts = |strategy| {
        let decision = decide::decide(&task.lowered.rules, &task.lowered.ir, instance, strategy);
        let chained = chain(&ground_task, instance, &decision.psi, &decision.avoided(), &bfs()).unwrap();
        chained.plan.iter().map(|s| s.text()).collect::<Vec<_>>()
    };
    assert_eq!(
        texts(Strategy::Never),
        [
            "(pick pr2R obj0)",
            "(place pr2R obj0 dining_goal)",
            "(pick pr2R obj1)",
            "(place pr2R obj1 dining_goal)",
            "(pick pr2R obj2)",
            "(place pr2R obj2 dining_goal)"
        ]
    );
    assert_eq!(
        texts(Strategy::Always),
        [
            "(pick pr2R obj0)",
            "(place pr2R obj0 tray)",
            "(pick pr2R obj1)",
            "(place pr2R obj1 tray)",
            "(pick pr2R obj2)",
            "(place pr2R obj2 tray)",
            "(pick pr2R tray)",
            "(carry pr2R tray dining_goal)"
        ]
    );
}

/// The prepare phase only has the `using` actions: with the tray, serving's prepare plan has no
/// carry, and the share phase starts where prepare stopped.
#[test]
fn prepare_phase_uses_only_its_action_subset() {
    let task = bundled("serving");
    plan_members(&task, Strategy::Always, &bfs(), usize::MAX, |member, chained| {
        let prepare = &chained.phases[0];
        assert_eq!(prepare.actions.as_deref(), Some(&["pick".to_string(), "place".to_string()][..]));
        assert!(prepare.plan.iter().all(|s| s.action == "pick" || s.action == "place"), "{member}");
        let joined: Vec<_> = chained.phases.iter().flat_map(|p| p.plan.iter().cloned()).collect();
        assert_eq!(joined, chained.plan);
    });
}

/// Unit costs: breadth-first search is optimal per phase, and so is A* with an admissible
/// heuristic, so both give the same cost on every member (up to three goal objects: the larger
/// pouring members take minutes per strategy in a debug build).
#[test]
fn astar_costs_equal_bfs_costs_on_the_bundled_tasks() {
    for (name, _) in TASKS {
        let task = bundled(name);
        for strategy in [Strategy::Never, Strategy::Always] {
            let mut bfs_costs = Vec::new();
            plan_members(&task, strategy, &bfs(), 3, |_, chained| bfs_costs.push(chained.cost));
            for heuristic in [Heuristic::Hmax, Heuristic::Blind] {
                let astar = Options { algorithm: Algorithm::Astar, heuristic, ..bfs() };
                let mut index = 0;
                plan_members(&task, strategy, &astar, 3, |member, chained| {
                    assert_eq!(chained.cost, bfs_costs[index], "{name} {member} {strategy:?} {heuristic:?}");
                    index += 1;
                });
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// The binary
// ---------------------------------------------------------------------------------------------

fn json_of(stdout: &str) -> serde_json::Value {
    serde_json::from_str(stdout).unwrap_or_else(|err| panic!("stdout is not JSON ({err}):\n{stdout}"))
}

#[test]
fn plan_without_paths_plans_the_embedded_serving_task() {
    let sandbox = Sandbox::new("plan-embedded");
    let run = sandbox.run(&["plan", "--scenario", "n=3,goal_at=dining,tray_at=counter"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert!(run.stdout.contains("tray `tray`: use"), "{}", run.stdout);
    assert!(run.stdout.contains("plan for n=3,goal_at=dining,tray_at=counter: 8 steps, cost 8"), "{}", run.stdout);
    assert!(run.stdout.contains("   8. (carry pr2R tray dining_goal)"), "{}", run.stdout);
    let first = sandbox.run(&["plan"]);
    assert_eq!(first.code, 0, "{}", first.stderr);
    assert!(first.stdout.contains("plan for n=1,goal_at=counter,tray_at=counter: 2 steps"), "{}", first.stdout);
}

#[test]
fn plan_json_has_the_documented_fields() {
    let sandbox = Sandbox::new("plan-json");
    let domain = root().join("domains/pouring/domain.irsd");
    let problem = root().join("domains/pouring/pouring.irsp");
    let run = sandbox.run(&[
        "plan",
        domain.to_str().unwrap(),
        problem.to_str().unwrap(),
        "--strategy",
        "always",
        "--format",
        "json",
    ]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let value = json_of(&run.stdout);
    for key in ["outcome", "decision", "psi", "plan", "cost", "effort", "search", "phases", "member", "strategy"] {
        assert!(value.get(key).is_some(), "no `{key}` in {value}");
    }
    assert_eq!(value["outcome"], "found");
    assert_eq!(value["strategy"], "always");
    assert_eq!(value["decision"][0]["auxiliary"], "pitcher");
    assert_eq!(value["decision"][0]["use"], true);
    assert_eq!(value["psi"].as_array().unwrap().len(), 2);
    assert!(value["plan"][0].as_str().unwrap().starts_with('('));
    for key in ["expanded", "generated", "seconds"] {
        assert!(value["search"][key].is_number(), "search.{key} in {value}");
    }
    assert!(value["effort"].get("reference").is_some());
}

#[test]
fn plan_out_writes_an_ipc_plan_that_validate_accepts() {
    let sandbox = Sandbox::new("plan-out");
    let domain = root().join("domains/handover/domain.irsd");
    let problem = root().join("domains/handover/handover.irsp");
    let (domain, problem) = (domain.to_str().unwrap(), problem.to_str().unwrap());
    let scenario = ["--scenario", "objects_at=nse"];
    let run = sandbox.run(&[&["plan", domain, problem, "--plan-out", "out/plan.txt"][..], &scenario[..]].concat());
    assert_eq!(run.code, 0, "{}", run.stderr);
    let text = sandbox.read("out/plan.txt");
    assert!(text.ends_with(" (unit cost)\n"), "{text}");
    let steps = parse_plan(&text).unwrap();
    assert!(!steps.is_empty());
    let check = sandbox.run(&[&["validate", domain, problem, "out/plan.txt"][..], &scenario[..]].concat());
    assert_eq!(check.code, 0, "{}{}", check.stdout, check.stderr);
}

/// A three-room problem with the given doors: with the goal room locked the search proves
/// there is no plan (exit 3); a node budget of 1 stops a solvable search before the goal (exit 4).
fn rooms_problem(doors: &str) -> String {
    format!("problem p for rooms\nobject r1: room\nobject r2: room\nobject r3: room\ninit at(r1)\n{doors}goal at(r3)\n")
}

#[test]
fn plan_exit_codes_tell_unsolvable_from_budget() {
    let sandbox = Sandbox::new("plan-exits");
    sandbox.write("rooms/domain.irsd", ROOMS);
    sandbox.write("rooms/locked.irsp", rooms_problem("init door(r1, r2)\ninit door(r2, r1)\n"));
    sandbox.write("rooms/open.irsp", rooms_problem("init door(r1, r2)\ninit door(r2, r3)\n"));
    let locked = sandbox.run(&["plan", "rooms/domain.irsd", "rooms/locked.irsp", "--format", "json"]);
    assert_eq!(locked.code, 3, "{}{}", locked.stdout, locked.stderr);
    assert_eq!(json_of(&locked.stdout)["outcome"], "unsolvable");
    let human = sandbox.run(&["plan", "rooms/domain.irsd", "rooms/locked.irsp"]);
    assert_eq!(human.code, 3);
    assert!(human.stdout.contains("no plan for p"), "{}", human.stdout);
    let budget =
        sandbox.run(&["plan", "rooms/domain.irsd", "rooms/open.irsp", "--budget-nodes", "1", "--format", "json"]);
    assert_eq!(budget.code, 4, "{}{}", budget.stdout, budget.stderr);
    assert_eq!(json_of(&budget.stdout)["outcome"], "budget");
    let open = sandbox.run(&["plan", "rooms/domain.irsd", "rooms/open.irsp", "--search", "astar"]);
    assert_eq!(open.code, 0, "{}", open.stderr);
    assert!(open.stdout.contains("   2. (move r2 r3)"), "{}", open.stdout);
}

#[test]
fn plan_reports_bad_input_like_check_and_usage_errors_with_2() {
    let sandbox = Sandbox::new("plan-bad");
    sandbox.write("rooms/domain.irsd", ROOMS.replace("pre at(a)", "pre att(a)"));
    sandbox.write("rooms/p.irsp", rooms_problem("init door(r1, r3)\n"));
    let bad = sandbox.run(&["plan", "rooms/domain.irsd", "rooms/p.irsp"]);
    assert_eq!(bad.code, 1, "{}", bad.stderr);
    assert!(bad.stderr.contains("E0102"), "{}", bad.stderr);
    sandbox.write("rooms/domain.irsd", ROOMS);
    let scenario = sandbox.run(&["plan", "rooms/domain.irsd", "rooms/p.irsp", "--scenario", "n=2"]);
    assert_eq!(scenario.code, 2);
    assert!(scenario.stderr.contains("has no parameter `n`"), "{}", scenario.stderr);
    let heuristic = sandbox.run(&["plan", "rooms/domain.irsd", "rooms/p.irsp", "--heuristic", "hff"]);
    assert_eq!(heuristic.code, 2);
    assert!(heuristic.stderr.contains("no effect with `--search bfs`"), "{}", heuristic.stderr);
    let missing = sandbox.run(&["plan", "rooms/domain.irsd", "rooms/nope.irsp"]);
    assert_eq!(missing.code, 2);
    let time = sandbox.run(&["plan", "rooms/domain.irsd", "rooms/p.irsp", "--budget-time", "-1"]);
    assert_eq!(time.code, 2);
}

/// A crate that can be fetched with a cart only after the cart was prepared, where the rules say
/// use the cart but preparing it is impossible: IRS falls back to the plain goal, `always` does
/// not and reports the unreachable sub-goal.
const CARTS: &str = "domain carts
type thing
type cart
predicate here(t: thing)
predicate ready(c: cart)
predicate oiled(c: cart)
action fetch(t: thing)
  eff here(t)
action prime(c: cart)
  pre oiled(c)
  eff ready(c)
auxiliary cart(c: cart)
  prepare ready(c)
  using prime
  share fetch
";

#[test]
fn irs_falls_back_to_the_plain_goal_when_a_sub_goal_is_unreachable() {
    let sandbox = Sandbox::new("plan-fallback");
    sandbox.write("carts/domain.irsd", CARTS);
    sandbox.write("carts/p.irsp", "problem p for carts\nobject box: thing\nobject c1: cart\ngoal here(box)\n");
    sandbox.write(
        "rules/carts.irs",
        "rules r for carts\nrule always_cart: use cart\n  when goal here(_)\n  confidence 1.0\n  support 1\n",
    );
    let irs = sandbox.run(&["plan", "carts/domain.irsd", "carts/p.irsp", "--format", "json"]);
    assert_eq!(irs.code, 0, "{}{}", irs.stdout, irs.stderr);
    let value = json_of(&irs.stdout);
    assert_eq!(value["fallback"], "ready(c1)");
    assert_eq!(value["plan"], serde_json::json!(["(fetch box)"]));
    let always = sandbox.run(&["plan", "carts/domain.irsd", "carts/p.irsp", "--strategy", "always"]);
    assert_eq!(always.code, 3, "{}{}", always.stdout, always.stderr);
    assert!(always.stdout.contains("prepare `c1` is unreachable"), "{}", always.stdout);
}

/// The report without what docs/reference/cli.md allows to differ between two runs:
/// `search.seconds` and anything under a `timing` key, at any depth.
pub(crate) fn without_run_dependent(mut value: serde_json::Value) -> serde_json::Value {
    fn strip(value: &mut serde_json::Value) {
        match value {
            serde_json::Value::Object(map) => {
                map.remove("timing");
                map.values_mut().for_each(strip);
            }
            serde_json::Value::Array(items) => items.iter_mut().for_each(strip),
            _ => {}
        }
    }
    strip(&mut value);
    let seconds = value.get_mut("search").and_then(|s| s.as_object_mut()).and_then(|s| s.remove("seconds"));
    assert!(seconds.is_some_and(|s| s.is_number()), "no `search.seconds` in {value}");
    value
}

/// Same inputs, same output: the plan file byte for byte, and the JSON report but for the fields
/// the documentation names as run-dependent (search time, `timing`), for a plan found with an
/// auxiliary object, an IRS decision with a rule, and a run out of budget.
#[test]
fn plan_output_is_deterministic() {
    let sandbox = Sandbox::new("plan-determinism");
    let run = |extra: &[&str], out: &str| {
        let args = ["plan", "--search", "gbfs", "--format", "json", "--plan-out", out, "--force"];
        let run = sandbox.run(&[&args[..], extra].concat());
        assert!(run.code == 0 || run.code == 4, "{}", run.stderr);
        let plan = if run.code == 0 { sandbox.read(out) } else { String::new() };
        (without_run_dependent(json_of(&run.stdout)), plan)
    };
    for extra in [
        &["--scenario", "n=4,goal_at=kitchen,tray_at=kitchen"][..],
        &["--scenario", "n=3,goal_at=dining,tray_at=counter", "--strategy", "always"][..],
        &["--scenario", "n=5,goal_at=dining,tray_at=counter", "--budget-nodes", "5"][..],
    ] {
        let (first_json, first_plan) = run(extra, "a.plan");
        let (second_json, second_plan) = run(extra, "b.plan");
        assert_eq!(first_json, second_json, "{extra:?}");
        assert_eq!(first_plan, second_plan, "{extra:?}");
    }
}

// ---------------------------------------------------------------------------------------------
// The report's JSON Schema (docs/reference/plan-report.schema.json)
// ---------------------------------------------------------------------------------------------

/// The committed schema, compiled as draft 2020-12.
pub(crate) struct Schema {
    schemas: boon::Schemas,
    index: boon::SchemaIndex,
}

impl Schema {
    pub(crate) fn load() -> Schema {
        let path = root().join("docs/reference/plan-report.schema.json");
        let text = std::fs::read_to_string(&path).unwrap();
        let value: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert_eq!(value["$schema"], "https://json-schema.org/draft/2020-12/schema");
        let mut schemas = boon::Schemas::new();
        let mut compiler = boon::Compiler::new();
        compiler.set_default_draft(boon::Draft::V2020_12);
        let url = "file:///plan-report.schema.json";
        compiler.add_resource(url, value).unwrap();
        let index = compiler.compile(url, &mut schemas).unwrap_or_else(|e| panic!("{e:#}"));
        Schema { schemas, index }
    }

    /// `Err` with the validator's explanation when `value` is not a plan report.
    pub(crate) fn check(&self, value: &serde_json::Value) -> Result<(), String> {
        self.schemas.validate(value, self.index).map_err(|e| format!("{e:#}"))
    }
}

/// `irsc plan --format json` run in the repository, as a user runs it there.
fn plan_json(args: &[&str]) -> (i32, serde_json::Value) {
    let run = run_in(&root(), &[&["plan", "--format", "json"][..], args].concat(), &[]);
    assert!([0, 3, 4].contains(&run.code), "{args:?}: exit {}: {}", run.code, run.stderr);
    (run.code, json_of(&run.stdout))
}

/// The real output for every bundled member under every strategy validates against the schema
/// (greedy search keeps the debug build's run short; the report's shape does not depend on it).
#[test]
fn plan_json_of_every_bundled_member_and_strategy_matches_the_schema() {
    let schema = Schema::load();
    let mut runs: Vec<Vec<String>> = Vec::new();
    for (name, _) in TASKS {
        let task = bundled(name);
        for instance in &task.lowered.problems[0].instances() {
            for strategy in ["irs", "never", "always"] {
                runs.push(
                    [
                        format!("domains/{name}/domain.irsd"),
                        format!("domains/{name}/{name}.irsp"),
                        "--scenario".into(),
                        instance.member.clone(),
                        "--strategy".into(),
                        strategy.into(),
                        "--search".into(),
                        "gbfs".into(),
                    ]
                    .into(),
                );
            }
        }
    }
    assert_eq!(runs.len(), (45 + 165 + 15) * 3);
    let threads = std::thread::available_parallelism().map_or(2, usize::from).clamp(2, 4);
    let chunk = runs.len().div_ceil(threads);
    let checked = std::sync::atomic::AtomicUsize::new(0);
    std::thread::scope(|scope| {
        for part in runs.chunks(chunk) {
            let (schema, checked) = (&schema, &checked);
            scope.spawn(move || {
                for args in part {
                    let args: Vec<&str> = args.iter().map(String::as_str).collect();
                    let (code, value) = plan_json(&args);
                    assert_eq!(code, 0, "{args:?}");
                    assert_eq!(value["member"], args[3], "{args:?}");
                    schema.check(&value).unwrap_or_else(|e| panic!("{args:?}: {e}\n{value}"));
                    checked.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                }
            });
        }
    });
    assert_eq!(checked.into_inner(), runs.len());
}

/// Reports that are not found plans validate too: proved unsolvable, out of budget, the IRS
/// fallback, a PDDL task (no scene, so no effort) and A* with a heuristic.
#[test]
fn plan_json_of_failed_searches_and_pddl_tasks_matches_the_schema() {
    let schema = Schema::load();
    let sandbox = Sandbox::new("plan-schema");
    sandbox.write("rooms/domain.irsd", ROOMS);
    sandbox.write("rooms/locked.irsp", rooms_problem("init door(r1, r2)\ninit door(r2, r1)\n"));
    sandbox.write("carts/domain.irsd", CARTS);
    sandbox.write("carts/p.irsp", "problem p for carts\nobject box: thing\nobject c1: cart\ngoal here(box)\n");
    sandbox.write("rules/carts.irs", "rules r for carts\nrule always_cart: use cart\n  when goal here(_)\n");
    sandbox.write("domain.pddl", LIFT_DOMAIN).write("p0.pddl", LIFT_PROBLEM);
    let cases: &[(&[&str], i32, &str)] = &[
        (&["rooms/domain.irsd", "rooms/locked.irsp"], 3, "unsolvable"),
        (&["--scenario", "n=5,goal_at=dining,tray_at=counter", "--budget-nodes", "3"], 4, "budget"),
        (&["carts/domain.irsd", "carts/p.irsp"], 0, "found"),
        (&["carts/domain.irsd", "carts/p.irsp", "--strategy", "always"], 3, "unsolvable"),
        (&["domain.pddl", "p0.pddl"], 0, "found"),
        (&["--search", "astar", "--heuristic", "hadd"], 0, "found"),
        (&["--search", "astar", "--heuristic", "lmcut"], 0, "found"),
    ];
    for (args, code, outcome) in cases {
        let run = sandbox.run(&[&["plan", "--format", "json"][..], args].concat());
        assert_eq!(run.code, *code, "{args:?}: {}", run.stderr);
        let value = json_of(&run.stdout);
        assert_eq!(value["outcome"], *outcome, "{args:?}");
        schema.check(&value).unwrap_or_else(|e| panic!("{args:?}: {e}\n{value}"));
    }
}

/// A* with LM-cut and with h_max are both optimal: on members of the bundled tasks they find plans
/// of one cost (each validated before it is printed), LM-cut expanding no more states.
#[test]
fn astar_with_lmcut_finds_plans_as_cheap_as_with_hmax() {
    for scenario in ["n=3,goal_at=dining,tray_at=counter", "n=4,goal_at=kitchen,tray_at=dining"] {
        let run = |h: &str| plan_json(&["--scenario", scenario, "--search", "astar", "--heuristic", h]).1;
        let (hmax, lmcut) = (run("hmax"), run("lmcut"));
        assert_eq!(lmcut["outcome"], "found", "{lmcut}");
        assert_eq!(lmcut["search"]["heuristic"], "lmcut");
        assert_eq!(lmcut["cost"], hmax["cost"], "{scenario}");
        let expanded = |v: &serde_json::Value| v["search"]["expanded"].as_u64().unwrap();
        assert!(expanded(&lmcut) <= expanded(&hmax), "{scenario}: {} > {}", expanded(&lmcut), expanded(&hmax));
    }
}

/// The object at `path` (keys, and indexes into arrays) inside `value`.
fn object_at<'v>(
    value: &'v mut serde_json::Value,
    path: &[&str],
) -> &'v mut serde_json::Map<String, serde_json::Value> {
    let mut at = value;
    for step in path {
        at = match step.parse::<usize>() {
            Ok(index) => &mut at[index],
            Err(_) => &mut at[*step],
        };
    }
    at.as_object_mut().unwrap_or_else(|| panic!("no object at {path:?}"))
}

/// The schema holds the stable keys to their names: a real report with any of them removed or
/// renamed fails to validate, and so does one with a key the schema does not know.
#[test]
fn the_schema_rejects_a_report_without_a_stable_key() {
    let schema = Schema::load();
    let (_, report) = plan_json(&["--scenario", "n=3,goal_at=dining,tray_at=counter"]);
    schema.check(&report).unwrap();
    assert!(report["decision"][0]["rule"].is_string(), "{report}");
    // Each stable key as (path to its object, key).
    let stable: &[(&[&str], &str)] = &[
        (&[], "outcome"),
        (&["decision", "0"], "use"),
        (&["decision", "0"], "rule"),
        (&[], "psi"),
        (&[], "plan"),
        (&[], "cost"),
        (&["effort"], "reference"),
    ];
    for (path, key) in stable {
        let mut removed = report.clone();
        let held = object_at(&mut removed, path).remove(*key).unwrap_or_else(|| panic!("no `{key}` at {path:?}"));
        assert!(schema.check(&removed).is_err(), "`{key}` removed at {path:?} still validates");
        let mut renamed = removed.clone();
        object_at(&mut renamed, path).insert(format!("{key}s"), held);
        assert!(schema.check(&renamed).is_err(), "`{key}` renamed at {path:?} still validates");
    }
    let mut wrong = report.clone();
    wrong["outcome"] = serde_json::json!("solved");
    assert!(schema.check(&wrong).is_err(), "an unknown outcome validates");
}

/// A PDDL lift whose floors are named as elevators names its cars (`car0-0`): a `-` before a
/// digit, which our identifiers cannot spell.
const LIFT_DOMAIN: &str = "(define (domain lift-1)
  (:requirements :strips :typing)
  (:types car floor)
  (:predicates (at ?c - car ?f - floor) (above ?f1 - floor ?f2 - floor))
  (:action move-up
    :parameters (?c - car ?f1 - floor ?f2 - floor)
    :precondition (and (at ?c ?f1) (above ?f2 ?f1))
    :effect (and (not (at ?c ?f1)) (at ?c ?f2))))
";
const LIFT_PROBLEM: &str = "(define (problem lift-p0_1) (:domain lift-1)
  (:objects car0-0 - car f-0 f-1 f-2 - floor)
  (:init (at car0-0 f-0) (above f-1 f-0) (above f-2 f-1))
  (:goal (at car0-0 f-2)))
";

/// PDDL names our identifiers cannot spell (`car0-0`) are read as `car0_0` but written back as
/// the files spell them, so VAL and Fast Downward read irsc's plans, and irsc reads theirs.
#[test]
fn pddl_plans_use_the_pddl_files_own_names() {
    let sandbox = Sandbox::new("plan-pddl-names");
    sandbox.write("domain.pddl", LIFT_DOMAIN).write("p0.pddl", LIFT_PROBLEM);
    let run = sandbox.run(&["plan", "domain.pddl", "p0.pddl", "--plan-out", "p0.plan", "--format", "json"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let value = json_of(&run.stdout);
    assert_eq!(value["member"], "lift-p0_1");
    assert_eq!(value["plan"], serde_json::json!(["(move-up car0-0 f-0 f-1)", "(move-up car0-0 f-1 f-2)"]));
    let text = sandbox.read("p0.plan");
    assert_eq!(text, "(move-up car0-0 f-0 f-1)\n(move-up car0-0 f-1 f-2)\n; cost = 2 (unit cost)\n");
    let check = sandbox.run(&["validate", "domain.pddl", "p0.pddl", "p0.plan"]);
    assert_eq!(check.code, 0, "{}{}", check.stdout, check.stderr);
    // A plan in upper case (PDDL is case-insensitive) reads too.
    sandbox.write("upper.plan", "(MOVE-UP CAR0-0 F-0 F-1)\n(MOVE-UP CAR0-0 F-1 F-2)\n");
    let check = sandbox.run(&["validate", "domain.pddl", "p0.pddl", "upper.plan"]);
    assert_eq!(check.code, 0, "{}{}", check.stdout, check.stderr);
}

/// An exported domain beside the bundled rules (same domain name, no auxiliary declarations)
/// plans without looking the rules up.
#[test]
fn a_pddl_domain_does_not_pick_up_bundled_rules() {
    let sandbox = Sandbox::new("plan-pddl-rules");
    sandbox.copy("domains/serving/domain.irsd");
    sandbox.copy("domains/serving/serving.irsp");
    sandbox.copy("rules/serving.irs");
    let export = sandbox.run(&[
        "pddl",
        "export",
        "domains/serving/domain.irsd",
        "domains/serving/serving.irsp",
        "--out-dir",
        "out",
    ]);
    assert_eq!(export.code, 0, "{}", export.stderr);
    let problem = sandbox.listing("out").into_iter().find(|name| name != "domain.pddl").unwrap();
    let run = sandbox.run(&["plan", "out/domain.pddl", &format!("out/{problem}")]);
    assert_eq!(run.code, 0, "{}{}", run.stdout, run.stderr);
}

/// Every domain under tests/fixtures/ground/ lowers cleanly but cannot be grounded: `irsc plan`
/// prints the grounding error as a diagnostic with the code of its `# expect:` header, the
/// offending node's position, the enclosing action and a help line, and exits with 1; the code
/// is one `irsc explain` documents.
#[test]
fn plan_reports_what_cannot_be_grounded_as_a_diagnostic() {
    let fixtures = root().join("tests/fixtures/ground");
    let problem = std::fs::read_to_string(fixtures.join("problem.irsp")).unwrap();
    let mut domains: Vec<_> = std::fs::read_dir(&fixtures)
        .unwrap()
        .map(|entry| entry.unwrap().path())
        .filter(|path| path.extension().is_some_and(|ext| ext == "irsd"))
        .collect();
    domains.sort();
    assert!(domains.len() >= 2, "{domains:?}");
    for path in domains {
        let text = std::fs::read_to_string(&path).unwrap();
        let code = text.lines().next().and_then(|line| line.strip_prefix("# expect: ")).unwrap().trim();
        let sandbox = Sandbox::new("plan-ground");
        sandbox.write("d.irsd", &text);
        sandbox.write("p.irsp", &problem);
        let check = sandbox.run(&["check", "d.irsd", "p.irsp"]);
        assert_eq!(check.code, 0, "{}: {}", path.display(), check.stderr);
        let run = sandbox.run(&["plan", "d.irsd", "p.irsp"]);
        assert_eq!(run.code, 1, "{}: {}{}", path.display(), run.stdout, run.stderr);
        assert!(run.stderr.contains(code), "{}: {}", path.display(), run.stderr);
        // The diagnostic points into the action (line 5 or 6 of the fixture), not at the file's start.
        let position = run.stderr.lines().find_map(|line| line.split("[d.irsd:").nth(1)).unwrap();
        let line: usize = position.split(':').next().unwrap().parse().unwrap();
        assert!((5..=6).contains(&line), "{}: {}", path.display(), run.stderr);
        assert!(run.stderr.contains("in action `"), "{}: {}", path.display(), run.stderr);
        assert!(run.stderr.contains("help: "), "{}: {}", path.display(), run.stderr);
        let json = sandbox.run(&["--format", "json", "plan", "d.irsd", "p.irsp"]);
        assert_eq!(json.code, 1, "{}", json.stderr);
        assert!(format!("{}{}", json.stdout, json.stderr).contains(&format!("\"{code}\"")), "{}", json.stderr);
        let explain = sandbox.run(&["explain", code]);
        assert_eq!(explain.code, 0, "{}", explain.stderr);
        assert!(explain.stdout.starts_with(code), "{}", explain.stdout);
    }
}

// ---------------------------------------------------------------------------------------------
// The memory budget, JSON for every outcome, messages and help
// ---------------------------------------------------------------------------------------------

/// Five items carried to the dining table need a few thousand states: their counted memory is
/// far above 200 KiB, so `--budget-memory 200K` ends in the budget outcome (exit 4) naming the
/// memory budget, at the same point on every run, and a large budget finds the plan.
#[test]
fn plan_memory_budget_ends_in_the_budget_outcome_naming_memory() {
    let schema = Schema::load();
    let scenario = ["--scenario", "n=5,goal_at=dining,tray_at=counter"];
    let (code, found) = plan_json(&[&scenario[..], &["--budget-memory", "1G"]].concat());
    assert_eq!(code, 0, "{found}");
    assert_eq!(found["outcome"], "found");
    assert!(found["budget"].is_null(), "{found}");
    let used = found["search"]["memory"].as_u64().unwrap();
    assert!(used > 200 << 10, "the search counts only {used} bytes");
    let small = [&scenario[..], &["--budget-memory", "200K"]].concat();
    let (code, first) = plan_json(&small);
    assert_eq!(code, 4, "{first}");
    assert_eq!(first["outcome"], "budget");
    assert_eq!(first["budget"], "memory");
    assert_eq!(first["phases"].as_array().unwrap().last().unwrap()["budget"], "memory");
    assert!(first["search"]["memory"].as_u64().unwrap() > 200 << 10, "{first}");
    assert!(first["search"]["expanded"].as_u64().unwrap() < found["search"]["expanded"].as_u64().unwrap());
    schema.check(&first).unwrap_or_else(|e| panic!("{e}\n{first}"));
    let (_, second) = plan_json(&small);
    assert_eq!(without_run_dependent(first), without_run_dependent(second));
    // The node budget is named as such, and the human output says which budget ran out.
    let (code, nodes) = plan_json(&[&scenario[..], &["--budget-nodes", "3"]].concat());
    assert_eq!((code, &nodes["budget"]), (4, &serde_json::json!("nodes")), "{nodes}");
    let sandbox = Sandbox::new("plan-memory");
    let human = sandbox.run(&[&["plan"][..], &small].concat());
    assert_eq!(human.code, 4, "{}", human.stderr);
    assert!(human.stdout.contains("within the memory budget (stopped in prepare `tray`)"), "{}", human.stdout);
    assert!(human.stdout.contains("give it more with `--budget-memory"), "{}", human.stdout);
    for bad in ["0", "lots", "1.5G", "-3"] {
        let run = sandbox.run(&["plan", &format!("--budget-memory={bad}")]);
        assert_eq!(run.code, 2, "{bad}: {}", run.stdout);
        assert!(run.stderr.contains("is not a positive size"), "{bad}: {}", run.stderr);
    }
}

/// With `--format json` every failure is one JSON object on stdout that the schema accepts, with
/// nothing on stderr: a file with errors (its diagnostics as `check` gives them), a missing
/// file, a bad option value, an option clap rejects, a `--scenario` no member has.
#[test]
fn plan_json_failures_are_json_objects_on_stdout() {
    let schema = Schema::load();
    let sandbox = Sandbox::new("plan-json-fail");
    sandbox.write("rooms/domain.irsd", ROOMS);
    sandbox.write("bad/domain.irsd", ROOMS.replace("pre at(a)", "pre att(a)"));
    sandbox.write("rooms/p.irsp", rooms_problem("init door(r1, r3)\n"));
    sandbox.write("bad/p.irsp", rooms_problem("init door(r1, r3)\n"));
    let cases: &[(&[&str], i32, &str)] = &[
        (&["bad/domain.irsd", "bad/p.irsp"], 1, "E0102"),
        (&["rooms/domain.irsd", "rooms/nope.irsp"], 2, "cannot read"),
        (&["rooms/domain.irsd", "rooms/p.irsp", "--budget-time=-1"], 2, "not a positive number of seconds"),
        (&["rooms/domain.irsd", "rooms/p.irsp", "--budget-nodes", "many"], 2, "many"),
        (&["rooms/domain.irsd", "rooms/p.irsp", "--bogus"], 2, "--bogus"),
        (&["rooms/domain.irsd", "rooms/p.irsp", "--scenario", "n=2"], 2, "has no parameter `n`"),
    ];
    for (args, code, needle) in cases {
        for format in [&["--format", "json", "plan"][..], &["plan", "--format=json"][..]] {
            let run = sandbox.run(&[format, args].concat());
            assert_eq!(run.code, *code, "{args:?}: {}{}", run.stdout, run.stderr);
            assert_eq!(run.stderr, "", "{args:?}");
            let value = json_of(&run.stdout);
            assert_eq!(value["outcome"], "error", "{args:?}");
            assert!(run.stdout.contains(needle), "{args:?}: {}", run.stdout);
            schema.check(&value).unwrap_or_else(|e| panic!("{args:?}: {e}\n{value}"));
        }
    }
    let bad = sandbox.run(&["plan", "bad/domain.irsd", "bad/p.irsp", "--format", "json"]);
    let value = json_of(&bad.stdout);
    assert_eq!(value["diagnostics"][0]["code"], "E0102", "{value}");
    assert_eq!(value["diagnostics"][0]["file"], "bad/domain.irsd", "{value}");
    assert!(value["message"].is_null(), "{value}");
    // The environment variable selects JSON for a rejected command line too; human format
    // still gets clap's own message on stderr.
    let env = run_in(&sandbox.path("."), &["plan", "--bogus"], &[("IRSC_FORMAT", "json")]);
    assert_eq!(env.code, 2);
    assert_eq!(json_of(&env.stdout)["outcome"], "error");
    let human = sandbox.run(&["plan", "--bogus"]);
    assert_eq!((human.code, human.stdout.as_str()), (2, ""));
    assert!(human.stderr.contains("--bogus"), "{}", human.stderr);
}

/// The JSON carries what the human output shows: each step's effort share (the same three
/// decimals as the `effort +C` column, summing to the reference effort) and the rules that also
/// matched.
#[test]
fn plan_json_has_the_step_efforts_and_the_other_matching_rules() {
    // The hand-written rules, whose `far_goal` also matches this member.
    let hand = root().join("rules/handwritten/serving.irs").display().to_string();
    let args = ["--scenario", "n=3,goal_at=dining,tray_at=counter", "--rules", &hand];
    let (code, value) = plan_json(&args);
    assert_eq!(code, 0, "{value}");
    let human = Sandbox::new("plan-json-human").run(&[&["plan"][..], &args[..]].concat());
    let steps = value["effort"]["steps"].as_array().unwrap();
    assert_eq!(steps.len(), value["plan"].as_array().unwrap().len());
    let mut total = 0.0;
    for (index, step) in steps.iter().enumerate() {
        assert_eq!(step["step"], index + 1);
        let cost = step["cost"].as_f64().unwrap();
        total += cost;
        let column = format!("effort +{cost:.3}");
        let line = human
            .stdout
            .lines()
            .find(|l| l.contains(" effort +") && l.trim_start().starts_with(&format!("{}. ", index + 1)))
            .unwrap();
        assert!(line.ends_with(&column), "{line} vs {column}");
    }
    let reference = value["effort"]["reference"].as_f64().unwrap();
    assert!((total - reference).abs() < 1e-9, "{total} vs {reference}");
    assert_eq!(steps[0]["role"], "pick");
    let others = value["decision"][0]["others"].as_array().unwrap();
    assert_eq!(others.len(), 1, "{value}");
    assert_eq!(others[0]["rule"], "far_goal");
    assert_eq!(others[0]["use"], true);
    assert!(human.stdout.contains("also matched: `far_goal` (use, confidence 0.5333)"), "{}", human.stdout);
    assert!(value["diagnostics"].as_array().unwrap().is_empty(), "{value}");
}

/// A member whose effort cannot be computed (a scene without a robot) reports why as a
/// diagnostic with its registered code in the JSON, as the human output's `not defined` line.
#[test]
fn plan_json_reports_an_undefined_effort_as_a_diagnostic() {
    let sandbox = Sandbox::new("plan-effort-diag");
    sandbox.write("rooms/domain.irsd", ROOMS.replace("type room\n", "type room\ntype thing\n"));
    sandbox.write(
        "rooms/p.irsp",
        rooms_problem("init door(r1, r2)\ninit door(r2, r3)\n").replace(
            "init at(r1)\n",
            "init at(r1)\nobject box: thing\nabstract room\nbody of box: box(0.1, 0.1, 0.1) at (0, 0, 0)\n",
        ),
    );
    let run = sandbox.run(&["plan", "rooms/domain.irsd", "rooms/p.irsp", "--format", "json"]);
    assert_eq!(run.code, 0, "{}{}", run.stdout, run.stderr);
    let value = json_of(&run.stdout);
    assert!(value["effort"]["reference"].is_null(), "{value}");
    assert_eq!(value["diagnostics"][0]["name"], "effort-no-robot", "{value}");
    Schema::load().check(&value).unwrap_or_else(|e| panic!("{e}\n{value}"));
    let human = sandbox.run(&["plan", "rooms/domain.irsd", "rooms/p.irsp"]);
    assert!(human.stdout.contains("effort (reference): not defined"), "{}", human.stdout);
}

/// Counts agree with their nouns (`1 step`), a problem without parameters is named by its name
/// (not an empty member), and a chained plan says how the effort of each step was attributed.
#[test]
fn plan_messages_use_singular_nouns_member_names_and_the_effort_note() {
    let sandbox = Sandbox::new("plan-messages");
    sandbox.write("rooms/domain.irsd", ROOMS);
    sandbox.write("rooms/p.irsp", rooms_problem("init door(r1, r3)\n"));
    let run = sandbox.run(&["plan", "rooms/domain.irsd", "rooms/p.irsp", "--plan-out", "p.plan"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert!(run.stdout.starts_with("member p of `p` (strategy irs)\n"), "{}", run.stdout);
    assert!(run.stdout.contains("plan for p: 1 step, cost 1\n"), "{}", run.stdout);
    assert!(!run.stdout.contains("note: "), "a one-phase plan has no note: {}", run.stdout);
    let check = sandbox.run(&["validate", "rooms/domain.irsd", "rooms/p.irsp", "p.plan"]);
    assert_eq!(check.stdout, "plan valid for `p`: 1 step, cost 1\n");
    sandbox.write("empty.plan", "");
    let empty = sandbox.run(&["validate", "rooms/domain.irsd", "rooms/p.irsp", "empty.plan"]);
    assert_eq!(empty.code, 1);
    assert!(empty.stdout.contains("goal not reached after 0 steps"), "{}", empty.stdout);
    let chained = sandbox.run(&["plan", "--scenario", "n=3,goal_at=dining,tray_at=counter"]);
    let lines: Vec<&str> = chained.stdout.lines().collect();
    let at = lines.iter().position(|l| l.starts_with("effort (reference): ")).unwrap();
    assert!(lines[at + 1].starts_with("  note: effort is charged from the last step back"), "{}", chained.stdout);
    assert!(lines[at + 1].contains("the pick after it"), "{}", lines[at + 1]);
}

/// `irsc plan --help` ends with examples and the exit statuses, and the statuses are those of
/// docs/reference/cli.md's `irsc plan` section.
#[test]
fn plan_help_has_examples_and_the_documented_exit_statuses() {
    let sandbox = Sandbox::new("plan-help");
    let help = sandbox.run(&["plan", "--help"]);
    assert_eq!(help.code, 0, "{}", help.stderr);
    assert!(
        help.stdout.contains("Examples:\n  irsc plan --scenario n=3,goal_at=dining,tray_at=counter\n"),
        "{}",
        help.stdout
    );
    assert!(help.stdout.contains("--budget-memory <SIZE>"), "{}", help.stdout);
    let docs = std::fs::read_to_string(root().join("docs/reference/cli.md")).unwrap();
    let section = docs.split("## `irsc plan`").nth(1).unwrap().split("\n## ").next().unwrap();
    let section = section.split_whitespace().collect::<Vec<_>>().join(" ");
    let statuses = help.stdout.split("Exit status:\n").nth(1).unwrap();
    for status in 0..=4 {
        let line = statuses.lines().find(|l| l.trim_start().starts_with(&format!("{status} "))).unwrap();
        let words: Vec<&str> = line.split_whitespace().take(4).collect();
        assert_eq!(words.len(), 4, "{line}");
        let said = words.join(" ");
        assert!(section.contains(&said), "`{said}` is not in the docs' plan section");
    }
    assert!(section.contains("`--budget-memory SIZE`"), "the docs do not name --budget-memory");
}

/// A rule file that decides by vote: the report's decision holds the vote (bias, the matching
/// rules' weights, the score) and the provenance's hash and split, and still matches the schema.
#[test]
fn plan_json_of_a_vote_file_matches_the_schema() {
    let schema = Schema::load();
    let sandbox = Sandbox::new("plan-vote");
    sandbox.write(
        "vote.irs",
        "rules vote for serving\n  decide by vote bias -1\n\nrule many: use tray\n  when count(o: item) > 2.5\n  weight 0.75\n  source rrl dataset \"serving.jsonl\" hash \"fnv1a64:0123456789abcdef\" seed 0 split 0.8, 0.2\n\nrule far: use tray\n  when goal on(dining_goal, _)\n  weight 0.5\n",
    );
    let rules = sandbox.path("vote.irs").display().to_string();
    let (code, report) = plan_json(&[
        "domains/serving/domain.irsd",
        "domains/serving/serving.irsp",
        "--rules",
        &rules,
        "--scenario",
        "n=3,goal_at=dining,tray_at=counter",
    ]);
    assert_eq!(code, 0);
    schema.check(&report).unwrap();
    let decision = &report["decision"][0];
    assert_eq!(decision["use"], true);
    assert_eq!(decision["vote"]["score"], 0.25);
    assert_eq!(decision["vote"]["rules"].as_array().unwrap().len(), 2);
    assert_eq!(decision["provenance"]["hash"], "fnv1a64:0123456789abcdef");
    assert_eq!(decision["provenance"]["split"], serde_json::json!([0.8, 0.2]));
}
