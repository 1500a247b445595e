//! Integration tests: forward kinematics of the bundled robots and the reference effort of plans.

use std::collections::BTreeMap;
use std::f64::consts::FRAC_PI_2;

use nalgebra::Vector3;

use irs::decide::{decide, Strategy};
use irs::driver::task::Task;
use irs::geom::kinematics::{base_pose, start_poses, Chain, Pose};
use irs::ir::{self, Domain, EffortRole};
use irs::model::{Base, BaseKind, Body, Gripper, Instance, Joint, JointKind, Robot, Shape, Step};
use irs::plan::chain::{chain, End};
use irs::plan::effort::{self, EffortError, Metric};
use irs::plan::ground::ground;
use irs::plan::search::{Algorithm, Heuristic, Options};
use irs::source::Span;

use crate::common::bundled;
use crate::common::Built;

/// The bundled tasks as `irsc plan` loads them, with their members at hand.
trait Members {
    fn instances(&self) -> Vec<Instance>;
}

impl Members for Task {
    fn instances(&self) -> Vec<Instance> {
        Built::instances(&self.lowered.problems[0])
    }
}

fn gripper_at(instance: &Instance, robot: &str, gripper: &str) -> [f64; 3] {
    let robot = instance.robots.iter().find(|r| r.name == robot).unwrap();
    let poses = start_poses(robot).unwrap();
    let t = poses.gripper(gripper).unwrap().translation.vector;
    [t.x, t.y, t.z]
}

fn assert_near(found: [f64; 3], expected: [f64; 3], tolerance: f64, what: &str) {
    let off = found.iter().zip(&expected).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    assert!(off <= tolerance, "{what}: found {found:?}, expected {expected:?} (off by {off:.5})");
}

#[test]
fn pr2r_starts_where_the_reference_puts_it() {
    let serving = bundled("serving");
    let instance = &serving.instances()[0];
    assert_near(gripper_at(instance, "pr2", "pr2R"), [0.2594, 0.4841, 0.9889], 1e-3, "pr2R serving");
    let pouring = bundled("pouring");
    let instance = &pouring.instances()[0];
    assert_near(gripper_at(instance, "pr2", "pr2R"), [0.2594, 0.4841, 0.9889], 1e-3, "pr2R pouring");
    assert_near(gripper_at(instance, "pr2", "pr2L"), [-0.2594, 0.4841, 0.9889], 1e-3, "pr2L pouring");
}

#[test]
fn panda_gripper_starts_where_the_reference_puts_it() {
    let handover = bundled("handover");
    let instance = &handover.instances()[0];
    assert_near(gripper_at(instance, "panda", "panda_gripper"), [2.2101, 0.0, 1.4552], 1e-3, "panda_gripper");
    assert_near(gripper_at(instance, "pr2", "pr2R"), [2.2594, 2.4841, 0.9889], 1e-3, "pr2R handover");
}

/// The plan Ψ chaining finds under `strategy` with breadth-first search (as `irsc plan --search
/// bfs --strategy ...`): `never` gives the direct plan, `always` the plan through the prepare
/// sub-goal with its `using` actions and then the final goal with every action.
fn bfs_plan(task: &Task, instance: &Instance, strategy: Strategy) -> Vec<Step> {
    let ground_task = ground(&task.lowered.ir, instance).unwrap();
    let decision = decide(&task.lowered.rules, &task.lowered.ir, instance, strategy);
    let options = Options { algorithm: Algorithm::Bfs, heuristic: Heuristic::Blind, ..Options::default() };
    let chained = chain(&ground_task, instance, &decision.psi, &decision.avoided(), &options).unwrap();
    assert_eq!(chained.end, End::Found, "{} under {strategy:?}", instance.member);
    chained.plan
}

/// The direct plan and the plan with the auxiliary object.
type Plans = (Vec<Step>, Vec<Step>);

