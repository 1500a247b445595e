//! The named features of a scenario: the reference dataset's binary schema, then features read
//! off the scene and its knowledge graph (counts, facts, distances), each named by the rule
//! condition that tests it.
//!
//! The reference schema (reference-implementation.md §4) describes a scenario by where things
//! start (`obj0 on table_south`), whether a helper robot exists, where the goal is
//! (`goal at table_north`) and which actions the domain has (`action_pick`). It names things in
//! its own vocabulary; a problem file maps its names onto that vocabulary with `alias` items,
//! and names without an alias stand for themselves. Everything here is a function of the member
//! alone, so shards of a run compute the same features as the whole run.

use std::collections::BTreeSet;

use crate::cpg::row::{Feature, Ordered};
use crate::lower::Domain;
use crate::model::Instance;
use crate::syntax::ast;

/// The predicate the reference schema is stated in: `on(surface, object)`.
const ON: &str = "on";

/// The features of one member, in their fixed order. `auxiliary` lists the member's auxiliary
/// objects (the ones strategy `always` uses).
pub fn features(
    domain_ast: &ast::DomainFile,
    domain: &Domain,
    instance: &Instance,
    auxiliary: &[String],
) -> Ordered<Feature> {
    let mut out = Vec::new();
    let objects = object_order(domain_ast, instance);
    schema(domain_ast, domain, instance, auxiliary, &objects, &mut out);
    derived(domain_ast, domain, instance, &objects, &mut out);
    Ordered(out)
}

/// Domain constants in declaration order, then the problem's objects in declaration order.
fn object_order<'a>(domain_ast: &'a ast::DomainFile, instance: &'a Instance) -> Vec<&'a str> {
    let constants = domain_ast.items.iter().filter_map(|item| match item {
        ast::DomainItem::Constant(decl) => Some(decl.name.name.as_str()),
        _ => None,
    });
    constants.chain(instance.order.iter().map(String::as_str)).collect()
}

/// The dataset name of an object or body: its alias, or its own name.
fn named<'a>(instance: &'a Instance, name: &'a str) -> &'a str {
    instance.aliases.get(name).map_or(name, String::as_str)
}

fn binary(out: &mut Vec<(String, Feature)>, name: String, value: bool) {
    out.push((name, Feature::Binary(value)));
}

/// The reference schema: `X on S` for every object X that starts on something and every
/// surface S it could start on; `is_helper_exist`; `goal at S`; `action_A`.
fn schema(
    domain_ast: &ast::DomainFile,
    domain: &Domain,
    instance: &Instance,
    auxiliary: &[String],
    objects: &[&str],
    out: &mut Vec<(String, Feature)>,
) {
    let starts: BTreeSet<(&str, &str)> = instance
        .init
        .iter()
        .filter(|fact| fact.pred == ON)
        .filter_map(|fact| match fact.args.as_slice() {
            [surface, object] => Some((surface.as_str(), object.as_str())),
            _ => None,
        })
        .collect();
    let goal_targets: BTreeSet<&str> = instance
        .goal
        .iter()
        .filter(|literal| literal.positive && literal.atom.pred == ON)
        .filter_map(|literal| literal.atom.args.first().map(String::as_str))
        .collect();
    let placed: Vec<&str> = objects.iter().copied().filter(|o| starts.iter().any(|(_, x)| x == o)).collect();
    // The places objects can start on: objects of the type `on` takes first that are neither
    // placed themselves (the tray) nor goal regions, which have features of their own.
    let surface_type = domain.predicates.get(ON).and_then(|params| params.first()).map(|(_, ty)| ty.as_str());
    let of_type = |object: &str| -> bool {
        let ty = instance.objects.get(object);
        matches!((ty, surface_type), (Some(ty), Some(surface)) if domain.types.is_subtype(ty, surface))
    };
    let surfaces: Vec<&str> =
        objects.iter().copied().filter(|o| of_type(o) && !placed.contains(o) && !goal_targets.contains(o)).collect();
    for object in &placed {
        for surface in &surfaces {
            let value = starts.contains(&(*surface, *object));
            binary(out, format!("{} on {}", named(instance, object), named(instance, surface)), value);
        }
    }

    let helper = auxiliary.iter().any(|aux| instance.robots.iter().any(|r| r.grippers.iter().any(|g| &g.name == aux)));
    binary(out, "is_helper_exist".into(), helper);

    // A goal region counts as being at the table its body rests on; a target that rests on no
    // start surface (the handover goal area) stands for itself.
    let support = |target: &str| -> Option<&str> {
        let body = instance.bodies.iter().find(|body| body.name == target)?;
        body.on.as_deref().filter(|on| surfaces.contains(on))
    };
    let mut at: Vec<&str> = surfaces.clone();
    for target in objects.iter().copied().filter(|o| goal_targets.contains(o)) {
        if support(target).is_none() && !at.contains(&target) {
            at.push(target);
        }
    }
    for place in at {
        let value = goal_targets.iter().any(|target| *target == place || support(target) == Some(place));
        binary(out, format!("goal at {}", named(instance, place)), value);
    }

    for item in &domain_ast.items {
        if let ast::DomainItem::Action(action) = item {
            binary(out, format!("action_{}", action.name.name), true);
        }
    }
}

/// Features from the scene and its knowledge graph, each named by the rule condition that
/// tests it (docs/reference/rules-language.md): `count(o: T)` for every type, `init F` for
/// every initial fact, `goal F` for every goal fact, and `distance(a, b)` between every two
/// objects with bodies.
fn derived(
    domain_ast: &ast::DomainFile,
    domain: &Domain,
    instance: &Instance,
    objects: &[&str],
    out: &mut Vec<(String, Feature)>,
) {
    for item in &domain_ast.items {
        if let ast::DomainItem::Type(decl) = item {
            let ty = decl.name.name.as_str();
            let count = instance.objects.values().filter(|t| domain.types.is_subtype(t, ty)).count();
            out.push((format!("count(o: {ty})"), Feature::Number(count as f64)));
        }
    }
    for fact in &instance.init {
        binary(out, format!("init {}", fact.text()), true);
    }
    for literal in &instance.goal {
        let not = if literal.positive { "" } else { "not " };
        binary(out, format!("goal {not}{}", literal.atom.text()), true);
    }
    let bodies: Vec<(&str, [f64; 3])> = objects
        .iter()
        .filter_map(|o| instance.bodies.iter().find(|b| b.name == *o).map(|b| (*o, b.position)))
        .collect();
    // Two domain constants are furniture every member has; their distance tells members apart
    // only if the scene moves furniture, and then a member's own objects still measure it.
    let constant = |name: &str| domain.constants.contains_key(name);
    for (i, (a, pa)) in bodies.iter().enumerate() {
        for (b, pb) in bodies.iter().skip(i + 1).filter(|(b, _)| !(constant(a) && constant(b))) {
            let squared: f64 = pa.iter().zip(pb).map(|(x, y)| (x - y) * (x - y)).sum();
            out.push((format!("distance({a}, {b})"), Feature::Number(round(squared.sqrt()))));
        }
    }
}

/// Distances to the micrometre: enough for any threshold a rule states, and short on the line.
fn round(value: f64) -> f64 {
    (value * 1e6).round() / 1e6
}
