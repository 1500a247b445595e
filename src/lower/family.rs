//! Scenario families: a problem's parameters, evaluated once, and its members decoded from
//! their index ([`Family`], [`ParamSpace`], [`Member`]); `lower::instance` instantiates a member.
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

use std::collections::BTreeMap;
use std::sync::Arc;

use crate::diag::Diag;
use crate::lower::codes;
use crate::lower::value::{too_large, Evaluator, Value, MAX_EXPANSION};
use crate::lower::vocab::Domain;
use crate::model::Instance;
use crate::source::{SourceFile, Span};
use crate::syntax::ast::{ParamValues, ProblemFile, ProblemItem};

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
                            if hi < lo {
                                family.diags.push(
                                    Diag::new(
                                        &codes::EMPTY_PARAMETER_RANGE,
                                        file,
                                        decl.span,
                                        format!("parameter `{}` ranges over no value ({lo}..{hi})", decl.name.name),
                                        "this range is empty",
                                    )
                                    .with_help(format!("write the lower bound first: `{hi}..{lo}`")),
                                );
                            }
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
        crate::lower::instance::instantiate(self.file, self.problem, domain, ir, &member.name, &member.values)
    }
}
