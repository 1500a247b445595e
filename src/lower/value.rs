//! Values of problem-file expressions and their evaluation: [`Value`], the expression
//! [`Evaluator`] over a member's parameters and loop variables, [`EvalError`], and the expansion
//! of comprehension chains (`for i in 1..n`).
//!
//! ```irs
//! object obj{i}: item for i in 0..n - 1   # `obj0`, `obj1`, … (one binding of `i` each)
//! ```

use std::sync::Arc;

use crate::diag::{did_you_mean, Code, Diag};
use crate::lower::codes;
use crate::lower::text::float_text;
use crate::source::{SourceFile, Span};
use crate::syntax::ast::{BinOp, Comprehension, Expr, NamePart, NameTemplate};

/// Expressions nested deeper than this are an error; the parser bounds nesting well below it.
const MAX_DEPTH: usize = 128;

/// A comprehension or parameter range that expands to more values than this is an error.
pub(super) const MAX_EXPANSION: usize = 100_000;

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

    pub(super) fn kind(&self) -> &'static str {
        match self {
            Value::Int(_) | Value::Num(_) => "a number",
            Value::Name(_) => "a name",
            Value::Tuple(_) => "a tuple",
        }
    }
}

pub(super) fn too_large(file: &Arc<SourceFile>, span: Span) -> Diag {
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
pub(super) struct EvalError {
    code: &'static Code,
    span: Span,
    message: String,
    label: String,
    help: Option<String>,
}

impl EvalError {
    pub(super) fn new(code: &'static Code, span: Span, message: String, label: &str) -> EvalError {
        EvalError { code, span, message, label: label.to_string(), help: None }
    }

    pub(super) fn into_diag(self, file: &Arc<SourceFile>) -> Diag {
        let diag = Diag::new(self.code, file, self.span, self.message, self.label);
        match self.help {
            Some(help) => diag.with_help(help),
            None => diag,
        }
    }
}

/// Evaluates expressions against a member's parameters and the loop variables in scope.
pub(super) struct Evaluator<'e> {
    pub(super) params: &'e [(String, Value)],
    /// Loop and quantifier variables, innermost last.
    pub(super) locals: Vec<(String, Value)>,
}

impl Evaluator<'_> {
    pub(super) fn eval(&self, expr: &Expr) -> Result<Value, EvalError> {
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

    pub(super) fn int(&self, expr: &Expr) -> Result<i64, EvalError> {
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

    pub(super) fn float(&self, expr: &Expr) -> Result<f64, EvalError> {
        Ok(self.number(expr, 0)?.as_f64().unwrap_or_default())
    }

    /// A triple `(x, y, z)` of numbers.
    pub(super) fn triple(&self, expr: &Expr) -> Result<[f64; 3], EvalError> {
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

/// Evaluates a declared name (`obj{i}`, `{goal.0}`): anything but a name is an error.
pub(super) fn eval_name(evaluator: &Evaluator<'_>, template: &NameTemplate, what: &str) -> Result<String, EvalError> {
    match evaluator.eval(&Expr::Name(template.clone()))? {
        Value::Name(name) => Ok(name),
        other => Err(EvalError::new(
            &codes::EXPRESSION_TYPE_ERROR,
            template.span,
            format!("{what} name must be a name, found `{}`", other.text()),
            &format!("this is {}", other.kind()),
        )),
    }
}

/// Every binding of a comprehension chain, outermost first (one empty binding without any);
/// an error is reported into `diags` and ends the expansion with no binding.
pub(super) fn expand(
    file: &Arc<SourceFile>,
    params: &[(String, Value)],
    comps: &[Comprehension],
    span: Span,
    diags: &mut Vec<Diag>,
) -> Vec<Vec<(String, Value)>> {
    let mut out: Vec<Vec<(String, Value)>> = vec![Vec::new()];
    for comp in comps {
        let mut next = Vec::new();
        for locals in &out {
            let evaluator = Evaluator { params, locals: locals.clone() };
            let (lo, hi) = match (evaluator.int(&comp.lo), evaluator.int(&comp.hi)) {
                (Ok(lo), Ok(hi)) => (lo, hi),
                (Err(error), _) | (_, Err(error)) => {
                    diags.push(error.into_diag(file));
                    return Vec::new();
                }
            };
            if hi >= lo && ((hi - lo) as u128 + next.len() as u128) >= MAX_EXPANSION as u128 {
                diags.push(too_large(file, span));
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
