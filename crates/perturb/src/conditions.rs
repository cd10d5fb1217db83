//! Where a symbolic result does not hold: the factors of its coefficients' denominators that
//! vanish somewhere inside the parameters' domains, or at a base motion with a speed (or the
//! half-angle tangent T0) at 0.
//!
//! Each distinct irreducible denominator factor is evaluated exactly at a grid of sample points
//! of its own variables: a parameter with a domain at five points inside it, one without at five
//! positive values (masses, lengths, inertias), a speed and T0 at five values through 0. A factor
//! that is 0 at a sample, or takes both signs, vanishes inside (by continuity); one of constant
//! sign at every sample is not listed (no zero was found, which is evidence, not proof).

use num_bigint::{BigInt, Sign};
use num_traits::{One, Zero};
use std::collections::HashSet;
use twistcar_algebra::{display_factors, polynomial_text, rational, Polynomial, Rational, RationalFunction};
use twistcar_model::ParameterDomain;

/// At most this many sample points per factor (a deterministic subset of the full grid beyond).
const MAX_SAMPLES: usize = 4096;

/// A denominator factor that vanishes where the result is asked for.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Condition {
    /// The factor, in the algebra's syntax.
    pub factor: String,
    /// Where it vanishes: `at vx0 = 0` for a speed (or T0) alone, else `inside the domain`.
    pub vanishes: String,
}

/// The conditions of coefficients: the factors of their denominators that vanish inside the
/// `domains` or where one of the `speeds` (names that may be 0 at a base motion, such as vx0,
/// v0 and T0) is 0, in the order first met.
pub fn conditions<'a>(
    coefficients: impl IntoIterator<Item = &'a RationalFunction>,
    domains: &[ParameterDomain],
    speeds: &[&str],
) -> Vec<Condition> {
    let mut denominators = HashSet::new();
    let mut factors: Vec<Polynomial> = Vec::new();
    let mut seen = HashSet::new();
    for c in coefficients {
        let d = c.denom();
        if d.is_constant() || !denominators.insert(polynomial_text(d)) {
            continue;
        }
        for (f, _) in display_factors(d).1 {
            if seen.insert(polynomial_text(&f)) {
                factors.push(f);
            }
        }
    }
    factors
        .iter()
        .filter_map(|f| {
            let vars = used_variables(f);
            if !vanishes_at_a_sample(f, &vars, domains, speeds) {
                return None;
            }
            let vanishes = match vars.as_slice() {
                [v] if speeds.contains(&v.as_str()) => format!("at {v} = 0"),
                _ => "inside the domain".to_string(),
            };
            Some(Condition { factor: polynomial_text(f), vanishes })
        })
        .collect()
}

/// The variables `p` has a positive degree in.
fn used_variables(p: &Polynomial) -> Vec<String> {
    p.variables().iter().filter(|v| p.degree_in(v) > 0).cloned().collect()
}

/// The sample values of one variable (see the module doc).
fn samples(var: &str, domains: &[ParameterDomain], speeds: &[&str]) -> Vec<Rational> {
    if speeds.contains(&var) {
        return [rational(-1, 1), rational(-1, 3), rational(0, 1), rational(1, 3), rational(1, 1)].to_vec();
    }
    match domains.iter().find(|d| d.name == var) {
        Some(d) => d.samples(),
        None => [rational(1, 10), rational(1, 3), rational(1, 1), rational(3, 1), rational(10, 1)].to_vec(),
    }
}

/// Whether `p` is 0 at a sample point or takes both signs there.
fn vanishes_at_a_sample(p: &Polynomial, vars: &[String], domains: &[ParameterDomain], speeds: &[&str]) -> bool {
    let grids: Vec<Vec<Rational>> = vars.iter().map(|v| samples(v, domains, speeds)).collect();
    let total = grids.iter().try_fold(1usize, |n, g| n.checked_mul(g.len())).unwrap_or(usize::MAX);
    let count = total.min(MAX_SAMPLES);
    // Beyond MAX_SAMPLES, every index (total / count) apart: a spread, deterministic subset.
    let stride = total / count.max(1);
    let signs = IntegerSigns::new(p, vars, &grids);
    let (mut positive, mut negative) = (false, false);
    let mut at = vec![0; vars.len()];
    for k in 0..count {
        let mut index = k.saturating_mul(stride);
        for (slot, g) in at.iter_mut().zip(&grids) {
            *slot = index % g.len();
            index /= g.len();
        }
        match signs.sign(&at) {
            Sign::NoSign => return true,
            Sign::Plus => positive = true,
            Sign::Minus => negative = true,
        }
        if positive && negative {
            return true;
        }
    }
    false
}

