//! Poisson series in t: finite sums of c · t^j · cos(n t) and c · t^j · sin(n t), optionally
//! times an exponential e^{μ t} whose rate μ = a₁·μ₁ + a₂·μ₂ + … is an integer combination of
//! symbolic basis rates (the distinct eigenvalues of a linearization, say), kept as the
//! multiples (a₁, a₂, …) ([`Rate`], at most [`MAX_RATES`] of them).
//!
//! As in celestial-mechanics series processors (TRIP, Piranha), a term is keyed by its
//! "monomial" (t-power j, harmonic n, trigonometric kind) and products are done by the
//! product-to-sum rules, so the representation stays canonical: one term per key, n ≥ 0,
//! no sin(0·t), no zero coefficients.

use crate::key_sums::KeySums;
use crate::ring::{Field, Rational, Ring, ToF64};
use std::collections::BTreeMap;
use std::fmt;

/// cos or sin.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Trig {
    /// cos(n t).
    Cos,
    /// sin(n t).
    Sin,
}

impl Trig {
    /// "cos" or "sin".
    pub fn name(self) -> &'static str {
        match self {
            Trig::Cos => "cos",
            Trig::Sin => "sin",
        }
    }
}

/// How many basis rates a [`Rate`] can combine: a linearization with more distinct nonzero
/// eigenvalues is refused by its solver. A vehicle's linearization has one eigenvalue per
/// momentum variable and two per torque-driven shape, so eight covers two momenta and three
/// driven shapes; the key stays small (16 bytes of multiples) because every term carries one.
pub const MAX_RATES: usize = 8;

/// The multiples (a₁, …, a_R) of the basis rates in an exponential factor
/// e^{(a₁ μ₁ + … + a_R μ_R) t}: a fixed array, so that keys stay `Copy` and compare
/// lexicographically (μ₁'s multiple first), as the two-rate keys they extend did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Rate([i16; MAX_RATES]);

impl Rate {
    /// No exponential factor: every multiple 0.
    pub const ZERO: Rate = Rate([0; MAX_RATES]);

    /// The basis rate μ_{k+1} itself (multiple 1 at index k), or `None` past [`MAX_RATES`].
    pub fn basis(k: usize) -> Option<Rate> {
        let mut m = [0; MAX_RATES];
        *m.get_mut(k)? = 1;
        Some(Rate(m))
    }

    /// The rate with these leading multiples (the rest 0), or `None` if there are more than
    /// [`MAX_RATES`].
    pub fn from_multiples(multiples: &[i16]) -> Option<Rate> {
        let mut m = [0; MAX_RATES];
        m.get_mut(..multiples.len())?.copy_from_slice(multiples);
        Some(Rate(m))
    }

    /// The multiples, μ₁'s first.
    pub fn multiples(&self) -> &[i16; MAX_RATES] {
        &self.0
    }

    /// Whether every multiple is 0 (no exponential factor).
    pub fn is_zero(&self) -> bool {
        *self == Rate::ZERO
    }

    /// The rate of a product of two exponentials. A multiple beyond i16 would take an
    /// expansion of order 32767, far past every order limit.
    #[must_use]
    pub fn plus(self, o: Rate) -> Rate {
        let mut m = self.0;
        for (a, b) in m.iter_mut().zip(o.0) {
            *a += b;
        }
        Rate(m)
    }

    /// How many leading basis rates the multiples use (the index of the last nonzero one, plus 1).
    pub fn used(&self) -> usize {
        self.0.iter().rposition(|&k| k != 0).map_or(0, |i| i + 1)
    }
}

impl Rate {
    /// a μ₁ + b μ₂ (a `const` form of [`Rate::from_multiples`] for two rates).
    pub const fn from_pair([a, b]: [i16; 2]) -> Rate {
        let mut m = [0; MAX_RATES];
        m[0] = a;
        m[1] = b;
        Rate(m)
    }
}

/// The monomial t^j · trig(n t) · e^{μ t} of a term. `cos(0 t)` is the plain power t^j; the
/// rate is [`Rate::ZERO`] for terms without an exponential.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct PoissonKey {
    /// Power j of t.
    pub t_power: u32,
    /// Harmonic n ≥ 0.
    pub harmonic: u32,
    /// cos or sin (never sin with n = 0).
    pub trig: Trig,
    /// Multiples of the basis rates in the exponential factor.
    pub rate: Rate,
}

