//! Integration tests: validate (the plan validator and the plan-file reader).

use std::path::Path;

use crate::common::Built;
use irs::lower::{lower_unit, Lowered, Unit};
use irs::model::Step;
use irs::plan::validate::{parse_plan, validate, Failure, FailureKind, Validated};
use irs::source::SourceFile;

fn load(domain_text: &str, problem_text: &str) -> Lowered {
    let lowered = load_unchecked(domain_text, problem_text);
    assert!(lowered.diags.is_empty(), "{:?}", lowered.diags);
    lowered
}

/// Parses and lowers without requiring the lowering to be clean: the validator must cope with
/// domains that `irsc check` would reject.
fn load_unchecked(domain_text: &str, problem_text: &str) -> Lowered {
    let domain_file = SourceFile::new("domain.irsd", domain_text);
    let problem_file = SourceFile::new("problem.irsp", problem_text);
    let domain = irs::syntax::parse_domain(&domain_file);
    assert!(domain.diags.is_empty(), "{:?}", domain.diags);
    let problem = irs::syntax::parse_problem(&problem_file);
    assert!(problem.diags.is_empty(), "{:?}", problem.diags);
    let unit = Unit {
        domain: Some((domain_file, domain.ast.unwrap())),
        problems: vec![(problem_file, problem.ast.unwrap())],
        rules: Vec::new(),
    };
    lower_unit(&unit)
}

fn serving() -> Lowered {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("domains/serving");
    let domain = std::fs::read_to_string(root.join("domain.irsd")).unwrap();
    let problem = std::fs::read_to_string(root.join("serving.irsp")).unwrap();
    load(&domain, &problem)
}

fn steps(text: &str) -> Vec<Step> {
    parse_plan(text).unwrap()
}

/// Validates `plan` on the serving member named `member`.
fn run_serving(member: &str, plan: &str) -> Result<Validated, Failure> {
    let lowered = serving();
    let instance = &lowered.problems[0].instances().into_iter().find(|i| i.member == member).unwrap();
    // The validator resolves a lowercased `pr2r` to `pr2R`, the only object equal to it ignoring case.
    validate(&lowered.ir, instance, &steps(plan))
}

const N2: &str = "n=2,goal_at=dining,tray_at=counter";

const DIRECT: &str = "(pick pr2R obj0)
(place pr2R obj0 dining_goal)
(pick pr2R obj1)
(place pr2R obj1 dining_goal)
";

const TRAY: &str = "; the tray plan of the thesis
(pick pr2R obj0)
(place pr2R obj0 tray)
(pick pr2R obj1)
(place pr2R obj1 tray)
(pick pr2R tray)
(carry pr2R tray dining_goal)
; cost = 6 (unit cost)
";

fn fact(text: &str) -> irs::model::GroundAtom {
    let (pred, rest) = text.split_once('(').unwrap();
    let args = rest.trim_end_matches(')').split(", ").filter(|a| !a.is_empty()).map(str::to_string).collect();
    irs::model::GroundAtom { pred: pred.to_string(), args }
}

#[test]
fn serving_member_exists() {
    let lowered = serving();
    assert!(lowered.problems[0].instances().iter().any(|i| i.member == N2));
}

#[test]
fn serving_direct_plan_is_valid_with_cost_four() {
    let done = run_serving(N2, DIRECT).unwrap();
    assert_eq!(done.cost, 4.0);
    assert_eq!(done.steps, 4);
    assert!(done.final_state.contains(&fact("on(dining_goal, obj0)")));
    assert!(done.final_state.contains(&fact("on(dining_goal, obj1)")));
    assert!(!done.final_state.contains(&fact("on(kitchen_counter, obj0)")));
    assert!(!done.final_state.contains(&fact("busy(pr2R)")));
}

#[test]
fn serving_tray_plan_is_valid_with_cost_six() {
    let done = run_serving(N2, TRAY).unwrap();
    assert_eq!(done.cost, 6.0);
    assert_eq!(done.steps, 6);
    let want =
        ["on(dining_goal, obj0)", "on(dining_goal, obj1)", "on(dining_goal, tray)", "on(tray, obj0)", "on(tray, obj1)"];
    let got: Vec<String> = done.final_state.iter().map(|f| f.text()).collect();
    assert_eq!(got, want);
}

