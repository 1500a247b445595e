//! LM-cut against exact costs: on random small ground tasks with action costs (zero included),
//! negative and disjunctive preconditions and conditional effects, the optimal cost h* of every
//! reachable state is computed here by Dijkstra over the explicit state graph, independently of
//! the planner, and LM-cut must lie between h_max and h* in every state (admissible, and never
//! weaker than h_max), be infinite exactly where no goal is reachable, and A* with it must find
//! plans of cost h*(init).

use std::collections::{BTreeMap, BinaryHeap, VecDeque};

use irs::model::{Formula, GroundAtom};
use irs::plan::ground::{Action, CondEffect, Task};
use irs::plan::search::heuristic::{h_combine, Combine};
use irs::plan::search::lmcut::LmCut;
use irs::plan::search::relevance;
use irs::plan::search::{search, Algorithm, Heuristic, Options, Outcome, Stats};
use proptest::prelude::*;

fn config() -> ProptestConfig {
    let cases = std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(192);
    ProptestConfig { cases, failure_persistence: None, ..ProptestConfig::default() }
}

const FACTS: u32 = 7;

fn facts(max: usize) -> impl Strategy<Value = Vec<u32>> {
    prop::collection::btree_set(0..FACTS, 0..=max).prop_map(|s| s.into_iter().collect())
}

/// `True`, a negated fact, or a disjunction of two facts.
fn other() -> impl Strategy<Value = Formula<u32>> {
    prop_oneof![
        3 => Just(Formula::True),
        1 => (0..FACTS).prop_map(|f| Formula::Not(Box::new(Formula::Atom(f)))),
        1 => (0..FACTS, 0..FACTS).prop_map(|(a, b)| Formula::Or(vec![Formula::Atom(a), Formula::Atom(b)])),
    ]
}

fn cond_effect() -> impl Strategy<Value = CondEffect> {
    (0..FACTS, facts(2), facts(1)).prop_map(|(c, add, del)| CondEffect { cond: Formula::Atom(c), add, del })
}

fn action() -> impl Strategy<Value = Action> {
    let costs = prop_oneof![Just(0.0), Just(1.0), Just(2.0), Just(3.0), Just(5.0)];
    (facts(2), facts(1), other(), facts(2), facts(2), prop::collection::vec(cond_effect(), 0..=2), costs).prop_map(
        |(pre_pos, pre_neg, pre_other, add, del, cond, cost)| Action {
            name: "a".into(),
            args: vec![],
            objects: vec![],
            pre_neg: pre_neg.into_iter().filter(|f| !pre_pos.contains(f)).collect(),
            pre_pos,
            pre_other,
            add,
            del,
            cond,
            cost,
        },
    )
}

fn task() -> impl Strategy<Value = Task> {
    (prop::collection::vec(action(), 1..10), facts(3), prop::collection::btree_set(0..FACTS, 1..=3)).prop_map(
        |(actions, init, goal)| Task {
            facts: (0..FACTS).map(|i| GroundAtom { pred: format!("f{i}"), args: vec![] }).collect(),
            actions,
            init,
            goal_pos: goal.into_iter().collect(),
            goal_neg: vec![],
            goal_other: Formula::True,
            goal_possible: true,
        },
    )
}

/// A* with LM-cut without budgets.
fn astar_lmcut_options() -> Options {
    Options {
        algorithm: Algorithm::Astar,
        heuristic: Heuristic::Lmcut,
        budget_nodes: None,
        budget_time: None,
        budget_memory: None,
    }
}