impl PoissonKey {
    /// t^j cos(n t) or t^j sin(n t).
    pub fn new(t_power: u32, harmonic: u32, trig: Trig) -> Self {
        Self { t_power, harmonic, trig, rate: Rate::ZERO }
    }
    /// t^j trig(n t) e^{(a₁ μ₁ + a₂ μ₂ + …) t}.
    pub fn with_rate(t_power: u32, harmonic: u32, trig: Trig, rate: Rate) -> Self {
        Self { t_power, harmonic, trig, rate }
    }
    /// Whether the term has an exponential factor.
    pub fn has_rate(&self) -> bool {
        !self.rate.is_zero()
    }
}

/// a₁ μ₁ + a₂ μ₂ + … for basis rate values `mu` (a rate using more basis rates than `mu` has is
/// a bug of the caller: the missing ones count as 0).
pub fn rate_value<C: Ring>(rate: Rate, mu: &[C]) -> C {
    debug_assert!(rate.used() <= mu.len(), "rate {rate:?} with {} basis rates", mu.len());
    let q = |k: i16| Rational::from_integer(k.into());
    let mut acc = C::zero();
    for (k, m) in rate.multiples().iter().zip(mu) {
        if *k != 0 {
            acc = acc.add(&m.scale(&q(*k)));
        }
    }
    acc
}

/// A finite Poisson series with coefficients in `C`.
///
/// ```
/// use twistcar_algebra::{PoissonSeries, Ring, Rational, rational};
/// let s = PoissonSeries::<Rational>::sin(1);
/// // sin² t = 1/2 − cos(2t)/2, and its integral from 0.
/// let s2 = s.mul(&s);
/// assert_eq!(s2.mean(), rational(1, 2));
/// let i = s2.integrate();
/// assert_eq!(i.secular_part().to_string(), "1/2*t");
/// ```
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct PoissonSeries<C> {
    terms: BTreeMap<PoissonKey, C>,
}

/// The contributions of products of series to each key of their sum, gathered before any
/// key's sum is formed: a sum of products ([`Ring::sum_of_products`]) adds every product's
/// coefficients to one set of sums, instead of forming each product's series and adding those.
struct ProductSums<C> {
    /// Contributions without the ½ of the product-to-sum rules.
    whole: KeySums<PoissonKey, C>,
    /// The others, scaled once per key at the end: one coefficient operation fewer per product.
    halves: KeySums<PoissonKey, C>,
}

impl<C: Ring> ProductSums<C> {
    fn new() -> Self {
        Self { whole: KeySums::new(), halves: KeySums::new() }
    }

    /// Adds the contributions of a · b, each pair of coefficients multiplied by `times`.
    fn add_product<D>(&mut self, a: &PoissonSeries<C>, b: &PoissonSeries<D>, times: impl Fn(&C, &D) -> C) {
        let (whole, halves) = (&mut self.whole, &mut self.halves);
        let add = |sums: &mut KeySums<PoissonKey, C>, key: PoissonKey, c: C, negate: bool| {
            if key.trig != Trig::Sin || key.harmonic != 0 {
                sums.add(key, c, negate);
            }
        };
        let add_ref = |sums: &mut KeySums<PoissonKey, C>, key: PoissonKey, c: &C, negate: bool| {
            if key.trig != Trig::Sin || key.harmonic != 0 {
                sums.add_ref(key, c, negate);
            }
        };
        for (ka, ca) in &a.terms {
            for (kb, cb) in &b.terms {
                let j = ka.t_power + kb.t_power;
                let r = ka.rate.plus(kb.rate);
                let key = |n: u32, trig: Trig| PoissonKey::with_rate(j, n, trig, r);
                let p = times(ca, cb);
                if ka.harmonic == 0 {
                    add(whole, key(kb.harmonic, kb.trig), p, false);
                    continue;
                }
                if kb.harmonic == 0 {
                    add(whole, key(ka.harmonic, ka.trig), p, false);
                    continue;
                }
                let (na, nb) = (ka.harmonic, kb.harmonic);
                let sum = na + nb;
                let (diff, flip) = if na >= nb { (na - nb, false) } else { (nb - na, true) };
                match (ka.trig, kb.trig) {
                    (Trig::Cos, Trig::Cos) => {
                        add_ref(halves, key(diff, Trig::Cos), &p, false);
                        add(halves, key(sum, Trig::Cos), p, false);
                    }
                    (Trig::Sin, Trig::Sin) => {
                        add_ref(halves, key(diff, Trig::Cos), &p, false);
                        add(halves, key(sum, Trig::Cos), p, true);
                    }
                    _ => {
                        // sin x cos y = ½[sin(x+y) + sin(x−y)], x the sine's harmonic; sin(−d) = −sin d.
                        let positive = (ka.trig == Trig::Sin) != flip;
                        add_ref(halves, key(sum, Trig::Sin), &p, false);
                        add(halves, key(diff, Trig::Sin), p, !positive);
                    }
                }
            }
        }
    }

