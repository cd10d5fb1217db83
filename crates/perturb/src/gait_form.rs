//! The mean motion at order ε² as an exact quadratic form in a gait's Fourier coefficients.
//!
//! Under s = s0 + ε g(t), g = Σ_{n ≤ H} (a_n sin nt + b_n cos nt), the ε² part of v_x and θ is
//! quadratic in (a, b): its mean forward acceleration (the coefficient of t in v_x,2; for a model
//! whose base motion has transients, the constant term of the steady v_x,2: the mean speed it
//! settles to) and its mean turning rate (the coefficient of t in θ_2) are x^T Q x. Q is derived,
//! not assumed: its diagonal from the expansion of each basis gait, its off-diagonal entries by
//! polarization, Q_ij = (m(g_i + g_j) − m(g_i) − m(g_j)) / 2. With several shapes driven
//! ([`gait_quadratic_form_shapes`]) the basis is each shape's harmonics in turn, and the
//! couplings between shapes are the Lie-bracket (area-rule) terms of the literature, derived.

use crate::gait::{waveform_text, Gait};
use crate::general_angle::{
    expand_general_gait, expand_general_gait_at, expand_general_gaits, GeneralExpansion, GeneralExpansionError,
};
use crate::general_drive::{expand_general_steady, Drive};
use crate::initial::InitialValues;
use crate::OperatingAngle;
use std::collections::HashMap;
use twistcar_algebra::{rational, PoissonKey, PoissonSeries, Rational, RationalFunction, Ring, Trig};
use twistcar_model::GeneralReduction;

/// What the forward entry of the form measures.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MeanMeasure {
    /// The mean forward acceleration: the t-coefficient of v_x at ε² (no transients).
    Acceleration,
    /// The steady mean forward speed: the constant term of the steady v_x at ε² (with transients).
    Speed,
    /// A principally kinematic vehicle's mean forward velocity in the frame it started in (no
    /// momentum, so no acceleration): the constant term of v_x − θ v_y at ε², its displacement
    /// per period over 2π (the body frame turns by θ = O(ε) while it moves by v = O(ε)).
    Velocity,
}

impl MeanMeasure {
    /// `mean_acceleration`, `mean_speed` or `mean_velocity`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Acceleration => "mean_acceleration",
            Self::Speed => "mean_speed",
            Self::Velocity => "mean_velocity",
        }
    }
}

/// The ε² quadratic forms of a model under gaits of H harmonics.
#[derive(Clone, Debug)]
pub struct GaitQuadraticForm {
    /// The (first) driven shape.
    pub shape: String,
    /// The basis gaits: sin t, cos t, sin 2t, cos 2t, … (of each shape in turn).
    pub basis: Vec<(u32, Trig)>,
    /// The shape each basis gait drives.
    pub basis_shapes: Vec<String>,
    /// What `forward` measures.
    pub measure: MeanMeasure,
    /// Forward: x^T Q x is the mean forward acceleration (or speed) coefficient of ε².
    pub forward: Vec<Vec<RationalFunction>>,
    /// Turning: x^T R x is the mean turning rate coefficient of ε².
    pub turning: Vec<Vec<RationalFunction>>,
    /// Torque: x^T T x is the ε² coefficient of the mean squared torque Σ_j ⟨τ_j²⟩ the motion
    /// needs, summed over the shapes (under torque input, that of the input itself).
    pub torque_effort: Vec<Vec<RationalFunction>>,
}

impl GaitQuadraticForm {
    /// The basis gait i as a trig polynomial.
    pub fn basis_waveform(&self, i: usize) -> PoissonSeries<Rational> {
        basis_waveform(self.basis[i])
    }

    /// The basis gaits' names in the `--gait` syntax (`psi: sin(t)` where several shapes are driven).
    pub fn basis_names(&self) -> Vec<String> {
        let several = self.basis_shapes.iter().any(|s| *s != self.shape);
        (0..self.basis.len())
            .map(|i| {
                let w = waveform_text(&self.basis_waveform(i));
                if several {
                    format!("{}: {w}", self.basis_shapes[i])
                } else {
                    w
                }
            })
            .collect()
    }

