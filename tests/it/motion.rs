//! Integration tests of the trajectory optimiser (src/motion): every feature's Jacobian and the
//! NLP's finite-difference rows against central finite differences, a quadratic with linear
//! constraints against its closed form, IK of the Panda and the PR2 arm to reachable and
//! unreachable targets, a two-keyframe pick-and-place, a 40-slice path around an obstacle, the
//! work's growth in T and bit-for-bit determinism; every solve is held against the independent
//! checker (src/motion/check.rs).

use nalgebra::{Isometry3, Translation3, UnitQuaternion};
use proptest::prelude::*;

use irs::geom::collision::Collisions;
use irs::geom::frames::Frames;
use irs::geom::kinematics::Pose;
use irs::model::{Base, BaseKind, Collision, Instance, Joint, JointKind, Robot, Shape};
use irs::motion::check::check;
use irs::motion::feature::{At, Scratch};
use irs::motion::nlp::{Nlp, Values};
use irs::motion::spec::Spec;
use irs::motion::{solve, Feature, Kind, Options, Problem, ProblemError, Report, Term, Termination};

use crate::common::{bundled, Built};
use crate::geom::{body, scene};

fn member(task: &str) -> Instance {
    Built::instances(&bundled(task).lowered.problems[0]).remove(0)
}

fn frames(task: &str) -> Frames {
    Frames::new(&member(task)).unwrap()
}

/// A disc robot on a planar base (a sphere of radius 0.1 at 0.2 height) with two unlimited
/// prismatic joints that carry nothing: a robot whose features are easy to compute by hand.
fn disc(at: [f64; 3]) -> Robot {
    let slide = |name: &str, axis: [f64; 3]| Joint {
        name: name.into(),
        kind: JointKind::Prismatic,
        parent: "base".into(),
        origin: [0.0; 3],
        rpy_deg: [0.0; 3],
        axis,
        limits: None,
        link: None,
    };
    Robot {
        name: "disc".into(),
        base: Base {
            kind: BaseKind::Planar,
            position: at,
            yaw_deg: 0.0,
            link: Some(Collision { shape: Shape::Sphere { radius: 0.1 }, origin: [0.0, 0.0, 0.2], rpy_deg: [0.0; 3] }),
        },
        joints: vec![slide("u", [1.0, 0.0, 0.0]), slide("v", [0.0, 1.0, 0.0])],
        grippers: Vec::new(),
        start: Vec::new(),
        span: Default::default(),
    }
}

fn checked_against_report(problem: &Problem, report: &Report) {
    checked_within(problem, report, 0.0);
}

/// The checker against the report to 1e-9 relative, plus `slack` absolute: parry's `distance`
/// (the checker's) and its `closest_points` (the optimiser's) are separate GJK runs whose
/// results differ by up to about 1e-4 m between boxes, so terms on distances get that much.
fn checked_within(problem: &Problem, report: &Report, slack: f64) {
    let checked = check(problem, &report.trajectory);
    let close = |a: f64, b: f64| (a - b).abs() <= slack + 1e-9 * (1.0 + a.abs().max(b.abs()));
    assert!(close(checked.cost, report.summary.cost), "cost: checker {} report {}", checked.cost, report.summary.cost);
    assert!(close(checked.eq_max, report.summary.eq_max), "eq: {} vs {}", checked.eq_max, report.summary.eq_max);
    assert!(
        close(checked.ineq_max, report.summary.ineq_max),
        "ineq: {} vs {}",
        checked.ineq_max,
        report.summary.ineq_max
    );
    for (c, r) in checked.terms.iter().zip(&report.summary.terms) {
        assert_eq!(c.term, r.term);
        assert!(close(c.amount, r.amount), "term {}: checker {} report {}", c.term, c.amount, r.amount);
    }
}

// ---------------------------------------------------------------------------------------------
// Features against central finite differences.

