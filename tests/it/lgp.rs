//! Integration tests of Logic-Geometric Programming (src/lgp): the skeletons of the bundled
//! families' first members (serving with and without the tray, pouring with and without the
//! pitcher, handover with and without the helper); serving and pouring without their auxiliary
//! objects, serving with the tray and handover without the helper (its base routed round the
//! tables) feasible through P_path, the path passing `motion`'s independent checker on the
//! densely interpolated path and the collision sweep finding no overlap; pouring with the
//! pitcher and handover with the helper accepted from the third P_path start (the arms tucked
//! between keyframes) after the straight ones fail the check, naming the pair; the clearance
//! rows against
//! the checker and finite differences; objects out of reach reported with their constraint and
//! mode; a direct hand-over from the PR2 to the Panda (both grippers on the object at its
//! switch, from the path's own poses) and E1204 for a hand-over of an object not held; the
//! tray with four items grasped off the centre of its top face; P_seq's third start.

use irs::decide::Strategy;
use irs::lgp::bounds::{run, Bound, Lgp, Settings};
use irs::lgp::skeleton::{skeleton, Constraint, Holder, SkeletonError};
use irs::model::{Instance, Step};
use irs::plan::member::plan_member;
use irs::plan::search::Options;

use crate::common::bundled;

/// The first member of a bundled task and its validated chained plan under `strategy`.
fn planned(task: &str, strategy: Strategy) -> (irs::driver::task::Task, Instance, Vec<Step>) {
    let task_files = bundled(task);
    let instance = task_files.instance().unwrap().clone();
    let planned =
        plan_member(&task_files.lowered.ir, &task_files.lowered.rules, &instance, strategy, &Options::default())
            .unwrap();
    let plan = planned.chained.plan;
    (task_files, instance, plan)
}

/// A bundled task with the member `scenario` names (`n=5,goal_at=dining`), without rules.
fn member(task: &str, scenario: &str) -> (irs::driver::task::Task, Instance) {
    let dir = crate::cli::root().join("domains").join(task);
    let request = irs::driver::task::Request {
        files: Some((dir.join("domain.irsd"), dir.join(format!("{task}.irsp")))),
        rules: vec![],
        scenario: Some(scenario.into()),
        no_rules: true,
    };
    let task = irs::driver::task::load_task(&request).unwrap();
    let instance = task.instance().unwrap().clone();
    (task, instance)
}

/// Small P_path slices keep the debug build fast.
fn settings() -> Settings {
    Settings { steps: 5, ..Settings::default() }
}

fn lgp(task: &str, strategy: Strategy) -> Lgp {
    let (files, instance, plan) = planned(task, strategy);
    run(&files.lowered.ir, &instance, &plan, &settings()).unwrap()
}

/// LGP on the first member's plan at the default 20 slices a step, and the member.
fn lgp_at_20(task: &str, strategy: Strategy) -> (Lgp, Instance) {
    let (files, instance, plan) = planned(task, strategy);
    let result = run(&files.lowered.ir, &instance, &plan, &Settings { steps: 20, ..Settings::default() }).unwrap();
    (result, instance)
}

/// Every bound of a plan feasible, P_pose once per switch and the path through the checker.
fn assert_feasible(result: &Lgp, switches: usize) {
    let bounds: Vec<Bound> = result.reports.iter().map(|r| r.bound).collect();
    let mut expected = vec![Bound::Pose; switches];
    expected.extend([Bound::Seq, Bound::Path]);
    assert_eq!(bounds, expected, "{:?}", result.reports);
    for report in &result.reports {
        assert!(report.feasible && report.violation.is_none(), "{report:?}");
    }
    assert_eq!(result.keyframes.len(), switches);
    let path = result.path.as_ref().unwrap();
    assert!(!path.refined);
    assert_eq!(path.configurations.len(), switches * path.steps);
    // The checker recomputed every constraint on four interpolated points per slice.
    assert!(path.passed(settings().check_tolerance), "{} {:?}", path.checked_max, path.checked_worst);
    // The path starts near the start configuration and ends at the last keyframe's.
    let last = path.configurations.last().unwrap();
    let keyframe = result.keyframes.last().unwrap();
    let gap = last.iter().zip(keyframe).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    assert!(gap < 0.5, "the path ends {gap} from the last keyframe");
    // The collision sweep ran over the dense path and found no two shapes overlapping beyond
    // the tolerance: the clearance terms keep the robot off the furniture.
    assert!(path.collision.as_ref().is_none_or(|c| c.depth <= settings().check_tolerance), "{:?}", path.collision);
}

