//! The function language's grammar: precedence as Radiance has it, number
//! and comment forms, and the exact text of every syntax error; a
//! property test that no text makes the parser or compiler panic.

use super::*;
use proptest::prelude::*;

/// The value of a constant expression.
fn value(text: &str) -> f64 {
    let c = Program::new().compile(&[(text, "test")]).unwrap();
    let mut st = State::new(&c);
    c.eval(0, &mut st, &())
}

fn defs_error(text: &str) -> String {
    Program::new().load(text, "f.cal").unwrap_err().to_string()
}

#[test]
fn precedence_is_radiances() {
    assert_eq!(value("-2^2"), 4.0, "unary minus binds tighter than ^");
    assert_eq!(value("2^3^2"), 512.0, "^ is right associative");
    assert_eq!(value("1-2-3"), -4.0);
    assert_eq!(value("8/4/2"), 1.0);
    assert_eq!(value("2+3*4^2"), 50.0);
    assert_eq!(value("-(2+3)*2"), -10.0);
    assert_eq!(value("+4"), 4.0);
    assert_eq!(value("2^-1"), 0.5);
}

#[test]
fn numbers_as_atof_reads_them() {
    assert_eq!(value(".5"), 0.5);
    assert_eq!(value("1."), 1.0);
    assert_eq!(value("1e3"), 1000.0);
    assert_eq!(value("1.5E-2"), 0.015);
    assert_eq!(value("1.e2"), 100.0);
    let mut p = Program::new();
    p.load("x = 2e;", "f.cal").unwrap();
    let c = p.compile(&[("x", "t")]).unwrap();
    assert_eq!(
        c.eval(0, &mut State::new(&c), &()),
        2.0,
        "an exponent without digits is none"
    );
}

#[test]
fn comments_nest_and_names_take_dots_and_context_marks() {
    let mut p = Program::new();
    p.load(
        "{ a { nested } comment } a.b = 1; `c = 2; d`ctx = a.b + `c;",
        "f.cal",
    )
    .unwrap();
    let c = p.compile(&[("d`ctx", "t")]).unwrap();
    assert_eq!(c.eval(0, &mut State::new(&c), &()), 3.0);
}

#[test]
fn empty_statements_and_a_last_statement_without_semicolon() {
    let mut p = Program::new();
    p.load(";; a = 1;; b = a + 1", "f.cal").unwrap();
    assert!(p.defines("b"));
}

#[test]
fn syntax_errors_say_where_and_what() {
    assert_eq!(defs_error("a = 1\nb = 2;"), "f.cal:2:1: ';' expected");
    assert_eq!(defs_error("a = (1 + 2;"), "f.cal:1:11: ')' expected");
    assert_eq!(defs_error("a 1;"), "f.cal:1:3: '=' or ':' expected");
    assert_eq!(defs_error("a = --1;"), "f.cal:1:6: unexpected character");
    assert_eq!(defs_error("a = 1 # 2;"), "f.cal:1:7: unexpected character");
    assert_eq!(
        defs_error("a = 1;\n  { never closed"),
        "f.cal:2:3: '}' expected"
    );
    assert_eq!(defs_error("f(x,) = x;"), "f.cal:1:5: name expected");
    assert_eq!(defs_error("3 = x;"), "f.cal:1:1: definition expected");
    assert_eq!(
        defs_error("a = $1;"),
        "f.cal:1:5: $N channels are rcalc's; a renderer has none"
    );
}

#[test]
fn nesting_is_bounded_not_a_stack_overflow() {
    let deep = format!("a = {}1{};", "(".repeat(5000), ")".repeat(5000));
    assert_eq!(
        defs_error(&deep),
        format!("f.cal:1:{}: expression nested deeper than 256", 4 + 257)
    );
    let powers = format!("a = 2{};", "^2".repeat(5000));
    assert!(defs_error(&powers).ends_with("expression nested deeper than 256"));
}

/// Texts of the language's own tokens, put together at random.
fn token_soup() -> impl Strategy<Value = String> {
    let tok = prop::sample::select(vec![
        "a", "b", "f", "x", "(", ")", ",", ";", "=", ":", "+", "-", "*", "/", "^", "1", ".5",
        "2e3", "{", "}", "$1", "if", "select", "sqrt", "arg", "Dx", " ", "\n", "f(x)", "0",
    ]);
    prop::collection::vec(tok, 0..40).prop_map(|v| v.concat())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 4000, ..ProptestConfig::default() })]

    #[test]
    fn no_text_panics(text in token_soup(), root in token_soup()) {
        let mut p = Program::new();
        if p.load(&text, "soup.cal").is_ok() {
            if let Ok(c) = p.compile(&[(&root, "root")]) {
                let mut st = State::new(&c);
                let v = RayValues::new(&[1.0, 2.0]);
                let _ = c.eval(0, &mut st, &v);
            }
        }
    }

    #[test]
    fn no_bytes_panic(text in "\\PC{0,60}") {
        let _ = Program::new().load(&text, "any.cal");
        let _ = Program::new().compile(&[(&text, "any")]);
    }
}