    /// The sum of the products added.
    fn finish(self) -> PoissonSeries<C> {
        let half = Rational::new(1.into(), 2.into());
        let mut out = PoissonSeries::zero();
        let [whole, halves] = KeySums::into_sums_of([self.whole, self.halves]);
        for (k, c) in whole {
            out.add_term(k, c);
        }
        for (k, c) in halves {
            out.add_term(k, c.scale(&half));
        }
        out
    }
}

impl<C: Ring> PoissonSeries<C> {
    /// The product with a series over another coefficient ring, each pair of coefficients
    /// multiplied by `times`: [`Ring::mul`] for two series over `C`, a rational scaling for a
    /// rational trig polynomial ([`PoissonSeries::scaled_by`]).
    pub fn product_with<D>(&self, o: &PoissonSeries<D>, times: impl Fn(&C, &D) -> C) -> Self {
        let mut sums = ProductSums::new();
        sums.add_product(self, o, times);
        sums.finish()
    }

    /// Σ 2·aᵢ·bᵢ over `doubled` plus Σ cⱼ·dⱼ over `once`, as one sum of products
    /// ([`Ring::sum_of_products`]): a square's products of two different factors formed once.
    pub fn sum_of_products_doubling(doubled: &[(&Self, &Self)], once: &[(&Self, &Self)]) -> Self {
        let two = Rational::from_integer(2.into());
        let mut sums = ProductSums::new();
        for (a, b) in doubled {
            sums.add_product(a, b, |x, y| x.mul(y).scale(&two));
        }
        for (a, b) in once {
            sums.add_product(a, b, C::mul);
        }
        sums.finish()
    }

    /// The product with a rational trig polynomial: each coefficient only scaled by rationals, so
    /// no two coefficients of `C` are multiplied.
    pub fn scaled_by(&self, s: &PoissonSeries<Rational>) -> Self {
        self.product_with(s, C::scale)
    }

    /// The constant c.
    pub fn constant(c: C) -> Self {
        Self::term(PoissonKey::new(0, 0, Trig::Cos), c)
    }
    /// c · key.
    pub fn term(key: PoissonKey, c: C) -> Self {
        let mut s = Self { terms: BTreeMap::new() };
        s.add_term(key, c);
        s
    }
    /// cos(n t).
    pub fn cos(n: u32) -> Self {
        Self::term(PoissonKey::new(0, n, Trig::Cos), C::one())
    }
    /// sin(n t) (zero for n = 0).
    pub fn sin(n: u32) -> Self {
        Self::term(PoissonKey::new(0, n, Trig::Sin), C::one())
    }
    /// t^j.
    pub fn t_power(j: u32) -> Self {
        Self::term(PoissonKey::new(j, 0, Trig::Cos), C::one())
    }
    /// Terms in key order.
    pub fn terms(&self) -> impl Iterator<Item = (&PoissonKey, &C)> {
        self.terms.iter()
    }
    /// Number of terms.
    pub fn len(&self) -> usize {
        self.terms.len()
    }
    /// Whether this is zero.
    pub fn is_empty(&self) -> bool {
        self.terms.is_empty()
    }
    /// Coefficient of a key (zero if absent).
    pub fn coefficient(&self, key: &PoissonKey) -> C {
        self.terms.get(key).cloned().unwrap_or_else(C::zero)
    }

