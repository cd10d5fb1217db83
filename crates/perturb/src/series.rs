//! The series type of the expansions and the evaluation of model functions on it.

use crate::gait_series::GaitSeries;
use crate::OperatingAngle;
use std::collections::HashMap;
use twistcar_algebra::{
    spoil_image, AlgebraError, EpsSeries, FactoredFraction, FactoredNumber, Field, ModP, NumberBase, PoissonKey,
    PoissonSeries, Polynomial, Rational, RationalFunction, Ring,
};
use twistcar_model::ShapeFunction;

/// Coefficients: rational functions of the parameters (α, β, v0).
pub type Coeff = RationalFunction;
/// A function of t: a Poisson series over [`Coeff`].
pub type TimeSeries = PoissonSeries<Coeff>;
/// A truncated series in ε of functions of t.
pub type Series = EpsSeries<TimeSeries>;

/// A coefficient field the expansions can compute in.
pub trait ExpansionCoeff: Field + Send + Sync {
    /// Whether work over this field may be spread over threads (not where its context belongs
    /// to the thread: [`ModP`]'s prime).
    const PARALLEL: bool = true;
    /// A polynomial in the parameters.
    fn from_polynomial(p: Polynomial) -> Self;
    /// A rational function of the parameters.
    fn from_rational_function(r: &RationalFunction) -> Self;
    /// The canonical rational function.
    fn to_rational_function(&self) -> RationalFunction;
    /// A cheaper equal representation where the type has one (cancellations); else a clone.
    fn tidy(&self) -> Self {
        self.clone()
    }
    /// A square root in this field, where it has one (the eigenvalues of a 2×2 block need the
    /// root of its discriminant); by default where the canonical rational function has one.
    fn sqrt(&self) -> Option<Self> {
        self.to_rational_function().sqrt().map(|r| Self::from_rational_function(&r))
    }
    /// Each one's [`ExpansionCoeff::tidy`], in order (the type may share them between threads).
    fn tidy_all(items: &[&Self]) -> Vec<Self> {
        items.iter().map(|c| c.tidy()).collect()
    }
}

impl ExpansionCoeff for RationalFunction {
    fn from_polynomial(p: Polynomial) -> Self {
        RationalFunction::from_polynomial(p)
    }
    fn from_rational_function(r: &RationalFunction) -> Self {
        r.clone()
    }
    fn to_rational_function(&self) -> RationalFunction {
        self.clone()
    }
}

impl ExpansionCoeff for FactoredFraction {
    fn from_polynomial(p: Polynomial) -> Self {
        FactoredFraction::from_polynomial(p)
    }
    fn from_rational_function(r: &RationalFunction) -> Self {
        FactoredFraction::from_rational_function(r)
    }
    fn to_rational_function(&self) -> RationalFunction {
        FactoredFraction::to_rational_function(self)
    }
    fn tidy(&self) -> Self {
        FactoredFraction::tidy(self)
    }
    fn tidy_all(items: &[&Self]) -> Vec<Self> {
        FactoredFraction::tidy_all(items)
    }
}

/// Numbers at a parameter point over a base of denominator integers (no GCD per operation). A
/// coefficient that is not a number has no place here: it marks the run unusable
/// ([`NumberBase::spoiled`]; the rational functions' run then decides).
impl ExpansionCoeff for FactoredNumber {
    fn from_polynomial(p: Polynomial) -> Self {
        p.as_constant().map_or_else(spoil_number, |q| FactoredNumber::from_rational(&q))
    }
    fn from_rational_function(r: &RationalFunction) -> Self {
        r.as_constant().map_or_else(spoil_number, |q| FactoredNumber::from_rational(&q))
    }
    fn to_rational_function(&self) -> RationalFunction {
        RationalFunction::constant(self.to_rational())
    }
    fn tidy(&self) -> Self {
        FactoredNumber::tidy(self)
    }
}

fn spoil_number() -> FactoredNumber {
    NumberBase::spoil();
    FactoredNumber::zero()
}

