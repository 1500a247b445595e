//! Instantiating one member of a family: its objects, initial facts, goal literals (with the
//! `forall` goals' filters evaluated) and aliases, checked against the domain; the scene comes
//! from `lower::scene`.
//!
//! ```irs
//! object obj{i}: item for i in 0..n - 1
//! init on(kitchen_counter, obj{i}) for i in 0..n - 1
//! goal on(dining_table, obj{i}) for i in 0..n - 1
//! ```

use std::collections::{BTreeMap, BTreeSet};
use std::sync::Arc;

use crate::diag::{did_you_mean, Diag};
use crate::ir::enumerate::{each_combination, Enumerated};
use crate::lower::codes;
use crate::lower::cond::{Place, Resolver};
use crate::lower::eval::World;
use crate::lower::scene::{Objects, Scene};
use crate::lower::value::{eval_name, expand, EvalError, Evaluator, Value, MAX_EXPANSION};
use crate::lower::vocab::Domain;
use crate::model::{GoalLiteral, GroundAtom, Instance, Literal, NumericTable};
use crate::source::{SourceFile, Span};
use crate::syntax::ast::{AliasDecl, Comprehension, Fact, FactAtom, NameTemplate, ProblemFile, ProblemItem, TypedVar};

/// Instantiates one member of `problem` (named `member`, with its `(parameter, label, value)`
/// triples): its instance and its diagnostics.
pub fn instantiate(
    file: &Arc<SourceFile>,
    problem: &ProblemFile,
    domain: &Domain,
    ir: &crate::ir::Domain,
    member: &str,
    values: &[(String, String, Value)],
) -> (Instance, Vec<Diag>) {
    let params: Vec<(String, Value)> = values.iter().map(|(p, _, v)| (p.clone(), v.clone())).collect();
    let mut builder = Builder {
        file,
        domain,
        ir,
        params: &params,
        diags: Vec::new(),
        instance: Instance {
            problem: problem.name.name.clone(),
            member: member.to_string(),
            params: values.iter().map(|(p, l, _)| (p.clone(), l.clone())).collect(),
            objects: domain.constants.clone(),
            order: Vec::new(),
            init: Vec::new(),
            goal: Vec::new(),
            bodies: Vec::new(),
            robots: Vec::new(),
            aliases: BTreeMap::new(),
            values: NumericTable::default(),
        },
    };
    builder.build(problem);
    builder.instance.values = crate::numeric::values_of(&builder.instance);
    (builder.instance, builder.diags)
}

/// Builds one member's instance, collecting diagnostics.
struct Builder<'b> {
    file: &'b Arc<SourceFile>,
    domain: &'b Domain,
    /// The domain in the IR, for evaluating goal filters.
    ir: &'b crate::ir::Domain,
    params: &'b [(String, Value)],
    diags: Vec<Diag>,
    instance: Instance,
}

impl<'b> Builder<'b> {
    /// Evaluates a declared name (`obj{i}`, `{goal.0}`); anything but a name is reported once.
    fn eval_name(&mut self, evaluator: &Evaluator<'_>, template: &NameTemplate, what: &str) -> Option<String> {
        eval_name(evaluator, template, what).map_err(|error| self.report(error)).ok()
    }

    fn report(&mut self, error: EvalError) {
        self.diags.push(error.into_diag(self.file));
    }