    /// The coordinates of `gait` in the basis; `None` if it has a constant part or a harmonic
    /// above H.
    pub fn coordinates(&self, gait: &Gait) -> Option<Vec<Rational>> {
        let mut x = vec![rational(0, 1); self.basis.len()];
        for (key, c) in gait.waveform.terms() {
            let i = self.basis.iter().position(|b| *b == (key.harmonic, key.trig))?;
            x[i] = c.clone();
        }
        Some(x)
    }

    /// The forms averaged over the gait's start phase: g(t) → g(t + τ), τ uniform over a period,
    /// rotates each harmonic's (a_n, b_n) by nτ, so the mean keeps, for each harmonic, half the
    /// trace of its 2×2 block on the diagonal and drops every coupling between harmonics. This is
    /// the gait's own mean motion; the difference to the raw form is what the start contributes
    /// (a sleigh's neutral turning rate keeps the kick of the first half-cycle).
    pub fn phase_averaged(&self) -> Self {
        // Each 2×2 block between two (sin, cos) pairs of the same harmonic (of one shape or two)
        // keeps its rotation-invariant part, ((m11 + m22)/2) I + ((m12 − m21)/2) J; blocks
        // between different harmonics average to 0. For one shape Q is symmetric, so only the
        // diagonal blocks' half traces remain.
        let average = |q: &Vec<Vec<RationalFunction>>| {
            let d = self.basis.len();
            let mut out = vec![vec![RationalFunction::zero(); d]; d];
            let half = RationalFunction::constant(rational(1, 2));
            for i in (0..d).step_by(2) {
                for j in (0..d).step_by(2) {
                    if self.basis[i].0 != self.basis[j].0 {
                        continue;
                    }
                    let trace = q[i][j].add(&q[i + 1][j + 1]).mul(&half);
                    let twist = q[i][j + 1].sub(&q[i + 1][j]).mul(&half);
                    out[i][j] = trace.clone();
                    out[i + 1][j + 1] = trace;
                    out[i][j + 1] = twist.clone();
                    out[i + 1][j] = twist.neg();
                }
            }
            out
        };
        Self {
            forward: average(&self.forward),
            turning: average(&self.turning),
            torque_effort: average(&self.torque_effort),
            ..self.clone()
        }
    }

    /// Whether the mean motion is the same wherever in its cycle a gait starts.
    pub fn is_phase_invariant(&self) -> bool {
        let averaged = self.phase_averaged();
        averaged.forward == self.forward && averaged.turning == self.turning
    }

    /// x^T Q x for the forward form (`turning` false) or the turning form.
    pub fn value(&self, x: &[Rational], turning: bool) -> RationalFunction {
        let q = if turning { &self.turning } else { &self.forward };
        let mut acc = RationalFunction::zero();
        for (i, row) in q.iter().enumerate() {
            for (j, entry) in row.iter().enumerate() {
                let w = RationalFunction::constant(x[i].clone() * x[j].clone());
                acc = acc.add(&entry.mul(&w));
            }
        }
        acc
    }
}

/// (mean forward, mean turning, mean squared torque) at ε² of one expansion.
fn means(e: &GeneralExpansion, measure: MeanMeasure) -> [RationalFunction; 3] {
    let steady = e.steady();
    let secular = PoissonKey::new(1, 0, Trig::Cos);
    let forward = match measure {
        MeanMeasure::Acceleration => steady.vx.coeff(2).coefficient(&secular),
        MeanMeasure::Speed => steady.vx.coeff(2).coefficient(&PoissonKey::new(0, 0, Trig::Cos)),
        MeanMeasure::Velocity => {
            let turned = steady.theta.coeff(1).mul(&steady.vy.coeff(1));
            steady.vx.coeff(2).sub(&turned).coefficient(&PoissonKey::new(0, 0, Trig::Cos))
        }
    };
    let torques = std::iter::once(&steady.tau).chain(steady.other_torques.iter().map(|(_, t)| t));
    let squared = torques.fold(RationalFunction::zero(), |acc, t| {
        let t1 = t.coeff(1);
        acc.add(&t1.mul(&t1).mean())
    });
    [forward, steady.theta.coeff(2).coefficient(&secular), squared]
}

