//! Sparse multivariate polynomials over ℚ in named variables.

use crate::ratfun::AlgebraError;
use crate::ring::{rational_to_f64, Rational};
use num_bigint::BigInt;
use num_integer::Integer;
use num_traits::{One, Signed, Zero};
use std::cmp::Ordering;
use std::collections::HashMap;
use std::sync::Arc;

/// Exponents of one monomial, one per variable of the owning polynomial.
pub(crate) type Exponents = smallvec::SmallVec<[u32; 6]>;

/// Rewrites terms over `from` as terms over the sorted superset `to`, in descending lex order.
pub(crate) fn embed_terms<C: Clone>(from: &[String], terms: &[(Exponents, C)], to: &[String]) -> Vec<(Exponents, C)> {
    let map: Vec<usize> = from.iter().map(|v| to.binary_search(v).expect("embedding into a superset")).collect();
    let mut out: Vec<(Exponents, C)> = terms
        .iter()
        .map(|(e, c)| {
            let mut ne: Exponents = smallvec::smallvec![0; to.len()];
            for (i, &k) in map.iter().enumerate() {
                ne[k] = e[i];
            }
            (ne, c.clone())
        })
        .collect();
    out.sort_unstable_by(|a, b| b.0.cmp(&a.0));
    out
}

/// Exponents of the product of two monomials. Overflow is checked, not wrapped: a wrapped
/// exponent would be a silently wrong answer. Untrusted input is sized by [`crate::Limits`]
/// long before this bound, so reaching it is a bug in the caller.
pub(crate) fn product_exponents(a: &[u32], b: &[u32]) -> Exponents {
    a.iter()
        .zip(b)
        .map(|(x, y)| x.checked_add(*y).unwrap_or_else(|| panic!("exponent overflow: {x} + {y} exceeds 2^32 - 1")))
        .collect()
}

/// Merges two term lists sorted in descending lex order: terms in one list only go through
/// `left` or `right`, equal monomials through `both`; results that `is_zero` are dropped.
pub(crate) fn merge_terms<A, B, C>(
    a: &[(Exponents, A)],
    b: &[(Exponents, B)],
    left: impl Fn(&A) -> C,
    right: impl Fn(&B) -> C,
    both: impl Fn(&A, &B) -> C,
    is_zero: impl Fn(&C) -> bool,
) -> Vec<(Exponents, C)> {
    let mut out = Vec::with_capacity(a.len() + b.len());
    let (mut i, mut j) = (0, 0);
    while i < a.len() || j < b.len() {
        let ord = match (a.get(i), b.get(j)) {
            (Some(x), Some(y)) => x.0.cmp(&y.0),
            (Some(_), None) => Ordering::Greater,
            _ => Ordering::Less,
        };
        let (e, c) = match ord {
            Ordering::Greater => {
                i += 1;
                (&a[i - 1].0, left(&a[i - 1].1))
            }
            Ordering::Less => {
                j += 1;
                (&b[j - 1].0, right(&b[j - 1].1))
            }
            Ordering::Equal => {
                i += 1;
                j += 1;
                (&a[i - 1].0, both(&a[i - 1].1, &b[j - 1].1))
            }
        };
        if !is_zero(&c) {
            out.push((e.clone(), c));
        }
    }
    out
}

/// A polynomial over ℚ in named variables, in canonical sparse form.
///
/// Terms are kept sorted in descending lexicographic order of their exponents, with the
/// variables ordered by name; zero coefficients never appear and only variables that occur are
/// listed. Two equal polynomials therefore have identical representations.
///
/// ```
/// use twistcar_algebra::Polynomial;
/// let a = Polynomial::var("alpha");
/// let b = Polynomial::var("beta");
/// let p = (&a + &b) * (&a - &b);
/// assert_eq!(p.to_string(), "alpha^2 - beta^2");
/// assert_eq!(p.div_exact(&(&a - &b)), Some(&a + &b));
/// ```
#[derive(Clone, Debug)]
pub struct Polynomial {
    pub(crate) vars: Arc<Vec<String>>,
    /// (exponents, nonzero coefficient), descending lex.
    pub(crate) terms: Vec<(Exponents, Rational)>,
}

