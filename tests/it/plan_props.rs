//! Property tests of the planner: on random room graphs, the searches agree with a shortest-path
//! computation done independently here, every plan validates, and Ψ chaining through a random
//! intermediate room costs exactly the two legs.

use std::collections::VecDeque;

use irs::decide::{SubGoal, SubGoalKind};
use irs::model::{Formula, GroundAtom, Literal};
use irs::plan::chain::{chain, End};
use irs::plan::ground::ground;
use irs::plan::search::{search, Algorithm, Heuristic, Options, Outcome};
use irs::plan::validate::validate;
use proptest::prelude::*;

use crate::common::Built;
use crate::common::{lower_text, ROOMS};

fn config() -> ProptestConfig {
    let cases = std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(128);
    ProptestConfig { cases, failure_persistence: None, ..ProptestConfig::default() }
}

/// A random directed graph: the number of rooms and its doors.
fn graph() -> impl Strategy<Value = (usize, Vec<(usize, usize)>)> {
    (2usize..9).prop_flat_map(|rooms| {
        let pairs = prop::collection::vec((0..rooms, 0..rooms), 0..rooms * 3);
        (Just(rooms), pairs)
    })
}

fn problem(rooms: usize, doors: &[(usize, usize)]) -> String {
    let mut text = String::from("problem p for rooms\n");
    for room in 0..rooms {
        text.push_str(&format!("object r{room}: room\n"));
    }
    text.push_str("init at(r0)\n");
    for (a, b) in doors {
        text.push_str(&format!("init door(r{a}, r{b})\n"));
    }
    text.push_str(&format!("goal at(r{})\n", rooms - 1));
    text
}

/// Shortest path lengths from `from` by breadth-first search over the door list.
fn distances(rooms: usize, doors: &[(usize, usize)], from: usize) -> Vec<Option<usize>> {
    let mut dist = vec![None; rooms];
    dist[from] = Some(0);
    let mut queue = VecDeque::from([from]);
    while let Some(room) = queue.pop_front() {
        for (_, b) in doors.iter().filter(|(a, _)| *a == room) {
            if dist[*b].is_none() {
                dist[*b] = Some(dist[room].unwrap() + 1);
                queue.push_back(*b);
            }
        }
    }
    dist
}

fn lowered(rooms: usize, doors: &[(usize, usize)]) -> (irs::syntax::ast::DomainFile, irs::lower::Lowered) {
    lower_text(ROOMS, &problem(rooms, doors))
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn searches_agree_with_shortest_paths((rooms, doors) in graph()) {
        let (_, lowered) = lowered(rooms, &doors);
        let instance = &lowered.problems[0].instances()[0];
        let task = ground(&lowered.ir, instance).unwrap();
        let expected = distances(rooms, &doors, 0)[rooms - 1];
        let runs = [
            (Algorithm::Bfs, Heuristic::Blind, true),
            (Algorithm::Astar, Heuristic::Hmax, true),
            (Algorithm::Astar, Heuristic::Blind, true),
            (Algorithm::Gbfs, Heuristic::Hff, false),
            (Algorithm::Gbfs, Heuristic::Hadd, false),
        ];
        for (algorithm, heuristic, optimal) in runs {
            let options = Options { algorithm, heuristic, budget_nodes: None, budget_time: None, budget_memory: None };
            match (search(&task, &options), expected) {
                (Outcome::Found { plan, cost, .. }, Some(length)) => {
                    let valid = validate(&lowered.ir, instance, &plan);
                    prop_assert!(valid.is_ok(), "{algorithm:?}: {:?}", valid);
                    prop_assert_eq!(cost, plan.len() as f64);
                    if optimal {
                        prop_assert_eq!(plan.len(), length, "{:?} {:?}", algorithm, heuristic);
                    } else {
                        prop_assert!(plan.len() >= length);
                    }
                }
                (Outcome::Unsolvable { .. }, None) => {}
                (outcome, expected) => {
                    return Err(TestCaseError::fail(format!("{algorithm:?} {heuristic:?}: {outcome:?}, expected {expected:?}")));
                }
            }
        }
    }

    #[test]
    fn chaining_through_a_room_costs_both_legs((rooms, doors) in graph(), via in 0usize..9) {
        let via = via % rooms;
        let (_, lowered) = lowered(rooms, &doors);
        let instance = &lowered.problems[0].instances()[0];
        let task = ground(&lowered.ir, instance).unwrap();
        let at = |room: usize| Literal { positive: true, atom: GroundAtom { pred: "at".into(), args: vec![format!("r{room}")] } };
        let sub_goal = |kind, room: usize| SubGoal {
            kind,
            auxiliary: None,
            object: None,
            text: at(room).text(),
            cond: Formula::Atom(at(room)),
            literals: Some(vec![at(room)]),
            actions: None,
        };
        let psi = [sub_goal(SubGoalKind::Prepare, via), sub_goal(SubGoalKind::Share, rooms - 1)];
        let options = Options { algorithm: Algorithm::Bfs, heuristic: Heuristic::Blind, budget_nodes: None, budget_time: None, budget_memory: None };
        let chained = chain(&task, instance, &psi, &[], &options).unwrap();
        let first = distances(rooms, &doors, 0)[via];
        let second = distances(rooms, &doors, via)[rooms - 1];
        match (first, second) {
            (Some(a), Some(b)) => {
                prop_assert_eq!(chained.end, End::Found);
                prop_assert_eq!(chained.phases[0].plan.len(), a);
                prop_assert_eq!(chained.plan.len(), a + b);
                prop_assert!(validate(&lowered.ir, instance, &chained.plan).is_ok());
            }
            (first, _) => {
                prop_assert_eq!(chained.end, End::Unsolvable);
                prop_assert!(chained.plan.is_empty());
                // The chain stops at the first unreachable phase.
                prop_assert_eq!(chained.phases.len(), if first.is_none() { 1 } else { 2 });
            }
        }
    }
}