#[test]
fn serving_tray_plan_carried_twice_leaves_nothing_behind() {
    let plan = format!("{TRAY}(pick pr2R tray)\n(carry pr2R tray kitchen_table)\n");
    // The goal is no longer met, and the items moved with the tray.
    let err = run_serving(N2, &plan).unwrap_err();
    assert_eq!(
        err.kind,
        FailureKind::GoalNotReached { unmet: vec!["on(dining_goal, obj0)".into(), "on(dining_goal, obj1)".into()] }
    );
    assert_eq!(err.step, None);
    assert_eq!(
        err.to_string(),
        "goal not reached after 8 steps: goal literals `on(dining_goal, obj0)`, `on(dining_goal, obj1)` are false"
    );
}

#[test]
fn swapped_steps_fail_at_the_first_with_the_false_conjunct() {
    let plan = "(place pr2R obj0 dining_goal)\n(pick pr2R obj0)\n(pick pr2R obj1)\n(place pr2R obj1 dining_goal)\n";
    let err = run_serving(N2, plan).unwrap_err();
    assert_eq!(err.step, Some(1));
    assert_eq!(err.action, "(place pr2R obj0 dining_goal)");
    assert_eq!(err.kind, FailureKind::PreconditionFalse { conjunct: "holding(pr2R, obj0)".into() });
    assert_eq!(err.to_string(), "step 1 `(place pr2R obj0 dining_goal)`: precondition `holding(pr2R, obj0)` is false");
}

#[test]
fn dropped_step_fails_on_the_busy_gripper() {
    let plan = "(pick pr2R obj0)\n(pick pr2R obj1)\n(place pr2R obj1 dining_goal)\n";
    let err = run_serving(N2, plan).unwrap_err();
    assert_eq!(err.step, Some(2));
    assert_eq!(err.kind, FailureKind::PreconditionFalse { conjunct: "not busy(pr2R)".into() });
    assert_eq!(err.to_string(), "step 2 `(pick pr2R obj1)`: precondition `not busy(pr2R)` is false");
}

#[test]
fn wrong_object_fails_at_its_step() {
    let plan = "(pick pr2R obj0)\n(place pr2R obj1 dining_goal)\n";
    let err = run_serving(N2, plan).unwrap_err();
    assert_eq!(err.step, Some(2));
    assert_eq!(err.kind, FailureKind::PreconditionFalse { conjunct: "holding(pr2R, obj1)".into() });
}

#[test]
fn carry_onto_the_tray_itself_fails_on_the_inequality() {
    let plan = "(pick pr2R tray)\n(carry pr2R tray tray)\n";
    let err = run_serving(N2, plan).unwrap_err();
    assert_eq!(err.step, Some(2));
    assert_eq!(err.kind, FailureKind::PreconditionFalse { conjunct: "tray != tray".into() });
}

#[test]
fn unknown_action_is_reported() {
    let plan = "(pick pr2R obj0)\n(pik pr2R obj1)\n";
    let err = run_serving(N2, plan).unwrap_err();
    assert_eq!(err.step, Some(2));
    assert_eq!(err.kind, FailureKind::UnknownAction);
    assert_eq!(err.to_string(), "step 2 `(pik pr2R obj1)`: unknown action `pik` in domain `serving`");
}

#[test]
fn wrong_arity_is_reported() {
    let err = run_serving(N2, "(pick pr2R)\n").unwrap_err();
    assert_eq!(err.step, Some(1));
    assert_eq!(err.kind, FailureKind::BadArguments);
    assert_eq!(err.detail, "action `pick` takes 2 arguments, the step gives 1");
}

