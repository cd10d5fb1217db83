//! Functions of the shape angle φ: rational functions in c = cos φ, s = sin φ (and any other
//! variables) in a canonical form modulo s² + c² = 1.

use twistcar_algebra::{AlgebraError, Field, Polynomial, RationalFunction, Ring};

/// Variable name of cos φ.
pub const COS: &str = "cos_phi";
/// Variable name of sin φ.
pub const SIN: &str = "sin_phi";

/// Rewrites s² as 1 − c², so the result has degree ≤ 1 in s.
pub fn trig_reduce(p: &Polynomial) -> Polynomial {
    trig_reduce_in(p, COS, SIN)
}

/// [`trig_reduce`] for the cosine and sine variables of any shape angle.
pub fn trig_reduce_in(p: &Polynomial, cos: &str, sin: &str) -> Polynomial {
    if p.degree_in(sin) < 2 {
        return p.clone();
    }
    let coeffs = p.coefficients_in(sin);
    let one_minus_c2 = &Polynomial::one() - &Polynomial::var(cos).pow(2);
    let s = Polynomial::var(sin);
    let mut out = Polynomial::zero();
    for (k, ck) in coeffs.iter().enumerate() {
        let k = k as u32;
        let term = &(ck * &one_minus_c2.pow(k / 2)) * &s.pow(k % 2);
        out = &out + &term;
    }
    out
}

/// An element of ℚ(…)(c)\[s\]/(s² + c² − 1) in canonical form: denominator free of s, numerator of
/// degree ≤ 1 in s, lowest terms. Equal functions of φ have equal representations.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct ShapeFunction(RationalFunction);

impl ShapeFunction {
    /// Canonical form of a rational function in c, s.
    pub fn new(r: RationalFunction) -> Self {
        let num = trig_reduce(r.numer());
        let den = trig_reduce(r.denom());
        if den.degree_in(SIN) == 0 {
            return Self(RationalFunction::new(num, den).expect("nonzero denominator"));
        }
        // Multiply by the conjugate: (d0 + s d1)(d0 − s d1) = d0² − (1 − c²) d1².
        let parts = den.coefficients_in(SIN);
        let s = Polynomial::var(SIN);
        let conj = &parts[0] - &(&parts[1] * &s);
        let num = trig_reduce(&(&num * &conj));
        let den = trig_reduce(&(&den * &conj));
        Self(RationalFunction::new(num, den).expect("a nonzero function has a nonzero norm"))
    }
    /// A polynomial in c, s and other variables.
    pub fn poly(p: Polynomial) -> Self {
        Self::new(RationalFunction::from_polynomial(p))
    }
    /// Parses the algebra's syntax (with `cos_phi`, `sin_phi` as variables).
    pub fn parse(text: &str) -> Result<Self, twistcar_algebra::ParseError> {
        Ok(Self::new(text.parse()?))
    }
    /// The variable `name` (a velocity, a rate, a parameter).
    pub fn var(name: &str) -> Self {
        Self::poly(Polynomial::var(name))
    }
    /// A rational constant.
    pub fn constant(q: twistcar_algebra::Rational) -> Self {
        Self::poly(Polynomial::constant(q))
    }
    /// The canonical rational function.
    pub fn rf(&self) -> &RationalFunction {
        &self.0
    }
    /// The function with some parameters (never c, s) given values.
    pub fn at_parameters(
        &self,
        point: &std::collections::HashMap<String, twistcar_algebra::Rational>,
    ) -> Result<Self, twistcar_algebra::AlgebraError> {
        debug_assert!(!point.contains_key(COS) && !point.contains_key(SIN));
        Ok(Self::new(self.0.partial_eval(point)?))
    }
    /// Whether this is zero.
    pub fn is_zero(&self) -> bool {
        self.0.is_zero()
    }
    /// self + o.
    pub fn add(&self, o: &Self) -> Self {
        Self::new(self.0.add(&o.0))
    }
    /// self − o.
    pub fn sub(&self, o: &Self) -> Self {
        Self::new(self.0.sub(&o.0))
    }
    /// self · o.
    pub fn mul(&self, o: &Self) -> Self {
        Self::new(self.0.mul(&o.0))
    }
    /// −self.
    pub fn neg(&self) -> Self {
        Self(self.0.neg())
    }
    /// self / o.
    pub fn div(&self, o: &Self) -> Result<Self, AlgebraError> {
        let inv = o.0.inv().ok_or(AlgebraError::DivisionByZero)?;
        Ok(Self::new(self.0.mul(&inv)))
    }
    /// d/dφ, with dc/dφ = −s and ds/dφ = c.
    pub fn d_dphi(&self) -> Self {
        let c = RationalFunction::var(COS);
        let s = RationalFunction::var(SIN);
        let d = self.0.derivative(COS).mul(&s.neg()).add(&self.0.derivative(SIN).mul(&c));
        Self::new(d)
    }
    /// ∂/∂ of another variable.
    pub fn partial(&self, var: &str) -> Self {
        Self::new(self.0.derivative(var))
    }
    /// The coefficient of Π var^exp when the numerator is read as a polynomial in those
    /// variables (the denominator must be free of them).
    pub fn coefficient(&self, monomial: &[(&str, u32)]) -> Self {
        let mut p = self.0.numer().clone();
        for (v, e) in monomial {
            let cs = p.coefficients_in(v);
            p = cs.get(*e as usize).cloned().unwrap_or_else(Polynomial::zero);
        }
        // Remaining powers of the listed variables (exponent 0 requested) are excluded.
        Self::new(RationalFunction::new(p, self.0.denom().clone()).expect("nonzero"))
    }
}

impl std::fmt::Display for ShapeFunction {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self.0.fmt(f)
    }
}
