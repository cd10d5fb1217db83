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
    /// The function of x = φ − φ0 that f(φ) is, given cos φ0 and sin φ0 (any functions of the
    /// parameters): cos φ ↦ cos φ0 cos x − sin φ0 sin x, sin φ ↦ sin φ0 cos x + cos φ0 sin x, with x
    /// named φ again. A ring map that commutes with d/dφ, so shifting a reduction's functions is
    /// the reduction of the shifted model.
    pub fn shifted(&self, cos0: &RationalFunction, sin0: &RationalFunction) -> Result<Self, AlgebraError> {
        // Fresh names (no expression can contain '#') for cos x, sin x while both are replaced.
        let (cx, sx) = ("cos_phi#x", "sin_phi#x");
        let (c, s) = (RationalFunction::var(cx), RationalFunction::var(sx));
        let r = self.0.substitute(COS, &cos0.mul(&c).sub(&sin0.mul(&s)))?;
        let r = r.substitute(SIN, &sin0.mul(&c).add(&cos0.mul(&s)))?;
        let back: std::collections::HashMap<String, String> =
            [(cx.to_string(), COS.to_string()), (sx.to_string(), SIN.to_string())].into();
        Ok(Self::new(RationalFunction::new(r.numer().rename(&back), r.denom().rename(&back))?))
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

#[cfg(test)]
mod tests {
    use super::*;
    use twistcar_algebra::rational;

    fn constant(p: i64, q: i64) -> RationalFunction {
        RationalFunction::constant(rational(p, q))
    }

    #[test]
    fn shifting_is_the_addition_theorem_composes_and_commutes_with_the_derivative() {
        let f = ShapeFunction::parse("(alpha - cos_phi) * sin_phi / (2 - beta * cos_phi)").unwrap();
        // By pi/2: cos phi -> -sin x, sin phi -> cos x.
        let quarter = f.shifted(&constant(0, 1), &constant(1, 1)).unwrap();
        assert_eq!(quarter, ShapeFunction::parse("(alpha + sin_phi) * cos_phi / (2 + beta * sin_phi)").unwrap());
        // atan2(4, 3) twice is atan2(24, -7).
        let (c, s) = (constant(3, 5), constant(4, 5));
        let twice = f.shifted(&c, &s).unwrap().shifted(&c, &s).unwrap();
        assert_eq!(twice, f.shifted(&constant(-7, 25), &constant(24, 25)).unwrap());
        // d/dphi of the shifted function is the shifted derivative.
        assert_eq!(f.shifted(&c, &s).unwrap().d_dphi(), f.d_dphi().shifted(&c, &s).unwrap());
    }
}
