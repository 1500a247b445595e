//! Integration tests of the plan enumeration (`plan::search::search_plans`), the geometric drive
//! (`lgp::drive`: a plan a bound rejects makes the search go on to its next plan) and
//! `irsc plan --motion` (the trajectory, violations, trajectory effort, `--trajectory-out`,
//! `--svg`, exit 3 for no geometrically feasible plan, determinism).

use irs::decide::Strategy;
use irs::geom::frames::Frames;
use irs::lgp::drive::{drive, Driven, Settings, Verdict};
use irs::model::{Instance, Step};
use irs::plan::ground::{ground, Task};
use irs::plan::search::{search, search_plans, Algorithm, Enumerated, Heuristic, Next, Options, Outcome, Stats};

use crate::common::{bundled, lower_text};

/// Rooms whose moves leave a trace: every path to the goal room ends in its own state, so the
/// enumeration has many plans.
const TRAIL: &str = "domain trail
type room
predicate at(r: room)
predicate seen(r: room)
predicate door(a: room, b: room)
action move(a: room, b: room)
  pre at(a) and door(a, b)
  eff not at(a), at(b), seen(b)
";

/// A square of rooms a–b–d and a–c–d, the goal d.
const SQUARE: &str = "problem p for trail
object a: room
object b: room
object c: room
object d: room
init at(a)
init door(a, b), door(b, a), door(a, c), door(c, a), door(b, d), door(c, d)
goal at(d)
";

fn square() -> (Task, irs::lower::Lowered, Instance) {
    let (_, lowered) = lower_text(TRAIL, SQUARE);
    let (instance, _) = lowered.problems[0].build(0).unwrap();
    (ground(&lowered.ir, &instance).unwrap(), lowered, instance)
}

fn options(algorithm: Algorithm, heuristic: Heuristic) -> Options {
    Options { algorithm, heuristic, budget_nodes: Some(10_000), budget_time: None, budget_memory: None }
}

/// The first `n` plans of the enumeration and how it ended.
fn first_plans(task: &Task, options: &Options, n: usize) -> (Vec<(Vec<Step>, f64)>, Enumerated) {
    let mut plans = Vec::new();
    let ended = search_plans(task, options, &mut |plan: Vec<Step>, cost: f64, _: &mut Stats| {
        plans.push((plan, cost));
        if plans.len() == n {
            Next::Stop
        } else {
            Next::Continue
        }
    });
    (plans, ended)
}

fn texts(plan: &[Step]) -> String {
    plan.iter().map(Step::text).collect::<Vec<_>>().join(" ")
}

#[test]
fn the_enumeration_starts_with_the_plan_search_returns_and_never_repeats_a_goal_state() {
    let (task, _, _) = square();
    for (algorithm, heuristic) in [
        (Algorithm::Bfs, Heuristic::Blind),
        (Algorithm::Astar, Heuristic::Hmax),
        (Algorithm::Astar, Heuristic::Lmcut),
        (Algorithm::Gbfs, Heuristic::Hadd),
        (Algorithm::Gbfs, Heuristic::Hff),
    ] {
        let options = options(algorithm, heuristic);
        // The goal states are at(d) with seen(b), seen(c) or both, each with or without seen(a):
        // five plans, then the space is exhausted.
        // A* with LM-cut searches the relevance projection, where `seen` cannot matter for the
        // goal: one goal state.
        let (plans, ended) = first_plans(&task, &options, usize::MAX);
        let expected = if heuristic == Heuristic::Lmcut { 1 } else { 5 };
        assert_eq!(plans.len(), expected, "{algorithm:?} {heuristic:?}: {ended:?}");
        assert!(matches!(ended, Enumerated::Exhausted { .. }), "{ended:?}");
        // The first plan and its statistics are exactly `search`'s.
        let Outcome::Found { plan, cost, stats } = search(&task, &options) else { panic!("no plan") };
        assert_eq!(plans[0], (plan, cost), "{algorithm:?}");
        let (_, one) = first_plans(&task, &options, 1);
        let Enumerated::Stopped { stats: first } = one else { panic!("{one:?}") };
        assert_eq!((first.expanded, first.generated, first.memory), (stats.expanded, stats.generated, stats.memory));
        // Every plan replays to the goal, at its cost, and ends in a state no other plan does.
        let mut ends = Vec::new();
        for (plan, cost) in &plans {
            let (state, replayed) = task.replay_from(&task.init_state(), plan).unwrap();
            assert_eq!(replayed, *cost);
            assert!(task.is_goal(&state), "{}", texts(plan));
            assert!(!ends.contains(&state), "{algorithm:?}: {} repeats a goal state", texts(plan));
            ends.push(state);
        }
        if algorithm != Algorithm::Gbfs {
            // Breadth-first and A* (admissible, consistent here) enumerate cheapest first.
            assert!(plans.windows(2).all(|w| w[0].1 <= w[1].1), "{algorithm:?}: {plans:?}");
        }
    }
    // Breadth-first: the two shortest plans, then longer ones through a room twice.
    let (plans, _) = first_plans(&task, &options(Algorithm::Bfs, Heuristic::Blind), 3);
    let shown: Vec<String> = plans.iter().map(|(p, _)| texts(p)).collect();
    assert_eq!(shown[..2], ["(move a b) (move b d)", "(move a c) (move c d)"]);
    assert_eq!(plans[2].0.len(), 4);
}