/// Every state reachable from the initial one (a state is one word: seven facts), and h* of
/// each by Dijkstra backwards from the goal states over the explicit graph.
fn exact_costs(task: &Task) -> BTreeMap<u64, f64> {
    let init = task.init_state();
    let mut edges: Vec<(u64, u64, f64)> = Vec::new();
    let mut seen = BTreeMap::from([(init[0], ())]);
    let mut queue = VecDeque::from([init[0]]);
    while let Some(state) = queue.pop_front() {
        for action in &task.actions {
            if !task.applicable(action, &[state]) {
                continue;
            }
            let next = task.apply(action, &[state])[0];
            edges.push((state, next, action.cost));
            if seen.insert(next, ()).is_none() {
                queue.push_back(next);
            }
        }
    }
    let mut cost: BTreeMap<u64, f64> = seen.keys().map(|s| (*s, f64::INFINITY)).collect();
    #[derive(PartialEq)]
    struct Entry(f64, u64);
    impl Eq for Entry {}
    impl PartialOrd for Entry {
        fn partial_cmp(&self, other: &Entry) -> Option<std::cmp::Ordering> {
            Some(self.cmp(other))
        }
    }
    impl Ord for Entry {
        fn cmp(&self, other: &Entry) -> std::cmp::Ordering {
            other.0.total_cmp(&self.0).then(other.1.cmp(&self.1))
        }
    }
    let mut heap = BinaryHeap::new();
    for state in seen.keys() {
        if task.is_goal(&[*state]) {
            cost.insert(*state, 0.0);
            heap.push(Entry(0.0, *state));
        }
    }
    while let Some(Entry(c, state)) = heap.pop() {
        if c > cost[&state] {
            continue;
        }
        for (from, _, w) in edges.iter().filter(|(_, to, _)| *to == state) {
            if c + w < cost[from] {
                cost.insert(*from, c + w);
                heap.push(Entry(c + w, *from));
            }
        }
    }
    cost
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn lmcut_lies_between_hmax_and_the_optimal_cost(task in task()) {
        let exact = exact_costs(&task);
        let mut lmcut = LmCut::new(&task);
        for (state, star) in &exact {
            let h = lmcut.h(&[*state]);
            let hmax = h_combine(&task, &[*state], Combine::Max);
            if star.is_finite() {
                prop_assert!(h <= *star + 1e-9, "state {state:07b}: LM-cut {h} > h* {star}");
            }
            // h_max is infinite exactly on relaxed dead ends, and LM-cut with it.
            prop_assert_eq!(h.is_finite(), hmax.is_finite(), "state {:07b}", state);
            if hmax.is_finite() {
                prop_assert!(h >= hmax - 1e-9, "state {state:07b}: LM-cut {h} < h_max {hmax}");
            }
        }
        let options = astar_lmcut_options();
        let star = exact[&task.init_state()[0]];
        match search(&task, &options) {
            Outcome::Found { cost, .. } => prop_assert!((cost - star).abs() < 1e-9, "A* found {cost}, h* is {star}"),
            Outcome::Unsolvable { .. } => prop_assert!(star.is_infinite(), "A* found no plan, h* is {star}"),
            Outcome::Budget { .. } => prop_assert!(false, "no budget was set"),
        }
    }
}

/// A hand-made case where counting an action once per conditional effect would overestimate:
/// one action of cost 1 whose two conditional effects reach both goal facts.
#[test]
fn an_action_with_two_conditional_effects_is_paid_once() {
    let atom = |i: u32| GroundAtom { pred: format!("f{i}"), args: vec![] };
    let task = Task {
        facts: (0..3).map(atom).collect(),
        actions: vec![Action {
            name: "both".into(),
            args: vec![],
            objects: vec![],
            pre_pos: vec![],
            pre_neg: vec![],
            pre_other: Formula::True,
            add: vec![],
            del: vec![],
            cond: vec![
                CondEffect { cond: Formula::Atom(0), add: vec![1], del: vec![] },
                CondEffect { cond: Formula::Atom(0), add: vec![2], del: vec![] },
            ],
            cost: 1.0,
        }],
        init: vec![0],
        goal_pos: vec![1, 2],
        goal_neg: vec![],
        goal_other: Formula::True,
        goal_possible: true,
    };
    assert_eq!(LmCut::new(&task).h(&task.init_state()), 1.0);
}

