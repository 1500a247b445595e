//! One family member written as a PDDL problem of an exported domain.

use std::fmt::Write as _;

use super::{pddl_type, DomainExport, Names};
use crate::model::{GroundAtom, Instance};

/// An exported problem: its PDDL name, its text, and every name it uses.
#[derive(Clone, Debug)]
pub struct ProblemExport {
    pub name: String,
    pub text: String,
    /// The domain's names extended by the problem's objects: map a native plan with
    /// [`Names::step`] to compare it with a plan of the re-imported task.
    pub names: Names,
}

/// Writes one member as `(define (problem NAME) (:domain D) ...)`. `name` is the problem's name
/// (mapped like any other name). Objects are listed in the member's declaration order, then any
/// other object by name, which is the order the grounder binds them in, so breadth-first search
/// finds the same plan on the re-imported task.
pub fn export_problem(domain: &DomainExport, instance: &Instance, name: &str) -> ProblemExport {
    let mut names = domain.names.clone();
    // Like the domain's, the problem's name has a namespace of its own.
    let problem_name = super::names::base_name(name);
    let is_constant = |object: &str| domain.constants.iter().any(|(c, _)| c == object);
    let mut objects: Vec<(&str, &str)> = Vec::new();
    for object in &instance.order {
        if let Some(ty) = instance.objects.get(object) {
            if !is_constant(object) && !objects.iter().any(|(o, _)| o == object) {
                objects.push((object, ty));
            }
        }
    }
    for (object, ty) in &instance.objects {
        if !is_constant(object) && !objects.iter().any(|(o, _)| o == object) {
            objects.push((object, ty));
        }
    }
    for (object, _) in &objects {
        names.insert(object);
    }

    let mut out = String::new();
    let _ = writeln!(out, "; Exported by irsc from problem `{}`.", instance.problem);
    if !instance.member.is_empty() {
        let _ = writeln!(out, "; Member `{}`.", instance.member);
    }
    if !instance.bodies.is_empty() || !instance.robots.is_empty() {
        out.push_str("; Bodies and robots (the scene) have no PDDL counterpart and are dropped.\n");
    }
    let _ = writeln!(out, "(define (problem {problem_name})");
    let _ = writeln!(out, "  (:domain {})", domain.name);
    if instance.goal.iter().any(|literal| !literal.positive)
        && !domain.requirements.contains(&":negative-preconditions")
    {
        out.push_str("  (:requirements :negative-preconditions)\n");
    }
    out.push_str("  (:objects");
    for (object, ty) in &objects {
        let _ = write!(out, "\n    {}", names.pddl(object));
        if domain.typed {
            let _ = write!(out, " - {}", pddl_type(&names, ty));
        }
    }
    out.push_str(")\n  (:init");
    // The member's facts and the type predicates' facts sorted together, as one list: on
    // re-import the type facts are ordinary facts, so a re-export writes the same order.
    let mut facts: Vec<String> = instance.init.iter().map(|atom| fact(&names, atom)).collect();
    let typed_objects = domain.constants.iter().map(|(c, t)| (c.as_str(), t.as_str())).chain(objects.iter().copied());
    for (object, ty) in typed_objects {
        for pred in domain.type_facts.get(ty).into_iter().flatten() {
            facts.push(format!("({pred} {})", names.pddl(object)));
        }
    }
    facts.sort();
    facts.dedup();
    for text in &facts {
        let _ = write!(out, "\n    {text}");
    }
    if domain.costs {
        out.push_str("\n    (= (total-cost) 0)");
    }
    out.push_str(")\n  (:goal (and");
    for literal in &instance.goal {
        let text = fact(&names, &literal.atom);
        if literal.positive {
            let _ = write!(out, "\n    {text}");
        } else {
            let _ = write!(out, "\n    (not {text})");
        }
    }
    out.push_str("))");
    if domain.costs {
        out.push_str("\n  (:metric minimize (total-cost))");
    }
    out.push_str(")\n");
    ProblemExport { name: problem_name, text: out, names }
}

fn fact(names: &Names, atom: &GroundAtom) -> String {
    let mut text = format!("({}", names.pddl(&atom.pred));
    for arg in &atom.args {
        text.push(' ');
        text.push_str(&names.pddl(arg));
    }
    text.push(')');
    text
}
