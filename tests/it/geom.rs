//! Integration tests: the frame tree (forward kinematics with the planar base, Jacobians against
//! central finite differences, attachments) and collision (closed-form distances, gradients,
//! the broad phase against all pairs) on small scenes and the bundled ones.

use nalgebra::{Point3, Vector3};
use proptest::prelude::*;

use irs::driver::task::Task;
use irs::geom::collision::{BroadPhase, Collisions};
use irs::geom::frames::{Frames, Jacobian};
use irs::geom::kinematics::Pose;
use irs::model::{Base, BaseKind, Body, Collision, Gripper, Instance, Joint, JointKind, Robot, Shape};

use crate::common::{bundled, Built};

fn first_member(task: &Task) -> Instance {
    Built::instances(&task.lowered.problems[0]).remove(0)
}

pub fn body(name: &str, shape: Shape, position: [f64; 3], on: Option<&str>) -> Body {
    Body {
        name: name.into(),
        object: None,
        shape,
        position,
        rpy_deg: [0.0; 3],
        reference: position,
        on: on.map(Into::into),
        span: Default::default(),
    }
}

pub fn scene(bodies: Vec<Body>, robots: Vec<Robot>) -> Instance {
    Instance {
        problem: "p".into(),
        member: "m".into(),
        params: Vec::new(),
        objects: Default::default(),
        order: Vec::new(),
        init: Vec::new(),
        goal: Vec::new(),
        bodies,
        robots,
        aliases: Default::default(),
        values: Default::default(),
    }
}

fn joint(
    name: &str,
    kind: JointKind,
    parent: &str,
    origin: [f64; 3],
    axis: [f64; 3],
    link: Option<Collision>,
) -> Joint {
    Joint { name: name.into(), kind, parent: parent.into(), origin, rpy_deg: [0.0; 3], axis, limits: None, link }
}

/// A planar-base robot with a shoulder about z, an elbow 1 m along x about y, and a hand 0.5 m
/// further: poses a reader can compute by hand.
fn arm() -> Robot {
    Robot {
        name: "r".into(),
        base: Base { kind: BaseKind::Planar, position: [1.0, 2.0, 0.1], yaw_deg: 90.0, link: None },
        joints: vec![
            joint("shoulder", JointKind::Revolute, "base", [0.0, 0.0, 1.0], [0.0, 0.0, 1.0], None),
            joint("elbow", JointKind::Revolute, "shoulder", [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], None),
        ],
        grippers: vec![Gripper {
            name: "hand".into(),
            object: None,
            link: "elbow".into(),
            origin: [0.5, 0.0, 0.0],
            rpy_deg: [0.0; 3],
            shape: None,
        }],
        start: vec![("shoulder".into(), 0.0)],
        span: Default::default(),
    }
}

fn xyz(pose: &Pose) -> [f64; 3] {
    let t = pose.translation.vector;
    [t.x, t.y, t.z]
}

fn assert_near(found: [f64; 3], expected: [f64; 3], tolerance: f64, what: &str) {
    let off = found.iter().zip(&expected).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    assert!(off <= tolerance, "{what}: found {found:?}, expected {expected:?} (off by {off:.2e})");
}

fn pose_of(frames: &Frames, q: &[f64], name: &str) -> Pose {
    let mut poses = frames.pose_buffer();
    frames.forward(q, &mut poses);
    poses[frames.frame_index(name).unwrap()]
}

#[test]
fn forward_kinematics_matches_hand_computed_poses() {
    let frames = Frames::new(&scene(Vec::new(), vec![arm()])).unwrap();
    let names: Vec<&str> = frames.variables.iter().map(|v| v.name.as_str()).collect();
    assert_eq!(names, ["r.base_x", "r.base_y", "r.base_theta", "r.shoulder", "r.elbow"]);
    let start = frames.start();
    assert_eq!(start, [1.0, 2.0, 90f64.to_radians(), 0.0, 0.0]);
    // Heading 90°: the arm's x axis is world +y.
    assert_near(xyz(&pose_of(&frames, &start, "hand")), [1.0, 3.5, 1.1], 1e-12, "hand at start");
    // The base moved to (0, 0) with heading 0, the shoulder turned by 90° (x → y), the elbow
    // pitched by 90° about y (x → -z): the hand hangs 0.5 below the elbow.
    let q = [0.0, 0.0, 0.0, std::f64::consts::FRAC_PI_2, std::f64::consts::FRAC_PI_2];
    assert_near(xyz(&pose_of(&frames, &q, "elbow")), [0.0, 1.0, 1.1], 1e-12, "elbow");
    assert_near(xyz(&pose_of(&frames, &q, "hand")), [0.0, 1.0, 0.6], 1e-12, "hand");
    assert_near(xyz(&pose_of(&frames, &q, "r.base")), [0.0, 0.0, 0.1], 1e-12, "base");
}

