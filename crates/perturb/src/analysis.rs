//! Derived analysis of expansions: mean growth rates, signs on the parameter domain, stationary
//! points, secular terms.

use crate::series::{Coeff, Series};
use std::collections::HashMap;
use twistcar_algebra::{
    display_factors, polynomial_text, rational, PoissonKey, Polynomial, Rational, RationalFunction, Ring, Trig,
};

/// The coefficient of t (the mean growth rate) in the ε^k coefficient of a series.
pub fn mean_rate(s: &Series, k: usize) -> Coeff {
    s.coeff(k).coefficient(&PoissonKey::new(1, 0, Trig::Cos))
}

/// Every secular term (t^j, j ≥ 1): (ε power, key, coefficient).
pub fn secular_terms(s: &Series) -> Vec<(usize, PoissonKey, Coeff)> {
    let mut out = Vec::new();
    for (k, ts) in s.coefficients().iter().enumerate() {
        for (key, c) in ts.terms() {
            if key.t_power > 0 {
                out.push((k, *key, c.clone()));
            }
        }
    }
    out
}

/// How a factor behaves on the sampled parameter domain.
#[derive(Clone, Debug, PartialEq)]
pub struct FactorSign {
    /// The factor in the algebra's syntax.
    pub factor: String,
    /// Its power in the expression (negative: in the denominator).
    pub power: i32,
    /// +1 or −1 when the factor has that sign at every sample, 0 when it changes sign.
    pub sign: i32,
}

/// Signs of the factors of `f` on a grid over the open box 0 < param < 1 for the named
/// parameters (others fixed at `fixed`). Returns (constant sign, factors).
pub fn factor_signs(
    f: &RationalFunction,
    params: &[&str],
    fixed: &HashMap<String, Rational>,
) -> (i32, Vec<FactorSign>) {
    let mut out = Vec::new();
    let mut constant_sign = 1;
    for (part, power_sign) in [(f.numer(), 1), (f.denom(), -1)] {
        let (c, fs) = display_factors(part);
        if c < rational(0, 1) {
            constant_sign = -constant_sign;
        }
        for (p, e) in fs {
            out.push(FactorSign {
                factor: polynomial_text(&p),
                power: power_sign * e as i32,
                sign: sample_sign(&p, params, fixed),
            });
        }
    }
    (constant_sign, out)
}

fn sample_sign(p: &Polynomial, params: &[&str], fixed: &HashMap<String, Rational>) -> i32 {
    let grid: Vec<Rational> = (1..20).map(|i| rational(i, 20)).collect();
    let mut seen = (false, false);
    let mut point = fixed.clone();
    fn walk(
        p: &Polynomial,
        params: &[&str],
        grid: &[Rational],
        point: &mut HashMap<String, Rational>,
        seen: &mut (bool, bool),
    ) {
        match params.split_first() {
            None => {
                if let Ok(v) = p.eval_rational(point) {
                    if v > rational(0, 1) {
                        seen.0 = true;
                    } else if v < rational(0, 1) {
                        seen.1 = true;
                    } else {
                        seen.0 = true;
                        seen.1 = true;
                    }
                }
            }
            Some((first, rest)) => {
                for g in grid {
                    point.insert(first.to_string(), g.clone());
                    walk(p, rest, grid, point, seen);
                }
            }
        }
    }
    walk(p, params, &grid, &mut point, &mut seen);
    match seen {
        (true, false) => 1,
        (false, true) => -1,
        _ => 0,
    }
}