/// ETT = effort with the auxiliary object − effort without it, for every member of a task, from
/// the plans breadth-first search finds.
///
/// With `reuse_from: Some(k)`, members with `k` or more goal objects reuse the plans searched for
/// the first such member, after checking that they replay on the member's own ground task. This
/// is for pouring, where a 5-glass search takes seconds in a debug build and where BFS finds the
/// same steps for every member with the same glass count: which table a glass or the pitcher
/// starts on is named by no action, so the members' state spaces are the same up to renaming
/// the tables. The members with fewer glasses are all searched and checked to agree.
fn ett_rows(task: &Task, reuse_from: Option<usize>) -> Vec<(String, f64)> {
    let mut by_count: BTreeMap<usize, Plans> = BTreeMap::new();
    let mut rows = Vec::new();
    for instance in &task.instances() {
        let count = instance.goal.len();
        let plans = match (reuse_from, by_count.get(&count)) {
            (Some(k), Some(known)) if count >= k => {
                let ground_task = ground(&task.lowered.ir, instance).unwrap();
                assert!(ground_task.replay(&known.0).is_some(), "{}: direct plan replays", instance.member);
                assert!(ground_task.replay(&known.1).is_some(), "{}: auxiliary plan replays", instance.member);
                known.clone()
            }
            (reuse, known) => {
                let plans = (bfs_plan(task, instance, Strategy::Never), bfs_plan(task, instance, Strategy::Always));
                if let (Some(_), Some(known)) = (reuse, known) {
                    assert_eq!(&plans, known, "{}: same plans as the first member with {count}", instance.member);
                }
                by_count.entry(count).or_insert_with(|| plans.clone());
                plans
            }
        };
        let direct = effort::reference(&task.lowered.ir, instance, &plans.0).unwrap();
        let with_aux = effort::reference(&task.lowered.ir, instance, &plans.1).unwrap();
        rows.push((instance.member.clone(), with_aux - direct));
    }
    rows
}

/// The members with ETT < 0 (the auxiliary object lowers the effort: label 1, use).
fn used(rows: &[(String, f64)]) -> Vec<&str> {
    let mut used: Vec<&str> = rows.iter().filter(|(_, ett)| *ett < 0.0).map(|(m, _)| m.as_str()).collect();
    used.sort_unstable();
    used
}

fn ett_of(rows: &[(String, f64)], member: &str) -> f64 {
    rows.iter().find(|(m, _)| m == member).unwrap_or_else(|| panic!("no member `{member}`")).1
}

/// The ETT `python3 benches/reference_labels.py --members` prints (three decimals).
fn assert_ett(rows: &[(String, f64)], expected: &[(&str, f64)]) {
    for (member, value) in expected {
        let found = ett_of(rows, member);
        assert!((found - value).abs() <= 0.01, "{member}: ETT {found:+.3}, the closed form gives {value:+.3}");
    }
}

/// The serving members with label 1, as the reference script lists them.
pub(crate) const SERVING_USE: &[&str] = &[
    "n=2,goal_at=dining,tray_at=counter",
    "n=2,goal_at=dining,tray_at=kitchen",
    "n=3,goal_at=dining,tray_at=counter",
    "n=3,goal_at=dining,tray_at=kitchen",
    "n=4,goal_at=dining,tray_at=counter",
    "n=4,goal_at=dining,tray_at=kitchen",
    "n=4,goal_at=kitchen,tray_at=kitchen",
    "n=5,goal_at=dining,tray_at=counter",
    "n=5,goal_at=dining,tray_at=kitchen",
    "n=5,goal_at=kitchen,tray_at=kitchen",
];

pub(crate) const HANDOVER_USE: &[&str] =
    &["objects_at=e", "objects_at=ees", "objects_at=s", "objects_at=se", "objects_at=ss", "objects_at=sss"];

