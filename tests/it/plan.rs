//! Integration tests: plan (grounding and search).

use irs::model::Instance;
use irs::model::Step;
use irs::plan::ground::{ground, Task};
use irs::plan::search::{search, Algorithm, Heuristic, Options, Outcome};

use crate::common::lower_text as load;
use crate::common::Built;

fn bundled(task: &str) -> irs::lower::Lowered {
    crate::common::bundled(task).lowered
}

fn task_of(lowered: &irs::lower::Lowered, instance: &Instance) -> Task {
    ground(&lowered.ir, instance).unwrap()
}

fn run(task: &Task, algorithm: Algorithm, heuristic: Heuristic) -> Outcome {
    search(task, &Options { algorithm, heuristic, budget_nodes: Some(200_000), budget_time: None, budget_memory: None })
}

/// The plan of a `Found` outcome, checked by replay on the ground task.
fn found(task: &Task, outcome: &Outcome) -> (Vec<Step>, f64) {
    let Outcome::Found { plan, cost, .. } = outcome else { panic!("no plan: {outcome:?}") };
    assert_eq!(task.replay(plan), Some(*cost), "plan does not replay: {plan:?}");
    (plan.clone(), *cost)
}

/// Like [`found`], and the validator accepts the plan at the same cost.
fn validated(lowered: &irs::lower::Lowered, instance: &Instance, task: &Task, outcome: &Outcome) -> (Vec<Step>, f64) {
    let (plan, cost) = found(task, outcome);
    let checked = irs::plan::validate::validate(&lowered.ir, instance, &plan);
    assert_eq!(checked.map(|v| v.cost).map_err(|f| format!("{f:?}")), Ok(cost), "validator rejects {plan:?}");
    (plan, cost)
}

#[test]
fn every_bundled_member_grounds() {
    for name in ["serving", "pouring", "handover"] {
        let lowered = bundled(name);
        let instances: Vec<Instance> = lowered.problems.iter().flat_map(|p| p.instances()).collect();
        assert!(!instances.is_empty(), "{name} has members");
        for instance in &instances {
            let task = task_of(&lowered, instance);
            assert!(!task.actions.is_empty(), "{name} {} grounds to no action", instance.member);
            assert!(task.goal_possible);
        }
    }
}

#[test]
fn bfs_on_serving_finds_plans_of_length_2n() {
    let lowered = bundled("serving");
    let mut checked = 0;
    for instance in &lowered.problems.iter().flat_map(|p| p.instances()).collect::<Vec<_>>() {
        let n: usize = instance.params.iter().find(|(p, _)| p == "n").unwrap().1.parse().unwrap();
        if n > 3 || !instance.member.contains("tray_at=counter") {
            continue;
        }
        let task = task_of(&lowered, instance);
        let (plan, cost) = validated(&lowered, instance, &task, &run(&task, Algorithm::Bfs, Heuristic::Blind));
        assert_eq!(plan.len(), 2 * n, "{}: {plan:?}", instance.member);
        assert_eq!(cost, (2 * n) as f64);
        checked += 1;
    }
    assert!(checked >= 6, "checked {checked} members");
}

#[test]
fn astar_and_gbfs_agree_with_bfs_on_serving_cost() {
    let lowered = bundled("serving");
    let instance = &lowered.problems[0].instances().into_iter().find(|i| i.member.starts_with("n=2,")).unwrap();
    let task = task_of(&lowered, instance);
    for heuristic in [Heuristic::Blind, Heuristic::Hmax] {
        let (_, cost) = found(&task, &run(&task, Algorithm::Astar, heuristic));
        assert_eq!(cost, 4.0, "{heuristic:?}");
    }
    for heuristic in [Heuristic::Hadd, Heuristic::Hff] {
        let (plan, _) = found(&task, &run(&task, Algorithm::Gbfs, heuristic));
        assert!(plan.len() >= 4);
        found(&task, &run(&task, Algorithm::Astar, heuristic));
    }
}

#[test]
fn bfs_solves_small_pouring_and_handover_members() {
    for name in ["pouring", "handover"] {
        let lowered = bundled(name);
        let instance = &lowered.problems[0].instances().into_iter().next().unwrap();
        let task = task_of(&lowered, instance);
        let outcome = run(&task, Algorithm::Bfs, Heuristic::Blind);
        let (plan, _) = validated(&lowered, instance, &task, &outcome);
        assert!(!plan.is_empty(), "{name}");
    }
}

