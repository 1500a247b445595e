//! Name and type resolution of conditions and effects, shared by actions, auxiliaries, rules and
//! problem goal filters.

use std::collections::{BTreeMap, BTreeSet};
use std::sync::Arc;

use crate::diag::{did_you_mean, Code, Diag};
use crate::fmt::{atom_text, cond_text, term_text};
use crate::lower::codes;
use crate::lower::text::conjuncts;
use crate::lower::vocab::Domain;
use crate::source::{SourceFile, Span};
use crate::syntax::ast::{Atom, Cond, Effect, NumExpr, Qualifier, Term, TypedVar};

/// Conditions nested deeper than this are not checked further; the parser bounds nesting well
/// below it, so this only guards hand-built ASTs against stack overflow.
const MAX_DEPTH: usize = 128;

/// Where a condition appears: decides which qualifiers are allowed and how names resolve.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Place {
    /// Action preconditions and effects: the current state, no qualifiers.
    Action,
    /// An auxiliary's `prepare`: bare atoms are sub-goals, `init`/`goal` are allowed.
    Prepare,
    /// A rule's `when`: every atom needs `init` or `goal`; names may be problem objects.
    Rule,
    /// A problem's `goal forall ... where COND` filter, evaluated on the initial state.
    ProblemFilter,
}

/// How a name used as an argument resolved.
enum Resolved<'r> {
    /// A variable or constant of this type.
    One(&'r str),
    /// An object of the unit's problems, with every type it has in some member.
    Objects(&'r BTreeSet<String>),
    /// A name that cannot be checked here (objects when the unit has no problems).
    Unchecked,
    Unknown,
}

/// The state of resolving one item's conditions: where diagnostics go and what names exist.
pub struct Resolver<'a> {
    pub domain: &'a Domain,
    pub file: &'a Arc<SourceFile>,
    pub diags: &'a mut Vec<Diag>,
    /// The enclosing item, kind and name (`(span, "action", "pick")`), added to every diagnostic
    /// as a secondary label ("in action `pick`"); formatted only when something is reported.
    pub context: Option<(Span, &'static str, &'a str)>,
    pub place: Place,
    /// Objects of the unit's problems and their types; `None` when they are not known.
    pub objects: Option<&'a BTreeMap<String, BTreeSet<String>>>,
    /// Variables in scope, innermost last; `None` as a type means the type was unknown.
    pub scope: Vec<(&'a str, Option<&'a str>)>,
}

/// Whether an atom is a condition, an add effect or a delete effect.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AtomRole {
    Cond,
    Add,
    Delete,
}

impl<'a> Resolver<'a> {
    /// Reports a diagnostic with the context label attached.
    pub fn report(&mut self, code: &'static Code, span: Span, message: String, label: String, help: Option<String>) {
        let mut diag = Diag::new(code, self.file, span, message, label);
        if let Some((ctx_span, kind, name)) = self.context {
            diag = diag.with_label(ctx_span, format!("in {kind} `{name}`"));
        }
        if let Some(help) = help {
            diag = diag.with_help(help);
        }
        self.diags.push(diag);
    }

    /// Pushes typed variables into scope, reporting unknown types. Returns how many were pushed.
    pub fn bind(&mut self, vars: &'a [TypedVar]) -> usize {
        for var in vars {
            let ty = self.check_type(&var.ty.name, var.ty.span);
            self.scope.push((var.name.name.as_str(), ty));
        }
        vars.len()
    }

    /// Pops `count` variables off the scope.
    pub fn unbind(&mut self, count: usize) {
        let keep = self.scope.len().saturating_sub(count);
        self.scope.truncate(keep);
    }