    /// Adds c · key in place, keeping the form canonical.
    pub fn add_term(&mut self, key: PoissonKey, c: C) {
        if (key.trig == Trig::Sin && key.harmonic == 0) || c.is_zero() {
            return;
        }
        match self.terms.get_mut(&key) {
            Some(old) => {
                let s = old.add(&c);
                if s.is_zero() {
                    self.terms.remove(&key);
                } else {
                    *old = s;
                }
            }
            None => {
                self.terms.insert(key, c);
            }
        }
    }

    /// Applies `f` to every coefficient.
    pub fn map<D: Ring>(&self, f: impl Fn(&C) -> D) -> PoissonSeries<D> {
        let mut out = PoissonSeries::<D>::zero();
        for (k, c) in &self.terms {
            out.add_term(*k, f(c));
        }
        out
    }

    /// Like [`PoissonSeries::map`] for a fallible `f`.
    pub fn try_map<D: Ring, E>(&self, f: impl Fn(&C) -> Result<D, E>) -> Result<PoissonSeries<D>, E> {
        let mut out = PoissonSeries::<D>::zero();
        for (k, c) in &self.terms {
            out.add_term(*k, f(c)?);
        }
        Ok(out)
    }

    /// Multiplies every coefficient by `c`.
    pub fn mul_coefficient(&self, c: &C) -> Self {
        self.map(|x| x.mul(c))
    }

    /// d/dt of a series without exponential factors (their rates are taken as 0; use
    /// [`PoissonSeries::derivative_with_rates`] otherwise).
    pub fn derivative(&self) -> Self {
        self.derivative_with_rates(&[])
    }

    /// d/dt, with the basis rates' values `mu` for the exponential factors.
    pub fn derivative_with_rates(&self, mu: &[C]) -> Self {
        let mut out = Self::zero();
        for (k, c) in &self.terms {
            if k.t_power > 0 {
                let q = Rational::from_integer(k.t_power.into());
                out.add_term(PoissonKey::with_rate(k.t_power - 1, k.harmonic, k.trig, k.rate), c.scale(&q));
            }
            if k.harmonic > 0 {
                let n = Rational::from_integer(k.harmonic.into());
                match k.trig {
                    Trig::Cos => {
                        out.add_term(PoissonKey::with_rate(k.t_power, k.harmonic, Trig::Sin, k.rate), c.scale(&-n))
                    }
                    Trig::Sin => {
                        out.add_term(PoissonKey::with_rate(k.t_power, k.harmonic, Trig::Cos, k.rate), c.scale(&n))
                    }
                }
            }
            if k.has_rate() {
                out.add_term(*k, c.mul(&rate_value(k.rate, mu)));
            }
        }
        out
    }

    /// ∫₀ᵗ, in closed form (the secular t^(j+1) growth for n = 0 included), of a series without
    /// exponential factors (see [`PoissonSeries::solve_linear`] for those).
    pub fn integrate(&self) -> Self {
        debug_assert!(self.terms.keys().all(|k| !k.has_rate()), "integrate() of a series with exponential factors");
        let mut out = Self::zero();
        for (k, c) in &self.terms {
            for (key, q) in antiderivative(*k).iter() {
                out.add_term(*key, c.scale(q));
            }
        }
        // Subtract the antiderivative's value at 0 (its cos terms without t).
        let at_zero = out
            .terms
            .iter()
            .filter(|(k, _)| k.t_power == 0 && k.trig == Trig::Cos)
            .fold(C::zero(), |a, (_, c)| a.add(c));
        out.add_term(PoissonKey::new(0, 0, Trig::Cos), at_zero.neg());
        out
    }

    /// Mean over one period of the periodic part (the constant term).
    pub fn mean(&self) -> C {
        self.coefficient(&PoissonKey::new(0, 0, Trig::Cos))
    }

    /// Terms with t^j, j ≥ 1, and no exponential factor.
    pub fn secular_part(&self) -> Self {
        self.filter(|k| k.t_power > 0 && !k.has_rate())
    }

    /// Terms without t and without exponential factor (periodic in t).
    pub fn periodic_part(&self) -> Self {
        self.filter(|k| k.t_power == 0 && !k.has_rate())
    }

    /// Terms with an exponential factor (the transients, when the rates are negative).
    pub fn exponential_part(&self) -> Self {
        self.filter(PoissonKey::has_rate)
    }