#[test]
fn the_serving_plan_with_the_tray_has_the_expected_modes() {
    let (files, instance, plan) = planned("serving", Strategy::Always);
    let skeleton = skeleton(&files.lowered.ir, &instance, &plan).unwrap();
    let actions: Vec<&str> = skeleton.switches.iter().map(|s| s.action.as_str()).collect();
    assert_eq!(
        actions,
        ["(pick pr2R obj0)", "(place pr2R obj0 tray)", "(pick pr2R tray)", "(carry pr2R tray kitchen_counter_goal)"]
    );
    let s = |x: &str| x.to_string();
    assert_eq!(skeleton.switches[0].constraints, [Constraint::Grasp { gripper: s("pr2R"), object: s("obj0") }]);
    assert_eq!(
        skeleton.switches[3].constraints,
        [
            Constraint::Release { gripper: s("pr2R"), object: s("tray") },
            Constraint::RestOn { object: s("tray"), support: s("kitchen_counter_goal") }
        ]
    );
    // The modes: obj0 on the gripper, then on the tray; the tray on the gripper, then on the goal.
    let holders: Vec<(Holder, Holder)> =
        skeleton.switches.iter().map(|sw| (sw.mode.holder("obj0").clone(), sw.mode.holder("tray").clone())).collect();
    assert_eq!(
        holders,
        [
            (Holder::Gripper(s("pr2R")), Holder::Scene),
            (Holder::Support(s("tray")), Holder::Scene),
            (Holder::Support(s("tray")), Holder::Gripper(s("pr2R"))),
            (Holder::Support(s("tray")), Holder::Support(s("kitchen_counter_goal"))),
        ]
    );
    assert_eq!(skeleton.initial.holder("obj0"), &Holder::Scene);
}

#[test]
fn serving_without_the_tray_is_feasible_to_the_checked_path() {
    assert_feasible(&lgp("serving", Strategy::Never), 2);
}

#[test]
fn serving_with_the_tray_grasps_it_from_above_and_is_feasible_to_the_checked_path() {
    // The free grasp of the thin tray keeps the hand in the counter under it; P_pose's second
    // start, the top grasp, clears it (docs/dev/lgp.md, "Second starts"). At 5 slices a step
    // the interpolation between slices still grazes by 2 mm, so this path has the default 20.
    let (result, _) = lgp_at_20("serving", Strategy::Always);
    assert_feasible(&result, 4);
    assert_eq!(result.skeleton.switches[2].mode.holder("tray"), &Holder::Gripper("pr2R".into()));
    // The tray's grasp: the gripper's z axis (the PR2's points back along the approach) up,
    // so the hand comes down onto the tray.
    let grasp = result.fixed[2].grasp.expect("the tray's grasp");
    let tray_z_in_gripper = grasp.rotation * nalgebra::Vector3::z();
    assert!(tray_z_in_gripper.z > 0.999, "{tray_z_in_gripper:?}");
}

#[test]
fn pouring_with_the_pitcher_pours_on_a_checked_path_started_with_the_arms_tucked() {
    // Every switch alone and every keyframe jointly are feasible (the support hand's reach and
    // the pitcher picked again from the water source included). From the straight start the
    // left arm, reaching glass0, sweeps through the right arm holding the pitcher between
    // slices, refined too; the third attempt starts with both arms tucked between keyframes
    // and passes the check.
    let (result, _) = lgp_at_20("pouring", Strategy::Always);
    let actions: Vec<&str> = result.skeleton.switches.iter().map(|s| s.action.as_str()).collect();
    assert_eq!(
        actions,
        [
            "(pick pr2R pitcher)",
            "(fill pr2R pitcher water_source)",
            "(pick pr2R pitcher)",
            "(reach pr2L glass0)",
            "(pour pr2L pr2R glass0 pitcher)"
        ]
    );
    assert_tucked_path_accepted(&result, 5);
}

