//! Rational functions whose denominators are products of powers of registered factors.
//!
//! In perturbation expansions every denominator is a product of a few known factors (such as
//! 1 − α, α, β), so sums need no GCD: raise both operands to common factor exponents and add
//! numerators. [`FactoredFraction`] does that over a process-wide factor base; it converts to a
//! canonical [`RationalFunction`] when the computation is done.

use crate::gcd::display_factors;
use crate::poly::Polynomial;
use crate::ratfun::RationalFunction;
use crate::ring::{Field, Rational, Ring, ToF64};
use std::collections::HashMap;
use std::sync::{OnceLock, RwLock};

struct FactorBase {
    factors: Vec<Polynomial>,
    powers: HashMap<(usize, u32), Polynomial>,
}

fn base() -> &'static RwLock<FactorBase> {
    static BASE: OnceLock<RwLock<FactorBase>> = OnceLock::new();
    BASE.get_or_init(|| RwLock::new(FactorBase { factors: Vec::new(), powers: HashMap::new() }))
}

/// The id of a normalized factor, registering it if new.
fn factor_id(f: &Polynomial) -> usize {
    if let Some(i) = base().read().expect("lock").factors.iter().position(|g| g == f) {
        return i;
    }
    let mut b = base().write().expect("lock");
    if let Some(i) = b.factors.iter().position(|g| g == f) {
        return i;
    }
    b.factors.push(f.clone());
    b.factors.len() - 1
}

fn factor(i: usize) -> Polynomial {
    base().read().expect("lock").factors[i].clone()
}

fn factor_power(i: usize, e: u32) -> Polynomial {
    if e == 0 {
        return Polynomial::one();
    }
    if let Some(p) = base().read().expect("lock").powers.get(&(i, e)) {
        return p.clone();
    }
    let p = factor(i).pow(e);
    base().write().expect("lock").powers.insert((i, e), p.clone());
    p
}

/// num / Π factor(i)^e, with (i, e) sorted by i and e > 0.
#[derive(Clone, Debug)]
pub struct FactoredFraction {
    num: Polynomial,
    den: Vec<(usize, u32)>,
}

/// Whether `f` divides `p`, cheaply where possible: a single variable by its minimal exponent,
/// a factor linear in some variable by substituting its root, otherwise by exact division.
fn divides(p: &Polynomial, f: &Polynomial) -> Option<Polynomial> {
    if f.len() == 1 {
        return p.div_exact(f);
    }
    if let Some(v) = f.variables().iter().find(|v| f.degree_in(v) == 1) {
        let c = f.coefficients_in(v);
        if let (Some(a), Some(b)) = (c[1].as_constant(), c[0].as_constant()) {
            // Root v = −b/a: p vanishes there identically iff f divides p.
            if !p.vanishes_at(v, &(-b / a)) {
                return None;
            }
        }
    }
    p.div_exact(f)
}

impl FactoredFraction {
    /// Without cancellation: partial sums (inside series products) rarely cancel, so
    /// cancellation is left to [`FactoredFraction::tidy`].
    fn new(num: Polynomial, den: Vec<(usize, u32)>) -> Self {
        if num.is_zero() {
            return Self { num, den: vec![] };
        }
        Self { num, den }
    }

    /// The same value with every denominator factor that divides the numerator cancelled.
    pub fn tidy(&self) -> Self {
        let mut s = self.clone();
        s.cancel();
        s
    }

    /// Divides out factors of the denominator that divide the numerator.
    fn cancel(&mut self) {
        for k in 0..self.den.len() {
            let (i, mut e) = self.den[k];
            let f = factor(i);
            while e > 0 {
                match divides(&self.num, &f) {
                    Some(q) => {
                        self.num = q;
                        e -= 1;
                    }
                    None => break,
                }
            }
            self.den[k].1 = e;
        }
        self.den.retain(|(_, e)| *e > 0);
    }

    /// A polynomial.
    pub fn from_polynomial(p: Polynomial) -> Self {
        Self { num: p, den: vec![] }
    }