    /// Terms without an exponential factor.
    pub fn without_exponentials(&self) -> Self {
        self.filter(|k| !k.has_rate())
    }

    fn filter(&self, keep: impl Fn(&PoissonKey) -> bool) -> Self {
        Self { terms: self.terms.iter().filter(|(k, _)| keep(k)).map(|(k, c)| (*k, c.clone())).collect() }
    }

    /// Value at t = 0.
    pub fn at_zero(&self) -> C {
        C::sum_reduced(
            self.terms.iter().filter(|(k, _)| k.t_power == 0 && k.trig == Trig::Cos).map(|(_, c)| c.clone()).collect(),
        )
    }

    /// Largest power of t.
    pub fn max_t_power(&self) -> u32 {
        self.terms.keys().map(|k| k.t_power).max().unwrap_or(0)
    }
    /// Largest harmonic.
    pub fn max_harmonic(&self) -> u32 {
        self.terms.keys().map(|k| k.harmonic).max().unwrap_or(0)
    }
}

impl<C: Ring> PoissonSeries<C> {
    /// LaTeX, with each coefficient rendered by `coeff` (wrapped in parentheses when it is a sum).
    pub fn to_latex(&self, coeff: impl Fn(&C) -> String) -> String {
        if self.terms.is_empty() {
            return "0".into();
        }
        let mut out = String::new();
        for (i, (k, c)) in self.terms.iter().enumerate() {
            let mut text = coeff(c);
            let neg = text.starts_with('-') && !needs_parens(&text[1..]);
            if neg {
                text.remove(0);
            }
            let body = if needs_parens(&text) { format!("\\left({text}\\right)") } else { text };
            let mut factors = Vec::new();
            match k.t_power {
                0 => {}
                1 => factors.push("t".to_string()),
                j => factors.push(format!("t^{{{j}}}")),
            }
            if k.harmonic > 0 {
                let arg = if k.harmonic == 1 { "t".to_string() } else { format!("{} t", k.harmonic) };
                factors.push(format!("\\{}({arg})", k.trig.name()));
            }
            if k.has_rate() {
                factors.push(format!("e^{{{} t}}", rate_text(k.rate, &basis_rate_latex, " ")));
            }
            if i > 0 {
                out.push_str(if neg { " - " } else { " + " });
            } else if neg {
                out.push('-');
            }
            if factors.is_empty() {
                out.push_str(&body);
            } else if body == "1" {
                out.push_str(&factors.join(" "));
            } else {
                out.push_str(&body);
                out.push(' ');
                out.push_str(&factors.join(" "));
            }
        }
        out
    }
}

impl<C: Ring + ToF64> PoissonSeries<C> {
    /// Value at t, with coefficients converted to f64 (exponential factors need
    /// [`PoissonSeries::eval_f64_with_rates`]; here their rates count as 0).
    pub fn eval_f64(&self, t: f64) -> f64 {
        self.eval_f64_with_rates(t, &[])
    }

    /// Value at t with the basis rates' values `mu`.
    pub fn eval_f64_with_rates(&self, t: f64, mu: &[f64]) -> f64 {
        self.terms
            .iter()
            .map(|(k, c)| {
                let trig = match k.trig {
                    Trig::Cos => (k.harmonic as f64 * t).cos(),
                    Trig::Sin => (k.harmonic as f64 * t).sin(),
                };
                let exp = if k.has_rate() {
                    let rate: f64 = k.rate.multiples().iter().zip(mu).map(|(&a, m)| f64::from(a) * m).sum();
                    (rate * t).exp()
                } else {
                    1.0
                };
                c.to_f64() * t.powi(k.t_power as i32) * trig * exp
            })
            .sum()
    }
}

/// The terms of an antiderivative: (key, rational factor).
type Antiderivative = std::rc::Rc<Vec<(PoissonKey, Rational)>>;

