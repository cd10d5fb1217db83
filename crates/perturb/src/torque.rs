//! The steering-torque expansion: τ(t) = ε sin t (Proposition 2, to any order).
//!
//! At each order k the unknowns (u_k, x_k = φ_k) satisfy the linearization about (v0, 0, φ0)
//! forced by the lower orders, ż = A z + r_k(t). The engine diagonalizes A exactly (its
//! eigenvalues are rational functions of α, β, v0), solves each scalar equation
//! ẏ = λ y + r(t) in closed form, and integrates v_k and θ_k from 0.

use crate::angle::{Configuration, V0};
use crate::growing::{GrowingPowers, GrowingSquare, GrowingTaylor};
use crate::series::{canonical, join_for, map_for, taylor_in_x, tidy_terms, ExpansionCoeff, Series, SeriesOver};
use crate::OperatingAngle;
use std::collections::HashMap;
use twistcar_algebra::{
    rational, AlgebraError, EpsSeries, FactoredFraction, FactoredNumber, NumberBase, PoissonKey, PoissonSeries,
    Polynomial, Rate, Rational, RationalFunction, Ring, Trig,
};
use twistcar_model::{ParameterDomain, ReducedEquations, ShapeFunction};

/// The (u, x) block's two modes: e^{μ1 t} and e^{μ2 t}.
const MU1: Rate = Rate::from_pair([1, 0]);
const MU2: Rate = Rate::from_pair([0, 1]);

/// Why the torque expansion cannot be computed.
#[derive(Clone, Debug, PartialEq)]
pub enum ExpansionError {
    /// Exact arithmetic failed (a division by zero).
    Algebra(AlgebraError),
    /// The model or the requested mode is outside what the method covers; says why.
    Unsupported(String),
    /// The (u, φ) block's eigenvalues are not rational functions of the parameters: the full
    /// series' transients have no closed form here (the steady series is served by the general
    /// reduction, which needs no eigenvalue).
    IrrationalRates,
}

impl From<AlgebraError> for ExpansionError {
    fn from(e: AlgebraError) -> Self {
        Self::Algebra(e)
    }
}

impl std::fmt::Display for ExpansionError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Algebra(e) => e.fmt(f),
            Self::Unsupported(m) => f.write_str(m),
            Self::IrrationalRates => f.write_str(
                "the eigenvalues of the linearization's (u, phi) block are not rational functions of the parameters \
                 (its discriminant is not a square), so its transients exp(mu t) have no exact closed form: --mode full \
                 is expanded where they are rational (the paper's massless-link form and models like it; link inertia \
                 makes them irrational); --mode steady, the transient-free series, needs no eigenvalue",
            ),
        }
    }
}

impl std::error::Error for ExpansionError {}

/// Which solution of the forced linear problems is kept at each order.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TorqueMode {
    /// The transient-free particular solution (the paper's convention).
    Steady,
    /// The solution with the initial conditions, transients e^{μt} included.
    Full,
}

impl TorqueMode {
    /// "steady" or "full".
    pub fn name(self) -> &'static str {
        match self {
            Self::Steady => "steady",
            Self::Full => "full",
        }
    }
}

/// The linearization (27) of (v, u, φ) about (v0, 0, φ0) and its eigenvalues (28).
#[derive(Clone, Debug)]
pub struct Linearization {
    /// φ0 = 0 or π.
    pub configuration: Configuration,
    /// Rows and columns in the order (v, u, φ).
    pub matrix: [[RationalFunction; 3]; 3],
    /// The coefficient of sin t (the input ε sin t enters at order ε).
    pub forcing: [RationalFunction; 3],
    /// Eigenvalues of the (u, φ) block; their eigenvectors are (λ − a_φφ, a_φu).
    pub eigenvalues: [RationalFunction; 2],
    /// Sign of each eigenvalue on 0 < α < 1, 0 < β, v0 > 0, from the signs of its factors
    /// (+1, −1, or 0 where a factor changes sign).
    pub eigenvalue_signs: [i32; 2],
    /// The speed of the relative equilibrium: the symbol v0, or its value after [`Linearization::at_point`].
    pub v0: RationalFunction,
}

