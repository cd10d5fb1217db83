//! The checked-in modules are exactly what the generator produces (rust-analyzer's way of
//! guarding generated code), and their values agree with the engine's exact coefficients.

use std::collections::HashMap;
use std::path::Path;
use twistcar_algebra::{rational, rational_to_f64, Rational};
use twistcar_solutions::{angle_rr, angle_tc, torque_full_tc, torque_tc};

/// The shipped twistcar's reduction, which the checked-in modules expand.
fn twistcar() -> twistcar_model::ReducedEquations {
    twistcar_model::reduce(&twistcar_shipped::twistcar()).unwrap()
}

#[test]
fn checked_in_modules_match_the_generator() {
    let files = twistcar_codegen::solutions(&twistcar()).expect("generation");
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let drift = twistcar_codegen::check(&dir, &files);
    assert!(
        drift.is_empty(),
        "generated code drifted; run `{}`:\n{}",
        twistcar_codegen::SOLUTIONS_COMMAND,
        drift.join("\n")
    );
}

/// Pseudo-random rational points (fixed seed): 0 < alpha < 1, 0 < beta < 1, 0 < v0 < 5, plus
/// two outside the physical box.
fn points() -> Vec<[(i64, i64); 3]> {
    let mut state: u64 = 0x2026_1213;
    let mut next = |n: u64| {
        state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (state >> 33) % n
    };
    let mut out = Vec::new();
    for _ in 0..12 {
        let q = 7 + next(90) as i64;
        let a = (1 + next(q as u64 - 1) as i64, q);
        let q = 7 + next(90) as i64;
        let b = (1 + next(q as u64 - 1) as i64, q);
        let q = 2 + next(30) as i64;
        let v = (1 + next(5 * q as u64 - 1) as i64, q);
        out.push([a, b, v]);
    }
    out.push([(-3, 7), (9, 5), (-5, 2)]);
    out.push([(7, 9), (5, 11), (13, 4)]);
    out
}

fn compare(name: &str, source: twistcar_codegen::Source, generated: &dyn Fn(f64, f64, f64) -> Vec<f64>) {
    let module = source.module(&twistcar(), "test").unwrap();
    for p in points() {
        let q: Vec<Rational> = p.iter().map(|(a, b)| rational(*a, *b)).collect();
        let map: HashMap<String, Rational> =
            ["alpha", "beta", "v0"].iter().zip(&q).map(|(k, v)| (k.to_string(), v.clone())).collect();
        let f: Vec<f64> = q.iter().map(rational_to_f64).collect();
        let values = generated(f[0], f[1], f[2]);
        assert_eq!(values.len(), module.coefficients.len());
        for (c, got) in module.coefficients.iter().zip(&values) {
            let exact = c.value.eval_rational(&map).unwrap();
            let want = rational_to_f64(&exact);
            if exact == rational(0, 1) {
                assert!(got.abs() < 1e-15, "{name} {} at {p:?}: generated {got}, exact 0", c.name);
                continue;
            }
            let err = (got - want).abs() / want.abs();
            assert!(err < 1e-13, "{name} {} at {p:?}: generated {got}, exact {want}, relative error {err:e}", c.name);
        }
    }
}

#[test]
fn generated_coefficients_agree_with_the_exact_ones() {
    compare("angle_tc", twistcar_codegen::solutions_sources()[0], &|a, b, v| {
        angle_tc::coefficients(a, b, v).unwrap().values().to_vec()
    });
    compare("angle_rr", twistcar_codegen::solutions_sources()[1], &|a, b, v| {
        angle_rr::coefficients(a, b, v).unwrap().values().to_vec()
    });
    compare("torque_tc", twistcar_codegen::solutions_sources()[2], &|a, b, v| {
        torque_tc::coefficients(a, b, v).unwrap().values().to_vec()
    });
    compare("torque_full_tc", twistcar_codegen::solutions_sources()[3], &|a, b, v| {
        torque_full_tc::coefficients(a, b, v).unwrap().values().to_vec()
    });
}

#[test]
fn single_coefficient_functions_agree_with_the_shared_evaluation() {
    let c = angle_tc::coefficients(0.2, 0.5, 1.0).unwrap();
    let i = angle_tc::NAMES.iter().position(|n| *n == "vx_eps2_t1_cos0").unwrap();
    assert_eq!(angle_tc::vx_eps2_t1_cos0(0.2, 0.5, 1.0).unwrap(), c.values()[i]);
    // a = eps^2 alpha beta (alpha + beta) / (2 (1 - alpha)^2) for v_x (the paper's (20) at sigma = 1).
    assert!((c.values()[i] - 0.2 * 0.5 * 0.7 / (2.0 * 0.64)).abs() < 1e-15);
}

#[test]
fn domain_errors_name_the_factor_or_parameter() {
    let e = angle_tc::coefficients(1.0, 0.5, 1.0).unwrap_err();
    assert_eq!(e, angle_tc::DomainError::VanishingFactor { factor: "1 - alpha" });
    assert_eq!(e.to_string(), "the denominator factor 1 - alpha vanishes at this point");
    let e = torque_tc::coefficients(0.2, f64::NAN, 1.0).unwrap_err();
    assert!(matches!(e, torque_tc::DomainError::NotFinite { parameter: "beta", .. }));
    assert!(angle_tc::vx_eps2_t1_cos0(1.0, 0.5, 1.0).is_err());
}

#[test]
fn evaluators_sum_the_terms() {
    // phi - phi0 = eps sin t for the angle input; tau = eps sin t for the torque input.
    let c = angle_tc::coefficients(0.3, 0.4, 0.7).unwrap();
    assert!((c.phi(0.1, 1.3) - 0.1 * 1.3f64.sin()).abs() < 1e-16);
    let c = torque_tc::coefficients(0.3, 0.4, 0.7).unwrap();
    assert!((c.tau(0.1, 1.3) - 0.1 * 1.3f64.sin()).abs() < 1e-16);
    assert_eq!(angle_tc::ORDER, 8);
    assert_eq!(torque_tc::ORDER, 4);
    assert_eq!(torque_full_tc::ORDER, 3);
}

#[test]
fn full_torque_series_start_from_rest() {
    // Every order of the full series vanishes at t = 0 but v's eps^0 = v0; the transients decay.
    let c = torque_full_tc::coefficients(0.3, 0.4, 0.7).unwrap();
    for eps in [0.01, 0.1] {
        let at0 = [c.phi(eps, 0.0), c.u(eps, 0.0), c.theta(eps, 0.0)];
        // Exact cancellation in exact arithmetic; in f64 the terms (up to ~1e2 at eps = 0.1) leave
        // rounding. A wrong integration constant would leave O(eps).
        assert!(at0.iter().all(|x| x.abs() < 1e-12), "{at0:?}");
        assert!((c.v(eps, 0.0) - 0.7).abs() < 1e-12, "{}", c.v(eps, 0.0));
    }
    let mu = [torque_full_tc::mu1(0.3, 0.4, 0.7).unwrap(), torque_full_tc::mu2(0.3, 0.4, 0.7).unwrap()];
    assert!(mu.iter().all(|m| *m < 0.0), "twistcar torque linearization is stable: {mu:?}");
}
