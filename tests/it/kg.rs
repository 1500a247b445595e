//! Integration tests: the knowledge graph — per-member graphs of any member, `irsc kg
//! --scenario` (member selection shared with `irsc plan`), the JSON form, and the unit graph the
//! lints query.

use std::collections::BTreeSet;

use irs::kg::{build, NodeKind, Relation};

use crate::check::unit_from;
use crate::cli::Sandbox;
use crate::common::Built;

const DOMAIN: &str = "domains/serving/domain.irsd";
const PROBLEM: &str = "domains/serving/serving.irsp";
/// A member other than the first (`n=1,goal_at=counter,tray_at=counter`).
const MEMBER: &str = "n=3,goal_at=dining,tray_at=kitchen";

fn serving() -> Sandbox {
    let sandbox = Sandbox::new("kg-member");
    sandbox.copy(DOMAIN);
    sandbox.copy(PROBLEM);
    sandbox
}

#[test]
fn scenario_dumps_the_named_member_and_not_the_first() {
    let sandbox = serving();
    let run = sandbox.run(&["kg", DOMAIN, PROBLEM, "--scenario", MEMBER]);
    assert_eq!(run.code, 0, "{}\n{}", run.stdout, run.stderr);
    let dump = &run.stdout;
    // Three items, the tray on the kitchen table, the dining goal region.
    for line in [
        "  object:obj2\n",
        "  const:kitchen_table -init:on-> object:tray\n",
        "  object:dining_goal -goal:on-> object:obj2\n",
        "  object:obj1 -has_body-> body:obj1\n",
        "  body:tray -rests_on-> body:kitchen_table\n",
        "  body:dining_goal -rests_on-> body:dining_table\n",
        "  const:kitchen_counter -aliased_as-> alias:table_south\n",
        "  problem:serving -declares-> object:obj2\n",
    ] {
        assert!(dump.contains(line), "missing {line:?} in\n{dump}");
    }
    // Nothing of the first member: it has one item, the tray on the counter, the counter goal.
    for absent in ["object:kitchen_counter_goal", "const:kitchen_counter -init:on-> object:tray"] {
        assert!(!dump.contains(absent), "{absent} is the first member's, in\n{dump}");
    }
    // Without `--scenario` the graph is the first member's, the same as naming it.
    let default = sandbox.run(&["kg", DOMAIN, PROBLEM]);
    let first = sandbox.run(&["kg", DOMAIN, PROBLEM, "--scenario", "n=1,goal_at=counter,tray_at=counter"]);
    assert_eq!(default.code, 0, "{}", default.stderr);
    assert_eq!(default.stdout, first.stdout);
    assert_ne!(default.stdout, run.stdout);
    // `--triples` gives the same edges.
    let triples = sandbox.run(&["kg", "--triples", DOMAIN, PROBLEM, "--scenario", MEMBER]);
    let edges = dump.lines().filter(|l| l.contains("-> ")).count();
    assert_eq!(triples.stdout.lines().count(), edges);
}

#[test]
fn unknown_members_fail_as_in_plan() {
    let sandbox = serving();
    for scenario in ["n=9", "m=1", "n"] {
        let kg = sandbox.run(&["kg", DOMAIN, PROBLEM, "--scenario", scenario]);
        let plan = sandbox.run(&["plan", DOMAIN, PROBLEM, "--scenario", scenario]);
        assert_eq!(kg.code, 2, "{}", kg.stderr);
        assert_eq!(kg.stdout, "");
        assert_eq!(kg.stderr, plan.stderr, "`--scenario {scenario}`: kg and plan disagree");
    }
    let kg = sandbox.run(&["kg", DOMAIN, PROBLEM, "--scenario", "n=9"]);
    assert!(kg.stderr.contains("no member of problem `serving` matches `n=9`"), "{}", kg.stderr);
    // A member needs exactly one problem.
    let none = sandbox.run(&["kg", DOMAIN, "--scenario", "n=1"]);
    assert_eq!(none.code, 2, "{}", none.stderr);
    assert!(none.stderr.contains("no problem file"), "{}", none.stderr);
    sandbox.write("domains/serving/other.irsp", "problem other for serving\nobject cup: item\n");
    let two = sandbox.run(&["kg", DOMAIN, PROBLEM, "domains/serving/other.irsp", "--scenario", "n=1"]);
    assert_eq!(two.code, 2, "{}", two.stderr);
    assert!(two.stderr.contains("exactly one problem"), "{}", two.stderr);
}

