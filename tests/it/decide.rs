//! Integration tests: the IRS decision on the bundled tasks, the baselines and Ψ.

use std::path::Path;

use crate::common::Built;
use irs::decide::{decide, Decision, Strategy, SubGoalKind};
use irs::lower::{lower_unit, Lowered, Unit};
use irs::plan::chain::{chain, End};
use irs::plan::ground::ground;
use irs::plan::search::{Algorithm, Heuristic, Options};
use irs::source::SourceFile;
use irs::syntax::{parse_domain, parse_problem, parse_rules};

/// The members whose reference label is 1 (use), as `python3 benches/reference_labels.py
/// --members` prints them.
const SERVING_USE: &[&str] = &[
    "n=2,goal_at=dining,tray_at=counter",
    "n=2,goal_at=dining,tray_at=kitchen",
    "n=3,goal_at=dining,tray_at=counter",
    "n=3,goal_at=dining,tray_at=kitchen",
    "n=4,goal_at=kitchen,tray_at=kitchen",
    "n=4,goal_at=dining,tray_at=counter",
    "n=4,goal_at=dining,tray_at=kitchen",
    "n=5,goal_at=kitchen,tray_at=kitchen",
    "n=5,goal_at=dining,tray_at=counter",
    "n=5,goal_at=dining,tray_at=kitchen",
];
const HANDOVER_USE: &[&str] =
    &["objects_at=s", "objects_at=e", "objects_at=ss", "objects_at=se", "objects_at=sss", "objects_at=ees"];

struct Task {
    lowered: Lowered,
}

fn load(task: &str) -> Task {
    load_with(task, |text| text, None)
}

/// Loads a bundled task, the domain text passed through `edit_domain`, the rules replaced by
/// `rules` when given.
fn load_with(task: &str, edit_domain: impl Fn(String) -> String, rules: Option<&str>) -> Task {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let read = |path: &Path| std::fs::read_to_string(root.join(path)).unwrap();
    let domain_path = Path::new("domains").join(task).join("domain.irsd");
    let problem_path = Path::new("domains").join(task).join(format!("{task}.irsp"));
    let rules_path = Path::new("rules/handwritten").join(format!("{task}.irs"));
    let domain_file = SourceFile::new(domain_path.display().to_string(), edit_domain(read(&domain_path)));
    let problem_file = SourceFile::new(problem_path.display().to_string(), read(&problem_path));
    let rules_text = rules.map_or_else(|| read(&rules_path), str::to_string);
    let rules_file = SourceFile::new(rules_path.display().to_string(), rules_text);
    let domain = parse_domain(&domain_file).ast.unwrap();
    let problem = parse_problem(&problem_file).ast.unwrap();
    let rules = parse_rules(&rules_file).ast.unwrap();
    let unit = Unit {
        domain: Some((domain_file, domain)),
        problems: vec![(problem_file, problem)],
        rules: vec![(rules_file, rules)],
    };
    let lowered = lower_unit(&unit);
    assert!(lowered.diags.is_empty(), "{task}: {:?}", lowered.diags);
    Task { lowered }
}

impl Task {
    fn decisions(&self, strategy: Strategy) -> Vec<Decision> {
        let problem = &self.lowered.problems[0];
        assert_eq!(problem.instances().len(), problem.members);
        problem
            .instances()
            .iter()
            .map(|instance| decide(&self.lowered.rules, &self.lowered.ir, instance, strategy))
            .collect()
    }
}

fn used_members(decisions: &[Decision]) -> Vec<&str> {
    decisions.iter().filter(|d| d.used().count() > 0).map(|d| d.member.as_str()).collect()
}

#[test]
fn serving_rules_decide_as_the_reference_labels() {
    let decisions = load("serving").decisions(Strategy::Irs);
    assert_eq!(decisions.len(), 45);
    let mut used = used_members(&decisions);
    let mut expected = SERVING_USE.to_vec();
    used.sort_unstable();
    expected.sort_unstable();
    assert_eq!(used, expected);
    for decision in &decisions {
        assert_eq!(decision.objects.len(), 1, "{}: one tray", decision.member);
        let tray = &decision.objects[0];
        if tray.rule.is_none() {
            assert!(!tray.used, "{}: no match means avoid", decision.member);
            assert!(tray.reason.contains("no rule"), "{}", tray.reason);
        }
    }
}

