//! End-to-end: `twistcar simplify`.

mod common;
use common::{ok as stdout, twistcar};

#[test]
fn the_issue_examples() {
    assert_eq!(stdout(&["simplify", "(alpha^2-beta^2)/(alpha-beta)"]), "alpha + beta\n");
    // A single fraction with a factored denominator.
    assert_eq!(stdout(&["simplify", "1/(1-alpha) - 1/(1-alpha)^2"]), "-alpha/(1 - alpha)^2\n");
}

#[test]
fn text_output_parses_back_to_the_same_value() {
    let first = stdout(&["simplify", "(3*a^2*b - 7/5*b^3 + 1)/(a^2*b + 2*a - 1) + 1/(a-b)^2"]);
    let again = stdout(&["simplify", first.trim()]);
    assert_eq!(first, again);
}

#[test]
fn latex_and_json_formats() {
    let tex = stdout(&["simplify", "alpha*beta*(alpha+beta)/(2*(1-alpha)^3)", "--format", "latex"]);
    assert_eq!(tex.trim(), "\\frac{\\alpha \\beta \\left(\\alpha + \\beta\\right)}{2 \\left(1 - \\alpha\\right)^{3}}");
    let json: serde_json::Value =
        serde_json::from_str(&stdout(&["simplify", "1/(1-alpha)^3", "--format", "json"])).unwrap();
    assert_eq!(json["result"], "1/(1 - alpha)^3");
    assert_eq!(json["denominator_factors"]["factors"][0]["power"], 3);
    assert_eq!(json["variables"][0], "alpha");
}

#[test]
fn exact_values_can_be_substituted() {
    assert_eq!(stdout(&["simplify", "alpha*beta/(1-alpha)", "--at", "alpha=1/5,beta=1/2"]), "1/8\n");
    assert_eq!(stdout(&["simplify", "alpha*beta/(1-alpha)", "--at", "alpha=1/5"]), "1/4*beta\n");
}

fn assert_one_line_error(args: &[&str], parts: &[&str]) {
    let out = twistcar(args);
    assert_eq!(out.status.code(), Some(2), "{args:?}");
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    for p in parts {
        assert!(err.contains(p), "'{err}' lacks '{p}'");
    }
}

#[test]
fn bad_input_is_a_positioned_one_line_error_not_a_panic() {
    assert_one_line_error(&["simplify", "1/(x-x)"], &["division by zero", "position 3"]);
    assert_one_line_error(&["simplify", "(a+b"], &["unbalanced", "position 5"]);
    assert_one_line_error(&["simplify", "a+b)"], &["unbalanced", "position 4"]);
    assert_one_line_error(&["simplify", "sin(a)"], &["unknown function 'sin'", "position 1"]);
    assert_one_line_error(&["simplify", "1/(1-alpha)", "--at", "alpha=1"], &["1 - alpha", "vanishes"]);
    assert_one_line_error(&["simplify", "a", "--at", "alpha"], &["--at", "NAME=VALUE"]);
}
