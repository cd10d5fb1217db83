//! The operating angle left symbolic. cos s0 and sin s0 are not rational functions of s0, but
//! of its half-angle tangent T0 = tan(s0/2) they are: cos s0 = (1 − T0²)/(1 + T0²),
//! sin s0 = 2 T0/(1 + T0²) (the Weierstrass substitution). With T0 a parameter the expansion's
//! coefficients stay rational functions, so every angle but π (T0 → ∞; give `pi` exactly) is
//! one substitution away, irrational cosines included.

use crate::{GeneralExpansionError, OperatingAngle};
use twistcar_algebra::{rational, Polynomial, RationalFunction};
use twistcar_model::GeneralReduction;

/// The parameter that stands for tan(s0/2) in a symbolic operating angle's series.
pub const HALF_ANGLE_TANGENT: &str = "T0";

/// The operating angle an expansion is about: an exact one, or symbolic (its series in
/// T0 = tan(s0/2), through [`about_symbolic_angle`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ExpansionAngle {
    /// cos and sin rational.
    Exact(OperatingAngle),
    /// The angle a parameter, through its half-angle tangent.
    Symbolic,
}

impl ExpansionAngle {
    /// The name a symbolic angle is given and read back by (`--phi0 symbolic`).
    pub const SYMBOLIC: &'static str = "symbolic";

    /// Whether the locked vehicle moves straight (0 or π); a symbolic angle may turn.
    pub fn is_straight(self) -> bool {
        matches!(self, Self::Exact(a) if a.is_straight())
    }

    /// The angle the engine expands about: a symbolic one is 0 of the shifted reduction.
    pub fn exact(self) -> OperatingAngle {
        match self {
            Self::Exact(a) => a,
            Self::Symbolic => OperatingAngle::ZERO,
        }
    }

    /// The reduction the expansion takes: `reduction` itself about an exact angle, shifted to the
    /// offset from a symbolic one ([`about_symbolic_angle`]).
    pub fn reduction(self, reduction: GeneralReduction) -> Result<GeneralReduction, GeneralExpansionError> {
        match self {
            Self::Exact(_) => Ok(reduction),
            Self::Symbolic => about_symbolic_angle(&reduction),
        }
    }
}

impl From<OperatingAngle> for ExpansionAngle {
    fn from(a: OperatingAngle) -> Self {
        Self::Exact(a)
    }
}

impl From<crate::Configuration> for ExpansionAngle {
    fn from(c: crate::Configuration) -> Self {
        Self::Exact(c.into())
    }
}

/// The name `--phi0` reads back.
impl std::fmt::Display for ExpansionAngle {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Exact(a) => a.fmt(f),
            Self::Symbolic => f.write_str(Self::SYMBOLIC),
        }
    }
}

/// (cos s0, sin s0) as rational functions of T0 = tan(s0/2).
pub fn symbolic_cos_sin() -> (RationalFunction, RationalFunction) {
    let t = Polynomial::var(HALF_ANGLE_TANGENT);
    let t2 = t.pow(2);
    let one = Polynomial::one();
    let den = &one + &t2;
    let ratio = |num: Polynomial| RationalFunction::new(num, den.clone()).expect("1 + T0^2 is not zero");
    (ratio(&one - &t2), ratio(t.scale(&rational(2, 1))))
}

/// T0 = tan(s0/2) of an angle in radians (π itself has none).
pub fn half_angle_tangent(s0: f64) -> f64 {
    (0.5 * s0).tan()
}

/// The reduction as functions of x = s − s0 with s0 symbolic: expanded about x = 0, its series
/// are those about any s0, in T0.
pub fn about_symbolic_angle(reduction: &GeneralReduction) -> Result<GeneralReduction, GeneralExpansionError> {
    let functions = reduction.body.iter().chain(&reduction.rates).chain([&reduction.pivots]).chain(&reduction.torques);
    if functions.clone().any(|f| f.rf().variables().iter().any(|v| v == HALF_ANGLE_TANGENT)) {
        return Err(GeneralExpansionError::BaseMotion(format!(
            "the model uses the name {HALF_ANGLE_TANGENT}, which a symbolic operating angle's series use for \
             tan(s0/2): rename the model's parameter"
        )));
    }
    let (cos0, sin0) = symbolic_cos_sin();
    Ok(reduction.shifted(&cos0, &sin0)?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use twistcar_algebra::Ring;

    #[test]
    fn the_half_angle_point_is_on_the_unit_circle() {
        let (c, s) = symbolic_cos_sin();
        assert_eq!(c.mul(&c).add(&s.mul(&s)), RationalFunction::one());
        let t = half_angle_tangent(0.9);
        let (c, s) = ((1.0 - t * t) / (1.0 + t * t), 2.0 * t / (1.0 + t * t));
        assert!((c - 0.9f64.cos()).abs() < 1e-15 && (s - 0.9f64.sin()).abs() < 1e-15);
    }
}
