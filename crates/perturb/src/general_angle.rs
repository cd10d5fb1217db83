//! The angle-input expansion of any model's [`GeneralReduction`]: the first shape
//! s = s0 + ε g(t) (s0 any [`OperatingAngle`]; g = sin t, or any [`Gait`]), the others at 0, from a
//! relative equilibrium p(0) = p0. Where sin s0 ≠ 0 the locked vehicle of a steered model turns:
//! the base motion is then a circle, constant in the body frame, and θ grows at its rate.
//!
//! The momenta obey ṗ = f(s, ṡ, s̈, p), a polynomial of degree ≤ 2 in p. About a base motion
//! that is a relative equilibrium (f = 0 at ε = 0) with linearization J = ∂f/∂p, order k solves
//! ṗ_k = J p_k + g_k(t), g_k from the orders below, by [`crate::LinearFlow`] with p_k(0) = 0.
//! Where J = 0 (a vehicle of the paper's form at any speed, a sleigh from rest) that is an integral in
//! closed form; where J has nonzero eigenvalues (damping: a dissipative vehicle from rest; the
//! moving sleigh's turning) the solution carries its transients e^{λt} — the `full` solution; its
//! `steady` part drops them. A J whose eigenvalues are not rational is refused with the reason.

use crate::gait::Gait;
use crate::general_drive::{expand_general, Drive};
use crate::initial::InitialValues;
use crate::integral_constant::AngleConstant;
use crate::series::{
    canonical_all, gait_input_series, map_for, solve_linear_on_cores, tidy, time_integral, ExpansionCoeff, Series,
    SeriesOver,
};
use crate::OperatingAngle;
use std::fmt;
use twistcar_algebra::{AlgebraError, EpsSeries, PoissonSeries, Polynomial, Ring};
use twistcar_model::{momentum_name, GeneralReduction, ShapeFunction};

/// Name of the initial forward speed v_x(0) in the general expansion.
pub const VX0: &str = "vx0";

/// What drives a general expansion's shape.
#[derive(Clone, Debug)]
pub enum GeneralInput {
    /// The shape's motion s = s0 + ε g(t).
    Gait(Gait),
    /// Several shapes' motions, one gait each (the shapes without one held at 0).
    Gaits(Vec<Gait>),
    /// The torque τ = ε sin t on the shape.
    Torque,
    /// The torque τ = ε g(t) on the shape, g the gait's waveform.
    TorqueGait(Gait),
    /// Torques on several shapes, one waveform each (the shapes without one held).
    Torques(Vec<Gait>),
}

/// The expansion of a model's motion, each quantity through ε^order.
#[derive(Clone, Debug)]
pub struct GeneralExpansion {
    /// The driven shape's operating angle s0.
    pub operating_angle: OperatingAngle,
    /// Highest order.
    pub order: usize,
    /// The driven shape's name.
    pub shape: String,
    /// The input: the shape's motion, or the torque on it.
    pub input: GeneralInput,
    /// s − s0 (ε g(t) under a gait).
    pub phi: Series,
    /// θ, with θ(0) = 0.
    pub theta: Series,
    /// Body-frame forward speed.
    pub vx: Series,
    /// Body-frame lateral speed.
    pub vy: Series,
    /// θ̇.
    pub thetadot: Series,
    /// The torque on the driven shape: the one the gait needs, or the input ε sin t.
    pub tau: Series,
    /// The basis rates μ1, μ2, … of the exp(μ t) factors (the linearization's distinct nonzero
    /// eigenvalues): at least two entries, 0 where unused (the two-rate form outputs print).
    pub rates: Vec<twistcar_algebra::RationalFunction>,
    /// Whether the linearization about the base motion has a nonzero eigenvalue: a start from
    /// the base state carries transients (which a steady expansion leaves out).
    pub transients: bool,
    /// How its steady series are (or would be) found: [`crate::SteadyConvention`].
    pub convention: crate::SteadyConvention,
    /// The other driven shapes' s − s0 (none when only the first is driven).
    pub other_shapes: Vec<(String, Series)>,
    /// With several shapes driven, the torque on each other shape: its input or what holding it
    /// needs (torque input), or what its gait needs (angle input); none otherwise.
    pub other_torques: Vec<(String, Series)>,
    /// The momentum variables: the free body velocities (names among vx, vy, thetadot).
    pub momenta: Vec<String>,
    /// Where the rates are irrational (at a parameter point): D, a rational that is not a
    /// square, whose root the coefficients and rates contain as the symbol
    /// [`crate::SQRT_D`] (they are in Q(√D)); `None` where they are rational.
    pub sqrt_of: Option<twistcar_algebra::Rational>,
}

impl GeneralExpansion {
    /// Whether a start from the base state carries transients: the full series' exponential
    /// factors, which the steady series leave out.
    pub fn has_transients(&self) -> bool {
        self.transients
    }