/// The image modulo a word-sized prime of an expansion at a point, where every coefficient is a
/// number (`crate::modular_angle`). A coefficient that is not a number has no image: it marks
/// the image unusable (the exact run then decides), as does asking for the canonical form,
/// which an image does not know.
impl ExpansionCoeff for ModP {
    const PARALLEL: bool = false;
    fn from_polynomial(p: Polynomial) -> Self {
        match p.as_constant() {
            Some(q) => ModP::from_rational(&q),
            None => {
                spoil_image();
                ModP::zero()
            }
        }
    }
    fn from_rational_function(r: &RationalFunction) -> Self {
        match r.as_constant() {
            Some(q) => ModP::from_rational(&q),
            None => {
                spoil_image();
                ModP::zero()
            }
        }
    }
    fn to_rational_function(&self) -> RationalFunction {
        spoil_image();
        RationalFunction::zero()
    }
}

/// `a` and `b` on two threads where work over `C` may be spread ([`ExpansionCoeff::PARALLEL`]),
/// else one after the other.
pub(crate) fn join_for<C: ExpansionCoeff, A: Send, B: Send>(
    a: impl FnOnce() -> A + Send,
    b: impl FnOnce() -> B + Send,
) -> (A, B) {
    if C::PARALLEL {
        twistcar_algebra::join(a, b)
    } else {
        (a(), b())
    }
}

/// f of each item on all cores where work over `C` may be spread, else in turn.
pub(crate) fn map_for<C: ExpansionCoeff, T: Sync, R: Send>(items: &[T], f: impl Fn(&T) -> R + Sync) -> Vec<R> {
    if C::PARALLEL {
        twistcar_algebra::map_on_all_cores(items, f)
    } else {
        items.iter().map(f).collect()
    }
}

/// Applies [`ExpansionCoeff::tidy`] to every coefficient.
pub fn tidy<C: ExpansionCoeff>(s: &SeriesOver<C>) -> SeriesOver<C> {
    s.map(tidy_terms)
}

/// Applies [`ExpansionCoeff::tidy`] to every coefficient of one Poisson series, all at once
/// ([`ExpansionCoeff::tidy_all`]).
pub fn tidy_terms<C: ExpansionCoeff>(ts: &PoissonSeries<C>) -> PoissonSeries<C> {
    let (keys, coefficients): (Vec<&PoissonKey>, Vec<&C>) = ts.terms().unzip();
    let mut out = PoissonSeries::zero();
    for (k, c) in keys.into_iter().zip(C::tidy_all(&coefficients)) {
        out.add_term(*k, c);
    }
    out
}

/// [`PoissonSeries::solve_linear`] with its (rate, harmonic) groups, which it solves
/// independently, shared among the cores where work over `C` may be spread (each group's
/// t-powers form one chain of coefficient operations).
pub fn solve_linear_on_cores<C: ExpansionCoeff>(s: &PoissonSeries<C>, lambda: &C, mu: &[C]) -> PoissonSeries<C> {
    let mut first = s.terms().map(|(k, _)| (k.rate, k.harmonic));
    let one_group = first.next().is_none_or(|g| first.all(|h| h == g));
    if one_group {
        return s.solve_linear(lambda, mu);
    }
    let mut groups: std::collections::BTreeMap<_, PoissonSeries<C>> = std::collections::BTreeMap::new();
    for (k, c) in s.terms() {
        groups.entry((k.rate, k.harmonic)).or_insert_with(PoissonSeries::zero).add_term(*k, c.clone());
    }
    let groups: Vec<PoissonSeries<C>> = groups.into_values().collect();
    let mut out = PoissonSeries::zero();
    // The groups' solutions have disjoint keys.
    for part in map_for::<C, _, _>(&groups, |g| g.solve_linear(lambda, mu)) {
        for (k, c) in part.terms() {
            out.add_term(*k, c.clone());
        }
    }
    out
}

/// Series over a working coefficient field.
pub type SeriesOver<C> = EpsSeries<PoissonSeries<C>>;

/// Converts a working series to canonical rational-function coefficients.
pub fn canonical<C: ExpansionCoeff>(s: &SeriesOver<C>) -> Series {
    s.map(|ts| ts.map(|c| c.to_rational_function()))
}

