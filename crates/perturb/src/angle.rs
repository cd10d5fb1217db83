//! The steering-angle expansion: φ(t) = φ0 + ε sin t (Proposition 1, to any order).

use crate::gait_series::GaitSeries;
use crate::series::{
    angle_input_series, canonical, gait_series, join_for, tidy, tidy_terms, time_integral, ExpansionCoeff, Series,
    SeriesOver,
};
use twistcar_algebra::{
    AlgebraError, EpsSeries, FactoredFraction, FactoredNumber, NumberBase, PoissonSeries, Polynomial, Rational, Ring,
};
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
/// coefficient is then one rational number, computed in numbers over a base of denominator
/// integers), else the symbol v0.
pub fn expand_angle_from(
    reduced: &ReducedEquations,
    configuration: Configuration,
    order: usize,
    v0: Option<&Rational>,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<AngleExpansion, AlgebraError> {
    if v0.is_some() && parameter_free(reduced) {
        // Every coefficient a number: numbers over a base of denominator integers.
        let _base = NumberBase::enter();
        let w = expand_angle_speed_in::<FactoredNumber>(reduced, configuration, order, v0, progress)?;
        return Ok(in_canonical_form(configuration, order, &w));
    }
    // GCD-free arithmetic over the factor base, one canonicalization at the end.
    let w = expand_angle_speed_in::<FactoredFraction>(reduced, configuration, order, v0, progress)?;
    Ok(in_canonical_form(configuration, order, &w))
}

/// The seven series in canonical form (on two threads where the field allows: τ, the largest,
/// with φ, v, u).
fn in_canonical_form<C: ExpansionCoeff>(
    configuration: Configuration,
    order: usize,
    w: &[SeriesOver<C>; 7],
) -> AngleExpansion {
    let [phi, v, u, theta, vx, vy, tau] = w;
    let first = || (canonical(theta), canonical(vx), canonical(vy));
    let second = || (canonical(phi), canonical(v), canonical(u), canonical(tau));
    let ((theta, vx, vy), (phi, v, u, tau)) = join_for::<C, _, _>(first, second);
    AngleExpansion { configuration, order, phi, v, u, theta, vx, vy, tau }
}

/// Whether no function of the reduction names a parameter (the reduction at a parameter point).
fn parameter_free(reduced: &ReducedEquations) -> bool {
    let functions =
        reduced.table().into_iter().map(|(_, f)| f).chain([&reduced.determinant, &reduced.big_f, &reduced.big_g]);
    let functions = functions.chain(reduced.w_v.iter()).chain(reduced.w_u.iter());
    let mut names = functions.flat_map(|f| f.rf().variables());
    names.all(|v| !reduced.parameters.contains(&v))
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
pub fn expand_angle_speed_in<C: ExpansionCoeff>(
    reduced: &ReducedEquations,
    configuration: Configuration,
    order: usize,
    v0: Option<&Rational>,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<[SeriesOver<C>; 7], AlgebraError> {
    let inputs = angle_inputs::<C>(reduced, configuration, order)?;
    progress(0, order);
    let v0 = match v0 {
        Some(q) => C::from_rational(q),
        None => C::from_polynomial(Polynomial::var(V0)),
    };
    Ok(angle_from_inputs(&inputs, order, &v0, progress))
}

/// The reduction's functions as ε-series under the input: what the angle expansion multiplies
/// (those it multiplies by series kept as pieces, [`GaitSeries`]).
#[derive(Clone, Debug)]
pub(crate) struct AngleInputs<C> {
    /// u = φ̇ / h_u.
    u: SeriesOver<C>,
    /// F and G of v̇ = F v + G.
    big_f: GaitSeries<C>,
    big_g: SeriesOver<C>,
    /// (a, b u) for the rows a(φ) v + b(φ) u of v_x, v_y, θ̇ (w_v, w_u).
    rows: [(GaitSeries<C>, SeriesOver<C>); 3],
    /// (A, B, C) of τ = A + B v + C v².
    tau: (SeriesOver<C>, GaitSeries<C>, GaitSeries<C>),
}

impl<C: Ring> AngleInputs<C> {
    /// The same series with their coefficients replaced by `values`, in
    /// [`AngleInputs::coefficients`]' order (a missing value is zero).
    pub(crate) fn with_coefficients<D: Ring>(&self, values: Vec<D>) -> AngleInputs<D> {
        let mut next = values.into_iter();
        let mut m = |s: &SeriesOver<C>| -> SeriesOver<D> {
            let coefficients = s.coefficients().iter().map(|ts| {
                let mut out = PoissonSeries::zero();
                for (k, _) in ts.terms() {
                    out.add_term(*k, next.next().unwrap_or_else(D::zero));
                }
                out
            });
            EpsSeries::new(coefficients.collect(), s.order())
        };
        let (u, big_g) = (m(&self.u), m(&self.big_g));
        let [(_, b0), (_, b1), (_, b2)] = &self.rows;
        let (b0, b1, b2) = (m(b0), m(b1), m(b2));
        let tau_a = m(&self.tau.0);
        let big_f = self.big_f.with_scalars(&mut next);
        let [(a0, _), (a1, _), (a2, _)] = &self.rows;
        let (a0, a1, a2) = (a0.with_scalars(&mut next), a1.with_scalars(&mut next), a2.with_scalars(&mut next));
        let tau = (tau_a, self.tau.1.with_scalars(&mut next), self.tau.2.with_scalars(&mut next));
        AngleInputs { u, big_f, big_g, rows: [(a0, b0), (a1, b1), (a2, b2)], tau }
    }

    /// Every coefficient, in a fixed order (that of [`AngleInputs::with_coefficients`]): the
    /// series' coefficients term by term, then the pieces' scalars.
    pub(crate) fn coefficients(&self) -> Vec<&C> {
        let series: Vec<&SeriesOver<C>> =
            vec![&self.u, &self.big_g, &self.rows[0].1, &self.rows[1].1, &self.rows[2].1, &self.tau.0];
        let pieces: Vec<&GaitSeries<C>> =
            vec![&self.big_f, &self.rows[0].0, &self.rows[1].0, &self.rows[2].0, &self.tau.1, &self.tau.2];
        let terms = series.into_iter().flat_map(|s| s.coefficients().iter().flat_map(|ts| ts.terms().map(|(_, c)| c)));
        terms.chain(pieces.into_iter().flat_map(GaitSeries::scalars)).collect()
    }
}

/// The input series of the reduction's functions through ε^n.
pub(crate) fn angle_inputs<C: ExpansionCoeff>(
    reduced: &ReducedEquations,
    configuration: Configuration,
    n: usize,
) -> Result<AngleInputs<C>, AlgebraError> {
    // Every function of (φ, φ̇, φ̈) goes through a scalar Taylor series in φ − φ0.
    let sin = PoissonSeries::sin(1);
    let series = |f: &ShapeFunction| angle_input_series::<C>(f, configuration.into(), n);
    let pieces = |f: &ShapeFunction| gait_series::<C>(f, configuration.into(), n, &sin);
    let div = |a: &ShapeFunction, b: &ShapeFunction| a.div(b).map_err(|_| AlgebraError::DivisionByZero);
    let phidot = ShapeFunction::var(PHIDOT);
    let phiddot = ShapeFunction::var(PHIDDOT);
    // u = φ̇ / h_u; u̇ = φ̈/h_u − φ̇² h_u'/h_u².
    let u_f = div(&phidot, &reduced.h_u)?;
    let h2 = reduced.h_u.mul(&reduced.h_u);
    let udot_f = div(&phiddot, &reduced.h_u)?.sub(&div(&phidot.mul(&phidot).mul(&reduced.h_u.d_dphi()), &h2)?);
    // τ from (10): τ = (u̇ − g_u u² − g_uv u v − g_v v²)/g_τ = A + B v + C v².
    let g = &reduced.g_tau;
    let tau_a = div(&udot_f.sub(&reduced.g_u.mul(&u_f).mul(&u_f)), g)?;
    let tau_b = div(&reduced.g_uv.mul(&u_f), g)?.neg();
    let tau_c = div(&reduced.g_v, g)?.neg();
    let row_f = |i: usize| (&reduced.w_v[i], reduced.w_u[i].mul(&u_f));
    // G and τ's parts are the largest functions of the model: on one core, the rest on the other.
    let big_g_and_tau = || -> Result<_, AlgebraError> {
        Ok((series(&reduced.big_g)?, (series(&tau_a)?, pieces(&tau_b)?, pieces(&tau_c)?)))
    };
    let the_rest = || -> Result<_, AlgebraError> {
        let row = |i: usize| -> Result<_, AlgebraError> {
            let (a, bu) = row_f(i);
            Ok((pieces(a)?, series(&bu)?))
        };
        Ok((series(&u_f)?, pieces(&reduced.big_f)?, [row(0)?, row(1)?, row(2)?]))
    };
    let (left, right) = join_for::<C, _, _>(big_g_and_tau, the_rest);
    let ((big_g, tau), (u, big_f, rows)) = (left?, right?);
    Ok(AngleInputs { u, big_f, big_g, rows, tau })
}

/// The expansion from its input series, with v(0) = `v0`: [φ − φ0, v, u, θ, v_x, v_y, τ].
pub(crate) fn angle_from_inputs<C: ExpansionCoeff>(
    inputs: &AngleInputs<C>,
    n: usize,
    v0: &C,
    progress: &mut dyn FnMut(usize, usize),
) -> [SeriesOver<C>; 7] {
    type TimeSeries<C> = PoissonSeries<C>;
    type Series<C> = SeriesOver<C>;
    let AngleInputs { u, big_f, big_g, rows, tau } = inputs;
    let x: Series<C> = EpsSeries::new(vec![TimeSeries::zero(), TimeSeries::sin(1)], n);
    // v̇ = F v + G, order by order from v_0 = v0.
    let mut v_coeffs: Vec<TimeSeries<C>> = vec![TimeSeries::constant(v0.clone())];
    for k in 1..=n {
        let mut parts = vec![big_g.coeff(k)];
        parts.extend(big_f.product_parts(k, 1, |j| v_coeffs.get(j)));
        v_coeffs.push(tidy_terms(&TimeSeries::sum_all(parts).integrate()));
        progress(k, n);
    }
    let v = EpsSeries::new(v_coeffs, n);
    // τ = A + B v + C v² and the rows a(φ) v + b(φ) u, on two threads (the machine has two
    // cores): on one, v² (where C is not zero) only as far as C's lowest order leaves it
    // needed, squared (half the products of (B + C v)·v), and C v²; on the other, the three
    // a(φ) v and B v together, all by pieces (a(φ) share their trig polynomials).
    let c_v2 = || tau.2.valuation().map(|lowest| tau.2.mul(&v.truncate(n.saturating_sub(lowest)).square()));
    let by_v = || GaitSeries::mul_all(&[&rows[0].0, &rows[1].0, &rows[2].0, &tau.1], &v);
    let (c_v2, by_v) = join_for::<C, _, _>(c_v2, by_v);
    let tau_of = || {
        let linear = tau.0.add(&by_v[3]);
        tidy(&match &c_v2 {
            Some(c) => linear.add(c),
            None => linear,
        })
    };
    let comb = |i: usize| by_v[i].add(&rows[i].1);
    let rows_of = || (tidy(&time_integral(&comb(2))), tidy(&comb(0)), tidy(&comb(1)));
    let (tau, (theta, vx, vy)) = join_for::<C, _, _>(tau_of, rows_of);
    [x, v, u.clone(), theta, vx, vy, tau]
}