    /// Every series and rate with `var` replaced by `value` (a model's symbolic vx0 written in
    /// another speed, say).
    pub fn substitute(&self, var: &str, value: &twistcar_algebra::RationalFunction) -> Result<Self, AlgebraError> {
        let sub = |s: &Series| -> Result<Series, AlgebraError> {
            let coeffs = s
                .coefficients()
                .iter()
                .map(|ts| ts.try_map(|c: &twistcar_algebra::RationalFunction| c.substitute(var, value)))
                .collect::<Result<Vec<_>, _>>()?;
            Ok(EpsSeries::new(coeffs, s.order()))
        };
        let named = |list: &[(String, Series)]| -> Result<Vec<(String, Series)>, AlgebraError> {
            list.iter().map(|(n, s)| Ok((n.clone(), sub(s)?))).collect()
        };
        Ok(Self {
            phi: sub(&self.phi)?,
            theta: sub(&self.theta)?,
            vx: sub(&self.vx)?,
            vy: sub(&self.vy)?,
            thetadot: sub(&self.thetadot)?,
            tau: sub(&self.tau)?,
            rates: self.rates.iter().map(|r| r.substitute(var, value)).collect::<Result<_, _>>()?,
            other_shapes: named(&self.other_shapes)?,
            other_torques: named(&self.other_torques)?,
            ..self.clone()
        })
    }

    /// The steady part: every term with an exponential factor dropped.
    pub fn steady(&self) -> Self {
        let keep = |s: &Series| s.map(|ts| ts.without_exponentials());
        Self {
            phi: keep(&self.phi),
            theta: keep(&self.theta),
            vx: keep(&self.vx),
            vy: keep(&self.vy),
            thetadot: keep(&self.thetadot),
            tau: keep(&self.tau),
            other_shapes: self.other_shapes.iter().map(|(n, s)| (n.clone(), keep(s))).collect(),
            other_torques: self.other_torques.iter().map(|(n, s)| (n.clone(), keep(s))).collect(),
            // The rest field by field: `..self.clone()` cloned every series too (the sleigh's
            // order 5: tens of megabytes of terms, cloned to be dropped).
            operating_angle: self.operating_angle,
            order: self.order,
            shape: self.shape.clone(),
            input: self.input.clone(),
            rates: self.rates.clone(),
            transients: self.transients,
            convention: self.convention,
            momenta: self.momenta.clone(),
            sqrt_of: self.sqrt_of.clone(),
        }
    }

    /// (name, series) in the order of the JSON contract: vx, vy, theta, θ̇ where it is a momentum
    /// variable, the shape (and the other driven shapes), tau (and `tau_<shape>` of the others
    /// under torques on several shapes).
    pub fn quantities(&self) -> Vec<(String, &Series)> {
        let mut out = vec![("vx".into(), &self.vx), ("vy".into(), &self.vy), ("theta".into(), &self.theta)];
        if self.momenta.iter().any(|m| m == "thetadot") {
            out.push(("thetadot".into(), &self.thetadot));
        }
        out.push((self.shape.clone(), &self.phi));
        out.extend(self.other_shapes.iter().map(|(n, s)| (n.clone(), s)));
        out.push(("tau".into(), &self.tau));
        out.extend(self.other_torques.iter().map(|(n, s)| (format!("tau_{n}"), s)));
        out
    }
}

/// Why the general expansion cannot be formed.
#[derive(Clone, Debug, PartialEq)]
pub enum GeneralExpansionError {
    /// Exact arithmetic failed (a division by a function vanishing at s0, say).
    Algebra(AlgebraError),
    /// The base motion is not a relative equilibrium, or not a neutral one.
    BaseMotion(String),
    /// The gait does not drive this reduction's shape.
    Gait(String),
    /// An initial value was given for a velocity that is not free.
    Initial(crate::initial::InitialValueError),
    /// The operating point is a singular configuration: the elimination's pivots vanish there,
    /// so the constraints do not determine the body velocity.
    Singular {
        /// The point, `s1 = 0, s2 = 0`.
        point: String,
        /// The pivots as the model writes them (empty where too long to quote).
        pivots: String,
    },
    /// The linearization about the base motion defeats the solver: `prefix`, the reason,
    /// `suffix` make the message.
    Linearization {
        /// What was being solved.
        prefix: String,
        /// Why it failed.
        source: crate::FlowError,
        /// A hint after the reason.
        suffix: String,
    },
}

impl fmt::Display for GeneralExpansionError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Algebra(AlgebraError::DivisionByZero) => f.write_str(
                "division by zero: a function of the model vanishes at the operating angle \
                 (the constraints or the momenta's inertia are singular there)",
            ),
            Self::Algebra(e) => write!(f, "{e}"),
            Self::Singular { point, pivots } => write!(
                f,
                "the operating point {point} is a singular configuration: the elimination's pivots{} vanish \
                 there, so the constraints do not determine the body velocity; expand about another operating angle \
                 (--s0)",
                if pivots.is_empty() { String::new() } else { format!(" ({pivots})") }
            ),
            Self::BaseMotion(m) | Self::Gait(m) => f.write_str(m),
            Self::Linearization { prefix, source, suffix } => write!(f, "{prefix}{source}{suffix}"),
            Self::Initial(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for GeneralExpansionError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Self::Algebra(e) => Some(e),
            Self::Linearization { source, .. } => Some(source),
            Self::Initial(e) => Some(e),
            _ => None,
        }
    }
}

impl From<AlgebraError> for GeneralExpansionError {
    fn from(e: AlgebraError) -> Self {
        Self::Algebra(e)
    }
}

/// Exponent vectors of degree ≤ 2 in d variables.
fn monomials(d: usize) -> Vec<Vec<u32>> {
    let mut out = vec![vec![0; d]];
    for i in 0..d {
        let mut e = vec![0; d];
        e[i] = 1;
        out.push(e);
    }
    for i in 0..d {
        for j in i..d {
            let mut e = vec![0; d];
            e[i] += 1;
            e[j] += 1;
            out.push(e);
        }
    }
    out
}