/// [`canonical`] of each series, every coefficient of them all shared among the cores where work
/// over `C` may be spread ([`map_for`]) (the sleigh's order 5: seconds of multiplied-out denominators).
pub fn canonical_all<C: ExpansionCoeff, const N: usize>(all: [&SeriesOver<C>; N]) -> [Series; N] {
    let items: Vec<&C> =
        all.iter().flat_map(|s| s.coefficients().iter().flat_map(|ts| ts.terms().map(|(_, c)| c))).collect();
    let mut converted = map_for::<C, _, _>(&items, |c| c.to_rational_function()).into_iter();
    // In `all`'s order, as they were flattened.
    all.map(|s| {
        let coefficients = s.coefficients().iter().map(|ts| {
            let mut out = PoissonSeries::zero();
            for ((k, _), c) in ts.terms().zip(converted.by_ref()) {
                out.add_term(*k, c);
            }
            out
        });
        EpsSeries::new(coefficients.collect(), s.order())
    })
}

/// A constant series.
pub fn constant<C: ExpansionCoeff>(c: C, order: usize) -> SeriesOver<C> {
    EpsSeries::new(vec![PoissonSeries::constant(c)], order)
}

/// Evaluates a polynomial whose variables are either parameters (kept symbolic in the
/// coefficients) or names bound in `values` (replaced by series).
pub fn eval_polynomial<C: ExpansionCoeff>(
    p: &Polynomial,
    values: &HashMap<&str, SeriesOver<C>>,
    order: usize,
) -> SeriesOver<C> {
    let bound: Vec<&str> = p.variables().iter().map(String::as_str).filter(|v| values.contains_key(v)).collect();
    eval_rec(p, &bound, values, order)
}

fn eval_rec<C: ExpansionCoeff>(
    p: &Polynomial,
    bound: &[&str],
    values: &HashMap<&str, SeriesOver<C>>,
    order: usize,
) -> SeriesOver<C> {
    let Some((first, rest)) = bound.split_first() else {
        return constant(C::from_polynomial(p.clone()), order);
    };
    let coeffs = p.coefficients_in(first);
    let x = &values[first];
    // Horner in the first bound variable.
    let mut acc = EpsSeries::new(vec![], order);
    for c in coeffs.iter().rev() {
        acc = acc.mul(x);
        if !c.is_zero() {
            acc = acc.add(&eval_rec(c, rest, values, order));
        }
    }
    acc
}

/// Evaluates a function of φ (and other bound names) on series; its denominator's value at
/// ε = 0 must be invertible.
pub fn eval_shape<C: ExpansionCoeff>(
    f: &ShapeFunction,
    values: &HashMap<&str, SeriesOver<C>>,
    order: usize,
) -> Result<SeriesOver<C>, AlgebraError> {
    let num = eval_polynomial(f.rf().numer(), values, order);
    if f.rf().denom().is_constant() {
        return Ok(tidy(&num.scale(&f.rf().denom().as_constant().expect("constant").recip())));
    }
    let den = tidy(&eval_polynomial(f.rf().denom(), values, order));
    let inv = tidy(&den.inverse().ok_or(AlgebraError::DivisionByZero)?);
    Ok(tidy(&num.mul(&inv)))
}

/// d/dt of every coefficient.
pub fn time_derivative<C: Ring>(s: &SeriesOver<C>) -> SeriesOver<C> {
    s.map(PoissonSeries::derivative)
}

/// ∫₀ᵗ of every coefficient.
pub fn time_integral<C: Ring>(s: &SeriesOver<C>) -> SeriesOver<C> {
    s.map(PoissonSeries::integrate)
}

