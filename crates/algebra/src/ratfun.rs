//! Rational functions over ℚ, always in lowest terms.

use crate::display::display_factors;
use crate::gcd::gcd;
use crate::poly::{forward_ops, Polynomial};
use crate::ring::{Field, Rational, Ring, ToF64};
use std::collections::HashMap;
use std::fmt;

/// An error of exact arithmetic or evaluation.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum AlgebraError {
    /// Division by a polynomial that is identically zero.
    DivisionByZero,
    /// Evaluation where a denominator factor vanishes; names the factor.
    VanishingDenominator {
        /// The factor, in the algebra's syntax.
        factor: String,
    },
    /// Evaluation without a value for this variable.
    MissingValue {
        /// The variable's name.
        variable: String,
    },
    /// A Taylor composition (sin, cos, exp, 1/(1+x)) of a series with a constant term.
    NonzeroConstantTerm,
    /// A Taylor composition of an untruncated series would never end.
    InfiniteSeries,
}

impl fmt::Display for AlgebraError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::DivisionByZero => f.write_str("division by zero (the divisor is identically zero)"),
            Self::VanishingDenominator { factor } => {
                write!(f, "the denominator factor {factor} vanishes at this point")
            }
            Self::MissingValue { variable } => write!(f, "no value given for {variable}"),
            Self::NonzeroConstantTerm => {
                f.write_str("the series has a constant term (compose only series without one)")
            }
            Self::InfiniteSeries => f.write_str("the series is not truncated, so its Taylor composition is infinite"),
        }
    }
}

impl std::error::Error for AlgebraError {}

/// A quotient of polynomials in lowest terms with a normalized denominator: coprime integer
/// coefficients and a positive leading coefficient. Equal values have equal representations,
/// so they print identically.
///
/// ```
/// use twistcar_algebra::RationalFunction;
/// let r: RationalFunction = "(alpha^2-beta^2)/(alpha-beta)".parse().unwrap();
/// assert_eq!(r.to_string(), "alpha + beta");
/// ```
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct RationalFunction {
    num: Polynomial,
    den: Polynomial,
}

impl RationalFunction {
    /// num / den in lowest terms; an error if `den` is identically zero.
    pub fn new(num: Polynomial, den: Polynomial) -> Result<Self, AlgebraError> {
        if den.is_zero() {
            return Err(AlgebraError::DivisionByZero);
        }
        Ok(Self::reduce(num, den))
    }

    fn reduce(num: Polynomial, den: Polynomial) -> Self {
        if num.is_zero() {
            return Self::zero();
        }
        if let Some(c) = den.as_constant() {
            return Self { num: num.scale(&c.recip()), den: Polynomial::one() };
        }
        let g = gcd(&num, &den);
        let (num, den) = if g.is_constant() {
            (num, den)
        } else {
            (num.div_exact(&g).expect("gcd divides"), den.div_exact(&g).expect("gcd divides"))
        };
        Self::normalize_unit(num, den)
    }

    /// Moves the denominator's rational unit into the numerator (num, den already coprime).
    fn normalize_unit(num: Polynomial, den: Polynomial) -> Self {
        let (c, den) = den.rational_primitive();
        Self { num: num.scale(&c.recip()), den }
    }

    /// num / den for coprime parts with den already normalized (integer, primitive, positive
    /// leading coefficient). Neither is checked.
    pub(crate) fn from_normalized_parts(num: Polynomial, den: Polynomial) -> Self {
        if num.is_zero() {
            return <Self as Ring>::zero();
        }
        Self { num, den }
    }

    /// A polynomial as a rational function.
    pub fn from_polynomial(p: Polynomial) -> Self {
        Self { num: p, den: Polynomial::one() }
    }
    /// A constant.
    pub fn constant(c: Rational) -> Self {
        Self::from_polynomial(Polynomial::constant(c))
    }
    /// The variable `name`.
    pub fn var(name: &str) -> Self {
        Self::from_polynomial(Polynomial::var(name))
    }
    /// The numerator.
    pub fn numer(&self) -> &Polynomial {
        &self.num
    }
    /// The (normalized) denominator.
    pub fn denom(&self) -> &Polynomial {
        &self.den
    }
    /// Whether this is zero.
    pub fn is_zero(&self) -> bool {
        self.num.is_zero()
    }
    /// The value if this is a constant.
    pub fn as_constant(&self) -> Option<Rational> {
        if self.den.is_constant() {
            self.num.as_constant()
        } else {
            None
        }
    }
    /// Whether the denominator is 1.
    pub fn is_polynomial(&self) -> bool {
        self.den.is_constant()
    }
    /// Variables of numerator and denominator, sorted.
    pub fn variables(&self) -> Vec<String> {
        let mut v: Vec<String> = self.num.variables().iter().chain(self.den.variables()).cloned().collect();
        v.sort();
        v.dedup();
        v
    }