/// P_pose for every switch and P_seq feasible; P_path from the straight start rejected by the
/// check at 20 and at 40 slices a step, and accepted from the tucked start at 40.
fn assert_tucked_path_accepted(result: &Lgp, switches: usize) {
    let bounds: Vec<(Bound, usize, bool)> = result.reports.iter().map(|r| (r.bound, r.slices, r.feasible)).collect();
    let mut expected = vec![(Bound::Pose, 2, true); switches];
    expected.extend([
        (Bound::Seq, switches, true),
        (Bound::Path, 20 * switches, false),
        (Bound::Path, 40 * switches, false),
        (Bound::Path, 40 * switches, true),
    ]);
    assert_eq!(bounds, expected, "{:?}", result.reports);
    assert_eq!(result.rejected(), None);
    let path = result.path.as_ref().unwrap();
    assert!(path.refined && path.steps == 40, "{} {}", path.refined, path.steps);
    assert!(path.passed(settings().check_tolerance), "{} {:?}", path.checked_max, path.checked_worst);
    assert!(path.collision.as_ref().is_none_or(|c| c.depth <= settings().check_tolerance), "{:?}", path.collision);
}

#[test]
fn handover_without_the_helper_drives_round_the_tables_to_the_checked_path() {
    // The place's first P_pose leaves the torso 0.2 m inside the helper's table and is solved
    // again from a base standoff round the goal stand (lgp/standoff.rs); the base's straight
    // line from its start to obj0 runs through the obstacle table and the helper's, and P_path
    // starts from the route round them (lgp/route.rs). 20 slices a step: at 5 the straight
    // lines between slices cut the route's corners through the obstacle table.
    let (result, instance) = lgp_at_20("handover", Strategy::Never);
    assert!(result.skeleton.switches[1].action.starts_with("(place pr2R obj0 goal_area"), "{:?}", result.skeleton);
    assert_feasible(&result, 2);
    // Between y = -0.5 and 0.5 the obstacle table (x 0.05..0.95) and the helper's (x 1..3)
    // leave 5 cm gaps and the wall stands at x 3.05: the base can only pass west of x 0.05.
    let frames = irs::geom::frames::Frames::new(&instance).unwrap();
    let (x, y) = (frames.variable_index("pr2.base_x").unwrap(), frames.variable_index("pr2.base_y").unwrap());
    let path = result.path.as_ref().unwrap();
    let crossing: Vec<[f64; 2]> =
        path.configurations[..path.steps].iter().filter(|q| q[y].abs() < 0.5).map(|q| [q[x], q[y]]).collect();
    assert!(!crossing.is_empty(), "the first step crosses y = 0");
    assert!(crossing.iter().all(|p| p[0] < 0.05), "{crossing:?}");
}

#[test]
fn handover_with_the_helper_passes_the_check_from_the_arms_tucked() {
    // Every switch alone is feasible, and all keyframes jointly from P_seq's second start (the
    // clearance on from the P_pose solutions: the free solve pulled the place on the helper's
    // table into it). The Panda's place on the goal area folds its arm back over its base:
    // straight from its hand-over pick, the path sweeps the gripper into the wall behind it
    // (the check's finding names the pair); with the arm tucked on the way it passes.
    let (result, _) = lgp_at_20("handover", Strategy::Always);
    assert!(result.skeleton.switches[1].action.starts_with("(place pr2R obj0 table_panda"), "{:?}", result.skeleton);
    assert_tucked_path_accepted(&result, 4);
    let straight = result.reports.iter().rfind(|r| r.bound == Bound::Path && !r.feasible).unwrap();
    let contact = straight.contact.as_ref().unwrap();
    let pair = [contact.a.as_str(), contact.b.as_str()];
    assert!(pair.contains(&"wall_1") && pair.iter().any(|f| f.starts_with("panda")), "{contact:?}");
    assert!(contact.depth > settings().check_tolerance, "{contact:?}");
}

#[test]
fn the_clearance_rows_agree_with_the_checker_and_finite_differences() {
    use irs::motion::check::check;
    use irs::motion::nlp::{Nlp, Values};
    let (problem, pairs) = serving_clearance(1, |clearance| clearance);
    // The PR2 driven next to the kitchen counter with its torso raised: some pairs near, some
    // penetrating, most far.
    let mut x = problem.initial();
    let index = |name: &str| problem.active.iter().position(|&v| problem.frames.variables[v].name == name).unwrap();
    x[index("pr2.base_x")] = 2.4;
    x[index("pr2.base_theta")] = 0.3;
    x[index("pr2.torso_lift")] = 0.2;
    let nlp = Nlp::new(&problem);
    let mut values = Values::default();
    nlp.eval(&x, true, &mut values);
    let checked = check(&problem, &problem.configurations(&x));
    let worst = values.value.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    assert!((worst.max(0.0) - checked.ineq_max).abs() < 1e-9, "{worst} {}", checked.ineq_max);
    let near = values.value.iter().filter(|v| **v > 0.01 - 0.25).count();
    assert!(near > 0 && near < pairs.len(), "{near} of {}", pairs.len());
    assert!(worst > 0.0, "a pair penetrates: {worst}");
    assert_rows_match_differences(&nlp, &values, &x);
}