#[test]
fn handover_rules_decide_as_the_reference_labels() {
    let decisions = load("handover").decisions(Strategy::Irs);
    assert_eq!(decisions.len(), 15);
    let mut used = used_members(&decisions);
    let mut expected = HANDOVER_USE.to_vec();
    used.sort_unstable();
    expected.sort_unstable();
    assert_eq!(used, expected);
}

#[test]
fn pouring_rules_decide_as_the_reference_label_counts() {
    let decisions = load("pouring").decisions(Strategy::Irs);
    assert_eq!(decisions.len(), 165);
    let used = used_members(&decisions).len();
    assert_eq!((used, decisions.len() - used), (139, 26));
}

#[test]
fn baselines_use_nothing_or_everything() {
    for task in ["serving", "pouring", "handover"] {
        let task_data = load(task);
        for decision in task_data.decisions(Strategy::Never) {
            assert!(!decision.objects.is_empty());
            assert!(decision.objects.iter().all(|o| !o.used && o.rule.is_none()), "{task} {}", decision.member);
            assert_eq!(decision.psi.len(), 1);
            assert_eq!(decision.psi[0].kind, SubGoalKind::Goal);
        }
        for decision in task_data.decisions(Strategy::Always) {
            assert!(decision.objects.iter().all(|o| o.used && o.rule.is_none()), "{task} {}", decision.member);
            assert_eq!(decision.psi.len(), 2 * decision.objects.len());
        }
    }
}

#[test]
fn serving_explanation_snapshot() {
    let decisions = load("serving").decisions(Strategy::Irs);
    let decision = decisions.iter().find(|d| d.member == "n=3,goal_at=dining,tray_at=counter").unwrap();
    insta::assert_snapshot!("decide_serving_n3_dining_counter_text", decision.text());
    insta::assert_snapshot!(
        "decide_serving_n3_dining_counter",
        serde_json::to_string_pretty(&decision.objects).unwrap()
    );
}

#[test]
fn serving_psi_grounds_prepare_over_goal_items() {
    let decisions = load("serving").decisions(Strategy::Irs);
    let decision = decisions.iter().find(|d| d.member == "n=2,goal_at=dining,tray_at=counter").unwrap();
    assert_eq!(decision.psi.len(), 2);
    let prepare = &decision.psi[0];
    assert_eq!(prepare.kind, SubGoalKind::Prepare);
    let literals: Vec<String> = prepare.literals.as_ref().unwrap().iter().map(|l| l.text()).collect();
    assert_eq!(literals, ["on(tray, obj0)", "on(tray, obj1)"]);
    assert_eq!(prepare.text, "on(tray, obj0), on(tray, obj1)");
    assert_eq!(prepare.actions.as_deref(), Some(&["pick".to_string(), "place".to_string()][..]));
    let share = &decision.psi[1];
    assert_eq!(share.kind, SubGoalKind::Share);
    assert_eq!(share.actions, None);
    let instance = load("serving");
    let goal_len =
        instance.lowered.problems[0].instances().into_iter().find(|i| i.member == decision.member).unwrap().goal.len();
    assert_eq!(share.literals.as_ref().unwrap().len(), goal_len);
}

#[test]
fn pouring_prepare_grounds_its_exists_over_the_one_gripper() {
    let decisions = load("pouring").decisions(Strategy::Always);
    let prepare = &decisions[0].psi[0];
    assert_eq!(prepare.kind, SubGoalKind::Prepare);
    let literals: Vec<String> = prepare.literals.as_ref().unwrap().iter().map(|l| l.text()).collect();
    assert_eq!(literals, ["filled(pitcher)", "holding(pr2R, pitcher)"]);
    assert_eq!(prepare.actions.as_deref(), Some(&["pick".to_string(), "fill".to_string()][..]));
}

