//! Scenario families: enumerating a problem's members and instantiating each into a concrete
//! [`Instance`] (objects, initial state, goal, bodies and robots).
//!
//! A family's members are the cartesian product of its parameters in declaration order, the
//! last varying fastest; [`Family::member`] decodes a member from its index, so enumeration is
//! lazy and costs nothing per member until it is instantiated.
//!
//! ```irs
//! param n in 1..2
//! param goal_at in [dining = dining_goal, kitchen_goal]
//! ```
//!
//! has the members `n=1,goal_at=dining`, `n=1,goal_at=kitchen_goal`, `n=2,goal_at=dining` and
//! `n=2,goal_at=kitchen_goal`.

use std::collections::{BTreeMap, BTreeSet};
use std::sync::Arc;

use crate::diag::{did_you_mean, Code, Diag};
use crate::ir::enumerate::{each_combination, Enumerated};
use crate::lower::codes;
use crate::lower::cond::{Place, Resolver};
use crate::lower::eval::World;
use crate::lower::text::float_text;
use crate::lower::vocab::Domain;
use crate::model::{
    Base, BaseKind, Body, GoalLiteral, Gripper, GroundAtom, Instance, Joint, JointKind, Literal, NumericTable, Robot,
    Shape,
};
use crate::source::{SourceFile, Span};
use crate::syntax::ast::{
    AliasDecl, BinOp, BodyDecl, Comprehension, Expr, Fact, FactAtom, NamePart, NameTemplate, ParamValues, ProblemFile,
    ProblemItem, RobotClause, RobotDecl, Shape as AstShape, ShapeKind, TypedVar,
};

/// Expressions nested deeper than this are an error; the parser bounds nesting well below it.
const MAX_DEPTH: usize = 128;

/// A comprehension or parameter range that expands to more values than this is an error.
const MAX_EXPANSION: usize = 100_000;

/// A value of a problem-file expression.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    Int(i64),
    Num(f64),
    /// An object or symbol name (also the result of a template such as `obj{i}`).
    Name(String),
    Tuple(Vec<Value>),
}

impl Value {
    /// The value as written in the languages: `3`, `0.5`, `tray`, `(kitchen_counter, 2.9, -0.6)`.
    pub fn text(&self) -> String {
        match self {
            Value::Int(value) => value.to_string(),
            Value::Num(value) => float_text(*value),
            Value::Name(name) => name.clone(),
            Value::Tuple(items) => format!("({})", items.iter().map(Value::text).collect::<Vec<_>>().join(", ")),
        }
    }

    /// The value as a number, if it is one.
    pub fn as_f64(&self) -> Option<f64> {
        match self {
            Value::Int(value) => Some(*value as f64),
            Value::Num(value) => Some(*value),
            Value::Name(_) | Value::Tuple(_) => None,
        }
    }

    fn kind(&self) -> &'static str {
        match self {
            Value::Int(_) | Value::Num(_) => "a number",
            Value::Name(_) => "a name",
            Value::Tuple(_) => "a tuple",
        }
    }
}

/// The values one parameter ranges over, each with its label for member names.
#[derive(Clone, Debug)]
pub struct ParamSpace {
    pub name: String,
    pub values: Vec<(String, Value)>,
}

/// One member of a family: its index, its name and its parameter values.
#[derive(Clone, Debug)]
pub struct Member {
    pub index: usize,
    /// `n=3,goal=dining,tray=counter`; empty for a problem without parameters.
    pub name: String,
    /// `(parameter, label, value)` in declaration order.
    pub values: Vec<(String, String, Value)>,
}

/// A problem file's parameters, evaluated once; members are decoded from their index on demand.
#[derive(Clone, Debug)]
pub struct Family<'a> {
    pub file: &'a Arc<SourceFile>,
    pub problem: &'a ProblemFile,
    pub params: Vec<ParamSpace>,
    /// Errors in the parameter declarations themselves.
    pub diags: Vec<Diag>,
}