impl Linearization {
    /// Both eigenvalues negative on the whole domain.
    pub fn is_stable(&self) -> bool {
        self.eigenvalue_signs.iter().all(|&s| s < 0)
    }
    /// Some eigenvalue positive on the whole domain.
    pub fn is_unstable(&self) -> bool {
        self.eigenvalue_signs.iter().any(|&s| s > 0)
    }
    /// An eigenvalue is exactly zero and none is positive (e.g. at v0 = 0).
    pub fn is_marginal(&self) -> bool {
        !self.is_unstable() && self.eigenvalues.iter().any(RationalFunction::is_zero)
    }
    /// The linearization with parameters given values (any of α, β, v0); an eigenvalue that
    /// becomes a number gets that number's sign, the others keep theirs on the whole domain.
    pub fn at_point(&self, point: &HashMap<String, Rational>) -> Result<Self, AlgebraError> {
        let f = |r: &RationalFunction| r.partial_eval(point);
        let eigenvalues = [f(&self.eigenvalues[0])?, f(&self.eigenvalues[1])?];
        let mut eigenvalue_signs = self.eigenvalue_signs;
        for (sign, e) in eigenvalue_signs.iter_mut().zip(&eigenvalues) {
            if let Some(q) = e.as_constant() {
                *sign = if q.is_zero() {
                    0
                } else if q > rational(0, 1) {
                    1
                } else {
                    -1
                };
            }
        }
        let row = |r: &[RationalFunction; 3]| -> Result<[RationalFunction; 3], AlgebraError> {
            Ok([f(&r[0])?, f(&r[1])?, f(&r[2])?])
        };
        Ok(Self {
            configuration: self.configuration,
            matrix: [row(&self.matrix[0])?, row(&self.matrix[1])?, row(&self.matrix[2])?],
            forcing: row(&self.forcing)?,
            eigenvalues,
            eigenvalue_signs,
            v0: f(&self.v0)?,
        })
    }

    /// "stable", "unstable", "marginal" or "undetermined".
    pub fn verdict(&self) -> &'static str {
        if self.is_stable() {
            "stable"
        } else if self.is_unstable() {
            "unstable"
        } else if self.is_marginal() {
            "marginal"
        } else {
            "undetermined"
        }
    }
}

/// The torque expansion of every quantity through ε^order.
#[derive(Clone, Debug)]
pub struct TorqueExpansion {
    /// φ0 = 0 or π.
    pub configuration: Configuration,
    /// Steady or full (with transients).
    pub mode: TorqueMode,
    /// Highest order ε^order kept.
    pub order: usize,
    /// The linearization whose eigenvalues are the transients' rates.
    pub linearization: Linearization,
    /// φ − φ0.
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
    /// τ = ε sin t, the input.
    pub tau: Series,
}