/// (forward, turning, squared torque) means at ε², and what the forward one measures.
type Means = ([RationalFunction; 3], MeanMeasure);
/// A square matrix of exact entries.
type Form = Vec<Vec<RationalFunction>>;

/// Q from the means of the basis gaits and their pairwise sums: `means_of(combination)` expands
/// the gait Σ_{i ∈ combination} basis_i and returns (forward, turning) at ε².
fn polarize(
    d: usize,
    means_of: &dyn Fn(&[usize]) -> Result<Means, GeneralExpansionError>,
) -> Result<(MeanMeasure, [Form; 3]), GeneralExpansionError> {
    let (first, measure) = means_of(&[0])?;
    let mut diagonal = vec![first];
    for i in 1..d {
        diagonal.push(means_of(&[i])?.0);
    }
    let mut forms: [Form; 3] = std::array::from_fn(|_| vec![vec![RationalFunction::zero(); d]; d]);
    let half = RationalFunction::constant(rational(1, 2));
    for i in 0..d {
        for (m, form) in forms.iter_mut().enumerate() {
            form[i][i] = diagonal[i][m].clone();
        }
        for j in i + 1..d {
            let pair = means_of(&[i, j])?.0;
            for (m, form) in forms.iter_mut().enumerate() {
                let fij = pair[m].sub(&diagonal[i][m]).sub(&diagonal[j][m]).mul(&half);
                form[i][j] = fij.clone();
                form[j][i] = fij;
            }
        }
    }
    Ok((measure, forms))
}

/// The basis gaits sin t, cos t, …, sin Ht, cos Ht of each of `shapes` in turn, and the shape
/// each drives.
pub(crate) fn harmonic_basis(shapes: &[String], harmonics: u32) -> (Vec<(u32, Trig)>, Vec<String>) {
    let per_shape: Vec<(u32, Trig)> = (1..=harmonics).flat_map(|n| [(n, Trig::Sin), (n, Trig::Cos)]).collect();
    let basis = shapes.iter().flat_map(|_| per_shape.iter().copied()).collect();
    let basis_shapes = shapes.iter().flat_map(|s| per_shape.iter().map(move |_| s.clone())).collect();
    (basis, basis_shapes)
}

/// The gaits of a combination of basis gaits: one per shape the combination drives, the sum of
/// its basis gaits of that shape.
fn combined_gaits(basis: &[(u32, Trig)], basis_shapes: &[String], combination: &[usize]) -> Vec<Gait> {
    let mut gaits: Vec<Gait> = Vec::new();
    for &i in combination {
        let w = basis_waveform(basis[i]);
        match gaits.iter_mut().find(|g| g.shape == basis_shapes[i]) {
            Some(g) => g.waveform = g.waveform.add(&w),
            None => gaits.push(Gait {
                shape: basis_shapes[i].clone(),
                waveform: w,
                triangles: Vec::new(),
                squares: Vec::new(),
            }),
        }
    }
    gaits
}

/// A basis gait as a trig polynomial.
pub(crate) fn basis_waveform(b: (u32, Trig)) -> PoissonSeries<Rational> {
    match b {
        (n, Trig::Sin) => PoissonSeries::sin(n),
        (n, Trig::Cos) => PoissonSeries::cos(n),
    }
}

/// The measure an expansion's mean is read with: the velocity of a principally kinematic
/// vehicle (no momentum), the speed it settles to where it has transients, else the
/// acceleration.
pub(crate) fn measure_of(e: &GeneralExpansion) -> MeanMeasure {
    if e.momenta.is_empty() {
        MeanMeasure::Velocity
    } else if e.has_transients() {
        MeanMeasure::Speed
    } else {
        MeanMeasure::Acceleration
    }
}

