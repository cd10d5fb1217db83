//! Table 2 and the steady torque expansion to order 3, snapshot-tested (text and LaTeX), and
//! the averaged slow dynamics derived from them.

use twistcar_algebra::{rational, rational_function_latex};
use twistcar_perturb::{
    expand_torque, series_latex, series_text, slow_dynamics, table2, vbar_polynomial_text, Configuration,
    TorqueExpansion, TorqueMode,
};

fn steady(order: usize) -> TorqueExpansion {
    let reduced = twistcar_model::reduce(&twistcar_shipped::twistcar()).unwrap();
    expand_torque(&reduced, Configuration::Zero, TorqueMode::Steady, order, &mut |_, _| {}).unwrap()
}

#[test]
fn table2_text() {
    let rows: String = table2(&steady(2)).unwrap().iter().map(|(n, v)| format!("{n} = {v}\n")).collect();
    insta::assert_snapshot!(rows);
}

#[test]
fn table2_latex() {
    let rows: String = table2(&steady(2))
        .unwrap()
        .iter()
        .map(|(n, v)| format!("{n} &= {} \\\\\n", rational_function_latex(v)))
        .collect();
    insta::assert_snapshot!(format!("\\begin{{align*}}\n{rows}\\end{{align*}}\n"));
}

#[test]
fn steady_order3_text() {
    let e = steady(3);
    insta::assert_snapshot!(e.quantities().into_iter().map(|(n, s)| series_text(n, s)).collect::<String>());
}

#[test]
fn steady_order3_latex() {
    let e = steady(3);
    let rows: String =
        e.quantities().into_iter().map(|(n, s)| series_latex(n, s, &|c| rational_function_latex(c))).collect();
    insta::assert_snapshot!(format!("\\begin{{align*}}\n{rows}\\end{{align*}}\n"));
}

#[test]
fn slow_dynamics_and_long_time_laws() {
    let s = slow_dynamics(&steady(4)).unwrap();
    // v̄ = v0 + ε² a_v t + ε⁴ (a_v a_v'/2 t² + a_v⁽⁴⁾ t): the expansion's t² term must agree.
    assert_eq!(s.t2_consistent, Some(true));
    assert_eq!(s.growth_exponent, rational(1, 5));
    assert_eq!(s.decay_exponent(&s.phi_amplitude), rational(-2, 5));
    assert_eq!(s.decay_exponent(&s.theta_amplitude), rational(-1, 5));
    insta::assert_snapshot!(format!(
        "a_v = {}\nP = 1/a_v = {}\nQ = {}\nvbar^5 ~ ({}) eps^2 t\nphi amplitude ~ eps ({}) vbar^({})\ntheta amplitude ~ eps ({}) vbar^({})\n",
        s.a_v,
        vbar_polynomial_text(&s.inverse_rate),
        vbar_polynomial_text(&s.implicit),
        s.growth_factor,
        s.phi_amplitude.coefficient,
        s.phi_amplitude.exponent,
        s.theta_amplitude.coefficient,
        s.theta_amplitude.exponent
    ));
}