/// The members of a problem file, lazily (see [`Family::members`]).
pub fn members<'a>(file: &'a Arc<SourceFile>, problem: &'a ProblemFile) -> Family<'a> {
    Family::new(file, problem)
}

impl<'a> Family<'a> {
    /// Evaluates the parameter declarations of a problem file.
    pub fn new(file: &'a Arc<SourceFile>, problem: &'a ProblemFile) -> Family<'a> {
        let mut family = Family { file, problem, params: Vec::new(), diags: Vec::new() };
        let mut seen: BTreeMap<&str, Span> = BTreeMap::new();
        for item in &problem.items {
            let ProblemItem::Param(decl) = item else { continue };
            if let Some(first) = seen.get(decl.name.name.as_str()) {
                family.diags.push(
                    Diag::new(
                        &codes::DUPLICATE_PARAMETER,
                        file,
                        decl.name.span,
                        format!("duplicate parameter `{}`", decl.name.name),
                        "declared again here".to_string(),
                    )
                    .with_label(*first, "first declared here".to_string())
                    .with_help("remove or rename one of the two parameters"),
                );
                continue;
            }
            seen.insert(&decl.name.name, decl.name.span);
            let evaluator = Evaluator { params: &[], locals: Vec::new() };
            let values = match &decl.values {
                ParamValues::Range { lo, hi, .. } => match (evaluator.int(lo), evaluator.int(hi)) {
                    (Ok(lo), Ok(hi)) => {
                        if hi >= lo && (hi - lo) as u128 >= MAX_EXPANSION as u128 {
                            family.diags.push(too_large(file, decl.span));
                            Vec::new()
                        } else {
                            (lo..=hi).map(|v| (v.to_string(), Value::Int(v))).collect()
                        }
                    }
                    (Err(error), _) | (_, Err(error)) => {
                        family.diags.push(error.into_diag(file));
                        Vec::new()
                    }
                },
                ParamValues::List(values, _) => {
                    let mut out = Vec::new();
                    for (index, value) in values.iter().enumerate() {
                        match evaluator.eval(&value.value) {
                            Ok(evaluated) => {
                                let label = match (&value.label, &evaluated) {
                                    (Some(label), _) => label.name.clone(),
                                    (None, Value::Int(_) | Value::Num(_) | Value::Name(_)) => evaluated.text(),
                                    (None, Value::Tuple(_)) => index.to_string(),
                                };
                                out.push((label, evaluated));
                            }
                            Err(error) => family.diags.push(error.into_diag(file)),
                        }
                    }
                    out
                }
            };
            family.params.push(ParamSpace { name: decl.name.name.clone(), values });
        }
        family
    }

    /// The number of members (1 without parameters; 0 if a parameter has no values).
    pub fn len(&self) -> usize {
        self.params.iter().fold(1usize, |acc, p| acc.saturating_mul(p.values.len()))
    }

    /// True if the family has no member at all.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The member with this index (mixed radix, the last parameter varying fastest).
    pub fn member(&self, index: usize) -> Option<Member> {
        if index >= self.len() {
            return None;
        }
        let mut rest = index;
        let mut values = Vec::with_capacity(self.params.len());
        for param in self.params.iter().rev() {
            let radix = param.values.len().max(1);
            let (label, value) = param.values.get(rest % radix)?;
            values.push((param.name.clone(), label.clone(), value.clone()));
            rest /= radix;
        }
        values.reverse();
        let name = values.iter().map(|(p, l, _)| format!("{p}={l}")).collect::<Vec<_>>().join(",");
        Some(Member { index, name, values })
    }

    /// Every member, lazily, in order.
    pub fn members(&self) -> impl Iterator<Item = Member> + '_ {
        (0..self.len()).filter_map(|index| self.member(index))
    }

    /// Instantiates one member. Diagnostics are per member; callers checking many members
    /// dedupe them by span and code.
    pub fn instantiate(&self, domain: &Domain, ir: &crate::ir::Domain, member: &Member) -> (Instance, Vec<Diag>) {
        let params: Vec<(String, Value)> = member.values.iter().map(|(p, _, v)| (p.clone(), v.clone())).collect();
        let mut builder = Builder {
            file: self.file,
            domain,
            ir,
            params: &params,
            diags: Vec::new(),
            instance: Instance {
                problem: self.problem.name.name.clone(),
                member: member.name.clone(),
                params: member.values.iter().map(|(p, l, _)| (p.clone(), l.clone())).collect(),
                objects: domain.constants.clone(),
                order: Vec::new(),
                init: Vec::new(),
                goal: Vec::new(),
                bodies: Vec::new(),
                robots: Vec::new(),
                aliases: BTreeMap::new(),
                values: NumericTable::default(),
            },
            body_spans: Vec::new(),
        };
        builder.build(self.problem);
        builder.instance.values = crate::numeric::values_of(&builder.instance);
        (builder.instance, builder.diags)
    }
}