    /// self / other; an error if `other` is zero.
    pub fn checked_div(&self, other: &Self) -> Result<Self, AlgebraError> {
        let inv = other.inv().ok_or(AlgebraError::DivisionByZero)?;
        Ok(self.mul(&inv))
    }

    /// self^n for any integer n (n < 0 needs self ≠ 0).
    pub fn powi(&self, n: i64) -> Result<Self, AlgebraError> {
        let base = if n < 0 { self.inv().ok_or(AlgebraError::DivisionByZero)? } else { self.clone() };
        let e = u32::try_from(n.unsigned_abs()).map_err(|_| AlgebraError::DivisionByZero)?;
        // Powers of coprime parts stay coprime.
        Ok(Self { num: base.num.pow(e), den: base.den.pow(e) })
    }

    /// The exact square root with a positive rational unit, where one exists in ℚ(…): every
    /// square-free factor of numerator and denominator has even multiplicity and the unit is the
    /// square of a rational. `None` otherwise (the root is then not a rational function).
    ///
    /// ```
    /// use twistcar_algebra::RationalFunction;
    /// let r: RationalFunction = "4*(1-alpha)^2/(9*beta^4)".parse().unwrap();
    /// let s = r.sqrt().unwrap();
    /// assert_eq!(s.to_string(), "-2*(1 - alpha)/(3*beta^2)");
    /// assert!("alpha".parse::<RationalFunction>().unwrap().sqrt().is_none());
    /// ```
    pub fn sqrt(&self) -> Option<Self> {
        if self.is_zero() {
            return Some(Self::zero());
        }
        let root = |p: &Polynomial| -> Option<(Rational, Polynomial)> {
            let (c, factors) = crate::gcd::square_free(p);
            let mut out = Polynomial::one();
            for (f, e) in factors {
                if e % 2 == 1 {
                    return None;
                }
                out = &out * &f.pow(e / 2);
            }
            Some((c, out))
        };
        let (cn, pn) = root(&self.num)?;
        let (cd, pd) = root(&self.den)?;
        let c = cn / cd;
        if c < Rational::from_integer(0.into()) {
            return None;
        }
        let (n, d) = (c.numer().sqrt(), c.denom().sqrt());
        if &(&n * &n) != c.numer() || &(&d * &d) != c.denom() {
            return None;
        }
        Self::new(pn.scale(&Rational::new(n, d)), pd).ok()
    }

    /// ∂/∂var.
    pub fn derivative(&self, var: &str) -> Self {
        let dn = self.num.derivative(var);
        let dd = self.den.derivative(var);
        if dd.is_zero() {
            return Self::reduce(dn, self.den.clone());
        }
        Self::reduce(&(&dn * &self.den) - &(&self.num * &dd), self.den.pow(2))
    }

    /// Replaces `var` by `value`; an error if the result's denominator vanishes identically.
    pub fn substitute(&self, var: &str, value: &RationalFunction) -> Result<Self, AlgebraError> {
        let sub = |p: &Polynomial| -> Self {
            let coeffs = p.coefficients_in(var);
            let mut acc = Self::zero();
            for c in coeffs.iter().rev() {
                acc = acc.mul(value).add(&Self::from_polynomial(c.clone()));
            }
            acc
        };
        sub(&self.num).checked_div(&sub(&self.den))
    }

    /// Replaces several variables by rationals, keeping the rest symbolic.
    pub fn partial_eval(&self, point: &HashMap<String, Rational>) -> Result<Self, AlgebraError> {
        let den = self.den.partial_eval(point);
        if den.is_zero() {
            return Err(self.vanishing_factor(point));
        }
        Self::new(self.num.partial_eval(point), den)
    }

    fn vanishing_factor(&self, point: &HashMap<String, Rational>) -> AlgebraError {
        let (_, factors) = display_factors(&self.den);
        let factor = factors
            .iter()
            .find(|(f, _)| f.partial_eval(point).is_zero())
            .map(|(f, _)| crate::print::polynomial_text(f))
            .unwrap_or_else(|| crate::print::polynomial_text(&self.den));
        AlgebraError::VanishingDenominator { factor }
    }

    /// Value at exact rationals; names a vanishing denominator factor or a missing variable.
    pub fn eval_rational(&self, point: &HashMap<String, Rational>) -> Result<Rational, AlgebraError> {
        let d = self.den.eval_rational(point)?;
        if d.is_zero() {
            return Err(self.vanishing_factor(point));
        }
        Ok(self.num.eval_rational(point)? / d)
    }

