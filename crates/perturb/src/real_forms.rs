//! Complex transient rates written as real functions. Where a linearization's 2×2 block has a
//! negative discriminant D at a point, its rates are a conjugate pair μ = σ ± i ω and the full
//! series are exact in Q(√D) with √D = i √(−D) ([`crate::Surd`] needs nothing of the sign):
//! each term c e^{μ t} has its conjugate c̄ e^{μ̄ t}, and the pair's sum is the real form
//! 2 e^{σ t} (Re c cos(ω t) − Im c sin(ω t)). This module finds the pair among the basis rates,
//! writes every series in those real forms (exact: Re c is rational, Im c a rational multiple of
//! ω) and evaluates them in floating point; the printers and evaluators read nothing else.
//!
//! It owns the pairing and the real forms; it must not know the outputs' formats.

use crate::series::Series;
use crate::surd::SQRT_D;
use std::collections::{BTreeMap, HashMap};
use twistcar_algebra::{
    rational_to_f64, PoissonKey, PoissonSeries, Rate, Rational, RationalFunction, Ring, Trig, MAX_RATES,
};

/// Why series in Q(√D) have no real forms here.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum RealFormError {
    /// A coefficient or rate is not a number p + q√D (a parameter left symbolic, say).
    NotInField(String),
    /// The rates with √D in them are not one conjugate pair σ ± q√D.
    Pairing(String),
    /// A term has no conjugate partner (the series would not be real): a defect of the solver.
    Unpaired(String),
}

impl std::fmt::Display for RealFormError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::NotInField(c) => write!(f, "{c} is not a number of Q(sqrt(D)) (p + q*sqrtD with p, q rational)"),
            Self::Pairing(rates) => write!(
                f,
                "the complex rates ({rates}) are not one conjugate pair: more than one oscillating block is not supported yet"
            ),
            Self::Unpaired(term) => write!(f, "the term {term} has no complex-conjugate partner: the series are not real"),
        }
    }
}

impl std::error::Error for RealFormError {}

/// The conjugate pair μ_first, μ_second = σ ± b √D (D < 0) among the basis rates, and D.
#[derive(Clone, Debug, PartialEq)]
pub struct ComplexRates {
    /// D, negative.
    pub square: Rational,
    /// Index of the basis rate σ + b √D.
    pub first: usize,
    /// Index of its conjugate σ − b √D.
    pub second: usize,
    /// The pair's real part σ.
    pub sigma: Rational,
    /// |b|: the frequency is ω = |b| √(−D).
    pub omega_multiple: Rational,
    /// The sign of b (+1 or −1): e^{μ_first t} oscillates like e^{sign · i ω t}.
    sign: i16,
    /// Every basis rate's real part (σ for the pair's two), exact.
    pub real_parts: Vec<Rational>,
}

/// One real term c · t^j · trig(n t) · e^{R t} · osc(k ω t), c rational (times ω where
/// `times_omega`): R's multiples are `key.rate`'s, the pair's two collapsed into the first's
/// slot as multiples of σ (the second's slot unused).
#[derive(Clone, Debug, PartialEq)]
pub struct RealTerm {
    /// t^j trig(n t) e^{R t}.
    pub key: PoissonKey,
    /// k ≥ 0: the multiple of ω (0: no oscillating factor).
    pub oscillation: u32,
    /// cos or sin of k ω t (cos where k = 0).
    pub oscillation_trig: Trig,
    /// The rational factor.
    pub coeff: Rational,
    /// Whether the term carries the factor ω (the parts Im c = q √(−D) = (q/|b|) ω).
    pub times_omega: bool,
}

/// A series in real forms: per order of ε, its terms.
#[derive(Clone, Debug, PartialEq)]
pub struct RealSeries {
    /// ε^k's terms, k = 0, 1, …
    pub orders: Vec<Vec<RealTerm>>,
}

/// An expansion's series in real forms, where its rates are complex: the pair and each
/// quantity (in [`crate::Expansion::quantities`]' order).
#[derive(Clone, Debug, PartialEq)]
pub struct RealForms {
    /// The conjugate pair of rates.
    pub rates: ComplexRates,
    /// (name, real forms) per quantity.
    pub quantities: Vec<(String, RealSeries)>,
}

