//! Diagnostic codes of the syntax stage (E00xx).

use crate::diag::{Code, Severity};

/// Every code this stage can report.
pub static ALL: &[&Code] = &[
    &SYNTAX_ERROR,
    &MISSING_HEADER,
    &TEXT_BEFORE_FIRST_ITEM,
    &UNTERMINATED_STRING,
    &INVALID_NUMBER,
    &UNSPACED_MINUS,
    &NESTING_TOO_DEEP,
    &FOREIGN_ITEM,
    &INVALID_CHARACTER,
];

pub static SYNTAX_ERROR: Code = Code {
    code: "E0001",
    name: "syntax-error",
    severity: Severity::Error,
    summary: "the text does not follow the grammar of the language",
    why: "the parser cannot tell what an item means; the item is skipped, so nothing in it is \
          checked or planned with, while the other items of the file still are",
    example: "domain kitchen\n\npredicate on(s: surface o: item)\n",
    fix: "domain kitchen\n\npredicate on(s: surface, o: item)\n",
};

pub static MISSING_HEADER: Code = Code {
    code: "E0002",
    name: "missing-header",
    severity: Severity::Error,
    summary:
        "the file does not start with its header (`domain NAME`, `problem NAME for DOMAIN` or `rules NAME for DOMAIN`)",
    why: "the header names the file's domain; without it nothing else in the file can be resolved",
    example: "type item\n",
    fix: "domain kitchen\n\ntype item\n",
};

pub static TEXT_BEFORE_FIRST_ITEM: Code = Code {
    code: "E0003",
    name: "text-before-first-item",
    severity: Severity::Error,
    summary: "text between the header and the first item that belongs to no item",
    why: "every line after the header must be part of an item, and an item starts with its keyword \
          at the start of a line; stray text is usually a misspelt item keyword",
    example: "domain kitchen\ntypo item\n",
    fix: "domain kitchen\ntype item\n",
};

pub static UNTERMINATED_STRING: Code = Code {
    code: "E0004",
    name: "unterminated-string",
    severity: Severity::Error,
    summary: "a string literal has no closing `\"` on its line",
    why: "strings cannot span lines, so the rest of the line cannot be read",
    example: "rules starter for serving\n\nrule r: use tray\n  when init on(a, b)\n  source hand dataset \"table 5.2\n",
    fix: "rules starter for serving\n\nrule r: use tray\n  when init on(a, b)\n  source hand dataset \"table 5.2\"\n",
};

pub static INVALID_NUMBER: Code = Code {
    code: "E0005",
    name: "invalid-number",
    severity: Severity::Error,
    summary: "a malformed numeric literal, such as `1.2.3` or `2x`",
    why: "a number is digits with at most one decimal point and an optional exponent; anything \
          glued to it makes its value ambiguous",
    example: "domain kitchen\n\naction wait()\n  cost 1.2.3\n",
    fix: "domain kitchen\n\naction wait()\n  cost 1.2\n",
};

pub static UNSPACED_MINUS: Code = Code {
    code: "E0006",
    name: "unspaced-minus",
    severity: Severity::Error,
    summary: "a minus sign written directly between two operands, as in `n-1`",
    why: "identifiers may contain hyphens (`rest-on`), so `n-k` would be one name; to keep names \
          and subtractions apart, a subtraction needs spaces around its `-`",
    example: "problem p for kitchen\n\nobject obj{i}: item for i in 0..n-1\n",
    fix: "problem p for kitchen\n\nobject obj{i}: item for i in 0..n - 1\n",
};

pub static NESTING_TOO_DEEP: Code = Code {
    code: "E0007",
    name: "nesting-too-deep",
    severity: Severity::Error,
    summary: "brackets, negations, quantifiers or operator chains are nested more than 100 levels deep",
    why: "the parser bounds nesting so that no input can exhaust its stack; no hand-written or \
          learned item comes close to the bound",
    example: "domain kitchen\n\naction a()\n  pre not not not ... (100 times) done()\n",
    fix: "domain kitchen\n\naction a()\n  pre not done()\n",
};

pub static FOREIGN_ITEM: Code = Code {
    code: "E0008",
    name: "foreign-item",
    severity: Severity::Error,
    summary: "an item of another language, such as a `rule` in a domain file",
    why: "each language has its own file kind: domains (`.irsd`) declare types, predicates, actions \
          and auxiliaries; problems (`.irsp`) objects, facts and the scene; rule files (`.irs`) rules",
    example: "domain kitchen\n\nrule r: use tray\n  when init on(a, b)\n",
    fix: "move the rule into a rule file, e.g. `kitchen.irs` starting with `rules starter for kitchen`",
};

pub static INVALID_CHARACTER: Code = Code {
    code: "E0009",
    name: "invalid-character",
    severity: Severity::Error,
    summary: "a character that cannot appear outside strings and comments",
    why: "the languages are written in ASCII: names use letters, digits, `_` and `-`, and only tab, \
          newline and carriage return count as white space; anything else is usually a typo or a \
          character pasted from a word processor",
    example: "domain kitchen\n\ntype café\n",
    fix: "domain kitchen\n\ntype cafe\n",
};