/// ∫ s^j trig(n s) ds as a list of (key, rational factor), by parts: formed once per key and
/// thread (an expansion integrates the same few hundred keys at every order).
fn antiderivative(k: PoissonKey) -> Antiderivative {
    thread_local! {
        static FORMED: std::cell::RefCell<std::collections::HashMap<PoissonKey, Antiderivative>> =
            std::cell::RefCell::new(std::collections::HashMap::new());
    }
    if let Some(v) = FORMED.with(|f| f.borrow().get(&k).cloned()) {
        return v;
    }
    let v = std::rc::Rc::new(antiderivative_by_parts(k));
    // A bound on what a thread keeps: keys beyond it are formed each time.
    FORMED.with(|f| {
        let mut f = f.borrow_mut();
        if f.len() < 100_000 {
            f.insert(k, v.clone());
        }
    });
    v
}

fn antiderivative_by_parts(k: PoissonKey) -> Vec<(PoissonKey, Rational)> {
    if k.harmonic == 0 {
        return vec![(PoissonKey::new(k.t_power + 1, 0, Trig::Cos), Rational::new(1.into(), (k.t_power + 1).into()))];
    }
    let n = Rational::from_integer(k.harmonic.into());
    // ∫ s^j cos = s^j sin/n − (j/n) ∫ s^(j−1) sin;  ∫ s^j sin = −s^j cos/n + (j/n) ∫ s^(j−1) cos.
    let mut out = Vec::new();
    let (mut j, mut trig, mut factor) = (k.t_power, k.trig, Rational::from_integer(1.into()));
    loop {
        let (other, sign) = match trig {
            Trig::Cos => (Trig::Sin, Rational::from_integer(1.into())),
            Trig::Sin => (Trig::Cos, Rational::from_integer((-1).into())),
        };
        out.push((PoissonKey::new(j, k.harmonic, other), &factor * &sign / &n));
        if j == 0 {
            break;
        }
        factor = -(&factor * &sign) * Rational::from_integer(j.into()) / &n;
        j -= 1;
        trig = other;
    }
    out
}

/// The product is the product-to-sum rule: cos a cos b = ½[cos(a−b) + cos(a+b)],
/// sin a sin b = ½[cos(a−b) − cos(a+b)], sin a cos b = ½[sin(a+b) + sin(a−b)].
impl<C: Ring> Ring for PoissonSeries<C> {
    fn zero() -> Self {
        Self { terms: BTreeMap::new() }
    }
    fn one() -> Self {
        Self::constant(C::one())
    }
    fn is_zero(&self) -> bool {
        self.terms.is_empty()
    }
    fn from_rational(q: &Rational) -> Self {
        Self::constant(C::from_rational(q))
    }
    fn add(&self, o: &Self) -> Self {
        let mut out = self.clone();
        for (k, c) in &o.terms {
            out.add_term(*k, c.clone());
        }
        out
    }
    fn sub(&self, o: &Self) -> Self {
        let mut out = self.clone();
        for (k, c) in &o.terms {
            out.add_term(*k, c.neg());
        }
        out
    }
    fn neg(&self) -> Self {
        Self { terms: self.terms.iter().map(|(k, c)| (*k, c.neg())).collect() }
    }
    fn scale(&self, q: &Rational) -> Self {
        self.map(|c| c.scale(q))
    }
    fn mul(&self, o: &Self) -> Self {
        self.product_with(o, C::mul)
    }
    /// Every product's coefficients added to one set of sums per key.
    fn sum_of_products(pairs: &[(&Self, &Self)]) -> Self {
        let mut sums = ProductSums::new();
        for (a, b) in pairs {
            sums.add_product(a, b, C::mul);
        }
        sums.finish()
    }
    /// Each key's coefficients summed as the coefficient ring prefers ([`Ring::sum_all`] where it
    /// gathers them), no series cloned.
    fn sum_all(items: Vec<Self>) -> Self {
        let mut sums = KeySums::new();
        for item in items {
            for (k, c) in item.terms {
                sums.add(k, c, false);
            }
        }
        let mut out = Self::zero();
        for (k, c) in sums.into_sums() {
            out.add_term(k, c);
        }
        out
    }
}