/// A polynomial of degree ≤ 2 in the momenta, as (exponents, series of the coefficient).
type MomentumPolynomial<C> = Vec<(Vec<u32>, SeriesOver<C>)>;

/// The shapes' prescribed motion, as the expansion evaluates the reduction's functions on it.
#[derive(Clone, Debug)]
pub enum ShapeMotion<'a> {
    /// The first shape s = s0 + ε g(t), the others held at 0 (a reduction with
    /// [`GeneralReduction::holding`]): the fast single-angle Taylor path.
    First(&'a PoissonSeries<twistcar_algebra::Rational>),
    /// Several shapes: the first at s0 + ε g_1(t) (g_1 = 0 when not driven), each other shape
    /// (its expression names, see [`twistcar_model::shape_names`]) at ε g_j(t).
    Several {
        /// g_1, or 0.
        first: PoissonSeries<twistcar_algebra::Rational>,
        /// (cos, sin, rate, acceleration) names and g_j of each other shape.
        others: Vec<([String; 4], PoissonSeries<twistcar_algebra::Rational>)>,
    },
}

impl ShapeMotion<'_> {
    /// The first shape's g(t).
    fn first(&self) -> &PoissonSeries<twistcar_algebra::Rational> {
        match self {
            Self::First(g) => g,
            Self::Several { first, .. } => first,
        }
    }

    /// The ε-series of a function of the shapes (and their rates and accelerations) under the motion.
    fn series_of<C: ExpansionCoeff>(
        &self,
        f: &ShapeFunction,
        s0: OperatingAngle,
        n: usize,
    ) -> Result<SeriesOver<C>, AlgebraError> {
        match self {
            Self::First(g) => gait_input_series::<C>(f, s0, n, g),
            Self::Several { first, others } => {
                let mut values: std::collections::HashMap<&str, SeriesOver<C>> = std::collections::HashMap::new();
                let first_names =
                    [twistcar_model::COS, twistcar_model::SIN, twistcar_model::PHIDOT, twistcar_model::PHIDDOT];
                bind_shape(&mut values, first_names, first, s0, n)?;
                for (names, g) in others {
                    bind_shape(&mut values, [&names[0], &names[1], &names[2], &names[3]], g, OperatingAngle::ZERO, n)?;
                }
                crate::series::eval_shape(f, &values, n)
            }
        }
    }
}

/// Binds a shape's (cos, sin, rate, acceleration) names to their series under s = s0 + ε g(t).
fn bind_shape<'n, C: ExpansionCoeff>(
    values: &mut std::collections::HashMap<&'n str, SeriesOver<C>>,
    names: [&'n str; 4],
    g: &PoissonSeries<twistcar_algebra::Rational>,
    s0: OperatingAngle,
    n: usize,
) -> Result<(), AlgebraError> {
    let exact = |g: &PoissonSeries<twistcar_algebra::Rational>| -> SeriesOver<C> {
        EpsSeries::new(vec![PoissonSeries::zero(), g.map(|q| C::from_polynomial(Polynomial::constant(q.clone())))], n)
    };
    let x = exact(g);
    let (cos, sin) = crate::series::shifted_cos_sin(&x, s0)?;
    values.insert(names[0], tidy(&cos));
    values.insert(names[1], tidy(&sin));
    values.insert(names[2], exact(&g.derivative()));
    values.insert(names[3], exact(&g.derivative().derivative()));
    Ok(())
}

fn split<C: ExpansionCoeff>(
    f: &ShapeFunction,
    momenta: &[String],
    s0: OperatingAngle,
    n: usize,
    motion: &ShapeMotion<'_>,
) -> Result<MomentumPolynomial<C>, AlgebraError> {
    let mut out = Vec::new();
    for e in monomials(momenta.len()) {
        let mono: Vec<(&str, u32)> = momenta.iter().map(String::as_str).zip(e.iter().copied()).collect();
        let c = f.coefficient(&mono);
        if !c.is_zero() {
            out.push((e, motion.series_of::<C>(&c, s0, n)?));
        }
    }
    Ok(out)
}

/// Σ c_α p^α with the momenta as series.
fn evaluate<C: ExpansionCoeff>(poly: &MomentumPolynomial<C>, p: &[SeriesOver<C>], n: usize) -> SeriesOver<C> {
    let mut acc: SeriesOver<C> = EpsSeries::new(vec![], n);
    for (e, c) in poly {
        let mut term = c.clone();
        for (pi, k) in p.iter().zip(e) {
            for _ in 0..*k {
                term = term.mul(pi);
            }
        }
        acc = acc.add(&term);
    }
    acc
}

/// The products p_i p_j of momentum series, coefficient by coefficient, kept across orders: at
/// order k the coefficients below k are final (p is known through ε^(k-1)).
struct MomentumProducts<C> {
    /// (i, j) with i ≤ j → the final coefficients q_0, q_1, … of p_i p_j.
    pairs: std::collections::HashMap<(usize, usize), Vec<PoissonSeries<C>>>,
    /// (i, j) → (m, Σ_{1 ≤ b ≤ m−1} p_i[b] p_j[m−b]): the products of order m without the
    /// unknown p_m, formed once for the order's forcings and then completed to q_m by the two
    /// products with p_m (q_m = that + p_i[0] p_j[m] + p_i[m] p_j[0]).
    partials: std::collections::HashMap<(usize, usize), (usize, PoissonSeries<C>)>,
}