#[test]
fn the_bundled_start_poses_are_the_references() {
    let serving = first_member(&bundled("serving"));
    let frames = Frames::new(&serving).unwrap();
    assert_near(xyz(&pose_of(&frames, &frames.start(), "pr2R")), [0.2594, 0.4841, 0.9889], 1e-3, "pr2R serving");
    let handover = first_member(&bundled("handover"));
    let frames = Frames::new(&handover).unwrap();
    assert_near(xyz(&pose_of(&frames, &frames.start(), "pr2R")), [2.2594, 2.4841, 0.9889], 1e-3, "pr2R handover");
    assert_near(xyz(&pose_of(&frames, &frames.start(), "panda_gripper")), [2.2101, 0.0, 1.4552], 1e-3, "panda_gripper");
    // Bases are variables of the configuration, fixed bases are not.
    assert!(frames.variable_index("pr2.base_theta").is_some());
    assert!(frames.variable_index("panda.base_x").is_none());
}

/// The 6 × n Jacobian by central finite differences: position, then the rotation vector of
/// `R(q + h) R(q - h)ᵀ` over 2h.
fn numeric_jacobian(frames: &Frames, q: &[f64], frame: &str, offset: Vector3<f64>) -> Vec<[f64; 6]> {
    let h = 1e-6;
    (0..q.len())
        .map(|k| {
            let mut plus = q.to_vec();
            let mut minus = q.to_vec();
            plus[k] += h;
            minus[k] -= h;
            let (p, m) = (pose_of(frames, &plus, frame), pose_of(frames, &minus, frame));
            let point = |pose: &Pose| pose * Point3::from(offset);
            let v = (point(&p) - point(&m)) / (2.0 * h);
            let w = (p.rotation * m.rotation.inverse()).scaled_axis() / (2.0 * h);
            [v.x, v.y, v.z, w.x, w.y, w.z]
        })
        .collect()
}

fn check_jacobian(frames: &Frames, q: &[f64], frame: &str, offset: Vector3<f64>) -> Result<(), TestCaseError> {
    let mut poses = frames.pose_buffer();
    frames.forward(q, &mut poses);
    let index = frames.frame_index(frame).unwrap();
    let point = poses[index] * Point3::from(offset);
    let mut jacobian = Jacobian::zeros(q.len());
    frames.jacobian(&poses, index, &point, &mut jacobian);
    for (k, column) in numeric_jacobian(frames, q, frame, offset).iter().enumerate() {
        for (row, expected) in column.iter().enumerate() {
            let found = jacobian.get(row, k);
            prop_assert!(
                (found - expected).abs() < 1e-6,
                "{frame}: J[{row}][{}] = {found}, finite differences {expected}",
                frames.variables[k].name
            );
        }
    }
    Ok(())
}