fn tray_of(task: &Task, member: &str) -> irs::decide::ObjectDecision {
    let decisions = task.decisions(Strategy::Irs);
    decisions.into_iter().find(|d| d.member == member).unwrap().objects.into_iter().next().unwrap()
}

#[test]
fn equal_confidence_avoid_beats_use_then_file_order() {
    let rules = "rules ties for serving\n\
        rule first_use: use tray\n  when goal on(dining_goal, _)\n  confidence 0.9\n\
        rule second_use: use tray\n  when goal on(dining_goal, _)\n  confidence 0.9\n\
        rule weak_avoid: avoid tray\n  when goal on(dining_goal, _)\n  confidence 0.5\n";
    let tray = tray_of(&load_with("serving", |t| t, Some(rules)), "n=2,goal_at=dining,tray_at=counter");
    assert!(tray.used);
    assert_eq!(tray.rule.as_deref(), Some("first_use"));
    let others: Vec<&str> = tray.others.iter().map(|o| o.rule.as_str()).collect();
    assert_eq!(others, ["second_use", "weak_avoid"]);

    let rules = "rules ties for serving\n\
        rule use_it: use tray\n  when goal on(dining_goal, _)\n  confidence 0.9\n\
        rule avoid_it: avoid tray\n  when goal on(dining_goal, _)\n  confidence 0.9\n";
    let tray = tray_of(&load_with("serving", |t| t, Some(rules)), "n=2,goal_at=dining,tray_at=counter");
    assert!(!tray.used);
    assert_eq!(tray.rule.as_deref(), Some("avoid_it"));
    assert_eq!(tray.confidence, Some(0.9));
}

#[test]
fn no_matching_rule_avoids_and_default_confidence_is_one() {
    let rules = "rules sparse for serving\n\
        rule dining: use tray\n  when goal on(dining_goal, _)\n\
        rule weak: avoid tray\n  when goal on(dining_goal, _)\n  confidence 0.99\n";
    let task = load_with("serving", |t| t, Some(rules));
    let tray = tray_of(&task, "n=2,goal_at=dining,tray_at=counter");
    assert!(tray.used);
    assert_eq!((tray.rule.as_deref(), tray.confidence), (Some("dining"), Some(1.0)));
    let tray = tray_of(&task, "n=2,goal_at=kitchen,tray_at=counter");
    assert!(!tray.used);
    assert_eq!(tray.rule, None);
    assert!(tray.conditions.is_empty() && tray.others.is_empty());
}

#[test]
fn conditions_record_which_conjuncts_held() {
    let tray = tray_of(&load("serving"), "n=2,goal_at=dining,tray_at=dining");
    // `close_goal` does not match; `tray_far_from_items` (avoid, 1.0) beats `far_goal` (use, 0.5333).
    assert!(!tray.used);
    assert_eq!(tray.rule.as_deref(), Some("tray_far_from_items"));
    assert_eq!(tray.conditions.len(), 1);
    assert!(tray.conditions[0].held);
    assert_eq!(tray.conditions[0].text, "init on(dining_table, tray)");
    assert_eq!(tray.others.len(), 1);
    assert_eq!(tray.others[0].rule, "far_goal");
}

#[test]
fn prepare_exists_over_two_grippers_grounds_to_a_disjunction() {
    let task = load_with(
        "pouring",
        |t| t.replace("constant pr2R: gripper\n", "constant pr2R: gripper\nconstant pr2X: gripper\n"),
        None,
    );
    let decisions = task.decisions(Strategy::Always);
    let prepare = &decisions[0].psi[0];
    assert_eq!(prepare.literals, None);
    assert_eq!(prepare.text, "filled(pitcher), (holding(pr2R, pitcher) or holding(pr2X, pitcher))");
}