#[test]
fn wrong_type_and_unknown_object_are_reported() {
    let err = run_serving(N2, "(pick pr2R tray)\n(place pr2R tray dining_goal)\n").unwrap_err();
    assert_eq!(err.step, Some(2));
    assert_eq!(err.kind, FailureKind::BadArguments);
    assert_eq!(err.detail, "object `tray` of type `tray` cannot bind parameter `o` of type `item`");
    let err = run_serving(N2, "(pick pr2R obj7)\n").unwrap_err();
    assert_eq!(err.kind, FailureKind::BadArguments);
    assert_eq!(err.detail, "unknown object `obj7` for parameter `o`");
}

#[test]
fn goal_not_reached_lists_the_unmet_literals() {
    let err = run_serving(N2, "(pick pr2R obj0)\n(place pr2R obj0 dining_goal)\n").unwrap_err();
    assert_eq!(err.step, None);
    assert_eq!(err.kind, FailureKind::GoalNotReached { unmet: vec!["on(dining_goal, obj1)".into()] });
    assert_eq!(err.to_string(), "goal not reached after 2 steps: goal literal `on(dining_goal, obj1)` is false");
}

#[test]
fn empty_plan_on_an_unsolved_member_misses_the_goal() {
    let err = run_serving(N2, "").unwrap_err();
    assert!(matches!(err.kind, FailureKind::GoalNotReached { ref unmet } if unmet.len() == 2));
}

// ---------------------------------------------------------------------------------------------
// Small hand-written domains
// ---------------------------------------------------------------------------------------------

const TOY: &str = "domain toy
type block
type place
constant home: place
predicate at(b: block, p: place)
predicate marked(b: block)
predicate lit(p: place)
predicate linked(a: block, b: block)

action move(b: block, from: place, to: place)
  pre at(b, from) and from != to
  eff not at(b, _), at(b, to)
  cost 2

action touch(b: block, p: place)
  pre at(b, p)
  eff not at(b, _), at(b, p)

action paint(p: place)
  pre exists b: block: at(b, p)
  eff forall b: block where at(b, p): marked(b)

action light(p: place)
  pre forall b: block: marked(b)
  eff lit(p)

action tie(a: block, b: block)
  pre a = b or linked(a, b)
  eff linked(b, a)

action swap(p: place, q: place)
  pre p != q
  eff forall b: block where at(b, p): (not at(b, p), at(b, q)),
    forall b: block where at(b, q): (not at(b, q), at(b, p))
";

const TOY_PROBLEM: &str = "problem small for toy
object a: block
object b: block
object yard: place
init at(a, home), at(b, yard), linked(a, b)
goal at(a, yard)
";

fn run_toy(plan: &str) -> Result<Validated, Failure> {
    let lowered = load(TOY, TOY_PROBLEM);
    validate(&lowered.ir, &lowered.problems[0].instances()[0], &steps(plan))
}

fn final_facts(plan: &str) -> Vec<String> {
    let lowered = load(TOY, &TOY_PROBLEM.replace("goal at(a, yard)", "goal linked(a, b)"));
    let done = validate(&lowered.ir, &lowered.problems[0].instances()[0], &steps(plan)).unwrap();
    done.final_state.iter().map(|f| f.text()).collect()
}

#[test]
fn action_costs_are_summed() {
    let done = run_toy("(move a home yard)\n(touch a yard)\n").unwrap();
    assert_eq!(done.cost, 3.0);
}

#[test]
fn equality_in_preconditions() {
    let err = run_toy("(move a home home)\n").unwrap_err();
    assert_eq!(err.kind, FailureKind::PreconditionFalse { conjunct: "home != home".into() });
    // `a = b or linked(a, b)`: the first disjunct holds for equal bindings, the second for a, b.
    assert!(final_facts("(tie a a)\n(tie a b)\n").contains(&"linked(b, a)".to_string()));
    let err = run_toy("(tie b a)\n").unwrap_err();
    assert_eq!(err.kind, FailureKind::PreconditionFalse { conjunct: "b = a or linked(b, a)".into() });
}

#[test]
fn wildcard_delete_removes_every_match_and_adds_come_after_deletes() {
    let facts = final_facts("(move b yard home)\n(touch b home)\n");
    assert!(facts.contains(&"at(b, home)".to_string()));
    assert!(!facts.contains(&"at(b, yard)".to_string()));
}

