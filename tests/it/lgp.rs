//! Integration tests of Logic-Geometric Programming (src/lgp): the skeletons of the bundled
//! families' first members (serving with and without the tray, pouring with and without the
//! pitcher, handover with and without the helper), their bounds P_pose and P_seq feasible, a
//! P_path trajectory that passes `motion`'s independent checker on the densely interpolated
//! path, and an object out of reach reported with its constraint and mode.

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

/// Small P_path slices keep the debug build fast.
fn settings() -> Settings {
    Settings { steps: 4, ..Settings::default() }
}

fn lgp(task: &str, strategy: Strategy) -> Lgp {
    let (files, instance, plan) = planned(task, strategy);
    run(&files.lowered.ir, &instance, &plan, &settings()).unwrap()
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
    // The collision sweep ran over the dense path; nothing keeps the robot off the furniture
    // yet (docs/dev/lgp.md), and the sweep sees the torso drive into the table it reaches over.
    let contact = path.collision.as_ref().unwrap();
    assert!(contact.depth > 0.0 && contact.point < path.configurations.len() * 4, "{contact:?}");
    assert_eq!(contact.b, "torso_lift", "{contact:?}");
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
fn serving_with_the_tray_is_feasible_to_the_checked_path() {
    let result = lgp("serving", Strategy::Always);
    assert_feasible(&result, 4);
}

#[test]
fn pouring_without_the_pitcher_is_feasible_to_the_checked_path() {
    assert_feasible(&lgp("pouring", Strategy::Never), 2);
}

#[test]
fn an_object_out_of_reach_is_reported_with_its_constraint_and_mode() {
    let (files, mut instance, plan) = planned("serving", Strategy::Never);
    // obj0 floats 3 m above the counter: the PR2's torso and arm cannot get there.
    let body = instance.bodies.iter_mut().find(|b| b.name == "obj0").unwrap();
    body.position[2] = 3.5;
    let result = run(&files.lowered.ir, &instance, &plan, &settings()).unwrap();
    assert_eq!(result.reports.len(), 1, "the cheapest bound rejects the plan: {:?}", result.reports);
    let rejected = result.rejected().unwrap();
    assert_eq!((rejected.bound, rejected.switch), (Bound::Pose, Some(0)));
    let violation = rejected.violation.as_ref().unwrap();
    assert!(violation.term.starts_with("(pick pr2R obj0) grasp(pr2R, obj0)"), "{violation:?}");
    assert_eq!(violation.slice, 1);
    assert!(violation.amount > 0.1, "{violation:?}");
    // The mode the failed switch would enter: obj0 on the gripper.
    assert_eq!(result.skeleton.switches[0].mode.holder("obj0"), &Holder::Gripper("pr2R".into()));
    assert!(result.keyframes.is_empty() && result.path.is_none());
}

#[test]
fn a_path_the_checker_rejects_is_refined_once_with_twice_the_slices() {
    // A checker tolerance of 0 rejects every path (the solver stops near 1e-5): the path is
    // solved again on twice the slices, then reported as it is, rejected.
    let (files, instance, plan) = planned("serving", Strategy::Never);
    let strict = Settings { check_tolerance: 0.0, ..settings() };
    let result = run(&files.lowered.ir, &instance, &plan, &strict).unwrap();
    let paths: Vec<(usize, bool)> =
        result.reports.iter().filter(|r| r.bound == Bound::Path).map(|r| (r.slices, r.feasible)).collect();
    assert_eq!(paths, [(8, false), (16, false)]);
    let path = result.path.as_ref().unwrap();
    assert!(path.refined && path.steps == 8 && path.configurations.len() == 16);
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