#[test]
fn serving_ett_and_labels_match_the_reference() {
    let rows = ett_rows(&bundled("serving"), None);
    assert_eq!(rows.len(), 45);
    assert_ett(
        &rows,
        &[
            ("n=1,goal_at=dining,tray_at=counter", 2.793),
            ("n=2,goal_at=dining,tray_at=counter", -0.198),
            ("n=3,goal_at=dining,tray_at=counter", -3.045),
            ("n=4,goal_at=dining,tray_at=counter", -5.756),
            ("n=5,goal_at=dining,tray_at=counter", -8.337),
        ],
    );
    assert_eq!(used(&rows), SERVING_USE);
    assert_eq!(rows.len() - used(&rows).len(), 35);
}

#[test]
fn pouring_labels_match_the_reference_counts() {
    let rows = ett_rows(&bundled("pouring"), Some(5));
    assert_eq!(rows.len(), 165);
    assert_ett(
        &rows,
        &[
            ("glasses_at=t1,jug_at=t1", 2.483),
            ("glasses_at=t1,jug_at=t2", 5.215),
            ("glasses_at=t13,jug_at=t2", 1.670),
            ("glasses_at=t333,jug_at=t1", -6.921),
            ("glasses_at=t11223,jug_at=t3", -6.704),
        ],
    );
    let used = used(&rows).len();
    assert_eq!((used, rows.len() - used), (139, 26));
}

#[test]
fn handover_ett_and_labels_match_the_reference() {
    let rows = ett_rows(&bundled("handover"), None);
    assert_eq!(rows.len(), 15);
    assert_ett(
        &rows,
        &[
            ("objects_at=n", 1.640),
            ("objects_at=s", -0.560),
            ("objects_at=e", -0.560),
            ("objects_at=nss", 0.521),
            ("objects_at=ees", -1.679),
        ],
    );
    assert_eq!(used(&rows), HANDOVER_USE);
}

fn joint(name: &str, kind: JointKind, parent: &str, origin: [f64; 3], axis: [f64; 3]) -> Joint {
    Joint {
        name: name.to_string(),
        kind,
        parent: parent.to_string(),
        origin,
        rpy_deg: [0.0; 3],
        axis,
        limits: None,
        link: None,
    }
}

fn gripper(name: &str, link: &str, origin: [f64; 3], rpy_deg: [f64; 3]) -> Gripper {
    Gripper {
        name: name.to_string(),
        object: Some(name.to_string()),
        link: link.to_string(),
        origin,
        rpy_deg,
        shape: None,
    }
}

/// A planar two-link arm: links of length 1 and 0.5 turning about z, the tip at the second's end.
fn two_link(base_at: [f64; 3], yaw_deg: f64) -> Robot {
    Robot {
        name: "arm".to_string(),
        base: Base { kind: BaseKind::Fixed, position: base_at, yaw_deg, link: None },
        joints: vec![
            joint("shoulder", JointKind::Revolute, "base", [0.0; 3], [0.0, 0.0, 1.0]),
            joint("elbow", JointKind::Revolute, "shoulder", [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]),
        ],
        grippers: vec![gripper("tip", "elbow", [0.5, 0.0, 0.0], [0.0; 3])],
        start: vec![("shoulder".to_string(), FRAC_PI_2), ("elbow".to_string(), -FRAC_PI_2)],
        span: Span::default(),
    }
}

fn xyz(pose: &Pose) -> [f64; 3] {
    let t = pose.translation.vector;
    [t.x, t.y, t.z]
}