impl<C: Field> PoissonSeries<C> {
    /// The particular solution y of ẏ = λ y + self in the class of Poisson series, with the
    /// basis rates' values `mu`: for each (rate μ, harmonic n) group,
    /// y = e^{μt} Σ_m t^m (P_m cos nt + Q_m sin nt), the t-powers solved from the highest down
    /// with d = μ − λ: d P_m + n Q_m = c_m − (m+1) P_{m+1}, −n P_m + d Q_m = s_m − (m+1) Q_{m+1}.
    /// Where n = 0 and d is exactly zero (resonance) the solution gains a power of t:
    /// P_{m+1} = c_m / (m + 1). Unique in this class up to the resonant terms' free constant, which is 0.
    ///
    /// ```
    /// use twistcar_algebra::{PoissonSeries, Rational, rational, Ring};
    /// // ẏ = −2 y + sin t: y = (2 sin t − cos t)/5.
    /// let y = PoissonSeries::<Rational>::sin(1).solve_linear(&rational(-2, 1), &[]);
    /// assert_eq!(y.to_string(), "-1/5*cos(t) + 2/5*sin(t)");
    /// // λ = 0 is integration: ẏ = 1 gives t.
    /// let t = PoissonSeries::<Rational>::one().solve_linear(&rational(0, 1), &[]);
    /// assert_eq!(t.to_string(), "t");
    /// ```
    pub fn solve_linear(&self, lambda: &C, mu: &[C]) -> Self {
        let mut groups: BTreeMap<(Rate, u32), u32> = BTreeMap::new();
        for k in self.terms.keys() {
            let top = groups.entry((k.rate, k.harmonic)).or_insert(0);
            *top = (*top).max(k.t_power);
        }
        let mut out = Self::zero();
        for ((rate, n), top) in groups {
            let d = rate_value(rate, mu).sub(lambda);
            let coeff = |m: u32, trig: Trig| self.coefficient(&PoissonKey::with_rate(m, n, trig, rate));
            let key = |m: u32, trig: Trig| PoissonKey::with_rate(m, n, trig, rate);
            if n == 0 && d.is_zero() {
                for m in 0..=top {
                    let q = Rational::new(1.into(), (m + 1).into());
                    out.add_term(key(m + 1, Trig::Cos), coeff(m, Trig::Cos).scale(&q));
                }
                continue;
            }
            let nn = C::from_rational(&Rational::from_integer(n.into()));
            let det_inv = d.mul(&d).add(&nn.mul(&nn)).inv().expect("d^2 + n^2 is nonzero when d or n is");
            let (mut p_next, mut q_next) = (C::zero(), C::zero());
            for m in (0..=top).rev() {
                let up = Rational::from_integer((m + 1).into());
                let rc = coeff(m, Trig::Cos).sub(&p_next.scale(&up));
                let rs = coeff(m, Trig::Sin).sub(&q_next.scale(&up));
                let (p, q) = if n == 0 {
                    (rc.mul(&det_inv).mul(&d), C::zero())
                } else {
                    (d.mul(&rc).sub(&nn.mul(&rs)).mul(&det_inv), nn.mul(&rc).add(&d.mul(&rs)).mul(&det_inv))
                };
                out.add_term(key(m, Trig::Cos), p.clone());
                out.add_term(key(m, Trig::Sin), q.clone());
                (p_next, q_next) = (p, q);
            }
        }
        out
    }

    /// The constant z − P(ż) for this series z, P = [`Self::solve_linear`] with λ = 0: the t⁰
    /// coefficients of the groups that resonate there (harmonic 0, rate value 0 at `mu`), which
    /// the particular solution leaves out.
    ///
    /// ```
    /// use twistcar_algebra::{rational, PoissonKey, PoissonSeries, Rate, Ring, Trig};
    /// // z = 3 + t + cos t + 2 e^{μ₁t} with μ₁ = −1: P(ż) leaves out the 3.
    /// let mu = [rational(-1, 1)];
    /// let decay = PoissonKey::with_rate(0, 0, Trig::Cos, Rate::basis(0).unwrap());
    /// let z = PoissonSeries::constant(rational(3, 1))
    ///     .add(&PoissonSeries::t_power(1))
    ///     .add(&PoissonSeries::cos(1))
    ///     .add(&PoissonSeries::term(decay, rational(2, 1)));
    /// assert_eq!(z.resonant_constant(&mu), rational(3, 1));
    /// let back = z.derivative_with_rates(&mu).solve_linear(&rational(0, 1), &mu);
    /// assert_eq!(back, z.sub(&PoissonSeries::constant(rational(3, 1))));
    /// ```
    pub fn resonant_constant(&self, mu: &[C]) -> C {
        C::sum_reduced(
            self.terms
                .iter()
                .filter(|(k, _)| k.t_power == 0 && k.harmonic == 0 && rate_value(k.rate, mu).is_zero())
                .map(|(_, c)| c.clone())
                .collect(),
        )
    }