fn too_large(file: &Arc<SourceFile>, span: Span) -> Diag {
    Diag::new(
        &codes::RANGE_TOO_LARGE,
        file,
        span,
        format!("range expands to more than {MAX_EXPANSION} values"),
        "too large to enumerate".to_string(),
    )
    .with_help("use a smaller range")
}

/// An evaluation error, turned into a diagnostic by the caller.
#[derive(Debug)]
struct EvalError {
    code: &'static Code,
    span: Span,
    message: String,
    label: String,
    help: Option<String>,
}

impl EvalError {
    fn new(code: &'static Code, span: Span, message: String, label: &str) -> EvalError {
        EvalError { code, span, message, label: label.to_string(), help: None }
    }

    fn into_diag(self, file: &Arc<SourceFile>) -> Diag {
        let diag = Diag::new(self.code, file, self.span, self.message, self.label);
        match self.help {
            Some(help) => diag.with_help(help),
            None => diag,
        }
    }
}

/// Evaluates expressions against a member's parameters and the loop variables in scope.
struct Evaluator<'e> {
    params: &'e [(String, Value)],
    /// Loop and quantifier variables, innermost last.
    locals: Vec<(String, Value)>,
}

impl Evaluator<'_> {
    fn eval(&self, expr: &Expr) -> Result<Value, EvalError> {
        self.eval_at(expr, 0)
    }

    fn lookup(&self, name: &str) -> Option<&Value> {
        self.locals
            .iter()
            .rev()
            .find(|(n, _)| n == name)
            .or_else(|| self.params.iter().find(|(n, _)| n == name))
            .map(|(_, v)| v)
    }

    fn eval_at(&self, expr: &Expr, depth: usize) -> Result<Value, EvalError> {
        if depth > MAX_DEPTH {
            // The same limit as the parser's nesting bound (E0007), which normally stops such an
            // expression first; this guard keeps evaluation's own recursion bounded regardless.
            return Err(EvalError::new(
                &crate::syntax::codes::NESTING_TOO_DEEP,
                expr.span(),
                "expression nested too deeply".to_string(),
                "too deep to evaluate",
            ));
        }
        match expr {
            Expr::Number(number) => Ok(if number.int && number.value.abs() < 9.0e15 {
                Value::Int(number.value as i64)
            } else {
                Value::Num(number.value)
            }),
            Expr::Name(template) => self.template(template, depth),
            Expr::Tuple(items, _) => {
                items.iter().map(|item| self.eval_at(item, depth + 1)).collect::<Result<Vec<_>, _>>().map(Value::Tuple)
            }
            Expr::Field(base, field, span) => {
                let items = self.tuple(base, depth)?;
                let index = field.value as usize;
                items.get(index).cloned().ok_or_else(|| {
                    let mut error = EvalError::new(
                        &codes::TUPLE_INDEX_OUT_OF_RANGE,
                        *span,
                        format!("tuple field `.{index}` out of range"),
                        &format!("the tuple has {} field{}", items.len(), if items.len() == 1 { "" } else { "s" }),
                    );
                    error.help = Some(format!("fields are numbered from 0 to {}", items.len().saturating_sub(1)));
                    error
                })
            }
            Expr::Index(base, index, span) => {
                let items = self.tuple(base, depth)?;
                let position = self.int_at(index, depth + 1)?;
                usize::try_from(position).ok().and_then(|p| items.get(p)).cloned().ok_or_else(|| {
                    EvalError::new(
                        &codes::TUPLE_INDEX_OUT_OF_RANGE,
                        *span,
                        format!("index `{position}` out of range"),
                        &format!("the tuple has {} element{}", items.len(), if items.len() == 1 { "" } else { "s" }),
                    )
                })
            }
            Expr::Call(function, args, span) => {
                if function.name != "len" {
                    let mut error = EvalError::new(
                        &codes::UNKNOWN_FUNCTION,
                        function.span,
                        format!("unknown function `{}`", function.name),
                        "not a built-in function",
                    );
                    error.help = Some("the only built-in function is `len`".to_string());
                    return Err(error);
                }
                let [arg] = args.as_slice() else {
                    return Err(EvalError::new(
                        &codes::FUNCTION_ARITY_MISMATCH,
                        *span,
                        format!("`len` takes 1 argument, found {}", args.len()),
                        "wrong number of arguments",
                    ));
                };
                let items = self.tuple(arg, depth)?;
                Ok(Value::Int(items.len() as i64))
            }
            Expr::Neg(inner, _) => match self.number(inner, depth)? {
                Value::Int(value) => Ok(Value::Int(-value)),
                other => Ok(Value::Num(-other.as_f64().unwrap_or_default())),
            },
            Expr::Binary(left, op, right, span) => {
                let a = self.number(left, depth)?;
                let b = self.number(right, depth)?;
                match (a, b, op) {
                    (Value::Int(a), Value::Int(b), BinOp::Add) => Ok(Value::Int(a.saturating_add(b))),
                    (Value::Int(a), Value::Int(b), BinOp::Sub) => Ok(Value::Int(a.saturating_sub(b))),
                    (Value::Int(a), Value::Int(b), BinOp::Mul) => Ok(Value::Int(a.saturating_mul(b))),
                    (a, b, op) => {
                        let (a, b) = (a.as_f64().unwrap_or_default(), b.as_f64().unwrap_or_default());
                        match op {
                            BinOp::Add => Ok(Value::Num(a + b)),
                            BinOp::Sub => Ok(Value::Num(a - b)),
                            BinOp::Mul => Ok(Value::Num(a * b)),
                            BinOp::Div if b == 0.0 => Err(EvalError::new(
                                &codes::DIVISION_BY_ZERO,
                                *span,
                                "division by zero".to_string(),
                                "the divisor is 0",
                            )),
                            BinOp::Div => Ok(Value::Num(a / b)),
                        }
                    }
                }
            }
        }
    }

    fn template(&self, template: &NameTemplate, depth: usize) -> Result<Value, EvalError> {
        if let [NamePart::Lit(name)] = template.parts.as_slice() {
            return Ok(self.lookup(name).cloned().unwrap_or_else(|| Value::Name(name.clone())));
        }
        let mut out = String::new();
        for part in &template.parts {
            match part {
                NamePart::Lit(text) => out.push_str(text),
                NamePart::Expr(expr) => match self.eval_at(expr, depth + 1)? {
                    Value::Int(value) => out.push_str(&value.to_string()),
                    Value::Num(value) if value.fract() == 0.0 => out.push_str(&float_text(value)),
                    Value::Name(name) => out.push_str(&name),
                    other => {
                        return Err(EvalError::new(
                            &codes::EXPRESSION_TYPE_ERROR,
                            expr.span(),
                            format!("a name template part must be an integer or a name, found `{}`", other.text()),
                            &format!("this is {}", other.kind()),
                        ))
                    }
                },
            }
        }
        Ok(Value::Name(out))
    }

    /// Reports E0301 when a plain name that is neither a local nor a parameter is used as a value.
    fn unknown_param(&self, expr: &Expr, wanted: &str) -> Option<EvalError> {
        let Expr::Name(template) = expr else { return None };
        let [NamePart::Lit(name)] = template.parts.as_slice() else { return None };
        if self.lookup(name).is_some() {
            return None;
        }
        let candidates = self.locals.iter().map(|(n, _)| n.as_str()).chain(self.params.iter().map(|(n, _)| n.as_str()));
        let mut error = EvalError::new(
            &codes::UNKNOWN_PARAMETER,
            template.span,
            format!("unknown parameter `{name}`"),
            &format!("{wanted} is required here; `{name}` is neither a loop variable nor a parameter"),
        );
        error.help = Some(match did_you_mean(name, candidates) {
            Some(close) => format!("did you mean `{close}`?"),
            None => format!("declare it with `param {name} in ...`"),
        });
        Some(error)
    }

    fn number(&self, expr: &Expr, depth: usize) -> Result<Value, EvalError> {
        if let Some(error) = self.unknown_param(expr, "a number") {
            return Err(error);
        }
        let value = self.eval_at(expr, depth + 1)?;
        match value {
            Value::Int(_) | Value::Num(_) => Ok(value),
            other => Err(EvalError::new(
                &codes::EXPRESSION_TYPE_ERROR,
                expr.span(),
                format!("expected a number, found `{}`", other.text()),
                &format!("this is {}", other.kind()),
            )),
        }
    }

    fn tuple(&self, expr: &Expr, depth: usize) -> Result<Vec<Value>, EvalError> {
        if let Some(error) = self.unknown_param(expr, "a tuple") {
            return Err(error);
        }
        match self.eval_at(expr, depth + 1)? {
            Value::Tuple(items) => Ok(items),
            other => Err(EvalError::new(
                &codes::EXPRESSION_TYPE_ERROR,
                expr.span(),
                format!("expected a tuple, found `{}`", other.text()),
                &format!("this is {}", other.kind()),
            )),
        }
    }

    fn int(&self, expr: &Expr) -> Result<i64, EvalError> {
        self.int_at(expr, 0)
    }

    fn int_at(&self, expr: &Expr, depth: usize) -> Result<i64, EvalError> {
        match self.number(expr, depth)? {
            Value::Int(value) => Ok(value),
            Value::Num(value) if value.fract() == 0.0 && value.abs() < 9.0e15 => Ok(value as i64),
            other => Err(EvalError::new(
                &codes::EXPRESSION_TYPE_ERROR,
                expr.span(),
                format!("expected an integer, found `{}`", other.text()),
                "range bounds and indices must be integers",
            )),
        }
    }

    fn float(&self, expr: &Expr) -> Result<f64, EvalError> {
        Ok(self.number(expr, 0)?.as_f64().unwrap_or_default())
    }

    /// A triple `(x, y, z)` of numbers.
    fn triple(&self, expr: &Expr) -> Result<[f64; 3], EvalError> {
        let items = self.tuple(expr, 0)?;
        let numbers: Vec<f64> = items.iter().filter_map(Value::as_f64).collect();
        match numbers.as_slice() {
            [x, y, z] if items.len() == 3 => Ok([*x, *y, *z]),
            _ => Err(EvalError::new(
                &codes::EXPRESSION_TYPE_ERROR,
                expr.span(),
                format!("expected three numbers, found `{}`", Value::Tuple(items).text()),
                "a position, orientation or axis is `(x, y, z)`",
            )),
        }
    }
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
    /// For every body of `instance.bodies`, the span of its declaration's `on` clause (or of the
    /// declaration), so a body resting on an unknown body can be reported there.
    body_spans: Vec<Span>,
}

