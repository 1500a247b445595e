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
    // Fewer slices let the linear interpolation between them cut through the counter.
    settings.lgp.steps = 5;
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
fn serving_and_pouring_without_their_auxiliary_objects_drive_their_first_plan_to_a_checked_path() {
    for name in ["serving", "pouring"] {
        let task = bundled(name);
        let instance = task.instance().unwrap().clone();
        let plain = drive_member(&task, &instance, Strategy::Never);
        assert_accepted(&plain, &instance, 2);
        assert!(plain.rejected.is_empty(), "{name}: {:?}", plain.rejected);
    }
    // With the tray: its grasp from above passes P_pose (a second start, docs/dev/lgp.md), so
    // no plan is rejected at a switch alone; at this test's 4 slices a step the chained plan's
    // path grazes between slices and the drive goes on to the next plans (tests/it/lgp.rs
    // drives it through the checker at 20).
    let task = bundled("serving");
    let instance = task.instance().unwrap().clone();
    let tray = drive_member(&task, &instance, Strategy::Always);
    if !matches!(tray.verdict, Verdict::Accepted(..)) {
        let first = &tray.rejected[0];
        let actions: Vec<String> = first.plan.iter().map(Step::text).collect();
        assert_eq!(
            actions,
            [
                "(pick pr2R obj0)",
                "(place pr2R obj0 tray)",
                "(pick pr2R tray)",
                "(carry pr2R tray kitchen_counter_goal)"
            ]
        );
        assert_eq!(first.report.bound, irs::lgp::Bound::Path, "{first:?}");
        assert!(first.checked_at.is_some(), "{first:?}");
    }
    assert!(tray.rejected.iter().all(|r| r.action.as_deref() != Some("(pick pr2R tray)")), "{:?}", tray.rejected);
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

// ---------------------------------------------------------------------------------------------
// `irsc plan --motion`
// ---------------------------------------------------------------------------------------------

use irs::lgp::skeleton::Constraint;
use irs::motion::{Feature, Kind, Problem, Term};

use crate::cli::Sandbox;
use crate::plan_cli::{without_run_dependent, Schema};

fn json_of(stdout: &str) -> serde_json::Value {
    serde_json::from_str(stdout).unwrap_or_else(|err| panic!("stdout is not JSON ({err}):\n{stdout}"))
}

/// The trajectory's rows, all segments in order.
fn rows(value: &serde_json::Value) -> Vec<Vec<f64>> {
    let segments = value["trajectory"]["segments"].as_array().unwrap();
    segments
        .iter()
        .flat_map(|s| s["values"].as_array().unwrap().iter())
        .map(|row| row.as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect())
        .collect()
}

/// Holds the printed trajectory against `motion::check`, rebuilt here from the JSON alone: the
/// plan's skeleton, each released object put where its gripper is at the release keyframe
/// (the supports stand still then in the bundled plans), each handed-over one taken where the
/// giver holds it, four interpolated points per slice.
fn assert_checked(instance: &Instance, ir: &irs::ir::Domain, value: &serde_json::Value) {
    let plan: Vec<Step> = value["plan"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| irs::plan::validate::parse_plan(s.as_str().unwrap()).unwrap().remove(0))
        .collect();
    let skeleton = irs::lgp::skeleton(ir, instance, &plan).unwrap();
    let rows = rows(value);
    let steps = rows.len() / plan.len();
    assert_eq!(rows.len(), steps * plan.len());
    let frames = Frames::new(instance).unwrap();
    let joints: Vec<&str> =
        value["trajectory"]["joints"].as_array().unwrap().iter().map(|j| j.as_str().unwrap()).collect();
    let names: Vec<&str> = frames.variables.iter().map(|v| v.name.as_str()).collect();
    assert_eq!(joints, names);
    let density = 4;
    let slices = rows.len() * density;
    let mut problem = Problem::new(frames.clone(), slices, 1.0);
    let limits = Term::new("joint limits", Feature::JointLimits { margin: 0.0 }, Kind::Inequal);
    problem.terms.push(Term { last: slices - 1, ..limits });
    let mut poses = frames.pose_buffer();
    // Each grasp's relative pose from the path itself: at the grasp keyframe the object still
    // stands where the scene puts it (the bundled plans grasp every object there), so its pose
    // in the gripper's frame is what P_pose chose; a release puts it down where the gripper
    // holds it at that grasp.
    let mut grasps = std::collections::BTreeMap::new();
    for (index, switch) in skeleton.switches.iter().enumerate() {
        frames.forward(&rows[(index + 1) * steps - 1], &mut poses);
        let mut fixed = irs::lgp::keyframe::Fixed::default();
        let index_of = |name: &str| frames.frame_index(name).unwrap();
        for c in &switch.constraints {
            match c {
                Constraint::Grasp { gripper, object } => {
                    let grasp = poses[index_of(gripper)].inverse() * poses[index_of(object)];
                    grasps.insert(object.clone(), grasp);
                    fixed.grasp = Some(grasp);
                }
                // The taker's grasp: where the giver holds the object at its own, in the
                // taker's frame.
                Constraint::HandOver { giver, taker, object } => {
                    let held = grasps[object];
                    let grasp = poses[index_of(taker)].inverse() * poses[index_of(giver)] * held;
                    grasps.insert(object.clone(), grasp);
                    (fixed.held, fixed.grasp) = (Some(held), Some(grasp));
                }
                Constraint::RestOn { object, support } => {
                    let gripper = switch.constraints.iter().find_map(|c| match c {
                        Constraint::Release { gripper, .. } => Some(gripper),
                        _ => None,
                    });
                    let held = grasps[object];
                    fixed.held = Some(held);
                    fixed.placement =
                        Some(poses[index_of(support)].inverse() * poses[index_of(gripper.unwrap())] * held);
                }
                _ => {}
            }
        }
        irs::lgp::keyframe::add(&mut problem, switch, (index + 1) * steps * density - 1, &fixed).unwrap();
    }
    let mut dense = Vec::new();
    let mut from = problem.start.clone();
    for to in &rows {
        for i in 1..=density {
            let s = i as f64 / density as f64;
            dense.push(from.iter().zip(to).map(|(a, b)| a + s * (b - a)).collect::<Vec<f64>>());
        }
        from.clone_from(to);
    }
    let checked = irs::motion::check::check(&problem, &dense);
    let tolerance = value["violations"]["tolerance"].as_f64().unwrap();
    assert_eq!(tolerance, 1e-3);
    assert!(checked.eq_max.max(checked.ineq_max) <= tolerance, "{:?}", checked.terms);
    // The effort is the test's own sum (docs/reference/effort.md): with one robot the L2 norm
    // of each slice's change; with more, per robot its base's x and y in Manhattan distance and
    // the L2 norm of the rest.
    let robot = |joint: &str| joint.split('.').next().unwrap_or_default().to_string();
    let robots: std::collections::BTreeSet<String> = joints.iter().map(|j| robot(j)).collect();
    let mut effort = 0.0;
    let mut from = problem.start.clone();
    for row in &rows {
        for name in &robots {
            let (mut manhattan, mut squares) = (0.0, 0.0);
            for ((joint, a), b) in joints.iter().zip(&from).zip(row) {
                if &robot(joint) != name {
                    continue;
                }
                let planar = joint.ends_with(".base_x") || joint.ends_with(".base_y");
                if robots.len() > 1 && planar {
                    manhattan += (b - a).abs();
                } else {
                    squares += (b - a) * (b - a);
                }
            }
            effort += manhattan + squares.sqrt();
        }
        from.clone_from(row);
    }
    let reported = value["effort"]["trajectory"].as_f64().unwrap();
    assert!((reported - effort).abs() < 1e-9, "{reported} vs {effort}");
}

/// The SVG's elements, which must nest properly; `(name, class)` for each start tag.
fn svg_elements(text: &str) -> Vec<(String, Option<String>)> {
    use svg::node::element::tag::Type;
    use svg::parser::Event;
    let mut open: Vec<String> = Vec::new();
    let mut elements = Vec::new();
    for event in svg::read(text).unwrap() {
        match event {
            Event::Tag(name, kind, attributes) => {
                let class = attributes.get("class").map(|c| c.to_string());
                match kind {
                    Type::Start => {
                        open.push(name.to_string());
                        elements.push((name.to_string(), class));
                    }
                    Type::Empty => elements.push((name.to_string(), class)),
                    Type::End => assert_eq!(open.pop().as_deref(), Some(name), "unbalanced </{name}>"),
                }
            }
            Event::Error(failure) => panic!("not XML: {failure}"),
            _ => {}
        }
    }
    assert!(open.is_empty(), "unclosed {open:?}");
    elements
}

#[test]
fn plan_motion_prints_a_checked_trajectory_with_its_effort_and_writes_the_trajectory_and_the_picture() {
    let schema = Schema::load();
    let sandbox = Sandbox::new("plan-motion");
    sandbox.copy("domains/pouring/domain.irsd");
    sandbox.copy("domains/pouring/pouring.irsp");
    let pouring = ["domains/pouring/domain.irsd", "domains/pouring/pouring.irsp"];
    // The embedded serving task and the bundled pouring one, each without its auxiliary object
    // (tests/it/lgp.rs runs both with theirs).
    for (name, files) in [("serving", &[][..]), ("pouring", &pouring[..])] {
        let (strategy, steps) = ("never", 2);
        let task = bundled(name);
        let instance = task.instance().unwrap().clone();
        let args = ["plan", "--motion", "--steps", "5", "--strategy", strategy, "--format", "json"];
        let outputs = ["--trajectory-out", "out/t.json", "--svg", "out/s.svg", "--force"];
        let run = sandbox.run(&[&args[..2], files, &args[2..], &outputs[..]].concat());
        assert_eq!(run.code, 0, "{}{}", run.stdout, run.stderr);
        let value = json_of(&run.stdout);
        schema.check(&value).unwrap_or_else(|e| panic!("{e}\n{value}"));
        assert_eq!(value["motion"]["outcome"], "feasible");
        assert_eq!(value["motion"]["steps"], 5);
        let segments = value["trajectory"]["segments"].as_array().unwrap();
        assert_eq!(segments.len(), steps);
        for (i, segment) in segments.iter().enumerate() {
            assert_eq!(segment["step"], i + 1);
            assert_eq!(segment["action"], value["plan"][i]);
            assert_eq!(segment["values"].as_array().unwrap().len(), 5);
        }
        let violations = &value["violations"];
        let by_kind = violations["by_kind"].as_object().unwrap();
        for kind in ["above", "inside", "joint_limits", "orientation", "position", "upright"] {
            assert!(by_kind[kind].as_f64().unwrap() <= 1e-3, "{kind} in {violations}");
        }
        assert!(value["timing"]["pose"].as_f64().unwrap() >= 0.0);
        assert_checked(&instance, &task.lowered.ir, &value);
        // The JointTrajectory: the start and then every slice, time strictly increasing, at rest
        // at both ends.
        let ros = json_of(&sandbox.read("out/t.json"));
        assert_eq!(ros["joint_names"], value["trajectory"]["joints"]);
        let points = ros["points"].as_array().unwrap();
        let rows = rows(&value);
        assert_eq!(points.len(), rows.len() + 1);
        let time = |p: &serde_json::Value| {
            p["time_from_start"]["sec"].as_f64().unwrap() + p["time_from_start"]["nanosec"].as_f64().unwrap() * 1e-9
        };
        assert_eq!(time(&points[0]), 0.0);
        assert!(points.windows(2).all(|w| time(&w[0]) < time(&w[1])));
        for (point, row) in points[1..].iter().zip(&rows) {
            let positions: Vec<f64> =
                point["positions"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
            assert_eq!(&positions, row);
        }
        for end in [&points[0], points.last().unwrap()] {
            assert!(end["velocities"].as_array().unwrap().iter().all(|v| v.as_f64() == Some(0.0)));
        }
        // Central differences inside: slice 1's velocity is (slice 2 − slice 0) / 2 s.
        let velocity = points[2]["velocities"][4].as_f64().unwrap();
        assert!((velocity - (rows[2][4] - rows[0][4]) / 2.0).abs() < 1e-12);
        // The picture: well-formed, the base path, an object move per placement, a keyframe a step.
        let elements = svg_elements(&sandbox.read("out/s.svg"));
        let count = |class: &str| elements.iter().filter(|(_, c)| c.as_deref() == Some(class)).count();
        assert_eq!(count("base-path"), 1);
        assert_eq!(count("object-move"), steps / 2);
        assert_eq!(count("keyframe"), steps);
        assert!(elements.iter().any(|(name, _)| name == "polygon"), "the scene's shapes are drawn");
    }
}

#[test]
fn plan_motion_hands_an_item_from_the_pr2_to_the_panda_on_a_checked_path() {
    // The handover scenes with a domain in which only the Panda puts items down and the PR2
    // hands them over (`hand-over(g, h, o)`): the plan picks obj0 from the south table, gives
    // it to the Panda and the Panda puts it on the goal area.
    let schema = Schema::load();
    let sandbox = Sandbox::new("plan-motion-hand-over");
    let domain = crate::lgp::given_domain().replace("action place(h: hand,", "action place(h: helper_gripper,");
    sandbox.write("give/domain.irsd", domain);
    sandbox.write(
        "give/handover.irsp",
        crate::lgp::given_problem("goal on(goal_area, obj{i}) for i in 0..objects_at.0 - 1"),
    );
    let files = ["give/domain.irsd", "give/handover.irsp"];
    let args = ["plan", "--motion", "--steps", "10", "--scenario", "objects_at=s", "--format", "json"];
    let run = sandbox.run(&[&args[..2], &files[..], &args[2..]].concat());
    assert_eq!(run.code, 0, "{}{}", run.stdout, run.stderr);
    let value = json_of(&run.stdout);
    schema.check(&value).unwrap_or_else(|e| panic!("{e}\n{value}"));
    assert_eq!(value["motion"]["outcome"], "feasible");
    let plan: Vec<&str> = value["plan"].as_array().unwrap().iter().map(|s| s.as_str().unwrap()).collect();
    assert_eq!(plan, ["(pick pr2R obj0)", "(give pr2R panda_gripper obj0)", "(place panda_gripper obj0 goal_area)"]);
    let (_, lowered) = lower_text(&sandbox.read(files[0]), &sandbox.read(files[1]));
    let (instance, _) = lowered.problems[0].build(1).unwrap();
    assert_checked(&instance, &lowered.ir, &value);
}

#[test]
fn plan_motion_of_a_hand_over_of_an_object_never_taken_exits_2_with_e1204() {
    // A `give` whose precondition does not ask the giver to hold the item: the search gives
    // obj0 straight away, and the plan has no skeleton.
    let sandbox = Sandbox::new("plan-motion-not-held");
    let domain = crate::lgp::given_domain().replace("pre holding(g, o) and not busy(h)", "pre not busy(h)");
    sandbox.write("give/domain.irsd", domain);
    sandbox.write("give/handover.irsp", crate::lgp::given_problem("goal holding(panda_gripper, obj0)"));
    let run =
        sandbox.run(&["plan", "give/domain.irsd", "give/handover.irsp", "--motion", "--scenario", "objects_at=s"]);
    assert_eq!(run.code, 2, "{}{}", run.stdout, run.stderr);
    assert!(run.stderr.contains("E1204 lgp-not-held"), "{}", run.stderr);
    assert!(run.stderr.contains("`pr2R` lets go of `obj0`, which it does not hold there"), "{}", run.stderr);
    assert!(
        run.stderr.contains("help: a release or hand-over lets go of an object its gripper does not hold"),
        "{}",
        run.stderr
    );
    assert!(run.stderr.contains("`irsc explain E1204`"), "{}", run.stderr);
}

/// The bundled serving files in the sandbox, every item floating 3 m above the counter.
fn raised_serving(sandbox: &Sandbox) {
    sandbox.copy("domains/serving/domain.irsd");
    let problem = sandbox.copy("domains/serving/serving.irsp");
    let raised = problem.replace("at (2.65, 0.4 + 0.19 * i, 0.725)", "at (2.65, 0.4 + 0.19 * i, 3.5)");
    assert_ne!(raised, problem);
    sandbox.write("domains/serving/serving.irsp", raised);
}

#[test]
fn plan_motion_without_a_feasible_plan_exits_3_naming_the_bound_term_and_mode() {
    let schema = Schema::load();
    let sandbox = Sandbox::new("plan-motion-infeasible");
    raised_serving(&sandbox);
    let files = ["plan", "domains/serving/domain.irsd", "domains/serving/serving.irsp", "--strategy", "never"];
    let motion = ["--motion", "--steps", "5", "--trajectory-out", "t.json", "--svg", "s.svg"];
    let human = sandbox.run(&[&files[..], &motion[..]].concat());
    assert_eq!(human.code, 3, "{}{}", human.stdout, human.stderr);
    for needle in [
        "no geometrically feasible plan for n=1,goal_at=counter,tray_at=counter: 1 plan tried",
        "rejected plan 1: (pick pr2R obj0) (place pr2R obj0 kitchen_counter_goal)",
        "P_pose of switch 1 (pick pr2R obj0): term `(pick pr2R obj0) grasp(pr2R, obj0): touch`",
        "at slice 1, in mode obj0 held by pr2R",
    ] {
        assert!(human.stdout.contains(needle), "no `{needle}` in\n{}", human.stdout);
    }
    // Nothing is written without a checked trajectory.
    assert!(!sandbox.path("t.json").exists() && !sandbox.path("s.svg").exists());
    let json = sandbox.run(&[&files[..], &motion[..3], &["--format", "json"][..]].concat());
    assert_eq!(json.code, 3, "{}", json.stderr);
    let value = json_of(&json.stdout);
    schema.check(&value).unwrap_or_else(|e| panic!("{e}\n{value}"));
    assert_eq!(value["outcome"], "unsolvable");
    assert_eq!(value["plan"], serde_json::json!([]));
    assert!(value.get("trajectory").is_none() && value.get("violations").is_none());
    let motion = &value["motion"];
    assert_eq!((motion["outcome"].as_str(), motion["plans"].as_u64()), (Some("infeasible"), Some(1)));
    let rejected = &motion["rejected"][0];
    assert_eq!((rejected["bound"].as_str(), rejected["switch"].as_u64()), (Some("pose"), Some(1)));
    assert_eq!(rejected["mode"], "obj0 held by pr2R");
    assert!(rejected["amount"].as_f64().unwrap() > 0.1, "{rejected}");
    // A touch term is no clearance: no pair is named.
    assert!(rejected["between"].is_null(), "{rejected}");
}

#[test]
fn a_clearance_rejection_names_the_two_frames_closest_at_its_slice() {
    // A box standing over the whole goal region: every placement of obj0 on it overlaps the
    // box, and the rejection names the pair its clearance term measured.
    let sandbox = Sandbox::new("plan-motion-between");
    sandbox.copy("domains/serving/domain.irsd");
    let problem = sandbox.copy("domains/serving/serving.irsp");
    sandbox.write(
        "domains/serving/serving.irsp",
        format!("{problem}\nbody blocker: box(0.4, 0.4, 0.3) at (3, 0, 0.84)\n"),
    );
    let args = ["plan", "domains/serving/domain.irsd", "domains/serving/serving.irsp", "--strategy", "never"];
    let motion = ["--motion", "--steps", "5", "--motion-plans", "1"];
    let json = sandbox.run(&[&args[..], &motion[..], &["--format", "json"][..]].concat());
    assert_eq!(json.code, 3, "{}{}", json.stdout, json.stderr);
    let value = json_of(&json.stdout);
    Schema::load().check(&value).unwrap_or_else(|e| panic!("{e}\n{value}"));
    let rejected = &value["motion"]["rejected"][0];
    assert_eq!((rejected["bound"].as_str(), rejected["switch"].as_u64()), (Some("pose"), Some(2)), "{rejected}");
    assert_eq!(rejected["term"], "clearance");
    let mut between: Vec<&str> = rejected["between"].as_array().unwrap().iter().map(|v| v.as_str().unwrap()).collect();
    between.sort_unstable();
    assert_eq!(between, ["blocker", "obj0"], "{rejected}");
    let human = sandbox.run(&[&args[..], &motion[..]].concat());
    assert_eq!(human.code, 3, "{}", human.stderr);
    let line = human.stdout.lines().find(|l| l.contains("P_pose of switch 2")).unwrap_or_default();
    assert!(line.contains(" between `") && line.contains("`blocker`") && line.contains("`obj0`"), "{}", human.stdout);
}

#[test]
fn plan_motion_goes_on_to_the_next_plan_when_the_first_is_out_of_reach() {
    let sandbox = Sandbox::new("plan-motion-next");
    sandbox.write("served/domain.irsd", served_domain()).write("served/p.irsp", served_problem(true));
    let args = ["plan", "served/domain.irsd", "served/p.irsp", "--motion", "--steps", "5", "--format", "json"];
    let run = sandbox.run(&args);
    assert_eq!(run.code, 0, "{}{}", run.stdout, run.stderr);
    let value = json_of(&run.stdout);
    Schema::load().check(&value).unwrap_or_else(|e| panic!("{e}\n{value}"));
    assert_eq!(value["plan"], serde_json::json!(["(pick pr2R obj1)", "(place pr2R obj1 kitchen_counter_goal)"]));
    let motion = &value["motion"];
    assert_eq!(motion["plans"], 2);
    assert_eq!(motion["rejected"][0]["plan"][0], "(pick pr2R obj0)");
    // With one plan allowed the rejection is the answer.
    let one = sandbox.run(&[&args[..], &["--motion-plans", "1"][..]].concat());
    assert_eq!(one.code, 3, "{}", one.stdout);
    assert_eq!(json_of(&one.stdout)["motion"]["outcome"], "infeasible");
}

#[test]
fn plan_motion_output_is_deterministic_and_its_budget_ends_in_exit_4() {
    let sandbox = Sandbox::new("plan-motion-determinism");
    let run = |out: &str| {
        let args = ["plan", "--motion", "--steps", "5", "--strategy", "never", "--format", "json"];
        let outputs = ["--trajectory-out", &format!("{out}.json"), "--svg", &format!("{out}.svg")];
        let run = sandbox.run(&[&args[..], &outputs[..]].concat());
        assert_eq!(run.code, 0, "{}", run.stderr);
        let files = (sandbox.read(&format!("{out}.json")), sandbox.read(&format!("{out}.svg")));
        (without_run_dependent(json_of(&run.stdout)), files)
    };
    let (first, first_files) = run("a");
    let (second, second_files) = run("b");
    assert_eq!(first, second);
    assert_eq!(first_files, second_files);
    assert!(first.get("timing").is_none() && first.get("trajectory").is_some());
    // A node budget the search runs out of: exit 4, and LGP ran on nothing.
    let budget = sandbox.run(&["plan", "--motion", "--budget-nodes", "1", "--format", "json"]);
    assert_eq!(budget.code, 4, "{}", budget.stdout);
    let value = json_of(&budget.stdout);
    assert_eq!((value["outcome"].as_str(), value["budget"].as_str()), (Some("budget"), Some("nodes")));
    assert_eq!(value["motion"]["outcome"], "no-plan");
    // The motion options need --motion.
    for args in
        [&["plan", "--steps", "3"][..], &["plan", "--svg", "s.svg"][..], &["plan", "--motion", "--steps", "0"][..]]
    {
        assert_eq!(sandbox.run(args).code, 2, "{args:?}");
    }
    // A PDDL task has no scene and so nothing to move: a usage error, not a crash.
    sandbox.write("d.pddl", crate::common::LAMP_DOMAIN).write("p.pddl", crate::common::LAMP_PROBLEM);
    let pddl = sandbox.run(&["plan", "d.pddl", "p.pddl", "--motion"]);
    assert_eq!(pddl.code, 2, "{}", pddl.stderr);
    assert!(pddl.stderr.contains("`--motion` needs a robot to move"), "{}", pddl.stderr);
}

#[test]
fn a_path_the_checker_rejects_after_refinement_is_its_own_outcome_with_exit_5() {
    // The library: at tolerance 0 no path passes the checker, although P_pose and P_seq are
    // feasible.
    let task = bundled("serving");
    let instance = task.instance().unwrap().clone();
    let mut strict = settings();
    strict.lgp.check_tolerance = 0.0;
    strict.plans = 2;
    let lowered = &task.lowered;
    let driven = drive(&lowered.ir, &lowered.rules, &instance, Strategy::Never, &Options::default(), &strict).unwrap();
    assert_eq!(driven.verdict, Verdict::CheckFailed);
    assert!(!driven.rejected.is_empty());
    for rejected in &driven.rejected {
        let time = rejected.checked_at.expect("rejected by the checker");
        // The slices a step refined once to twice as many, a second a slice: the refined
        // path's length.
        let length = (2 * strict.lgp.steps * rejected.plan.len()) as f64;
        assert!(time > 0.0 && time <= length, "{time} of {length}");
        assert!(rejected.report.violation.as_ref().is_some_and(|v| v.amount > 0.0), "{rejected:?}");
    }
    // The command line names the term, the time and the amount, and exits 5.
    let schema = Schema::load();
    let sandbox = Sandbox::new("plan-motion-check-failed");
    let args = ["plan", "--motion", "--steps", "2", "--strategy", "never", "--check-tolerance", "0"];
    let human = sandbox.run(&[&args[..], &["--trajectory-out", "t.json"][..]].concat());
    assert_eq!(human.code, 5, "{}{}", human.stdout, human.stderr);
    for needle in [
        "no checked trajectory for n=1,goal_at=counter,tray_at=counter",
        "P_pose and P_seq feasible, the independent checker rejected the path: term `",
        " s\n",
    ] {
        assert!(human.stdout.contains(needle), "no `{needle}` in\n{}", human.stdout);
    }
    assert!(!sandbox.path("t.json").exists(), "nothing unchecked is written");
    let json = sandbox.run(&[&args[..], &["--format", "json"][..]].concat());
    assert_eq!(json.code, 5, "{}", json.stderr);
    let value = json_of(&json.stdout);
    schema.check(&value).unwrap_or_else(|e| panic!("{e}\n{value}"));
    assert_eq!(value["motion"]["outcome"], "check-failed");
    assert!(value.get("trajectory").is_none());
    let rejected = &value["motion"]["rejected"][0];
    assert_eq!(rejected["bound"], "check");
    assert!(rejected["time"].as_f64().unwrap() > 0.0 && rejected["amount"].as_f64().unwrap() > 0.0, "{rejected}");
    assert!(rejected["term"].is_string(), "{rejected}");
    // A bound's rejection has no time; a tolerance that is not one is a usage error.
    assert_eq!(sandbox.run(&[&args[..6], &["--check-tolerance", "-1"][..]].concat()).code, 2);
    assert_eq!(sandbox.run(&["plan", "--check-tolerance", "1e-3"]).code, 2, "needs --motion");
}