impl<C> Default for MomentumProducts<C> {
    fn default() -> Self {
        Self { pairs: Default::default(), partials: Default::default() }
    }
}

impl<C: ExpansionCoeff> MomentumProducts<C> {
    /// Forms, for every product of two momenta in `polys`, its final coefficients through k − 1,
    /// the products side by side.
    fn prepare(&mut self, polys: &[MomentumPolynomial<C>], p: &[Vec<PoissonSeries<C>>], k: usize) {
        self.grow(polys, p, k, false);
    }

    /// [`Self::prepare`], and each product's order-k part without p_k, for the order-k forcings
    /// ([`Self::forcing`]), which then only read them.
    fn prepare_forcings(&mut self, polys: &[MomentumPolynomial<C>], p: &[Vec<PoissonSeries<C>>], k: usize) {
        self.grow(polys, p, k, true);
    }

    fn grow(&mut self, polys: &[MomentumPolynomial<C>], p: &[Vec<PoissonSeries<C>>], k: usize, partials: bool) {
        let mut wanted: Vec<(usize, usize)> = polys
            .iter()
            .flatten()
            .filter_map(|(e, _)| match momentum_factors(e).as_slice() {
                [i, j] => Some((*i.min(j), *i.max(j))),
                _ => None,
            })
            .collect();
        wanted.sort_unstable();
        wanted.dedup();
        let formed = |pair: &(usize, usize)| self.pairs.get(pair).map_or(0, Vec::len);
        let grown = map_for::<C, _, _>(&wanted, |&(i, j)| {
            let q: Vec<PoissonSeries<C>> = (formed(&(i, j))..k)
                .map(|m| match self.partials.get(&(i, j)) {
                    Some((at, partial)) if *at == m => completed(p, i, j, m, partial),
                    _ => pair_coefficient(p, i, j, m),
                })
                .collect();
            (q, partials.then(|| partial_coefficient(p, i, j, k)))
        });
        for (pair, (new, partial)) in wanted.into_iter().zip(grown) {
            self.pairs.entry(pair).or_default().extend(new);
            match partial {
                Some(partial) => self.partials.insert(pair, (k, partial)),
                None => self.partials.remove(&pair),
            };
        }
    }

    /// Coefficient k of Σ c_α p^α with p's coefficients through k − 1 (its ε^k part, not known
    /// yet, taken as 0: the linear flow carries it), the products of two momenta
    /// [`Self::prepare_forcings`]d for k.
    fn forcing(&self, poly: &MomentumPolynomial<C>, p: &[Vec<PoissonSeries<C>>], k: usize) -> PoissonSeries<C> {
        // The products of two momenta's coefficient k without the unknown p_k: p_k and the
        // products' q_k are not formed yet.
        let partials: Vec<Option<&PoissonSeries<C>>> = poly
            .iter()
            .map(|(e, _)| match momentum_factors(e).as_slice() {
                [i, j] => match self.partials.get(&(*i.min(j), *i.max(j))) {
                    Some((at, partial)) if *at == k && !partial.is_zero() => Some(partial),
                    _ => None,
                },
                _ => None,
            })
            .collect();
        self.sum_at(poly, p, k, &partials)
    }

    /// Coefficient k of Σ c_α p^α with p's coefficients through k, the products of two momenta
    /// [`Self::prepare`]d through k.
    fn coefficient(&self, poly: &MomentumPolynomial<C>, p: &[Vec<PoissonSeries<C>>], k: usize) -> PoissonSeries<C> {
        self.sum_at(poly, p, k, &vec![None; poly.len()])
    }

    /// Coefficient k of Σ c_α p^α = Σ_α Σ_a c_α,a · (p^α)_(k−a), from the momenta's coefficients
    /// and their products as far as they are formed; where a product's coefficient k is not
    /// formed, its monomial's `partials` entry stands for it. Coefficients by reference: every
    /// product of the order added to one sum (`sum_of_products`), no product's series formed on
    /// its own, no series cloned.
    fn sum_at(
        &self,
        poly: &MomentumPolynomial<C>,
        p: &[Vec<PoissonSeries<C>>],
        k: usize,
        partials: &[Option<&PoissonSeries<C>>],
    ) -> PoissonSeries<C> {
        let at = nonzero_at::<C>;
        let mut terms = Vec::new();
        let mut pairs = Vec::new();
        for ((e, c), partial) in poly.iter().zip(partials) {
            let c = c.coefficients();
            match momentum_factors(e).as_slice() {
                [] => terms.extend(c.get(k).cloned()),
                [i] => pairs.extend((0..=k).filter_map(|a| Some((at(c, a)?, at(&p[*i], k - a)?)))),
                [i, j] => {
                    let q = self.pairs.get(&(*i.min(j), *i.max(j))).map_or(&[][..], Vec::as_slice);
                    pairs.extend((0..=k).filter_map(|a| {
                        let qa = if a == 0 { at(q, k).or(*partial) } else { at(q, k - a) };
                        Some((at(c, a)?, qa?))
                    }));
                }
                // Degree three and more (not met in the shipped models): the truncated series.
                _ => terms.push(truncated_term(e, c, p, k)),
            }
        }
        terms.push(PoissonSeries::sum_of_products(&pairs));
        PoissonSeries::sum_all(terms)
    }
}