    fn build(&mut self, problem: &ProblemFile) {
        let mut object_spans: BTreeMap<String, Span> = BTreeMap::new();
        for item in &problem.items {
            if let ProblemItem::Object(decl) = item {
                let ty_known = self.check_object_type(&decl.ty.name, decl.ty.span);
                for locals in self.expand(&decl.comps, decl.span) {
                    let evaluator = Evaluator { params: self.params, locals };
                    let Some(name) = self.eval_name(&evaluator, &decl.name, "an object") else {
                        continue;
                    };
                    if self.domain.constants.contains_key(&name) || object_spans.contains_key(&name) {
                        let mut diag = Diag::new(
                            &codes::DUPLICATE_OBJECT,
                            self.file,
                            decl.name.span,
                            format!("duplicate object `{name}`"),
                            if self.domain.constants.contains_key(&name) {
                                format!("`{name}` is a constant of domain `{}`", self.domain.name)
                            } else {
                                "declared again here".to_string()
                            },
                        )
                        .with_help("constants exist in every problem; give every object its own name");
                        if let Some(first) = object_spans.get(&name) {
                            diag = diag.with_label(*first, "first declared here".to_string());
                        }
                        self.diags.push(diag);
                        continue;
                    }
                    object_spans.insert(name.clone(), decl.name.span);
                    let ty = if ty_known { decl.ty.name.clone() } else { crate::ir::types::ROOT_TYPE.to_string() };
                    self.instance.order.push(name.clone());
                    self.instance.objects.insert(name, ty);
                }
            }
        }
        let mut init: BTreeSet<GroundAtom> = BTreeSet::new();
        let mut goal: Vec<GoalLiteral> = Vec::new();
        for pass_goal in [false, true] {
            for item in &problem.items {
                let decl = match (item, pass_goal) {
                    (ProblemItem::Init(decl), false) | (ProblemItem::Goal(decl), true) => decl,
                    _ => continue,
                };
                for locals in self.expand(&decl.comps, decl.span) {
                    for fact in &decl.facts {
                        for (positive, atom, span) in self.facts(fact, &locals, &init, &goal) {
                            if pass_goal {
                                if !goal.iter().any(|g| g.positive == positive && g.atom == atom) {
                                    goal.push(GoalLiteral { literal: Literal { positive, atom }, span });
                                }
                            } else if positive {
                                init.insert(atom);
                            }
                        }
                    }
                }
            }
        }
        self.instance.init = init.into_iter().collect();
        self.instance.goal = goal;
        let abstract_types = self.abstract_types(problem);
        let mut scene = Scene::new(self.file, self.params, &mut self.diags);
        for item in &problem.items {
            match item {
                ProblemItem::Body(decl) => scene.bodies(decl),
                ProblemItem::Robot(decl) => scene.robot(decl),
                ProblemItem::Param(_)
                | ProblemItem::Object(_)
                | ProblemItem::Init(_)
                | ProblemItem::Goal(_)
                | ProblemItem::Alias(_)
                | ProblemItem::Abstract(_) => {}
            }
        }
        let objects = Objects {
            types: &self.instance.objects,
            spans: &object_spans,
            header: problem.name.span,
            is_abstract: &|ty: &str| abstract_types.iter().any(|sup| self.ir.types.is_subtype(ty, sup)),
        };
        (self.instance.bodies, self.instance.robots) = scene.finish(&objects);
        self.aliases(problem);
    }

    /// The types the `abstract` items name (unknown ones reported and left out).
    fn abstract_types(&mut self, problem: &ProblemFile) -> Vec<String> {
        let mut out = Vec::new();
        for item in &problem.items {
            let ProblemItem::Abstract(decl) = item else { continue };
            for ty in &decl.types {
                if self.check_object_type(&ty.name, ty.span) {
                    out.push(ty.name.clone());
                }
            }
        }
        out
    }

    /// Expands the `alias` items once the member's objects and bodies are known.
    fn aliases(&mut self, problem: &ProblemFile) {
        let bodies: BTreeSet<String> = self.instance.bodies.iter().map(|b| b.name.clone()).collect();
        // For every aliased name and every alias: the span of the declaration that gave it and the
        // other side, for the second label of a clash.
        let mut by_name: BTreeMap<String, (Span, String)> = BTreeMap::new();
        let mut by_alias: BTreeMap<String, (Span, String)> = BTreeMap::new();
        for item in &problem.items {
            let ProblemItem::Alias(decl) = item else { continue };
            for locals in self.expand(&decl.comps, decl.span) {
                let evaluator = Evaluator { params: self.params, locals };
                let Some(name) = self.eval_name(&evaluator, &decl.name, "an aliased") else { continue };
                let Some(alias) = self.eval_name(&evaluator, &decl.alias, "an alias") else { continue };
                if let Some(diag) = self.alias_error(decl, &bodies, &by_name, &by_alias, &name, &alias) {
                    self.diags.push(diag);
                    continue;
                }
                by_name.insert(name.clone(), (decl.name.span, alias.clone()));
                by_alias.insert(alias.clone(), (decl.alias.span, name.clone()));
                self.instance.aliases.insert(name, alias);
            }
        }
    }

