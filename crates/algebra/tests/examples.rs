//! The examples the algebra must handle, and hand-checkable identities.

use std::collections::HashMap;
use twistcar_algebra::*;

fn rf(s: &str) -> RationalFunction {
    s.parse().unwrap_or_else(|e| panic!("{s}: {e}"))
}

#[test]
fn simplify_examples_from_the_issue() {
    assert_eq!(rf("(alpha^2-beta^2)/(alpha-beta)").to_string(), "alpha + beta");
    let r = rf("1/(1-alpha) - 1/(1-alpha)^2");
    assert_eq!(r.to_string(), "-alpha/(1 - alpha)^2");
    assert_eq!(
        rf("alpha*beta*(alpha+beta)/(2*(1-alpha)^3)").to_string(),
        "alpha*beta*(alpha + beta)/(2*(1 - alpha)^3)"
    );
}

#[test]
fn printing_round_trips_through_the_parser() {
    for s in [
        "alpha*beta*(alpha+beta)/(2*(1-alpha)^3)",
        "(3*a^2*b - 7/5*b^3 + 1)/(a^2*b + 2*a - 1)",
        "-x/(4*y^2*(x+y)^3*(1+y^2))",
        "(a-b)^2*(a+b)",
        "0.25*v0^2 - 3e-2",
    ] {
        let r = rf(s);
        assert_eq!(rf(&r.to_string()), r, "{s} printed as {r}");
    }
}

#[test]
fn lowest_terms_and_sign_normalization() {
    let a = rf("(x^2 - 1)/(2 - 2*x)");
    assert_eq!(a, rf("-(x+1)/2"));
    assert!(a.denom().as_constant().is_some());
    let b = rf("(x*y + y^2)/(x^2*y - y^3)");
    assert_eq!(b.to_string(), "1/(x - y)");
    // Denominators are primitive with a positive leading coefficient.
    let c = rf("1/(-3*x + 6)");
    assert_eq!(c.denom().to_string(), "x - 2");
}

#[test]
fn gcd_of_multivariate_polynomials() {
    let p = |s: &str| rf(s).numer().clone();
    let g = gcd(&p("(a+b)^3*(a-2*c)*(b^2+c)"), &p("(a+b)*(a-2*c)^2*(c-1)"));
    assert_eq!(g, p("(a+b)*(a-2*c)"));
    assert_eq!(gcd(&p("x^2+1"), &p("y^2+1")), Polynomial::one());
    assert_eq!(gcd(&p("6*x*y"), &p("4*x^2")), p("x"));
}

#[test]
fn square_free_factorization() {
    let p = rf("(x-1)^3*(x+y)^2*(y^2+1)*7").numer().clone();
    let (c, f) = square_free(&p);
    let mut prod = Polynomial::constant(c);
    for (q, e) in &f {
        prod = &prod * &q.pow(*e);
    }
    assert_eq!(prod, p);
    let exps: Vec<u32> = f.iter().map(|(_, e)| *e).collect();
    assert!(exps.contains(&3) && exps.contains(&2));
}

#[test]
fn parse_errors_have_positions() {
    let err = |s: &str| s.parse::<RationalFunction>().unwrap_err();
    let e = err("(alpha + beta");
    assert!(e.message.contains("unbalanced") && e.position == 14, "{e}");
    let e = err("alpha + beta)");
    assert!(e.message.contains("unbalanced") && e.position == 13, "{e}");
    let e = err("sin(alpha)");
    assert!(e.message.contains("unknown function 'sin'") && e.position == 1, "{e}");
    let e = err("1/(alpha - alpha)");
    assert!(e.message.contains("division by zero") && e.position == 3, "{e}");
    let e = err("alpha ** 2");
    assert!(e.position == 8, "{e}");
    assert!(err("").message.contains("empty"));
    assert!(err("x^y").message.contains("integer"));
    assert!(err("3 $ 4").message.contains("'$'"));
}

#[test]
fn evaluation_names_the_vanishing_factor() {
    let r = rf("alpha*beta/(2*(1-alpha)^3*(beta+1))");
    let at =
        |a: i64, b: i64| HashMap::from([("alpha".to_string(), rational(a, 1)), ("beta".to_string(), rational(b, 1))]);
    match r.eval_rational(&at(1, 2)) {
        Err(AlgebraError::VanishingDenominator { factor }) => assert_eq!(factor, "1 - alpha"),
        other => panic!("{other:?}"),
    }
    assert_eq!(r.eval_rational(&at(2, 1)).unwrap(), rational(-1, 2));
    assert!(matches!(r.eval_rational(&HashMap::new()), Err(AlgebraError::MissingValue { .. })));
}

#[test]
fn latex_output() {
    assert_eq!(
        rational_function_latex(&rf("alpha*beta*(alpha+beta)/(2*(1-alpha)^3)")),
        "\\frac{\\alpha \\beta \\left(\\alpha + \\beta\\right)}{2 \\left(1 - \\alpha\\right)^{3}}"
    );
    assert_eq!(rational_function_latex(&rf("v0^2/2 + 1")), "\\frac{1}{2} v_{0}^{2} + 1");
}

#[test]
fn derivative_and_substitution() {
    let r = rf("x^2/(1+x)");
    assert_eq!(r.derivative("x"), rf("(x^2 + 2*x)/(1+x)^2"));
    assert_eq!(r.substitute("x", &rf("1/y")).unwrap(), rf("1/(y*(y+1))"));
    assert!(rf("1/(x-1)").substitute("x", &rf("1")).is_err());
}

#[test]
fn poisson_series_basics() {
    type P = PoissonSeries<Rational>;
    let s = P::sin(1);
    let c = P::cos(1);
    // sin t cos t = sin(2t)/2
    assert_eq!(s.mul(&c), P::sin(2).scale(&rational(1, 2)));
    // ∫₀ᵗ cos = sin; ∫₀ᵗ sin = 1 − cos; ∫₀ᵗ s cos s = t sin t + cos t − 1.
    assert_eq!(c.integrate(), s);
    assert_eq!(s.integrate(), P::one().sub(&c));
    let tc = P::t_power(1).mul(&c).integrate();
    assert_eq!(tc, P::t_power(1).mul(&s).add(&c).sub(&P::one()));
    assert_eq!(tc.to_string(), "-1 + cos(t) + t*sin(t)");
    let x = 0.7f64;
    assert!((tc.eval_f64(x) - (x * x.sin() + x.cos() - 1.0)).abs() < 1e-15);
}

#[test]
fn eps_series_basics() {
    type E = EpsSeries<Rational>;
    let x = E::eps(8);
    let one_plus = E::one().add(&x);
    assert_eq!(one_plus.inverse().unwrap(), x.inv_one_plus().unwrap());
    assert_eq!(one_plus.mul(&one_plus.inverse().unwrap()), E::one().truncate(8));
    let e = x.exp().unwrap();
    assert_eq!(e.coeff(3), rational(1, 6));
    assert_eq!(e.derivative(), e.truncate(7));
    assert!(E::one().sin().is_err());
}