/// The sign of a polynomial at grid points, in integers: with every sample n/d (d > 0) and
/// D_i the degree in variable i, p · Π d_i^{D_i} · L (L > 0 clearing the coefficients'
/// denominators) is Σ c · Π n_i^{e_i} d_i^{D_i − e_i} with integer c, of p's sign, and no
/// fraction is reduced on the way (the rational evaluation's gcds were most of a symbolic
/// expansion's conditions).
struct IntegerSigns {
    /// (integer coefficient, exponent per variable).
    terms: Vec<(BigInt, Vec<u32>)>,
    /// Per variable, per sample: n^e · d^(D − e) for e = 0..=D.
    factors: Vec<Vec<Vec<BigInt>>>,
}

impl IntegerSigns {
    fn new(p: &Polynomial, vars: &[String], grids: &[Vec<Rational>]) -> Self {
        let lcm = p.terms().fold(BigInt::one(), |l, (_, c)| num_integer::Integer::lcm(&l, c.denom()));
        let terms = p
            .terms()
            .map(|(mono, c)| {
                let exponents =
                    vars.iter().map(|v| mono.iter().find(|(w, _)| *w == v.as_str()).map_or(0, |(_, e)| *e)).collect();
                (c.numer() * (&lcm / c.denom()), exponents)
            })
            .collect();
        let factors = vars
            .iter()
            .zip(grids)
            .map(|(v, grid)| {
                let degree = p.degree_in(v);
                grid.iter()
                    .map(|q| {
                        (0..=degree)
                            .map(|e| {
                                num_traits::pow(q.numer().clone(), e as usize)
                                    * num_traits::pow(q.denom().clone(), (degree - e) as usize)
                            })
                            .collect()
                    })
                    .collect()
            })
            .collect();
        Self { terms, factors }
    }

    /// The sign at the point whose sample index per variable is `at`.
    fn sign(&self, at: &[usize]) -> Sign {
        let mut sum = BigInt::zero();
        for (c, exponents) in &self.terms {
            let mut term = c.clone();
            for (i, &e) in exponents.iter().enumerate() {
                term *= &self.factors[i][at[i]][e as usize];
            }
            sum += term;
        }
        sum.sign()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use twistcar_algebra::{parse_expr, Limits};

    fn unit(name: &str) -> ParameterDomain {
        ParameterDomain::parse(name, &format!("0 < {name} < 1")).unwrap()
    }

    fn listed(texts: &[&str]) -> Vec<Condition> {
        let fs: Vec<RationalFunction> =
            texts.iter().map(|t| parse_expr(t).unwrap().to_rational_function(&Limits::default()).unwrap()).collect();
        conditions(&fs, &[unit("alpha"), unit("beta")], &["vx0"])
    }

    #[test]
    fn a_speed_alone_vanishes_at_zero_and_a_difference_inside_the_domain() {
        let c = listed(&["1/(vx0*(alpha - beta))"]);
        let texts: Vec<(&str, &str)> = c.iter().map(|c| (c.factor.as_str(), c.vanishes.as_str())).collect();
        assert_eq!(texts, [("vx0", "at vx0 = 0"), ("alpha - beta", "inside the domain")]);
    }

    #[test]
    fn factors_of_one_sign_inside_the_domain_are_not_listed() {
        // 1 - alpha vanishes only on the boundary, 1 + vx0^2 and alpha + mass never.
        assert!(listed(&["1/((1 - alpha)^3*(1 + vx0^2))", "alpha/(alpha + m)", "x + 1"]).is_empty());
    }

    #[test]
    fn each_factor_is_listed_once_in_the_order_first_met() {
        let c = listed(&["1/(alpha - beta)", "1/((alpha - beta)^2*vx0)", "1/vx0"]);
        assert_eq!(c.iter().map(|c| c.factor.as_str()).collect::<Vec<_>>(), ["alpha - beta", "vx0"]);
    }

    #[test]
    fn a_zero_between_samples_is_found_by_the_change_of_sign() {
        // 2*alpha - 1/3 is 0 at alpha = 1/6, no sample; it is negative at 1/10 and positive at 3/10.
        assert_eq!(listed(&["1/(6*alpha - 1)"]).len(), 1);
    }
}
