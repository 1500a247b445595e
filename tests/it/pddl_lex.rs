//! Integration tests: PDDL lexing, against what Fast Downward's translator and VAL read.
//!
//! Each corner of docs/reference/pddl.md "Lexical" has a case here: `?` glued to a word,
//! comments anywhere (at the end of the file without a newline too), case, `-` and `?` inside
//! names, a glued type separator, numbers and CR/CRLF line breaks; a property test checks that the
//! words come out the same whatever blanks and comments separate them.

use irs::diag::render::plain;
use irs::pddl::sexp::{self, Sexp};
use irs::source::SourceFile;
use proptest::prelude::*;

use crate::common::{lower_pddl, Built};

/// The tree as nested text: atoms as they are, lists in brackets, so tests compare shapes.
fn shape(items: &[Sexp]) -> String {
    items
        .iter()
        .map(|item| match item {
            Sexp::Atom(text, _) => text.clone(),
            Sexp::List(items, _) => format!("[{}]", shape(items)),
        })
        .collect::<Vec<_>>()
        .join(" ")
}

/// The tree's shape and the codes of the reader's diagnostics.
fn lex(text: &str) -> (String, Vec<&'static str>) {
    let file = SourceFile::new("t.pddl", text);
    let mut diags = Vec::new();
    let tree = sexp::read(&file, &mut diags).unwrap();
    (shape(&tree), diags.iter().map(|d| d.code.code).collect())
}

#[test]
fn a_question_mark_starts_a_variable_even_inside_a_word() {
    assert_eq!(lex("(aircraft?a)"), ("[aircraft ?a]".to_string(), vec![]));
    assert_eq!(lex("(at?a?b)"), ("[at ?a ?b]".to_string(), vec![]));
    assert_eq!(lex("(x?y)"), ("[x ?y]".to_string(), vec![]));
    // A `-` is a name character, in variables too (`?x-t` is one variable for both readers).
    assert_eq!(lex("(?x-t a-b -)"), ("[?x-t a-b -]".to_string(), vec![]));
}

#[test]
fn comments_end_at_any_line_break_and_at_the_end_of_the_file() {
    assert_eq!(lex("(a ; c ) d\n b)").0, "[a b]");
    assert_eq!(lex("(a ; c\r b)").0, "[a b]");
    assert_eq!(lex("(a ; c\r\n b)").0, "[a b]");
    assert_eq!(lex("(a;c\nb)").0, "[a b]");
    assert_eq!(lex("(a b) ; no newline at the end"), ("[a b]".to_string(), vec![]));
    assert_eq!(lex("(a\rb\r\nc\x0bd\x0ce\tf)").0, "[a b c d e f]");
}

#[test]
fn names_are_case_insensitive_and_numbers_are_words() {
    assert_eq!(lex("(:ACTION Move :Parameters (?X))").0, "[:action move :parameters [?x]]");
    assert_eq!(lex("(= (f a) -1) (increase (total-cost) 2.5)").0, "[= [f a] -1] [increase [total-cost] 2.5]");
}

#[test]
fn a_type_separator_glued_to_its_type_is_reported_and_read_as_val_reads_it() {
    let (tree, codes) = lex("(?x -t ?y -(either a b))");
    assert_eq!(tree, "[?x - t ?y - [either a b]]");
    assert_eq!(codes, ["E0501"]);
    let file = SourceFile::new("t.pddl", "(define (domain d) (:types a -object))");
    let parsed = irs::pddl::parse_domain(&file);
    assert_eq!(parsed.diags.len(), 1, "{}", plain(&parsed.diags));
    assert!(parsed.diags[0].help.as_deref().unwrap().contains("?x - t"));
}

/// The IPC airport domain writes `(aircraft?a)`; the predicate and the variable must resolve.
#[test]
fn a_glued_variable_reads_as_fast_downward_reads_it() {
    let domain = "(define (domain air) (:requirements :strips :typing) (:types airplane)
      (:predicates (aircraft ?a - airplane) (moved ?a - airplane))
      (:action go :parameters (?a - airplane) :precondition (aircraft?a) :effect (moved?a)))";
    let problem = "(define (problem p) (:domain air) (:objects A1 - airplane) (:init (aircraft a1))
      (:goal (moved A1)))";
    let (_, lowered) = lower_pddl(domain, problem);
    let instance = &lowered.problems[0].instances()[0];
    assert_eq!(instance.goal[0].atom.text(), "moved(a1)");
    let action = lowered.ir.actions.iter().find(|a| a.name.as_str() == "go").unwrap();
    assert_eq!(action.params.len(), 1);
}

/// A name as the property test writes it: letters, digits, `_` and `-` after a first letter,
/// in any case.
fn name() -> impl Strategy<Value = String> {
    "[a-zA-Z][a-zA-Z0-9_-]{0,6}"
}

/// What may separate two words: blanks, line breaks of every convention, a comment.
fn separator() -> impl Strategy<Value = String> {
    prop_oneof![
        Just(" ".to_string()),
        Just("\t".to_string()),
        Just("\n".to_string()),
        Just("\r\n".to_string()),
        Just("\r".to_string()),
        "[ a-z()?;-]{0,8}".prop_map(|comment| format!(" ;{comment}\n")),
        "[ a-z()?;-]{0,8}".prop_map(|comment| format!(";{comment}\r")),
    ]
}

fn config() -> ProptestConfig {
    let cases = std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(256);
    ProptestConfig { cases, failure_persistence: None, ..ProptestConfig::default() }
}

proptest! {
    #![proptest_config(config())]

    /// Words separated by any mix of blanks, line breaks and comments, or by nothing before a
    /// variable, read as the same lowercased words; a final comment needs no newline.
    #[test]
    fn words_read_the_same_whatever_separates_them(
        words in prop::collection::vec((name(), any::<bool>(), separator(), any::<bool>()), 1..12),
        tail in "[ a-z()?-]{0,8}",
    ) {
        let mut text = String::from("(");
        let mut expected = Vec::new();
        for (index, (word, variable, separator, glued)) in words.iter().enumerate() {
            if index > 0 {
                // A variable may be glued to the word before it; anything else needs a break.
                if !(*variable && *glued) {
                    text.push_str(separator);
                }
            }
            let word = if *variable { format!("?{word}") } else { word.clone() };
            text.push_str(&word);
            expected.push(word.to_lowercase());
        }
        text.push_str(&format!(") ;{tail}"));
        let file = SourceFile::new("prop.pddl", text.as_str());
        let mut diags = Vec::new();
        let tree = sexp::read(&file, &mut diags).unwrap();
        prop_assert!(diags.is_empty(), "{}\n{}", text, plain(&diags));
        prop_assert_eq!(shape(&tree), format!("[{}]", expected.join(" ")), "input: {:?}", text);
        for item in tree[0].list().unwrap() {
            let span = item.span();
            prop_assert_eq!(text[span.start..span.end].to_lowercase(), item.atom().unwrap());
        }
    }
}