/// The forms for gaits of up to `harmonics` harmonics, symbolic or at `point` (parameters and
/// vx0 as exact constants).
pub fn gait_quadratic_form(
    reduction: &GeneralReduction,
    s0: impl Into<OperatingAngle> + Copy,
    harmonics: u32,
    point: Option<&HashMap<String, Rational>>,
) -> Result<GaitQuadraticForm, GeneralExpansionError> {
    let (basis, basis_shapes) = harmonic_basis(std::slice::from_ref(&reduction.shape), harmonics);
    let means_of = |combination: &[usize]| {
        let waveform = combination.iter().fold(PoissonSeries::zero(), |acc, &i| acc.add(&basis_waveform(basis[i])));
        let gait = Gait { shape: reduction.shape.clone(), waveform, triangles: Vec::new(), squares: Vec::new() };
        let e = match point {
            Some(p) => expand_general_gait_at(reduction, s0, &gait, 2, p, &mut |_, _| {}),
            None => expand_general_gait(reduction, s0, &gait, 2, &mut |_, _| {}),
        }?;
        let measure = measure_of(&e);
        Ok((means(&e, measure), measure))
    };
    let (measure, [forward, turning, torque_effort]) = polarize(basis.len(), &means_of)?;
    Ok(GaitQuadraticForm {
        shape: reduction.shape.clone(),
        basis,
        basis_shapes,
        measure,
        forward,
        turning,
        torque_effort,
    })
}

/// The forms for gaits of several shapes at once, each of up to `harmonics` harmonics: `moving`
/// is the reduction with every shape moving ([`twistcar_model::reduce_general_moving`]), the
/// basis each of `shapes` in turn (sin t, cos t, sin 2t, … of the first, then of the next).
pub fn gait_quadratic_form_shapes(
    moving: &GeneralReduction,
    s0: impl Into<OperatingAngle> + Copy,
    shapes: &[String],
    harmonics: u32,
    point: Option<&HashMap<String, Rational>>,
) -> Result<GaitQuadraticForm, GeneralExpansionError> {
    let (basis, basis_shapes) = harmonic_basis(shapes, harmonics);
    let means_of = |combination: &[usize]| {
        let gaits = combined_gaits(&basis, &basis_shapes, combination);
        let e = expand_general_gaits(moving, s0, &gaits, 2, point, &mut |_, _| {})?;
        let measure = measure_of(&e);
        Ok((means(&e, measure), measure))
    };
    let (measure, [forward, turning, torque_effort]) = polarize(basis.len(), &means_of)?;
    let shape = shapes.first().cloned().unwrap_or_default();
    Ok(GaitQuadraticForm { shape, basis, basis_shapes, measure, forward, turning, torque_effort })
}

/// The forms for torque waveforms τ = ε g(t) of up to `harmonics` harmonics on the first shape
/// (the others held), symbolic or at `point`: the same polarization over the steady solutions of
/// the torque input. The forward entry measures what the shape input's does (the mean
/// acceleration, or the mean speed where the forward motion is damped: read from the shape input's
/// base motion, which the torque input shares). An error where the shape's steady response is not
/// periodic (a free shape at rest drifts under any torque): no mean motion to form.
pub fn torque_quadratic_form(
    reduction: &GeneralReduction,
    s0: impl Into<OperatingAngle> + Copy,
    harmonics: u32,
    point: Option<&HashMap<String, Rational>>,
) -> Result<GaitQuadraticForm, GeneralExpansionError> {
    let sine = Gait::sine(&reduction.shape);
    let base = match point {
        Some(p) => expand_general_gait_at(reduction, s0, &sine, 1, p, &mut |_, _| {}),
        None => expand_general_gait(reduction, s0, &sine, 1, &mut |_, _| {}),
    }?;
    let measure = measure_of(&base);
    let (basis, basis_shapes) = harmonic_basis(std::slice::from_ref(&reduction.shape), harmonics);
    let means_of = |combination: &[usize]| {
        let waveform = combination.iter().fold(PoissonSeries::zero(), |acc, &i| acc.add(&basis_waveform(basis[i])));
        let torque = Gait { shape: reduction.shape.clone(), waveform, triangles: Vec::new(), squares: Vec::new() };
        // The steady series (no eigenvalue needed where the transients have no closed form).
        let none = InitialValues::none();
        let e = expand_general_steady(reduction, s0, Drive::Torque(Some(&torque)), 2, point, &none, &mut |_, _| {})?;
        let response = e.steady().phi.coeff(1);
        if response.terms().any(|(k, _)| k.t_power > 0) {
            // A moving base restores the shape of some vehicles; say so only where the base is at rest.
            let moving = point.and_then(|p| p.get("vx0")).is_some_and(|v| *v != rational(0, 1));
            let hint = if moving { "" } else { "; where the motion restores the shape, give a moving base, vx0 > 0" };
            return Err(GeneralExpansionError::BaseMotion(format!(
                "the shape's steady response to the torque {} is not periodic ({} grows like t: nothing restores or \
                 damps it at this base motion{hint})",
                waveform_text(&torque.waveform),
                reduction.shape
            )));
        }
        Ok((means(&e, measure), measure))
    };
    let (measure, [forward, turning, torque_effort]) = polarize(basis.len(), &means_of)?;
    Ok(GaitQuadraticForm {
        shape: reduction.shape.clone(),
        basis,
        basis_shapes,
        measure,
        forward,
        turning,
        torque_effort,
    })
}

