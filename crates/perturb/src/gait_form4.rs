//! The mean forward motion at order ε⁴ as an exact quartic form in a gait's Fourier coefficients,
//! at a parameter point.
//!
//! Under s = s0 + ε g(t), g = Σ x_i b_i(t) over the basis gaits b_i (sin t, cos t, sin 2t, …), the
//! ε⁴ part of the mean forward acceleration (the t-coefficient of v_x at ε⁴; for a model with
//! transients, the constant term of the steady v_x: the mean speed it settles to) is a homogeneous
//! quartic m₄(x) = Σ_{|α| = 4} q_α x^α. It is found by interpolation: m₄ is expanded at the lattice
//! points x = α (every |α| = 4, as many as there are coefficients; the lattice of the simplex is
//! unisolvent for polynomials of degree 4), and the exact linear system solved. Where the ε² form
//! is a tie (every gait of equal effort moves a vehicle of the paper's form alike), m₄ is what tells them apart.
//! The same for torque waveforms τ = ε g(t) ([`torque_quartic_form`]).

use crate::gait::Gait;
use crate::gait_form::MeanMeasure;
use crate::general_angle::{expand_general_gait_at, expand_general_gaits, GeneralExpansion, GeneralExpansionError};
use crate::general_drive::{expand_general_steady, Drive};
use crate::initial::InitialValues;
use crate::OperatingAngle;
use std::collections::HashMap;
use twistcar_algebra::{rational, PoissonKey, PoissonSeries, Rational, Ring, Trig};
use twistcar_model::GeneralReduction;

/// The ε⁴ quartic form of a model at a point.
#[derive(Clone, Debug)]
pub struct GaitQuarticForm {
    /// The (first) driven shape.
    pub shape: String,
    /// The basis gaits: sin t, cos t, sin 2t, cos 2t, … (of each shape in turn).
    pub basis: Vec<(u32, Trig)>,
    /// The shape each basis gait drives.
    pub basis_shapes: Vec<String>,
    /// What the form measures.
    pub measure: MeanMeasure,
    /// (exponents α over the basis, q_α), every |α| = 4 (zeros included), in lexicographic order.
    pub terms: Vec<(Vec<u32>, Rational)>,
}

impl GaitQuarticForm {
    /// m₄(x) = Σ q_α x^α.
    pub fn value(&self, x: &[Rational]) -> Rational {
        self.terms.iter().map(|(a, q)| q * monomial(a, x)).fold(rational(0, 1), |acc, v| acc + v)
    }

    /// m₄(x) in floating point (for searching over gaits).
    pub fn value_f64(&self, x: &[f64]) -> f64 {
        self.terms
            .iter()
            .map(|(a, q)| {
                twistcar_algebra::rational_to_f64(q) * a.iter().zip(x).map(|(&k, v)| v.powi(k as i32)).product::<f64>()
            })
            .sum()
    }
}

/// x^α.
fn monomial(alpha: &[u32], x: &[Rational]) -> Rational {
    alpha.iter().zip(x).fold(rational(1, 1), |acc, (&k, xi)| acc * num_pow(xi, k))
}

fn num_pow(x: &Rational, k: u32) -> Rational {
    (0..k).fold(rational(1, 1), |acc, _| acc * x)
}

/// Every exponent vector of n entries summing to `degree`, in lexicographic order (largest first).
fn compositions(n: usize, degree: u32) -> Vec<Vec<u32>> {
    if n == 1 {
        return vec![vec![degree]];
    }
    let mut out = Vec::new();
    for first in (0..=degree).rev() {
        for rest in compositions(n - 1, degree - first) {
            out.push(std::iter::once(first).chain(rest).collect());
        }
    }
    out
}

/// The largest number of harmonics whose quartic form is computed (35 expansions at H = 2, 330 at
/// H = 4: 2.6 s for the default vehicle; the count grows like (2H)⁴/24).
pub const MAX_QUARTIC_HARMONICS: u32 = 4;

