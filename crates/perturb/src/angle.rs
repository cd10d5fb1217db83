//! The steering-angle expansion: φ(t) = φ0 + ε sin t (Proposition 1, to any order).

use crate::series::{canonical, eval_shape, tidy, time_derivative, time_integral, ExpansionCoeff, Series, SeriesOver};
use std::collections::HashMap;
use twistcar_algebra::{AlgebraError, EpsSeries, FactoredFraction, PoissonSeries, Polynomial, Ring};
use twistcar_model::{ReducedEquations, COS, PHIDDOT, PHIDOT, SIN, TAU, U, V};

/// The nominal steering angle.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Configuration {
    /// φ0 = 0, σ = 1.
    Twistcar,
    /// φ0 = π, σ = −1.
    RollerRacer,
}

impl Configuration {
    /// σ = cos φ0.
    pub fn sigma(self) -> i64 {
        match self {
            Self::Twistcar => 1,
            Self::RollerRacer => -1,
        }
    }
    /// "0" or "pi".
    pub fn phi0_name(self) -> &'static str {
        match self {
            Self::Twistcar => "0",
            Self::RollerRacer => "pi",
        }
    }
}

/// Name of the initial speed parameter.
pub const V0: &str = "v0";

/// The expansion of every quantity, each through ε^order.
#[derive(Clone, Debug)]
pub struct AngleExpansion {
    pub configuration: Configuration,
    pub order: usize,
    /// φ − φ0 = ε sin t.
    pub phi: Series,
    pub v: Series,
    pub u: Series,
    pub theta: Series,
    pub vx: Series,
    pub vy: Series,
    pub tau: Series,
}

impl AngleExpansion {
    /// (name, series) in the order of the JSON contract.
    pub fn quantities(&self) -> Vec<(&'static str, &Series)> {
        vec![
            ("v", &self.v),
            ("u", &self.u),
            ("theta", &self.theta),
            ("vx", &self.vx),
            ("vy", &self.vy),
            ("tau", &self.tau),
            ("phi", &self.phi),
        ]
    }
}

/// Expands the solution of the reduced equations under φ = φ0 + ε sin t through ε^order, with
/// v(0) = v0, θ(0) = 0. `progress(k, order)` is called after each order of v.
pub fn expand_angle(
    reduced: &ReducedEquations,
    configuration: Configuration,
    order: usize,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<AngleExpansion, AlgebraError> {
    // GCD-free arithmetic over the factor base, one canonicalization at the end.
    let w = expand_angle_in::<FactoredFraction>(reduced, configuration, order, progress)?;
    let c = |s: &SeriesOver<FactoredFraction>| canonical(s);
    Ok(AngleExpansion {
        configuration,
        order,
        phi: c(&w[0]),
        v: c(&w[1]),
        u: c(&w[2]),
        theta: c(&w[3]),
        vx: c(&w[4]),
        vy: c(&w[5]),
        tau: c(&w[6]),
    })
}

/// The expansion over a working coefficient field: [φ − φ0, v, u, θ, v_x, v_y, τ].
pub fn expand_angle_in<C: ExpansionCoeff>(
    reduced: &ReducedEquations,
    configuration: Configuration,
    order: usize,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<[SeriesOver<C>; 7], AlgebraError> {
    type TimeSeries<C> = PoissonSeries<C>;
    type Series<C> = SeriesOver<C>;
    let n = order;
    let sigma = twistcar_algebra::rational(configuration.sigma(), 1);
    // x = φ − φ0 = ε sin t; cos φ = σ cos x, sin φ = σ sin x.
    let x: Series<C> = EpsSeries::new(vec![TimeSeries::zero(), TimeSeries::sin(1)], n);
    let cos_phi = x.cos()?.scale(&sigma);
    let sin_phi = x.sin()?.scale(&sigma);
    let phidot = time_derivative(&x);
    let phiddot = time_derivative(&phidot);
    let mut values: HashMap<&str, Series<C>> = HashMap::new();
    values.insert(COS, cos_phi);
    values.insert(SIN, sin_phi);
    values.insert(PHIDOT, phidot.clone());
    values.insert(PHIDDOT, phiddot);
    let eval = |f: &twistcar_model::ShapeFunction, values: &HashMap<&str, Series<C>>| eval_shape(f, values, n);

    // u = φ̇ / h_u(φ); v̇ = F v + G, order by order from v_0 = v0.
    let u = tidy(&phidot.mul(&eval(&reduced.h_u, &values)?.inverse().ok_or(AlgebraError::DivisionByZero)?));
    let big_f = eval(&reduced.big_f, &values)?;
    let big_g = eval(&reduced.big_g, &values)?;
    let v0 = TimeSeries::constant(C::from_polynomial(Polynomial::var(V0)));
    let mut v_coeffs: Vec<TimeSeries<C>> = vec![v0];
    for k in 1..=n {
        let mut rate = big_g.coeff(k);
        for i in 1..=k {
            let fi = big_f.coeff(i);
            if !fi.is_zero() && !v_coeffs[k - i].is_zero() {
                rate = rate.add(&fi.mul(&v_coeffs[k - i]));
            }
        }
        v_coeffs.push(rate.integrate().map(ExpansionCoeff::tidy));
        progress(k, n);
    }
    let v = EpsSeries::new(v_coeffs, n);
    values.insert(V, v.clone());
    values.insert(U, u.clone());

    let comb =
        |a: &twistcar_model::ShapeFunction, b: &twistcar_model::ShapeFunction| -> Result<Series<C>, AlgebraError> {
            Ok(eval(a, &values)?.mul(&v).add(&eval(b, &values)?.mul(&u)))
        };
    let theta = time_integral(&comb(&reduced.w_v[2], &reduced.w_u[2])?);
    let vx = comb(&reduced.w_v[0], &reduced.w_u[0])?;
    let vy = comb(&reduced.w_v[1], &reduced.w_u[1])?;
    // τ from (10): u̇ = g_v v² + g_u u² + g_uv u v + g_τ τ.
    let udot = time_derivative(&u);
    let rest = eval(&reduced.g_v, &values)?
        .mul(&v.mul(&v))
        .add(&eval(&reduced.g_u, &values)?.mul(&u.mul(&u)))
        .add(&eval(&reduced.g_uv, &values)?.mul(&u.mul(&v)));
    let g_tau = eval(&reduced.g_tau, &values)?;
    let tau = udot.sub(&rest).mul(&g_tau.inverse().ok_or(AlgebraError::DivisionByZero)?);
    let _ = TAU;
    Ok([x, v, u, tidy(&theta), tidy(&vx), tidy(&vy), tidy(&tau)])
}