/// Coefficient k of c · p^e from the truncated series, p's coefficients as far as they are
/// known (through k − 1 in a forcing: its ε^k part then left out).
fn truncated_term<C: ExpansionCoeff>(
    e: &[u32],
    c: &[PoissonSeries<C>],
    p: &[Vec<PoissonSeries<C>>],
    k: usize,
) -> PoissonSeries<C> {
    let current: Vec<SeriesOver<C>> = p.iter().map(|c| EpsSeries::new(c.clone(), k)).collect();
    let whole = EpsSeries::new(c.to_vec(), k);
    evaluate(&vec![(e.to_vec(), whole)], &current, k).coeff(k)
}

/// Coefficient m of p_i p_j, from the momenta's coefficients through m.
fn pair_coefficient<C: ExpansionCoeff>(p: &[Vec<PoissonSeries<C>>], i: usize, j: usize, m: usize) -> PoissonSeries<C> {
    pair_sum(p, i, j, m, 0..=m)
}

/// Coefficient m of p_i p_j without the unknown p_m (Σ over 1 ≤ b ≤ m − 1).
fn partial_coefficient<C: ExpansionCoeff>(
    p: &[Vec<PoissonSeries<C>>],
    i: usize,
    j: usize,
    m: usize,
) -> PoissonSeries<C> {
    pair_sum(p, i, j, m, 1..m)
}

/// Coefficient m of p_i p_j from its [`partial_coefficient`] and p_m: the two products left.
fn completed<C: ExpansionCoeff>(
    p: &[Vec<PoissonSeries<C>>],
    i: usize,
    j: usize,
    m: usize,
    partial: &PoissonSeries<C>,
) -> PoissonSeries<C> {
    debug_assert!(m > 0, "no order-0 partial");
    partial.add(&pair_sum(p, i, j, m, [0, m].into_iter()))
}

/// Σ p_i[b] p_j[m − b] over the `b`s, a set that b ↦ m − b maps onto itself: for a square
/// (i = j) each product of two different coefficients formed once and doubled.
fn pair_sum<C: ExpansionCoeff>(
    p: &[Vec<PoissonSeries<C>>],
    i: usize,
    j: usize,
    m: usize,
    b: impl Iterator<Item = usize>,
) -> PoissonSeries<C> {
    let at = nonzero_at::<C>;
    let pairs = |bs: &mut dyn Iterator<Item = usize>| -> Vec<_> {
        bs.filter_map(|b| Some((at(&p[i], b)?, at(&p[j], m - b)?))).collect()
    };
    if i != j {
        return PoissonSeries::sum_of_products(&pairs(&mut b.into_iter()));
    }
    let (lower, middle): (Vec<usize>, Vec<usize>) = b.filter(|&b| 2 * b <= m).partition(|&b| 2 * b < m);
    PoissonSeries::sum_of_products_doubling(&pairs(&mut lower.into_iter()), &pairs(&mut middle.into_iter()))
}

/// A monomial's momenta, each as often as its exponent (p0² p1 → [0, 0, 1]).
fn momentum_factors(e: &[u32]) -> Vec<usize> {
    e.iter().enumerate().flat_map(|(i, &n)| std::iter::repeat_n(i, n as usize)).collect()
}

/// Coefficient m of a series' coefficient list, where it is there and nonzero.
fn nonzero_at<C: ExpansionCoeff>(q: &[PoissonSeries<C>], m: usize) -> Option<&PoissonSeries<C>> {
    q.get(m).filter(|x| !x.is_zero())
}

/// ∂/∂p_j of a momentum polynomial.
fn derivative<C: ExpansionCoeff>(poly: &MomentumPolynomial<C>, j: usize) -> MomentumPolynomial<C> {
    poly.iter()
        .filter(|(e, _)| e[j] > 0)
        .map(|(e, c)| {
            let mut e2 = e.clone();
            e2[j] -= 1;
            let factor = C::from_polynomial(Polynomial::constant(twistcar_algebra::rational(e[j] as i64, 1)));
            (e2, c.map(|ts| ts.map(|x| x.mul(&factor))))
        })
        .collect()
}

/// ∂f/∂p_j at the base motion `p0`, where it is constant in time.
fn base_derivative<C: ExpansionCoeff>(f: &MomentumPolynomial<C>, j: usize, p0: &[SeriesOver<C>]) -> Option<C> {
    let entry = evaluate(&derivative(f, j), p0, 0).coeff(0);
    let constant = !entry.terms().any(|(k, _)| k.t_power > 0 || k.harmonic > 0 || k.has_rate());
    constant.then(|| entry.at_zero())
}