#[test]
fn the_node_budget_counts_the_whole_enumeration_and_the_work_a_visitor_charges() {
    let (task, _, _) = square();
    let options = Options { budget_nodes: Some(6), ..options(Algorithm::Bfs, Heuristic::Blind) };
    // Declining every plan: the search runs until the budget is out, 6 expansions in all.
    let (plans, ended) = first_plans(&task, &options, usize::MAX);
    let Enumerated::Budget { stats, .. } = &ended else { panic!("{ended:?}") };
    assert_eq!(stats.expanded, 6);
    assert!(plans.len() > 1, "{plans:?}");
    // A visitor that charges 10 nodes for each plan it declines leaves fewer expansions: the
    // budget counts the charges too.
    let mut seen = 0u64;
    let ended = search_plans(&task, &options, &mut |_, _, stats: &mut Stats| {
        seen += 1;
        stats.expanded += 10;
        Next::Continue
    });
    let Enumerated::Budget { stats, .. } = &ended else { panic!("{ended:?}") };
    assert!((6..16).contains(&stats.expanded), "{stats:?}");
    assert!(stats.expanded - 10 * seen < 6 && seen > 0, "{seen} plans, {stats:?}");
}

/// Small P_path slices keep the debug build fast.
fn settings() -> Settings {
    let mut settings = Settings::default();
    settings.lgp.steps = 4;
    settings
}

fn drive_member(task: &irs::driver::task::Task, instance: &Instance, strategy: Strategy) -> Driven {
    let lowered = &task.lowered;
    drive(&lowered.ir, &lowered.rules, instance, strategy, &Options::default(), &settings()).unwrap()
}

/// The accepted path: its configurations, the rows of its plan steps, and its effort.
fn assert_accepted(driven: &Driven, instance: &Instance, steps: usize) {
    let Verdict::Accepted(lgp, rechecked) = &driven.verdict else { panic!("{:?}", driven.verdict) };
    let path = lgp.path.as_ref().unwrap();
    assert!(path.passed(settings().lgp.check_tolerance));
    assert!(rechecked.max <= settings().lgp.check_tolerance, "{rechecked:?}");
    assert_eq!(driven.planned.chained.plan.len(), steps);
    assert_eq!(path.configurations.len(), steps * path.steps);
    // The effort is the sum of each robot's joint displacement from slice to slice.
    let frames = Frames::new(instance).unwrap();
    let start = frames.start();
    let mut expected = 0.0;
    let mut from = start.clone();
    for q in &path.configurations {
        let d: f64 = from.iter().zip(q).map(|(a, b)| (b - a) * (b - a)).sum();
        expected += d.sqrt();
        from.clone_from(q);
    }
    let effort = irs::lgp::trajectory::effort(instance, &path.joints, &start, &path.configurations);
    assert!((effort - expected).abs() < 1e-12 && effort > 0.1, "{effort} vs {expected}");
}