    /// Value at floats (a NaN-free error where the denominator is exactly zero).
    pub fn eval_f64(&self, point: &HashMap<String, f64>) -> Result<f64, AlgebraError> {
        let d = self.den.eval_f64(point)?;
        if d == 0.0 {
            return Err(AlgebraError::VanishingDenominator { factor: crate::print::polynomial_text(&self.den) });
        }
        Ok(self.num.eval_f64(point)? / d)
    }
}

impl Ring for RationalFunction {
    fn zero() -> Self {
        Self { num: Polynomial::zero(), den: Polynomial::one() }
    }
    fn one() -> Self {
        Self { num: Polynomial::one(), den: Polynomial::one() }
    }
    fn is_zero(&self) -> bool {
        self.num.is_zero()
    }
    fn from_rational(q: &Rational) -> Self {
        Self::constant(q.clone())
    }
    fn add(&self, o: &Self) -> Self {
        if o.is_zero() {
            return self.clone();
        }
        if self.is_zero() {
            return o.clone();
        }
        if self.den == o.den {
            if self.den.is_constant() {
                return Self::from_polynomial(&self.num + &o.num);
            }
            return Self::reduce(&self.num + &o.num, self.den.clone());
        }
        // Henrici: with g = gcd(b, d), a/b + c/d = (a·d' + c·b') / (b'·d'·g), and only g can
        // share factors with the new numerator.
        let g = gcd(&self.den, &o.den);
        let b1 = self.den.div_exact(&g).expect("gcd divides");
        let d1 = o.den.div_exact(&g).expect("gcd divides");
        let num = &(&self.num * &d1) + &(&o.num * &b1);
        if num.is_zero() {
            return Self::zero();
        }
        let den = &(&b1 * &d1) * &g;
        if g.is_constant() {
            return Self::normalize_unit(num, den);
        }
        let g2 = gcd(&num, &g);
        if g2.is_constant() {
            Self::normalize_unit(num, den)
        } else {
            Self::normalize_unit(num.div_exact(&g2).expect("divides"), den.div_exact(&g2).expect("divides"))
        }
    }
    fn sub(&self, o: &Self) -> Self {
        self.add(&o.neg())
    }
    fn mul(&self, o: &Self) -> Self {
        if self.is_zero() || o.is_zero() {
            return Self::zero();
        }
        if self.den.is_constant() && o.den.is_constant() {
            return Self::from_polynomial(&self.num * &o.num);
        }
        // Cross-cancel: (a/b)(c/d) with g1 = gcd(a, d), g2 = gcd(c, b).
        let cancel = |x: &Polynomial, y: &Polynomial| -> (Polynomial, Polynomial) {
            if x.is_constant() || y.is_constant() {
                return (x.clone(), y.clone());
            }
            let g = gcd(x, y);
            if g.is_constant() {
                (x.clone(), y.clone())
            } else {
                (x.div_exact(&g).expect("divides"), y.div_exact(&g).expect("divides"))
            }
        };
        let (a, d) = cancel(&self.num, &o.den);
        let (c, b) = cancel(&o.num, &self.den);
        Self::normalize_unit(&a * &c, &b * &d)
    }
    fn neg(&self) -> Self {
        Self { num: self.num.neg(), den: self.den.clone() }
    }
    fn scale(&self, q: &Rational) -> Self {
        if q.is_zero() {
            return Self::zero();
        }
        Self { num: self.num.scale(q), den: self.den.clone() }
    }
}

impl Field for RationalFunction {
    fn inv(&self) -> Option<Self> {
        if self.num.is_zero() {
            return None;
        }
        Some(Self::normalize_unit(self.den.clone(), self.num.clone()))
    }
}

impl ToF64 for RationalFunction {
    fn to_f64(&self) -> f64 {
        self.as_constant().map(|c| crate::ring::rational_to_f64(&c)).unwrap_or(f64::NAN)
    }
}

impl From<Polynomial> for RationalFunction {
    fn from(p: Polynomial) -> Self {
        Self::from_polynomial(p)
    }
}

impl From<Rational> for RationalFunction {
    fn from(q: Rational) -> Self {
        Self::constant(q)
    }
}

forward_ops!(RationalFunction);

impl RationalFunction {
    /// 1 (shorthand for [`Ring::one`]).
    pub fn one() -> Self {
        <Self as Ring>::one()
    }
    /// 0 (shorthand for [`Ring::zero`]).
    pub fn zero() -> Self {
        <Self as Ring>::zero()
    }
}