fn empty_vars() -> Arc<Vec<String>> {
    thread_local! {
        static EMPTY: Arc<Vec<String>> = Arc::new(Vec::new());
    }
    EMPTY.with(Arc::clone)
}

impl PartialEq for Polynomial {
    fn eq(&self, other: &Self) -> bool {
        // Canonical form: equal values have equal variable lists and terms.
        self.terms == other.terms && (self.terms.is_empty() || self.vars == other.vars)
    }
}
impl Eq for Polynomial {}

impl std::hash::Hash for Polynomial {
    fn hash<H: std::hash::Hasher>(&self, state: &mut H) {
        // As `eq`: the variables count only where there are terms. Coefficients are in lowest
        // terms (every Rational here is made by `Ratio::new` or arithmetic), so their numerator
        // and denominator decide them; `Ratio`'s own hash, which must also serve unreduced
        // ratios, runs a continued-fraction expansion with a big division per step.
        if !self.terms.is_empty() {
            self.vars.hash(state);
        }
        state.write_usize(self.terms.len());
        for (e, c) in &self.terms {
            e.hash(state);
            c.numer().hash(state);
            c.denom().hash(state);
        }
    }
}

impl Polynomial {
    /// The zero polynomial.
    pub fn zero() -> Self {
        Self { vars: empty_vars(), terms: Vec::new() }
    }
    /// The constant 1.
    pub fn one() -> Self {
        Self::constant(Rational::one())
    }
    /// A constant.
    pub fn constant(c: Rational) -> Self {
        if c.is_zero() {
            Self::zero()
        } else {
            Self { vars: empty_vars(), terms: vec![(Exponents::new(), c)] }
        }
    }
    /// An integer constant.
    pub fn from_int(n: i64) -> Self {
        Self::constant(Rational::from_integer(BigInt::from(n)))
    }
    /// The variable `name`.
    pub fn var(name: &str) -> Self {
        Self { vars: Arc::new(vec![name.to_string()]), terms: vec![(smallvec::smallvec![1], Rational::one())] }
    }