impl<'b> Builder<'b> {
    fn evaluator(&self) -> Evaluator<'b> {
        Evaluator { params: self.params, locals: Vec::new() }
    }

    /// Evaluates a declared name (`obj{i}`, `{goal.0}`); anything but a name is reported once.
    fn eval_name(&mut self, evaluator: &Evaluator<'_>, template: &NameTemplate, what: &str) -> Option<String> {
        match evaluator.eval(&Expr::Name(template.clone())) {
            Ok(Value::Name(name)) => Some(name),
            Ok(other) => {
                self.report(EvalError::new(
                    &codes::EXPRESSION_TYPE_ERROR,
                    template.span,
                    format!("{what} name must be a name, found `{}`", other.text()),
                    &format!("this is {}", other.kind()),
                ));
                None
            }
            Err(error) => {
                self.report(error);
                None
            }
        }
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
        for item in &problem.items {
            match item {
                ProblemItem::Body(decl) => self.bodies(decl),
                ProblemItem::Robot(decl) => self.robot(decl),
                ProblemItem::Param(_)
                | ProblemItem::Object(_)
                | ProblemItem::Init(_)
                | ProblemItem::Goal(_)
                | ProblemItem::Alias(_) => {}
            }
        }
        let names: BTreeSet<String> = self.instance.bodies.iter().map(|b| b.name.clone()).collect();
        let mut unknown_on = Vec::new();
        for (body, item) in self.instance.bodies.iter().zip(self.body_spans.iter().copied()) {
            if let Some(on) = &body.on {
                if !names.contains(on) {
                    unknown_on.push((item, body.name.clone(), on.clone()));
                }
            }
        }
        for (span, body, on) in unknown_on {
            let help = did_you_mean(&on, names.iter().map(String::as_str)).map(|n| format!("did you mean `{n}`?"));
            let mut diag = Diag::new(
                &codes::UNKNOWN_SUPPORT_BODY,
                self.file,
                span,
                format!("body `{body}` rests on unknown body `{on}`"),
                "no body of this name in the scene".to_string(),
            );
            if let Some(help) = help {
                diag = diag.with_help(help);
            }
            self.diags.push(diag);
        }
        self.aliases(problem);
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

    fn check_object_type(&mut self, ty: &str, span: Span) -> bool {
        if !self.domain.declared {
            return true;
        }
        let mut resolver = Resolver {
            domain: self.domain,
            file: self.file,
            diags: &mut self.diags,
            context: None,
            place: Place::ProblemFilter,
            objects: None,
            scope: Vec::new(),
        };
        resolver.check_type(ty, span).is_some()
    }

    /// Every binding of a comprehension chain, outermost first (one empty binding without any).
    fn expand(&mut self, comps: &[Comprehension], span: Span) -> Vec<Vec<(String, Value)>> {
        let mut out: Vec<Vec<(String, Value)>> = vec![Vec::new()];
        for comp in comps {
            let mut next = Vec::new();
            for locals in &out {
                let evaluator = Evaluator { params: self.params, locals: locals.clone() };
                let (lo, hi) = match (evaluator.int(&comp.lo), evaluator.int(&comp.hi)) {
                    (Ok(lo), Ok(hi)) => (lo, hi),
                    (Err(error), _) | (_, Err(error)) => {
                        self.report(error);
                        return Vec::new();
                    }
                };
                if hi >= lo && ((hi - lo) as u128 + next.len() as u128) >= MAX_EXPANSION as u128 {
                    self.diags.push(too_large(self.file, span));
                    return Vec::new();
                }
                for value in lo..=hi {
                    let mut bound = locals.clone();
                    bound.push((comp.var.name.clone(), Value::Int(value)));
                    next.push(bound);
                }
            }
            out = next;
        }
        out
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
        let mut resolver = Resolver {
            domain: self.domain,
            file: self.file,
            diags: &mut self.diags,
            context: None,
            place: Place::ProblemFilter,
            objects: None,
            scope: Vec::new(),
        };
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

    fn shape(&mut self, evaluator: &Evaluator<'_>, shape: &AstShape) -> Option<Shape> {
        let mut dims = Vec::with_capacity(shape.dims.len());
        for dim in &shape.dims {
            match evaluator.float(dim) {
                Ok(value) => dims.push(value),
                Err(error) => {
                    self.report(error);
                    return None;
                }
            }
        }
        let (result, wanted) = match (shape.kind, dims.as_slice()) {
            (ShapeKind::Box, [x, y, z]) => (Some(Shape::Box { size: [*x, *y, *z] }), 3),
            (ShapeKind::Cylinder, [radius, height]) => (Some(Shape::Cylinder { radius: *radius, height: *height }), 2),
            (ShapeKind::Sphere, [radius]) => (Some(Shape::Sphere { radius: *radius }), 1),
            (ShapeKind::Box, _) => (None, 3),
            (ShapeKind::Cylinder, _) => (None, 2),
            (ShapeKind::Sphere, _) => (None, 1),
        };
        if result.is_none() {
            let name = match shape.kind {
                ShapeKind::Box => "box",
                ShapeKind::Cylinder => "cylinder",
                ShapeKind::Sphere => "sphere",
            };
            self.diags.push(Diag::new(
                &codes::SHAPE_DIMENSION_MISMATCH,
                self.file,
                shape.span,
                format!(
                    "`{name}` takes {wanted} dimension{}, found {}",
                    if wanted == 1 { "" } else { "s" },
                    dims.len()
                ),
                "wrong number of dimensions".to_string(),
            ));
        }
        result
    }

    fn bodies(&mut self, decl: &BodyDecl) {
        for locals in self.expand(&decl.comps, decl.span) {
            let evaluator = Evaluator { params: self.params, locals };
            let Some(name) = self.eval_name(&evaluator, &decl.name, "a body") else {
                continue;
            };
            let Some(shape) = self.shape(&evaluator, &decl.shape) else { continue };
            let position = match evaluator.triple(&decl.at) {
                Ok(position) => position,
                Err(error) => {
                    self.report(error);
                    continue;
                }
            };
            let yaw_deg = match decl.yaw.as_ref().map(|yaw| evaluator.float(yaw)).transpose() {
                Ok(yaw) => yaw.unwrap_or(0.0),
                Err(error) => {
                    self.report(error);
                    continue;
                }
            };
            let on = match decl.on.as_ref().map(|on| evaluator.eval(on)).transpose() {
                Ok(None) => None,
                Ok(Some(Value::Name(on))) => Some(on),
                Ok(Some(other)) => {
                    self.report(EvalError::new(
                        &codes::EXPRESSION_TYPE_ERROR,
                        decl.on.as_ref().map(Expr::span).unwrap_or(decl.span),
                        format!("`on` must name a body, found `{}`", other.text()),
                        &format!("this is {}", other.kind()),
                    ));
                    continue;
                }
                Err(error) => {
                    self.report(error);
                    continue;
                }
            };
            self.body_spans.push(decl.on.as_ref().map_or(decl.span, Expr::span));
            self.instance.bodies.push(Body { name, shape, position, yaw_deg, on });
        }
    }

    fn robot(&mut self, decl: &RobotDecl) {
        let evaluator = self.evaluator();
        let mut errors: Vec<EvalError> = Vec::new();
        let mut scene: Vec<(&'static Code, Span, String)> = Vec::new();
        let mut shapes: Vec<(usize, &AstShape)> = Vec::new();
        let mut robot = Robot {
            name: decl.name.name.clone(),
            base: Base { kind: BaseKind::Fixed, position: [0.0; 3], yaw_deg: 0.0 },
            joints: Vec::new(),
            grippers: Vec::new(),
            start: Vec::new(),
        };
        let triple_or = |expr: &Option<Expr>, default: [f64; 3], errors: &mut Vec<EvalError>| match expr {
            None => default,
            Some(expr) => evaluator.triple(expr).unwrap_or_else(|error| {
                errors.push(error);
                default
            }),
        };
        let mut links: BTreeSet<String> = BTreeSet::from(["base".to_string()]);
        for clause in &decl.clauses {
            match clause {
                RobotClause::Base { kind, at, yaw, .. } => {
                    robot.base.kind = match kind.name.as_str() {
                        "planar" => BaseKind::Planar,
                        "fixed" => BaseKind::Fixed,
                        other => {
                            scene.push((
                                &codes::UNKNOWN_BASE_KIND,
                                kind.span,
                                format!("unknown base kind `{other}`; expected `planar` or `fixed`"),
                            ));
                            BaseKind::Fixed
                        }
                    };
                    robot.base.position = triple_or(&Some(at.clone()), [0.0; 3], &mut errors);
                    if let Some(yaw) = yaw {
                        match evaluator.float(yaw) {
                            Ok(value) => robot.base.yaw_deg = value,
                            Err(error) => errors.push(error),
                        }
                    }
                }
                RobotClause::Joint(joint) => {
                    let kind = match joint.kind.name.as_str() {
                        "revolute" => JointKind::Revolute,
                        "continuous" => JointKind::Continuous,
                        "prismatic" => JointKind::Prismatic,
                        "fixed" => JointKind::Fixed,
                        other => {
                            scene.push((
                                &codes::UNKNOWN_JOINT_KIND,
                                joint.kind.span,
                                format!("unknown joint kind `{other}`; expected `revolute`, `continuous`, `prismatic` or `fixed`"),
                            ));
                            JointKind::Fixed
                        }
                    };
                    if !links.contains(&joint.parent.name) {
                        scene.push((
                            &codes::UNKNOWN_PARENT_LINK,
                            joint.parent.span,
                            format!("unknown parent link `{}` of joint `{}`", joint.parent.name, joint.name.name),
                        ));
                    }
                    let limits = match &joint.limits {
                        None => None,
                        Some((lo, hi)) => match (evaluator.float(lo), evaluator.float(hi)) {
                            (Ok(lo), Ok(hi)) => Some((lo, hi)),
                            (Err(error), _) | (_, Err(error)) => {
                                errors.push(error);
                                None
                            }
                        },
                    };
                    if let Some(link) = &joint.link {
                        shapes.push((robot.joints.len(), link));
                    }
                    robot.joints.push(Joint {
                        name: joint.name.name.clone(),
                        kind,
                        parent: joint.parent.name.clone(),
                        origin: triple_or(&joint.at, [0.0; 3], &mut errors),
                        rpy_deg: triple_or(&joint.rpy, [0.0; 3], &mut errors),
                        axis: triple_or(&joint.axis, [0.0, 0.0, 1.0], &mut errors),
                        limits,
                        link: None,
                    });
                    links.insert(joint.name.name.clone());
                }
                RobotClause::Gripper { name, link, at, rpy, .. } => {
                    if !links.contains(&link.name) {
                        scene.push((
                            &codes::UNKNOWN_GRIPPER_LINK,
                            link.span,
                            format!("unknown link `{}` for gripper `{}`", link.name, name.name),
                        ));
                    }
                    robot.grippers.push(Gripper {
                        name: name.name.clone(),
                        link: link.name.clone(),
                        origin: triple_or(at, [0.0; 3], &mut errors),
                        rpy_deg: triple_or(rpy, [0.0; 3], &mut errors),
                    });
                }
                RobotClause::Start(values, _) => {
                    for (joint, value) in values {
                        if !robot.joints.iter().any(|j| j.name == joint.name) {
                            scene.push((
                                &codes::UNKNOWN_START_JOINT,
                                joint.span,
                                format!("unknown joint `{}` in `start`", joint.name),
                            ));
                        }
                        match evaluator.float(value) {
                            Ok(value) => robot.start.push((joint.name.clone(), value)),
                            Err(error) => errors.push(error),
                        }
                    }
                }
            }
        }
        for (index, shape) in shapes {
            let link = self.shape(&evaluator, shape);
            if let Some(joint) = robot.joints.get_mut(index) {
                joint.link = link;
            }
        }
        for error in errors {
            self.report(error);
        }
        for (code, span, message) in scene {
            self.diags.push(
                Diag::new(code, self.file, span, message, "in this robot".to_string())
                    .with_label(decl.name.span, format!("in robot `{}`", decl.name.name)),
            );
        }
        self.instance.robots.push(robot);
    }
}