    /// Returns the type if it is known, else reports E0101 and returns `None`.
    pub fn check_type<'n>(&mut self, name: &'n str, span: Span) -> Option<&'n str> {
        if self.domain.types.contains(name) {
            return Some(name);
        }
        if !self.domain.declared {
            return None;
        }
        let help = did_you_mean(name, self.domain.types.names()).map(|n| format!("did you mean `{n}`?"));
        self.report(
            &codes::UNKNOWN_TYPE,
            span,
            format!("unknown type `{name}`"),
            format!("not declared in domain `{}`", self.domain.name),
            help,
        );
        None
    }

    /// Checks a condition.
    pub fn cond(&mut self, cond: &'a Cond) {
        self.cond_at(cond, 0);
    }

    fn cond_at(&mut self, cond: &'a Cond, depth: usize) {
        if depth > MAX_DEPTH {
            return;
        }
        match cond {
            Cond::True(_) => {}
            Cond::Atom(atom) => self.atom(atom, AtomRole::Cond),
            Cond::Equal { left, right, .. } => {
                self.term(left);
                self.term(right);
            }
            Cond::Compare { left, right, .. } => {
                self.num(left, depth);
                self.num(right, depth);
            }
            Cond::Not(inner, _) => self.cond_at(inner, depth + 1),
            Cond::And(items, _) => {
                for item in items {
                    self.cond_at(item, depth + 1);
                }
                self.contradictions(cond);
            }
            Cond::Or(items, _) => {
                for item in items {
                    self.cond_at(item, depth + 1);
                }
            }
            Cond::Quant { vars, filter, body, .. } => {
                let pushed = self.bind(vars);
                if let Some(filter) = filter {
                    self.cond_at(filter, depth + 1);
                }
                self.cond_at(body, depth + 1);
                self.unbind(pushed);
            }
        }
    }

    fn num(&mut self, num: &'a NumExpr, depth: usize) {
        match num {
            NumExpr::Number(_) | NumExpr::Misplaced(_) => {}
            NumExpr::Count { vars, filter, .. } => {
                let pushed = self.bind(vars);
                if let Some(filter) = filter {
                    self.cond_at(filter, depth + 1);
                }
                self.unbind(pushed);
            }
            NumExpr::Distance { from, to, .. } => {
                self.term(from);
                self.term(to);
            }
        }
    }

    /// Checks effects (adds, deletes and conditional `forall` effects).
    pub fn effects(&mut self, effects: &'a [Effect]) {
        self.effects_at(effects, 0);
    }

    fn effects_at(&mut self, effects: &'a [Effect], depth: usize) {
        if depth > MAX_DEPTH {
            return;
        }
        for effect in effects {
            match effect {
                Effect::Add(atom) => self.atom(atom, AtomRole::Add),
                Effect::Delete(atom) => self.atom(atom, AtomRole::Delete),
                Effect::Forall { vars, filter, body, .. } => {
                    let pushed = self.bind(vars);
                    if let Some(filter) = filter {
                        self.cond_at(filter, depth + 1);
                    }
                    self.effects_at(body, depth + 1);
                    self.unbind(pushed);
                }
            }
        }
    }

    /// Checks one atom: qualifier, predicate, arity and every argument's name and type.
    pub fn atom(&mut self, atom: &'a Atom, role: AtomRole) {
        match (self.place, atom.qualifier) {
            (Place::Rule, None) => self.report(
                &codes::UNQUALIFIED_ATOM_IN_RULE,
                atom.span,
                format!("bare atom `{}` in a rule condition", atom_text(atom)),
                "rules ask about the initial state or the goal".to_string(),
                Some(format!("write `init {0}` or `goal {0}`", atom_text(atom))),
            ),
            (Place::Action | Place::ProblemFilter, Some(qualifier)) => {
                let word = match qualifier {
                    Qualifier::Init => "init",
                    Qualifier::Goal => "goal",
                };
                let label = match role {
                    AtomRole::Cond if self.place == Place::Action => "action preconditions are about the current state",
                    AtomRole::Cond => "this condition is evaluated on the initial state",
                    AtomRole::Add | AtomRole::Delete => "effects change the current state",
                };
                self.report(
                    &codes::QUALIFIER_NOT_ALLOWED,
                    atom.span,
                    format!("`{word}` qualifier is not allowed here"),
                    label.to_string(),
                    Some(format!("drop the qualifier: `{}`", atom_text(&Atom { qualifier: None, ..atom.clone() }))),
                );
            }
            _ => {}
        }
        if !self.domain.declared {
            return;
        }
        let Some(params) = self.domain.predicates.get(&atom.pred.name) else {
            let help = did_you_mean(&atom.pred.name, self.domain.predicates.keys().map(String::as_str))
                .map(|n| format!("did you mean `{n}`?"));
            self.report(
                &codes::UNKNOWN_PREDICATE,
                atom.pred.span,
                format!("unknown predicate `{}`", atom.pred.name),
                format!("not declared in domain `{}`", self.domain.name),
                help,
            );
            return;
        };
        if params.len() != atom.args.len() {
            self.report(
                &codes::ARITY_MISMATCH,
                atom.span,
                codes::arity_message(&atom.pred.name, params, atom.args.len()),
                codes::arity_label(&atom.pred.name, params),
                None,
            );
            return;
        }
        for (arg, (param_name, param_ty)) in atom.args.iter().zip(params.iter()) {
            match arg {
                Term::Wildcard(span) => {
                    if role == AtomRole::Add {
                        self.report(
                            &codes::WILDCARD_IN_ADD,
                            *span,
                            format!("wildcard `_` in the add effect `{}`", atom_text(atom)),
                            "an add effect must name the fact it makes true".to_string(),
                            Some(format!("name the `{param_name}` argument, or quantify it with `forall`")),
                        );
                    }
                }
                Term::Name(ident) => {
                    let mismatch = match self.resolve(&ident.name) {
                        Resolved::One(ty) => (!self.domain.types.is_subtype(ty, param_ty)).then(|| ty.to_string()),
                        Resolved::Objects(types) => {
                            if types.iter().any(|t| self.domain.types.is_subtype(t, param_ty)) {
                                None
                            } else {
                                types.first().cloned()
                            }
                        }
                        Resolved::Unchecked => None,
                        Resolved::Unknown => {
                            self.unknown_name(&ident.name, ident.span);
                            None
                        }
                    };
                    if let Some(shown) = mismatch {
                        {
                            self.report(
                                &codes::ARGUMENT_TYPE_MISMATCH,
                                ident.span,
                                format!("argument `{}` of `{}` has type `{shown}`", ident.name, atom.pred.name),
                                format!("expected `{param_ty}` (parameter `{param_name}`)"),
                                Some(format!("`{shown}` is not a subtype of `{param_ty}`")),
                            );
                        }
                    }
                }
            }
        }
    }

    /// Checks a term that is not a predicate argument (equality, distance).
    pub fn term(&mut self, term: &'a Term) {
        if let Term::Name(ident) = term {
            if matches!(self.resolve(&ident.name), Resolved::Unknown) {
                self.unknown_name(&ident.name, ident.span);
            }
        }
    }

    /// Reports E0103 for a name that resolves to nothing.
    fn unknown_name(&mut self, name: &str, span: Span) {
        {
            {
                if !self.domain.declared {
                    return;
                }
                let mut candidates: Vec<&str> = self.scope.iter().map(|(n, _)| *n).collect();
                candidates.extend(self.domain.constants.keys().map(String::as_str));
                if let Some(objects) = self.objects {
                    candidates.extend(objects.keys().map(String::as_str));
                }
                let help = did_you_mean(name, candidates).map(|n| format!("did you mean `{n}`?"));
                let label = match self.place {
                    Place::Rule => "not a variable, a constant or an object of the unit's problems",
                    Place::ProblemFilter => "not a variable, a constant or an object of this problem",
                    Place::Action | Place::Prepare => "not a parameter, a quantified variable or a constant",
                };
                self.report(&codes::UNKNOWN_NAME, span, format!("unknown name `{name}`"), label.to_string(), help);
            }
        }
    }

    fn resolve(&self, name: &str) -> Resolved<'_> {
        if let Some((_, ty)) = self.scope.iter().rev().find(|(n, _)| *n == name) {
            return match ty {
                Some(ty) => Resolved::One(ty),
                None => Resolved::Unchecked,
            };
        }
        if let Some(ty) = self.domain.constants.get(name) {
            return Resolved::One(ty);
        }
        match (self.place, self.objects) {
            (Place::Rule | Place::ProblemFilter, Some(objects)) => match objects.get(name) {
                Some(types) => Resolved::Objects(types),
                None => Resolved::Unknown,
            },
            (Place::Rule | Place::ProblemFilter, None) => Resolved::Unchecked,
            (Place::Action | Place::Prepare, _) => Resolved::Unknown,
        }
    }

    /// Reports `p(x) and not p(x)` or `x = y and x != y` within one flattened conjunction.
    fn contradictions(&mut self, cond: &'a Cond) {
        let mut seen: BTreeMap<(String, bool), Span> = BTreeMap::new();
        for conjunct in conjuncts(cond) {
            let Some((key, positive)) = literal_key(conjunct) else { continue };
            if let Some(other) = seen.get(&(key.clone(), !positive)).copied() {
                let shown = cond_text(conjunct);
                let mut diag = Diag::new(
                    &codes::CONTRADICTORY_CONDITION,
                    self.file,
                    conjunct.span(),
                    format!("contradictory condition `{shown}`"),
                    "the same conjunction requires the opposite".to_string(),
                )
                .with_label(other, "contradicted here".to_string());
                if let Some((ctx_span, kind, name)) = self.context {
                    diag = diag.with_label(ctx_span, format!("in {kind} `{name}`"));
                }
                self.diags
                    .push(diag.with_help("remove one of the two conjuncts; as written the condition can never hold"));
                return;
            }
            seen.entry((key, positive)).or_insert(conjunct.span());
        }
    }
}

/// The key and polarity of a literal conjunct: atoms, negated atoms and (in)equalities.
pub fn literal_key(cond: &Cond) -> Option<(String, bool)> {
    match cond {
        Cond::Atom(atom) => Some((atom_text(atom), true)),
        Cond::Equal { left, right, negated, .. } => Some((equality_key(left, right), !negated)),
        Cond::Not(inner, _) => match inner.as_ref() {
            Cond::Atom(atom) => Some((atom_text(atom), false)),
            Cond::Equal { left, right, negated, .. } => Some((equality_key(left, right), *negated)),
            _ => None,
        },
        _ => None,
    }
}

/// `x = y` and `y = x` share one key.
fn equality_key(left: &Term, right: &Term) -> String {
    let (a, b) = (term_text(left), term_text(right));
    if a <= b {
        format!("{a} = {b}")
    } else {
        format!("{b} = {a}")
    }
}