    /// From a rational function: its denominator's factors join the base.
    pub fn from_rational_function(r: &RationalFunction) -> Self {
        if r.is_polynomial() {
            let c = r.denom().as_constant().expect("constant denominator");
            return Self::from_polynomial(r.numer().scale(&c.recip()));
        }
        let (c, fs) = display_factors(r.denom());
        let mut den: Vec<(usize, u32)> = fs.iter().map(|(f, e)| (factor_id(f), *e)).collect();
        den.sort();
        Self::new(r.numer().scale(&c.recip()), merge(den)).tidy()
    }

    fn den_poly(&self) -> Polynomial {
        self.den.iter().fold(Polynomial::one(), |acc, (i, e)| &acc * &factor_power(*i, *e))
    }

    /// The canonical rational function.
    pub fn to_rational_function(&self) -> RationalFunction {
        RationalFunction::new(self.num.clone(), self.den_poly()).expect("nonzero denominator")
    }
}

fn merge(mut den: Vec<(usize, u32)>) -> Vec<(usize, u32)> {
    den.sort();
    let mut out: Vec<(usize, u32)> = Vec::new();
    for (i, e) in den {
        match out.last_mut() {
            Some((j, f)) if *j == i => *f += e,
            _ => out.push((i, e)),
        }
    }
    out
}

impl PartialEq for FactoredFraction {
    fn eq(&self, other: &Self) -> bool {
        if self.den == other.den {
            return self.num == other.num;
        }
        (&self.num * &other.den_poly()) == (&other.num * &self.den_poly())
    }
}

impl Ring for FactoredFraction {
    fn zero() -> Self {
        Self { num: Polynomial::zero(), den: vec![] }
    }
    fn one() -> Self {
        Self::from_polynomial(Polynomial::one())
    }
    fn is_zero(&self) -> bool {
        self.num.is_zero()
    }
    fn from_rational(q: &Rational) -> Self {
        Self::from_polynomial(Polynomial::constant(q.clone()))
    }
    fn add(&self, o: &Self) -> Self {
        if o.is_zero() {
            return self.clone();
        }
        if self.is_zero() {
            return o.clone();
        }
        if self.den == o.den {
            return Self::new(&self.num + &o.num, self.den.clone());
        }
        // Common exponents: the maximum of each factor's.
        let mut all: Vec<usize> = self.den.iter().chain(&o.den).map(|(i, _)| *i).collect();
        all.sort();
        all.dedup();
        let exp = |d: &[(usize, u32)], i: usize| d.iter().find(|(j, _)| *j == i).map_or(0, |(_, e)| *e);
        let mut a = self.num.clone();
        let mut b = o.num.clone();
        let mut den = Vec::new();
        for i in all {
            let (ea, eb) = (exp(&self.den, i), exp(&o.den, i));
            let m = ea.max(eb);
            if m > ea {
                a = &a * &factor_power(i, m - ea);
            }
            if m > eb {
                b = &b * &factor_power(i, m - eb);
            }
            den.push((i, m));
        }
        Self::new(&a + &b, den)
    }
    fn sub(&self, o: &Self) -> Self {
        self.add(&o.neg())
    }
    fn mul(&self, o: &Self) -> Self {
        if self.is_zero() || o.is_zero() {
            return Self::zero();
        }
        let num = &self.num * &o.num;
        if self.den.is_empty() || o.den.is_empty() {
            // Cancellation needs a factor of one denominator in the other numerator.
            let den = if self.den.is_empty() { o.den.clone() } else { self.den.clone() };
            return Self::new(num, den);
        }
        Self::new(num, merge(self.den.iter().chain(&o.den).copied().collect()))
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

impl Field for FactoredFraction {
    /// The numerator's factors join the base.
    fn inv(&self) -> Option<Self> {
        if self.num.is_zero() {
            return None;
        }
        let (c, fs) = display_factors(&self.num);
        let den: Vec<(usize, u32)> = fs.iter().map(|(f, e)| (factor_id(f), *e)).collect();
        Some(Self::new(self.den_poly().scale(&c.recip()), merge(den)).tidy())
    }
}

impl ToF64 for FactoredFraction {
    fn to_f64(&self) -> f64 {
        self.to_rational_function().to_f64()
    }
}
