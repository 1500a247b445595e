//! Integration tests: forward kinematics of the bundled robots and the reference effort of plans.

use std::path::Path;

use irs::geom::kinematics::{start_poses, Chain};
use irs::lower::family::{Base, BaseKind, Gripper, Joint, JointKind, Robot};
use irs::lower::{lower_unit, Instance, Lowered, Unit};
use irs::source::SourceFile;
use irs::syntax::{parse_domain, parse_problem, parse_rules};

struct Bundled {
    unit: Unit,
    lowered: Lowered,
}

/// Parses and lowers a bundled task with its starter rules.
fn bundled(task: &str) -> Bundled {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let read = |path: &Path| std::fs::read_to_string(root.join(path)).unwrap();
    let domain_path = Path::new("domains").join(task).join("domain.irsd");
    let problem_path = Path::new("domains").join(task).join(format!("{task}.irsp"));
    let rules_path = Path::new("rules").join(format!("{task}.irs"));
    let domain_file = SourceFile::new(domain_path.display().to_string(), read(&domain_path));
    let problem_file = SourceFile::new(problem_path.display().to_string(), read(&problem_path));
    let rules_file = SourceFile::new(rules_path.display().to_string(), read(&rules_path));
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
    Bundled { unit, lowered }
}

impl Bundled {
    fn instances(&self) -> &[Instance] {
        &self.lowered.problems[0].instances
    }

    fn member(&self, name: &str) -> &Instance {
        self.instances().iter().find(|i| i.member == name).unwrap_or_else(|| panic!("no member `{name}`"))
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