/// Serving's first member's scene over `slices` slices with one term over all of them: every
/// collision pair's clearance (margin 0.01, range 0.25), wrapped by `wrap`; and the pairs.
fn serving_clearance(
    slices: usize,
    wrap: impl Fn(irs::motion::Feature) -> irs::motion::Feature,
) -> (irs::motion::Problem, Vec<(usize, usize)>) {
    use irs::motion::{Feature, Kind, Problem, Term};
    let (_, instance, _) = planned("serving", Strategy::Never);
    let mut problem = Problem::new(irs::geom::frames::Frames::new(&instance).unwrap(), slices, 1.0);
    let pairs = problem.collisions.pairs.clone();
    let clearance = Feature::Clearance { pairs: pairs.clone(), margin: 0.01, range: 0.25 };
    problem.add(Term::new("clearance", wrap(clearance), Kind::Inequal)).unwrap();
    (problem, pairs)
}

/// Central differences of every clearance row that is not clipped (margin 0.01, range 0.25)
/// against its Jacobian blocks, over every optimised value.
fn assert_rows_match_differences(nlp: &irs::motion::nlp::Nlp<'_>, values: &irs::motion::nlp::Values, x: &[f64]) {
    let h = 1e-6;
    let columns = nlp.problem.active.len();
    for column in 0..x.len() {
        let (mut plus, mut minus) = (x.to_vec(), x.to_vec());
        plus[column] += h;
        minus[column] -= h;
        let (mut vp, mut vm) = (irs::motion::nlp::Values::default(), irs::motion::nlp::Values::default());
        nlp.eval(&plus, false, &mut vp);
        nlp.eval(&minus, false, &mut vm);
        for row in 0..values.value.len() {
            if values.value[row] <= 0.01 - 0.25 + 1e-3 {
                continue;
            }
            let layout = nlp.rows[row];
            let fd = (vp.value[row] - vm.value[row]) / (2.0 * h);
            // A row's blocks are the slices `first .. first + blocks`.
            let block = (column / columns).checked_sub(layout.first).filter(|b| *b < layout.blocks);
            let analytic = block.map_or(0.0, |b| nlp.row_jacobian(values, row)[b * columns + column % columns]);
            assert!((fd - analytic).abs() < 1e-4 * (1.0 + fd.abs()), "row {row} column {column}: {fd} vs {analytic}");
        }
    }
}

#[test]
fn pouring_without_the_pitcher_is_feasible_to_the_checked_path() {
    assert_feasible(&lgp("pouring", Strategy::Never), 2);
}

/// The plan of `task`'s first member without its auxiliary object, with `object` moved 3.5 m
/// up (floating 3 m above its support, out of the PR2's reach), rejected by P_pose of its
/// first switch, the pick, with the grasp's term at the keyframe.
fn assert_out_of_reach(task: &str, object: &str) {
    let (files, mut instance, plan) = planned(task, Strategy::Never);
    let body = instance.bodies.iter_mut().find(|b| b.name == object).unwrap();
    body.position[2] = 3.5;
    let result = run(&files.lowered.ir, &instance, &plan, &settings()).unwrap();
    assert_eq!(result.reports.len(), 1, "the cheapest bound rejects the plan: {:?}", result.reports);
    let rejected = result.rejected().unwrap();
    assert_eq!((rejected.bound, rejected.switch), (Bound::Pose, Some(0)));
    let violation = rejected.violation.as_ref().unwrap();
    let grasp = format!("(pick pr2R {object}) grasp(pr2R, {object}): touch");
    assert!(violation.term.starts_with(&grasp), "{violation:?}");
    assert_eq!(violation.slice, 1);
    assert!(violation.amount > 0.1, "{violation:?}");
    // The mode the failed switch would enter: the object on the gripper.
    assert_eq!(result.skeleton.switches[0].mode.holder(object), &Holder::Gripper("pr2R".into()));
    assert!(result.keyframes.is_empty() && result.path.is_none());
}