/// On a chain of unit-cost steps LM-cut finds one landmark per step, more than h_max's 1 at
/// the start of a two-goal task.
#[test]
fn lmcut_adds_landmarks_where_hmax_takes_the_maximum() {
    let atom = |i: u32| GroundAtom { pred: format!("f{i}"), args: vec![] };
    let step = |from: u32, to: u32| Action {
        name: format!("s{to}"),
        args: vec![],
        objects: vec![],
        pre_pos: vec![from],
        pre_neg: vec![],
        pre_other: Formula::True,
        add: vec![to],
        del: vec![],
        cond: vec![],
        cost: 1.0,
    };
    let task = Task {
        facts: (0..3).map(atom).collect(),
        actions: vec![step(0, 1), step(0, 2)],
        init: vec![0],
        goal_pos: vec![1, 2],
        goal_neg: vec![],
        goal_other: Formula::True,
        goal_possible: true,
    };
    let state = task.init_state();
    assert_eq!(h_combine(&task, &state, Combine::Max), 1.0);
    assert_eq!(LmCut::new(&task).h(&state), 2.0);
}

/// A STRIPS action for the hand-made cases below.
fn strips(name: &str, pre: &[u32], add: &[u32], del: &[u32], cost: f64) -> Action {
    Action {
        name: name.into(),
        args: vec![],
        objects: vec![],
        pre_pos: pre.to_vec(),
        pre_neg: vec![],
        pre_other: Formula::True,
        add: add.to_vec(),
        del: del.to_vec(),
        cond: vec![],
        cost,
    }
}

fn strips_task(facts: u32, actions: Vec<Action>, init: &[u32], goal: &[u32]) -> Task {
    Task {
        facts: (0..facts).map(|i| GroundAtom { pred: format!("f{i}"), args: vec![] }).collect(),
        actions,
        init: init.to_vec(),
        goal_pos: goal.to_vec(),
        goal_neg: vec![],
        goal_other: Formula::True,
        goal_possible: true,
    }
}

/// The cut's operators stop the walk from the state: `b` reaches the goal zone {f2} and also
/// adds f3, the precondition choice of `c`. Following f3 (the paper's wording) puts `c` in the
/// first cut too, which then takes 3 off `c` and leaves only 3 in all; not following it (Fast
/// Downward's rule) leaves `c` its cost for the second cut {a, c} over f5, and LM-cut finds the
/// optimum 5 (`a` then `b`).
#[test]
fn a_cut_operators_other_effects_are_not_followed() {
    let task = strips_task(
        6,
        vec![
            strips("a", &[], &[5], &[], 2.0),
            strips("b", &[], &[2, 3], &[], 3.0),
            strips("c", &[0, 3], &[2, 5], &[], 3.0),
        ],
        &[0],
        &[2, 5],
    );
    let state = task.init_state();
    assert_eq!(h_combine(&task, &state, Combine::Max), 3.0);
    assert_eq!(LmCut::new(&task).h(&state), 5.0);
}

fn astar_lmcut(task: &Task) -> (f64, Stats) {
    match search(task, &astar_lmcut_options()) {
        Outcome::Found { cost, stats, .. } => (cost, stats),
        other => panic!("expected a plan, got {other:?}"),
    }
}