impl TorqueExpansion {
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

/// Taylor coefficients in x = φ − φ0 of the model functions the torque equations use.
struct ModelTaylor<C> {
    f: [Vec<C>; 4],
    g: [Vec<C>; 4],
    h_u: Vec<C>,
    w_v: [Vec<C>; 3],
    w_u: [Vec<C>; 3],
}

fn taylor<C: ExpansionCoeff>(f: &ShapeFunction, s0: OperatingAngle, n: usize) -> Result<Vec<C>, AlgebraError> {
    let s = taylor_in_x::<C>(f, s0, n)?;
    Ok((0..=n).map(|k| s.coeff(k)).collect())
}

fn v0<C: ExpansionCoeff>() -> C {
    C::from_polynomial(Polynomial::var(V0))
}

/// Derives the linearization (27) and the eigenvalues (28) for a configuration.
pub fn linearize(reduced: &ReducedEquations, configuration: Configuration) -> Result<Linearization, ExpansionError> {
    let s0 = OperatingAngle::from(configuration);
    let t = |f: &ShapeFunction| taylor::<RationalFunction>(f, s0, 1);
    let (f_v, f_uv, f_tau) = (t(&reduced.f_v)?, t(&reduced.f_uv)?, t(&reduced.f_tau)?);
    let (g_v, g_uv, g_tau) = (t(&reduced.g_v)?, t(&reduced.g_uv)?, t(&reduced.g_tau)?);
    let h_u = t(&reduced.h_u)?;
    // (v0, 0, φ0) must be a relative equilibrium: v̇ = u̇ = 0 there.
    if !f_v[0].is_zero() || !g_v[0].is_zero() {
        return Err(ExpansionError::Unsupported("u = 0, v = v0 is not a relative equilibrium at this phi0".into()));
    }
    let v0: RationalFunction = v0();
    let v0sq = v0.mul(&v0);
    let zero = RationalFunction::zero();
    // ∂/∂v vanishes at u = 0 because f_v(φ0) = g_v(φ0) = 0; u enters through f_uv v, g_uv v; φ through f_v' v², g_v' v².
    let matrix = [
        [zero.clone(), f_uv[0].mul(&v0), f_v[1].mul(&v0sq)],
        [zero.clone(), g_uv[0].mul(&v0), g_v[1].mul(&v0sq)],
        [zero.clone(), h_u[0].clone(), zero.clone()],
    ];
    let forcing = [f_tau[0].clone(), g_tau[0].clone(), zero];
    let (a, b, c, d) = (&matrix[1][1], &matrix[1][2], &matrix[2][1], &matrix[2][2]);
    let trace = a.add(d);
    let disc = a.sub(d).mul(&a.sub(d)).add(&b.mul(c).scale(&rational(4, 1)));
    let root = disc.sqrt().ok_or(ExpansionError::IrrationalRates)?;
    if root.is_zero() {
        return Err(ExpansionError::Unsupported("the (u, phi) block has a double eigenvalue".into()));
    }
    let half = rational(1, 2);
    let eigenvalues = [trace.add(&root).scale(&half), trace.sub(&root).scale(&half)];
    let eigenvalue_signs =
        [domain_sign(&eigenvalues[0], &reduced.domains), domain_sign(&eigenvalues[1], &reduced.domains)];
    Ok(Linearization { configuration, matrix, forcing, eigenvalues, eigenvalue_signs, v0 })
}

/// Sign of a rational function over the model's parameter domains and v0 > 0, from its values
/// at sample points of each variable it uses ([`ParameterDomain::samples`]; a parameter with no
/// domain is sampled as positive, v0 at 1/10, 1, 10); 0 when it vanishes or changes sign there.
fn domain_sign(f: &RationalFunction, domains: &[ParameterDomain]) -> i32 {
    let positive = ParameterDomain {
        name: String::new(),
        lower: Some((rational(0, 1), false)),
        upper: None,
        meaning: String::new(),
    };
    let axes: Vec<(String, Vec<Rational>)> = f
        .variables()
        .into_iter()
        .map(|name| {
            let samples = if name == V0 {
                vec![rational(1, 10), rational(1, 1), rational(10, 1)]
            } else {
                domains.iter().find(|d| d.name == name).unwrap_or(&positive).samples()
            };
            (name, samples)
        })
        .collect();
    let count: usize = axes.iter().map(|(_, s)| s.len()).product();
    let mut sign = 0;
    for mut index in 0..count {
        let mut point: HashMap<String, Rational> = HashMap::new();
        for (name, samples) in &axes {
            point.insert(name.clone(), samples[index % samples.len()].clone());
            index /= samples.len();
        }
        let Ok(value) = f.eval_rational(&point) else { return 0 };
        let here = if value > rational(0, 1) {
            1
        } else if value < rational(0, 1) {
            -1
        } else {
            0
        };
        if here == 0 || (sign != 0 && here != sign) {
            return 0;
        }
        sign = here;
    }
    sign
}

/// Expands the solution under τ = ε sin t through ε^order with φ(0) = φ0, u(0) = 0,
/// v(0) = v0, θ(0) = 0. `progress(k, order)` is called after each order.
pub fn expand_torque(
    reduced: &ReducedEquations,
    configuration: Configuration,
    mode: TorqueMode,
    order: usize,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<TorqueExpansion, ExpansionError> {
    let linearization = linearize(reduced, configuration)?;
    let w = expand_torque_in::<FactoredFraction>(reduced, &linearization, mode, order, progress)?;
    // The seven conversions to lowest terms are independent; let the machine's cores share them.
    let [phi, v, u, theta, vx, vy, tau] = std::thread::scope(|scope| {
        let handles = w.each_ref().map(|s| scope.spawn(|| canonical(s)));
        handles.map(|h| h.join().expect("conversion thread panicked"))
    });
    Ok(TorqueExpansion { configuration, mode, order, linearization, phi, v, u, theta, vx, vy, tau })
}

/// The expansion at one parameter point (every parameter of the model and v0 given): the same series as
/// [`expand_torque`] evaluated there, computed with exact constants instead of rational
/// functions, so orders that take minutes symbolically take milliseconds (what `verify` needs).
/// The linearization keeps the symbolic eigenvalue signs.
pub fn expand_torque_at(
    reduced: &ReducedEquations,
    configuration: Configuration,
    mode: TorqueMode,
    order: usize,
    point: &HashMap<String, Rational>,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<TorqueExpansion, ExpansionError> {
    for name in reduced.parameters.iter().map(String::as_str).chain([V0]) {
        if !point.contains_key(name) {
            return Err(ExpansionError::Unsupported(format!("expand_torque_at needs a value for {name}")));
        }
    }
    let linearization = linearize(reduced, configuration)?.at_point(point)?;
    let at = reduced.at_parameters(point)?;
    // Every coefficient a number: numbers over a base of denominator integers.
    let _base = NumberBase::enter();
    let w = expand_torque_in::<FactoredNumber>(&at, &linearization, mode, order, progress)?;
    let [phi, v, u, theta, vx, vy, tau] = w.each_ref().map(canonical);
    Ok(TorqueExpansion { configuration, mode, order, linearization, phi, v, u, theta, vx, vy, tau })
}

/// The expansion over a working coefficient field: [φ − φ0, v, u, θ, v_x, v_y, τ].
pub fn expand_torque_in<C: ExpansionCoeff>(
    reduced: &ReducedEquations,
    lin: &Linearization,
    mode: TorqueMode,
    order: usize,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<[SeriesOver<C>; 7], ExpansionError> {
    let n = order;
    let s0 = OperatingAngle::from(lin.configuration);
    let t = |f: &ShapeFunction| taylor::<C>(f, s0, n);
    let m = ModelTaylor {
        f: [t(&reduced.f_v)?, t(&reduced.f_u)?, t(&reduced.f_uv)?, t(&reduced.f_tau)?],
        g: [t(&reduced.g_v)?, t(&reduced.g_u)?, t(&reduced.g_uv)?, t(&reduced.g_tau)?],
        h_u: t(&reduced.h_u)?,
        w_v: [t(&reduced.w_v[0])?, t(&reduced.w_v[1])?, t(&reduced.w_v[2])?],
        w_u: [t(&reduced.w_u[0])?, t(&reduced.w_u[1])?, t(&reduced.w_u[2])?],
    };
    let c = |r: &RationalFunction| C::from_rational_function(r);
    let a = &lin.matrix;
    let (a_vu, a_vx) = (c(&a[0][1]), c(&a[0][2]));
    let (a_xu, a_xx) = (c(&a[2][1]), c(&a[2][2]));
    let lambda = [c(&lin.eigenvalues[0]), c(&lin.eigenvalues[1])];
    let modes = Modes::new(lambda.clone(), a_xu, a_xx)?;

    let tau: SeriesOver<C> = EpsSeries::new(vec![PoissonSeries::zero(), PoissonSeries::sin(1)], n);
    let mut xs: Vec<PoissonSeries<C>> = vec![PoissonSeries::zero()];
    let mut us: Vec<PoissonSeries<C>> = vec![PoissonSeries::zero()];
    let mut vs: Vec<PoissonSeries<C>> = vec![PoissonSeries::constant(c(&lin.v0))];
    // x's powers, the model's functions of x and v², kept from step to step (crate::growing).
    let mut powers = GrowingPowers::new();
    let mut f_of_x = m.f.each_ref().map(|a| GrowingTaylor::new(a));
    let mut g_of_x = m.g.each_ref().map(|a| GrowingTaylor::new(a));
    let mut h_u_of_x = GrowingTaylor::new(&m.h_u);
    let mut v_squared = GrowingSquare::new(&vs[0]);
    // p_u u + p_uv v of the v and u equations through ε^(k−1) at step k (see `rate`).
    let (mut f_rate_of_u, mut g_rate_of_u) = (Vec::new(), Vec::new());
    progress(0, n);
    for k in 1..=n {
        // The order-k unknowns are still zero, so the order-k coefficients of the right sides
        // are the forcing r_k from the lower orders.
        let (u, v) = (EpsSeries::new(us.clone(), k), EpsSeries::new(vs.clone(), k));
        powers.advance(&xs);
        let mut taylors: Vec<&mut GrowingTaylor<C>> =
            f_of_x.iter_mut().chain(g_of_x.iter_mut()).chain([&mut h_u_of_x]).collect();
        GrowingTaylor::advance_all(&mut taylors, &powers);
        v_squared.advance(&vs);
        let vv = v_squared.series();
        let (f, g) = (f_of_x.each_ref().map(GrowingTaylor::series), g_of_x.each_ref().map(GrowingTaylor::series));
        let (rv, (ru, rx)) = join_for::<C, _, _>(
            || rate(&f, &mut f_rate_of_u, &vv, &u, &v, &tau, k),
            || (rate(&g, &mut g_rate_of_u, &vv, &u, &v, &tau, k), h_u_of_x.series().product_coeff(&u, k)),
        );
        let (u_k, x_k) = modes.solve(&ru, &rx, mode);
        let (u_k, x_k) = join_for::<C, _, _>(|| tidy_terms(&u_k), || tidy_terms(&x_k));
        let v_rate = rv.add(&u_k.mul_coefficient(&a_vu)).add(&x_k.mul_coefficient(&a_vx));
        vs.push(tidy_terms(&v_rate.integrate_with_rates(&lambda)));
        us.push(u_k);
        xs.push(x_k);
        progress(k, n);
    }
    let powers = powers.finish(&xs);
    let (x, u, v) = (EpsSeries::new(xs, n), EpsSeries::new(us, n), EpsSeries::new(vs, n));
    let comb = |wv: &[C], wu: &[C]| {
        let (wv, wu) = (taylor_on(wv, &powers), taylor_on(wu, &powers));
        let pairs = [(&wv, &v), (&wu, &u)];
        // The orders on the cores, the largest (last) first.
        let orders: Vec<usize> = (0..=n).rev().collect();
        let mut coeffs = map_for::<C, _, _>(&orders, |&k| tidy_terms(&EpsSeries::products_coeff(&pairs, k)));
        coeffs.reverse();
        EpsSeries::new(coeffs, n)
    };
    // The three body velocities are independent, and θ's integration constants (the longest
    // part) follow θ̇ on its thread while v_x and v_y take the other core.
    let (theta, (vx, vy)) = join_for::<C, _, _>(
        || comb(&m.w_v[2], &m.w_u[2]).map(|ts| ts.integrate_with_rates(&lambda)),
        || join_for::<C, _, _>(|| comb(&m.w_v[0], &m.w_u[0]), || comb(&m.w_v[1], &m.w_u[1])),
    );
    Ok([x, v, u, theta, vx, vy, tau])
}

/// The (u, φ − φ0) block's modes: ż = B z + r in the eigenbasis of B, or in its Jordan basis
/// where the two eigenvalues coincide (at a parameter point such as α = β, or v0 = 0), so that
/// the series stays finite there; repeated rates then give t·e^{λt} terms.
struct Modes<C> {
    lambda: [C; 2],
    a_xu: C,
    a_xx: C,
    /// 1/det S of the eigenbasis; `None` in the Jordan case.
    det_inv: Option<C>,
}

impl<C: ExpansionCoeff> Modes<C> {
    fn new(lambda: [C; 2], a_xu: C, a_xx: C) -> Result<Self, ExpansionError> {
        if a_xu.is_zero() {
            return Err(ExpansionError::Unsupported(
                "the steering angle does not follow the rate u here (a_xu = 0): the (u, phi) block is singular".into(),
            ));
        }
        let det_inv = if lambda[0].sub(&lambda[1]).is_zero() {
            None
        } else {
            Some(a_xu.mul(&lambda[0].sub(&lambda[1])).inv().ok_or(AlgebraError::DivisionByZero)?)
        };
        Ok(Self { lambda, a_xu, a_xx, det_inv })
    }

    /// (u_k, x_k) from the forcing (r_u, r_x); in `Full` mode with u_k(0) = x_k(0) = 0.
    fn solve(
        &self,
        ru: &PoissonSeries<C>,
        rx: &PoissonSeries<C>,
        mode: TorqueMode,
    ) -> (PoissonSeries<C>, PoissonSeries<C>) {
        let lambda = &self.lambda;
        let homogeneous = |y: PoissonSeries<C>, rate: Rate| {
            if mode == TorqueMode::Full {
                let y0 = y.at_zero();
                // e^{0 t} = 1: a zero eigenvalue (v0 = 0) gives a plain constant, in canonical form.
                let rate = if twistcar_algebra::rate_value(rate, lambda).is_zero() { Rate::ZERO } else { rate };
                y.sub(&PoissonSeries::term(PoissonKey::with_rate(0, 0, Trig::Cos, rate), y0))
            } else {
                y
            }
        };
        let s0 = lambda[0].sub(&self.a_xx);
        match &self.det_inv {
            Some(det_inv) => {
                // Eigenvectors (λ_i − a_xx, a_xu) as columns of S; S⁻¹ by the adjugate.
                let s1 = lambda[1].sub(&self.a_xx);
                // The two modes are independent (each with its integration constant, a large sum).
                let (y1, y2) = join_for::<C, _, _>(
                    || {
                        let r1 = ru.mul_coefficient(&self.a_xu).sub(&rx.mul_coefficient(&s1)).mul_coefficient(det_inv);
                        homogeneous(r1.solve_linear(&lambda[0], lambda), MU1)
                    },
                    || {
                        let r2 = rx.mul_coefficient(&s0).sub(&ru.mul_coefficient(&self.a_xu)).mul_coefficient(det_inv);
                        homogeneous(r2.solve_linear(&lambda[1], lambda), MU2)
                    },
                );
                join_for::<C, _, _>(
                    || y1.mul_coefficient(&s0).add(&y2.mul_coefficient(&s1)),
                    || y1.add(&y2).mul_coefficient(&self.a_xu),
                )
            }
            None => {
                // S = [e1 e2], e1 = (λ − a_xx, a_xu), e2 = (1, 0): (B − λ) e2 = e1 since 2λ = tr B.
                // ẏ1 = λ y1 + y2 + r̃1, ẏ2 = λ y2 + r̃2, r̃ = S⁻¹ r.
                let a_xu_inv = self.a_xu.inv().expect("a_xu is nonzero");
                let r1 = rx.mul_coefficient(&a_xu_inv);
                let r2 = ru.sub(&r1.mul_coefficient(&s0));
                let y2 = homogeneous(r2.solve_linear(&lambda[0], lambda), MU1);
                let y1 = homogeneous(r1.add(&y2).solve_linear(&lambda[0], lambda), MU1);
                (y1.mul_coefficient(&s0).add(&y2), y1.mul_coefficient(&self.a_xu))
            }
        }
    }
}

/// Σ_m a_m x^m from precomputed powers.
fn taylor_on<C: ExpansionCoeff>(a: &[C], powers: &[SeriesOver<C>]) -> SeriesOver<C> {
    let order = powers[0].order();
    let terms =
        a.iter().zip(powers).filter(|(am, _)| !am.is_zero()).map(|(am, pm)| pm.map(|ts| ts.mul_coefficient(am)));
    EpsSeries::sum_all(terms.chain([EpsSeries::new(vec![], order)]).collect())
}

/// The ε^k coefficient of p_v(x) v² + p_u(x) u² + p_uv(x) u v + p_τ(x) τ, given p(x) and v²
/// (the outer products form that coefficient alone: the orders below it are not needed).
///
/// It is p_v v² + (w u + p_τ τ) with w = p_u u + p_uv v, one product fewer, and `w` keeps w's
/// coefficients from step to step: u₀ = 0, so the ε^k coefficient of w u needs w through
/// ε^(k−1), and w's ε^(k−1) coefficient, new at step k, has every factor final (p's and the
/// unknowns' through ε^(k−1)). Forming w in full at every step recomputed all its lower
/// coefficients and its top one, which no step needs: 40 % of the torque recursion at order 8.
fn rate<C: ExpansionCoeff>(
    p: &[SeriesOver<C>; 4],
    w: &mut Vec<PoissonSeries<C>>,
    v_squared: &SeriesOver<C>,
    u: &SeriesOver<C>,
    v: &SeriesOver<C>,
    tau: &SeriesOver<C>,
    k: usize,
) -> PoissonSeries<C> {
    debug_assert!(u.coeff(0).is_zero() && w.len() == k - 1, "u has an ε⁰ part, or w is not through ε^(k−2)");
    // The two parts on two threads (the v equation's rate alone took 50 s at order 6).
    let (v_part, rest) = join_for::<C, _, _>(
        || p[0].product_coeff(v_squared, k),
        || {
            w.push(tidy_terms(&EpsSeries::products_coeff(&[(&p[1], u), (&p[2], v)], k - 1)));
            let w_through = EpsSeries::new(w.clone(), k);
            EpsSeries::products_coeff(&[(&w_through, u), (&p[3], tau)], k)
        },
    );
    tidy_terms(&v_part.add(&rest))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eigenvalues_are_those_of_the_block() {
        let r = twistcar_model::reduce(&twistcar_shipped::twistcar()).unwrap();
        let l = linearize(&r, Configuration::Zero).unwrap();
        // λ² − tr λ + det = 0 for both.
        let (a, b, c) = (&l.matrix[1][1], &l.matrix[1][2], &l.matrix[2][1]);
        for lam in &l.eigenvalues {
            assert!(lam.mul(lam).sub(&a.mul(lam)).sub(&b.mul(c)).is_zero());
        }
        assert_eq!(l.verdict(), "stable");
        assert_eq!(linearize(&r, Configuration::Pi).unwrap().verdict(), "unstable");
    }
}