#[test]
fn two_link_planar_arm_matches_the_hand_computation() {
    let chain = Chain::new(&two_link([0.0; 3], 0.0)).unwrap();
    // Start: the shoulder at 90° puts the elbow at (0, 1); the elbow at −90° points the forearm
    // along +x again, so the tip is half a metre further along x.
    let start = chain.start_poses();
    assert_near(xyz(start.link("elbow").unwrap()), [0.0, 1.0, 0.0], 1e-12, "elbow at start");
    assert_near(xyz(start.gripper("tip").unwrap()), [0.5, 1.0, 0.0], 1e-12, "tip at start");
    let (a, b) = (30f64.to_radians(), 45f64.to_radians());
    let poses = chain.poses(&[a, b]).unwrap();
    let expected = [a.cos() + 0.5 * (a + b).cos(), a.sin() + 0.5 * (a + b).sin(), 0.0];
    assert_near(xyz(poses.gripper("tip").unwrap()), expected, 1e-12, "tip at (30°, 45°)");
    let (axis, angle) = poses.gripper("tip").unwrap().rotation.axis_angle().unwrap();
    assert!((angle - (a + b)).abs() < 1e-12 && (axis.z - 1.0).abs() < 1e-12, "turned {angle} about {axis:?}");

    // The base pose is applied first: yaw 90° about z at (2, 3, 0.5) maps (x, y) to (−y, x).
    let moved = Chain::new(&two_link([2.0, 3.0, 0.5], 90.0)).unwrap();
    let tip = xyz(moved.poses(&[a, b]).unwrap().gripper("tip").unwrap());
    assert_near(tip, [2.0 - expected[1], 3.0 + expected[0], 0.5], 1e-12, "tip with the base moved");
    let base = base_pose([1.0, 1.0, 0.0], 0.0);
    let tip = xyz(moved.poses_at(&base, &[a, b]).unwrap().gripper("tip").unwrap());
    assert_near(tip, [1.0 + expected[0], 1.0 + expected[1], 0.0], 1e-12, "tip with the base at a given pose");
}

#[test]
fn origin_comes_before_motion_and_rpy_is_roll_then_pitch_then_yaw() {
    // A prismatic joint whose origin turns the frame 90° about z slides along the turned x axis.
    let mut robot = two_link([0.0; 3], 0.0);
    let mut slide = joint("slide", JointKind::Prismatic, "base", [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]);
    slide.rpy_deg = [0.0, 0.0, 90.0];
    robot.joints.push(slide);
    // rpy (90, 0, 90): roll about x, then yaw about the original z. The frame's x axis ends up
    // along world y and its y axis along world z.
    robot.grippers.push(gripper("turned", "base", [0.0; 3], [90.0, 0.0, 90.0]));
    robot.start.push(("slide".to_string(), 0.25));
    let poses = start_poses(&robot).unwrap();
    assert_near(xyz(poses.link("slide").unwrap()), [0.0, 0.25, 1.0], 1e-12, "slide at 0.25");
    let rotation = poses.gripper("turned").unwrap().rotation;
    let x = rotation * Vector3::x();
    let y = rotation * Vector3::y();
    assert_near([x.x, x.y, x.z], [0.0, 1.0, 0.0], 1e-12, "turned x axis");
    assert_near([y.x, y.y, y.z], [0.0, 0.0, 1.0], 1e-12, "turned y axis");
    // Unlisted joints start at 0, so the elbow is straight only if listed: here it is −90°.
    let chain = Chain::new(&robot).unwrap();
    assert_eq!(chain.start, vec![FRAC_PI_2, -FRAC_PI_2, 0.25]);
}

/// A registered code as `(code, name)`, the pair `irsc explain` looks up.
fn code_of(code: &irs::diag::Code) -> (&'static str, &'static str) {
    assert!(irs::registry::lookup(code.code).is_some_and(|found| std::ptr::eq(found, code)), "{}", code.code);
    (code.code, code.name)
}

