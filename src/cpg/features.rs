//! The features of a scenario as typed keys: the reference dataset's binary schema (the thesis'
//! export vocabulary), then rule conditions (counts, initial and goal facts, distances) whose
//! values are the decision's own evaluation of them on the member.
//!
//! The reference schema (reference-implementation.md §4) describes a scenario by where things
//! start (`obj0 on table_south`), whether a helper robot exists, where the goal is
//! (`goal at table_north`) and which actions the domain has (`action_pick`). It names things in
//! its own vocabulary; a problem file maps its names onto that vocabulary with `alias` items,
//! and names without an alias stand for themselves. These keys are kept for the exports that
//! compare with the thesis and are no rule conditions (docs/reference/dataset.md says why).
//!
//! Every other key is a rule condition: [`FeatureKey::condition`] builds it as an IR condition
//! (or a numeric feature of one), its dataset name is the condition's `.irs` text, and its value
//! in the row is what `lower::eval::World` — the decision's evaluator — gives on the member, so
//! a rule a learner writes from a feature decides exactly as the feature's value says.
//! Everything here is a function of the member alone, so shards of a run compute the same
//! features as the whole run.

use std::collections::BTreeSet;
use std::fmt;

use crate::cpg::row::{Feature, Ordered};
use crate::ir;
use crate::lower::eval::World;
use crate::model::{GroundAtom, Instance};
use crate::source::Span;
use crate::syntax::ast::Qualifier;

/// The predicate the reference schema is stated in: `on(surface, object)`.
const ON: &str = "on";

/// The variable of a count feature, `o` in `count(o: item)`.
const COUNT_VAR: &str = "o";

/// What a dataset feature is. The dataset name of a key is its `Display` text, the one place
/// that spells it; for a rule condition that text is the condition in the rule language.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum FeatureKey {
    /// Reference schema: `X on S`, the object starts on the surface. Both names are dataset
    /// names (aliases where the problem gives one).
    StartsOn { object: String, surface: String },
    /// Reference schema: `is_helper_exist`, an auxiliary object is a robot's gripper.
    HelperExists,
    /// Reference schema: `goal at S`, a goal target is S or rests on S (a dataset name).
    GoalAt { place: String },
    /// Reference schema: `action_A`, the domain has action A.
    HasAction { action: String },
    /// `count(o: T)`: the member's objects of type T, subtypes and constants included.
    Count { ty: String },
    /// `init F`: the initial state holds F.
    Init(GroundAtom),
    /// `goal F`: the goal holds F.
    Goal(GroundAtom),
    /// `goal not F`: the goal requires F to be false. Recorded for the exports, but no rule
    /// condition: `goal p(..)` asks the positive goal facts only, and `not goal p(..)` means
    /// "p(..) is not a goal", which is not the same.
    GoalNot(GroundAtom),
    /// `distance(a, b)`: metres between two bodies' centres in their initial poses.
    Distance { from: String, to: String },
}

/// The rule condition a key stands for: a condition (binary features) or the numeric feature a
/// threshold compares (`count(o: item) >= 2`, `distance(a, b) <= 1.5`).
#[derive(Clone, Debug, PartialEq)]
pub enum Condition {
    Holds(ir::Cond),
    Value(ir::Num),
}

impl FeatureKey {
    /// True for the reference schema's keys: the thesis' export vocabulary, named through the
    /// problem's aliases, which has no rule condition.
    pub fn is_reference_schema(&self) -> bool {
        matches!(
            self,
            FeatureKey::StartsOn { .. }
                | FeatureKey::HelperExists
                | FeatureKey::GoalAt { .. }
                | FeatureKey::HasAction { .. }
        )
    }

    /// True for the keys that are rule conditions (counts, positive initial and goal facts,
    /// distances): the features a learner may write a rule from. Decided by the key alone, so a
    /// reader of rows can tell from [`FeatureKey::from_name`] without the domain.
    pub fn is_rule_condition(&self) -> bool {
        matches!(
            self,
            FeatureKey::Count { .. } | FeatureKey::Init(_) | FeatureKey::Goal(_) | FeatureKey::Distance { .. }
        )
    }