/// Checks one feature's Jacobian at `q` (whole configuration) against central differences of
/// its value in the active variables.
fn check_feature(problem: &Problem, tree: &Frames, feature: &Feature, q: &[f64]) -> Result<(), TestCaseError> {
    let dim = feature.dim(tree, &problem.active);
    let columns = problem.active.len();
    let mut scratch = Scratch::new(tree.variables.len());
    let eval = |q: &[f64], scratch: &mut Scratch| {
        let mut poses = tree.pose_buffer();
        tree.forward(q, &mut poses);
        let at = At { frames: tree, collisions: &problem.collisions, poses: &poses, q, active: &problem.active };
        let mut value = vec![0.0; dim];
        let mut jac = vec![0.0; dim * columns];
        feature.eval(&at, scratch, &mut value, &mut jac);
        (value, jac)
    };
    let (_, jac) = eval(q, &mut scratch);
    let h = 1e-6;
    for (column, &var) in problem.active.iter().enumerate() {
        let (mut plus, mut minus) = (q.to_vec(), q.to_vec());
        plus[var] += h;
        minus[var] -= h;
        let (vp, _) = eval(&plus, &mut scratch);
        let (vm, _) = eval(&minus, &mut scratch);
        for row in 0..dim {
            let numeric = (vp[row] - vm[row]) / (2.0 * h);
            let analytic = jac[row * columns + column];
            prop_assert!(
                (numeric - analytic).abs() <= 1e-5 * (1.0 + numeric.abs()),
                "{feature:?} row {row} column {column}: analytic {analytic}, numeric {numeric}"
            );
        }
    }
    Ok(())
}