#[test]
fn an_object_out_of_reach_is_reported_with_its_constraint_and_mode() {
    assert_out_of_reach("serving", "obj0");
}

#[test]
fn a_glass_out_of_reach_is_reported_with_its_constraint_and_mode() {
    assert_out_of_reach("pouring", "glass0");
}

#[test]
fn a_path_the_checker_rejects_is_refined_then_started_tucked_then_reported() {
    // A checker tolerance of 0 rejects every path (the solver stops near 1e-5): the path is
    // solved again on twice the slices, then on those from the arms tucked, then reported as
    // it is, rejected.
    let (files, instance, plan) = planned("serving", Strategy::Never);
    let strict = Settings { check_tolerance: 0.0, ..settings() };
    let result = run(&files.lowered.ir, &instance, &plan, &strict).unwrap();
    let paths: Vec<(usize, bool)> =
        result.reports.iter().filter(|r| r.bound == Bound::Path).map(|r| (r.slices, r.feasible)).collect();
    assert_eq!(paths, [(10, false), (20, false), (20, false)]);
    let path = result.path.as_ref().unwrap();
    assert!(path.refined && path.steps == 10 && path.configurations.len() == 20);
    assert!(!path.passed(0.0) && path.checked_worst.is_some());
    assert_eq!(result.rejected().map(|r| r.bound), Some(Bound::Path));
}

#[test]
fn a_step_of_another_domain_has_no_skeleton() {
    let (files, instance, _) = planned("serving", Strategy::Never);
    let step = Step { action: "teleport".into(), args: vec!["pr2R".into()] };
    let failure = skeleton(&files.lowered.ir, &instance, &[step]).unwrap_err();
    assert_eq!(failure, SkeletonError::UnknownAction { step: 0, action: "(teleport pr2R)".into() });
    assert_eq!(failure.code().code, "E1201");
    let step = Step { action: "pick".into(), args: vec!["pr2R".into(), "ghost".into(), "kitchen_counter".into()] };
    let failure = skeleton(&files.lowered.ir, &instance, &[step]).unwrap_err();
    assert_eq!(failure.code().code, "E1202");
}

#[test]
fn the_halfway_clearance_rows_agree_with_the_checker_and_finite_differences() {
    // Feature::Midway: the clearance at the configuration halfway between two slices, half its
    // Jacobian on each. The PR2 driven towards the counter between slice 0 and slice 1, its
    // torso raised: halfway it is where the test above has it penetrate.
    use irs::motion::check::check;
    use irs::motion::nlp::{Nlp, Values};
    use irs::motion::Feature;
    let (problem, pairs) = serving_clearance(2, |clearance| Feature::Midway(Box::new(clearance)));
    assert_eq!(problem.terms[0].order, 1, "a halfway term reads two slices");
    let columns = problem.active.len();
    let index = |name: &str| problem.active.iter().position(|&v| problem.frames.variables[v].name == name).unwrap();
    let mut x = problem.initial();
    for (slice, base_x, theta) in [(0, 2.0, 0.2), (1, 2.8, 0.4)] {
        x[slice * columns + index("pr2.base_x")] = base_x;
        x[slice * columns + index("pr2.base_theta")] = theta;
        x[slice * columns + index("pr2.torso_lift")] = 0.2;
    }
    let nlp = Nlp::new(&problem);
    let mut values = Values::default();
    nlp.eval(&x, true, &mut values);
    assert_eq!(values.value.len(), 2 * pairs.len());
    // The checker's halfway values (its own forward kinematics and parry queries).
    let checked = check(&problem, &problem.configurations(&x));
    let worst = values.value.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    assert!(worst > 0.0, "the halfway configuration penetrates: {worst}");
    assert!((worst - checked.ineq_max).abs() < 1e-9, "{worst} {}", checked.ineq_max);
    // Slice 1's rows read slices 0 and 1; slice 0's read slice 0 (the start is fixed).
    assert_eq!((nlp.rows[pairs.len()].first, nlp.rows[pairs.len()].blocks), (0, 2));
    assert_eq!((nlp.rows[0].first, nlp.rows[0].blocks), (0, 1));
    assert_rows_match_differences(&nlp, &values, &x);
}

