//! The mean motion at order ε² as an exact quadratic form in a gait's Fourier coefficients.
//!
//! Under s = s0 + ε g(t), g = Σ_{n ≤ H} (a_n sin nt + b_n cos nt), the ε² part of v_x and θ is
//! quadratic in (a, b): its mean forward acceleration (the coefficient of t in v_x,2; for a model
//! whose base motion has transients, the constant term of the steady v_x,2: the mean speed it
//! settles to) and its mean turning rate (the coefficient of t in θ_2) are x^T Q x. Q is derived,
//! not assumed: its diagonal from the expansion of each basis gait, its off-diagonal entries by
//! polarization, Q_ij = (m(g_i + g_j) − m(g_i) − m(g_j)) / 2.

use crate::angle::Configuration;
use crate::gait::{waveform_text, Gait};
use crate::general_angle::{expand_general_gait, expand_general_gait_at, GeneralExpansion, GeneralExpansionError};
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
}

impl MeanMeasure {
    /// `mean_acceleration` or `mean_speed`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Acceleration => "mean_acceleration",
            Self::Speed => "mean_speed",
        }
    }
}

/// The ε² quadratic forms of a model under gaits of H harmonics.
#[derive(Clone, Debug)]
pub struct GaitQuadraticForm {
    /// The driven shape.
    pub shape: String,
    /// The basis gaits: sin t, cos t, sin 2t, cos 2t, …
    pub basis: Vec<(u32, Trig)>,
    /// What `forward` measures.
    pub measure: MeanMeasure,
    /// Forward: x^T Q x is the mean forward acceleration (or speed) coefficient of ε².
    pub forward: Vec<Vec<RationalFunction>>,
    /// Turning: x^T R x is the mean turning rate coefficient of ε².
    pub turning: Vec<Vec<RationalFunction>>,
}

impl GaitQuadraticForm {
    /// The basis gait i as a trig polynomial.
    pub fn basis_waveform(&self, i: usize) -> PoissonSeries<Rational> {
        match self.basis[i] {
            (n, Trig::Sin) => PoissonSeries::sin(n),
            (n, Trig::Cos) => PoissonSeries::cos(n),
        }
    }

    /// The basis gaits' names in the `--gait` syntax.
    pub fn basis_names(&self) -> Vec<String> {
        (0..self.basis.len()).map(|i| waveform_text(&self.basis_waveform(i))).collect()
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
        let average = |q: &Vec<Vec<RationalFunction>>| {
            let d = self.basis.len();
            let mut out = vec![vec![RationalFunction::zero(); d]; d];
            let half = RationalFunction::constant(rational(1, 2));
            for i in (0..d).step_by(2) {
                let mean = q[i][i].add(&q[i + 1][i + 1]).mul(&half);
                out[i][i] = mean.clone();
                out[i + 1][i + 1] = mean;
            }
            out
        };
        Self { forward: average(&self.forward), turning: average(&self.turning), ..self.clone() }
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

/// (mean forward, mean turning) at ε² of one expansion.
fn means(e: &GeneralExpansion, measure: MeanMeasure) -> (RationalFunction, RationalFunction) {
    let steady = e.steady();
    let secular = PoissonKey::new(1, 0, Trig::Cos);
    let forward = match measure {
        MeanMeasure::Acceleration => steady.vx.coeff(2).coefficient(&secular),
        MeanMeasure::Speed => steady.vx.coeff(2).coefficient(&PoissonKey::new(0, 0, Trig::Cos)),
    };
    (forward, steady.theta.coeff(2).coefficient(&secular))
}

/// The forms for gaits of up to `harmonics` harmonics, symbolic or at `point` (parameters and
/// vx0 as exact constants).
pub fn gait_quadratic_form(
    reduction: &GeneralReduction,
    configuration: Configuration,
    harmonics: u32,
    point: Option<&HashMap<String, Rational>>,
) -> Result<GaitQuadraticForm, GeneralExpansionError> {
    let basis: Vec<(u32, Trig)> = (1..=harmonics).flat_map(|n| [(n, Trig::Sin), (n, Trig::Cos)]).collect();
    let expand = |g: PoissonSeries<Rational>| {
        let gait = Gait { shape: reduction.shape.clone(), waveform: g, triangles: Vec::new() };
        match point {
            Some(p) => expand_general_gait_at(reduction, configuration, &gait, 2, p, &mut |_, _| {}),
            None => expand_general_gait(reduction, configuration, &gait, 2, &mut |_, _| {}),
        }
    };
    let waveform = |i: usize| match basis[i] {
        (n, Trig::Sin) => PoissonSeries::sin(n),
        (n, Trig::Cos) => PoissonSeries::cos(n),
    };
    let first = expand(waveform(0))?;
    let measure = if first.has_transients() { MeanMeasure::Speed } else { MeanMeasure::Acceleration };
    let d = basis.len();
    let mut diagonal = vec![means(&first, measure)];
    for i in 1..d {
        diagonal.push(means(&expand(waveform(i))?, measure));
    }
    let zero = || vec![vec![RationalFunction::zero(); d]; d];
    let (mut forward, mut turning) = (zero(), zero());
    let half = RationalFunction::constant(rational(1, 2));
    for i in 0..d {
        forward[i][i] = diagonal[i].0.clone();
        turning[i][i] = diagonal[i].1.clone();
        for j in i + 1..d {
            let (f, t) = means(&expand(waveform(i).add(&waveform(j)))?, measure);
            let fij = f.sub(&diagonal[i].0).sub(&diagonal[j].0).mul(&half);
            let tij = t.sub(&diagonal[i].1).sub(&diagonal[j].1).mul(&half);
            forward[i][j] = fij.clone();
            forward[j][i] = fij;
            turning[i][j] = tij.clone();
            turning[j][i] = tij;
        }
    }
    Ok(GaitQuadraticForm { shape: reduction.shape.clone(), basis, measure, forward, turning })
}