fn handover_frames() -> Frames {
    Frames::new(&first_member(&bundled("handover"))).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 16, ..ProptestConfig::default() })]

    /// Position and orientation Jacobians of the PR2's gripper (planar base, torso, 7 arm
    /// joints) and the Panda's (7 joints), and of a point off the gripper frame, against central
    /// finite differences at random configurations.
    #[test]
    fn jacobians_match_finite_differences(seed in prop::collection::vec(-3.0f64..3.0, 17), offset in prop::array::uniform3(-0.2f64..0.2)) {
        let frames = handover_frames();
        let q: Vec<f64> = frames.start().iter().zip(seed.iter().cycle()).map(|(s, d)| s + d).collect();
        for frame in ["pr2R", "panda_gripper", "r_elbow_flex", "pr2.base"] {
            check_jacobian(&frames, &q, frame, Vector3::from(offset))?;
        }
    }

    /// The gradient of every checked distance of the handover scene against central finite
    /// differences of the distance itself, where the distance is smooth (pairs apart).
    #[test]
    fn distance_gradients_match_finite_differences(seed in prop::collection::vec(-0.3f64..0.3, 17)) {
        let frames = handover_frames();
        let collisions = Collisions::new(&frames);
        let q: Vec<f64> = frames.start().iter().zip(seed.iter().cycle()).map(|(s, d)| s + d).collect();
        let mut poses = frames.pose_buffer();
        frames.forward(&q, &mut poses);
        let n = q.len();
        let (mut ja, mut jb) = (Jacobian::zeros(n), Jacobian::zeros(n));
        let mut gradient = vec![0.0; n];
        let mut checked = 0;
        for &(a, b) in &collisions.pairs {
            let d = collisions.distance(&poses, a, b).unwrap();
            // Pairs apart and with a curved shape: at a contact, or between two boxes whose faces
            // are parallel (the PR2's base and the tables at heading 90°), the distance is not
            // differentiable.
            let boxy = |c: usize| matches!(frames.frames[collisions.colliders[c].frame].shapes[0].shape, Shape::Box { .. });
            if d.distance < 0.02 || (boxy(a) && boxy(b)) {
                continue;
            }
            collisions.gradient(&frames, &poses, &d, &mut ja, &mut jb, &mut gradient);
            // GJK's witness points are exact to about 1e-10 m, so a larger step keeps the
            // difference quotient's noise well below the tolerance.
            let h = 1e-4;
            for k in 0..n {
                let at = |delta: f64| {
                    let mut moved = q.clone();
                    moved[k] += delta;
                    let mut poses = frames.pose_buffer();
                    frames.forward(&moved, &mut poses);
                    collisions.distance(&poses, a, b).unwrap().distance
                };
                let (before, here, after) = (at(-h), d.distance, at(h));
                // Where the closest features switch within ±h (a face to an edge of a box), the
                // distance has a kink and no gradient: the one-sided quotients disagree there by
                // far more than GJK's noise, and that direction is skipped rather than compared.
                if ((after - here) / h - (here - before) / h).abs() > 2e-3 {
                    continue;
                }
                let numeric = (after - before) / (2.0 * h);
                // GJK stops within about 1e-6 of the true distance, which a difference quotient over 2h
                // magnifies; a wrong axis or sign is off by the gradient's own size (0.1 to 1).
                prop_assert!((gradient[k] - numeric).abs() < 2e-3, "pair {a}-{b}, {}: {} vs {numeric}", frames.variables[k].name, gradient[k]);
            }
            checked += 1;
        }
        prop_assert!(checked > 10, "only {checked} pairs checked");
    }

    /// The broad phase finds exactly the checked pairs closer than the margin.
    #[test]
    fn broad_phase_finds_the_near_pairs(seed in prop::collection::vec(-2.0f64..2.0, 17), margin in 0.0f64..1.5) {
        let frames = handover_frames();
        let collisions = Collisions::new(&frames);
        let q: Vec<f64> = frames.start().iter().zip(seed.iter().cycle()).map(|(s, d)| s + d).collect();
        let mut poses = frames.pose_buffer();
        frames.forward(&q, &mut poses);
        let mut all = Vec::new();
        collisions.all(&poses, &mut all);
        let expected: Vec<(usize, usize)> = all.iter().filter(|d| d.distance < margin).map(|d| (d.a, d.b)).collect();
        let mut near = Vec::new();
        collisions.near(&poses, margin, &mut BroadPhase::default(), &mut near);
        let found: Vec<(usize, usize)> = near.iter().map(|d| (d.a, d.b)).collect();
        prop_assert_eq!(found, expected);
    }
}

fn two_bodies(a: Shape, at_a: [f64; 3], b: Shape, at_b: [f64; 3]) -> (Frames, Collisions, Vec<Pose>) {
    // `b` rests on `a` in the model's terms only so that the pair is checked (an object and the
    // world); the support pair itself is excluded, so `a` is a third body's object.
    let instance = scene(
        vec![
            body("floor", Shape::Box { size: [0.1; 3] }, [0.0, 0.0, -10.0], None),
            body("a", a, at_a, Some("floor")),
            body("b", b, at_b, Some("floor")),
        ],
        Vec::new(),
    );
    let frames = Frames::new(&instance).unwrap();
    let collisions = Collisions::new(&frames);
    let mut poses = frames.pose_buffer();
    frames.forward(&[], &mut poses);
    (frames, collisions, poses)
}

fn pair_distance(a: Shape, at_a: [f64; 3], b: Shape, at_b: [f64; 3]) -> irs::geom::collision::Distance {
    let (_, collisions, poses) = two_bodies(a, at_a, b, at_b);
    collisions.distance(&poses, 1, 2).unwrap()
}