#[test]
fn json_lists_sorted_nodes_and_edges_between_them() {
    let sandbox = serving();
    let run = sandbox.run(&["kg", DOMAIN, PROBLEM, "--scenario", MEMBER, "--format", "json"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let value: serde_json::Value = serde_json::from_str(&run.stdout).unwrap();
    let units = value["units"].as_array().unwrap();
    assert_eq!(units.len(), 1);
    let unit = &units[0];
    assert_eq!(unit["domain"], "serving");
    assert_eq!(unit["problem"], "serving");
    assert_eq!(unit["member"], MEMBER);
    let nodes = unit["nodes"].as_array().unwrap();
    let ids: Vec<&str> = nodes.iter().map(|n| n["id"].as_str().unwrap()).collect();
    let mut sorted = ids.clone();
    sorted.sort_unstable();
    sorted.dedup();
    assert_eq!(ids, sorted, "node ids are sorted and unique");
    for node in nodes {
        assert_eq!(node.as_object().unwrap().len(), 3, "{node}");
        assert_eq!(node["id"], format!("{}:{}", node["kind"].as_str().unwrap(), node["name"].as_str().unwrap()));
    }
    let known: BTreeSet<&str> = ids.iter().copied().collect();
    let edges = unit["edges"].as_array().unwrap();
    let mut keys = Vec::new();
    for edge in edges {
        let (from, relation, to) =
            (edge["from"].as_str().unwrap(), edge["relation"].as_str().unwrap(), edge["to"].as_str().unwrap());
        assert!(known.contains(from) && known.contains(to), "{edge}");
        let kind = edge["kind"].as_str().unwrap();
        // The relation's text is its kind and its predicate, position or verdict.
        let expected = match (&edge["predicate"], &edge["position"], &edge["verdict"]) {
            (serde_json::Value::String(pred), serde_json::Value::Null, serde_json::Value::Null) => {
                format!("{kind}:{pred}")
            }
            (serde_json::Value::Null, serde_json::Value::Number(n), serde_json::Value::Null) => format!("{kind}{n}"),
            (serde_json::Value::Null, serde_json::Value::Null, serde_json::Value::String(v)) => format!("{kind}:{v}"),
            (serde_json::Value::Null, serde_json::Value::Null, serde_json::Value::Null) => kind.to_string(),
            other => panic!("an edge with two parameters: {other:?}"),
        };
        assert_eq!(relation, expected, "{edge}");
        keys.push(format!("{from}\t{relation}\t{to}"));
    }
    // The same edges, in the same order, as the triples.
    let triples = sandbox.run(&["kg", "--triples", DOMAIN, PROBLEM, "--scenario", MEMBER]);
    assert_eq!(keys, triples.stdout.lines().collect::<Vec<_>>());
    assert!(keys.contains(&"problem:serving\tdeclares\tobject:obj2".to_string()));
    // JSON and `--triples` are two forms: asking for both is a usage error.
    let both = sandbox.run(&["kg", "--triples", "--format", "json", DOMAIN, PROBLEM]);
    assert_eq!(both.code, 2, "{}", both.stderr);
}

#[test]
fn every_member_of_a_family_has_its_own_graph() {
    let domain = "domain d\ntype item\ntype surface\nconstant counter: surface\npredicate on(s: surface, o: item)\naction pick(o: item, s: surface)\n  pre on(s, o)\n  eff not on(s, o)\n";
    let problem =
        "problem p for d\nparam n in 1..3\nobject cup{i}: item for i in 0..n - 1\ninit on(counter, cup{i}) for i in 0..n - 1\n";
    let (unit, diags) = unit_from("members", &format!("#- d.irsd\n{domain}#- p.irsp\n{problem}"));
    assert!(diags.is_empty());
    let lowered = irs::lower::lower_unit(&unit);
    let unit_graph = build::unit(&unit, &lowered);
    let problem = lowered.problems.first().unwrap();
    assert_eq!(problem.instances().len(), 3);
    // The unit graph holds no member.
    assert!(unit_graph.nodes_of(NodeKind::Object).next().is_none());
    for (index, instance) in problem.instances().iter().enumerate() {
        let kg = build::member(&unit_graph, instance);
        let objects: Vec<&str> = kg.nodes_of(NodeKind::Object).map(|(_, name)| name).collect();
        let expected: Vec<String> = (0..=index).map(|i| format!("cup{i}")).collect();
        assert_eq!(objects, expected, "member {}", instance.member);
        let counter = kg.node(NodeKind::Constant, "counter").unwrap();
        let facts = kg.out_edges(counter).into_iter().filter(|(r, _)| **r == Relation::Init("on".into())).count();
        assert_eq!(facts, index + 1, "member {}", instance.member);
    }
}

#[test]
fn the_unit_graph_answers_the_unused_lints() {
    // `bowl` is only a quantified variable's type in a problem, `crate` nothing's; `broken` is
    // only mentioned by a goal fact no member expands (`n` is 0), `lost` by nothing.
    let domain = "domain d\ntype item\ntype bowl\ntype crate\npredicate on(o: item)\npredicate broken(o: item)\npredicate lost(o: item)\naction pick(o: item)\n  pre on(o)\n  eff not on(o)\n";
    let problem = "problem p for d\nparam n in [0]\nobject cup: item\ngoal broken(cup{i}) for i in 0..n - 1\ngoal forall b: bowl: on(b)\n";
    let (unit, diags) = unit_from("lints", &format!("#- d.irsd\n{domain}#- p.irsp\n{problem}"));
    assert!(diags.is_empty());
    let lowered = irs::lower::lower_unit(&unit);
    let kg = &build::unit(&unit, &lowered);
    let problem = kg.node(NodeKind::Problem, "p").unwrap();
    let edges = kg.out_edges(problem);
    let has = |relation: Relation, kind: NodeKind, name: &str| {
        edges.iter().any(|(r, target)| **r == relation && *target == kg.node(kind, name).unwrap())
    };
    assert!(has(Relation::Binds, NodeKind::Type, "bowl"));
    assert!(has(Relation::DeclaresType, NodeKind::Type, "item"));
    assert!(has(Relation::Mentions, NodeKind::Predicate, "broken"));
    let crate_type = kg.node(NodeKind::Type, "crate").unwrap();
    assert!(kg.in_edges(crate_type).is_empty());
    let (_, diags) = irs::check::check_unit(&unit);
    let warned: Vec<&str> = diags.iter().map(|d| d.message.as_str()).collect();
    assert!(warned.contains(&"type `crate` is never used"), "{warned:?}");
    assert!(warned.contains(&"predicate `lost` is never used"), "{warned:?}");
    assert!(!warned.iter().any(|m| m.contains("`bowl`") || m.contains("`broken`")), "{warned:?}");
}