/// The serving scene's PR2 with its base, torso and right arm active, obj0 riding on the
/// gripper at a small offset (so relative features see a moving object), and every feature.
fn serving_features() -> (Problem, Frames, Vec<Feature>) {
    let mut problem = Problem::new(frames("serving"), 1, 1.0);
    let names: Vec<String> = problem.frames.variables.iter().map(|v| v.name.clone()).collect();
    let names: Vec<&str> = names.iter().map(String::as_str).collect();
    problem.activate(&names).unwrap();
    let f = |name: &str| problem.frame(name).unwrap();
    let (gripper, obj, counter, elbow) = (f("pr2R"), f("obj0"), f("kitchen_counter"), f("r_elbow_flex"));
    let mut tree = problem.frames.clone();
    let mut poses = tree.pose_buffer();
    tree.forward(&problem.start, &mut poses);
    poses[obj] = poses[gripper] * Isometry3::from_parts(Translation3::new(0.05, 0.0, 0.1), UnitQuaternion::identity());
    assert!(tree.attach(obj, Some(gripper), &poses));
    let features = vec![
        Feature::Position { frame: gripper, relative_to: None },
        Feature::Position { frame: gripper, relative_to: Some(elbow) },
        Feature::Position { frame: obj, relative_to: Some(counter) },
        Feature::Orientation { frame: gripper, relative_to: None },
        Feature::Orientation { frame: gripper, relative_to: Some(elbow) },
        Feature::Vector { from: elbow, from_point: [0.1, 0.0, 0.0], to: obj, to_point: [0.0, 0.02, 0.0] },
        Feature::Distance {
            a: problem.collider("pr2R").unwrap(),
            b: problem.collider("kitchen_counter").unwrap(),
            margin: 0.05,
        },
        Feature::Distance { a: problem.collider("obj0").unwrap(), b: problem.collider("tray").unwrap(), margin: 0.0 },
        Feature::JointLimits { margin: 0.01 },
        Feature::Joints,
        Feature::Above { object: obj, support: counter },
        Feature::Inside { object: obj, support: counter, margin: 0.02 },
        Feature::Upright { frame: obj },
    ];
    (problem, tree, features)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    #[test]
    fn every_feature_jacobian_matches_central_differences(
        offsets in proptest::collection::vec(-0.6f64..0.6, 11),
    ) {
        let (problem, tree, features) = serving_features();
        prop_assert_eq!(problem.frames.variables.len(), 11);
        let q: Vec<f64> = problem.start.iter().zip(&offsets).map(|(s, o)| s + o).collect();
        for feature in &features {
            check_feature(&problem, &tree, feature, &q)?;
        }
    }

    #[test]
    fn nlp_rows_of_every_order_match_central_differences(
        x in proptest::collection::vec(-1.0f64..1.0, 8),
    ) {
        // Four slices of the disc robot's two joints and base x: velocity and acceleration
        // terms reach back to the start slices.
        let mut problem = Problem::new(Frames::new(&scene(Vec::new(), vec![disc([0.0, 0.0, 0.0])])).unwrap(), 4, 0.5);
        problem.activate(&["disc.u", "disc.base_x"]).unwrap();
        let base = problem.frame("disc.base").unwrap();
        problem.add(Term::new("vel", Feature::Joints, Kind::Squares).order(1).scale(2.0)).unwrap();
        problem.add(Term::new("acc", Feature::Joints, Kind::Squares).order(2)).unwrap();
        problem.add(Term::new("pos", Feature::Position { frame: base, relative_to: None }, Kind::Equal).over(1, 3).order(2).target(&[0.1, 0.0, 0.0])).unwrap();
        let nlp = Nlp::new(&problem);
        let mut values = Values::default();
        nlp.eval(&x, true, &mut values);
        let h = 1e-6;
        for i in 0..x.len() {
            let (mut plus, mut minus) = (x.clone(), x.clone());
            plus[i] += h;
            minus[i] -= h;
            let (mut vp, mut vm) = (Values::default(), Values::default());
            nlp.eval(&plus, false, &mut vp);
            nlp.eval(&minus, false, &mut vm);
            for (r, row) in nlp.rows.iter().enumerate() {
                let numeric = (vp.value[r] - vm.value[r]) / (2.0 * h);
                let n = problem.active.len();
                let analytic = if i / n >= row.first && i / n < row.first + row.blocks {
                    nlp.row_jacobian(&values, r)[(i / n - row.first) * n + i % n]
                } else {
                    0.0
                };
                prop_assert!((numeric - analytic).abs() <= 1e-6 * (1.0 + numeric.abs()), "row {r} value {i}: {analytic} vs {numeric}");
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Known optima.

#[test]
fn a_quadratic_with_linear_constraints_meets_its_closed_form() {
    // Minimise Σ_t |q_t − q_{t−1}|² over 9 slices of the disc's two joints from 0, with the
    // last u fixed at 0.9 (equality) and v at slice 3 at least 0.4 (inequality) and v back at 0
    // at the end. The optimum is the straight line for u, q_t = 0.9 (t + 1) / 9, and a tent for
    // v: 0.4 (t + 1) / 4 up to slice 3, then 0.4 (8 − t) / 5.
    let mut problem = Problem::new(Frames::new(&scene(Vec::new(), vec![disc([0.0, 0.0, 0.0])])).unwrap(), 9, 1.0);
    problem.activate(&["disc.u", "disc.v"]).unwrap();
    problem.add(Term::new("velocity", Feature::Joints, Kind::Squares).order(1)).unwrap();
    problem.add(Term::new("end", Feature::Joints, Kind::Equal).at(8).target(&[0.9, 0.0])).unwrap();
    // scale · (q − target) ≤ 0 with scale −1: v ≥ 0.4 (and u ≥ −10, which never binds).
    problem.add(Term::new("lift", Feature::Joints, Kind::Inequal).at(3).scale(-1.0).target(&[-10.0, 0.4])).unwrap();
    let report = solve(&problem, &problem.initial(), &Options::default());
    assert_eq!(report.termination, Termination::Converged, "{:?}", report.failure());
    for t in 0..9 {
        let u = 0.9 * (t as f64 + 1.0) / 9.0;
        let v = if t <= 3 { 0.4 * (t as f64 + 1.0) / 4.0 } else { 0.4 * (8.0 - t as f64) / 5.0 };
        assert!((report.x[2 * t] - u).abs() < 1e-3, "u at {t}: {} vs {u}", report.x[2 * t]);
        assert!((report.x[2 * t + 1] - v).abs() < 1e-3, "v at {t}: {} vs {v}", report.x[2 * t + 1]);
    }
    // The optimal cost: 9 · (0.1)² + 4 · (0.1)² + 5 · (0.08)².
    let cost = 9.0 * 0.01 + 4.0 * 0.01 + 5.0 * 0.0064;
    assert!((report.summary.cost - cost).abs() < 1e-3, "cost {} vs {cost}", report.summary.cost);
    checked_against_report(&problem, &report);
}

#[test]
fn a_problem_without_a_variable_is_judged_at_its_start_without_a_step() {
    // A scene of bodies only has no variable to move; with every variable held the same holds.
    // The solver reports the start, feasible or not, rather than failing inside its step QPs.
    for (instance, active) in
        [(scene(Vec::new(), Vec::new()), None), (scene(Vec::new(), vec![disc([0.0; 3])]), Some([]))]
    {
        let mut problem = Problem::new(Frames::new(&instance).unwrap(), 3, 1.0);
        if let Some(names) = active {
            problem.activate(&names).unwrap();
        }
        problem.add(Term::new("velocity", Feature::Joints, Kind::Squares).order(1)).unwrap();
        let report = solve(&problem, &problem.initial(), &Options::default());
        assert_eq!(report.termination, Termination::Converged);
        assert_eq!((report.work.evaluations, report.work.inner), (1, 0));
        assert_eq!(report.trajectory.len(), 3);
    }
    // Held at the start, an unmet target is reported as infeasible.
    let mut problem = Problem::new(Frames::new(&scene(Vec::new(), vec![disc([0.0; 3])])).unwrap(), 1, 1.0);
    problem.activate(&[]).unwrap();
    let base = problem.frame("disc.base").unwrap();
    let at = Feature::Position { frame: base, relative_to: None };
    problem.add(Term::new("there", at, Kind::Equal).at(0).target(&[0.9, 0.0, 0.0])).unwrap();
    let report = solve(&problem, &problem.initial(), &Options::default());
    assert_eq!(report.termination, Termination::Infeasible);
    assert!((report.summary.eq_max - 0.9).abs() < 1e-12, "{}", report.summary.eq_max);
}

// ---------------------------------------------------------------------------------------------
// Inverse kinematics.

/// An IK problem: one slice, the named variables active, the gripper at `target` (equality,
/// scale 10), joint limits, a small velocity cost from the start.
fn ik(task: &str, active: &[&str], gripper: &str, target: [f64; 3]) -> Problem {
    let mut problem = Problem::new(frames(task), 1, 1.0);
    problem.activate(active).unwrap();
    let frame = problem.frame(gripper).unwrap();
    problem
        .add(
            Term::new("reach", Feature::Position { frame, relative_to: None }, Kind::Equal).scale(10.0).target(&target),
        )
        .unwrap();
    problem.add(Term::new("limits", Feature::JointLimits { margin: 0.0 }, Kind::Inequal)).unwrap();
    problem.add(Term::new("still", Feature::Joints, Kind::Squares).order(1).scale(0.1)).unwrap();
    problem
}

const PANDA: [&str; 7] = [
    "panda.panda_joint1",
    "panda.panda_joint2",
    "panda.panda_joint3",
    "panda.panda_joint4",
    "panda.panda_joint5",
    "panda.panda_joint6",
    "panda.panda_joint7",
];

const PR2_ARM: [&str; 8] = [
    "pr2.torso_lift",
    "pr2.r_shoulder_pan",
    "pr2.r_shoulder_lift",
    "pr2.r_upper_arm_roll",
    "pr2.r_elbow_flex",
    "pr2.r_forearm_roll",
    "pr2.r_wrist_flex",
    "pr2.r_wrist_roll",
];

/// The gripper's world position at the start with the active variables moved by `offsets`
/// (inside the limits): a target the arm can reach.
fn reachable(problem: &Problem, gripper: &str, offsets: &[f64]) -> [f64; 3] {
    let mut q = problem.start.clone();
    for (&var, o) in problem.active.iter().zip(offsets) {
        q[var] += o;
        if let Some((lo, hi)) = problem.frames.variables[var].limits {
            q[var] = q[var].clamp(lo, hi);
        }
    }
    let mut poses = problem.frames.pose_buffer();
    problem.frames.forward(&q, &mut poses);
    let p = poses[problem.frame(gripper).unwrap()].translation.vector;
    [p.x, p.y, p.z]
}

fn assert_reaches(problem: &Problem, report: &Report, gripper: &str, target: [f64; 3]) {
    assert_eq!(report.termination, Termination::Converged, "{:?}", report.failure());
    let mut poses = problem.frames.pose_buffer();
    problem.frames.forward(&report.trajectory[0], &mut poses);
    let p = poses[problem.frame(gripper).unwrap()].translation.vector;
    let off = (p - nalgebra::Vector3::from(target)).norm();
    assert!(off < 2e-4, "{gripper} ends {off:.2e} m from the target");
    for (&var, &value) in problem.active.iter().zip(&report.x) {
        if let Some((lo, hi)) = problem.frames.variables[var].limits {
            assert!(
                value >= lo - 1e-3 && value <= hi + 1e-3,
                "{} = {value} outside {lo}..{hi}",
                problem.frames.variables[var].name
            );
        }
    }
    checked_against_report(problem, report);
}

#[test]
fn panda_ik_reaches_a_reachable_target() {
    let probe = ik("handover", &PANDA, "panda_gripper", [0.0; 3]);
    let target = reachable(&probe, "panda_gripper", &[0.6, 0.3, -0.4, 0.5, 0.2, -0.3, 0.4]);
    let problem = ik("handover", &PANDA, "panda_gripper", target);
    let report = solve(&problem, &problem.initial(), &Options::default());
    assert_reaches(&problem, &report, "panda_gripper", target);
}

#[test]
fn pr2_arm_ik_reaches_a_reachable_target() {
    let probe = ik("serving", &PR2_ARM, "pr2R", [0.0; 3]);
    let target = reachable(&probe, "pr2R", &[0.1, 0.4, 0.3, 0.5, 0.6, 0.2, -0.4, 0.3]);
    let problem = ik("serving", &PR2_ARM, "pr2R", target);
    let report = solve(&problem, &problem.initial(), &Options::default());
    assert_reaches(&problem, &report, "pr2R", target);
}

#[test]
fn unreachable_targets_are_reported_as_infeasible_naming_term_slice_and_amount() {
    for (task, active, gripper, target) in
        [("handover", &PANDA[..], "panda_gripper", [2.5, 0.0, 3.5]), ("serving", &PR2_ARM[..], "pr2R", [0.0, 2.5, 1.0])]
    {
        let problem = ik(task, active, gripper, target);
        let report = solve(&problem, &problem.initial(), &Options::default());
        assert_eq!(report.termination, Termination::Infeasible, "{task}");
        let worst = report.summary.worst.clone().unwrap();
        assert_eq!((worst.term.as_str(), worst.slice, worst.kind), ("reach", 0, Kind::Equal), "{task}");
        // The arm stretches towards the target: the violation (scale 10 × the largest
        // coordinate gap) is what the checker measures, and more than a metre's worth.
        assert!(worst.amount > 5.0, "{task}: {}", worst.amount);
        let failure = report.failure().unwrap();
        assert!(failure.contains("term `reach`") && failure.contains("at slice 0"), "{failure}");
        checked_against_report(&problem, &report);
    }
}

// ---------------------------------------------------------------------------------------------
// Pick-and-place and a path.

/// The two-keyframe pick-and-place of the serving scene's obj0 from the kitchen counter onto the
/// kitchen table by the PR2 (base, torso, right arm): at slice 0 the object rides on the gripper
/// at the gripper's pose without jumping (its pose's velocity 0, scale 10, as KOMO's stable
/// switch), at slice 1 it rests upright on the table inside its footprint.
fn pick_and_place() -> Problem {
    let mut problem = Problem::new(frames("serving"), 2, 1.0);
    let obj = problem.frame("obj0").unwrap();
    let table = problem.frame("kitchen_table").unwrap();
    problem.switch(0, "obj0", "pr2R", Pose::identity()).unwrap();
    problem.add(Term::new("velocity", Feature::Joints, Kind::Squares).order(1)).unwrap();
    problem.add(Term::new("limits", Feature::JointLimits { margin: 0.0 }, Kind::Inequal)).unwrap();
    let position = Feature::Position { frame: obj, relative_to: None };
    let orientation = Feature::Orientation { frame: obj, relative_to: None };
    problem.add(Term::new("grasp position", position, Kind::Equal).at(0).order(1).scale(10.0)).unwrap();
    problem.add(Term::new("grasp orientation", orientation, Kind::Equal).at(0).order(1).scale(10.0)).unwrap();
    problem
        .add(Term::new("on table", Feature::Above { object: obj, support: table }, Kind::Equal).at(1).scale(10.0))
        .unwrap();
    problem
        .add(
            Term::new("in footprint", Feature::Inside { object: obj, support: table, margin: 0.05 }, Kind::Inequal)
                .at(1)
                .scale(10.0),
        )
        .unwrap();
    problem.add(Term::new("upright", Feature::Upright { frame: obj }, Kind::Equal).at(1).scale(10.0)).unwrap();
    problem
}

#[test]
fn a_two_keyframe_pick_and_place_moves_the_box_between_tables() {
    let problem = pick_and_place();
    let report = solve(&problem, &problem.initial(), &Options::default());
    assert_eq!(report.termination, Termination::Converged, "{:?}", report.failure());
    checked_against_report(&problem, &report);
    let nlp = Nlp::new(&problem);
    let obj = problem.frame("obj0").unwrap();
    let pose_at = |t: usize| {
        let tree = nlp.tree(t as isize);
        let mut poses = tree.pose_buffer();
        tree.forward(&report.trajectory[t], &mut poses);
        poses[obj]
    };
    // Grasped where it stood on the counter, then on the kitchen table (top at 0.65, the box
    // 0.15 high), inside the table's footprint (x 0.3..2.3, y 1.5..2.5) and upright.
    let grasp = pose_at(0).translation.vector;
    assert!((grasp - nalgebra::Vector3::new(2.65, 0.4, 0.725)).norm() < 2e-3, "grasp at {grasp:?}");
    let place = pose_at(1);
    let p = place.translation.vector;
    assert!((p.z - 0.725).abs() < 2e-3, "placed at height {}", p.z);
    // The footprint shrunk by the margin 0.05 is x 0.35..2.25, y 1.55..2.45; the nearest
    // corner to the counter is where the least motion puts it.
    let inside = |v: f64, lo: f64, hi: f64| v > lo - 1e-3 && v < hi + 1e-3;
    assert!(inside(p.x, 0.35, 2.25) && inside(p.y, 1.55, 2.45), "placed at {p:?}");
    assert!((place.rotation * nalgebra::Vector3::z()).z > 0.999);
    // A joint limit is within a step of every iterate, yet the active set settles each step's
    // box QP on clarabel's LDLᵀ (starting from the last step's set: mostly one factorisation a
    // step, no interior point), and an
    // accepted trial point's evaluation serves the next step: one evaluation per step, plus
    // the start's and the rejected line-search trials.
    let work = report.work;
    assert_eq!(work.interior_points, 0, "{work:?}");
    assert!(work.factorisations <= 2 * work.qps, "{work:?}");
    assert!(work.evaluations <= work.inner + 4, "{work:?}");
}

/// The disc robot (its base moving in x and y) crossing from x = 0 to x = 2 in 40 slices past a
/// box obstacle at x = 1 slightly off its straight line, under an acceleration cost, keeping its
/// sphere 0.05 from the box.
fn path() -> Problem {
    let obstacle = body("obstacle", Shape::Box { size: [0.3, 0.3, 0.4] }, [1.0, 0.05, 0.2], Some("floor"));
    let floor = body("floor", Shape::Box { size: [4.0, 4.0, 0.01] }, [1.0, 0.0, -0.1], None);
    let instance = scene(vec![floor, obstacle], vec![disc([0.0, 0.0, 0.0])]);
    let mut problem = Problem::new(Frames::new(&instance).unwrap(), 40, 0.1);
    problem.activate(&["disc.base_x", "disc.base_y"]).unwrap();
    let base = problem.frame("disc.base").unwrap();
    let (a, b) = (problem.collider("disc.base").unwrap(), problem.collider("obstacle").unwrap());
    problem.add(Term::new("acceleration", Feature::Joints, Kind::Squares).order(2).scale(0.1)).unwrap();
    problem.add(Term::new("clearance", Feature::Distance { a, b, margin: 0.05 }, Kind::Inequal).scale(10.0)).unwrap();
    problem
        .add(
            Term::new("goal", Feature::Position { frame: base, relative_to: None }, Kind::Equal)
                .at(39)
                .scale(10.0)
                .target(&[2.0, 0.0, 0.0]),
        )
        .unwrap();
    problem.add(Term::new("stop", Feature::Joints, Kind::Equal).at(39).order(1).scale(1.0)).unwrap();
    problem
}

#[test]
fn a_forty_slice_path_goes_around_the_obstacle() {
    let problem = path();
    let report = solve(&problem, &problem.initial(), &Options::default());
    assert_eq!(report.termination, Termination::Converged, "{:?}", report.failure());
    checked_against_report(&problem, &report);
    // The checker's distances come from parry directly: no slice is within the margin.
    let clearance = check(&problem, &report.trajectory).terms[1].amount;
    assert!(clearance <= 1e-3, "clearance violated by {clearance}");
    let last = &report.trajectory[39];
    assert!((last[0] - 2.0).abs() < 1e-3 && last[1].abs() < 1e-3, "ends at {last:?}");
    // It went around: some slice is more than the box's half width plus the sphere off the line.
    let widest = report.trajectory.iter().map(|q| q[1].abs()).fold(0.0, f64::max);
    assert!(widest > 0.15 + 0.1, "never left the straight line ({widest})");
}

// ---------------------------------------------------------------------------------------------
// Work, determinism, errors.

#[test]
fn the_qp_matrix_and_the_work_grow_linearly_in_t() {
    // The Gauss–Newton matrix is block-banded: its nonzeros are an affine function of T, so
    // doubling T (nearly) doubles them, and the solve's steps do not grow with T.
    let sized = |slices: usize| {
        let mut problem =
            Problem::new(Frames::new(&scene(Vec::new(), vec![disc([0.0, 0.0, 0.0])])).unwrap(), slices, 0.1);
        problem.activate(&["disc.base_x", "disc.base_y", "disc.u"]).unwrap();
        let base = problem.frame("disc.base").unwrap();
        problem.add(Term::new("acceleration", Feature::Joints, Kind::Squares).order(2)).unwrap();
        problem
            .add(
                Term::new("goal", Feature::Position { frame: base, relative_to: None }, Kind::Equal)
                    .at(slices - 1)
                    .target(&[1.0, 0.5, 0.0]),
            )
            .unwrap();
        solve(&problem, &problem.initial(), &Options::default())
    };
    let (small, large, larger) = (sized(20), sized(40), sized(80));
    for r in [&small, &large, &larger] {
        assert_eq!(r.termination, Termination::Converged);
    }
    // 3 variables, band 2: 6 + 9 + 9 per slice in the upper triangle, less the missing blocks.
    assert_eq!(large.work.nonzeros - small.work.nonzeros, 20 * 24);
    assert_eq!(larger.work.nonzeros - large.work.nonzeros, 40 * 24);
    assert!(larger.work.inner <= 2 * small.work.inner.max(5), "{} vs {}", larger.work.inner, small.work.inner);
}

#[test]
fn the_same_problem_gives_the_same_iterates_bit_for_bit() {
    let problem = pick_and_place();
    let first = solve(&problem, &problem.initial(), &Options::default());
    let second = solve(&problem, &problem.initial(), &Options::default());
    let bits = |r: &Report| r.x.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&first), bits(&second));
    assert_eq!(first.work, second.work);
    assert_eq!(first.summary, second.summary);
}

#[test]
fn problems_that_cannot_be_built_are_errors_with_codes() {
    let mut problem = Problem::new(frames("serving"), 2, 1.0);
    let e = problem.frame("gripper").unwrap_err();
    assert_eq!(e.code().code, "E1101");
    assert_eq!(e.to_string(), "no frame `gripper` in the scene");
    assert_eq!(problem.activate(&["pr2.shoulder"]).unwrap_err().code().code, "E1102");
    let base = problem.frame("pr2.base").unwrap();
    let at = |slice| Term::new("t", Feature::Position { frame: base, relative_to: None }, Kind::Equal).at(slice);
    assert_eq!(problem.add(at(2)).unwrap_err().code().code, "E1103");
    assert_eq!(problem.add(at(1).target(&[1.0])).unwrap_err().code().code, "E1104");
    assert_eq!(problem.collider("r_wrist_roll").unwrap_err().code().code, "E1105");
    assert_eq!(problem.add(at(1).order(3)).unwrap_err().code().code, "E1106");
    assert_eq!(problem.add(at(1).scale(f64::NAN)).unwrap_err().code().code, "E1107");
    let e = problem.switch(1, "pr2.base", "pr2R", Pose::identity()).unwrap_err();
    assert!(matches!(e, ProblemError::CyclicSwitch { .. }));
    assert_eq!(e.code().code, "E1108");
    assert!(problem.add(at(1)).is_ok());
    // Collisions are built once for the problem; a feature's collider indices point into it.
    let _: &Collisions = &problem.collisions;
}

// ---------------------------------------------------------------------------------------------
// The benchmark's problem descriptions (benches/motion/*.json, the NLPs benches/motion.py hands
// to rai as well).

fn described(name: &str) -> Problem {
    let text = std::fs::read_to_string(crate::cli::root().join("benches/motion").join(format!("{name}.json"))).unwrap();
    let spec = Spec::from_json(&text).unwrap();
    spec.problem(Frames::new(&spec.scene(&member("serving"))).unwrap()).unwrap()
}

#[test]
fn the_benchmark_descriptions_solve_and_pass_the_checker() {
    let pick = described("pick_place");
    // The stable switch spells out KOMO's no-jump terms before the described ones.
    assert_eq!(pick.terms[0].name, "obj0 no jump position");
    assert_eq!(pick.terms[1].name, "obj0 no jump orientation");
    let path = described("path");
    assert_eq!((path.slices, path.active.len(), path.terms.len()), (40, 3, 8));
    // Scale 10 on the path's distances: 1e-4 m is 1e-3.
    for (problem, slack) in [(&pick, 0.0), (&path, 1e-3)] {
        let report = solve(problem, &problem.initial(), &Options::default());
        assert_eq!(report.termination, Termination::Converged, "{:?}", report.failure());
        checked_within(problem, &report, slack);
    }
}

#[test]
fn a_description_with_an_unknown_field_or_name_is_refused_with_a_code() {
    let typo = r#"{ "slices": 1, "tau": 1, "terms": [{ "name": "r", "feature": { "type": "joints" }, "kind": "sos", "scael": 2 }] }"#;
    let e = Spec::from_json(typo).unwrap_err();
    assert_eq!(e.code().code, "E1109");
    assert!(e.to_string().contains("scael"), "{e}");
    let unknown = r#"{ "slices": 1, "tau": 1, "terms": [{ "name": "r", "feature": { "type": "upright", "frame": "hand" }, "kind": "eq" }] }"#;
    let spec = Spec::from_json(unknown).unwrap();
    let e = spec.problem(frames("serving")).unwrap_err();
    assert_eq!(e, ProblemError::UnknownFrame { name: "hand".into() });
}