#[test]
fn broken_chains_are_errors_with_codes() {
    let mut later_parent = two_link([0.0; 3], 0.0);
    later_parent.joints.swap(0, 1);
    let error = Chain::new(&later_parent).unwrap_err();
    assert_eq!(code_of(error.code()), ("E0801", "kinematics-unknown-parent"));
    assert_eq!(
        error.to_string(),
        "joint `elbow` of robot `arm` has parent `shoulder`, which is neither `base` nor an earlier joint"
    );
    let mut bad_link = two_link([0.0; 3], 0.0);
    bad_link.grippers.push(gripper("lost", "wrist", [0.0; 3], [0.0; 3]));
    assert_eq!(code_of(Chain::new(&bad_link).unwrap_err().code()), ("E0802", "kinematics-unknown-link"));
    let mut bad_start = two_link([0.0; 3], 0.0);
    bad_start.start.push(("wrist".to_string(), 1.0));
    assert_eq!(code_of(Chain::new(&bad_start).unwrap_err().code()), ("E0804", "kinematics-unknown-joint"));
    let mut zero = two_link([0.0; 3], 0.0);
    zero.joints[1].axis = [0.0; 3];
    assert_eq!(code_of(Chain::new(&zero).unwrap_err().code()), ("E0803", "kinematics-zero-axis"));
    let chain = Chain::new(&two_link([0.0; 3], 0.0)).unwrap();
    let error = chain.poses(&[0.0]).unwrap_err();
    assert_eq!(code_of(error.code()), ("E0805", "kinematics-wrong-vector-length"));
    assert_eq!(error.to_string(), "robot `arm` has 2 joints but the joint vector has 1 values");
}

fn body(name: &str, position: [f64; 3]) -> Body {
    Body {
        name: name.to_string(),
        object: Some(name.to_string()),
        shape: Shape::Box { size: [0.1; 3] },
        position,
        rpy_deg: [0.0; 3],
        reference: position,
        on: None,
        span: Span::default(),
    }
}

/// A robot standing still with one gripper on its base at `at`.
fn still(name: &str, gripper_name: &str, at: [f64; 3]) -> Robot {
    Robot {
        name: name.to_string(),
        base: Base { kind: BaseKind::Fixed, position: at, yaw_deg: 0.0, link: None },
        joints: Vec::new(),
        grippers: vec![gripper(gripper_name, "base", [0.0; 3], [0.0; 3])],
        start: Vec::new(),
        span: Span::default(),
    }
}

fn scene(robots: Vec<Robot>) -> Instance {
    Instance {
        problem: "toy".to_string(),
        member: String::new(),
        params: Vec::new(),
        objects: BTreeMap::new(),
        order: Vec::new(),
        init: Vec::new(),
        goal: Vec::new(),
        bodies: vec![
            body("a", [1.0, 0.0, 0.0]),
            body("b", [1.0, 2.0, 0.0]),
            body("goal", [4.0, 2.0, 0.0]),
            body("tap", [0.0, 2.0, 2.0]),
        ],
        robots,
        aliases: BTreeMap::new(),
        values: Default::default(),
    }
}

fn steps(text: &[&str]) -> Vec<Step> {
    text.iter()
        .map(|step| {
            let mut words = step.split(' ').map(str::to_string);
            Step { action: words.next().unwrap(), args: words.collect() }
        })
        .collect()
}

/// A domain that gives the toy plans' actions the roles of their names; `carry_tray`'s shows that
/// the role, not the name, decides, and `wave` has none.
fn roles() -> Domain {
    let mut domain = Domain::default();
    for (action, role) in [
        ("pick", EffortRole::Pick),
        ("place", EffortRole::Place),
        ("carry_tray", EffortRole::Carry),
        ("fill", EffortRole::Fill),
        ("reach", EffortRole::Reach),
        ("pour", EffortRole::Pour),
        ("give", EffortRole::Give),
        ("handover_pick", EffortRole::Hand),
    ] {
        domain.actions.push(ir::Action {
            name: action.to_string(),
            params: Vec::new(),
            pre: ir::Cond::True(Span::default()),
            effects: Vec::new(),
            cost: ir::Cost { constant: 1.0, terms: Vec::new(), span: None },
            motion: Vec::new(),
            effort: Some(role),
            span: Span::default(),
            name_span: Span::default(),
        });
    }
    domain
}

fn costs(breakdown: &effort::Breakdown) -> Vec<f64> {
    breakdown.steps.iter().map(|c| c.cost).collect()
}

fn assert_costs(found: &[f64], expected: &[f64]) {
    assert_eq!(found.len(), expected.len(), "{found:?}");
    for (f, e) in found.iter().zip(expected) {
        assert!((f - e).abs() < 1e-12, "found {found:?}, expected {expected:?}");
    }
}