#[test]
fn exists_and_forall_preconditions() {
    let err = run_toy("(paint yard)\n(light home)\n(move a home yard)\n").unwrap_err();
    assert_eq!(err.step, Some(2));
    assert_eq!(err.kind, FailureKind::PreconditionFalse { conjunct: "forall b: block: marked(b)".into() });
    let done = run_toy("(paint yard)\n(paint home)\n(light home)\n(move a home yard)\n").unwrap();
    assert!(done.final_state.contains(&fact("lit(home)")));
    assert!(done.final_state.contains(&fact("marked(a)")));
    let lowered = load(TOY, &TOY_PROBLEM.replace("init at(a, home), at(b, yard)", "init at(a, home)"));
    let err = validate(&lowered.ir, &lowered.problems[0].instances()[0], &steps("(paint yard)")).unwrap_err();
    assert_eq!(err.kind, FailureKind::PreconditionFalse { conjunct: "exists b: block: at(b, yard)".into() });
}

#[test]
fn conditional_effects_read_the_state_before_the_step() {
    // Sequential application would move `a` to the yard and straight back home.
    let facts = final_facts("(swap home yard)\n");
    assert!(facts.contains(&"at(a, yard)".to_string()));
    assert!(facts.contains(&"at(b, home)".to_string()));
    assert!(!facts.contains(&"at(a, home)".to_string()));
    assert!(!facts.contains(&"at(b, yard)".to_string()));
    // A filter that matches nothing applies nothing.
    let facts = final_facts("(paint home)\n");
    assert!(facts.contains(&"marked(a)".to_string()));
    assert!(!facts.contains(&"marked(b)".to_string()));
}

#[test]
fn negative_goal_literals_must_be_false() {
    let lowered = load(TOY, &TOY_PROBLEM.replace("goal at(a, yard)", "goal not at(a, home)"));
    let instance = &lowered.problems[0].instances()[0];
    let err = validate(&lowered.ir, instance, &[]).unwrap_err();
    assert_eq!(err.kind, FailureKind::GoalNotReached { unmet: vec!["not at(a, home)".into()] });
    assert!(validate(&lowered.ir, instance, &steps("(move a home yard)")).is_ok());
}

// ---------------------------------------------------------------------------------------------
// Plan files
// ---------------------------------------------------------------------------------------------

#[test]
fn parse_plan_reads_ipc_plan_files() {
    let text =
        "; a comment\n\n(PICK Pr2R obj0)  ; trailing\n0: (place pr2r obj0 tray) [1]\n(noop)\n; cost = 3 (unit cost)\n";
    let plan = parse_plan(text).unwrap();
    let texts: Vec<String> = plan.iter().map(Step::text).collect();
    // Names are kept as written: the validator matches them exactly before ignoring case.
    assert_eq!(texts, ["(PICK Pr2R obj0)", "(place pr2r obj0 tray)", "(noop)"]);
}

#[test]
fn parse_plan_rejects_malformed_lines() {
    let err = parse_plan("(pick a b)\npick a b\n").unwrap_err();
    assert_eq!(err.line, 2);
    assert_eq!(err.to_string(), "line 2: expected a step like `(pick pr2R obj0)`, found `pick a b`");
    assert_eq!(parse_plan("()").unwrap_err().message, "empty step `()`");
    assert_eq!(parse_plan("(a (b))").unwrap_err().line, 1);
}

