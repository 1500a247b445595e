//! Ground formulas: `and`, `or` and `not` over an atom type, simplified as they are built.
//!
//! One type serves both ground conditions of the crate: the grounder's and the search's formulas
//! over interned fact ids (`Formula<u32>`), and Ψ's sub-goals over ground literals
//! (`Formula<Literal>`, which keeps negation in its literals, so it never holds a `Not`).
//! `plan::chain` turns a sub-goal into a formula over the task's facts with [`Formula::map`].

use std::ops::Not;

use serde::Serialize;

use crate::model::Literal;

/// Formulas nested deeper than this map to `False` in [`Formula::map`]; the grounders that build
/// them bound nesting well below it.
const MAX_DEPTH: usize = 128;

/// A ground condition over atoms of type `A`. Serialised (Ψ's sub-goals) as
/// `{"kind": "lit", "of": …}`, `{"kind": "and", "of": […]}`, `{"kind": "true"}` and so on.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
#[serde(rename_all = "lowercase", tag = "kind", content = "of")]
pub enum Formula<A> {
    #[default]
    True,
    False,
    #[serde(rename = "lit")]
    Atom(A),
    Not(Box<Formula<A>>),
    And(Vec<Formula<A>>),
    Or(Vec<Formula<A>>),
}

impl<A> Formula<A> {
    /// Evaluates the formula with `has` deciding each atom. Generic over the test, so the search's
    /// hot path calls its state lookup directly, without a virtual call per atom.
    pub fn holds<F: Fn(&A) -> bool>(&self, has: &F) -> bool {
        match self {
            Formula::True => true,
            Formula::False => false,
            Formula::Atom(atom) => has(atom),
            Formula::Not(inner) => !inner.holds(has),
            Formula::And(items) => items.iter().all(|item| item.holds(has)),
            Formula::Or(items) => items.iter().any(|item| item.holds(has)),
        }
    }

    /// The conjunction of `items`: `True` parts dropped, a `False` part makes it `False`, nested
    /// conjunctions flattened, a single part returned as itself.
    pub fn and(items: Vec<Formula<A>>) -> Formula<A> {
        Formula::junction(items, true)
    }

    /// The disjunction of `items`, simplified like [`Formula::and`] with the constants' roles
    /// swapped.
    pub fn or(items: Vec<Formula<A>>) -> Formula<A> {
        Formula::junction(items, false)
    }

    /// A conjunction (`and`) or disjunction of `items`, simplified.
    fn junction(items: Vec<Formula<A>>, and: bool) -> Formula<A> {
        let mut out = Vec::new();
        for item in items {
            match item {
                // `True` is the unit of a conjunction and absorbs a disjunction; `False` the reverse.
                Formula::True if and => {}
                Formula::False if !and => {}
                Formula::True => return Formula::True,
                Formula::False => return Formula::False,
                Formula::And(inner) if and => out.extend(inner),
                Formula::Or(inner) if !and => out.extend(inner),
                other => out.push(other),
            }
        }
        match (out.len() <= 1, and) {
            (true, true) => out.pop().unwrap_or(Formula::True),
            (true, false) => out.pop().unwrap_or(Formula::False),
            (false, true) => Formula::And(out),
            (false, false) => Formula::Or(out),
        }
    }

    /// The formula with every atom replaced by the formula `atom` gives for it, simplified on the
    /// way up. Parts nested deeper than `MAX_DEPTH` (128) become `False`.
    pub fn map<B>(&self, atom: &mut impl FnMut(&A) -> Formula<B>) -> Formula<B> {
        self.map_at(atom, 0)
    }

    fn map_at<B>(&self, atom: &mut impl FnMut(&A) -> Formula<B>, depth: usize) -> Formula<B> {
        if depth > MAX_DEPTH {
            return Formula::False;
        }
        match self {
            Formula::True => Formula::True,
            Formula::False => Formula::False,
            Formula::Atom(a) => atom(a),
            Formula::Not(inner) => !inner.map_at(atom, depth + 1),
            Formula::And(items) => Formula::and(items.iter().map(|item| item.map_at(atom, depth + 1)).collect()),
            Formula::Or(items) => Formula::or(items.iter().map(|item| item.map_at(atom, depth + 1)).collect()),
        }
    }
}

/// `!f`: constants flip and a double negation cancels.
impl<A> Not for Formula<A> {
    type Output = Formula<A>;

    fn not(self) -> Formula<A> {
        match self {
            Formula::True => Formula::False,
            Formula::False => Formula::True,
            Formula::Not(inner) => *inner,
            other => Formula::Not(Box::new(other)),
        }
    }
}