#[test]
fn one_robot_charges_euclidean_distances_in_reverse() {
    let instance = scene(vec![still("r", "hand", [0.0; 3])]);
    let plan = steps(&[
        "pick hand a",
        "place hand a goal",
        "pick hand b",
        "carry_tray hand b goal",
        "fill hand b tap",
        "reach hand a",
        "pour hand hand a b",
        "wave hand",
    ]);
    let breakdown = effort::breakdown(&roles(), &instance, &plan).unwrap();
    assert_eq!(breakdown.metric, Metric::Single);
    // In reverse: reach a from the start (1), fill at the tap (0, 2, 2) from a (3), pick b from
    // the tap (√5), pick a from b (2). The place and the carry are the object's initial position
    // to the target (√13 and 3); pour and unknown actions cost nothing.
    let expected = [2.0, 13f64.sqrt(), 5f64.sqrt(), 3.0, 3.0, 1.0, 0.0, 0.0];
    assert_costs(&costs(&breakdown), &expected);
    let total: f64 = expected.iter().rev().sum();
    assert_eq!(breakdown.total, total);
    assert_eq!(effort::reference(&roles(), &instance, &plan).unwrap(), total);
    let found: Vec<Option<EffortRole>> = breakdown.steps.iter().map(|c| c.role).collect();
    assert_eq!(
        found,
        [
            Some(EffortRole::Pick),
            Some(EffortRole::Place),
            Some(EffortRole::Pick),
            Some(EffortRole::Carry),
            Some(EffortRole::Fill),
            Some(EffortRole::Reach),
            Some(EffortRole::Pour),
            None
        ]
    );
    assert_eq!(breakdown.steps[2].line(), "step 3 (pick hand b): +2.24");
    assert_eq!(effort::reference(&roles(), &instance, &[]).unwrap(), 0.0);
}

#[test]
fn two_robots_charge_manhattan_and_half_the_helpers_straight_line() {
    let instance = scene(vec![still("r", "hand", [0.0; 3]), still("h", "helper", [4.0, 0.0, 0.0])]);
    let plan = steps(&["pick hand a", "give hand a b", "handover_pick helper a b", "place helper a goal"]);
    let breakdown = effort::breakdown(&roles(), &instance, &plan).unwrap();
    assert_eq!(breakdown.metric, Metric::Dual);
    // The helper's delivery: half the straight line from the helper's start (4, 0, 0) to the goal
    // (4, 2, 0), whatever the helper is called; the robot's give: d₁ from a to b; the pick: d₁
    // from the start to a.
    assert_costs(&costs(&breakdown), &[1.0, 2.0, 0.0, 1.0]);
    let helpers: Vec<bool> = breakdown.steps.iter().map(|c| c.helper).collect();
    assert_eq!(helpers, [false, false, false, true]);
    let manhattan = effort::reference(&roles(), &instance, &steps(&["pick hand b"])).unwrap();
    assert_eq!(manhattan, 3.0, "d₁ from the origin to (1, 2, 0)");
}

