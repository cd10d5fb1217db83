//! The data of Figs. 6–8 (torque input): simulations of the full model beside the steady
//! series, the averaged mean speed (31) and the improved solution of Section 3.3, and the
//! long-time decay of the oscillations.

use crate::{simulate_torque, ParameterPoint};
use std::collections::HashMap;
use twistcar_algebra::{rational_to_f64, RationalFunction};
use twistcar_paper_vehicle::{BodyModel, BodyVelocity, Sample, Vehicle};
use twistcar_perturb::{expand_torque, mean_speed, slow_dynamics, table2, Configuration, SlowDynamics, TorqueMode};
use twistcar_verify::VerifyError;

/// The paper's vehicle for Figs. 6–8: α = 0.2, β = 0.5.
const ALPHA: f64 = 0.2;
const BETA: f64 = 0.5;

fn steady(order: usize) -> Result<twistcar_perturb::TorqueExpansion, VerifyError> {
    let reduced = twistcar_model::reduce(&twistcar_shipped::twistcar())?;
    expand_torque(&reduced, Configuration::Zero, TorqueMode::Steady, order, &mut |_, _| {}).map_err(VerifyError::from)
}

/// Table 2 as f64 functions of the mean speed at α = 0.2, β = 0.5.
struct Table2At {
    entries: Vec<(&'static str, RationalFunction)>,
}

impl Table2At {
    fn get(&self, name: &str, v: f64) -> f64 {
        let point: HashMap<String, f64> =
            [("alpha".to_string(), ALPHA), ("beta".to_string(), BETA), ("v0".to_string(), v)].into_iter().collect();
        let r = &self.entries.iter().find(|(n, _)| *n == name).expect("Table 2 entry").1;
        r.eval_f64(&point).unwrap_or(f64::NAN)
    }
    /// φ₁, θ₁ of (22), (25) at mean speed v.
    fn phi(&self, eps: f64, t: f64, v: f64) -> f64 {
        eps * (self.get("b_phi", v) * t.sin() + self.get("c_phi", v) * t.cos())
    }
    /// θ₁ with the oscillation at mean speed v and the mean fixed by θ(0) = 0 at v0: θ̇ has no
    /// mean at leading order, so its constant c_θ comes from the initial condition and does not
    /// follow v̄ (following it, as a literal v0 → v̄ would, makes the error grow).
    fn theta(&self, eps: f64, t: f64, v: f64, v0: f64) -> f64 {
        eps * (self.get("c_theta", v0) + self.get("b_theta", v) * t.sin() - self.get("c_theta", v) * t.cos())
    }
}

/// v̄(t) of (31) at α = 0.2, β = 0.5.
struct MeanSpeed {
    p: Vec<f64>,
    q: Vec<f64>,
}

impl MeanSpeed {
    fn of(s: &SlowDynamics) -> Result<Self, VerifyError> {
        let point: HashMap<String, twistcar_algebra::Rational> = [
            ("alpha".to_string(), twistcar_algebra::rational(1, 5)),
            ("beta".to_string(), twistcar_algebra::rational(1, 2)),
        ]
        .into_iter()
        .collect();
        let f = |cs: &[RationalFunction]| -> Result<Vec<f64>, VerifyError> {
            cs.iter().map(|c| c.eval_rational(&point).map(|q| rational_to_f64(&q)).map_err(VerifyError::from)).collect()
        };
        Ok(Self { p: f(&s.inverse_rate)?, q: f(&s.implicit)? })
    }
    fn at(&self, vbar0: f64, eps: f64, t: f64) -> f64 {
        let h = |cs: &[f64], x: f64| cs.iter().rev().fold(0.0, |a, c| a * x + c);
        mean_speed(&|x| h(&self.q, x), &|x| h(&self.p, x), vbar0, eps, t)
    }
}

/// The reduced forward speed v of a sample (projection of the body velocity on w_v).
fn reduced_speed(body: &BodyModel, s: &Sample) -> f64 {
    let vb = BodyVelocity::new(s.vx, s.vy, s.thetadot, s.phidot);
    body.reduced_coordinates(s.phi, &vb).0
}

fn vehicle() -> Vehicle {
    Vehicle::nondimensional(ALPHA, BETA)
}

fn point(v0: (i64, i64)) -> ParameterPoint {
    ParameterPoint { alpha: (1, 5), beta: (1, 2), v0 }
}

/// Fig. 6: simulation against the leading-order steady solution (26), (22), (25).
#[derive(Clone, Debug)]
pub struct Fig6Data {
    /// The torque amplitude ε.
    pub eps: f64,
    /// The base speed v0 (the steady solution's).
    pub v0: f64,
    /// Sample times.
    pub t: Vec<f64>,
    /// v_x from the integration.
    pub vx_simulated: Vec<f64>,
    /// v_x from the leading-order steady solution.
    pub vx_series: Vec<f64>,
    /// φ − φ0 from the integration.
    pub phi_simulated: Vec<f64>,
    /// φ − φ0 from the series.
    pub phi_series: Vec<f64>,
    /// θ from the integration.
    pub theta_simulated: Vec<f64>,
    /// θ from the series.
    pub theta_series: Vec<f64>,
}

/// Computes Fig. 6 (α = 0.2, β = 0.5, v0 = 3, ε = 0.25, t ∈ [0, 60]).
pub fn fig6_data() -> Result<Fig6Data, VerifyError> {
    let (eps, v0) = (0.25, 3.0);
    let e = steady(2)?;
    let p = point((3, 1));
    let exact = p.exact();
    let at = |s: &twistcar_perturb::Series| twistcar_perturb::at_point(s, &exact).map_err(VerifyError::from);
    let (vx, phi, theta) = (at(&e.vx)?, at(&e.phi)?, at(&e.theta)?);
    let sim = simulate_torque(Configuration::Zero, &p, eps, 60.0)?;
    let t: Vec<f64> = (0..=1200).map(|i| i as f64 * 0.05).collect();
    let samples: Vec<Sample> = t.iter().map(|&x| sim.sample(x).expect("inside")).collect();
    let series = |s: &twistcar_algebra::EpsSeries<twistcar_algebra::PoissonSeries<twistcar_algebra::Rational>>, n| {
        t.iter().map(|&x| twistcar_verify::eval(s, n, eps, x, &[])).collect::<Vec<f64>>()
    };
    Ok(Fig6Data {
        eps,
        v0,
        vx_simulated: samples.iter().map(|s| s.vx).collect(),
        vx_series: series(&vx, 2),
        phi_simulated: samples.iter().map(|s| s.phi).collect(),
        phi_series: series(&phi, 1),
        theta_simulated: samples.iter().map(|s| s.theta).collect(),
        theta_series: series(&theta, 1),
        t,
    })
}

/// Fig. 7: v(t) with its extrema, their moving average, v̄(t) of (31); errors of φ and θ with
/// constant v0 and with v0 → v̄(t).
#[derive(Clone, Debug)]
pub struct Fig7Data {
    /// The torque amplitude ε.
    pub eps: f64,
    /// The initial mean speed v̄(0).
    pub vbar0: f64,
    /// Sample times.
    pub t: Vec<f64>,
    /// The reduced speed v from the integration.
    pub v_simulated: Vec<f64>,
    /// (t_k, v_k) at the local extrema of v.
    pub extrema: Vec<(f64, f64)>,
    /// (t_k, (v_{k−1} + 2 v_k + v_{k+1})/4).
    pub moving_average: Vec<(f64, f64)>,
    /// v̄(t) of the averaged dynamics (31).
    pub vbar: Vec<f64>,
    /// |φ series − simulation| with the speed held at v0.
    pub phi_error_constant: Vec<f64>,
    /// |φ series − simulation| with v0 → v̄(t).
    pub phi_error_improved: Vec<f64>,
    /// |θ series − simulation| with the speed held at v0.
    pub theta_error_constant: Vec<f64>,
    /// |θ series − simulation| with v0 → v̄(t).
    pub theta_error_improved: Vec<f64>,
    /// RMS of |v̄(t_k) − moving average| over t > 50, relative to v̄.
    pub vbar_relative_rms: f64,
}

/// Local extrema of a sampled curve.
fn extrema(t: &[f64], y: &[f64]) -> Vec<(f64, f64)> {
    (1..y.len() - 1)
        .filter(|&i| (y[i] > y[i - 1] && y[i] >= y[i + 1]) || (y[i] < y[i - 1] && y[i] <= y[i + 1]))
        .map(|i| (t[i], y[i]))
        .collect()
}

/// Computes Fig. 7 (ε = 0.25, v̄0 = 3, t ∈ [0, 400]).
pub fn fig7_data() -> Result<Fig7Data, VerifyError> {
    let (eps, vbar0, t_end) = (0.25, 3.0, 400.0);
    let e = steady(2)?;
    let table = Table2At { entries: table2(&e)? };
    let mean = MeanSpeed::of(&slow_dynamics(&e)?)?;
    let sim = simulate_torque(Configuration::Zero, &point((3, 1)), eps, t_end)?;
    let body = BodyModel::of(&vehicle());
    let t: Vec<f64> = (0..=16000).map(|i| i as f64 * t_end / 16000.0).collect();
    let samples: Vec<Sample> = t.iter().map(|&x| sim.sample(x).expect("inside")).collect();
    let v: Vec<f64> = samples.iter().map(|s| reduced_speed(&body, s)).collect();
    let ext = extrema(&t, &v);
    let moving: Vec<(f64, f64)> = ext.windows(3).map(|w| (w[1].0, (w[0].1 + 2.0 * w[1].1 + w[2].1) / 4.0)).collect();
    let vbar: Vec<f64> = t.iter().map(|&x| mean.at(vbar0, eps, x)).collect();
    let late: Vec<f64> = moving
        .iter()
        .filter(|(tk, _)| *tk > 50.0)
        .map(|(tk, m)| {
            let vb = mean.at(vbar0, eps, *tk);
            ((vb - m) / vb).powi(2)
        })
        .collect();
    let vbar_relative_rms = (late.iter().sum::<f64>() / late.len().max(1) as f64).sqrt();
    let mut out = Fig7Data {
        eps,
        vbar0,
        v_simulated: v,
        extrema: ext,
        moving_average: moving,
        phi_error_constant: Vec::new(),
        phi_error_improved: Vec::new(),
        theta_error_constant: Vec::new(),
        theta_error_improved: Vec::new(),
        vbar_relative_rms,
        vbar: vbar.clone(),
        t: t.clone(),
    };
    for ((&x, s), vb) in t.iter().zip(&samples).zip(&vbar) {
        out.phi_error_constant.push(s.phi - table.phi(eps, x, vbar0));
        out.phi_error_improved.push(s.phi - table.phi(eps, x, *vb));
        out.theta_error_constant.push(s.theta - table.theta(eps, x, vbar0, vbar0));
        out.theta_error_improved.push(s.theta - table.theta(eps, x, *vb, vbar0));
    }
    Ok(out)
}

/// Fig. 8: peaks of |φ| and of |θ − mean| on log-log axes against d_φ t^(−2/5), d_θ t^(−1/5).
#[derive(Clone, Debug)]
pub struct Fig8Data {
    /// The torque amplitude ε.
    pub eps: f64,
    /// The initial mean speed v̄(0).
    pub vbar0: f64,
    /// End of the long run.
    pub t_end: f64,
    /// (t_k, |φ| at the k-th peak).
    pub phi_peaks: Vec<(f64, f64)>,
    /// (t_k, half the jump between consecutive extrema of θ).
    pub theta_peaks: Vec<(f64, f64)>,
    /// The derived prefactor d_φ of |φ| ≈ d_φ t^(−2/5).
    pub d_phi: f64,
    /// The derived prefactor d_θ of the θ oscillation ≈ d_θ t^(−1/5).
    pub d_theta: f64,
    /// Derived decay exponents (−2/5, −1/5).
    pub phi_exponent: f64,
    /// The derived decay exponent of θ's oscillation (−1/5).
    pub theta_exponent: f64,
    /// Least-squares slopes of log peak against log t over t ≥ t_end/10.
    pub phi_fitted: f64,
    /// The fitted slope for θ.
    pub theta_fitted: f64,
}

/// Computes Fig. 8 (ε = 0.5, v̄0 = 1, t up to `t_end`, 3000 in the paper).
pub fn fig8_data(t_end: f64) -> Result<Fig8Data, VerifyError> {
    let (eps, vbar0) = (0.5, 1.0);
    let e = steady(2)?;
    let s = slow_dynamics(&e)?;
    let sim = simulate_torque(Configuration::Zero, &point((1, 1)), eps, t_end)?;
    let n = (t_end * 20.0) as usize;
    let t: Vec<f64> = (0..=n).map(|i| i as f64 * t_end / n as f64).collect();
    let samples: Vec<Sample> = t.iter().map(|&x| sim.sample(x).expect("inside")).collect();
    let phi: Vec<f64> = samples.iter().map(|s| s.phi).collect();
    let theta: Vec<f64> = samples.iter().map(|s| s.theta).collect();
    let phi_peaks: Vec<(f64, f64)> = extrema(&t, &phi).into_iter().map(|(x, y)| (x, y.abs())).collect();
    let th = extrema(&t, &theta);
    let theta_peaks: Vec<(f64, f64)> = th.windows(2).map(|w| (w[1].0, (w[1].1 - w[0].1).abs() / 2.0)).collect();
    // d_v = (growth_factor ε²)^(1/5); amplitudes ε K d_v^p t^(p/5).
    let ab: HashMap<String, twistcar_algebra::Rational> = [
        ("alpha".to_string(), twistcar_algebra::rational(1, 5)),
        ("beta".to_string(), twistcar_algebra::rational(1, 2)),
    ]
    .into_iter()
    .collect();
    let num = |r: &RationalFunction| r.eval_rational(&ab).map(|q| rational_to_f64(&q)).map_err(VerifyError::from);
    let g = rational_to_f64(&s.growth_exponent);
    let d_v = (num(&s.growth_factor)? * eps * eps).powf(g);
    let (pp, pt) = (rational_to_f64(&s.phi_amplitude.exponent), rational_to_f64(&s.theta_amplitude.exponent));
    let d_phi = eps * num(&s.phi_amplitude.coefficient)? * d_v.powf(pp);
    let d_theta = eps * num(&s.theta_amplitude.coefficient)? * d_v.powf(pt);
    let fit = |peaks: &[(f64, f64)]| {
        let (x, y): (Vec<f64>, Vec<f64>) =
            peaks.iter().filter(|(tk, a)| *tk >= t_end / 10.0 && *a > 0.0).map(|(tk, a)| (tk.ln(), a.ln())).unzip();
        twistcar_numeric::least_squares_slope(&x, &y)
    };
    Ok(Fig8Data {
        eps,
        vbar0,
        t_end,
        phi_fitted: fit(&phi_peaks),
        theta_fitted: fit(&theta_peaks),
        phi_peaks,
        theta_peaks,
        d_phi,
        d_theta,
        phi_exponent: pp * g,
        theta_exponent: pt * g,
    })
}