impl RealForms {
    /// The real forms of quantity `name`.
    pub fn quantity(&self, name: &str) -> Option<&RealSeries> {
        self.quantities.iter().find(|(n, _)| n == name).map(|(_, s)| s)
    }
}

/// p and q of a number p + q√D written as a rational function of the symbol sqrtD.
fn split(c: &RationalFunction) -> Result<(Rational, Rational), RealFormError> {
    let at = |x: i64| -> Result<Rational, RealFormError> {
        let point = HashMap::from([(SQRT_D.to_string(), Rational::from_integer(x.into()))]);
        c.eval_rational(&point).map_err(|_| RealFormError::NotInField(c.to_string()))
    };
    let (p, one, minus) = (at(0)?, at(1)?, at(-1)?);
    // Linear in sqrtD: c(1) + c(−1) = 2 c(0), and c(2) on the line.
    let two = Rational::from_integer(2.into());
    let q = one.clone() - p.clone();
    if one + minus != two.clone() * p.clone() || at(2)? != p.clone() + two * q.clone() {
        return Err(RealFormError::NotInField(c.to_string()));
    }
    Ok((p, q))
}

impl ComplexRates {
    /// The pair among `rates` (each a number of Q(√D), D = `square` < 0).
    pub fn of(rates: &[RationalFunction], square: &Rational) -> Result<Self, RealFormError> {
        let parts = rates.iter().map(split).collect::<Result<Vec<_>, _>>()?;
        let complex: Vec<usize> = (0..parts.len()).filter(|&i| !parts[i].1.is_zero()).collect();
        let listed = || rates.iter().map(ToString::to_string).collect::<Vec<_>>().join(", ");
        let [first, second] = complex[..] else {
            return Err(RealFormError::Pairing(listed()));
        };
        let ((sigma, b), (sigma2, b2)) = (&parts[first], &parts[second]);
        if sigma != sigma2 || *b2 != -b.clone() {
            return Err(RealFormError::Pairing(listed()));
        }
        let sign = if *b > Rational::from_integer(0.into()) { 1 } else { -1 };
        Ok(Self {
            square: square.clone(),
            first,
            second,
            sigma: sigma.clone(),
            omega_multiple: if sign > 0 { b.clone() } else { -b.clone() },
            sign,
            real_parts: parts.into_iter().map(|(p, _)| p).collect(),
        })
    }

    /// ω = |b| √(−D) in floating point (correctly rounded up to the last bit of f64).
    pub fn omega(&self) -> f64 {
        let root = crate::sqrt_within(&-self.square.clone(), 120);
        rational_to_f64(&(root * self.omega_multiple.clone()))
    }

    /// ω exactly, as text: `1/2*sqrt(1084/2601)` (|b| √(−D)).
    pub fn omega_expression(&self) -> String {
        let root = format!("sqrt({})", -self.square.clone());
        if self.omega_multiple == Rational::from_integer(1.into()) {
            root
        } else {
            format!("{}*{root}", self.omega_multiple)
        }
    }

    /// The real parts of the basis rates in floating point, the pair's collapsed slot σ and the
    /// other's 0 (the rates a [`RealTerm`]'s key multiplies).
    pub fn collapsed_rates(&self) -> Vec<f64> {
        self.collapsed_real_parts().iter().map(rational_to_f64).collect()
    }

    /// The basis indices of σ + iω and σ − iω (the first rate's √D multiple decides which).
    pub fn upper_and_lower(&self) -> (usize, usize) {
        if self.sign > 0 {
            (self.first, self.second)
        } else {
            (self.second, self.first)
        }
    }

    /// The rates a [`RealTerm`]'s key multiplies, exact: every basis rate's real part, the
    /// pair's first slot σ and its second 0 (never multiplied).
    pub fn collapsed_real_parts(&self) -> Vec<Rational> {
        let mut out = self.real_parts.clone();
        out[self.second] = Rational::from_integer(0.into());
        out
    }

