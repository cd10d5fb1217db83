//! The TC and RR steering-angle expansions to order 4, snapshot-tested (text and LaTeX).

use twistcar_algebra::rational_function_latex;
use twistcar_perturb::{expand_angle, series_latex, series_text, Configuration};

fn expansion(config: Configuration) -> twistcar_perturb::AngleExpansion {
    let reduced = twistcar_model::reduce(&twistcar_shipped::twistcar()).unwrap();
    expand_angle(&reduced, config, 4, &mut |_, _| {}).unwrap()
}

fn text(config: Configuration) -> String {
    expansion(config).quantities().into_iter().map(|(n, s)| series_text(n, s)).collect()
}

fn latex(config: Configuration) -> String {
    let e = expansion(config);
    let rows: String =
        e.quantities().into_iter().map(|(n, s)| series_latex(n, s, &|c| rational_function_latex(c))).collect();
    format!("\\begin{{align*}}\n{rows}\\end{{align*}}\n")
}

#[test]
fn twistcar_order4_text() {
    insta::assert_snapshot!(text(Configuration::Zero));
}

#[test]
fn roller_racer_order4_text() {
    insta::assert_snapshot!(text(Configuration::Pi));
}

#[test]
fn twistcar_order4_latex() {
    insta::assert_snapshot!(latex(Configuration::Zero));
}

#[test]
fn roller_racer_order4_latex() {
    insta::assert_snapshot!(latex(Configuration::Pi));
}