    /// The key's rule condition over `domain`, as a rule's `when` holds it (the auxiliary's
    /// variable in slot 0, so a count's variable takes slot 1). `None` for the keys that are no
    /// rule condition (the reference schema, a negative goal literal) and for a fact over a
    /// predicate `domain` lacks (which lowering reports, so no dataset meets one).
    pub fn condition(&self, domain: &ir::Domain) -> Option<Condition> {
        let span = Span::default();
        let object = |name: &str| ir::Term::Object(name.into(), span);
        let atom = |qualifier, fact: &GroundAtom| -> Option<Condition> {
            let pred = domain.pred_id(&fact.pred)?;
            let args = fact.args.iter().map(|arg| object(arg)).collect();
            Some(Condition::Holds(ir::Cond::Atom(ir::Atom { qualifier: Some(qualifier), pred, args, span })))
        };
        match self {
            FeatureKey::StartsOn { .. }
            | FeatureKey::HelperExists
            | FeatureKey::GoalAt { .. }
            | FeatureKey::HasAction { .. }
            | FeatureKey::GoalNot(_) => None,
            FeatureKey::Count { ty } => Some(Condition::Value(ir::Num::Count {
                vars: vec![ir::Param { name: COUNT_VAR.into(), ty: ty.as_str().into(), span }],
                first_slot: 1,
                filter: None,
                span,
            })),
            FeatureKey::Init(fact) => atom(Qualifier::Init, fact),
            FeatureKey::Goal(fact) => atom(Qualifier::Goal, fact),
            FeatureKey::Distance { from, to } => {
                Some(Condition::Value(ir::Num::Distance { from: object(from), to: object(to), span }))
            }
        }
    }
}

impl FeatureKey {
    /// The key a dataset name spells: the inverse of `Display`, for readers of rows (a learner
    /// picking the features that are rule conditions). `None` for a name no key prints.
    pub fn from_name(name: &str) -> Option<FeatureKey> {
        // Names are unambiguous: a fact or a count has parentheses, the reference schema's have
        // spaces only around `on` or after `goal at`, and no identifier holds a space. Each form
        // is tried in turn, so an object called `goal` or `init` still reads as `goal on table`.
        let both = |a: &str, b: &str| identifier(a) && identifier(b);
        let count = || {
            let ty = call(name, "count")?.strip_prefix(COUNT_VAR)?.strip_prefix(": ")?;
            identifier(ty).then(|| FeatureKey::Count { ty: ty.to_string() })
        };
        let distance = || {
            let (from, to) = call(name, "distance")?.split_once(", ")?;
            both(from, to).then(|| FeatureKey::Distance { from: from.to_string(), to: to.to_string() })
        };
        let fact = |prefix: &str| name.strip_prefix(prefix).and_then(ground_atom);
        let goal_at = || {
            let place = name.strip_prefix("goal at ")?;
            identifier(place).then(|| FeatureKey::GoalAt { place: place.to_string() })
        };
        let starts_on = || {
            let (object, surface) = name.split_once(" on ")?;
            both(object, surface)
                .then(|| FeatureKey::StartsOn { object: object.to_string(), surface: surface.to_string() })
        };
        let action = || {
            let action = name.strip_prefix("action_")?;
            identifier(action).then(|| FeatureKey::HasAction { action: action.to_string() })
        };
        (name == "is_helper_exist")
            .then_some(FeatureKey::HelperExists)
            .or_else(count)
            .or_else(distance)
            .or_else(|| fact("init ").map(FeatureKey::Init))
            .or_else(|| fact("goal not ").map(FeatureKey::GoalNot))
            .or_else(|| fact("goal ").map(FeatureKey::Goal))
            .or_else(goal_at)
            .or_else(starts_on)
            .or_else(action)
    }
}

/// The arguments of `head(...)`, without the parentheses.
fn call<'n>(name: &'n str, head: &str) -> Option<&'n str> {
    name.strip_prefix(head)?.strip_prefix('(')?.strip_suffix(')')
}

/// A name of an object, type, predicate or action: no space, comma, parenthesis or colon, which
/// the languages' identifiers never hold and which would make a feature name ambiguous.
fn identifier(text: &str) -> bool {
    !text.is_empty() && !text.chars().any(|c| c.is_whitespace() || matches!(c, ',' | '(' | ')' | ':'))
}

/// `on(a, b)` as [`GroundAtom::text`] writes it.
fn ground_atom(text: &str) -> Option<GroundAtom> {
    let (pred, rest) = text.split_once('(')?;
    let inner = rest.strip_suffix(')')?;
    let args: Vec<String> = if inner.is_empty() { Vec::new() } else { inner.split(", ").map(str::to_string).collect() };
    (identifier(pred) && args.iter().all(|arg| identifier(arg))).then(|| GroundAtom { pred: pred.to_string(), args })
}

impl fmt::Display for FeatureKey {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FeatureKey::StartsOn { object, surface } => write!(f, "{object} on {surface}"),
            FeatureKey::HelperExists => f.write_str("is_helper_exist"),
            FeatureKey::GoalAt { place } => write!(f, "goal at {place}"),
            FeatureKey::HasAction { action } => write!(f, "action_{action}"),
            FeatureKey::Count { ty } => write!(f, "count({COUNT_VAR}: {ty})"),
            FeatureKey::Init(fact) => write!(f, "init {}", fact.text()),
            FeatureKey::Goal(fact) => write!(f, "goal {}", fact.text()),
            FeatureKey::GoalNot(fact) => write!(f, "goal not {}", fact.text()),
            FeatureKey::Distance { from, to } => write!(f, "distance({from}, {to})"),
        }
    }
}