/// Expands the model's motion through ε^order from v_x(0) = `vx0` (the free forward speed; the
/// other free velocities start at 0), θ(0) = 0, symbolically in the parameters and vx0, under
/// s = s0 + ε sin t. `progress(k, order)` after each order.
pub fn expand_general_angle(
    reduction: &GeneralReduction,
    s0: impl Into<OperatingAngle> + Copy,
    order: usize,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<GeneralExpansion, GeneralExpansionError> {
    expand_general_gait(reduction, s0, &Gait::sine(&reduction.shape), order, progress)
}

/// [`expand_general_angle`] at a parameter point: the parameters given in `point` (and vx0, if
/// given) as exact constants, which is far faster and lets a base motion from rest (vx0 = 0) be
/// expanded where a moving one is not neutral.
pub fn expand_general_angle_at(
    reduction: &GeneralReduction,
    s0: impl Into<OperatingAngle> + Copy,
    order: usize,
    point: &std::collections::HashMap<String, twistcar_algebra::Rational>,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<GeneralExpansion, GeneralExpansionError> {
    expand_general_gait_at(reduction, s0, &Gait::sine(&reduction.shape), order, point, progress)
}

/// [`expand_general_angle`] under any gait s = s0 + ε g(t) of the driven shape.
pub fn expand_general_gait(
    reduction: &GeneralReduction,
    s0: impl Into<OperatingAngle> + Copy,
    gait: &Gait,
    order: usize,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<GeneralExpansion, GeneralExpansionError> {
    expand_general(reduction, s0, Drive::Gait(gait), order, None, &InitialValues::none(), progress)
}

/// [`expand_general_angle_at`] under any gait s = s0 + ε g(t) of the driven shape.
pub fn expand_general_gait_at(
    reduction: &GeneralReduction,
    s0: impl Into<OperatingAngle> + Copy,
    gait: &Gait,
    order: usize,
    point: &std::collections::HashMap<String, twistcar_algebra::Rational>,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<GeneralExpansion, GeneralExpansionError> {
    expand_general(reduction, s0, Drive::Gait(gait), order, Some(point), &InitialValues::none(), progress)
}

/// The expansion under gaits of several shapes (each shape at most once; those without a gait
/// held at 0): `moving` is the reduction with every shape moving
/// ([`twistcar_model::reduce_general_moving`]); with `point`, at that parameter point (and vx0).
/// The first shape oscillates about s0, the others about 0. τ is the torque on the first shape.
pub fn expand_general_gaits(
    moving: &GeneralReduction,
    s0: impl Into<OperatingAngle> + Copy,
    gaits: &[Gait],
    order: usize,
    point: Option<&std::collections::HashMap<String, twistcar_algebra::Rational>>,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<GeneralExpansion, GeneralExpansionError> {
    expand_general(moving, s0, Drive::Gaits(gaits), order, point, &InitialValues::none(), progress)
}

/// Each other shape's name and g_j(t).
pub(crate) type OtherShapes = Vec<(String, PoissonSeries<twistcar_algebra::Rational>)>;

/// The motion of several driven shapes under `gaits` (checked: each a shape of `moving`, at most
/// once), and each other shape's g_j.
pub(crate) fn several_shapes(
    moving: &GeneralReduction,
    gaits: &[Gait],
) -> Result<(ShapeMotion<'static>, OtherShapes), GeneralExpansionError> {
    let mut first = PoissonSeries::zero();
    let mut others = Vec::new();
    let mut driven: Vec<&str> = Vec::new();
    for g in gaits {
        if driven.contains(&g.shape.as_str()) {
            return Err(GeneralExpansionError::Gait(format!("two gaits for {}: give one per shape", g.shape)));
        }
        driven.push(&g.shape);
        if g.shape != moving.shape && !moving.others.iter().any(|(s, _)| *s == g.shape) {
            return Err(GeneralExpansionError::Gait(format!("{} is not a shape of {}", g.shape, moving.model_name)));
        }
    }
    for g in gaits.iter().filter(|g| g.shape == moving.shape) {
        first = g.waveform.clone();
    }
    for (shape, names) in &moving.others {
        let g = gaits.iter().find(|g| &g.shape == shape).map_or_else(PoissonSeries::zero, |g| g.waveform.clone());
        others.push((shape.clone(), names.clone(), g));
    }
    let motion =
        ShapeMotion::Several { first, others: others.iter().map(|(_, names, g)| (names.clone(), g.clone())).collect() };
    Ok((motion, others.into_iter().map(|(shape, _, g)| (shape, g)).collect()))
}

pub(crate) fn check_gait(reduction: &GeneralReduction, gait: &Gait) -> Result<(), GeneralExpansionError> {
    if gait.shape == reduction.shape {
        Ok(())
    } else {
        Err(GeneralExpansionError::Gait(format!(
            "the gait drives {} but the expansion drives the first shape, {} (the others held at 0)",
            gait.shape, reduction.shape
        )))
    }
}

/// The free velocities whose initial values an expansion takes: all but vx (whose start is vx0).
/// Under torque input the driven shapes' rates join them.
pub(crate) fn initial_names(reduction: &GeneralReduction) -> Vec<String> {
    reduction.free.iter().filter(|v| *v != "vx").cloned().collect()
}

/// How the base motion sets the free velocities other than vx, for messages.
pub(crate) fn base_text(initial: &InitialValues) -> String {
    let given = initial.base_text();
    if given.is_empty() {
        "the other free velocities 0".into()
    } else {
        format!("{}, the other free velocities 0", given.join(", "))
    }
}

pub(crate) fn assemble<C: ExpansionCoeff>(
    reduction: &GeneralReduction,
    s0: impl Into<OperatingAngle> + Copy,
    input: GeneralInput,
    order: usize,
    solution: crate::general_torque::ModelSolution<C>,
) -> GeneralExpansion {
    let [phi, theta, vx, vy, thetadot, tau] = canonical_all(solution.series.each_ref());
    let mut rates: Vec<_> = solution.rates.iter().map(ExpansionCoeff::to_rational_function).collect();
    rates.resize(rates.len().max(2), twistcar_algebra::RationalFunction::zero());
    GeneralExpansion {
        operating_angle: s0.into(),
        order,
        shape: reduction.shape.clone(),
        input,
        phi,
        theta,
        vx,
        vy,
        thetadot,
        tau,
        rates,
        transients: solution.transients,
        convention: solution.convention,
        other_shapes: Vec::new(),
        other_torques: Vec::new(),
        momenta: reduction.free.clone(),
        sqrt_of: None,
    }
}

/// The expansion over a working coefficient field: [s − s0, θ, v_x, v_y, θ̇, τ]; v_x(0) is
/// `vx0` when given, else the symbol vx0; the other free velocities start at `initial` (0 where
/// not given); in `Steady` mode the transient-free solution whose neutral part starts there.
#[allow(clippy::too_many_arguments)]
pub(crate) fn expand_general_angle_in<C: ExpansionCoeff>(
    reduction: &GeneralReduction,
    s0: impl Into<OperatingAngle> + Copy,
    motion: &ShapeMotion<'_>,
    order: usize,
    vx0: Option<twistcar_algebra::Rational>,
    initial: &InitialValues,
    solve: crate::flow::Solve,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<crate::general_torque::ModelSolution<C>, GeneralExpansionError> {
    let n = order;
    let s0: OperatingAngle = s0.into();
    let momenta: Vec<String> = reduction.free.iter().map(|v| momentum_name(v)).collect();
    let d = momenta.len();
    initial.check_names(&initial_names(reduction)).map_err(GeneralExpansionError::Initial)?;
    // The base motion is checked on the ε⁰ parts alone (cheap), before the full series.
    let rates: Vec<MomentumPolynomial<C>> =
        reduction.rates.iter().map(|f| split::<C>(f, &momenta, s0, 0, motion)).collect::<Result<_, _>>()?;
    // The base motion: the free forward speed at vx0, the other free velocities at their ε⁰ values.
    let base: Vec<C> = reduction
        .free
        .iter()
        .map(|v| match (v == "vx", &vx0) {
            (true, Some(q)) => C::from_polynomial(Polynomial::constant(q.clone())),
            (true, None) => C::from_polynomial(Polynomial::var(VX0)),
            (false, _) => C::from_polynomial(Polynomial::constant(initial.coefficient(v, 0))),
        })
        .collect();
    // The order-k solution starts at the ε^k part of the initial values.
    let start = |k: usize| -> Vec<C> { initial.start(&reduction.free, k).iter().map(C::from_rational).collect() };
    let constant = |c: &C| -> SeriesOver<C> { EpsSeries::new(vec![PoissonSeries::constant(c.clone())], n) };
    let mut p: Vec<Vec<PoissonSeries<C>>> = base.iter().map(|c| vec![PoissonSeries::constant(c.clone())]).collect();
    let p0: Vec<SeriesOver<C>> = base.iter().map(|c| constant(c).truncate(0)).collect();
    // Equilibrium at order 0, and the linearization J there (constants: s = s0, ṡ = s̈ = 0).
    let mut jacobian: Vec<Vec<C>> = Vec::new();
    for (i, f) in rates.iter().enumerate() {
        if !evaluate(f, &p0, 0).coeff(0).is_zero() {
            return Err(GeneralExpansionError::BaseMotion(format!(
                "the base motion (vx = vx0, {}, the shapes at rest) is not a relative equilibrium: {}' is not \
                 zero there{}",
                base_text(initial),
                reduction.free[i],
                if vx0.is_none() { " (from rest it may be: expand at a point with vx0=0)" } else { "" }
            )));
        }
        let row: Option<Vec<C>> = (0..d).map(|j| base_derivative(f, j, &p0)).collect();
        let Some(row) = row else {
            return Err(GeneralExpansionError::BaseMotion("the linearization is not constant in time".into()));
        };
        jacobian.push(row);
    }
    // ṗ_k = J p_k + g_k with p_k(0) = 0: the particular solution less its start carried by the
    // homogeneous solutions (constants where J has a zero eigenvalue).
    let linearization_error = |source: crate::FlowError| GeneralExpansionError::Linearization {
        prefix: "the base motion's linearization: ".into(),
        source,
        suffix: if vx0.is_none() {
            " (from rest it may not be: expand at a point with vx0=0)".into()
        } else {
            String::new()
        },
    };
    // θ̇'s linear part at the base, for θ's integration constants (`integral_constant`).
    let angle = split::<C>(&reduction.body[2], &momenta, s0, 0, motion)?;
    let linear: Option<Vec<C>> = (0..d).map(|j| base_derivative(&angle, j, &p0)).collect();
    let angle_constant = linear.and_then(|e| AngleConstant::new(&jacobian, e));
    let flow = crate::flow::Flow::new(jacobian, &reduction.free, solve).map_err(linearization_error)?;
    let mu = flow.rates();
    let rates: Vec<MomentumPolynomial<C>> =
        reduction.rates.iter().map(|f| split::<C>(f, &momenta, s0, n, motion)).collect::<Result<_, _>>()?;
    progress(0, n);
    let mut products = MomentumProducts::default();
    let mut forcings = Vec::with_capacity(n);
    for k in 1..=n {
        // Order k of the forcing from p through ε^(k-1), the products of momenta kept across
        // orders (forming every series through ε^n at every order made the run O(n²) times longer).
        products.prepare_forcings(&rates, &p, k);
        let g: Vec<PoissonSeries<C>> = map_for::<C, _, _>(&rates, |f| products.forcing(f, &p, k));
        for (pi, c) in p.iter_mut().zip(flow.solve_from(&g, &start(k)).map_err(linearization_error)?) {
            pi.push(c);
        }
        forcings.push(g);
        progress(k, n);
    }
    // The body velocities, the torque and the other shapes' torques: each order of each an
    // independent sum of products (the momenta's products formed once for all), the largest
    // first, so that the cores share them evenly.
    let held_torques = match motion {
        ShapeMotion::Several { others: driven, .. } => reduction.others.len().min(driven.len()),
        ShapeMotion::First(_) => 0,
    };
    let functions: Vec<&ShapeFunction> = reduction
        .body
        .iter()
        .chain([reduction.torque()])
        .chain(reduction.torques.iter().skip(1).take(held_torques))
        .collect();
    let polys: Vec<MomentumPolynomial<C>> =
        functions.iter().map(|f| split::<C>(f, &momenta, s0, n, motion)).collect::<Result<_, AlgebraError>>()?;
    products.prepare(&polys, &p, n + 1);
    let items: Vec<(usize, usize)> = (0..=n).rev().flat_map(|k| (0..polys.len()).map(move |f| (f, k))).collect();
    let mut orders: Vec<Vec<PoissonSeries<C>>> = polys.iter().map(|_| vec![PoissonSeries::zero(); n + 1]).collect();
    let done = map_for::<C, _, _>(&items, |&(f, k)| products.coefficient(&polys[f], &p, k));
    for ((f, k), c) in items.into_iter().zip(done) {
        orders[f][k] = c;
    }
    let mut body: Vec<SeriesOver<C>> = orders.into_iter().map(|c| tidy(&EpsSeries::new(c, n))).collect();
    let p_series: Vec<SeriesOver<C>> = p.into_iter().map(|c| EpsSeries::new(c, n)).collect();
    // [v_x, v_y, θ̇, τ, the other torques…] as `functions` are.
    let other_torques: Vec<SeriesOver<C>> = body.drain(4..).collect();
    let tau = body.swap_remove(3);
    let phi: SeriesOver<C> = EpsSeries::new(
        vec![PoissonSeries::zero(), motion.first().map(|q| C::from_polynomial(Polynomial::constant(q.clone())))],
        n,
    );
    let theta = if mu.iter().all(|m| m.is_zero()) {
        tidy(&time_integral(&body[2]))
    } else if let Some(angle_constant) = &angle_constant {
        // Rates come only from the full solution, whose every order starts at its start.
        let orders: Vec<usize> = (0..=n).collect();
        // Each order's constant on its own: the orders share the cores.
        let orders = map_for::<C, _, _>(&orders, |&k| {
            let thetadot = body[2].coeff(k);
            let y = solve_linear_on_cores(&thetadot, &C::zero(), &mu);
            let y0 = match k {
                0 => y.at_zero(),
                _ => {
                    let pk: Vec<PoissonSeries<C>> = p_series.iter().map(|pj| pj.coeff(k)).collect();
                    angle_constant.at_zero(&thetadot, &pk, &forcings[k - 1], &start(k), &mu)
                }
            };
            y.sub(&PoissonSeries::constant(y0))
        });
        tidy(&EpsSeries::new(orders, n))
    } else {
        tidy(&body[2].map(|ts| ts.integrate_with_rates(&mu)))
    };
    // With several shapes driven, each other shape's motion and the torque it needs.
    let mut others = Vec::new();
    if let ShapeMotion::Several { others: driven, .. } = motion {
        for (((shape, _), torque), (_, g)) in reduction.others.iter().zip(other_torques).zip(driven) {
            let x: SeriesOver<C> = EpsSeries::new(
                vec![PoissonSeries::zero(), g.map(|q| C::from_polynomial(Polynomial::constant(q.clone())))],
                n,
            );
            others.push((shape.clone(), x, torque));
        }
    }
    Ok(crate::general_torque::ModelSolution {
        series: [phi, theta, body[0].clone(), body[1].clone(), body[2].clone(), tau],
        rates: mu,
        transients: flow.has_transients(),
        others,
        convention: flow.convention(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use twistcar_algebra::{PoissonKey, RationalFunction, Trig};

    /// A momentum's coefficient m: symbolic, with sines, cosines and a power of t.
    fn coefficient(i: usize, m: usize) -> PoissonSeries<RationalFunction> {
        let c = |text: String| text.parse::<RationalFunction>().unwrap();
        PoissonSeries::term(PoissonKey::new(0, m as u32 % 3, Trig::Cos), c(format!("(alpha + {m})/(beta + {i} + 1)")))
            .add(&PoissonSeries::term(PoissonKey::new(1, 1, Trig::Sin), c(format!("{m}*alpha - {i}*beta"))))
    }

    /// A product's coefficient (a square's products of two different coefficients doubled) is
    /// the sum of all its products, and completed from its part without p_m it is the same, for
    /// a momentum squared and two different ones, both with an ε⁰ part.
    #[test]
    fn a_completed_partial_is_the_products_coefficient() {
        let p: Vec<Vec<PoissonSeries<RationalFunction>>> =
            (0..2).map(|i| (0..=4).map(|m| coefficient(i, m)).collect()).collect();
        for (i, j) in [(0, 0), (0, 1), (1, 1)] {
            for m in 0..=4 {
                let all: Vec<_> = (0..=m).map(|b| (&p[i][b], &p[j][m - b])).collect();
                assert_eq!(pair_coefficient(&p, i, j, m), PoissonSeries::sum_of_products(&all), "p{i} p{j} at {m}");
            }
            for m in 1..=4 {
                let partial = partial_coefficient(&p, i, j, m);
                assert_eq!(completed(&p, i, j, m, &partial), pair_coefficient(&p, i, j, m), "p{i} p{j} at {m}");
                assert_ne!(partial, pair_coefficient(&p, i, j, m));
            }
        }
    }
}