#[test]
fn a_free_spot_is_clear_of_the_bodies_on_the_support_and_nearest_first() {
    use irs::geom::frames::Frames;
    use irs::lgp::placement::{free_spots, Wanted};
    use irs::motion::Problem;
    // Serving's first member: obj0 and the tray on the kitchen counter. Spots for obj0 near the
    // tray's centre keep obj0's disc (its half diagonal, 5.7 cm, plus 1 cm) off the tray.
    let (_, instance, _) = planned("serving", Strategy::Never);
    let frames = Frames::new(&instance).unwrap();
    let problem = Problem::new(frames, 1, 1.0);
    let mut poses = problem.frames.pose_buffer();
    problem.frames.forward(&problem.start, &mut poses);
    let (obj0, counter, tray) =
        (problem.frame("obj0").unwrap(), problem.frame("kitchen_counter").unwrap(), problem.frame("tray").unwrap());
    let centre = poses[tray].translation.vector;
    let wanted = Wanted { near: [centre.x, centre.y], margin: 0.02, clearance: 0.01, count: 3, separation: 0.1 };
    let spots = free_spots(&problem, &poses, obj0, counter, &wanted);
    assert_eq!(spots.len(), 3);
    let radius = 0.04_f64.hypot(0.04) + 0.01;
    for spot in &spots {
        // Outside the tray's 0.4 m square grown by the disc, on the counter's top (z 0.65),
        // the item's centre half its 0.15 m height above it.
        let (dx, dy) = ((spot[0] - centre.x).abs() - 0.2, (spot[1] - centre.y).abs() - 0.2);
        assert!(dx.max(0.0).hypot(dy.max(0.0)) > radius, "{spot:?} on the tray");
        assert!((spot[2] - (0.65 + 0.075)).abs() < 1e-9, "{spot:?}");
        assert!((spot[0] - 3.0).abs() <= 0.5 - 0.02 + 1e-9 && spot[1].abs() <= 1.5 - 0.02 + 1e-9, "{spot:?}");
    }
    // Nearest first, at least 0.1 m apart, and the nearest within a grid step of the tray's
    // grown edge.
    let distance = |s: &[f64; 3]| (s[0] - centre.x).hypot(s[1] - centre.y);
    assert!(spots.windows(2).all(|w| distance(&w[0]) <= distance(&w[1])), "{spots:?}");
    assert!((spots[0][0] - spots[1][0]).hypot(spots[0][1] - spots[1][1]) >= 0.1);
    assert!(distance(&spots[0]) < 0.2 + radius + 0.02, "{spots:?}");
    // The same call gives the same spots.
    assert_eq!(spots, free_spots(&problem, &poses, obj0, counter, &wanted));
}

#[test]
fn a_refined_path_that_passes_the_checker_is_no_rejection() {
    // `run` ends at its first infeasible bound except P_path's first solve: when the
    // refinement passes, the plan is not rejected.
    let mut result = lgp("serving", Strategy::Never);
    let passed = result.reports.last().cloned().unwrap();
    assert_eq!((passed.bound, passed.feasible), (Bound::Path, true));
    let first = irs::lgp::BoundReport { feasible: false, ..passed.clone() };
    result.reports.insert(result.reports.len() - 1, first);
    assert_eq!(result.rejected(), None);
    result.reports.pop();
    assert_eq!(result.rejected().map(|r| (r.bound, r.feasible)), Some((Bound::Path, false)));
}

/// The bundled handover domain without its auxiliary object and with a direct hand-over: the
/// PR2 gives an item it holds to the Panda's gripper.
pub fn given_domain() -> String {
    let domain = std::fs::read_to_string(crate::cli::root().join("domains/handover/domain.irsd")).unwrap();
    let auxiliary = domain.find("auxiliary helper").unwrap();
    let end = auxiliary + domain[auxiliary..].find("share handover_pick\n").unwrap() + "share handover_pick\n".len();
    let give = "action give(g: gripper, h: helper_gripper, o: item)\n  pre holding(g, o) and not busy(h)\n  \
                eff not holding(g, o), not busy(g), holding(h, o), busy(h)\n  motion hand-over(g, h, o)\n  \
                effort hand\n";
    format!("{}{give}", &domain[..auxiliary]) + &domain[end..]
}