impl Condition {
    /// The condition's value on a member, as the decision evaluates a rule's `when` with its
    /// auxiliary's variable bound to `subject`: a binary feature, or a number. `None` when it has
    /// none: a distance to an object without a body, or a quantifier too large to evaluate.
    pub fn value(&self, domain: &ir::Domain, world: &World<'_>, subject: &str) -> Option<Feature> {
        let mut env = vec![subject];
        match self {
            Condition::Holds(cond) => world.truth(domain, cond, &mut env).ok().map(Feature::Binary),
            Condition::Value(num) => world.value(domain, num, &mut env).ok().flatten().map(Feature::Number),
        }
    }
}

/// The features of one member, named, in their fixed order. `auxiliary` lists the member's
/// auxiliary objects (the ones strategy `always` uses).
pub fn features(domain: &ir::Domain, instance: &Instance, auxiliary: &[String]) -> Ordered<Feature> {
    Ordered(keyed(domain, instance, auxiliary).into_iter().map(|(key, value)| (key.to_string(), value)).collect())
}

/// The features of one member with their keys, in their fixed order: the reference schema, then
/// the rule conditions. The value of a rule condition is [`Condition::value`] with the first
/// auxiliary object as the subject; no key's condition names the subject, so any would do.
pub fn keyed(domain: &ir::Domain, instance: &Instance, auxiliary: &[String]) -> Vec<(FeatureKey, Feature)> {
    let mut out = Vec::new();
    let objects = object_order(domain, instance);
    schema(domain, instance, auxiliary, &objects, &mut out);
    let world = World::new(instance, &domain.types);
    let subject = auxiliary.first().map_or("", String::as_str);
    for key in conditions(domain, instance, &objects) {
        match key.condition(domain) {
            // A negative goal literal, no rule condition, is listed because the member's goal
            // has it (as would be a fact over a predicate the domain lacks, which lowering
            // reports, so that no dataset has one).
            None => out.push((key, Feature::Binary(true))),
            // INVARIANT: every condition built here has a value: its facts' predicates are the
            // domain's, its distances join objects with bodies, and its counts have no filter,
            // so no quantifier can overflow.
            Some(condition) => {
                if let Some(value) = condition.value(domain, &world, subject) {
                    out.push((key, value));
                }
            }
        }
    }
    out
}

/// Domain constants in declaration order, then the problem's objects in declaration order.
fn object_order<'a>(domain: &'a ir::Domain, instance: &'a Instance) -> Vec<&'a str> {
    let constants = domain.constants.iter().map(|(name, _)| name.as_str());
    constants.chain(instance.order.iter().map(String::as_str)).collect()
}

/// The dataset name of an object or body: its alias, or its own name.
fn named(instance: &Instance, name: &str) -> String {
    instance.aliases.get(name).map_or(name, String::as_str).to_string()
}

/// The reference schema: `X on S` for every object X that starts on something and every
/// surface S it could start on; `is_helper_exist`; `goal at S`; `action_A`.
fn schema(
    domain: &ir::Domain,
    instance: &Instance,
    auxiliary: &[String],
    objects: &[&str],
    out: &mut Vec<(FeatureKey, Feature)>,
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
    let surface_type = domain
        .pred_id(ON)
        .and_then(|id| domain.predicate(id))
        .and_then(|pred| pred.params.first())
        .map(|param| &*param.ty);
    let of_type = |object: &str| -> bool {
        let ty = instance.objects.get(object);
        matches!((ty, surface_type), (Some(ty), Some(surface)) if domain.types.is_subtype(ty, surface))
    };
    let surfaces: Vec<&str> =
        objects.iter().copied().filter(|o| of_type(o) && !placed.contains(o) && !goal_targets.contains(o)).collect();
    for object in &placed {
        for surface in &surfaces {
            let key = FeatureKey::StartsOn { object: named(instance, object), surface: named(instance, surface) };
            out.push((key, Feature::Binary(starts.contains(&(*surface, *object)))));
        }
    }

    let helper = auxiliary
        .iter()
        .any(|aux| instance.robots.iter().any(|r| r.grippers.iter().any(|g| g.object.as_ref() == Some(aux))));
    out.push((FeatureKey::HelperExists, Feature::Binary(helper)));

    // A goal region counts as being at the table its body rests on; a target that rests on no
    // start surface (the handover goal area) stands for itself.
    let support = |target: &str| -> Option<&str> {
        let body = instance.body_of(target)?;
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
        out.push((FeatureKey::GoalAt { place: named(instance, place) }, Feature::Binary(value)));
    }

    for action in &domain.actions {
        out.push((FeatureKey::HasAction { action: action.name.clone() }, Feature::Binary(true)));
    }
}