/// Substitutes exact values for parameters in every coefficient.
pub fn at_point(
    s: &Series,
    point: &HashMap<String, Rational>,
) -> Result<EpsSeries<PoissonSeries<Rational>>, AlgebraError> {
    let coeffs = s
        .coefficients()
        .iter()
        .map(|ts| {
            ts.try_map(|c| {
                let r = c.partial_eval(point)?;
                r.as_constant().ok_or_else(|| AlgebraError::MissingValue {
                    variable: r.variables().first().cloned().unwrap_or_default(),
                })
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(EpsSeries::new(coeffs, s.order()))
}

/// (cos(s0 + x), sin(s0 + x)) of a series x without a constant term, by the addition theorem
/// (one place for it: every expansion binds the driven shape's cosine and sine here).
pub fn shifted_cos_sin<R: Ring>(
    x: &EpsSeries<R>,
    s0: OperatingAngle,
) -> Result<(EpsSeries<R>, EpsSeries<R>), AlgebraError> {
    let (c, s) = (s0.cos(), s0.sin());
    let (cos_x, sin_x) = x.cos_sin()?;
    if s0.is_straight() {
        // sin s0 = 0: the paper's σ cos x, σ sin x (and its arithmetic, bit for bit).
        return Ok((cos_x.scale(&c), sin_x.scale(&c)));
    }
    Ok((cos_x.scale(&c).sub(&sin_x.scale(&s)), cos_x.scale(&s).add(&sin_x.scale(&c))))
}

/// Taylor coefficients in x = φ − φ0 of a function of φ alone, through x^n, with scalar
/// coefficients: cos φ = cos(φ0 + x), sin φ = sin(φ0 + x) as series in x.
pub fn taylor_in_x<C: ExpansionCoeff>(
    f: &ShapeFunction,
    s0: OperatingAngle,
    n: usize,
) -> Result<EpsSeries<C>, AlgebraError> {
    let x: EpsSeries<C> = EpsSeries::new(vec![C::zero(), C::one()], n);
    let (cos, sin) = shifted_cos_sin(&x, s0)?;
    let mut values: HashMap<&str, EpsSeries<C>> = HashMap::new();
    values.insert(twistcar_model::COS, cos);
    values.insert(twistcar_model::SIN, sin);
    let eval = |p: &Polynomial| -> EpsSeries<C> {
        let bound: Vec<&str> = p.variables().iter().map(String::as_str).filter(|v| values.contains_key(v)).collect();
        scalar_eval(p, &bound, &values, n)
    };
    let num = eval(f.rf().numer());
    let den = eval(f.rf().denom());
    let inv = den.inverse().ok_or(AlgebraError::DivisionByZero)?;
    Ok(num.mul(&inv).map(ExpansionCoeff::tidy))
}

fn scalar_eval<C: ExpansionCoeff>(
    p: &Polynomial,
    bound: &[&str],
    values: &HashMap<&str, EpsSeries<C>>,
    n: usize,
) -> EpsSeries<C> {
    let Some((first, rest)) = bound.split_first() else {
        return EpsSeries::new(vec![C::from_polynomial(p.clone())], n);
    };
    let mut acc = EpsSeries::new(vec![], n);
    for c in p.coefficients_in(first).iter().rev() {
        acc = acc.mul(&values[first]);
        if !c.is_zero() {
            acc = acc.add(&scalar_eval(c, rest, values, n));
        }
    }
    acc
}

/// g^m · ġ^i · g̈^j as rational Poisson series (for g = sin t: sin^m t · cos^i t · (−sin t)^j),
/// from the powers of g, ġ, g̈ formed once for all of one function's terms.
struct GaitMonomials {
    motion: [PoissonSeries<Rational>; 3],
    /// powers[b][k] = motion[b]^k, as far as asked.
    powers: [Vec<PoissonSeries<Rational>>; 3],
}

impl GaitMonomials {
    fn new(motion: [PoissonSeries<Rational>; 3]) -> Self {
        Self { motion, powers: [0, 1, 2].map(|_| vec![PoissonSeries::one()]) }
    }

    fn power(&mut self, b: usize, k: usize) -> &PoissonSeries<Rational> {
        while self.powers[b].len() <= k {
            let next = self.powers[b].last().map(|p| p.mul(&self.motion[b])).unwrap_or_else(PoissonSeries::one);
            self.powers[b].push(next);
        }
        &self.powers[b][k]
    }

    fn monomial(&mut self, m: usize, i: usize, j: usize) -> PoissonSeries<Rational> {
        let mut out = self.power(0, m).clone();
        for (b, k) in [(1, i), (2, j)] {
            if k > 0 {
                out = out.mul(self.power(b, k));
            }
        }
        out
    }
}

/// The ε-series of f(φ, φ̇, φ̈) under φ = φ0 + ε sin t: f is split by powers of φ̇, φ̈, each part
/// Taylor-expanded in x = φ − φ0 with scalar coefficients, and x^m φ̇^i φ̈^j becomes
/// ε^(m+i+j) sin^m t cos^i t (−sin t)^j.
pub fn angle_input_series<C: ExpansionCoeff>(
    f: &ShapeFunction,
    s0: OperatingAngle,
    n: usize,
) -> Result<SeriesOver<C>, AlgebraError> {
    gait_input_series(f, s0, n, &PoissonSeries::sin(1))
}

/// The ε-series of f(φ, φ̇, φ̈) under φ = φ0 + ε g(t), g a rational trig polynomial (a gait):
/// x^m φ̇^i φ̈^j becomes ε^(m+i+j) g^m ġ^i g̈^j.
pub fn gait_input_series<C: ExpansionCoeff>(
    f: &ShapeFunction,
    s0: OperatingAngle,
    n: usize,
    gait: &PoissonSeries<Rational>,
) -> Result<SeriesOver<C>, AlgebraError> {
    Ok(gait_series(f, s0, n, gait)?.to_series())
}

/// [`gait_input_series`] with each coefficient kept as its pieces: a Taylor coefficient times
/// g^m ġ^i g̈^j ([`GaitSeries`]).
pub(crate) fn gait_series<C: ExpansionCoeff>(
    f: &ShapeFunction,
    s0: OperatingAngle,
    n: usize,
    gait: &PoissonSeries<Rational>,
) -> Result<GaitSeries<C>, AlgebraError> {
    use twistcar_model::{PHIDDOT, PHIDOT};
    let rate = gait.derivative();
    let mut monomials = GaitMonomials::new([gait.clone(), rate.clone(), rate.derivative()]);
    let den = f.rf().denom().clone();
    if den.degree_in(PHIDOT) > 0 || den.degree_in(PHIDDOT) > 0 {
        return Err(AlgebraError::DivisionByZero);
    }
    let mut out = GaitSeries::zero(n);
    for (i, by_rate) in f.rf().numer().coefficients_in(PHIDOT).iter().enumerate() {
        for (j, part) in by_rate.coefficients_in(PHIDDOT).iter().enumerate() {
            if part.is_zero() || i + j > n {
                continue;
            }
            let g = ShapeFunction::new(RationalFunction::new(part.clone(), den.clone()).expect("nonzero"));
            let taylor = taylor_in_x::<C>(&g, s0, n - i - j)?;
            for (m, a) in taylor.coefficients().iter().enumerate() {
                if a.is_zero() || m + i + j > n {
                    continue;
                }
                out.push(m + i + j, a.clone(), monomials.monomial(m, i, j));
            }
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use twistcar_algebra::{rational, Rate, Trig};

    /// A series with several (rate, harmonic) groups and t-powers, symbolic coefficients.
    fn forcing() -> PoissonSeries<FactoredFraction> {
        let c = |text: &str| FactoredFraction::from_rational_function(&text.parse().expect("parses"));
        let mut s = PoissonSeries::zero();
        let decay = Rate::basis(0).expect("a basis rate");
        for (m, n, trig, rate, text) in [
            (0, 0, Trig::Cos, Rate::ZERO, "a/(1 + b)"),
            (2, 0, Trig::Cos, Rate::ZERO, "b^2"),
            (1, 1, Trig::Sin, Rate::ZERO, "1/(a - 2)"),
            (0, 3, Trig::Cos, Rate::ZERO, "a*b"),
            (0, 0, Trig::Cos, decay, "3/(a^2 + 1)"),
            (1, 2, Trig::Sin, decay, "b - a"),
        ] {
            s.add_term(PoissonKey::with_rate(m, n, trig, rate), c(text));
        }
        s
    }

    /// The groups solved on the cores give the whole series' particular solution, at λ = 0
    /// (with a resonant group) and at a symbolic λ.
    #[test]
    fn solving_by_groups_is_solving_the_series() {
        let s = forcing();
        let mu = [FactoredFraction::from_rational_function(&"-a/(1 + b)".parse().expect("parses"))];
        for lambda in [FactoredFraction::zero(), FactoredFraction::from_rational(&rational(-1, 3))] {
            let whole = canonical_all([&EpsSeries::new(vec![s.solve_linear(&lambda, &mu)], 0)]);
            let by_groups = canonical_all([&EpsSeries::new(vec![solve_linear_on_cores(&s, &lambda, &mu)], 0)]);
            assert_eq!(by_groups, whole);
        }
    }

    /// Every coefficient of several series converted at once lands in its own series and key.
    #[test]
    fn canonical_all_is_canonical_of_each() {
        let a = EpsSeries::new(vec![forcing(), PoissonSeries::zero(), forcing().mul(&forcing())], 2);
        let b = EpsSeries::new(vec![PoissonSeries::sin(2).mul_coefficient(&FactoredFraction::one())], 0);
        assert_eq!(canonical_all([&a, &b, &a]), [canonical(&a), canonical(&b), canonical(&a)]);
    }
}