/// Solutions of ∂f/∂var = 0 for the other parameters symbolic.
#[derive(Clone, Debug, PartialEq)]
pub struct Stationary {
    /// The variable solved for.
    pub variable: String,
    /// Numerator of ∂f/∂var (its zeros are the stationary points).
    pub condition: String,
    /// Degree of the condition in `variable`.
    pub degree: u32,
    /// "exact (linear)", "exact (quadratic)", or "numeric" (then `solutions` is empty and
    /// `numeric` holds roots at sample values of the other parameters).
    pub method: &'static str,
    /// Exact solutions in the algebra's syntax (`sqrt(...)` for quadratics).
    pub solutions: Vec<String>,
    /// (value of the other parameter, root) pairs for the numeric case.
    pub numeric: Vec<(f64, f64)>,
    /// For exact linear solutions: "inside", "outside" or "partly inside" the interval (0, 1),
    /// read at other = 0.05, 0.10, …, 0.95.
    pub domain: Vec<&'static str>,
}

/// Stationary points of f in `var`, exactly where ∂f/∂var = 0 is linear or quadratic in `var`.
pub fn stationary(f: &RationalFunction, var: &str, other: &str) -> Stationary {
    let d = f.derivative(var);
    // The zeros are those of the numerator's factors that contain var.
    let (_, factors) = display_factors(d.numer());
    let cond: Vec<&Polynomial> = factors.iter().map(|(p, _)| p).filter(|p| p.degree_in(var) > 0).collect();
    let mut product = Polynomial::one();
    for p in &cond {
        product = &product * p;
    }
    let degree = product.degree_in(var);
    let mut solutions = Vec::new();
    let mut numeric = Vec::new();
    let mut domain = Vec::new();
    let method = if cond.iter().all(|p| p.degree_in(var) <= 2) && degree > 0 {
        for p in &cond {
            let c = p.coefficients_in(var);
            let rf = |q: &Polynomial| RationalFunction::from_polynomial(q.clone());
            if c.len() == 2 {
                let r = rf(&c[0]).neg().checked_div(&rf(&c[1])).expect("nonzero leading coefficient");
                let inside: Vec<bool> = (1..20)
                    .filter_map(|i| {
                        let point: HashMap<String, Rational> = [(other.to_string(), rational(i, 20))].into();
                        r.eval_rational(&point).ok().map(|v| v > rational(0, 1) && v < rational(1, 1))
                    })
                    .collect();
                domain.push(match (inside.iter().all(|b| *b), inside.iter().any(|b| *b)) {
                    (true, _) => "inside",
                    (false, true) => "partly inside",
                    _ => "outside",
                });
                solutions.push(r.to_string());
            } else {
                // (−b ± sqrt(b² − 4ac)) / (2a)
                let (a, b, cc) = (rf(&c[2]), rf(&c[1]), rf(&c[0]));
                let disc = b.mul(&b).sub(&a.mul(&cc).scale(&rational(4, 1)));
                let two_a = a.scale(&rational(2, 1));
                for sign in ["+", "-"] {
                    solutions.push(format!("(-({b}) {sign} sqrt({disc}))/({two_a})"));
                }
            }
        }
        if degree == 1 {
            "exact (linear)"
        } else {
            "exact (quadratic)"
        }
    } else {
        for i in 1..10 {
            let x = i as f64 / 10.0;
            let point: HashMap<String, f64> = [(other.to_string(), x)].into();
            let g = |y: f64| {
                let mut p = point.clone();
                p.insert(var.to_string(), y);
                product.eval_f64(&p).unwrap_or(f64::NAN)
            };
            // Bisection on sign changes in (0, 1).
            let n = 200;
            for k in 0..n {
                let (a, b) = (k as f64 / n as f64 + 1e-9, (k + 1) as f64 / n as f64 - 1e-9);
                let (mut lo, mut hi) = (a, b);
                if g(lo) * g(hi) < 0.0 {
                    for _ in 0..80 {
                        let mid = 0.5 * (lo + hi);
                        if g(lo) * g(mid) <= 0.0 {
                            hi = mid;
                        } else {
                            lo = mid;
                        }
                    }
                    numeric.push((x, 0.5 * (lo + hi)));
                }
            }
        }
        "numeric"
    };
    Stationary {
        variable: var.to_string(),
        condition: polynomial_text(&product),
        degree,
        method,
        solutions,
        numeric,
        domain,
    }
}