    /// Builds a polynomial from (variable → exponent) monomials and coefficients; merges like
    /// terms and drops zeros.
    pub fn from_monomials<'a>(terms: impl IntoIterator<Item = (Vec<(&'a str, u32)>, Rational)>) -> Self {
        let mut acc = Self::zero();
        for (mono, c) in terms {
            let mut t = Self::constant(c);
            for (v, e) in mono {
                t = &t * &Self::var(v).pow(e);
            }
            acc = &acc + &t;
        }
        acc
    }

    pub(crate) fn from_parts(vars: Arc<Vec<String>>, mut terms: Vec<(Exponents, Rational)>) -> Self {
        terms.sort_unstable_by(|a, b| b.0.cmp(&a.0));
        let mut merged: Vec<(Exponents, Rational)> = Vec::with_capacity(terms.len());
        for (e, c) in terms {
            match merged.last_mut() {
                Some((le, lc)) if *le == e => *lc += c,
                _ => {
                    if let Some((_, lc)) = merged.last() {
                        if lc.is_zero() {
                            merged.pop();
                        }
                    }
                    merged.push((e, c));
                }
            }
        }
        if let Some((_, lc)) = merged.last() {
            if lc.is_zero() {
                merged.pop();
            }
        }
        Self { vars, terms: merged }.trimmed()
    }

    /// Drops variables that no longer occur.
    fn trimmed(mut self) -> Self {
        if self.terms.is_empty() {
            self.vars = empty_vars();
            return self;
        }
        let n = self.vars.len();
        let used: Vec<bool> = (0..n).map(|i| self.terms.iter().any(|(e, _)| e[i] > 0)).collect();
        if used.iter().all(|u| *u) {
            return self;
        }
        let vars: Vec<String> = self.vars.iter().zip(&used).filter(|(_, u)| **u).map(|(v, _)| v.clone()).collect();
        for (e, _) in &mut self.terms {
            let mut k = 0;
            for i in 0..n {
                if used[i] {
                    e[k] = e[i];
                    k += 1;
                }
            }
            e.truncate(k);
        }
        // Removing unused coordinates keeps the lex order.
        self.vars = if vars.is_empty() { empty_vars() } else { Arc::new(vars) };
        self
    }

    /// Rewrites `self` over the (sorted, larger) variable list `vars`.
    pub(crate) fn embed(&self, vars: &Arc<Vec<String>>) -> Self {
        if Arc::ptr_eq(&self.vars, vars) || *self.vars == **vars {
            return Self { vars: vars.clone(), terms: self.terms.clone() };
        }
        let terms = embed_terms(&self.vars, &self.terms, vars);
        Self { vars: vars.clone(), terms }
    }

    /// Both operands over one variable list.
    pub(crate) fn unify(a: &Self, b: &Self) -> (Self, Self) {
        if Arc::ptr_eq(&a.vars, &b.vars) || *a.vars == *b.vars {
            return (a.clone(), Self { vars: a.vars.clone(), terms: b.terms.clone() });
        }
        let mut vars: Vec<String> = a.vars.iter().chain(b.vars.iter()).cloned().collect();
        vars.sort();
        vars.dedup();
        let vars = Arc::new(vars);
        (a.embed(&vars), b.embed(&vars))
    }

    /// Whether this is zero.
    pub fn is_zero(&self) -> bool {
        self.terms.is_empty()
    }
    /// The value if this is a constant.
    pub fn as_constant(&self) -> Option<Rational> {
        match self.terms.as_slice() {
            [] => Some(Rational::zero()),
            [(e, c)] if e.iter().all(|x| *x == 0) => Some(c.clone()),
            _ => None,
        }
    }
    /// Whether this is a constant.
    pub fn is_constant(&self) -> bool {
        self.vars.is_empty()
    }
    /// The variables that occur, sorted by name.
    pub fn variables(&self) -> &[String] {
        &self.vars
    }
    /// Number of terms.
    pub fn len(&self) -> usize {
        self.terms.len()
    }
    /// Whether there are no terms (the zero polynomial).
    pub fn is_empty(&self) -> bool {
        self.terms.is_empty()
    }
    /// The terms as (variable → exponent, coefficient), descending lex order.
    pub fn terms(&self) -> impl Iterator<Item = (Vec<(&str, u32)>, &Rational)> + '_ {
        self.terms.iter().map(move |(e, c)| {
            let mono = self.vars.iter().zip(e).filter(|(_, x)| **x > 0).map(|(v, x)| (v.as_str(), *x)).collect();
            (mono, c)
        })
    }
    /// Coefficient of the leading (lex-largest) term; zero for the zero polynomial.
    pub fn leading_coefficient(&self) -> Rational {
        self.terms.first().map(|(_, c)| c.clone()).unwrap_or_else(Rational::zero)
    }
    /// The constant term.
    pub fn constant_term(&self) -> Rational {
        match self.terms.last() {
            Some((e, c)) if e.iter().all(|x| *x == 0) => c.clone(),
            _ => Rational::zero(),
        }
    }

    fn var_index(&self, var: &str) -> Option<usize> {
        self.vars.binary_search_by(|v| v.as_str().cmp(var)).ok()
    }

    /// Degree in one variable (0 if it does not occur).
    pub fn degree_in(&self, var: &str) -> u32 {
        match self.var_index(var) {
            Some(i) => self.terms.iter().map(|(e, _)| e[i]).max().unwrap_or(0),
            None => 0,
        }
    }
    /// Total degree (0 for constants, including zero).
    pub fn total_degree(&self) -> u32 {
        self.terms.iter().map(|(e, _)| e.iter().sum::<u32>()).max().unwrap_or(0)
    }

    /// self · q.
    pub fn scale(&self, q: &Rational) -> Self {
        if q.is_zero() {
            return Self::zero();
        }
        if q.is_one() {
            return self.clone();
        }
        if (-q).is_one() {
            return self.neg();
        }
        Self { vars: self.vars.clone(), terms: self.terms.iter().map(|(e, c)| (e.clone(), c * q)).collect() }
    }

    fn add_sub(&self, other: &Self, negate: bool) -> Self {
        if other.is_zero() {
            return self.clone();
        }
        if self.is_zero() {
            return if negate { other.neg() } else { other.clone() };
        }
        let (a, b) = Self::unify(self, other);
        let out = merge_terms(
            &a.terms,
            &b.terms,
            |x| x.clone(),
            |y| if negate { -y } else { y.clone() },
            |x, y| if negate { x - y } else { x + y },
            |c| c.is_zero(),
        );
        Self { vars: a.vars, terms: out }.trimmed()
    }

    /// −self.
    pub fn neg(&self) -> Self {
        Self { vars: self.vars.clone(), terms: self.terms.iter().map(|(e, c)| (e.clone(), -c)).collect() }
    }

    /// self · other.
    pub fn mul(&self, other: &Self) -> Self {
        if self.is_zero() || other.is_zero() {
            return Self::zero();
        }
        if let Some(c) = other.as_constant() {
            return self.scale(&c);
        }
        if let Some(c) = self.as_constant() {
            return other.scale(&c);
        }
        let (a, b) = Self::unify(self, other);
        // Integer numerators over one common denominator per operand: products of BigInts,
        // and a single normalization per result term instead of one per product.
        let (da, na) = a.integer_numerators();
        let (db, nb) = b.integer_numerators();
        let ta: Vec<(&Exponents, &BigInt)> = a.terms.iter().map(|t| &t.0).zip(&na).collect();
        let tb: Vec<(&Exponents, &BigInt)> = b.terms.iter().map(|t| &t.0).zip(&nb).collect();
        let product = crate::product::product_terms(a.vars.len(), &ta, &tb);
        let den = da * db;
        let terms: Vec<(Exponents, Rational)> =
            product.into_iter().map(|(e, c)| (e, Rational::new(c, den.clone()))).collect();
        Self { vars: a.vars, terms }.trimmed()
    }

    /// (D, numerators) with coefficient_i = numerator_i / D, D the lcm of the denominators.
    fn integer_numerators(&self) -> (BigInt, Vec<BigInt>) {
        let mut d = BigInt::one();
        for (_, c) in &self.terms {
            if !c.denom().is_one() {
                d = d.lcm(c.denom());
            }
        }
        let nums = self
            .terms
            .iter()
            .map(|(_, c)| if c.denom() == &d { c.numer().clone() } else { c.numer() * (&d / c.denom()) })
            .collect();
        (d, nums)
    }

    /// self^n.
    pub fn pow(&self, n: u32) -> Self {
        crate::ring::Ring::pow(self, n)
    }

    /// The quotient if `other` divides `self` exactly, else `None` (also for `other` = 0).
    pub fn div_exact(&self, other: &Self) -> Option<Self> {
        if other.is_zero() {
            return None;
        }
        if self.is_zero() {
            return Some(Self::zero());
        }
        if let Some(c) = other.as_constant() {
            return Some(self.scale(&c.recip()));
        }
        if self == other {
            return Some(Self::one());
        }
        let (a, b) = Self::unify(self, other);
        let n = a.vars.len();
        if b.terms.len() == 1 {
            // A monomial divides termwise.
            let (be, bc) = &b.terms[0];
            let inv = bc.recip();
            let mut q = Vec::with_capacity(a.terms.len());
            for (e, c) in &a.terms {
                if (0..n).any(|k| e[k] < be[k]) {
                    return None;
                }
                let c = if inv.is_one() { c.clone() } else { c * &inv };
                q.push(((0..n).map(|k| e[k] - be[k]).collect::<Exponents>(), c));
            }
            return Some(Self { vars: a.vars.clone(), terms: q }.trimmed());
        }
        if let Some(q) = a.div_linear(&b) {
            return q;
        }
        // Integer operands divide over ℤ without normalizing a rational; for a primitive divisor
        // a failure there is a failure over ℚ too (Gauss).
        if let (Some(ia), Some(ib)) = (
            crate::intpoly::IntPolynomial::from_integer_polynomial(&a),
            crate::intpoly::IntPolynomial::from_integer_polynomial(&b),
        ) {
            match ia.div_exact(&ib) {
                Some(q) => return Some(q.to_polynomial(&Rational::one()).trimmed()),
                None if ib.content().is_one() => return None,
                None => {}
            }
        }
        // Only shared variables can divide: a quick degree check rejects most non-divisors.
        for k in 0..n {
            let db = b.terms.iter().map(|(e, _)| e[k]).max().unwrap_or(0);
            let da = a.terms.iter().map(|(e, _)| e[k]).max().unwrap_or(0);
            if db > da {
                return None;
            }
        }
        let (lb_e, lb_c) = (&b.terms[0].0, &b.terms[0].1);
        let lb_inv = lb_c.recip();
        // The remainder, keyed so that the first entry is the lex-largest monomial.
        let mut r: std::collections::BTreeMap<std::cmp::Reverse<Exponents>, Rational> =
            a.terms.iter().map(|(e, c)| (std::cmp::Reverse(e.clone()), c.clone())).collect();
        let mut q: Vec<(Exponents, Rational)> = Vec::new();
        while let Some((std::cmp::Reverse(le), lc)) = r.pop_first() {
            if (0..n).any(|k| le[k] < lb_e[k]) {
                return None;
            }
            let qe: Exponents = (0..n).map(|k| le[k] - lb_e[k]).collect();
            let qc = &lc * &lb_inv;
            for (eb, cb) in b.terms.iter().skip(1) {
                let e: Exponents = (0..n).map(|k| qe[k] + eb[k]).collect();
                let d = &qc * cb;
                match r.entry(std::cmp::Reverse(e)) {
                    std::collections::btree_map::Entry::Occupied(mut o) => {
                        *o.get_mut() -= d;
                        if o.get().is_zero() {
                            o.remove();
                        }
                    }
                    std::collections::btree_map::Entry::Vacant(v) => {
                        v.insert(-d);
                    }
                }
            }
            q.push((qe, qc));
        }
        Some(Self { vars: b.vars.clone(), terms: q }.trimmed())
    }

    /// The monic monomial GCD of the terms: x^min(e) over all terms (1 for zero).
    pub fn monomial_content(&self) -> Self {
        let n = self.vars.len();
        let mut min: Option<Exponents> = None;
        for (e, _) in &self.terms {
            match &mut min {
                None => min = Some(e.clone()),
                Some(m) => (0..n).for_each(|k| m[k] = m[k].min(e[k])),
            }
        }
        match min {
            Some(m) if m.iter().any(|x| *x > 0) => {
                Self { vars: self.vars.clone(), terms: vec![(m, Rational::one())] }.trimmed()
            }
            _ => Self::one(),
        }
    }

    /// ∂self/∂var.
    pub fn derivative(&self, var: &str) -> Self {
        let Some(i) = self.var_index(var) else { return Self::zero() };
        let terms = self
            .terms
            .iter()
            .filter(|(e, _)| e[i] > 0)
            .map(|(e, c)| {
                let mut ne = e.clone();
                ne[i] -= 1;
                // An integer coefficient times the exponent needs no normalization.
                let k = BigInt::from(e[i]);
                let d = if c.denom().is_one() {
                    Rational::from_integer(c.numer() * k)
                } else {
                    c * Rational::from_integer(k)
                };
                (ne, d)
            })
            .collect();
        Self::from_parts(self.vars.clone(), terms)
    }

    /// Coefficients of powers of `var`: `result[k]` multiplies var^k (free of `var`).
    pub fn coefficients_in(&self, var: &str) -> Vec<Polynomial> {
        let Some(i) = self.var_index(var) else { return vec![self.clone()] };
        let deg = self.degree_in(var) as usize;
        let mut parts: Vec<Vec<(Exponents, Rational)>> = vec![Vec::new(); deg + 1];
        for (e, c) in &self.terms {
            let mut ne = e.clone();
            ne[i] = 0;
            parts[e[i] as usize].push((ne, c.clone()));
        }
        parts.into_iter().map(|t| Self::from_parts(self.vars.clone(), t)).collect()
    }

    /// Σ `coeffs[k]` · var^k.
    pub fn from_coefficients_in(var: &str, coeffs: &[Polynomial]) -> Self {
        let x = Self::var(var);
        let mut acc = Self::zero();
        for c in coeffs.iter().rev() {
            acc = &(&acc * &x) + c;
        }
        acc
    }

    /// Replaces `var` by `value` everywhere.
    pub fn substitute(&self, var: &str, value: &Polynomial) -> Self {
        let coeffs = self.coefficients_in(var);
        if coeffs.len() == 1 && self.var_index(var).is_none() {
            return self.clone();
        }
        let mut acc = Self::zero();
        for c in coeffs.iter().rev() {
            acc = &(&acc * value) + c;
        }
        acc
    }

    /// Division by a factor linear in one variable with constant coefficients, `a·x + b`, by
    /// synthetic division per group of the other exponents. `None` if `d` is not of that form;
    /// `Some(None)` if it is but does not divide.
    fn div_linear(&self, d: &Self) -> Option<Option<Self>> {
        if d.terms.len() != 2 {
            return None;
        }
        let n = self.vars.len();
        let (e1, a) = (&d.terms[0].0, &d.terms[0].1);
        let (e0, b) = (&d.terms[1].0, &d.terms[1].1);
        let i = (0..n).find(|&k| e1[k] == 1)?;
        if e1.iter().sum::<u32>() != 1 || e0.iter().any(|x| *x != 0) {
            return None;
        }
        // self = (a x + b) q: per group, coefficients c_m … c_0 in x give q by Horner with root −b/a.
        let r = -(b / a);
        if let Some(q) = self.div_linear_integer(i, &r, a) {
            return Some(q);
        }
        let a_inv = a.recip();
        let terms: Vec<(&Exponents, &Rational)> = self.terms.iter().map(|(e, c)| (e, c)).collect();
        let Some(q) = divide_by_root(&terms, i, &r) else { return Some(None) };
        Some(Some(Self::from_parts(self.vars.clone(), q.into_iter().map(|(e, c)| (e, c * &a_inv)).collect())))
    }

    /// [`Self::div_linear`] by ±(x_i − r) for an integer r, when every coefficient is an integer:
    /// Horner's rule over ℤ, no rational normalized (the printing divides large numerators by
    /// factors such as 1 − α). None: not this case.
    fn div_linear_integer(&self, i: usize, r: &Rational, a: &Rational) -> Option<Option<Self>> {
        if !r.is_integer() || !(a.is_one() || (-a).is_one()) || !self.terms.iter().all(|(_, c)| c.is_integer()) {
            return None;
        }
        let terms: Vec<(&Exponents, &BigInt)> = self.terms.iter().map(|(e, c)| (e, c.numer())).collect();
        let Some(q) = divide_by_root(&terms, i, r.numer()) else { return Some(None) };
        let negate = !a.is_one();
        let q = q.into_iter().map(|(e, c)| (e, Rational::from_integer(if negate { -c } else { c }))).collect();
        Some(Some(Self::from_parts(self.vars.clone(), q)))
    }

    /// Whether `self` vanishes identically when `var` is set to the rational `r` (a cheap test
    /// of divisibility by `var − r`: terms are grouped by their other exponents, no polynomial
    /// arithmetic).
    pub fn vanishes_at(&self, var: &str, r: &Rational) -> bool {
        let Some(i) = self.var_index(var) else { return self.is_zero() };
        // Integer numerators over one denominator, and r = p/q: Σ n·p^e·q^(d−e) per group.
        let (_, nums) = self.integer_numerators();
        let deg = self.degree_in(var) as usize;
        let (p, q) = (r.numer().clone(), r.denom().clone());
        let unit = p.abs().is_one() && q.is_one();
        let (pp, qp): (Vec<BigInt>, Vec<BigInt>) = if unit {
            (vec![], vec![])
        } else {
            let mut a = vec![BigInt::one()];
            let mut b = vec![BigInt::one()];
            for k in 1..=deg {
                a.push(&a[k - 1] * &p);
                b.push(&b[k - 1] * &q);
            }
            (a, b)
        };
        let negative = p.is_negative();
        let mut sums: rustc_hash::FxHashMap<Exponents, BigInt> = Default::default();
        for ((e, _), n) in self.terms.iter().zip(nums) {
            let mut key = e.clone();
            key[i] = 0;
            let k = e[i] as usize;
            let v = if unit {
                if negative && k % 2 == 1 {
                    -n
                } else {
                    n
                }
            } else {
                n * &pp[k] * &qp[deg - k]
            };
            *sums.entry(key).or_insert_with(BigInt::zero) += v;
        }
        sums.values().all(|v| v.is_zero())
    }

    /// Value at exact rationals; the error names a variable without a value.
    pub fn eval_rational(&self, point: &HashMap<String, Rational>) -> Result<Rational, AlgebraError> {
        let missing = |v: &String| AlgebraError::MissingValue { variable: v.clone() };
        let vals: Vec<&Rational> =
            self.vars.iter().map(|v| point.get(v).ok_or_else(|| missing(v))).collect::<Result<_, _>>()?;
        let mut sum = Rational::zero();
        for (e, c) in &self.terms {
            let mut t = c.clone();
            for (k, &x) in e.iter().enumerate() {
                if x > 0 {
                    t *= num_traits::pow(vals[k].clone(), x as usize);
                }
            }
            sum += t;
        }
        Ok(sum)
    }

    /// Value at floats; the error names a variable without a value.
    pub fn eval_f64(&self, point: &HashMap<String, f64>) -> Result<f64, AlgebraError> {
        let missing = |v: &String| AlgebraError::MissingValue { variable: v.clone() };
        let vals: Vec<f64> =
            self.vars.iter().map(|v| point.get(v).copied().ok_or_else(|| missing(v))).collect::<Result<_, _>>()?;
        Ok(self
            .terms
            .iter()
            .map(|(e, c)| e.iter().enumerate().fold(rational_to_f64(c), |acc, (k, &x)| acc * vals[k].powi(x as i32)))
            .sum())
    }

    /// Substitutes exact rationals for some variables, keeping the others symbolic.
    pub fn partial_eval(&self, point: &HashMap<String, Rational>) -> Self {
        let mut p = self.clone();
        for (v, q) in point {
            if p.var_index(v).is_some() {
                p = p.substitute(v, &Self::constant(q.clone()));
            }
        }
        p
    }

    /// Renames variables (the map need not cover all of them).
    pub fn rename(&self, map: &HashMap<String, String>) -> Self {
        let mut acc = Self::zero();
        for (mono, c) in self.terms() {
            let mut t = Self::constant(c.clone());
            for (v, e) in mono {
                let name = map.get(v).map(String::as_str).unwrap_or(v);
                t = &t * &Self::var(name).pow(e);
            }
            acc = &acc + &t;
        }
        acc
    }

    /// (c, p) with self = c · p, p having coprime integer coefficients and a positive leading
    /// coefficient. For zero: (0, 0).
    pub fn rational_primitive(&self) -> (Rational, Polynomial) {
        let (c, p) = self.primitive_part();
        (c, p.into_owned())
    }

    /// [`Polynomial::rational_primitive`], borrowing `self` when it is primitive already.
    pub fn primitive_part(&self) -> (Rational, std::borrow::Cow<'_, Polynomial>) {
        use std::borrow::Cow;
        if self.is_zero() {
            return (Rational::zero(), Cow::Owned(Self::zero()));
        }
        // With every coefficient a/b in lowest terms, the content is gcd(a) / lcm(b).
        let den_lcm = crate::intpoly::lcm_of_all(self.terms.iter().map(|(_, c)| c.denom()));
        let mut num_gcd = crate::intpoly::gcd_of_all(self.terms.iter().map(|(_, c)| c.numer()));
        if self.terms[0].1.is_negative() {
            num_gcd = -num_gcd;
        }
        if num_gcd.is_one() && den_lcm.is_one() {
            return (Rational::one(), Cow::Borrowed(self));
        }
        // Exact integer quotients a/g · lcm/b: no rational normalization per coefficient.
        let terms = self
            .terms
            .iter()
            .map(|(e, c)| {
                let a = crate::intpoly::divided_exactly(c.numer(), &num_gcd);
                let v = if c.denom() == &den_lcm { a } else { a * (&den_lcm / c.denom()) };
                (e.clone(), Rational::from_integer(v))
            })
            .collect();
        (Rational::new(num_gcd, den_lcm), Cow::Owned(Self { vars: self.vars.clone(), terms }))
    }
}

