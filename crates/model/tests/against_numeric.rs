//! Every derived function of Table 1 against the numeric crate's 6×6 solve at random states:
//! the symbolic reduction and the f64 mechanics share no code.

use std::collections::HashMap;
use twistcar_algebra::{rational_to_f64, Rational};
use twistcar_model::{reduce, ShapeFunction, COS, PHIDDOT, PHIDOT, SIN};
use twistcar_paper_vehicle::BodyModel;

struct Rng(u64);
impl Rng {
    fn next(&mut self, a: f64, b: f64) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        a + (b - a) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
    }
}

/// Exact evaluation at the f64 inputs (cos φ, sin φ as rounded), so that only the numeric
/// solve carries rounding error.
fn eval(f: &ShapeFunction, alpha: f64, beta: f64, phi: f64, extra: &[(&str, f64)]) -> f64 {
    let q = |x: f64| Rational::from_float(x).expect("finite");
    let mut p: HashMap<String, Rational> = [("alpha", alpha), ("beta", beta), (COS, phi.cos()), (SIN, phi.sin())]
        .iter()
        .map(|(k, v)| (k.to_string(), q(*v)))
        .collect();
    for (k, v) in extra {
        p.insert(k.to_string(), q(*v));
    }
    // cos² + sin² of the rounded values is 1 only to rounding: evaluate the canonical form.
    rational_to_f64(&f.rf().eval_rational(&p).unwrap())
}

#[test]
fn determinant_and_permissible_directions() {
    let r = reduce(&twistcar_shipped::twistcar()).unwrap();
    assert_eq!(r.determinant.to_string(), "alpha^2*beta^2");
    assert!(r.v_squared_after_elimination.is_zero(), "the v^2 terms must cancel in (12)");
    let mut rng = Rng(99);
    for _ in 0..100 {
        let (a, b, phi) = (rng.next(0.05, 0.95), rng.next(0.05, 0.95), rng.next(-3.1, 3.1));
        let num = BodyModel { alpha: a, beta: b };
        let [wv, _, wu, _] = num.permissible(phi);
        for i in 0..4 {
            assert!((eval(&r.w_v[i], a, b, phi, &[]) - wv[i]).abs() < 1e-12, "w_v[{i}]");
            assert!((eval(&r.w_u[i], a, b, phi, &[]) - wu[i]).abs() < 1e-12, "w_u[{i}]");
        }
    }
}

#[test]
fn reduced_equations_match_the_numeric_solve_at_random_states() {
    let r = reduce(&twistcar_shipped::twistcar()).unwrap();
    let mut rng = Rng(7);
    for _ in 0..200 {
        let (a, b) = (rng.next(0.05, 0.95), rng.next(0.05, 0.95));
        let (phi, v, u, tau) = (rng.next(-3.1, 3.1), rng.next(-2.0, 2.0), rng.next(-2.0, 2.0), rng.next(-2.0, 2.0));
        let num = BodyModel { alpha: a, beta: b };
        let rates = num.reduced_torque(v, u, phi, tau).unwrap();
        let e = |f: &ShapeFunction| eval(f, a, b, phi, &[]);
        let vdot = e(&r.f_v) * v * v + e(&r.f_u) * u * u + e(&r.f_uv) * u * v + e(&r.f_tau) * tau;
        let udot = e(&r.g_v) * v * v + e(&r.g_u) * u * u + e(&r.g_uv) * u * v + e(&r.g_tau) * tau;
        // The numeric 6×6 solve loses accuracy like its determinant α²β²; the symbolic side is exact.
        let cond = 1.0 / (a * a * b * b);
        let scale = (1.0 + rates.vdot.abs() + rates.udot.abs()) * 1e-13 * cond;
        assert!((vdot - rates.vdot).abs() < scale, "vdot {vdot} vs {}", rates.vdot);
        assert!((udot - rates.udot).abs() < scale, "udot {udot} vs {}", rates.udot);
        assert!((e(&r.h_u) * u - rates.phidot).abs() < 1e-12 * (1.0 + rates.phidot.abs()));
        // Angle input: v̇ = F v + G against the swapped-column solve.
        let (phidot, phiddot) = (rng.next(-2.0, 2.0), rng.next(-2.0, 2.0));
        let (_, ang) = num.reduced_angle(v, phi, phidot, phiddot).unwrap();
        let x = [(PHIDOT, phidot), (PHIDDOT, phiddot)];
        let rhs = eval(&r.big_f, a, b, phi, &x) * v + eval(&r.big_g, a, b, phi, &x);
        assert!((rhs - ang.vdot).abs() < 1e-13 * cond * (1.0 + ang.vdot.abs()), "F v + G = {rhs} vs {}", ang.vdot);
    }
}
