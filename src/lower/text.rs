//! Canonical one-line text of conditions and atoms, used as comparison keys and in messages.

use crate::syntax::ast::{Atom, Cond, NumExpr, Number, Qualifier, Quantifier, Term, TypedVar};

/// Conditions nested deeper than this print as `...`; the parser bounds nesting well below it.
const MAX_DEPTH: usize = 128;

/// The text of a term: the name, or `_`.
pub fn term_text(term: &Term) -> &str {
    match term {
        Term::Name(ident) => &ident.name,
        Term::Wildcard(_) => "_",
    }
}

/// `init on(a, _)`.
pub fn atom_text(atom: &Atom) -> String {
    let mut out = String::new();
    match atom.qualifier {
        Some(Qualifier::Init) => out.push_str("init "),
        Some(Qualifier::Goal) => out.push_str("goal "),
        None => {}
    }
    out.push_str(&atom.pred.name);
    out.push('(');
    for (index, arg) in atom.args.iter().enumerate() {
        if index > 0 {
            out.push_str(", ");
        }
        out.push_str(term_text(arg));
    }
    out.push(')');
    out
}

/// A number as written: integers without a fraction, others in Rust's shortest form.
pub fn number_text(number: &Number) -> String {
    float_text(number.value)
}

/// Formats a float the way the languages write numbers (`3`, `0.5`, `-2.25`).
pub fn float_text(value: f64) -> String {
    if value.fract() == 0.0 && value.abs() < 1e15 {
        format!("{}", value as i64)
    } else {
        format!("{value}")
    }
}

/// The canonical text of a condition (fully parenthesised where precedence needs it).
pub fn cond_text(cond: &Cond) -> String {
    let mut out = String::new();
    write_cond(&mut out, cond, 0);
    out
}

fn vars_text(out: &mut String, vars: &[TypedVar]) {
    for (index, var) in vars.iter().enumerate() {
        if index > 0 {
            out.push_str(", ");
        }
        out.push_str(&var.name.name);
        out.push_str(": ");
        out.push_str(&var.ty.name);
    }
}

fn write_num(out: &mut String, num: &NumExpr, depth: usize) {
    match num {
        NumExpr::Number(number) => out.push_str(&number_text(number)),
        NumExpr::Count { vars, filter, .. } => {
            out.push_str("count(");
            vars_text(out, vars);
            if let Some(filter) = filter {
                out.push_str(" where ");
                write_cond(out, filter, depth + 1);
            }
            out.push(')');
        }
        NumExpr::Distance { from, to, .. } => {
            out.push_str(&format!("distance({}, {})", term_text(from), term_text(to)));
        }
        NumExpr::Misplaced(_) => out.push_str("misplaced"),
    }
}

/// The canonical text of a numeric feature: `count(o: item where ...)`, `misplaced`.
pub fn num_text(num: &NumExpr) -> String {
    let mut out = String::new();
    write_num(&mut out, num, 0);
    out
}

fn write_cond(out: &mut String, cond: &Cond, depth: usize) {
    if depth > MAX_DEPTH {
        out.push_str("...");
        return;
    }
    match cond {
        Cond::True(_) => out.push_str("true"),
        Cond::Atom(atom) => out.push_str(&atom_text(atom)),
        Cond::Equal { left, right, negated, .. } => {
            let op = if *negated { "!=" } else { "=" };
            out.push_str(&format!("{} {op} {}", term_text(left), term_text(right)));
        }
        Cond::Compare { left, op, right, .. } => {
            write_num(out, left, depth);
            out.push_str(&format!(" {} ", op.as_str()));
            write_num(out, right, depth);
        }
        Cond::Not(inner, _) => {
            out.push_str("not ");
            write_tight(out, inner, depth + 1);
        }
        Cond::And(items, _) | Cond::Or(items, _) => {
            let sep = if matches!(cond, Cond::And(..)) { " and " } else { " or " };
            for (index, item) in items.iter().enumerate() {
                if index > 0 {
                    out.push_str(sep);
                }
                let needs_parens = matches!(item, Cond::Or(..)) || (sep == " or " && matches!(item, Cond::And(..)));
                if needs_parens {
                    out.push('(');
                    write_cond(out, item, depth + 1);
                    out.push(')');
                } else {
                    write_cond(out, item, depth + 1);
                }
            }
        }
        Cond::Quant { quant, vars, filter, body, .. } => {
            out.push_str(match quant {
                Quantifier::Forall => "forall ",
                Quantifier::Exists => "exists ",
            });
            vars_text(out, vars);
            if let Some(filter) = filter {
                out.push_str(" where ");
                write_cond(out, filter, depth + 1);
            }
            out.push_str(": ");
            write_tight(out, body, depth + 1);
        }
    }
}

/// Writes a negation's or quantifier's operand, parenthesised unless it binds tightly.
fn write_tight(out: &mut String, cond: &Cond, depth: usize) {
    if matches!(cond, Cond::And(..) | Cond::Or(..) | Cond::Equal { .. } | Cond::Compare { .. }) {
        out.push('(');
        write_cond(out, cond, depth);
        out.push(')');
    } else {
        write_cond(out, cond, depth);
    }
}

/// The conjuncts of a condition, nested `and`s flattened and `true` dropped.
pub fn conjuncts(cond: &Cond) -> Vec<&Cond> {
    let mut out = Vec::new();
    let mut stack = vec![cond];
    while let Some(next) = stack.pop() {
        match next {
            Cond::And(items, _) => stack.extend(items.iter().rev()),
            Cond::True(_) => {}
            other => out.push(other),
        }
    }
    out
}
