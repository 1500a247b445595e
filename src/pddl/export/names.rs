//! Names in exported PDDL: our identifiers mapped to PDDL names that read back unchanged, and
//! family members mapped to file names.

use std::collections::{BTreeMap, BTreeSet};

/// Words a PDDL name must not be: the keywords of the PDDL subset we write and read.
const PDDL_RESERVED: &[&str] = &[
    "define",
    "domain",
    "problem",
    "and",
    "or",
    "not",
    "imply",
    "exists",
    "forall",
    "when",
    "either",
    "object",
    "number",
    "increase",
    "decrease",
    "assign",
    "total-cost",
    "minimize",
    "maximize",
];

/// The PDDL name of every domain and problem name written so far (types, constants, predicates,
/// actions, objects and the generated type predicates), one shared namespace: some planners
/// (Fast Downward) turn types into predicates, so a type and a predicate must not share a name.
///
/// INVARIANT: every PDDL name is a fixed point of [`crate::pddl::map_name`], so re-importing an
/// exported file gives back exactly these names (plans compare by text).
#[derive(Clone, Debug, Default)]
pub struct Names {
    map: BTreeMap<String, String>,
    used: BTreeSet<String>,
}

impl Names {
    /// The PDDL name of one of our names, assigned on first use: lowercased (PDDL is
    /// case-insensitive), `x` prefixed when it does not start with a letter, `_` appended to a
    /// PDDL keyword, and `_2`, `_3`, ... appended when the result is taken by another name.
    pub fn insert(&mut self, ours: &str) -> String {
        if let Some(known) = self.map.get(ours) {
            return known.clone();
        }
        let name = self.fresh(&base_name(ours));
        self.map.insert(ours.to_string(), name.clone());
        name
    }

    /// A new PDDL name that no other name has, starting from `candidate` (already valid).
    pub fn fresh(&mut self, candidate: &str) -> String {
        let mut name = candidate.to_string();
        let mut n = 1;
        while self.used.contains(&name) {
            n += 1;
            name = format!("{candidate}_{n}");
        }
        self.used.insert(name.clone());
        name
    }

    /// The PDDL name given to one of our names, if it has one.
    pub fn get(&self, ours: &str) -> Option<&str> {
        self.map.get(ours).map(String::as_str)
    }

    /// Our name that was given the PDDL name `pddl`, if any.
    pub fn original(&self, pddl: &str) -> Option<&str> {
        self.map.iter().find(|(_, name)| name.as_str() == pddl).map(|(ours, _)| ours.as_str())
    }

    /// The PDDL name of one of our names, or its base mapping if none was assigned (a name the
    /// exporter never saw declared: lowering has reported it already).
    pub fn pddl(&self, ours: &str) -> String {
        self.get(ours).map_or_else(|| base_name(ours), str::to_string)
    }

    /// A plan step with our names mapped to the exported ones: what the same plan looks like
    /// when found on the re-imported task.
    pub fn step(&self, step: &crate::model::Step) -> crate::model::Step {
        crate::model::Step {
            action: self.pddl(&step.action),
            args: step.args.iter().map(|arg| self.pddl(arg)).collect(),
        }
    }
}

/// Our identifier as a PDDL name, before collisions are resolved.
pub fn base_name(ours: &str) -> String {
    // A `-` must be followed by a letter, as in our identifiers (the PDDL reader maps any other
    // `-` to `_`, so writing `_` keeps names stable across a round trip).
    let chars: Vec<char> = ours.chars().collect();
    let mut name: String = chars
        .iter()
        .enumerate()
        .map(|(i, &c)| match c {
            '-' if chars.get(i + 1).is_some_and(char::is_ascii_alphabetic) => '-',
            c if c.is_ascii_alphanumeric() || c == '_' => c.to_ascii_lowercase(),
            _ => '_',
        })
        .collect();
    if !name.starts_with(|c: char| c.is_ascii_alphabetic()) {
        name.insert(0, 'x');
    }
    if PDDL_RESERVED.contains(&name.as_str()) {
        name.push('_');
    }
    name
}

/// A variable's PDDL name without its `?`: like [`base_name`], but keywords are fine after `?`.
pub fn var_base(ours: &str) -> String {
    let name = base_name(ours);
    match name.strip_suffix('_') {
        Some(stripped) if PDDL_RESERVED.contains(&stripped) => stripped.to_string(),
        _ => name,
    }
}

/// `base`, or `base` + `separator` + 2, 3, ... : the first of them `taken` refuses.
pub fn first_free(base: &str, separator: &str, taken: impl Fn(&str) -> bool) -> String {
    let mut name = base.to_string();
    let mut n = 1;
    while taken(&name) {
        n += 1;
        name = format!("{base}{separator}{n}");
    }
    name
}

/// A family member's name as a file-name part: `n=3,goal_at=dining,tray_at=counter` becomes
/// `n3-goal_at-dining-tray_at-counter`. Each `name=value` pair becomes `name` and `value` joined by
/// `-`, or glued together when the value starts with a digit; pairs are joined by `-`; any
/// character other than ASCII letters, digits, `_` and `-` becomes `_`. An empty member (a
/// problem without parameters) gives an empty string.
pub fn member_stem(member: &str) -> String {
    let parts: Vec<String> = member
        .split(',')
        .filter(|pair| !pair.is_empty())
        .map(|pair| match pair.split_once('=') {
            Some((key, value)) if value.starts_with(|c: char| c.is_ascii_digit()) => format!("{key}{value}"),
            Some((key, value)) => format!("{key}-{value}"),
            None => pair.to_string(),
        })
        .collect();
    parts.join("-").chars().map(|c| if c.is_ascii_alphanumeric() || c == '_' || c == '-' { c } else { '_' }).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_lowercased_made_unique_and_survive_reimport() {
        let mut names = Names::default();
        assert_eq!(names.insert("pr2R"), "pr2r");
        assert_eq!(names.insert("pr2r"), "pr2r_2");
        assert_eq!(names.insert("pr2R"), "pr2r");
        assert_eq!(names.insert("_hidden"), "x_hidden");
        assert_eq!(names.insert("when"), "when_");
        assert_eq!(names.insert("rest-on"), "rest-on");
        assert_eq!(names.insert("p-1-x"), "p_1-x");
        for name in ["pr2r", "pr2r_2", "x_hidden", "when_", "rest-on", "p_1-x"] {
            assert_eq!(crate::pddl::map_name(name), name);
        }
        assert_eq!(var_base("when"), "when");
        assert_eq!(var_base("X"), "x");
    }

    #[test]
    fn member_names_become_file_name_parts() {
        assert_eq!(member_stem("n=3,goal_at=dining,tray_at=counter"), "n3-goal_at-dining-tray_at-counter");
        assert_eq!(member_stem("k=0.5,m=a b"), "k0_5-m-a_b");
        assert_eq!(member_stem(""), "");
    }
}
