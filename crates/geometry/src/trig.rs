//! Rational functions of several angles' cosines and sines in one canonical form: denominators
//! free of the sines, numerators of degree ≤ 1 in each sine, lowest terms. Over ℚ(c₁, c₂, …) the
//! ring with sᵢ² = 1 − cᵢ² is a field with basis the products of distinct sines, so equal
//! functions of the angles have equal forms (the model crate's `ShapeFunction` does this for
//! the driven shape alone).

use twistcar_algebra::{AlgebraError, Polynomial, RationalFunction, Ring};
use twistcar_model::trig_reduce_in;

/// One angle's (cos, sin) variable names.
pub(crate) type Angle = (String, String);

/// `p` with every sᵢ² rewritten as 1 − cᵢ².
fn reduce_all(p: &Polynomial, angles: &[Angle]) -> Polynomial {
    angles.iter().fold(p.clone(), |p, (c, s)| trig_reduce_in(&p, c, s))
}

/// `r` in the canonical form over `angles`.
pub(crate) fn canonical(r: &RationalFunction, angles: &[Angle]) -> Result<RationalFunction, AlgebraError> {
    let mut num = reduce_all(r.numer(), angles);
    let mut den = reduce_all(r.denom(), angles);
    for (_, s) in angles {
        if den.degree_in(s) == 0 {
            continue;
        }
        // (d0 + s d1)(d0 − s d1) = d0² − (1 − c²) d1²: free of s, and of the sines cleared before.
        let parts = den.coefficients_in(s);
        let conj = &parts[0] - &(&parts[1] * &Polynomial::var(s));
        num = reduce_all(&(&num * &conj), angles);
        den = reduce_all(&(&den * &conj), angles);
    }
    RationalFunction::new(num, den)
}

/// d/dα of `r` for the angle `(cos α, sin α)`: dc/dα = −s, ds/dα = c, in canonical form.
pub(crate) fn d_dangle(
    r: &RationalFunction,
    angle: &Angle,
    angles: &[Angle],
) -> Result<RationalFunction, AlgebraError> {
    let (c, s) = (RationalFunction::var(&angle.0), RationalFunction::var(&angle.1));
    canonical(&r.derivative(&angle.0).mul(&s.neg()).add(&r.derivative(&angle.1).mul(&c)), angles)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn angles() -> Vec<Angle> {
        vec![("c1".into(), "s1".into()), ("c2".into(), "s2".into())]
    }

    #[test]
    fn equal_functions_of_two_angles_have_one_form() {
        let a = canonical(&"(s1^2 + c1^2)*s2/(1 + s1)".parse().unwrap(), &angles()).unwrap();
        let b = canonical(&"s2*(1 - s1)/c1^2".parse().unwrap(), &angles()).unwrap();
        assert_eq!(a, b);
        let d = d_dangle(&"s1*c2".parse().unwrap(), &angles()[0], &angles()).unwrap();
        assert_eq!(d, canonical(&"c1*c2".parse().unwrap(), &angles()).unwrap());
        let d = d_dangle(&"1/(2 + c2)".parse().unwrap(), &angles()[1], &angles()).unwrap();
        assert_eq!(d, canonical(&"s2/(2 + c2)^2".parse().unwrap(), &angles()).unwrap());
    }
}