#[test]
fn distances_match_closed_forms() {
    let unit = Shape::Box { size: [1.0; 3] };
    // Box–box 0.5 apart along x: faces at x 0.5 and 1.0.
    let d = pair_distance(unit.clone(), [0.0; 3], unit.clone(), [1.5, 0.2, 0.0]);
    assert!((d.distance - 0.5).abs() < 1e-9, "box-box {d:?}");
    assert_near(d.normal.into(), [1.0, 0.0, 0.0], 1e-9, "box-box normal");
    assert!((d.point_a.x - 0.5).abs() < 1e-9 && (d.point_b.x - 1.0).abs() < 1e-9, "box-box witnesses {d:?}");
    // Overlapping by 0.25 along z: signed distance -0.25, normal +z.
    let d = pair_distance(unit.clone(), [0.0; 3], unit.clone(), [0.1, 0.0, 0.75]);
    assert!((d.distance + 0.25).abs() < 1e-9, "box-box penetration {d:?}");
    assert_near(d.normal.into(), [0.0, 0.0, 1.0], 1e-9, "penetration normal");
    // Sphere–box: a sphere of radius 0.2 whose centre is (0.3, 0.4) from the box's corner edge.
    let d = pair_distance(unit.clone(), [0.0; 3], Shape::Sphere { radius: 0.2 }, [0.8, 0.9, 0.0]);
    assert!((d.distance - (0.5 - 0.2)).abs() < 1e-9, "sphere-box {d:?}");
    assert_near(d.normal.into(), [0.6, 0.8, 0.0], 1e-9, "sphere-box normal");
    // Capsule–capsule: two parallel vertical capsules (radius 0.1 and 0.05) 1 m apart.
    let d = pair_distance(
        Shape::Capsule { radius: 0.1, length: 0.4 },
        [0.0; 3],
        Shape::Capsule { radius: 0.05, length: 0.2 },
        [0.6, 0.8, 0.1],
    );
    assert!((d.distance - (1.0 - 0.15)).abs() < 1e-9, "capsule-capsule {d:?}");
    // Capsule–capsule end to end: the segments' ends 0.3 apart along z.
    let d = pair_distance(
        Shape::Capsule { radius: 0.1, length: 0.4 },
        [0.0; 3],
        Shape::Capsule { radius: 0.1, length: 0.4 },
        [0.0, 0.0, 0.7],
    );
    assert!((d.distance - 0.1).abs() < 1e-9, "capsules end to end {d:?}");
    // A cylinder stands on z: radius 0.1, height 1, next to a unit box along y.
    let d = pair_distance(unit, [0.0; 3], Shape::Cylinder { radius: 0.1, height: 1.0 }, [0.0, 1.0, 0.0]);
    assert!((d.distance - 0.4).abs() < 1e-6, "cylinder-box {d:?}");
}

#[test]
fn pairs_follow_the_model() {
    let frames = handover_frames();
    let collisions = Collisions::new(&frames);
    let name = |collider: usize| frames.frames[collisions.colliders[collider].frame].name.as_str();
    let pairs: Vec<(&str, &str)> = collisions.pairs.iter().map(|&(a, b)| (name(a), name(b))).collect();
    let has = |a: &str, b: &str| pairs.iter().any(|p| *p == (a, b) || *p == (b, a));
    // Robot–world, object–world, robots against each other, self pairs that are not adjacent.
    assert!(has("pr2.base", "wall_1"));
    assert!(has("obj0", "table_panda"));
    assert!(has("pr2R", "panda_gripper"));
    assert!(has("pr2.base", "r_forearm_roll"));
    // Not: world–world, an object and its support, adjacent links (the upper arm and the torso
    // meet at the shoulder; the forearm and the upper arm at the elbow).
    assert!(!has("wall_1", "wall_2"));
    assert!(!has("goal_area", "goal_stand"));
    assert!(!has("r_upper_arm_roll", "torso_lift"));
    assert!(!has("r_forearm_roll", "r_upper_arm_roll"));
}