/// The bundled handover scenes, the goal `goal` instead of the items on the goal area.
pub fn given_problem(goal: &str) -> String {
    let problem = std::fs::read_to_string(crate::cli::root().join("domains/handover/handover.irsp")).unwrap();
    let line = problem.lines().find(|l| l.starts_with("goal ")).unwrap();
    problem.replace(line, goal)
}

/// Steps written as the plan prints them, one per line.
fn steps_of(steps: &[&str]) -> Vec<Step> {
    irs::plan::validate::parse_plan(&steps.join("\n")).unwrap()
}

#[test]
fn a_hand_over_puts_both_grippers_on_the_object_at_its_switch_and_the_taker_carries_it_on() {
    // Member `objects_at=s`: obj0 on the south table. The PR2 picks it, drives to the helper's
    // table and hands it to the Panda, which puts it on the goal area.
    let (_, lowered) = crate::common::lower_text(&given_domain(), &given_problem("goal on(goal_area, obj0)"));
    let (instance, _) = lowered.problems[0].build(1).unwrap();
    let plan =
        steps_of(&["(pick pr2R obj0)", "(give pr2R panda_gripper obj0)", "(place panda_gripper obj0 goal_area)"]);
    irs::plan::validate::validate(&lowered.ir, &instance, &plan).unwrap();
    let result = run(&lowered.ir, &instance, &plan, &settings()).unwrap();
    eprintln!(
        "DEBUG grasp {:?}",
        result
            .fixed
            .get(1)
            .map(|f| f.grasp.map(|g| (g.inverse().translation.vector, g.inverse().rotation.to_rotation_matrix())))
    );
    eprintln!(
        "DEBUG pick {:?}",
        result
            .fixed
            .first()
            .map(|f| f.grasp.map(|g| (g.inverse().translation.vector, g.inverse().rotation.to_rotation_matrix())))
    );
    let hand_over = &result.skeleton.switches[1];
    assert_eq!(
        hand_over.constraints,
        [Constraint::HandOver { giver: "pr2R".into(), taker: "panda_gripper".into(), object: "obj0".into() }]
    );
    assert_eq!(hand_over.mode.holder("obj0"), &Holder::Gripper("panda_gripper".into()));
    assert_feasible(&result, 3);
    // Held against the path's own poses, not the optimiser's terms: at the hand-over's keyframe
    // the object where the PR2 holds it at its pick's grasp is where the Panda holds it at its
    // own, so both grippers are on it; the Panda's grasp is below the PR2's.
    let frames = irs::geom::frames::Frames::new(&instance).unwrap();
    let path = result.path.as_ref().unwrap();
    let mut poses = frames.pose_buffer();
    frames.forward(&path.configurations[2 * path.steps - 1], &mut poses);
    let index = |name: &str| frames.frame_index(name).unwrap();
    let (held, grasp) = (result.fixed[1].held.unwrap(), result.fixed[1].grasp.unwrap());
    assert_eq!(Some(held), result.fixed[0].grasp, "the giver holds it at its pick's grasp");
    let by_giver = poses[index("pr2R")] * held;
    let by_taker = poses[index("panda_gripper")] * grasp;
    let apart = (by_giver.translation.vector - by_taker.translation.vector).norm();
    assert!(apart < 2e-3, "the two grippers hold obj0 {apart} m apart");
    assert!(by_giver.rotation.angle_to(&by_taker.rotation) < 2e-3);
    // The Panda's origin on obj0's axis within the middle half of its height (obj0 is 0.15 m
    // tall), below the PR2's at the top face's centre.
    let taker_in_object = grasp.inverse().translation.vector;
    assert!(taker_in_object.xy().norm() < 2e-3 && taker_in_object.z.abs() <= 0.0375 + 1e-3, "{taker_in_object:?}");
    assert!(held.inverse().translation.vector.z > taker_in_object.z);
    // The Panda's place lets go of obj0 at the grasp it took it at.
    assert_eq!(result.fixed[2].held, Some(grasp));
}

#[test]
fn a_hand_over_of_an_object_the_giver_does_not_hold_has_no_skeleton() {
    let (_, lowered) = crate::common::lower_text(&given_domain(), &given_problem("goal on(goal_area, obj0)"));
    let (instance, _) = lowered.problems[0].build(1).unwrap();
    let failure = skeleton(&lowered.ir, &instance, &steps_of(&["(give pr2R panda_gripper obj0)"])).unwrap_err();
    assert_eq!(failure.code().code, "E1204");
    assert_eq!(
        failure.to_string(),
        "step 0 `(give pr2R panda_gripper obj0)`: `pr2R` lets go of `obj0`, which it does not hold there \
         (where the scene puts it)"
    );
}