/// The forms for torque waveforms on several shapes at once (the basis each of `shapes` in
/// turn, as [`gait_quadratic_form_shapes`]), through the reduction with every shape moving: the
/// polarization over the steady solutions under τ_j = ε g_j(t), every shape of `shapes` under its
/// torque (zero where a combination gives none). The forward entry measures what the shape input's does. An error where a
/// driven shape's steady response is not periodic (nothing restores or damps it: it drifts).
pub fn torque_quadratic_form_shapes(
    moving: &GeneralReduction,
    s0: impl Into<OperatingAngle> + Copy,
    shapes: &[String],
    harmonics: u32,
    point: Option<&HashMap<String, Rational>>,
) -> Result<GaitQuadraticForm, GeneralExpansionError> {
    let sine = Gait::sine(&moving.shape);
    let measure = measure_of(&expand_general_gaits(moving, s0, std::slice::from_ref(&sine), 1, point, &mut |_, _| {})?);
    let (basis, basis_shapes) = harmonic_basis(shapes, harmonics);
    let means_of = |combination: &[usize]| {
        // Every shape under a torque (zero where the combination has none): a shape held instead
        // would be another vehicle, and the means would not be one quadratic form.
        let mut torques = combined_gaits(&basis, &basis_shapes, combination);
        for shape in shapes {
            if !torques.iter().any(|g| &g.shape == shape) {
                let zero = PoissonSeries::zero();
                torques.push(Gait { shape: shape.clone(), waveform: zero, triangles: Vec::new(), squares: Vec::new() });
            }
        }
        let none = InitialValues::none();
        let e = expand_general_steady(moving, s0, Drive::Torques(&torques), 2, point, &none, &mut |_, _| {})?;
        let steady = e.steady();
        let responses = std::iter::once((&steady.shape, &steady.phi))
            .chain(steady.other_shapes.iter().map(|(shape, x)| (shape, x)));
        for (shape, x) in responses {
            if x.coeff(1).terms().any(|(k, _)| k.t_power > 0) {
                let text: Vec<String> =
                    torques.iter().filter(|g| !g.waveform.is_zero()).map(|g| format!("{g}")).collect();
                return Err(GeneralExpansionError::BaseMotion(format!(
                    "the steady response of {shape} to the torques {} is not periodic ({shape} grows like t: nothing \
                     restores or damps it at this base motion)",
                    text.join(", ")
                )));
            }
        }
        Ok((means(&e, measure), measure))
    };
    let (measure, [forward, turning, torque_effort]) = polarize(basis.len(), &means_of)?;
    let shape = shapes.first().cloned().unwrap_or_default();
    Ok(GaitQuadraticForm { shape, basis, basis_shapes, measure, forward, turning, torque_effort })
}