#[test]
fn an_attached_object_rides_on_its_gripper() {
    let instance = scene(
        vec![
            body("table", Shape::Box { size: [1.0, 1.0, 0.1] }, [1.0, 3.5, 0.5], None),
            body("cup", Shape::Sphere { radius: 0.05 }, [1.0, 3.5, 0.6], Some("table")),
            body("saucer", Shape::Sphere { radius: 0.02 }, [1.0, 3.5, 0.7], Some("cup")),
        ],
        vec![arm()],
    );
    let mut frames = Frames::new(&instance).unwrap();
    let start = frames.start();
    let mut poses = frames.pose_buffer();
    frames.forward(&start, &mut poses);
    let (cup, saucer, hand) = (
        frames.frame_index("cup").unwrap(),
        frames.frame_index("saucer").unwrap(),
        frames.frame_index("hand").unwrap(),
    );
    // The saucer goes onto the cup (a tray's load), then the cup into the hand (a grasp).
    assert!(frames.attach(saucer, Some(cup), &poses));
    assert!(frames.attach(cup, Some(hand), &poses));
    // A cycle is refused.
    assert!(!frames.attach(hand, Some(saucer), &poses));
    let relative = |poses: &[Pose], child: usize, parent: usize| poses[parent].inverse() * poses[child];
    let (cup_in_hand, saucer_on_cup) = (relative(&poses, cup, hand), relative(&poses, saucer, cup));
    let moved = [0.3, -0.4, 1.0, 0.7, -0.5];
    frames.forward(&moved, &mut poses);
    let close = |a: Pose, b: Pose| {
        (a.translation.vector - b.translation.vector).norm() < 1e-12 && a.rotation.angle_to(&b.rotation) < 1e-12
    };
    assert!(close(relative(&poses, cup, hand), cup_in_hand), "the cup stays in the hand");
    assert!(close(relative(&poses, saucer, cup), saucer_on_cup), "the saucer stays on the cup");
    assert!((xyz(&poses[cup])[2] - 0.6).abs() > 0.1, "the cup moved with the arm");
    // Released onto the world again, it stays where it was put.
    let put = poses[cup];
    assert!(frames.attach(cup, None, &poses));
    frames.forward(&start, &mut poses);
    assert!(close(poses[cup], put), "the released cup stays put");
}

// ---------------------------------------------------------------------------------------------
// `irsc scene`
// ---------------------------------------------------------------------------------------------

fn scene_cli(args: &[&str]) -> crate::cli::Run {
    let root = crate::cli::root();
    let mut all = vec!["scene", "domains/serving/domain.irsd", "domains/serving/serving.irsp"];
    all.extend_from_slice(args);
    crate::cli::run_in(&root, &all, &[])
}

fn json_of(run: &crate::cli::Run) -> serde_json::Value {
    assert_eq!(run.code, 0, "{}", run.stderr);
    serde_json::from_str(&run.stdout).unwrap()
}