#[test]
fn missing_positions_are_errors_with_codes() {
    let instance = scene(vec![still("r", "hand", [0.0; 3])]);
    let error = effort::reference(&roles(), &instance, &steps(&["pick hand a", "place hand a shelf"])).unwrap_err();
    assert_eq!(error, EffortError::NoBody { step: 2, object: "shelf".to_string() });
    assert_eq!(code_of(error.code()), ("E0714", "effort-no-body"));
    assert_eq!(error.to_string(), "step 2 names `shelf`, which has no body in the scene");
    let error = effort::reference(&roles(), &instance, &steps(&["place hand a"])).unwrap_err();
    assert_eq!(code_of(error.code()), ("E0715", "effort-missing-argument"));
    assert_eq!(error.to_string(), "step 1 `(place hand a)` has no argument 3");
    let error = effort::reference(&roles(), &scene(Vec::new()), &steps(&["pick hand a"])).unwrap_err();
    assert_eq!(error, EffortError::NoRobot);
    assert_eq!(code_of(error.code()), ("E0712", "effort-no-robot"));
    let mut bare = scene(Vec::new());
    bare.bodies.clear();
    let error = effort::reference(&roles(), &bare, &steps(&["pick hand a"])).unwrap_err();
    assert_eq!(error, EffortError::NoScene);
    assert_eq!(code_of(error.code()), ("E0711", "effort-no-scene"));
    let mut handless = still("r", "hand", [0.0; 3]);
    handless.grippers.clear();
    let error = effort::reference(&roles(), &scene(vec![handless]), &[]).unwrap_err();
    assert_eq!(error.to_string(), "robot `r` has no gripper to measure travel from");
    assert_eq!(code_of(error.code()), ("E0713", "effort-no-gripper"));
    // A broken chain keeps the chain's own code: it is the same problem wherever it shows.
    let mut broken = still("r", "hand", [0.0; 3]);
    broken.grippers[0].link = "wrist".to_string();
    let error = effort::reference(&roles(), &scene(vec![broken]), &[]).unwrap_err();
    assert!(matches!(error, EffortError::Kinematics(_)), "{error:?}");
    assert_eq!(code_of(error.code()), ("E0802", "kinematics-unknown-link"));
}

#[test]
fn serving_breakdown_shows_the_backward_chain() {
    let task = bundled("serving");
    let instance = &task.instances().into_iter().find(|i| i.member == "n=2,goal_at=dining,tray_at=counter").unwrap();
    let breakdown =
        effort::breakdown(&task.lowered.ir, instance, &bfs_plan(&task, instance, Strategy::Always)).unwrap();
    let lines: Vec<String> = breakdown.steps.iter().map(effort::Contribution::line).collect();
    // The tray is picked last, so it is charged from the robot's start (2.86); obj0, picked
    // first, from obj1, 0.19 m away; the carry from the tray's initial
    // position on the counter to the dining goal.
    assert_eq!(
        lines,
        [
            "step 1 (pick pr2R obj0): +0.19",
            "step 2 (place pr2R obj0 tray): +1.03",
            "step 3 (pick pr2R obj1): +1.22",
            "step 4 (place pr2R obj1 tray): +1.22",
            "step 5 (pick pr2R tray): +2.86",
            "step 6 (carry pr2R tray dining_goal): +4.64",
        ]
    );
    assert!((breakdown.total - 11.157).abs() < 1e-3, "{}", breakdown.total);
}

#[test]
fn an_action_without_a_role_costs_nothing_whatever_its_name() {
    let instance = scene(vec![still("r", "hand", [0.0; 3])]);
    // `pick` and `place` without `effort` clauses: the names alone charge nothing any more.
    let plan = steps(&["pick hand a", "place hand a goal"]);
    let breakdown = effort::breakdown(&Domain::default(), &instance, &plan).unwrap();
    assert_costs(&costs(&breakdown), &[0.0, 0.0]);
    assert!(breakdown.steps.iter().all(|c| c.role.is_none()));
    // Nor does a role-less step move the hand: in reverse, `grab a` leaves `rp` at the start, so
    // the pick of b is charged from there (√5), not from a (2) as a second `pick` would be.
    let unmoved = effort::breakdown(&roles(), &instance, &steps(&["pick hand b", "grab hand a"])).unwrap();
    assert_costs(&costs(&unmoved), &[5f64.sqrt(), 0.0]);
    let moved = effort::breakdown(&roles(), &instance, &steps(&["pick hand b", "pick hand a"])).unwrap();
    assert_costs(&costs(&moved), &[2.0, 1.0]);
}