#[test]
fn serving_with_and_without_the_tray_drives_its_first_plan_to_a_checked_path() {
    let task = bundled("serving");
    let instance = task.instance().unwrap().clone();
    let plain = drive_member(&task, &instance, Strategy::Never);
    assert_accepted(&plain, &instance, 2);
    assert!(plain.rejected.is_empty());
    let tray = drive_member(&task, &instance, Strategy::Always);
    assert_accepted(&tray, &instance, 4);
    assert_eq!(tray.planned.chained.phases.len(), 2);
}

/// Serving with a `served` mark on the goal region: either item on it reaches the goal, so the
/// two plans end in different states.
fn served_domain() -> String {
    let domain = std::fs::read_to_string(crate::cli::root().join("domains/serving/domain.irsd")).unwrap();
    let domain =
        domain.replace("predicate busy(g: gripper)", "predicate busy(g: gripper)\npredicate served(s: surface)");
    domain.replace(
        "eff not holding(g, o), not busy(g), on(s, o)",
        "eff not holding(g, o), not busy(g), on(s, o), served(s)",
    )
}

/// The first serving member with two items, obj0 raised out of the PR2's reach when `raised`,
/// and the goal that one of them is served.
fn served_problem(raised: bool) -> String {
    let problem = std::fs::read_to_string(crate::cli::root().join("domains/serving/serving.irsp")).unwrap();
    let problem = problem
        .replace("param n in 1..5", "param n in 2..2")
        .replace("goal on(goal_at.0, obj{i}) for i in 0..n - 1", "goal served({goal_at.0})");
    let mut problem = problem.replace("object tray: tray\n", "").replace("init on(tray_at.0, tray)\n", "");
    let tray = problem.lines().find(|l| l.starts_with("body of tray")).unwrap().to_string();
    problem = problem.replace(&format!("{tray}\n"), "");
    if raised {
        let item = problem.lines().find(|l| l.starts_with("body of obj{i}")).unwrap().to_string();
        // obj0 floats 3 m above the counter, obj1 stays where it is.
        let rest = item.replace("for i in 0..n - 1", "for i in 1..n - 1");
        let obj0 = item.replace("obj{i}", "obj0").replace("0.4 + 0.19 * i", "0.4").replace("0.725)", "3.5)");
        let obj0 = obj0.replace(" for i in 0..n - 1", "");
        problem = problem.replace(&item, &format!("{rest}\n{obj0}"));
    }
    problem
}

#[test]
fn a_plan_out_of_reach_is_rejected_and_the_search_goes_on_to_its_next_plan() {
    let (_, lowered) = lower_text(&served_domain(), &served_problem(true));
    let (instance, _) = lowered.problems[0].build(0).unwrap();
    let driven = drive(&lowered.ir, &[], &instance, Strategy::Never, &Options::default(), &settings()).unwrap();
    // The first plan serves obj0, which floats out of reach: P_pose of its grasp rejects it.
    assert_eq!(driven.rejected.len(), 1, "{:?}", driven.rejected);
    let rejected = &driven.rejected[0];
    assert_eq!(texts(&rejected.plan), "(pick pr2R obj0) (place pr2R obj0 kitchen_counter_goal)");
    assert_eq!((rejected.report.bound, rejected.report.switch), (irs::lgp::Bound::Pose, Some(0)));
    let violation = rejected.report.violation.as_ref().unwrap();
    assert!(violation.term.starts_with("(pick pr2R obj0) grasp(pr2R, obj0)"), "{violation:?}");
    assert_eq!(rejected.mode.as_deref(), Some("obj0 held by pr2R"));
    // The same search's next plan serves obj1, and its path passes the checker.
    assert_eq!(texts(&driven.planned.chained.plan), "(pick pr2R obj1) (place pr2R obj1 kitchen_counter_goal)");
    assert_accepted(&driven, &instance, 2);
    // One plan allowed: the rejection is the end.
    let one = Settings { plans: 1, ..settings() };
    let driven = drive(&lowered.ir, &[], &instance, Strategy::Never, &Options::default(), &one).unwrap();
    assert_eq!(driven.verdict, Verdict::Infeasible { exhausted: false });
    assert_eq!(driven.planned.chained.end, irs::plan::chain::End::Unsolvable);
}