    /// ∫₀ᵗ of a series that may have exponential factors, with the basis rates' values `mu`.
    pub fn integrate_with_rates(&self, mu: &[C]) -> Self {
        let y = self.solve_linear(&C::zero(), mu);
        let c = y.at_zero();
        y.sub(&Self::constant(c))
    }
}

impl<C: Field> Field for PoissonSeries<C> {
    /// Only nonzero constants are invertible.
    fn inv(&self) -> Option<Self> {
        match self.terms.iter().next() {
            Some((k, c)) if self.terms.len() == 1 && k.t_power == 0 && k.harmonic == 0 => c.inv().map(Self::constant),
            _ => None,
        }
    }
}

impl<C: Ring + fmt::Display> fmt::Display for PoissonSeries<C> {
    /// In the parser's syntax with `t`, `sin` and `cos`, e.g. `1/2*t - 1/4*sin(2*t)`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.terms.is_empty() {
            return f.write_str("0");
        }
        for (i, (k, c)) in self.terms.iter().enumerate() {
            let mut factors: Vec<String> = Vec::new();
            if k.t_power == 1 {
                factors.push("t".into());
            } else if k.t_power > 1 {
                factors.push(format!("t^{}", k.t_power));
            }
            if k.harmonic > 0 {
                let arg = if k.harmonic == 1 { "t".to_string() } else { format!("{}*t", k.harmonic) };
                factors.push(format!("{}({arg})", k.trig.name()));
            }
            if k.has_rate() {
                let r = rate_text(k.rate, &basis_rate_name, "*");
                factors.push(if r.contains(['+', '-']) { format!("exp(({r})*t)") } else { format!("exp({r}*t)") });
            }
            let text = c.to_string();
            let (neg, body) = match text.strip_prefix('-') {
                Some(rest) if !needs_parens(rest) => (true, rest.to_string()),
                _ => (false, text.clone()),
            };
            let coeff = if needs_parens(&body) { format!("({body})") } else { body };
            if i > 0 {
                f.write_str(if neg { " - " } else { " + " })?;
            } else if neg {
                f.write_str("-")?;
            }
            if factors.is_empty() {
                f.write_str(&coeff)?;
            } else if coeff == "1" {
                f.write_str(&factors.join("*"))?;
            } else {
                write!(f, "{coeff}*{}", factors.join("*"))?;
            }
        }
        Ok(())
    }
}

/// `mu1`, `mu2`, …: the name of the basis rate of index i in text outputs and generated code.
pub fn basis_rate_name(i: usize) -> String {
    format!("mu{}", i + 1)
}

/// `\mu_1`, `\mu_2`, …: its LaTeX (braced from μ₁₀ on).
pub fn basis_rate_latex(i: usize) -> String {
    match i + 1 {
        n @ 0..=9 => format!("\\mu_{n}"),
        n => format!("\\mu_{{{n}}}"),
    }
}

/// a₁·μ₁ + a₂·μ₂ + … as text, `name(i)` naming the basis rate of index i, with the given
/// multiplication sign.
pub fn rate_text(rate: Rate, name: &dyn Fn(usize) -> String, times: &str) -> String {
    let mut out = String::new();
    for (i, k) in rate.multiples().iter().enumerate() {
        if *k == 0 {
            continue;
        }
        let name = name(i);
        let sign = if *k < 0 {
            "-"
        } else if out.is_empty() {
            ""
        } else {
            "+"
        };
        let body = if k.abs() == 1 { name.to_string() } else { format!("{}{times}{name}", k.abs()) };
        out.push_str(sign);
        out.push_str(&body);
    }
    if out.is_empty() {
        "0".into()
    } else {
        out
    }
}

/// Whether a coefficient's text must be parenthesized before `*`.
fn needs_parens(s: &str) -> bool {
    let mut depth = 0i32;
    for (i, ch) in s.char_indices() {
        match ch {
            '(' | '{' => depth += 1,
            ')' | '}' => depth -= 1,
            '+' | '-' if depth == 0 && i > 0 => return true,
            _ => {}
        }
    }
    false
}