    /// The real rate of a [`RealTerm`]'s key: its multiples of the collapsed basis (σ in the
    /// pair's first slot), exact.
    pub fn real_rate(&self, rate: Rate) -> Rational {
        let mut out = Rational::from_integer(0.into());
        for (i, (&m, part)) in rate.multiples().iter().zip(&self.real_parts).enumerate() {
            if m != 0 && i != self.second {
                out += part.clone() * Rational::from_integer(m.into());
            }
        }
        out
    }

    /// A series in Q(√D) in real forms: each term with its conjugate (the pair's multiples
    /// swapped, √D → −√D in the coefficient) as 2 p cos(k ω t) − 2 (q/|b|) ω sin(k ω t).
    pub fn real_forms(&self, s: &Series) -> Result<RealSeries, RealFormError> {
        let orders = s.coefficients().iter().map(|ts| self.real_terms(ts)).collect::<Result<Vec<_>, _>>()?;
        Ok(RealSeries { orders })
    }

    fn real_terms(&self, ts: &PoissonSeries<RationalFunction>) -> Result<Vec<RealTerm>, RealFormError> {
        let (i, j) = (self.first, self.second);
        let mut coeffs: BTreeMap<PoissonKey, (Rational, Rational)> = BTreeMap::new();
        for (key, c) in ts.terms() {
            coeffs.insert(*key, split(c)?);
        }
        let two = Rational::from_integer(2.into());
        let mut out = Vec::new();
        for (key, (p, q)) in &coeffs {
            let m = key.rate.multiples();
            let k = (m[i] - m[j]) * self.sign;
            let unpaired = || RealFormError::Unpaired(format!("{}", PoissonSeries::term(*key, p.clone())));
            let mut collapsed = *m;
            collapsed[i] = m[i] + m[j];
            collapsed[j] = 0;
            let rate = Rate::from_multiples(&collapsed[..MAX_RATES]).ok_or_else(unpaired)?;
            let real_key = PoissonKey::with_rate(key.t_power, key.harmonic, key.trig, rate);
            if k == 0 {
                // Its own conjugate: a real coefficient.
                if !q.is_zero() {
                    return Err(unpaired());
                }
                out.push(RealTerm {
                    key: real_key,
                    oscillation: 0,
                    oscillation_trig: Trig::Cos,
                    coeff: p.clone(),
                    times_omega: false,
                });
                continue;
            }
            let mut partner = *m;
            partner.swap(i, j);
            let partner_key = PoissonKey::with_rate(
                key.t_power,
                key.harmonic,
                key.trig,
                Rate::from_multiples(&partner[..]).ok_or_else(unpaired)?,
            );
            match coeffs.get(&partner_key) {
                Some((pp, qq)) if pp == p && *qq == -q.clone() => {}
                _ => return Err(unpaired()),
            }
            if k < 0 {
                continue; // the partner writes the pair
            }
            let oscillation = u32::from(k.unsigned_abs());
            if !p.is_zero() {
                out.push(RealTerm {
                    key: real_key,
                    oscillation,
                    oscillation_trig: Trig::Cos,
                    coeff: two.clone() * p.clone(),
                    times_omega: false,
                });
            }
            if !q.is_zero() {
                // Im c = q √(−D) = (q/|b|) ω.
                out.push(RealTerm {
                    key: real_key,
                    oscillation,
                    oscillation_trig: Trig::Sin,
                    coeff: -(two.clone() * q.clone() / self.omega_multiple.clone()),
                    times_omega: true,
                });
            }
        }
        Ok(out)
    }
}

impl RealSeries {
    /// Σ_k ε^k (its terms at t) through ε^`order`, with `rates` the collapsed basis rates
    /// ([`ComplexRates::collapsed_rates`]) and ω.
    pub fn eval_f64(&self, order: usize, eps: f64, t: f64, rates: &[f64], omega: f64) -> f64 {
        (0..self.orders.len().min(order + 1)).map(|k| self.order_value(k, t, rates, omega) * eps.powi(k as i32)).sum()
    }