#[test]
fn every_serving_member_accepts_the_direct_and_the_tray_plan() {
    let lowered = serving();
    let instances = &lowered.problems[0].instances();
    assert_eq!(instances.len(), 45);
    for instance in instances {
        let items: Vec<&String> = instance.objects.iter().filter(|(_, t)| *t == "item").map(|(n, _)| n).collect();
        let region = instance.objects.iter().find(|(_, t)| *t == "region").map(|(n, _)| n.clone()).unwrap();
        let mut direct = String::new();
        let mut tray = String::new();
        for item in &items {
            direct.push_str(&format!("(pick pr2R {item})\n(place pr2R {item} {region})\n"));
            tray.push_str(&format!("(pick pr2R {item})\n(place pr2R {item} tray)\n"));
        }
        tray.push_str(&format!("(pick pr2R tray)\n(carry pr2R tray {region})\n"));
        let n = items.len() as f64;
        let done = validate(&lowered.ir, instance, &steps(&direct)).unwrap();
        assert_eq!(done.cost, 2.0 * n, "{}", instance.member);
        let done = validate(&lowered.ir, instance, &steps(&tray)).unwrap();
        assert_eq!(done.cost, 2.0 * n + 2.0, "{}", instance.member);
        // Without its last step, neither plan reaches the goal.
        let mut short = steps(&tray);
        short.pop();
        let err = validate(&lowered.ir, instance, &short).unwrap_err();
        assert_eq!(
            err.kind,
            FailureKind::GoalNotReached { unmet: instance.goal.iter().map(|g| g.atom.text()).collect() }
        );
    }
}

#[test]
fn handover_plans_through_the_helper_and_the_zone_rule() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("domains/handover");
    let lowered = load(
        &std::fs::read_to_string(root.join("domain.irsd")).unwrap(),
        &std::fs::read_to_string(root.join("handover.irsp")).unwrap(),
    );
    let instance = &lowered.problems[0].instances()[0];
    let items: Vec<&String> = instance.objects.iter().filter(|(_, t)| *t == "item").map(|(n, _)| n).collect();
    let mut plan = String::new();
    for item in &items {
        plan.push_str(&format!(
            "(pick pr2R {item})\n(place pr2R {item} table_panda)\n\
             (handover_pick panda_gripper {item} table_panda)\n(place panda_gripper {item} goal_area)\n"
        ));
    }
    let done = validate(&lowered.ir, instance, &steps(&plan)).unwrap();
    assert_eq!(done.cost, 4.0 * items.len() as f64);
    // The PR2 may put items on the helper's table but never take them from it.
    let item = items[0];
    let bad = format!("(pick pr2R {item})\n(place pr2R {item} table_panda)\n(pick pr2R {item})\n");
    let err = validate(&lowered.ir, instance, &steps(&bad)).unwrap_err();
    assert_eq!(err.step, Some(3));
    assert_eq!(err.kind, FailureKind::PreconditionFalse { conjunct: format!("not exists z: zone: on(z, {item})") });
    // The helper cannot take an item that is not on its table.
    let bad = format!("(handover_pick panda_gripper {item} table_panda)\n");
    let err = validate(&lowered.ir, instance, &steps(&bad)).unwrap_err();
    assert_eq!(err.kind, FailureKind::PreconditionFalse { conjunct: format!("on(table_panda, {item})") });
}

#[test]
fn count_comparisons_in_preconditions() {
    let domain = TOY.replace(
        "action light(p: place)\n  pre forall b: block: marked(b)",
        "action light(p: place)\n  pre count(b: block where marked(b)) >= 2",
    );
    let lowered = load(&domain, TOY_PROBLEM);
    let instance = &lowered.problems[0].instances()[0];
    let err = validate(&lowered.ir, instance, &steps("(paint yard)\n(light home)")).unwrap_err();
    assert_eq!(err.step, Some(2));
    assert_eq!(err.kind, FailureKind::PreconditionFalse { conjunct: "count(b: block where marked(b)) >= 2".into() });
    let plan = "(paint yard)\n(paint home)\n(light home)\n(move a home yard)";
    assert!(validate(&lowered.ir, instance, &steps(plan)).is_ok());
}