#[test]
fn prepare_wildcard_expands_over_the_parameter_type_and_not_is_pushed_down() {
    let task = load_with(
        "serving",
        |t| t.replace("prepare forall o: item where goal on(_, o): on(t, o)", "prepare not on(_, t)"),
        None,
    );
    let decisions = task.decisions(Strategy::Always);
    let instance = &task.lowered.problems[0].instances()[0];
    let surfaces: Vec<String> = instance
        .objects
        .iter()
        .filter(|(_, ty)| task.lowered.domain.types.is_subtype(ty, "surface"))
        .map(|(name, _)| format!("not on({name}, tray)"))
        .collect();
    assert!(surfaces.len() > 3);
    let literals: Vec<String> = decisions[0].psi[0].literals.as_ref().unwrap().iter().map(|l| l.text()).collect();
    assert_eq!(literals, surfaces);
}

#[test]
fn psi_has_a_prepare_and_a_share_per_used_object() {
    let task = load_with(
        "serving",
        |t| t.replace("constant pr2R: gripper\n", "constant pr2R: gripper\nconstant spare_tray: tray\n"),
        None,
    );
    let decisions = task.decisions(Strategy::Always);
    let decision = decisions.iter().find(|d| d.member == "n=2,goal_at=dining,tray_at=counter").unwrap();
    let objects: Vec<&str> = decision.objects.iter().map(|o| o.object.as_str()).collect();
    assert_eq!(objects, ["spare_tray", "tray"]);
    let psi: Vec<(SubGoalKind, Option<&str>, &str)> =
        decision.psi.iter().map(|g| (g.kind, g.object.as_deref(), g.text.as_str())).collect();
    let goal = "on(dining_goal, obj0), on(dining_goal, obj1)";
    assert_eq!(
        psi,
        [
            (SubGoalKind::Prepare, Some("spare_tray"), "on(spare_tray, obj0), on(spare_tray, obj1)"),
            (SubGoalKind::Share, Some("spare_tray"), goal),
            (SubGoalKind::Prepare, Some("tray"), "on(tray, obj0), on(tray, obj1)"),
            (SubGoalKind::Share, Some("tray"), goal),
        ]
    );
}

#[test]
fn avoided_objects_are_ids_and_planning_leaves_out_the_actions_binding_them() {
    let task = load("serving");
    let problem = &task.lowered.problems[0];
    let instance = &problem.instances().into_iter().find(|i| i.member == "n=2,goal_at=dining,tray_at=counter").unwrap();
    for strategy in [Strategy::Irs, Strategy::Never, Strategy::Always] {
        let decision = decide(&task.lowered.rules, &task.lowered.ir, instance, strategy);
        let avoided: Vec<&str> = decision.avoided().iter().map(|id| instance.object_name(*id).unwrap()).collect();
        let expected: Vec<&str> = decision.objects.iter().filter(|o| !o.used).map(|o| o.object.as_str()).collect();
        assert_eq!(avoided, expected, "{strategy:?}");
    }
    // Every ground action's object ids are its arguments.
    let ground_task = ground(&task.lowered.ir, instance).unwrap();
    assert!(ground_task.actions.iter().any(|a| a.args.iter().any(|arg| arg == "tray")));
    for action in &ground_task.actions {
        let names: Vec<&str> = action.objects.iter().map(|id| instance.object_name(*id).unwrap()).collect();
        assert_eq!(names, action.args, "{}", action.name);
    }
    // The plain plan never touches the avoided tray; asked to prepare the tray while avoiding it,
    // no action can reach the sub-goal.
    let options = Options { algorithm: Algorithm::Bfs, heuristic: Heuristic::Blind, ..Options::default() };
    let never = decide(&task.lowered.rules, &task.lowered.ir, instance, Strategy::Never);
    let plain = chain(&ground_task, instance, &never.psi, &never.avoided(), &options).unwrap();
    assert_eq!(plain.end, End::Found);
    assert!(plain.plan.iter().all(|step| !step.args.iter().any(|arg| arg == "tray")));
    let always = decide(&task.lowered.rules, &task.lowered.ir, instance, Strategy::Always);
    let used = chain(&ground_task, instance, &always.psi, &[], &options).unwrap();
    assert_eq!(used.end, End::Found);
    let blocked = chain(&ground_task, instance, &always.psi, &never.avoided(), &options).unwrap();
    assert_eq!(blocked.end, End::Unsolvable);
    assert_eq!(blocked.phases.len(), 1);
}
