//! The steering-angle expansion: φ(t) = φ0 + ε sin t (Proposition 1, to any order).

use crate::series::{angle_input_series, canonical, tidy, time_integral, ExpansionCoeff, Series, SeriesOver};
use twistcar_algebra::join;
use twistcar_algebra::{AlgebraError, EpsSeries, FactoredFraction, PoissonSeries, Polynomial, Rational, Ring};
use twistcar_model::{ReducedEquations, ShapeFunction, PHIDDOT, PHIDOT};

/// The nominal angle of the (v, u) reduction's shape: 0 or π (the paper's two configurations,
/// the two where that reduction stays rational).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Configuration {
    /// φ0 = 0, σ = 1.
    Zero,
    /// φ0 = π, σ = −1.
    Pi,
}

impl Configuration {
    /// σ = cos φ0.
    pub fn sigma(self) -> i64 {
        match self {
            Self::Zero => 1,
            Self::Pi => -1,
        }
    }
    /// The nominal steering angle φ0 (rad): 0 or π.
    pub fn phi0(self) -> f64 {
        match self {
            Self::Zero => 0.0,
            Self::Pi => std::f64::consts::PI,
        }
    }
    /// "0" or "pi".
    pub fn phi0_name(self) -> &'static str {
        match self {
            Self::Zero => "0",
            Self::Pi => "pi",
        }
    }
}

/// Name of the initial speed parameter.
pub const V0: &str = "v0";

/// The expansion of every quantity, each through ε^order.
#[derive(Clone, Debug)]
pub struct AngleExpansion {
    /// φ0 = 0 or π.
    pub configuration: Configuration,
    /// Highest order ε^order kept.
    pub order: usize,
    /// φ − φ0 = ε sin t.
    pub phi: Series,
    /// The reduced speed v of (8).
    pub v: Series,
    /// The reduced variable u of (8).
    pub u: Series,
    /// Body angle θ, θ(0) = 0.
    pub theta: Series,
    /// Body-frame forward speed of **p**.
    pub vx: Series,
    /// Body-frame lateral speed of **p**.
    pub vy: Series,
    /// The torque the prescribed angle needs.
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
    expand_angle_from(reduced, configuration, order, None, progress)
}

/// [`expand_angle`] with v(0) = `v0` where given (an exact constant: at a parameter point every
/// coefficient is then one rational number), else the symbol v0.
pub fn expand_angle_from(
    reduced: &ReducedEquations,
    configuration: Configuration,
    order: usize,
    v0: Option<&Rational>,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<AngleExpansion, AlgebraError> {
    // GCD-free arithmetic over the factor base, one canonicalization at the end.
    let w = expand_angle_speed_in::<FactoredFraction>(reduced, configuration, order, v0, progress)?;
    // The seven conversions are independent: two threads, τ (the largest) with φ, v, u.
    let [phi, v, u, theta, vx, vy, tau] = &w;
    let ((theta, vx, vy), (phi, v, u, tau)) = join(
        || (canonical(theta), canonical(vx), canonical(vy)),
        || (canonical(phi), canonical(v), canonical(u), canonical(tau)),
    );
    Ok(AngleExpansion { configuration, order, phi, v, u, theta, vx, vy, tau })
}

/// The expansion over a working coefficient field: [φ − φ0, v, u, θ, v_x, v_y, τ].
pub fn expand_angle_in<C: ExpansionCoeff>(
    reduced: &ReducedEquations,
    configuration: Configuration,
    order: usize,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<[SeriesOver<C>; 7], AlgebraError> {
    expand_angle_speed_in(reduced, configuration, order, None, progress)
}

/// [`expand_angle_in`] from v(0) = `v0` where given, else the symbol v0.
fn expand_angle_speed_in<C: ExpansionCoeff>(
    reduced: &ReducedEquations,
    configuration: Configuration,
    order: usize,
    v0: Option<&Rational>,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<[SeriesOver<C>; 7], AlgebraError> {
    type TimeSeries<C> = PoissonSeries<C>;
    type Series<C> = SeriesOver<C>;
    let n = order;
    let x: Series<C> = EpsSeries::new(vec![TimeSeries::zero(), TimeSeries::sin(1)], n);
    // Every function of (φ, φ̇, φ̈) goes through a scalar Taylor series in φ − φ0.
    let series = |f: &ShapeFunction| angle_input_series::<C>(f, configuration.into(), n);
    let div = |a: &ShapeFunction, b: &ShapeFunction| a.div(b).map_err(|_| AlgebraError::DivisionByZero);
    let phidot = ShapeFunction::var(PHIDOT);
    let phiddot = ShapeFunction::var(PHIDDOT);
    // u = φ̇ / h_u; u̇ = φ̈/h_u − φ̇² h_u'/h_u².
    let u_f = div(&phidot, &reduced.h_u)?;
    let h2 = reduced.h_u.mul(&reduced.h_u);
    let udot_f = div(&phiddot, &reduced.h_u)?.sub(&div(&phidot.mul(&phidot).mul(&reduced.h_u.d_dphi()), &h2)?);
    // G is the largest function of the model: its series on one core, u and F on the other.
    let (big_g, u_and_f) =
        join(|| series(&reduced.big_g), || -> Result<_, AlgebraError> { Ok((series(&u_f)?, series(&reduced.big_f)?)) });
    let (u, big_f, big_g) = u_f_pair((u_and_f, big_g))?;
    progress(0, n);
    // v̇ = F v + G, order by order from v_0 = v0.
    let v0 = TimeSeries::constant(match v0 {
        Some(q) => C::from_rational(q),
        None => C::from_polynomial(Polynomial::var(V0)),
    });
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
    // a(φ) v + b(φ) u with b u as one function of (φ, φ̇).
    let comb = |a: &ShapeFunction, b: &ShapeFunction| -> Result<Series<C>, AlgebraError> {
        Ok(series(a)?.mul(&v).add(&series(&b.mul(&u_f))?))
    };
    // τ from (10): τ = (u̇ − g_u u² − g_uv u v − g_v v²)/g_τ = A + B v + C v².
    let g = &reduced.g_tau;
    let a_f = div(&udot_f.sub(&reduced.g_u.mul(&u_f).mul(&u_f)), g)?;
    let b_f = div(&reduced.g_uv.mul(&u_f), g)?.neg();
    let c_f = div(&reduced.g_v, g)?.neg();
    // Horner: A + (B + C v) v, two products with v instead of three.
    let tau_of = || -> Result<Series<C>, AlgebraError> {
        Ok(series(&a_f)?.add(&series(&b_f)?.add(&series(&c_f)?.mul(&v)).mul(&v)))
    };
    // Given v, the four products are independent: two threads (the machine has two cores).
    let (tau, first) = join(
        || tau_of().map(|t| tidy(&t)),
        || -> Result<_, AlgebraError> {
            let theta = time_integral(&comb(&reduced.w_v[2], &reduced.w_u[2])?);
            Ok((
                tidy(&theta),
                tidy(&comb(&reduced.w_v[0], &reduced.w_u[0])?),
                tidy(&comb(&reduced.w_v[1], &reduced.w_u[1])?),
            ))
        },
    );
    let ((theta, vx, vy), tau) = (first?, tau?);
    Ok([x, v, u, theta, vx, vy, tau])
}

/// Unpacks the results of the concurrent F/G evaluation.
#[allow(clippy::type_complexity)]
fn u_f_pair<T>(r: (Result<(T, T), AlgebraError>, Result<T, AlgebraError>)) -> Result<(T, T, T), AlgebraError> {
    let ((u, f), g) = (r.0?, r.1?);
    Ok((u, f, g))
}