impl crate::ring::Ring for Polynomial {
    fn zero() -> Self {
        Polynomial::zero()
    }
    fn one() -> Self {
        Polynomial::one()
    }
    fn is_zero(&self) -> bool {
        self.terms.is_empty()
    }
    fn from_rational(q: &Rational) -> Self {
        Polynomial::constant(q.clone())
    }
    fn add(&self, o: &Self) -> Self {
        self.add_sub(o, false)
    }
    fn sub(&self, o: &Self) -> Self {
        self.add_sub(o, true)
    }
    fn mul(&self, o: &Self) -> Self {
        Polynomial::mul(self, o)
    }
    fn neg(&self) -> Self {
        Polynomial::neg(self)
    }
    fn scale(&self, q: &Rational) -> Self {
        Polynomial::scale(self, q)
    }
}

macro_rules! forward_ops {
    ($t:ty) => {
        impl std::ops::Add<&$t> for &$t {
            type Output = $t;
            fn add(self, o: &$t) -> $t {
                crate::ring::Ring::add(self, o)
            }
        }
        impl std::ops::Sub<&$t> for &$t {
            type Output = $t;
            fn sub(self, o: &$t) -> $t {
                crate::ring::Ring::sub(self, o)
            }
        }
        impl std::ops::Mul<&$t> for &$t {
            type Output = $t;
            fn mul(self, o: &$t) -> $t {
                crate::ring::Ring::mul(self, o)
            }
        }
        impl std::ops::Neg for &$t {
            type Output = $t;
            fn neg(self) -> $t {
                crate::ring::Ring::neg(self)
            }
        }
        impl std::ops::Add for $t {
            type Output = $t;
            fn add(self, o: $t) -> $t {
                crate::ring::Ring::add(&self, &o)
            }
        }
        impl std::ops::Sub for $t {
            type Output = $t;
            fn sub(self, o: $t) -> $t {
                crate::ring::Ring::sub(&self, &o)
            }
        }
        impl std::ops::Mul for $t {
            type Output = $t;
            fn mul(self, o: $t) -> $t {
                crate::ring::Ring::mul(&self, &o)
            }
        }
        impl std::ops::Neg for $t {
            type Output = $t;
            fn neg(self) -> $t {
                crate::ring::Ring::neg(&self)
            }
        }
    };
}
pub(crate) use forward_ops;