const SMALL: &str = "domain small
type thing
type place
predicate at(t: thing, p: place)
predicate link(a: place, b: place)
predicate marked(p: place)
predicate lit(t: thing)
action move(t: thing, a: place, b: place)
  pre at(t, a) and link(a, b)
  eff not at(t, a), at(t, b)
action jump(t: thing, a: place, b: place)
  pre at(t, a) and a != b
  eff not at(t, _), at(t, b)
  cost 5
action mark(p: place)
  pre exists t: thing: at(t, p)
  eff marked(p), forall t: thing where at(t, p): lit(t)
";

fn small_problem(goal: &str) -> String {
    format!(
        "problem p for small
object x: thing
object y: thing
object a: place
object b: place
object c: place
init at(x, a), at(y, a), link(a, b), link(b, c)
goal {goal}
"
    )
}

#[test]
fn costs_make_astar_prefer_cheap_moves() {
    let (_, lowered) = load(SMALL, &small_problem("at(x, c)"));
    let task = task_of(&lowered, &lowered.problems[0].instances()[0]);
    // Static pruning: `move` only exists along links, `jump` for every pair of distinct places.
    assert_eq!(task.actions.iter().filter(|a| a.name == "move").count(), 4);
    let (plan, cost) = found(&task, &run(&task, Algorithm::Bfs, Heuristic::Blind));
    assert_eq!(plan.iter().map(Step::text).collect::<Vec<_>>(), vec!["(jump x a c)"]);
    assert_eq!(cost, 5.0);
    for heuristic in [Heuristic::Blind, Heuristic::Hmax] {
        let (plan, cost) = found(&task, &run(&task, Algorithm::Astar, heuristic));
        assert_eq!(cost, 2.0, "{heuristic:?}");
        assert_eq!(plan.iter().map(Step::text).collect::<Vec<_>>(), vec!["(move x a b)", "(move x b c)"]);
    }
}

#[test]
fn conditional_effects_apply_per_binding_on_the_old_state() {
    let (_, lowered) = load(SMALL, &small_problem("marked(c), lit(x), not lit(y)"));
    let task = task_of(&lowered, &lowered.problems[0].instances()[0]);
    let (plan, _) = found(&task, &run(&task, Algorithm::Bfs, Heuristic::Blind));
    let texts: Vec<String> = plan.iter().map(Step::text).collect();
    assert_eq!(texts.last().map(String::as_str), Some("(mark c)"));
    assert!(texts.contains(&"(jump x a c)".to_string()) || texts.contains(&"(move x b c)".to_string()));
}

#[test]
fn unsolvable_and_budget_outcomes() {
    let (_, lowered) = load(SMALL, &small_problem("at(x, a), at(x, b)"));
    let task = task_of(&lowered, &lowered.problems[0].instances()[0]);
    for algorithm in [Algorithm::Bfs, Algorithm::Astar, Algorithm::Gbfs] {
        assert!(matches!(run(&task, algorithm, Heuristic::Blind), Outcome::Unsolvable { .. }), "{algorithm:?}");
    }
    // A static goal that is false is unsolvable before any search.
    let (_, lowered) = load(SMALL, &small_problem("link(c, a)"));
    let task = task_of(&lowered, &lowered.problems[0].instances()[0]);
    assert!(!task.goal_possible);
    assert!(matches!(run(&task, Algorithm::Bfs, Heuristic::Blind), Outcome::Unsolvable { .. }));
    let (_, lowered) = load(SMALL, &small_problem("lit(x), lit(y), marked(a), marked(c), at(y, b)"));
    let task = task_of(&lowered, &lowered.problems[0].instances()[0]);
    let outcome = search(&task, &Options { budget_nodes: Some(2), ..Options::default() });
    assert!(matches!(outcome, Outcome::Budget { .. }), "{outcome:?}");
    assert_eq!(outcome.stats().expanded, 2);
}

#[test]
fn wildcard_deletes_remove_every_match() {
    let (_, lowered) = load(SMALL, &small_problem("at(x, c)"));
    let task = task_of(&lowered, &lowered.problems[0].instances()[0]);
    let jump = task.actions.iter().find(|a| a.name == "jump" && a.args == ["x", "a", "c"]).unwrap();
    let deleted: Vec<String> = jump.del.iter().map(|f| task.facts[*f as usize].text()).collect();
    assert_eq!(deleted, vec!["at(x, a)", "at(x, b)", "at(x, c)"]);
    // Deletes come before adds: the target fact survives.
    let next = task.apply(jump, &task.init_state());
    assert!(task.is_goal(&next));
}