/// The projection keeps what can matter for the goal f2 (the chain `s1`, `s2` and `clear`,
/// whose delete enables `s2`'s negative precondition) with its effects on relevant facts, and
/// drops the zero-cost toggles of facts nothing needs; A* with LM-cut then expands the chain's
/// states only, not every combination of the toggled facts, at the same optimal cost.
#[test]
fn the_relevance_projection_keeps_what_can_matter_and_merges_the_rest() {
    let mut s2 = strips("s2", &[1], &[2], &[], 1.0);
    s2.pre_neg = vec![6];
    let mut actions = vec![strips("s1", &[0], &[1, 3], &[], 1.0), s2, strips("clear", &[], &[], &[6], 1.0)];
    for (i, fact) in [3u32, 4, 5].iter().enumerate() {
        actions.push(strips(&format!("t{i}"), &[], &[*fact], &[], 0.0));
        actions.push(strips(&format!("u{i}"), &[*fact], &[], &[*fact], 0.0));
    }
    let task = strips_task(7, actions, &[0, 6], &[2]);
    let projected = relevance::project(&task);
    let names: Vec<&str> = projected.actions.iter().map(|a| a.name.as_str()).collect();
    assert_eq!(names, ["s1", "s2", "clear"]);
    assert_eq!(projected.actions[0].add, [1], "s1's add of the irrelevant f3 is dropped");
    assert_eq!(projected.actions[2].del, [6], "clear's delete enables s2");
    assert_eq!(projected.facts.len(), task.facts.len());
    let (cost, stats) = astar_lmcut(&task);
    assert_eq!(cost, 3.0);
    // The states with f0, f6 then without f6, then with f1: four expansions at most, where
    // the toggles alone would make eight states of each.
    assert!(stats.expanded <= 4, "expanded {}", stats.expanded);
}

/// Visitall's 4×4 grid (IPC 2011, problem04-full): facts `at(c)` = c and `visited(c)` = 16 + c
/// for the cell c = 4x + y, a move between neighbours of cost 1 that sets both of the target,
/// and the goal to have visited every cell. The robot starts at (2, 2), visited.
fn visitall_grid(robot: u32, visited: &[u32]) -> Task {
    let mut actions = Vec::new();
    for x in 0..4i32 {
        for y in 0..4i32 {
            for (dx, dy) in [(-1, 0), (1, 0), (0, -1), (0, 1)] {
                let (nx, ny) = (x + dx, y + dy);
                if (0..4).contains(&nx) && (0..4).contains(&ny) {
                    let (from, to) = ((4 * x + y) as u32, (4 * nx + ny) as u32);
                    actions.push(strips("move", &[from], &[to, 16 + to], &[from], 1.0));
                }
            }
        }
    }
    let mut init = vec![robot];
    init.extend(visited.iter().map(|c| 16 + c));
    init.sort_unstable();
    strips_task(32, actions, &init, &(16..32).collect::<Vec<u32>>())
}

/// After the first move of visitall's problem04-full, 14 cells are unvisited and each needs a
/// move into it: 14 disjoint landmarks, so 14 ≤ h* = 14. The classic choice of the goal zone's
/// supporters gives 7 to 11 in this encoding (12 or 13 in the PDDL one; Fast Downward 26.6
/// without `border_detection` 10):
/// once the moves into the farthest cell are cut, that cell's `visited` fact is still of
/// largest h_max and pulls the next zone back over the cut moves, whose next cut then uses up
/// the moves into its neighbours. Choosing the zone's supporters on its border finds all 14,
/// and A* then expands little more than one optimal path.
#[test]
fn lmcut_finds_visitalls_disjoint_landmarks_after_the_first_move() {
    let start = 4 * 2 + 2;
    for next in [4 + 2, 4 * 2 + 1, 4 * 2 + 3, 4 * 3 + 2] {
        let task = visitall_grid(next, &[start, next]);
        assert_eq!(LmCut::new(&task).h(&task.init_state()), 14.0, "robot moved to cell {next}");
    }
    let task = visitall_grid(start, &[start]);
    assert_eq!(LmCut::new(&task).h(&task.init_state()), 15.0);
    let (cost, stats) = astar_lmcut(&task);
    assert_eq!(cost, 15.0);
    // The 16 states of one optimal path and a few of its ties.
    assert!(stats.expanded <= 25, "expanded {}", stats.expanded);
}