    /// The first thing wrong with aliasing `name` as `alias`, given the aliases so far.
    fn alias_error(
        &self,
        decl: &AliasDecl,
        bodies: &BTreeSet<String>,
        by_name: &BTreeMap<String, (Span, String)>,
        by_alias: &BTreeMap<String, (Span, String)>,
        name: &str,
        alias: &str,
    ) -> Option<Diag> {
        let objects = &self.instance.objects;
        let member = if self.instance.member.is_empty() {
            String::new()
        } else {
            format!(" (in member `{}`)", self.instance.member)
        };
        if !objects.contains_key(name) && !bodies.contains(name) {
            let candidates = objects.keys().chain(bodies.iter()).map(String::as_str);
            let help = match did_you_mean(name, candidates) {
                Some(close) => format!("did you mean `{close}`?"),
                None => "an alias renames a declared object, domain constant or body".to_string(),
            };
            return Some(
                Diag::new(
                    &codes::UNKNOWN_ALIAS_TARGET,
                    self.file,
                    decl.name.span,
                    format!("cannot alias unknown name `{name}`"),
                    format!("neither an object nor a body of problem `{}`{member}", self.instance.problem),
                )
                .with_help(help),
            );
        }
        if let Some((first, earlier)) = by_name.get(name) {
            return Some(
                Diag::new(
                    &codes::DUPLICATE_ALIAS,
                    self.file,
                    decl.name.span,
                    format!("`{name}` is given two aliases, `{earlier}` and `{alias}`"),
                    format!("aliased again here{member}"),
                )
                .with_label(*first, format!("first aliased as `{earlier}` here"))
                .with_help("give every object or body at most one alias"),
            );
        }
        if let Some((first, earlier)) = by_alias.get(alias) {
            return Some(
                Diag::new(
                    &codes::SHARED_ALIAS,
                    self.file,
                    decl.alias.span,
                    format!("alias `{alias}` is given to both `{earlier}` and `{name}`"),
                    format!("used again here{member}"),
                )
                .with_label(*first, format!("first given to `{earlier}` here"))
                .with_help("give every object or body its own alias"),
            );
        }
        let is_object = objects.contains_key(alias);
        if alias != name && (is_object || bodies.contains(alias)) {
            let what = if is_object { "an object" } else { "a body" };
            return Some(
                Diag::new(
                    &codes::ALIAS_SHADOWS_NAME,
                    self.file,
                    decl.alias.span,
                    format!("alias `{alias}` of `{name}` is the name of another object or body"),
                    format!("`{alias}` is {what} of problem `{}`{member}", self.instance.problem),
                )
                .with_help(
                    "choose an alias that no object or body of the member is called, so feature names stay unambiguous",
                ),
            );
        }
        None
    }