/// The rule-condition keys of a member (and its negative goal literals), in order: `count(o: T)`
/// for every declared type, `init F` for every initial fact, `goal F` for every goal literal,
/// and `distance(a, b)` between every two objects with bodies. They are named in the problem's
/// own names, as rules are written.
fn conditions(domain: &ir::Domain, instance: &Instance, objects: &[&str]) -> Vec<FeatureKey> {
    let mut keys: Vec<FeatureKey> =
        domain.types.declared().map(|ty| FeatureKey::Count { ty: ty.to_string() }).collect();
    keys.extend(instance.init.iter().map(|fact| FeatureKey::Init(fact.clone())));
    keys.extend(instance.goal.iter().map(|literal| {
        if literal.positive {
            FeatureKey::Goal(literal.atom.clone())
        } else {
            FeatureKey::GoalNot(literal.atom.clone())
        }
    }));
    let bodies: Vec<&str> = objects.iter().copied().filter(|o| instance.body_of(o).is_some()).collect();
    // Two domain constants are furniture every member has; their distance tells members apart
    // only if the scene moves furniture, and then a member's own objects still measure it.
    let constant = |name: &str| domain.constants.iter().any(|(c, _)| c == name);
    for (i, a) in bodies.iter().enumerate() {
        for b in bodies.iter().skip(i + 1).filter(|b| !(constant(a) && constant(b))) {
            keys.push(FeatureKey::Distance { from: a.to_string(), to: b.to_string() });
        }
    }
    keys
}

#[cfg(test)]
mod tests {
    use super::*;

    fn atom(pred: &str, args: &[&str]) -> GroundAtom {
        GroundAtom { pred: pred.to_string(), args: args.iter().map(|a| a.to_string()).collect() }
    }

    #[test]
    fn names_read_back_as_their_keys() {
        let keys = [
            FeatureKey::StartsOn { object: "obj0".into(), surface: "table_south".into() },
            FeatureKey::HelperExists,
            FeatureKey::GoalAt { place: "goal_area".into() },
            FeatureKey::HasAction { action: "handover_pick".into() },
            FeatureKey::Count { ty: "support_hand".into() },
            FeatureKey::Init(atom("on", &["kitchen_counter", "obj0"])),
            FeatureKey::Goal(atom("filled", &["glass0"])),
            FeatureKey::GoalNot(atom("on", &["a", "b"])),
            FeatureKey::Goal(atom("done", &[])),
            FeatureKey::StartsOn { object: "goal".into(), surface: "init".into() },
            FeatureKey::StartsOn { object: "init".into(), surface: "table".into() },
            FeatureKey::GoalAt { place: "at".into() },
            FeatureKey::Distance { from: "table_1".into(), to: "glass0".into() },
        ];
        for key in keys {
            assert_eq!(FeatureKey::from_name(&key.to_string()), Some(key.clone()), "{key}");
        }
        assert_eq!(FeatureKey::Goal(atom("on", &["a", "b"])).to_string(), "goal on(a, b)");
        assert_eq!(FeatureKey::GoalNot(atom("on", &["a", "b"])).to_string(), "goal not on(a, b)");
        for name in ["", "count(x: item)", "distance(a,b)", "init on(a b)", "goal at (x)", "a on b c", "speed"] {
            assert_eq!(FeatureKey::from_name(name), None, "{name:?}");
        }
    }

    #[test]
    fn only_rule_condition_keys_have_a_condition() {
        let mut domain = ir::Domain::new("d");
        domain.declare_pred("on", Vec::new(), Span::default());
        let conditions = [
            (FeatureKey::HelperExists, false),
            (FeatureKey::StartsOn { object: "a".into(), surface: "b".into() }, false),
            (FeatureKey::GoalAt { place: "b".into() }, false),
            (FeatureKey::HasAction { action: "pick".into() }, false),
            (FeatureKey::GoalNot(atom("on", &["a", "b"])), false),
            (FeatureKey::Init(atom("on", &["a", "b"])), true),
            (FeatureKey::Goal(atom("on", &["a", "b"])), true),
            (FeatureKey::Count { ty: "item".into() }, true),
            (FeatureKey::Distance { from: "a".into(), to: "b".into() }, true),
        ];
        for (key, has) in conditions {
            assert_eq!(key.condition(&domain).is_some(), has, "{key}");
            assert_eq!(key.is_rule_condition(), has, "{key}");
            assert!(!(has && key.is_reference_schema()), "{key}");
        }
        // A fact over a predicate the domain lacks has none.
        assert_eq!(FeatureKey::Init(atom("at", &["a"])).condition(&domain), None);
    }
}