    /// The ε^k coefficient's value at t.
    pub fn order_value(&self, k: usize, t: f64, rates: &[f64], omega: f64) -> f64 {
        let Some(terms) = self.orders.get(k) else {
            return 0.0;
        };
        terms
            .iter()
            .map(|term| {
                let key = term.key;
                let n = f64::from(key.harmonic) * t;
                let trig = match key.trig {
                    Trig::Cos => n.cos(),
                    Trig::Sin => n.sin(),
                };
                let rate: f64 = key.rate.multiples().iter().zip(rates).map(|(&a, m)| f64::from(a) * m).sum();
                let phase = f64::from(term.oscillation) * omega * t;
                let osc = match term.oscillation_trig {
                    Trig::Cos => phase.cos(),
                    Trig::Sin => phase.sin(),
                };
                let scale = if term.times_omega { omega } else { 1.0 };
                rational_to_f64(&term.coeff) * scale * t.powi(key.t_power as i32) * trig * (rate * t).exp() * osc
            })
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use twistcar_algebra::{rational, EpsSeries};

    fn rf(text: &str) -> RationalFunction {
        text.parse().unwrap()
    }

    fn pair() -> ComplexRates {
        ComplexRates::of(&[rf("1/2*sqrtD - 1"), rf("-1/2*sqrtD - 1"), rf("-3")], &rational(-4, 1)).unwrap()
    }

    #[test]
    fn the_pair_is_found_with_its_real_part_and_frequency() {
        let p = pair();
        assert_eq!((p.first, p.second, p.sigma.clone()), (0, 1, rational(-1, 1)));
        // omega = 1/2 * sqrt(4) = 1.
        assert_eq!(p.omega(), 1.0);
        assert_eq!(p.collapsed_rates(), vec![-1.0, 0.0, -3.0]);
        assert_eq!(p.real_rate(Rate::from_multiples(&[2, 0, 1]).unwrap()), rational(-5, 1));
        for bad in [vec![rf("sqrtD"), rf("sqrtD")], vec![rf("sqrtD - 1"), rf("-sqrtD - 2")], vec![rf("sqrtD")]] {
            assert!(matches!(ComplexRates::of(&bad, &rational(-4, 1)), Err(RealFormError::Pairing(_))), "{bad:?}");
        }
        let symbolic = ComplexRates::of(&[rf("a*sqrtD"), rf("-a*sqrtD")], &rational(-4, 1));
        assert!(matches!(symbolic, Err(RealFormError::NotInField(_))));
    }

    #[test]
    fn a_conjugate_pair_is_its_real_form_and_a_lone_term_is_refused() {
        let p = pair();
        let (mu1, mu2) = (Rate::basis(0).unwrap(), Rate::basis(1).unwrap());
        let term = |rate, c: &str| PoissonSeries::term(PoissonKey::with_rate(0, 0, Trig::Cos, rate), rf(c));
        // (3 + 2 sqrtD) e^{mu1 t} + (3 - 2 sqrtD) e^{mu2 t} with sqrtD = 2i, mu = -1 +- i:
        // 2 e^{-t} (3 cos t - 4 sin t).
        let s: Series = EpsSeries::new(vec![term(mu1, "3 + 2*sqrtD").add(&term(mu2, "3 - 2*sqrtD"))], 0);
        let real = p.real_forms(&s).unwrap();
        let rates = p.collapsed_rates();
        for t in [0.0_f64, 0.3, 2.0] {
            let want = 2.0 * (-t).exp() * (3.0 * t.cos() - 4.0 * t.sin());
            assert!((real.eval_f64(0, 1.0, t, &rates, p.omega()) - want).abs() < 1e-14, "{t}");
        }
        let lone: Series = EpsSeries::new(vec![term(mu1, "3 + 2*sqrtD")], 0);
        assert!(matches!(p.real_forms(&lone), Err(RealFormError::Unpaired(_))));
        let wrong: Series = EpsSeries::new(vec![term(mu1, "3 + 2*sqrtD").add(&term(mu2, "3 + 2*sqrtD"))], 0);
        assert!(matches!(p.real_forms(&wrong), Err(RealFormError::Unpaired(_))));
    }
}