#[test]
fn scene_json_has_frames_q_distances_and_the_jacobian() {
    let run =
        scene_cli(&["--scenario", "n=2,goal_at=dining,tray_at=kitchen", "--jacobian", "pr2R", "--format", "json"]);
    let doc = json_of(&run);
    assert_eq!(doc["member"], "n=2,goal_at=dining,tray_at=kitchen");
    // Frames by bare name: bodies, joints' links, grippers, bases.
    for frame in ["kitchen_counter", "obj1", "tray", "dining_goal", "r_elbow_flex", "pr2R", "pr2.base"] {
        assert!(doc["frames"][frame]["position"].is_array(), "no frame {frame}");
    }
    let p: Vec<f64> = serde_json::from_value(doc["frames"]["pr2R"]["position"].clone()).unwrap();
    assert_near([p[0], p[1], p[2]], [0.2594, 0.4841, 0.9889], 1e-3, "pr2R");
    let quaternion: Vec<f64> = serde_json::from_value(doc["frames"]["pr2.base"]["quaternion"].clone()).unwrap();
    // Heading 90° about z: (cos 45°, 0, 0, sin 45°), w first.
    assert_near(
        [quaternion[0], quaternion[3], quaternion[1]],
        [0.5f64.sqrt(), 0.5f64.sqrt(), 0.0],
        1e-12,
        "base quaternion",
    );
    // The items rest on the counter: their centres half their height above its top.
    assert_eq!(doc["frames"]["obj0"]["position"][2].as_f64(), Some(0.725));
    // Radians, and base variables in world coordinates.
    assert_eq!(doc["q"]["pr2.base_theta"].as_f64(), Some(std::f64::consts::FRAC_PI_2));
    assert_eq!(doc["q"]["pr2.r_elbow_flex"].as_f64(), Some(-2.0));
    let distances = doc["distances"].as_array().unwrap();
    assert!(distances.iter().any(|d| d["a"] == "obj0" && d["b"] == "obj1"));
    for d in distances {
        let (a, b): (Vec<f64>, Vec<f64>) = (
            serde_json::from_value(d["point_a"].clone()).unwrap(),
            serde_json::from_value(d["point_b"].clone()).unwrap(),
        );
        let n: Vec<f64> = serde_json::from_value(d["normal"].clone()).unwrap();
        let gap = (0..3).map(|k| (b[k] - a[k]) * n[k]).sum::<f64>();
        assert!((gap - d["distance"].as_f64().unwrap()).abs() < 1e-6, "normal from a to b: {d}");
    }
    let jacobian = &doc["jacobian"];
    assert_eq!(jacobian["frame"], "pr2R");
    let columns: Vec<String> = serde_json::from_value(jacobian["columns"].clone()).unwrap();
    assert_eq!(&columns[..4], ["pr2.base_x", "pr2.base_y", "pr2.base_theta", "pr2.torso_lift"]);
    let rows = jacobian["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 6);
    assert!(rows.iter().all(|row| row.as_array().unwrap().len() == columns.len()));
    // d pr2R / d base_x is world x; the torso lifts it along z.
    assert_eq!(rows[0][0].as_f64(), Some(1.0));
    assert_eq!(rows[2][3].as_f64(), Some(1.0));
}

#[test]
fn scene_q_moves_frames_and_checks_its_names() {
    let doc = json_of(&scene_cli(&["--q", "pr2.base_x=+1.5e0, pr2.torso_lift=0.4", "--format", "json"]));
    let x = doc["frames"]["pr2R"]["position"][0].as_f64().unwrap();
    assert!((x - (0.2594 + 1.5)).abs() < 1e-3, "the base moved the gripper: {x}");
    let warnings = doc["warnings"].as_array().unwrap();
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    assert!(warnings[0].as_str().unwrap().contains("pr2.torso_lift"));
    let human = scene_cli(&["--q", "pr2.torso_lift=0.4"]);
    assert_eq!(human.code, 0);
    assert!(human.stderr.contains("warning[W0806 value-outside-limits]"), "{}", human.stderr);
    for (q, says) in [
        ("pr2.base_link=1", "fixed joint"),
        ("pr2.elbow=1", "not a configuration variable"),
        ("pr2.r_elbow_flex=big", "not a finite number"),
        ("pr2.r_elbow_flex", "not `ROBOT.JOINT=VALUE`"),
    ] {
        let run = scene_cli(&["--q", q]);
        assert_eq!(run.code, 2, "{q}: {}", run.stderr);
        assert!(run.stderr.contains("E0412") && run.stderr.contains(says), "{q}: {}", run.stderr);
    }
    let run = scene_cli(&["--jacobian", "nowhere"]);
    assert_eq!(run.code, 2);
    assert!(run.stderr.contains("unknown frame `nowhere`"), "{}", run.stderr);
}

#[test]
fn scene_svg_draws_the_member_and_follows_the_output_rule() {
    let dir = std::env::temp_dir().join(format!("irs-scene-svg-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("handover.svg");
    let _ = std::fs::remove_file(&path);
    let path_text = path.to_str().unwrap();
    let root = crate::cli::root();
    let args = ["scene", "domains/handover/domain.irsd", "domains/handover/handover.irsp", "--svg", path_text];
    let run = crate::cli::run_in(&root, &args, &[]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let svg = std::fs::read_to_string(&path).unwrap();
    assert!(svg.starts_with("<svg"), "{svg}");
    let labels: Vec<&str> =
        svg.split("</text>").filter_map(|part| part.rsplit_once('>')).map(|(_, text)| text.trim()).collect();
    for name in ["table_panda", "goal_area", "obj0", "pr2", "panda", "panda_gripper"] {
        assert!(labels.contains(&name), "{name} missing from {labels:?}");
    }
    // The goal area green, objects red, furniture grey, robots blue.
    for colour in ["#8fd694", "#ef9a9a", "#d6d6d6", "#90caf9"] {
        assert!(svg.contains(colour), "{colour} missing");
    }
    let again = crate::cli::run_in(&root, &args, &[]);
    assert_eq!(again.code, 2);
    assert!(again.stderr.contains("E0902"), "{}", again.stderr);
    let mut forced = args.to_vec();
    forced.push("--force");
    assert_eq!(crate::cli::run_in(&root, &forced, &[]).code, 0);
    std::fs::remove_dir_all(&dir).unwrap();
}
