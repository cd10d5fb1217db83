//! A small gait's net motion per cycle: s(t) = s0 + ε ρ(t) over one period 2π moves the body by
//! exp(−ε² S F(s0)) + O(ε³) in the frame it started in, S = ∮ ρ₁ dρ₂ the signed area the gait's
//! path encloses (counterclockwise positive).

use crate::GeometryError;
use std::collections::HashMap;
use twistcar_algebra::{PoissonSeries, Rational, RationalFunction, Ring};

/// S/π for the gaits ρ₁(t), ρ₂(t) of the two shapes (trigonometric polynomials of period 2π):
/// ∮ ρ₁ dρ₂ = ∫₀^{2π} ρ₁ ρ̇₂ dt = 2π · mean(ρ₁ ρ̇₂). For ρ = (cos t, sin t), 1. `shapes` name
/// the two for the error of one that is not periodic.
pub fn enclosed_area_over_pi(rho: [&PoissonSeries<Rational>; 2], shapes: [&str; 2]) -> Result<Rational, GeometryError> {
    for (g, shape) in rho.iter().zip(shapes) {
        if g.terms().any(|(k, _)| k.t_power > 0 || k.has_rate()) {
            return Err(GeometryError::NotPeriodic { shape: shape.to_string() });
        }
    }
    let mean = rho[0].mul(&rho[1].derivative()).mean();
    Ok(mean.add(&mean))
}

/// The displacement per cycle of a gait about an operating point, to ε², exactly.
#[derive(Clone, Debug, PartialEq)]
pub struct CycleDisplacement {
    /// S/π: the signed area the gait's path ρ encloses, over π.
    pub area_over_pi: Rational,
    /// F(s0), the curvature at the operating point: (x, y, θ).
    pub curvature: [Rational; 3],
    /// The displacement per cycle over ε² π, −(S/π) F(s0): x, y in the frame the body started
    /// in, θ its turn.
    pub per_cycle: [Rational; 3],
    /// The mean velocity over ε² (the displacement per cycle over its period 2π): −(S/π) F(s0)/2.
    pub mean_velocity: [Rational; 3],
}

impl CycleDisplacement {
    /// From the curvature (x, y, θ), the operating point's values (each shape's cosine and
    /// sine, and any parameter left in it) and S/π. `point` names the operating point in the
    /// error where the curvature is not defined there.
    pub fn new(
        curvature: &[RationalFunction; 3],
        at: &HashMap<String, Rational>,
        area_over_pi: Rational,
        point: &str,
    ) -> Result<Self, GeometryError> {
        let mut f: [Rational; 3] = std::array::from_fn(|_| Rational::zero());
        for (slot, component) in f.iter_mut().zip(curvature) {
            *slot = component.eval_rational(at).map_err(|e| match e {
                twistcar_algebra::AlgebraError::DivisionByZero
                | twistcar_algebra::AlgebraError::VanishingDenominator { .. } => {
                    GeometryError::Singular { point: point.to_string() }
                }
                other => GeometryError::Algebra(other),
            })?;
        }
        let per_cycle = f.clone().map(|c| -(c * area_over_pi.clone()));
        let half = Rational::new(1.into(), 2.into());
        let mean_velocity = per_cycle.clone().map(|c| c * half.clone());
        Ok(Self { area_over_pi, curvature: f, per_cycle, mean_velocity })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_circle_encloses_pi_and_its_reverse_minus_pi() {
        let (c, s) = (PoissonSeries::<Rational>::cos(1), PoissonSeries::<Rational>::sin(1));
        assert_eq!(enclosed_area_over_pi([&c, &s], ["a", "b"]).unwrap(), Rational::from_integer(1.into()));
        assert_eq!(enclosed_area_over_pi([&s, &c], ["a", "b"]).unwrap(), Rational::from_integer((-1).into()));
        // In phase: a line segment, no area; a figure eight (cos t, sin 2t): none either.
        assert!(enclosed_area_over_pi([&s, &s], ["a", "b"]).unwrap().is_zero());
        let eight = PoissonSeries::<Rational>::sin(2);
        assert!(enclosed_area_over_pi([&c, &eight], ["a", "b"]).unwrap().is_zero());
        // An ellipse of semi-axes 2 and 3, traversed twice per period: 2 · 6π.
        let (c2, s2) = (PoissonSeries::<Rational>::cos(2), PoissonSeries::<Rational>::sin(2));
        let two = Rational::from_integer(2.into());
        let three = Rational::from_integer(3.into());
        let area = enclosed_area_over_pi([&c2.mul_coefficient(&two), &s2.mul_coefficient(&three)], ["a", "b"]);
        assert_eq!(area.unwrap(), Rational::from_integer(12.into()));
        let growing = PoissonSeries::<Rational>::t_power(1);
        assert!(matches!(enclosed_area_over_pi([&growing, &s], ["a", "b"]), Err(GeometryError::NotPeriodic { .. })));
    }
}