#[test]
fn geometric_features_are_reported_as_unsupported() {
    let domain = TOY.replace(
        "action light(p: place)\n  pre forall b: block: marked(b)",
        "action light(p: place)\n  pre distance(a, b) < 1",
    );
    // Lowering rejects `distance` in a precondition; the validator must still not guess.
    let lowered = load_unchecked(&domain, TOY_PROBLEM);
    assert!(!lowered.diags.is_empty());
    let instance = &lowered.problems[0].instances()[0];
    let err = validate(&lowered.ir, instance, &steps("(light home)")).unwrap_err();
    assert_eq!(err.kind, FailureKind::Unsupported);
    assert_eq!(err.to_string(), "step 1 `(light home)`: `distance` cannot be evaluated on a symbolic state");
}

#[test]
fn quantifiers_over_several_variables() {
    let domain = TOY.replace(
        "action light(p: place)\n  pre forall b: block: marked(b)",
        "action light(p: place)\n  pre (exists x: block, y: block: linked(y, x)) and forall x: block, y: block where linked(x, y): marked(y)",
    );
    let lowered = load(&domain, TOY_PROBLEM);
    let instance = &lowered.problems[0].instances()[0];
    let err = validate(&lowered.ir, instance, &steps("(light home)")).unwrap_err();
    assert_eq!(
        err.kind,
        FailureKind::PreconditionFalse { conjunct: "forall x: block, y: block where linked(x, y): marked(y)".into() }
    );
    // Only `b` needs marking: `linked(a, b)` is the only link.
    assert!(validate(&lowered.ir, instance, &steps("(paint yard)\n(light home)\n(move a home yard)")).is_ok());
    let lowered = load(&domain, &TOY_PROBLEM.replace(", linked(a, b)", ""));
    let instance = &lowered.problems[0].instances()[0];
    let err = validate(&lowered.ir, instance, &steps("(light home)")).unwrap_err();
    assert_eq!(err.kind, FailureKind::PreconditionFalse { conjunct: "exists x: block, y: block: linked(y, x)".into() });
}

#[test]
fn a_quantifier_over_too_many_bindings_fails_the_step_instead_of_guessing() {
    // 32 places and four variables: 32^4 = 1,048,576 bindings, past the validator's limit.
    let domain = TOY.replace(
        "action light(p: place)\n  pre forall b: block: marked(b)",
        "action light(p: place)\n  pre forall w: place, x: place, y: place, z: place: w = w",
    );
    let places: String = (0..30).map(|i| format!("object extra{i}: place\n")).collect();
    let problem = TOY_PROBLEM.replace("object yard: place\n", &format!("object yard: place\n{places}"));
    let lowered = load(&domain, &problem);
    let instance = &lowered.problems[0].instances()[0];
    assert_eq!(instance.objects.values().filter(|t| *t == "place").count(), 32);
    let err = validate(&lowered.ir, instance, &steps("(light home)")).unwrap_err();
    assert_eq!(err.step, Some(1));
    assert_eq!(err.kind, FailureKind::TooManyBindings);
    assert_eq!(
        err.to_string(),
        format!(
            "step 1 `(light home)`: a quantifier ranges over more than {} bindings",
            irs::plan::validate::MAX_BINDINGS
        )
    );
    // Three variables (32,768 bindings) are within the limit, and the condition holds.
    let three = domain
        .replace("forall w: place, x: place, y: place, z: place: w = w", "forall x: place, y: place, z: place: x = x");
    let lowered = load(&three, &problem);
    let instance = &lowered.problems[0].instances()[0];
    let err = validate(&lowered.ir, instance, &steps("(light home)")).unwrap_err();
    assert!(matches!(err.kind, FailureKind::GoalNotReached { .. }), "{err}");
}

// ---------------------------------------------------------------------------------------------
// Names equal up to case (tests/fixtures/validate/cased: objects `A`, `a`, `Bb`, `bB`, actions
// `finish`, `Finish`)
// ---------------------------------------------------------------------------------------------

const CASED: &str = "tests/fixtures/validate/cased";

fn cased() -> Lowered {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join(CASED);
    let domain = std::fs::read_to_string(root.join("domain.irsd")).unwrap();
    let problem = std::fs::read_to_string(root.join("cased.irsp")).unwrap();
    load(&domain, &problem)
}