impl Formula<Literal> {
    /// The negation with `not` pushed into the literals (De Morgan), so a sub-goal stays a
    /// formula of literals without `Not` nodes.
    pub fn negate(self) -> Formula<Literal> {
        match self {
            Formula::True => Formula::False,
            Formula::False => Formula::True,
            Formula::Atom(literal) => Formula::Atom(literal.negated()),
            Formula::Not(inner) => *inner,
            Formula::And(items) => Formula::or(items.into_iter().map(Formula::negate).collect()),
            Formula::Or(items) => Formula::and(items.into_iter().map(Formula::negate).collect()),
        }
    }

    /// The literals of a plain conjunction, or `None` when the formula has a disjunction (an
    /// `exists` or `or` over state facts), a nested negation or is unsatisfiable.
    pub fn literals(&self) -> Option<Vec<Literal>> {
        match self {
            Formula::True => Some(Vec::new()),
            Formula::False | Formula::Or(_) | Formula::Not(_) => None,
            Formula::Atom(literal) => Some(vec![literal.clone()]),
            Formula::And(items) => {
                let mut out = Vec::new();
                for item in items {
                    out.extend(item.literals()?);
                }
                Some(out)
            }
        }
    }

    /// The formula as text: literals joined by `, ` (and) or ` or `, disjunctions inside a
    /// conjunction parenthesised.
    pub fn text(&self) -> String {
        match self {
            Formula::True => "true".to_string(),
            Formula::False => "false".to_string(),
            Formula::Atom(literal) => literal.text(),
            Formula::Not(inner) => format!("not ({})", inner.text()),
            Formula::And(items) => items
                .iter()
                .map(|i| if matches!(i, Formula::Or(_)) { format!("({})", i.text()) } else { i.text() })
                .collect::<Vec<_>>()
                .join(", "),
            Formula::Or(items) => items.iter().map(Formula::text).collect::<Vec<_>>().join(" or "),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::GroundAtom;

    fn lit(positive: bool, pred: &str) -> Formula<Literal> {
        Formula::Atom(Literal { positive, atom: GroundAtom { pred: pred.into(), args: vec!["a".into()] } })
    }

    #[test]
    fn and_and_or_simplify_constants_and_flatten() {
        let f: Formula<u32> = Formula::and(vec![Formula::True, Formula::Atom(1), Formula::and(vec![Formula::Atom(2)])]);
        assert_eq!(f, Formula::And(vec![Formula::Atom(1), Formula::Atom(2)]));
        assert_eq!(Formula::and(vec![Formula::Atom(1), Formula::False]), Formula::False);
        assert_eq!(Formula::<u32>::and(Vec::new()), Formula::True);
        assert_eq!(Formula::or(vec![Formula::False, Formula::Atom(3)]), Formula::Atom(3));
        assert_eq!(Formula::or(vec![Formula::Atom(3), Formula::True]), Formula::True);
        assert_eq!(Formula::<u32>::or(Vec::new()), Formula::False);
        assert_eq!(!!Formula::Atom(4u32), Formula::Atom(4));
    }

    #[test]
    fn holds_and_map_agree() {
        let f = Formula::or(vec![Formula::Atom(1), !Formula::Atom(2u32)]);
        assert!(f.holds(&|a: &u32| *a == 1));
        assert!(!f.holds(&|a: &u32| *a == 2));
        // Mapping atom 2 to `True` leaves only `not true`, which is false, in the disjunction.
        let mapped: Formula<u32> = f.map(&mut |a: &u32| if *a == 2 { Formula::True } else { Formula::Atom(a + 10) });
        assert_eq!(mapped, Formula::Atom(11));
    }

    #[test]
    fn negation_is_pushed_into_literals() {
        let f = Formula::and(vec![lit(true, "p"), Formula::or(vec![lit(true, "q"), lit(false, "r")])]);
        assert_eq!(f.text(), "p(a), (q(a) or not r(a))");
        let negated = f.negate();
        assert_eq!(negated.text(), "not p(a) or not q(a), r(a)");
        assert_eq!(negated.literals(), None);
        assert_eq!(lit(false, "p").negate().literals().map(|l| l.len()), Some(1));
    }

    #[test]
    fn serialises_as_the_sub_goals_always_have() {
        let f = Formula::and(vec![lit(true, "p"), lit(false, "q")]);
        assert_eq!(
            serde_json::to_string(&f).unwrap(),
            r#"{"kind":"and","of":[{"kind":"lit","of":{"positive":true,"pred":"p","args":["a"]}},{"kind":"lit","of":{"positive":false,"pred":"q","args":["a"]}}]}"#
        );
        assert_eq!(serde_json::to_string(&Formula::<Literal>::True).unwrap(), r#"{"kind":"true"}"#);
    }
}