forward_ops!(Polynomial);

/// The quotient of Σ c·x^e by (x_i − r), or None if it leaves a remainder: per group of terms
/// alike but for x_i, Horner's rule on the dense coefficients c_m … c_0 in x_i.
fn divide_by_root<C>(terms: &[(&Exponents, &C)], i: usize, r: &C) -> Option<Vec<(Exponents, C)>>
where
    C: Clone + Zero,
    for<'a> &'a C: std::ops::Add<&'a C, Output = C> + std::ops::Mul<&'a C, Output = C>,
{
    let mut groups: rustc_hash::FxHashMap<Exponents, Vec<(u32, &C)>> = Default::default();
    for (e, c) in terms {
        let mut key = (*e).clone();
        key[i] = 0;
        groups.entry(key).or_default().push((e[i], *c));
    }
    let mut q = Vec::with_capacity(terms.len());
    for (key, mut cs) in groups {
        cs.sort_by_key(|x| std::cmp::Reverse(x.0));
        let m = cs[0].0 as usize;
        let mut dense = vec![C::zero(); m + 1];
        for (k, c) in cs {
            dense[k as usize] = c.clone();
        }
        // q_{k−1} = c_k + r q_k, remainder c_0 + r q_0.
        let mut carry = C::zero();
        let mut quot = vec![C::zero(); m];
        for k in (1..=m).rev() {
            carry = &dense[k] + &(r * &carry);
            quot[k - 1] = carry.clone();
        }
        if !(&dense[0] + &(r * &carry)).is_zero() {
            return None;
        }
        for (k, c) in quot.into_iter().enumerate() {
            if !c.is_zero() {
                let mut e = key.clone();
                e[i] = k as u32;
                q.push((e, c));
            }
        }
    }
    Some(q)
}