#[test]
fn a_release_without_a_rest_on_has_no_skeleton() {
    let drop = "action drop(g: gripper, o: item)\n  pre holding(g, o)\n  eff not holding(g, o), not busy(g)\n  \
                motion release(g, o)\n";
    let domain = given_domain() + drop;
    let (_, lowered) = crate::common::lower_text(&domain, &given_problem("goal on(goal_area, obj0)"));
    let (instance, _) = lowered.problems[0].build(1).unwrap();
    let plan = steps_of(&["(pick pr2R obj0)", "(drop pr2R obj0)"]);
    let failure = skeleton(&lowered.ir, &instance, &plan).unwrap_err();
    assert_eq!(failure, SkeletonError::Unsupported { step: 1, action: "(drop pr2R obj0)".into(), kind: "release" });
    assert_eq!(failure.code().code, "E1203");
}

#[test]
fn a_tray_with_items_round_its_centre_is_grasped_by_a_free_part_of_its_top_face() {
    // Serving with five items and the tray: the plan with four on the tray and obj0 served by
    // hand, which `irsc plan --motion` accepts after the plan with all five on the tray
    // (docs/benchmarks.md). The items cover the centre of the tray's top face, and the last of
    // P_pose's second starts grasps it from above off the centre (lgp/bounds.rs, `Grip::Face`).
    let (task, instance) = member("serving", "n=5,goal_at=dining,tray_at=counter");
    let mut texts: Vec<String> =
        (0..5).flat_map(|i| [format!("(pick pr2R obj{i})"), format!("(place pr2R obj{i} tray)")]).collect();
    texts.extend(
        ["(pick pr2R obj0)", "(place pr2R obj0 dining_goal)", "(pick pr2R tray)", "(carry pr2R tray dining_goal)"]
            .map(String::from),
    );
    let steps = |texts: &[String]| steps_of(&texts.iter().map(String::as_str).collect::<Vec<_>>());
    let four = steps(&texts);
    irs::plan::validate::validate(&task.lowered.ir, &instance, &four).unwrap();
    let result = run(&task.lowered.ir, &instance, &four, &settings()).unwrap();
    let poses: Vec<&irs::lgp::BoundReport> = result.reports.iter().filter(|r| r.bound == Bound::Pose).collect();
    assert_eq!(poses.len(), 14);
    assert!(poses.iter().all(|r| r.feasible), "{:?}", result.reports);
    // The gripper on the tray's top face (0.04 thick), off its centre.
    let gripper_in_tray = result.fixed[12].grasp.unwrap().inverse().translation.vector;
    assert!((gripper_in_tray.z - 0.02).abs() < 2e-3, "{gripper_in_tray:?}");
    assert!(gripper_in_tray.xy().norm() > 0.05, "{gripper_in_tray:?}");
    assert!(gripper_in_tray.x.abs().max(gripper_in_tray.y.abs()) <= 0.18 + 2e-3, "{gripper_in_tray:?}");
}

#[test]
fn a_joint_solve_stalled_at_the_default_penalty_cap_is_solved_again_with_a_higher_one() {
    // Pouring with the pitcher, `glasses_at=t1,jug_at=t2`: every switch alone is feasible, and
    // jointly the left hand's reach of glass0 stops 0.7 mm short beside the right arm holding
    // the pitcher, from the first and the second start alike, the multiplier updates stalled at
    // the solver's cap of 1e4; P_seq's third start, the cap at 1e6, reaches it.
    let (task, instance) = member("pouring", "glasses_at=t1,jug_at=t2");
    let plan =
        plan_member(&task.lowered.ir, &[], &instance, Strategy::Always, &Options::default()).unwrap().chained.plan;
    let actions: Vec<String> = plan.iter().map(Step::text).collect();
    assert_eq!(actions.last().map(String::as_str), Some("(pour pr2L pr2R glass0 pitcher)"));
    let result = run(&task.lowered.ir, &instance, &plan, &settings()).unwrap();
    let seq = result.reports.iter().find(|r| r.bound == Bound::Seq).unwrap();
    assert!(seq.feasible && seq.violation.is_none(), "{:?}", result.reports);
    assert_eq!(result.keyframes.len(), plan.len());
}