#[test]
fn exact_names_win_over_names_equal_ignoring_case() {
    let lowered = cased();
    let instance = &lowered.problems[0].instances()[0];
    // `A` is the goal's object: binding `a` instead misses the goal.
    let done = validate(&lowered.ir, instance, &steps("(finish A)")).unwrap();
    assert!(done.final_state.iter().any(|fact| fact.text() == "done(A)"));
    let err = validate(&lowered.ir, instance, &steps("(Finish a)")).unwrap_err();
    assert!(matches!(err.kind, FailureKind::GoalNotReached { .. }), "{err}");
}

#[test]
fn a_name_equal_to_several_only_ignoring_case_is_ambiguous() {
    let lowered = cased();
    let instance = &lowered.problems[0].instances()[0];
    let err = validate(&lowered.ir, instance, &steps("(finish bb)")).unwrap_err();
    assert_eq!(err.kind, FailureKind::AmbiguousName { candidates: vec!["Bb".to_string(), "bB".to_string()] });
    assert_eq!(
        err.to_string(),
        "step 1 `(finish bb)`: object `bb` matches `Bb` and `bB` only ignoring case, and none exactly"
    );
    assert_eq!(err.code().map(|code| code.code), Some("E0731"));
    let err = validate(&lowered.ir, instance, &steps("(finish A)\n(FINISH A)")).unwrap_err();
    assert_eq!(err.step, Some(2));
    assert_eq!(err.kind, FailureKind::AmbiguousName { candidates: vec!["Finish".to_string(), "finish".to_string()] });
    // The diagnostic points at the step in the plan file.
    let text = "; plan\n(finish A)\n  (FINISH A) ; two actions match\n";
    let located = irs::plan::validate::parse_plan_located(text).unwrap();
    let spans: Vec<_> = located.iter().map(|(_, span)| *span).collect();
    let plan: Vec<Step> = located.into_iter().map(|(step, _)| step).collect();
    let err = validate(&lowered.ir, instance, &plan).unwrap_err();
    let diag = err.diag(&SourceFile::new("p.plan", text), &spans).unwrap();
    assert_eq!(&text[diag.primary.span.start..diag.primary.span.end], "(FINISH A)");
    assert!(diag.help.as_deref().unwrap().contains("`Finish` or `finish`"));
    // A unique case-insensitive match still resolves, as for lowercased IPC plans.
    assert!(run_serving(N2, &DIRECT.to_lowercase()).is_ok());
}

/// `irsc plan`'s own plan of a task with `A` and `a` validates; a plan naming neither spelling of
/// `Bb`/`bB` is a finding with its code, on stderr and in the JSON.
#[test]
fn validate_accepts_plans_own_plan_when_names_differ_only_in_case() {
    let sandbox = crate::cli::Sandbox::new("validate-cased");
    let (domain, problem) = (format!("{CASED}/domain.irsd"), format!("{CASED}/cased.irsp"));
    sandbox.copy(&domain);
    sandbox.copy(&problem);
    let run = sandbox.run(&["plan", &domain, &problem, "--plan-out", "cased.plan"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert!(sandbox.read("cased.plan").starts_with("(finish A)\n"), "{}", sandbox.read("cased.plan"));
    let run = sandbox.run(&["validate", &domain, &problem, "cased.plan"]);
    assert_eq!((run.code, run.stdout.as_str()), (0, "plan valid for `cased`: 1 step, cost 1\n"), "{}", run.stderr);
    sandbox.write("ambiguous.plan", "(finish bb)\n");
    let run = sandbox.run(&["validate", &domain, &problem, "ambiguous.plan"]);
    assert_eq!(run.code, 1, "{}", run.stderr);
    assert!(
        run.stderr.contains("E0731 plan-name-ambiguous") && run.stderr.contains("ambiguous.plan:1:1"),
        "{}",
        run.stderr
    );
    let run = sandbox.run(&["--format", "json", "validate", &domain, &problem, "ambiguous.plan"]);
    let value: serde_json::Value = serde_json::from_str(&run.stdout).unwrap();
    assert_eq!((run.code, value["code"].as_str()), (1, Some("E0731")));
}