/// The ε⁴ form for gaits of up to `harmonics` harmonics at `point` (every parameter, and vx0).
pub fn gait_quartic_form(
    reduction: &GeneralReduction,
    s0: impl Into<OperatingAngle> + Copy,
    harmonics: u32,
    point: &HashMap<String, Rational>,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<GaitQuarticForm, GeneralExpansionError> {
    let shapes = [reduction.shape.clone()];
    interpolate(&shapes, harmonics, None, progress, &|gaits: Vec<Gait>| {
        let gait = gaits.into_iter().next().expect("one shape, one gait");
        expand_general_gait_at(reduction, s0, &gait, 4, point, &mut |_, _| {})
    })
}

/// The ε⁴ form of torque waveforms τ = ε g(t) on the (first) shape of a one-shape reduction, at
/// `point`: the ε⁴ part of the mean forward motion of the steady solution, measured as
/// [`crate::torque_quadratic_form`] measures the ε² part (acceleration unless the shape input's
/// base motion has transients).
pub fn torque_quartic_form(
    reduction: &GeneralReduction,
    s0: impl Into<OperatingAngle> + Copy,
    harmonics: u32,
    point: &HashMap<String, Rational>,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<GaitQuarticForm, GeneralExpansionError> {
    let sine = Gait::sine(&reduction.shape);
    let measure =
        crate::gait_form::measure_of(&expand_general_gait_at(reduction, s0, &sine, 1, point, &mut |_, _| {})?);
    let shapes = [reduction.shape.clone()];
    interpolate(&shapes, harmonics, Some(measure), progress, &|gaits: Vec<Gait>| {
        let torque = gaits.into_iter().next().expect("one shape, one torque");
        expand_general_steady(
            reduction,
            s0,
            Drive::Torque(Some(&torque)),
            4,
            Some(point),
            &InitialValues::none(),
            &mut |_, _| {},
        )
    })
}

/// The ε⁴ form for gaits of several shapes at once, each of up to `harmonics` harmonics (the
/// basis each of `shapes` in turn, as [`crate::gait_quadratic_form_shapes`]): `moving` is the
/// reduction with every shape moving.
pub fn gait_quartic_form_shapes(
    moving: &GeneralReduction,
    s0: impl Into<OperatingAngle> + Copy,
    shapes: &[String],
    harmonics: u32,
    point: &HashMap<String, Rational>,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<GaitQuarticForm, GeneralExpansionError> {
    interpolate(shapes, harmonics, None, progress, &|gaits: Vec<Gait>| {
        expand_general_gaits(moving, s0, &gaits, 4, Some(point), &mut |_, _| {})
    })
}

/// m₄ interpolated at the simplex lattice: `expand(gaits)` runs the order-4 expansion under one
/// gait per shape; `measure` what is measured (`None`: the mean speed where the expansion has
/// transients, else the mean acceleration); `progress(k, n)` after each of the n expansions.
fn interpolate(
    shapes: &[String],
    harmonics: u32,
    measure: Option<MeanMeasure>,
    progress: &mut dyn FnMut(usize, usize),
    expand: &dyn Fn(Vec<Gait>) -> Result<GeneralExpansion, GeneralExpansionError>,
) -> Result<GaitQuarticForm, GeneralExpansionError> {
    if !(1..=MAX_QUARTIC_HARMONICS).contains(&harmonics) {
        return Err(GeneralExpansionError::Gait(format!(
            "the eps^4 form is computed for 1 to {MAX_QUARTIC_HARMONICS} harmonics, not {harmonics}"
        )));
    }
    let (basis, basis_shapes) = crate::gait_form::harmonic_basis(shapes, harmonics);
    let lattice = compositions(basis.len(), 4);
    let given = measure;
    let mut measure = MeanMeasure::Acceleration;
    let mut rhs = Vec::with_capacity(lattice.len());
    for (done, alpha) in lattice.iter().enumerate() {
        progress(done, lattice.len());
        let gaits: Vec<Gait> = shapes
            .iter()
            .map(|shape| {
                let waveform = basis.iter().zip(&basis_shapes).zip(alpha).filter(|((_, s), _)| *s == shape).fold(
                    PoissonSeries::<Rational>::zero(),
                    |acc, ((&b, _), &k)| {
                        acc.add(&crate::gait_form::basis_waveform(b).scale(&rational(i64::from(k), 1)))
                    },
                );
                Gait { shape: shape.clone(), waveform, triangles: Vec::new(), squares: Vec::new() }
            })
            .collect();
        let e = expand(gaits)?;
        measure = given.unwrap_or_else(|| crate::gait_form::measure_of(&e));
        let key = match measure {
            MeanMeasure::Acceleration => PoissonKey::new(1, 0, Trig::Cos),
            MeanMeasure::Speed => PoissonKey::new(0, 0, Trig::Cos),
            MeanMeasure::Velocity => return Err(GeneralExpansionError::Gait(
                "the eps^4 form of a principally kinematic vehicle's mean velocity (no momentum) is not built yet: \
                     its frame terms at eps^4 (theta times v_y to third order) are not derived"
                    .into(),
            )),
        };
        let m = e.steady().vx.coeff(4).coefficient(&key);
        rhs.push(m.as_constant().ok_or_else(|| {
            GeneralExpansionError::Gait("the eps^4 form is computed at a point that names every parameter".into())
        })?);
    }
    let x: Vec<Vec<Rational>> =
        lattice.iter().map(|a| a.iter().map(|&k| rational(i64::from(k), 1)).collect()).collect();
    let matrix: Vec<Vec<Rational>> = x.iter().map(|xs| lattice.iter().map(|a| monomial(a, xs)).collect()).collect();
    let q = solve(matrix, rhs).ok_or_else(|| {
        GeneralExpansionError::Gait("the interpolation of the eps^4 form is singular (a bug: report it)".into())
    })?;
    Ok(GaitQuarticForm {
        shape: shapes[0].clone(),
        basis,
        basis_shapes,
        measure,
        terms: lattice.into_iter().zip(q).collect(),
    })
}

/// A x = b over the rationals by Gaussian elimination with a nonzero pivot; None if singular.
fn solve(mut a: Vec<Vec<Rational>>, mut b: Vec<Rational>) -> Option<Vec<Rational>> {
    let n = b.len();
    for col in 0..n {
        let pivot = (col..n).find(|&r| a[r][col] != rational(0, 1))?;
        a.swap(col, pivot);
        b.swap(col, pivot);
        let pivot_row = a[col].clone();
        let pivot_rhs = b[col].clone();
        for (r, (row, rhs)) in a.iter_mut().zip(b.iter_mut()).enumerate() {
            if r != col && row[col] != rational(0, 1) {
                let f = &row[col] / &pivot_row[col];
                for (v, p) in row[col..].iter_mut().zip(&pivot_row[col..]) {
                    *v -= &f * p;
                }
                *rhs -= &f * &pivot_rhs;
            }
        }
    }
    Some((0..n).map(|i| &b[i] / &a[i][i]).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_lattice_has_one_point_per_coefficient_and_interpolates_exactly() {
        assert_eq!(compositions(2, 4).len(), 5);
        assert_eq!(compositions(4, 4).len(), 35);
        // A known quartic in 3 variables is recovered from its lattice values.
        let lattice = compositions(3, 4);
        let truth: Vec<Rational> = (0..lattice.len()).map(|i| rational(i as i64 - 7, 3)).collect();
        let value = |x: &[Rational]| {
            lattice.iter().zip(&truth).map(|(a, q)| q * monomial(a, x)).fold(rational(0, 1), |s, v| s + v)
        };
        let points: Vec<Vec<Rational>> =
            lattice.iter().map(|a| a.iter().map(|&k| rational(i64::from(k), 1)).collect()).collect();
        let matrix = points.iter().map(|p| lattice.iter().map(|a| monomial(a, p)).collect()).collect();
        let rhs = points.iter().map(|p| value(p)).collect();
        assert_eq!(solve(matrix, rhs), Some(truth));
    }
}