#[test]
fn bundled_domains_declare_the_roles_their_action_names_imply() {
    let expected: [(&str, &[(&str, EffortRole)]); 3] = [
        ("serving", &[("carry", EffortRole::Carry), ("pick", EffortRole::Pick), ("place", EffortRole::Place)]),
        (
            "pouring",
            &[
                ("fill", EffortRole::Fill),
                ("pick", EffortRole::Pick),
                ("place", EffortRole::Place),
                ("pour", EffortRole::Pour),
                ("reach", EffortRole::Reach),
            ],
        ),
        ("handover", &[("handover_pick", EffortRole::Hand), ("pick", EffortRole::Pick), ("place", EffortRole::Place)]),
    ];
    for (task, roles) in expected {
        let loaded = bundled(task);
        let mut found: Vec<(&str, EffortRole)> = loaded
            .lowered
            .ir
            .actions
            .iter()
            .filter_map(|action| action.effort.map(|role| (action.name.as_str(), role)))
            .collect();
        found.sort();
        assert_eq!(found, roles, "{task}");
        // Every action has a role, so no step of a bundled plan is charged nothing by omission.
        assert_eq!(found.len(), loaded.lowered.ir.actions.len(), "{task}");
    }
}

/// Objects are measured at the bodies and grippers declared `of` them, whatever those are called:
/// renamed frames with the same ties give the same costs, and a body that is no object measures
/// nothing even under the object's name.
#[test]
fn the_effort_finds_objects_through_their_ties_not_their_names() {
    let plan = steps(&["pick hand a", "give hand a b", "handover_pick helper a b", "place helper a goal"]);
    let tied = scene(vec![still("r", "hand", [0.0; 3]), still("h", "helper", [4.0, 0.0, 0.0])]);
    let expected = effort::breakdown(&roles(), &tied, &plan).unwrap();
    let mut renamed = tied.clone();
    for body in &mut renamed.bodies {
        body.name = format!("{}_body", body.name);
    }
    for gripper in renamed.robots.iter_mut().flat_map(|r| r.grippers.iter_mut()) {
        gripper.name = format!("{}_frame", gripper.name);
    }
    assert_eq!(effort::breakdown(&roles(), &renamed, &plan).unwrap(), expected);
    // Untied, the helper's gripper is no longer the step's `helper`: its delivery is the first
    // robot's Manhattan distance from `a` instead of half the helper's straight line.
    let mut untied_helper = tied.clone();
    untied_helper.robots[1].grippers[0].object = None;
    let found = effort::breakdown(&roles(), &untied_helper, &plan).unwrap();
    assert_eq!(found.steps.iter().map(|c| c.helper).collect::<Vec<_>>(), [false; 4]);
    // In reverse order the helper's delivery reads only the goal; the give (step 2) reads `a`.
    let mut untied_body = tied;
    untied_body.bodies[0].object = None;
    assert_eq!(
        effort::breakdown(&roles(), &untied_body, &plan).unwrap_err(),
        EffortError::NoBody { step: 2, object: "a".to_string() }
    );
}

/// One forward kinematics: the chain the effort reads is the frame tree's forward pass, so the
/// bundled robots' gripper poses at the start agree with `Frames::new`'s to rounding (the tree of
/// a member turns a planar base with an axis-angle quaternion, the chain's fixes it at its start
/// pose with roll-pitch-yaw; both are `Rz(yaw)`).
#[test]
fn the_chain_is_the_frame_trees_forward_pass() {
    for task in ["serving", "pouring", "handover"] {
        let instance = bundled(task).instances().remove(0);
        let frames = irs::geom::frames::Frames::new(&instance).unwrap();
        let mut poses = frames.pose_buffer();
        frames.forward(&frames.start(), &mut poses);
        for robot in &instance.robots {
            let chain = start_poses(robot).unwrap();
            for (name, pose) in chain.links.iter().chain(&chain.grippers) {
                let tree = poses[frames.frame_index(name).unwrap()];
                assert_near(xyz(pose), xyz(&tree), 1e-12, &format!("{task}: {name}"));
                assert!(pose.rotation.angle_to(&tree.rotation) < 1e-12, "{task}: {name} turned apart");
            }
        }
    }
}