#[test]
fn search_is_deterministic() {
    let lowered = bundled("serving");
    let instance = &lowered.problems[0].instances().into_iter().find(|i| i.member.starts_with("n=3,")).unwrap();
    let first =
        found(&task_of(&lowered, instance), &run(&task_of(&lowered, instance), Algorithm::Bfs, Heuristic::Blind));
    let second =
        found(&task_of(&lowered, instance), &run(&task_of(&lowered, instance), Algorithm::Bfs, Heuristic::Blind));
    assert_eq!(first, second);
    let a = run(&task_of(&lowered, instance), Algorithm::Gbfs, Heuristic::Hff);
    let b = run(&task_of(&lowered, instance), Algorithm::Gbfs, Heuristic::Hff);
    let (Outcome::Found { plan: pa, .. }, Outcome::Found { plan: pb, .. }) = (a, b) else { panic!("not found") };
    assert_eq!(pa, pb);
}

#[test]
fn ground_actions_follow_declaration_order() {
    let lowered = bundled("serving");
    let instance = &lowered.problems[0].instances().into_iter().find(|i| i.member.starts_with("n=2,")).unwrap();
    assert_eq!(instance.order.first().map(String::as_str), Some("tray"));
    let task = task_of(&lowered, instance);
    let names: Vec<&str> = task.actions.iter().map(|a| a.name.as_str()).collect();
    let first_place = names.iter().position(|n| *n == "place").unwrap();
    let first_carry = names.iter().position(|n| *n == "carry").unwrap();
    assert!(names[..first_place].iter().all(|n| *n == "pick"));
    assert!(first_place < first_carry);
    // The tray is declared before the items, so it is tried first.
    let picks: Vec<String> = task.actions.iter().filter(|a| a.name == "pick").map(|a| a.args.join(" ")).collect();
    assert_eq!(picks, vec!["pr2R tray", "pr2R obj0", "pr2R obj1"]);
}

/// Up to `limit` states reachable from the initial state, in breadth-first order.
fn some_states(task: &Task, limit: usize) -> Vec<Vec<u64>> {
    let mut seen = std::collections::HashSet::new();
    let mut queue = std::collections::VecDeque::from([task.init_state()]);
    let mut out = Vec::new();
    while let Some(state) = queue.pop_front() {
        if out.len() >= limit {
            break;
        }
        if !seen.insert(state.clone()) {
            continue;
        }
        for action in task.actions.iter().filter(|a| task.applicable(a, &state)) {
            queue.push_back(task.apply(action, &state));
        }
        out.push(state);
    }
    out
}

/// The fast exploration gives exactly the reference fixpoint's h_max and h_add, on tasks with
/// disjunctive preconditions, conditional effects and non-unit costs.
fn check_heuristics_match(task: &Task, limit: usize) -> usize {
    use irs::plan::search::heuristic::{h_combine, h_combine_fixpoint, h_ff, Combine};
    let states = some_states(task, limit);
    for state in &states {
        for combine in [Combine::Max, Combine::Sum] {
            assert_eq!(h_combine(task, state, combine), h_combine_fixpoint(task, state, combine), "{combine:?}");
        }
        let (hmax, hadd, hff) =
            (h_combine(task, state, Combine::Max), h_combine(task, state, Combine::Sum), h_ff(task, state));
        assert_eq!(hff.is_finite(), hadd.is_finite());
        if hff.is_finite() {
            assert!(hmax <= hff && hff <= hadd, "{hmax} {hff} {hadd}");
        }
    }
    states.len()
}

#[test]
fn fast_heuristics_equal_the_reference_fixpoint() {
    let mut checked = 0;
    for goal in ["marked(c), lit(x), not lit(y)", "at(x, c), at(y, b)", "lit(y), marked(b)"] {
        let (_, lowered) = load(SMALL, &small_problem(goal));
        checked += check_heuristics_match(&task_of(&lowered, &lowered.problems[0].instances()[0]), 200);
    }
    for name in ["serving", "pouring", "handover"] {
        let lowered = bundled(name);
        for instance in lowered.problems[0].instances().iter().take(3) {
            checked += check_heuristics_match(&task_of(&lowered, instance), 150);
        }
    }
    assert!(checked > 1000, "{checked} states");
}