    /// A resolver for the problem's own names (object types, `forall` filters), reporting into
    /// the member's diagnostics.
    fn resolver(&mut self) -> Resolver<'_> {
        Resolver {
            domain: self.domain,
            file: self.file,
            diags: &mut self.diags,
            context: None,
            place: Place::ProblemFilter,
            objects: None,
            scope: Vec::new(),
        }
    }

    fn check_object_type(&mut self, ty: &str, span: Span) -> bool {
        if !self.domain.declared {
            return true;
        }
        let mut resolver = self.resolver();
        resolver.check_type(ty, span).is_some()
    }

    /// Every binding of a comprehension chain, outermost first (one empty binding without any).
    fn expand(&mut self, comps: &[Comprehension], span: Span) -> Vec<Vec<(String, Value)>> {
        expand(self.file, self.params, comps, span, &mut self.diags)
    }

    /// The objects each `forall` variable takes where the filter holds, in enumeration order
    /// (the last variable fastest). The filter is lowered to the IR and evaluated by the one
    /// condition evaluator, with the member's name-valued parameters and loop variables in scope
    /// before the quantified variables; bare atoms ask the initial state built so far, `goal`
    /// atoms the goal facts before this one. More than [`MAX_EXPANSION`] bindings, or a filter
    /// too large to evaluate, is an error rather than a partial expansion.
    fn forall_bindings(
        &mut self,
        vars: &[TypedVar],
        filter: Option<&crate::syntax::ast::Cond>,
        span: Span,
        locals: &[(String, Value)],
        init: &BTreeSet<GroundAtom>,
        goal: &[GoalLiteral],
    ) -> Vec<Vec<String>> {
        let init_facts: Vec<GroundAtom> = init.iter().cloned().collect();
        let goal_facts: Vec<GroundAtom> = goal.iter().filter(|g| g.positive).map(|g| g.atom.clone()).collect();
        let world = World::from_parts(&init_facts, &goal_facts, &self.instance.objects, &self.domain.types);
        // Innermost last, as the resolver scopes them: parameters, then loop variables.
        let names: Vec<(&str, &str)> = self
            .params
            .iter()
            .chain(locals.iter())
            .filter_map(|(n, v)| match v {
                Value::Name(name) => Some((n.as_str(), name.as_str())),
                Value::Int(_) | Value::Num(_) | Value::Tuple(_) => None,
            })
            .collect();
        let mut scope: Vec<String> = names.iter().map(|(n, _)| n.to_string()).collect();
        scope.extend(vars.iter().map(|v| v.name.name.clone()));
        let filter = filter.map(|f| crate::lower::to_ir::cond_to_ir(f, self.ir, scope));
        let domains: Vec<&[&str]> = vars.iter().map(|v| world.objects_of(&v.ty.name)).collect();
        let mut out: Vec<Vec<String>> = Vec::new();
        let mut overflow = None;
        let end = each_combination(&domains, MAX_EXPANSION, &mut |objects| {
            let passes = match &filter {
                None => Ok(true),
                Some(filter) => {
                    let mut env: Vec<&str> = names.iter().map(|(_, o)| *o).collect();
                    env.extend_from_slice(objects);
                    world.truth(self.ir, filter, &mut env)
                }
            };
            match passes {
                Ok(true) => out.push(objects.iter().map(|o| o.to_string()).collect()),
                Ok(false) => {}
                Err(error) => {
                    overflow = Some(error.limit);
                    return false;
                }
            }
            true
        });
        let limit = match (end, overflow) {
            (_, Some(limit)) => limit,
            (Enumerated::Overflow, None) => MAX_EXPANSION,
            (Enumerated::Complete | Enumerated::Stopped, None) => return out,
        };
        self.diags.push(
            Diag::new(
                &codes::RANGE_TOO_LARGE,
                self.file,
                span,
                format!("`forall` expands to more than {limit} bindings"),
                "too large to enumerate".to_string(),
            )
            .with_help("quantify over fewer objects or narrow the filter"),
        );
        Vec::new()
    }

    /// The ground literals of one fact (several for a `forall` fact), checked against the domain.
    fn facts(
        &mut self,
        fact: &Fact,
        locals: &[(String, Value)],
        init: &BTreeSet<GroundAtom>,
        goal: &[GoalLiteral],
    ) -> Vec<(bool, GroundAtom, Span)> {
        match fact {
            Fact::Atom(atom) => self.fact_atom(atom, locals).into_iter().collect(),
            Fact::Forall { vars, filter, body, span } => {
                if self.domain.declared {
                    self.check_filter_vars(vars, filter.as_deref());
                }
                let bindings = self.forall_bindings(vars, filter.as_deref(), *span, locals, init, goal);
                let mut result = Vec::new();
                for bound in bindings {
                    let mut scope: Vec<(String, Value)> = locals.to_vec();
                    scope.extend(vars.iter().zip(bound).map(|(v, o)| (v.name.name.clone(), Value::Name(o))));
                    result.extend(self.fact_atom(body, &scope));
                }
                result
            }
        }
    }

    /// Checks the predicates and types of a `forall` goal's filter once per member.
    fn check_filter_vars(&mut self, vars: &[TypedVar], filter: Option<&crate::syntax::ast::Cond>) {
        let mut resolver = self.resolver();
        let pushed = resolver.bind(vars);
        if let Some(filter) = filter {
            resolver.cond(filter);
        }
        resolver.unbind(pushed);
    }

    fn fact_atom(&mut self, atom: &FactAtom, locals: &[(String, Value)]) -> Option<(bool, GroundAtom, Span)> {
        let evaluator = Evaluator { params: self.params, locals: locals.to_vec() };
        let mut args = Vec::with_capacity(atom.args.len());
        let mut failed = false;
        for arg in &atom.args {
            match evaluator.eval(arg) {
                Ok(Value::Name(name)) => args.push((name, arg.span())),
                Ok(other) => {
                    self.report(EvalError::new(
                        &codes::EXPRESSION_TYPE_ERROR,
                        arg.span(),
                        format!("a fact argument must name an object, found `{}`", other.text()),
                        &format!("this is {}", other.kind()),
                    ));
                    failed = true;
                }
                Err(error) => {
                    self.report(error);
                    failed = true;
                }
            }
        }
        if failed {
            return None;
        }
        let ground = GroundAtom { pred: atom.pred.name.clone(), args: args.iter().map(|(n, _)| n.clone()).collect() };
        if !self.domain.declared {
            return Some((!atom.negated, ground, atom.span));
        }
        let Some(params) = self.domain.predicates.get(&atom.pred.name) else {
            let help = did_you_mean(&atom.pred.name, self.domain.predicates.keys().map(String::as_str))
                .map(|n| format!("did you mean `{n}`?"));
            let mut diag = Diag::new(
                &codes::UNKNOWN_PREDICATE,
                self.file,
                atom.pred.span,
                format!("unknown predicate `{}`", atom.pred.name),
                format!("not declared in domain `{}`", self.domain.name),
            );
            if let Some(help) = help {
                diag = diag.with_help(help);
            }
            self.diags.push(diag);
            return None;
        };
        if params.len() != args.len() {
            self.diags.push(Diag::new(
                &codes::ARITY_MISMATCH,
                self.file,
                atom.span,
                codes::arity_message(&atom.pred.name, params, args.len()),
                codes::arity_label(&atom.pred.name, params),
            ));
            return None;
        }
        let mut ok = true;
        for ((name, span), (param, param_ty)) in args.iter().zip(params.iter()) {
            match self.instance.objects.get(name) {
                None => {
                    let help = did_you_mean(name, self.instance.objects.keys().map(String::as_str))
                        .map(|n| format!("did you mean `{n}`?"))
                        .unwrap_or_else(|| format!("declare it with `object {name}: {param_ty}`"));
                    let member = if self.instance.member.is_empty() {
                        String::new()
                    } else {
                        format!(" (in member `{}`)", self.instance.member)
                    };
                    self.diags.push(
                        Diag::new(
                            &codes::UNKNOWN_OBJECT,
                            self.file,
                            *span,
                            format!("unknown object `{name}`"),
                            format!("not an object of problem `{}` nor a constant{member}", self.instance.problem),
                        )
                        .with_help(help),
                    );
                    ok = false;
                }
                Some(ty) if !self.domain.types.is_subtype(ty, param_ty) => {
                    self.diags.push(
                        Diag::new(
                            &codes::ARGUMENT_TYPE_MISMATCH,
                            self.file,
                            *span,
                            format!("argument `{name}` of `{}` has type `{ty}`", atom.pred.name),
                            format!("expected `{param_ty}` (parameter `{param}`)"),
                        )
                        .with_help(format!("`{ty}` is not a subtype of `{param_ty}`")),
                    );
                    ok = false;
                }
                Some(_) => {}
            }
        }
        ok.then_some((!atom.negated, ground, atom.span))
    }
}
